//! The analysis through the whole pipeline at 512²: generated regular polygons and stars get
//! their rotation order and every mirror axis within 0.5°, asymmetric blobs none, and the
//! symmetric views of the shared ModelNet40 objects their mirror axis within 2°.

use nalgebra::Point2;
use ndarray::Array2;
use neusoga_pipeline::observe::Observation;
use neusoga_pipeline::{Pipeline, PipelineOptions};
use std::f64::consts::{PI, TAU};

/// xorshift64*, seeded.
struct Rng(u64);

impl Rng {
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// The pixels of a 512² mask whose centres lie inside `ring` (even-odd rule).
fn mask_of(ring: &[Point2<f64>]) -> Array2<bool> {
    Array2::from_shape_fn((512, 512), |(r, c)| {
        let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
        let mut inside = false;
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            if (a.y > y) != (b.y > y) && x < a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x) {
                inside = !inside;
            }
        }
        inside
    })
}

/// `m` vertices at radius `r(φ)` about `c`.
fn radial(c: Point2<f64>, m: usize, r: impl Fn(f64) -> f64) -> Vec<Point2<f64>> {
    (0..m)
        .map(|k| {
            let t = TAU * k as f64 / m as f64;
            Point2::new(c.x + r(t) * t.cos(), c.y + r(t) * t.sin())
        })
        .collect()
}

fn analysis_of(mask: Array2<bool>) -> neusoga_pipeline::reason::Analysis {
    let obs = Observation::from_mask(mask, "generated");
    let a = Pipeline::new(PipelineOptions::default()).run(&obs).unwrap();
    a.analysis.expect("the default options analyse the model")
}

fn axis_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(180.0);
    d.min(180.0 - d)
}

#[test]
fn polygons_and_stars_through_the_pipeline_keep_order_and_axes() {
    let mut rng = Rng(0xa11_5eed);
    for n in 2..=12usize {
        for star in [false, true] {
            if n == 2 && !star {
                continue; // a regular 2-gon has no area
            }
            let c = Point2::new(rng.range(220.0, 290.0), rng.range(220.0, 290.0));
            let rot = rng.range(0.0, TAU);
            let r = rng.range(150.0, 200.0);
            let k = if star { 2 * n } else { n };
            let ring: Vec<Point2<f64>> = (0..k)
                .map(|i| {
                    let t = rot + TAU * i as f64 / k as f64;
                    let rr = if star && i % 2 == 1 { 0.5 * r } else { r };
                    Point2::new(c.x + rr * t.cos(), c.y + rr * t.sin())
                })
                .collect();
            let what = format!(
                "{n} {} r {r:.0} rot {:.1}°",
                if star { "star" } else { "gon" },
                rot.to_degrees()
            );
            let s = analysis_of(mask_of(&ring)).symmetry;
            assert_eq!(s.rotation.order, Some(n), "{what}: {s:?}");
            assert_eq!(s.reflections.len(), n, "{what}: {s:?}");
            for a in &s.reflections {
                let gap = (0..n)
                    .map(|k| axis_gap(a.angle_deg, (rot + k as f64 * PI / n as f64).to_degrees()))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    gap < 0.5,
                    "{what}: axis {:.3}° is {gap:.3}° off",
                    a.angle_deg
                );
            }
        }
    }
}

#[test]
fn asymmetric_blobs_through_the_pipeline_have_no_symmetry() {
    let mut rng = Rng(0xb10b);
    for i in 0..200 {
        let c = Point2::new(rng.range(200.0, 310.0), rng.range(200.0, 310.0));
        let r = rng.range(80.0, 160.0);
        let terms: Vec<(f64, f64, f64)> = (1..=5)
            .map(|k| (k as f64, rng.range(0.05, 0.14), rng.range(0.0, TAU)))
            .collect();
        let ring = radial(c, 180, |t| {
            r * (1.0
                + terms
                    .iter()
                    .map(|&(k, a, p)| a * (k * t + p).cos())
                    .sum::<f64>())
        });
        let s = analysis_of(mask_of(&ring)).symmetry;
        assert_eq!(s.rotation.order, Some(1), "blob {i}: {s:?}");
        assert!(s.reflections.is_empty(), "blob {i}: {s:?}");
    }
}

#[test]
fn symmetric_modelnet40_views_get_their_mirror_axis() {
    let data =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/modelnet40");
    if !data.is_dir() {
        eprintln!("skipped: {} is absent", data.display());
        return;
    }
    // (file, view): the airplane from the top, the chair from the front: axis vertical (90°)
    for (file, view) in [
        ("airplane/airplane_0001.off", "xy"),
        ("chair/chair_0890.off", "xz"),
    ] {
        let opts = neusoga_pipeline::observe::ObserveOptions::default()
            .with_views(neusoga_pipeline::observe::View::parse(view).unwrap());
        let obs = neusoga_pipeline::observe::load(&data.join(file), &opts).unwrap();
        let a = Pipeline::new(PipelineOptions::default())
            .run(&obs[0])
            .unwrap();
        let s = a.analysis.unwrap().symmetry;
        assert_eq!(s.reflections.len(), 1, "{file} {view}: {s:?}");
        let gap = axis_gap(s.reflections[0].angle_deg, 90.0);
        assert!(gap < 2.0, "{file} {view}: axis {:?}", s.reflections[0]);
    }
}
