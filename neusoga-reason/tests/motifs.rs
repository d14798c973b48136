//! Repeated motifs: copies of a random polygon under random similarities (some mirrored) among
//! distractors are found as one group, exactly, with transforms that map the representative
//! onto each copy.

mod common;

use common::{radial, Rng};
use nalgebra::Point2;
use neusoga_areaspline::{Kernel, Model, ModelPart};
use neusoga_reason::{motifs, MotifOptions};
use std::f64::consts::TAU;

/// A random star-shaped polygon of 9–15 vertices, radius about 1.
fn shape(rng: &mut Rng) -> Vec<Point2<f64>> {
    let m = 9 + (rng.next() * 7.0) as usize;
    let radii: Vec<f64> = (0..m).map(|_| rng.range(0.5, 1.0)).collect();
    radial(Point2::origin(), m, |t| {
        radii[((t / TAU * m as f64).round() as usize) % m]
    })
}

/// `ring` scaled, rotated, mirrored (optionally) and moved to `at`.
fn place(
    ring: &[Point2<f64>],
    s: f64,
    rot: f64,
    mirror: bool,
    at: Point2<f64>,
) -> Vec<Point2<f64>> {
    let (sn, cs) = rot.sin_cos();
    let mut out: Vec<Point2<f64>> = ring
        .iter()
        .map(|p| {
            let y = if mirror { -p.y } else { p.y };
            Point2::new(
                at.x + s * (cs * p.x - sn * y),
                at.y + s * (sn * p.x + cs * y),
            )
        })
        .collect();
    if mirror {
        out.reverse(); // keep the positive orientation
    }
    out
}

#[test]
fn copies_among_distractors_form_exactly_one_group() {
    let mut rng = Rng(0x0070_71f5);
    for scene in 0..100 {
        let k = 2 + scene % 5;
        let motif = shape(&mut rng);
        let mut rings = Vec::new();
        let mut placed = Vec::new();
        for i in 0..k {
            let (s, rot, mirror) = (rng.range(12.0, 60.0), rng.range(0.0, TAU), rng.next() < 0.3);
            let at = Point2::new(150.0 * i as f64 + 80.0, rng.range(80.0, 400.0));
            placed.push((s, rot, mirror, at));
            rings.push(place(&motif, s, rot, mirror, at));
        }
        for j in 0..3 {
            let d = shape(&mut rng);
            let at = Point2::new(150.0 * j as f64 + 80.0, 600.0);
            rings.push(place(
                &d,
                rng.range(12.0, 60.0),
                rng.range(0.0, TAU),
                false,
                at,
            ));
        }
        let parts = rings
            .into_iter()
            .enumerate()
            .map(|(i, r)| ModelPart {
                id: i as u64,
                rings: vec![r],
            })
            .collect();
        let model = Model::new(Kernel::new(3, 1.0).unwrap(), parts);
        let groups = motifs(&model, &MotifOptions::DEFAULT).unwrap();
        assert_eq!(groups.len(), 1, "scene {scene}: {groups:?}");
        let mut parts: Vec<usize> = groups[0].members.iter().map(|m| m.part).collect();
        parts.sort();
        assert_eq!(parts, (0..k).collect::<Vec<_>>(), "scene {scene}");
        // each transform maps the representative's vertices onto the member's
        let rep = &model.parts[groups[0].members[0].part].rings[0];
        for m in &groups[0].members {
            let t = m.transform;
            let target = &model.parts[m.part].rings[0];
            for p in rep {
                let q = Point2::new(
                    t[0] * p.x + t[1] * p.y + t[2],
                    t[3] * p.x + t[4] * p.y + t[5],
                );
                let d = target
                    .iter()
                    .map(|v| (v - q).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d < 0.05 * placed[m.part].0,
                    "scene {scene} part {}: {d}",
                    m.part
                );
            }
            assert_eq!(
                m.reflected,
                placed[m.part].2 != placed[groups[0].members[0].part].2
            );
            assert!(m.residual < 0.3, "{m:?}");
        }
    }
}

#[test]
fn mirrored_copies_are_apart_without_reflections() {
    let mut rng = Rng(77);
    let motif = shape(&mut rng);
    let rings = [
        place(&motif, 30.0, 0.3, false, Point2::new(100.0, 100.0)),
        place(&motif, 20.0, 1.3, true, Point2::new(300.0, 100.0)),
    ];
    let parts: Vec<ModelPart> = rings
        .iter()
        .enumerate()
        .map(|(i, r)| ModelPart {
            id: i as u64,
            rings: vec![r.clone()],
        })
        .collect();
    let model = Model::new(Kernel::new(3, 1.0).unwrap(), parts);
    assert_eq!(motifs(&model, &MotifOptions::DEFAULT).unwrap().len(), 1);
    let strict = MotifOptions::DEFAULT.with_reflections(false);
    assert!(motifs(&model, &strict).unwrap().is_empty());
}
