//! Comparing models: a copy under a similarity aligns back with a small symmetric difference,
//! a different shape does not.

mod common;

use common::{blob, model, Rng};
use nalgebra::Point2;
use neusoga_reason::{analyze, compare, AnalysisOptions};

fn moved(ring: &[Point2<f64>], s: f64, t: f64, mirror: bool, d: (f64, f64)) -> Vec<Point2<f64>> {
    let (sn, cs) = t.sin_cos();
    let mut out: Vec<Point2<f64>> = ring
        .iter()
        .map(|p| {
            let y = if mirror { -p.y } else { p.y };
            Point2::new(d.0 + s * (cs * p.x - sn * y), d.1 + s * (sn * p.x + cs * y))
        })
        .collect();
    if mirror {
        out.reverse();
    }
    out
}

#[test]
fn a_moved_copy_aligns_and_a_stranger_does_not() {
    let mut rng = Rng(2024);
    let shape = blob(&mut rng, Point2::new(0.0, 0.0), 60.0);
    let other = blob(&mut rng, Point2::new(0.0, 0.0), 60.0);
    let a = model(vec![moved(&shape, 1.0, 0.0, false, (200.0, 200.0))], 2.0);
    let b = model(vec![moved(&shape, 0.7, 1.1, true, (150.0, 260.0))], 1.4);
    let c = model(vec![moved(&other, 1.0, 0.4, false, (200.0, 200.0))], 2.0);
    let opts = AnalysisOptions::DEFAULT;
    let (aa, ab, ac) = (
        analyze(&a, &opts).unwrap(),
        analyze(&b, &opts).unwrap(),
        analyze(&c, &opts).unwrap(),
    );
    let same = compare(&a, &aa, &b, &ab);
    assert!(same.reflected, "{same:?}");
    assert!(same.iou > 0.98, "{same:?}");
    assert!(same.descriptor_distance < 0.05, "{same:?}");
    let diff = compare(&a, &aa, &c, &ac);
    assert!(diff.iou < same.iou - 0.03, "{diff:?} vs {same:?}");
    assert!(
        diff.descriptor_distance > same.descriptor_distance,
        "{diff:?}"
    );
}

#[test]
fn the_index_finds_the_copies_of_each_shape() {
    let mut rng = Rng(99);
    let shapes: Vec<Vec<Point2<f64>>> = (0..3)
        .map(|_| blob(&mut rng, Point2::new(0.0, 0.0), 50.0))
        .collect();
    let mut descriptors = Vec::new();
    let mut truth = Vec::new();
    for (k, shape) in shapes.iter().enumerate() {
        for _ in 0..4 {
            let (s, t, m) = (
                rng.range(0.6, 1.6),
                rng.range(0.0, std::f64::consts::TAU),
                rng.next() < 0.5,
            );
            let m = model(vec![moved(shape, s, t, m, (300.0, 300.0))], 2.0 * s);
            let a = analyze(&m, &AnalysisOptions::DEFAULT).unwrap();
            descriptors.push(neusoga_reason::Descriptor::of(&a));
            truth.push(k);
        }
    }
    let idx = neusoga_reason::index(&descriptors, 3);
    for (i, nb) in idx.neighbours.iter().enumerate() {
        assert_eq!(nb.len(), 3);
        for n in nb {
            assert_eq!(truth[n.index], truth[i], "model {i}: {nb:?}");
        }
    }
    assert_eq!(idx.groups.len(), 3, "{:?}", idx.groups);
}
