//! Shapes and a seeded generator shared by the tests.
#![allow(dead_code, reason = "each test file uses part of the helpers")]

use nalgebra::Point2;
use neusoga_areaspline::{Kernel, Model, ModelPart};
use std::f64::consts::TAU;

/// A small deterministic generator (xorshift64*).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A star-shaped ring about `c` with radius `r(φ)` at `m` angles, counter-clockwise in the
/// shoelace sense (positive area).
pub(crate) fn radial(c: Point2<f64>, m: usize, r: impl Fn(f64) -> f64) -> Vec<Point2<f64>> {
    (0..m)
        .map(|k| {
            let t = TAU * k as f64 / m as f64;
            let rr = r(t);
            Point2::new(c.x + rr * t.cos(), c.y + rr * t.sin())
        })
        .collect()
}

/// A regular `n`-gon of circumradius `r`, a vertex at angle `rot`.
pub(crate) fn regular(c: Point2<f64>, n: usize, r: f64, rot: f64) -> Vec<Point2<f64>> {
    (0..n)
        .map(|k| {
            let t = rot + TAU * k as f64 / n as f64;
            Point2::new(c.x + r * t.cos(), c.y + r * t.sin())
        })
        .collect()
}

/// A star of `n` points: outer radius `r`, inner `r_in`, a point at angle `rot`.
pub(crate) fn star(c: Point2<f64>, n: usize, r: f64, r_in: f64, rot: f64) -> Vec<Point2<f64>> {
    (0..2 * n)
        .map(|k| {
            let t = rot + TAU * k as f64 / (2 * n) as f64;
            let rr = if k % 2 == 0 { r } else { r_in };
            Point2::new(c.x + rr * t.cos(), c.y + rr * t.sin())
        })
        .collect()
}

/// A random asymmetric blob: radius `r (1 + Σ a_k cos(k φ + p_k))`, k = 1..=5.
pub(crate) fn blob(rng: &mut Rng, c: Point2<f64>, r: f64) -> Vec<Point2<f64>> {
    let terms: Vec<(f64, f64, f64)> = (1..=5)
        .map(|k| (k as f64, rng.range(0.05, 0.14), rng.range(0.0, TAU)))
        .collect();
    radial(c, 180, |t| {
        r * (1.0
            + terms
                .iter()
                .map(|&(k, a, p)| a * (k * t + p).cos())
                .sum::<f64>())
    })
}

/// A one-part model of `rings` with a degree-3 kernel of radius `radius`.
pub(crate) fn model(rings: Vec<Vec<Point2<f64>>>, radius: f64) -> Model {
    Model::new(
        Kernel::from_radius(3, radius).unwrap(),
        vec![ModelPart { id: 0, rings }],
    )
}

/// The smallest difference in degrees between two line directions.
pub(crate) fn axis_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(180.0);
    d.min(180.0 - d)
}
