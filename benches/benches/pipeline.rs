//! Pipeline benchmarks: a 1024² mask to a model (no artifacts, no metrics, no field raster:
//! `PipelineOptions { metrics: false, field: false, analysis: false }`), for a filled blob
//! and for thin strokes, plus a per-stage breakdown (medians of the pipeline's own timings,
//! printed before the criterion runs).
//!
//! Run: `cargo bench -p neusoga-benches --bench pipeline`.

use criterion::{criterion_group, criterion_main, Criterion};
use neusoga_benches::masks;
use neusoga_pipeline::observe::Observation;
use neusoga_pipeline::{Pipeline, PipelineOptions};

fn options() -> PipelineOptions {
    PipelineOptions {
        metrics: false,
        field: false,
        analysis: false,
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
        (
            "blob",
            Observation::from_mask(masks::wavy_blob(1024), "blob"),
        ),
        (
            "strokes",
            Observation::from_mask(masks::grid_strokes(1024), "strokes"),
        ),
        // the masks shared by every bench (`neusoga_benches::masks`, seed 1): 40 % blobs with
        // 115 rings, and 3-px random strokes (43 rings)
        (
            "shared_blob",
            Observation::from_mask(masks::blob(1024, 1024, 1), "shared_blob"),
        ),
        (
            "shared_thin",
            Observation::from_mask(masks::thin(1024, 1024, 1), "shared_thin"),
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
