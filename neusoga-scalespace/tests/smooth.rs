//! Resampling, smoothing and fusion.

use nalgebra::Point2;
use neusoga_scalespace::{
    fuse, fuse_open_fixed, resample_closed, resample_open, ring_length, smooth_closed,
    smooth_closed_direct, smooth_closed_fft, smooth_open_fixed, FusionOptions, GeomError,
};
use proptest::prelude::*;

fn wobbly(n: usize, seed: f64) -> Vec<Point2<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = 30.0 + 4.0 * (5.0 * t + seed).sin() + 2.0 * (13.0 * t).cos();
            Point2::new(50.0 + r * t.cos(), 40.0 + r * t.sin())
        })
        .collect()
}

fn max_diff(a: &[Point2<f64>], b: &[Point2<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

#[test]
fn resample_spacing_and_start() {
    let sq = [
        Point2::new(0.0, 0.0),
        Point2::new(10.0, 0.0),
        Point2::new(10.0, 10.0),
        Point2::new(0.0, 10.0),
    ];
    let r = resample_closed(&sq, 1.0).unwrap();
    assert_eq!(r.len(), 40);
    assert_eq!(r[0], sq[0]);
    for i in 0..r.len() {
        let d = (r[(i + 1) % r.len()] - r[i]).norm();
        assert!((d - 1.0).abs() < 1e-9, "step {d}");
    }
    let r = resample_closed(&sq, 3.0).unwrap();
    assert_eq!(r.len(), 13);
    let o = resample_open(&sq, 0.7).unwrap();
    assert_eq!(o[0], sq[0]);
    assert_eq!(*o.last().unwrap(), sq[3]);
    assert_eq!(o.len(), 44); // round(30 / 0.7) + 1
    assert!(ring_length(&o, false) <= 30.0 + 1e-9);
}

#[test]
fn bad_input_is_an_error() {
    let p = Point2::new(1.0, 1.0);
    assert!(matches!(
        resample_closed(&[p], 1.0),
        Err(GeomError::TooFewPoints { len: 1, .. })
    ));
    assert!(matches!(
        resample_closed(&[p, p, p], 1.0),
        Err(GeomError::ZeroLength { .. })
    ));
    assert!(matches!(
        resample_closed(&[p, Point2::new(f64::NAN, 0.0)], 1.0),
        Err(GeomError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        resample_closed(&[p, Point2::new(2.0, 0.0)], 0.0),
        Err(GeomError::InvalidOption {
            name: "resample_spacing",
            ..
        })
    ));
    assert!(matches!(
        smooth_closed(&[p, p], -1.0),
        Err(GeomError::InvalidOption { .. })
    ));
    assert!(matches!(
        smooth_closed(&[p, p], f64::NAN),
        Err(GeomError::InvalidOption { .. })
    ));
    let bad = FusionOptions {
        tau: -1.0,
        ..Default::default()
    };
    let ring = wobbly(50, 0.0);
    let e = fuse(&ring, &bad).unwrap_err();
    assert!(e.to_string().contains("fusion.tau"), "{e}");
}

#[test]
fn constant_ring_stays_constant() {
    let ring = vec![Point2::new(3.5, -2.0); 17];
    for sigma in [0.0, 0.5, 3.0, 40.0] {
        for out in [
            smooth_closed(&ring, sigma).unwrap(),
            smooth_closed_fft(&ring, sigma).unwrap(),
            smooth_closed_direct(&ring, sigma).unwrap(),
        ] {
            assert!(max_diff(&out, &ring) < 1e-12);
        }
    }
}

#[test]
fn direct_and_fft_agree() {
    for n in [5usize, 31, 200, 1001] {
        let ring = wobbly(n, 0.3);
        for sigma in [0.3, 1.0, 2.5, 6.0, 20.0, 300.0] {
            let a = smooth_closed_direct(&ring, sigma).unwrap();
            let b = smooth_closed_fft(&ring, sigma).unwrap();
            assert!(
                max_diff(&a, &b) < 1e-10,
                "n {n} sigma {sigma}: {}",
                max_diff(&a, &b)
            );
        }
    }
}

#[test]
fn huge_sigma_goes_to_centroid() {
    let ring = wobbly(64, 1.0);
    let c = ring
        .iter()
        .fold(nalgebra::Vector2::zeros(), |s, p| s + p.coords)
        / 64.0;
    let out = smooth_closed(&ring, 1000.0).unwrap();
    for p in out {
        assert!((p.coords - c).norm() < 1e-6);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]
    #[test]
    fn rotation_commutes_with_smoothing(n in 3usize..300, shift in 0usize..300, sigma in 0.0f64..30.0, seed in 0.0f64..6.0) {
        let ring = wobbly(n, seed);
        let k = shift % n;
        let mut rot = ring.clone();
        rot.rotate_left(k);
        let mut a = smooth_closed(&ring, sigma).unwrap();
        a.rotate_left(k);
        let b = smooth_closed(&rot, sigma).unwrap();
        prop_assert!(max_diff(&a, &b) < 1e-9);
    }
}

#[test]
fn open_smoothing_keeps_end_points_and_lines() {
    let line: Vec<Point2<f64>> = (0..20)
        .map(|i| Point2::new(i as f64, 2.0 * i as f64))
        .collect();
    for sigma in [0.5, 3.0, 50.0] {
        let s = smooth_open_fixed(&line, sigma).unwrap();
        assert!(max_diff(&s, &line) < 1e-9, "straight arcs stay straight");
    }
    let arc: Vec<Point2<f64>> = (0..40)
        .map(|i| Point2::new(i as f64, ((i * 7) % 5) as f64))
        .collect();
    let s = smooth_open_fixed(&arc, 4.0).unwrap();
    assert_eq!(s[0], arc[0]);
    assert_eq!(s[39], arc[39]);
    let f = fuse_open_fixed(&arc, &FusionOptions::default()).unwrap();
    assert_eq!(f.hybrid[0], arc[0]);
    assert_eq!(f.hybrid[39], arc[39]);
    assert_eq!(f.weight.len(), 40);
}

#[test]
fn fusion_follows_the_paper() {
    let sq = [
        Point2::new(0.0, 0.0),
        Point2::new(60.0, 0.0),
        Point2::new(60.0, 60.0),
        Point2::new(0.0, 60.0),
    ];
    let ring = resample_closed(&sq, 1.0).unwrap();
    let o = FusionOptions::default();
    let f = fuse(&ring, &o).unwrap();
    let c = smooth_closed(&ring, o.sigma_coarse).unwrap();
    let fi = smooth_closed(&ring, o.sigma_fine).unwrap();
    assert!(max_diff(&c, &f.coarse) < 1e-9);
    assert!(max_diff(&fi, &f.fine) < 1e-9);
    for i in 0..ring.len() {
        let e = (c[i] - fi[i]).norm();
        assert!((f.deviation[i] - e).abs() < 1e-9);
        assert_eq!(f.detail[i], e > o.tau);
        assert!((0.0..=1.0).contains(&f.weight[i]));
        let h = c[i] + (fi[i] - c[i]) * f.weight[i];
        assert!((h - f.hybrid[i]).norm() < 1e-9);
    }
    // corners are detail, edge mid-points are not
    assert!(f.detail[0] && !f.detail[30]);
    // tau = infinity gives the coarse curve, tau = 0 the fine one
    let all_coarse = fuse(&ring, &FusionOptions { tau: f64::MAX, ..o }).unwrap();
    assert!(max_diff(&all_coarse.hybrid, &c) < 1e-12);
}
