//! Symmetry discovery on generated models: regular polygons and stars get their order and
//! every mirror axis, asymmetric blobs none, a disc is continuous.

mod common;

use common::{axis_gap, blob, model, regular, star, Rng};
use nalgebra::Point2;
use neusoga_reason::{analyze, AnalysisOptions};
use std::f64::consts::PI;

/// Checks order `n` and `n` axes within `tol` degrees of `rot + kπ/n`.
fn assert_dihedral(rings: Vec<Vec<Point2<f64>>>, n: usize, rot: f64, tol: f64, what: &str) {
    let a = analyze(&model(rings, 2.0), &AnalysisOptions::DEFAULT).unwrap();
    let s = &a.symmetry;
    assert_eq!(s.rotation.order, Some(n), "{what}: {s:?}");
    assert_eq!(s.reflections.len(), n, "{what}: {s:?}");
    for r in &s.reflections {
        let gap = (0..n)
            .map(|k| axis_gap(r.angle_deg, (rot + k as f64 * PI / n as f64).to_degrees()))
            .fold(f64::INFINITY, f64::min);
        assert!(gap < tol, "{what}: axis {} is {gap}° off", r.angle_deg);
        assert!(r.score > 0.99 && r.score <= 1.0, "{what}: {r:?}");
    }
}

#[test]
fn regular_polygons_and_stars_get_their_order_and_axes() {
    let mut rng = Rng(0x5eed_0001);
    for n in 2..=12 {
        for _ in 0..2 {
            let c = Point2::new(rng.range(200.0, 300.0), rng.range(200.0, 300.0));
            let rot = rng.range(0.0, 2.0 * PI);
            let r = rng.range(120.0, 180.0);
            if n >= 3 {
                let what = format!("{n}-gon r {r:.0} rot {:.1}°", rot.to_degrees());
                assert_dihedral(vec![regular(c, n, r, rot)], n, rot, 0.05, &what);
            }
            let what = format!("{n}-star r {r:.0} rot {:.1}°", rot.to_degrees());
            assert_dihedral(vec![star(c, n, r, 0.45 * r, rot)], n, rot, 0.05, &what);
        }
    }
}

#[test]
fn a_hole_keeps_the_symmetry_and_an_offset_hole_breaks_it() {
    let c = Point2::new(256.0, 256.0);
    let outer = regular(c, 6, 150.0, 0.3);
    let mut hole = regular(c, 6, 60.0, 0.3);
    hole.reverse();
    assert_dihedral(
        vec![outer.clone(), hole],
        6,
        0.3,
        0.05,
        "hexagon with a hole",
    );
    let mut off = regular(Point2::new(270.0, 290.0), 6, 40.0, 0.3);
    off.reverse();
    let a = analyze(&model(vec![outer, off], 2.0), &AnalysisOptions::DEFAULT).unwrap();
    assert_eq!(a.symmetry.rotation.order, Some(1), "{:?}", a.symmetry);
    assert!(a.symmetry.reflections.is_empty(), "{:?}", a.symmetry);
}

#[test]
fn asymmetric_blobs_have_no_axis_and_order_one() {
    let mut rng = Rng(0x5eed_0002);
    for i in 0..200 {
        let c = Point2::new(rng.range(150.0, 350.0), rng.range(150.0, 350.0));
        let r = rng.range(60.0, 150.0);
        let a = analyze(
            &model(vec![blob(&mut rng, c, r)], 2.0),
            &AnalysisOptions::DEFAULT,
        )
        .unwrap();
        let s = &a.symmetry;
        assert_eq!(s.rotation.order, Some(1), "blob {i}: {s:?}");
        assert!(s.reflections.is_empty(), "blob {i}: {s:?}");
        assert!(!s.continuous, "blob {i}");
    }
}

#[test]
fn a_disc_is_continuous() {
    let c = Point2::new(100.3, 80.7);
    let disc = common::radial(c, 720, |_| 50.0);
    let a = analyze(&model(vec![disc], 2.0), &AnalysisOptions::DEFAULT).unwrap();
    let s = &a.symmetry;
    assert!(s.continuous && s.rotation.continuous, "{s:?}");
    assert_eq!(s.rotation.order, None);
    assert!(s.reflections.is_empty());
    assert!((s.rotation.center[0] - c.x).abs() < 1e-6);
}
