//! The analysis (neusoga-reason) against the pipeline that feeds it, at 1024²: the share of
//! `timings.analysis` in a default run (printed), then criterion figures of
//! `analyze_sampled` on the run's own raster and boundary and of `analyze` from the model
//! alone.
//!
//! Run: `cargo bench -p neusoga-benches --bench reason`.

use criterion::{criterion_group, criterion_main, Criterion};
use neusoga_benches::masks;
use neusoga_pipeline::areaspline::Grid;
use neusoga_pipeline::observe::Observation;
use neusoga_pipeline::reason::{analyze, analyze_sampled, AnalysisOptions};
use neusoga_pipeline::{Pipeline, PipelineOptions};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("wavy_blob", masks::wavy_blob(1024)),
        ("shared_blob", masks::blob(1024, 1024, 1)),
    ];
    let mut g = c.benchmark_group("reason");
    g.sample_size(20);
    for (name, mask) in cases {
        let obs = Observation::from_mask(mask, name);
        let mut p = Pipeline::new(PipelineOptions::default());
        let runs: Vec<_> = (0..9).map(|_| p.run(&obs).expect("pipeline")).collect();
        let share = median(runs.iter().map(|a| a.timings.analysis).collect());
        let total = median(runs.iter().map(|a| a.timings.total).collect());
        eprintln!(
            "reason/{name} 1024²: analysis {share:.2} ms of a {total:.1} ms run ({:.1} %)",
            100.0 * share / total
        );
        let a = &runs[0];
        let (rows, cols) = a.mask.dim();
        let grid = Grid::pixel_centers(cols, rows);
        g.bench_function(format!("{name}_1024_analyze_sampled"), |b| {
            b.iter(|| {
                analyze_sampled(
                    &a.model,
                    &a.field,
                    &grid,
                    &a.boundary,
                    &AnalysisOptions::DEFAULT,
                )
                .expect("analysis")
            })
        });
        g.bench_function(format!("{name}_1024_analyze_model_alone"), |b| {
            b.iter(|| analyze(&a.model, &AnalysisOptions::DEFAULT).expect("analysis"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
