//! Douglas–Peucker and the whole mask abstraction on random and adversarial inputs.

use nalgebra::Point2;
use ndarray::Array2;
use neusoga_scalespace::{
    abstract_mask, rings_conflict, segment_distance_sq, signed_area, simplify_closed,
    simplify_open, CurveSource, GeometryOptions,
};
use proptest::prelude::*;

fn star(n: usize, seed: u64) -> Vec<Point2<f64>> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|i| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = 20.0 + 10.0 * u;
            Point2::new(r * t.cos(), r * t.sin())
        })
        .collect()
}

/// Every dropped point is within `tol` of the segment between its kept neighbours.
fn check_within(ring: &[Point2<f64>], idx: &[usize], tol: f64, closed: bool) {
    let n = ring.len();
    let m = idx.len();
    let spans = if closed { m } else { m - 1 };
    for s in 0..spans {
        let lo = idx[s];
        let hi = if s + 1 < m { idx[s + 1] } else { idx[0] + n };
        for i in lo + 1..hi {
            let d = segment_distance_sq(ring[i % n], ring[lo], ring[hi % n]).sqrt();
            assert!(d <= tol + 1e-12, "point {i} at {d} > {tol}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]
    #[test]
    fn closed_dp_is_a_subsequence_within_tolerance_and_start_independent(n in 3usize..200, seed in 0u64..1000, tol in 0.0f64..5.0, shift in 0usize..200) {
        let ring = star(n, seed);
        let s = simplify_closed(&ring, tol).unwrap();
        prop_assert!(s.indices.windows(2).all(|w| w[0] < w[1]));
        prop_assert!(s.indices.len() >= 3);
        for (k, &i) in s.indices.iter().enumerate() {
            prop_assert_eq!(s.points[k], ring[i]);
        }
        check_within(&ring, &s.indices, tol, true);
        // rotation
        let k = shift % n;
        let mut rot = ring.clone();
        rot.rotate_left(k);
        let r = simplify_closed(&rot, tol).unwrap();
        let mut a: Vec<usize> = s.indices.clone();
        let mut b: Vec<usize> = r.indices.iter().map(|&i| (i + k) % n).collect();
        a.sort_unstable();
        b.sort_unstable();
        prop_assert_eq!(a, b);
    }

    #[test]
    fn open_dp_keeps_ends(n in 2usize..200, seed in 0u64..1000, tol in 0.0f64..5.0) {
        let arc = star(n, seed);
        let s = simplify_open(&arc, tol).unwrap();
        prop_assert_eq!(s.indices[0], 0);
        prop_assert_eq!(*s.indices.last().unwrap(), n - 1);
        check_within(&arc, &s.indices, tol, false);
    }
}

#[test]
fn dp_errors() {
    let p = Point2::new(0.0, 0.0);
    assert!(simplify_closed(&[p, p], 1.0).is_err());
    assert!(simplify_closed(
        &[p, Point2::new(1.0, 0.0), Point2::new(0.0, f64::INFINITY)],
        1.0
    )
    .is_err());
    assert!(simplify_closed(&[p, Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)], -0.1).is_err());
}

/// Checks the guarantees of `abstract_mask` on a mask.
fn check_mask(m: &Array2<bool>, opts: &GeometryOptions) {
    let g = abstract_mask(m.view(), opts).unwrap();
    assert_eq!(g.rings.len(), g.reports.len());
    assert!(
        !rings_conflict(&g.rings),
        "rings must be simple and pairwise disjoint"
    );
    for (ring, rep) in g.rings.iter().zip(&g.reports) {
        assert!(ring.len() >= 3);
        let a = signed_area(ring);
        assert_eq!(a > 0.0, !rep.is_hole, "orientation of ring {rep:?}");
        assert!(rep.max_deviation.is_finite());
    }
}

fn adversarial() -> Vec<Array2<bool>> {
    let mut v = Vec::new();
    // thin slivers: 1 and 2 px wide lines, diagonal line
    v.push(Array2::from_shape_fn((40, 80), |(r, c)| {
        r == 20 && (5..75).contains(&c)
    }));
    v.push(Array2::from_shape_fn((40, 80), |(r, c)| {
        (19..21).contains(&r) && (5..75).contains(&c)
    }));
    v.push(Array2::from_shape_fn((60, 60), |(r, c)| {
        r.abs_diff(c) <= 1 && (3..57).contains(&r)
    }));
    // comb
    v.push(Array2::from_shape_fn((60, 90), |(r, c)| {
        ((45..55).contains(&r) && (5..85).contains(&c))
            || ((5..55).contains(&r) && (5..85).contains(&c) && c % 4 < 2)
    }));
    // spiral
    v.push(Array2::from_shape_fn((81, 81), |(r, c)| {
        let (y, x) = (r as f64 - 40.0, c as f64 - 40.0);
        let rad = (x * x + y * y).sqrt();
        let th = y.atan2(x) + std::f64::consts::PI;
        let k = (rad - 4.0 * th / std::f64::consts::PI) / 8.0;
        rad < 38.0 && (k - k.floor()) < 0.5
    }));
    // two rings 1 px apart: thin annulus with a 1 px gap to a concentric disc
    v.push(Array2::from_shape_fn((70, 70), |(r, c)| {
        let d = ((r as f64 - 34.5).powi(2) + (c as f64 - 34.5).powi(2)).sqrt();
        (24.0..30.0).contains(&d) || d < 23.0
    }));
    // two squares separated by a 1 px gap
    v.push(Array2::from_shape_fn((40, 60), |(r, c)| {
        (5..35).contains(&r) && ((5..29).contains(&c) || (30..55).contains(&c))
    }));
    // a checkerboard patch (diagonal contacts everywhere)
    v.push(Array2::from_shape_fn((30, 30), |(r, c)| {
        (r + c) % 2 == 0 && (4..26).contains(&r) && (4..26).contains(&c)
    }));
    v
}

#[test]
fn adversarial_inputs_give_simple_disjoint_rings() {
    let mut fallbacks = 0;
    for (i, m) in adversarial().iter().enumerate() {
        for opts in [
            GeometryOptions::default(),
            GeometryOptions {
                dp_tolerance: 3.0,
                ..Default::default()
            },
            GeometryOptions {
                min_ring_area: 0.0,
                min_ring_length: 0.0,
                ..Default::default()
            },
        ] {
            eprintln!("adversarial mask {i}");
            check_mask(m, &opts);
            let g = abstract_mask(m.view(), &opts).unwrap();
            fallbacks += g
                .reports
                .iter()
                .filter(|r| r.source != CurveSource::Hybrid)
                .count();
        }
    }
    // the lazy base checks must actually engage on these inputs (smoothing makes some hybrid
    // curves cross or collapse), not only the vertex insertion
    eprintln!("{fallbacks} rings fell back from the hybrid curve");
    assert!(fallbacks > 0);
}

fn mask_strategy() -> impl Strategy<Value = Array2<bool>> {
    (2usize..40, 2usize..40, 0.3f64..0.7).prop_flat_map(|(r, c, p)| {
        proptest::collection::vec(proptest::bool::weighted(p), r * c).prop_map(move |v| {
            Array2::from_shape_vec((r, c), v).unwrap_or_else(|_| Array2::from_elem((1, 1), false))
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]
    #[test]
    fn random_masks_give_simple_disjoint_rings(m in mask_strategy(), tol in 0.3f64..3.0) {
        check_mask(&m, &GeometryOptions { dp_tolerance: tol, min_ring_area: 0.0, min_ring_length: 0.0, ..Default::default() });
    }
}

#[test]
fn disc_is_compact_and_within_bound() {
    let m = Array2::from_shape_fn((200, 200), |(r, c)| {
        ((r as f64 - 99.5).powi(2) + (c as f64 - 99.5).powi(2)) < 80.0f64.powi(2)
    });
    let g = abstract_mask(m.view(), &GeometryOptions::default()).unwrap();
    assert_eq!(g.rings.len(), 1);
    let r = &g.reports[0];
    assert!(r.control_vertices < 60, "{r:?}");
    let o = GeometryOptions::default();
    assert!(r.max_deviation <= o.fusion.tau + o.dp_tolerance, "{r:?}");
    assert!((r.area - std::f64::consts::PI * 6400.0).abs() < 0.02 * std::f64::consts::PI * 6400.0);
}

#[test]
fn tiny_rings_are_dropped_and_reported() {
    let mut m = Array2::from_elem((20, 20), false);
    m[[3, 3]] = true;
    for r in 8..16 {
        for c in 8..16 {
            m[[r, c]] = true;
        }
    }
    m[[11, 11]] = false; // one-pixel hole
    let g = abstract_mask(m.view(), &GeometryOptions::default()).unwrap();
    assert_eq!(g.rings.len(), 1);
    assert_eq!(g.dropped.len(), 2);
    assert!(abstract_mask(
        Array2::from_elem((0, 0), false).view(),
        &GeometryOptions::default()
    )
    .unwrap()
    .rings
    .is_empty());
    let bad = GeometryOptions {
        dp_tolerance: f64::NAN,
        ..Default::default()
    };
    assert!(abstract_mask(m.view(), &bad).is_err());
}

/// With `min_area_ratio` a ring that smoothing shrinks keeps the given fraction of its traced
/// area (falling back to less smoothed curves); without it only a collapse is prevented.
#[test]
fn min_area_ratio_keeps_small_rings_from_shrinking() {
    // a 40×40 block with a small triangular hole (about 10 px) and heavy smoothing
    let m = Array2::from_shape_fn((60, 60), |(r, c)| {
        let inside = (10..50).contains(&r) && (10..50).contains(&c);
        let hole = (28..33).contains(&r) && c >= 28 && c < 28 + (r - 27).min(4);
        inside && !hole
    });
    let heavy = GeometryOptions {
        fusion: neusoga_scalespace::FusionOptions {
            sigma_coarse: 12.0,
            sigma_fine: 3.0,
            tau: 0.5,
            sigma_weight: 6.0,
        },
        dp_tolerance: 0.5,
        min_ring_area: 0.25,
        min_ring_length: 2.0,
        ..Default::default()
    };
    let ratio = |opts: &GeometryOptions| {
        let g = abstract_mask(m.view(), opts).unwrap();
        let hole = g
            .reports
            .iter()
            .find(|r| r.is_hole)
            .expect("the hole is kept");
        hole.area / hole.contour_area
    };
    let loose = ratio(&heavy);
    let strict = ratio(&GeometryOptions {
        min_area_ratio: 0.75,
        ..heavy
    });
    eprintln!("hole area kept: {loose:.3} without, {strict:.3} with min_area_ratio 0.75");
    assert!(strict >= 0.75, "{strict}");
    assert!(loose < 0.75, "the case must exercise the option: {loose}");
    assert!(GeometryOptions {
        min_area_ratio: 1.0,
        ..Default::default()
    }
    .validate()
    .is_err());
}
