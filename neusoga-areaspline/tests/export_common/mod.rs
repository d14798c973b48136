//! The model and the points every export test evaluates.

use nalgebra::Point2;
use neusoga_areaspline::{Kernel, Model, ModelPart};

/// A part with a hole beside a triangle, degree `d`.
pub(crate) fn model(d: usize) -> Model {
    let p = |x: f64, y: f64| Point2::new(x, y);
    let outer: Vec<Point2<f64>> = (0..23)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 23.0;
            let r = 20.0 + 4.0 * (3.0 * t).sin();
            p(30.0 + r * t.cos(), 30.0 + r * t.sin())
        })
        .collect();
    let hole = vec![p(26.0, 26.0), p(26.0, 34.5), p(35.25, 34.0), p(34.0, 27.0)];
    let tri = vec![p(60.0, 10.0), p(80.0, 10.0), p(70.0, 45.0)];
    Model::new(
        Kernel::from_radius(d, 2.5).unwrap(),
        vec![
            ModelPart {
                id: 0,
                rings: vec![outer, hole],
            },
            ModelPart {
                id: 1,
                rings: vec![tri],
            },
        ],
    )
}

/// 10 000 points over the model and around it (a fixed xorshift sequence).
pub(crate) fn points() -> Vec<(f64, f64)> {
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..10_000)
        .map(|_| (-5.0 + 95.0 * next(), -5.0 + 60.0 * next()))
        .collect()
}
