//! Pipeline benchmarks: a 1024² mask to a model (no artifacts, no metrics, no field raster:
//! `PipelineOptions { metrics: false, field: false }`), for a filled blob
//! and for thin strokes, plus a per-stage breakdown (medians of the pipeline's own timings,
//! printed before the criterion runs).
//!
//! Run: `cargo bench -p neusoga-benches --bench pipeline`.

use criterion::{criterion_group, criterion_main, Criterion};
use ndarray::Array2;
use neusoga_pipeline::observe::{Frame, Observation};
use neusoga_pipeline::{Pipeline, PipelineOptions};

fn observation(mask: Array2<bool>, name: &str) -> Observation {
    Observation {
        mask,
        image: None,
        frame: Frame::identity(),
        source: name.into(),
        view: "image".into(),
        input_points: 0,
    }
}

/// A filled blob: a disc with a wavy boundary and two holes.
fn blob(n: usize) -> Array2<bool> {
    let c = n as f64 / 2.0;
    Array2::from_shape_fn((n, n), |(r, col)| {
        let (x, y) = (col as f64 + 0.5 - c, r as f64 + 0.5 - c);
        let a = y.atan2(x);
        let rad = (x * x + y * y).sqrt();
        let edge = 0.38 * n as f64 * (1.0 + 0.08 * (5.0 * a).sin() + 0.03 * (13.0 * a).cos());
        let h1 = ((x - 0.12 * n as f64).powi(2) + y * y).sqrt() < 0.06 * n as f64;
        let h2 =
            ((x + 0.15 * n as f64).powi(2) + (y - 0.1 * n as f64).powi(2)).sqrt() < 0.04 * n as f64;
        rad < edge && !h1 && !h2
    })
}

/// Thin strokes: a grid of 3-px lines and some diagonals.
fn strokes(n: usize) -> Array2<bool> {
    Array2::from_shape_fn((n, n), |(r, c)| {
        let m = 0.1 * n as f64;
        let (x, y) = (c as f64, r as f64);
        let inside = x > m && y > m && x < n as f64 - m && y < n as f64 - m;
        inside && (r % 64 < 3 || c % 64 < 3 || ((r + c) % 181) < 3 || ((r + 2 * n - c) % 233) < 3)
    })
}

fn options() -> PipelineOptions {
    PipelineOptions {
        metrics: false,
        field: false,
        ..PipelineOptions::default()
    }
}

fn breakdown(name: &str, obs: &Observation) {
    let mut p = Pipeline::new(options());
    let mut rows: Vec<[f64; 6]> = Vec::new();
    for _ in 0..15 {
        let a = p.run(obs).expect("pipeline");
        let t = a.timings;
        rows.push([
            t.edt,
            t.topology,
            t.segmentation,
            t.geometry,
            t.symbol,
            t.total,
        ]);
    }
    let med = |k: usize| {
        let mut v: Vec<f64> = rows.iter().map(|r| r[k]).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    eprintln!(
        "pipeline/{name} 1024² per-stage medians (ms): edt {:.2}, topology {:.2}, segmentation {:.2}, geometry {:.2}, symbol {:.2}, total {:.2}",
        med(0),
        med(1),
        med(2),
        med(3),
        med(4),
        med(5)
    );
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("blob", observation(blob(1024), "blob")),
        ("strokes", observation(strokes(1024), "strokes")),
        // the masks shared by every bench (`neusoga_benches::masks`, seed 1): 40 % blobs with
        // 115 rings, and 3-px random strokes (43 rings)
        (
            "shared_blob",
            observation(neusoga_benches::masks::blob(1024, 1024, 1), "shared_blob"),
        ),
        (
            "shared_thin",
            observation(neusoga_benches::masks::thin(1024, 1024, 1), "shared_thin"),
        ),
    ];
    for (name, obs) in &cases {
        breakdown(name, obs);
    }
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(20);
    for (name, obs) in &cases {
        g.bench_function(format!("{name}_1024_mask_to_model"), |b| {
            let mut p = Pipeline::new(options());
            b.iter(|| p.run(obs).expect("pipeline"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
