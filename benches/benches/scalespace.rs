//! Benchmarks of neusoga-scalespace: tracing, smoothing, fusion, Douglas–Peucker and the whole
//! mask → control polygon step, on the shared synthetic masks.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use neusoga_benches::curves::wobbly;
use neusoga_benches::masks::{blob, thin};
use neusoga_scalespace::{
    abstract_mask, abstract_partition, fuse, resample_closed, simplify_closed,
    smooth_closed_direct, smooth_closed_fft, trace, FusionOptions, GeometryOptions, TraceOptions,
};

fn bench_trace(c: &mut Criterion) {
    let mut g = c.benchmark_group("scalespace/trace");
    for n in [1024usize, 4096] {
        for (name, m) in [("blob", blob(n, n, 1)), ("thin", thin(n, n, 1))] {
            let rings = trace(m.view(), &TraceOptions::default());
            let pts: usize = rings.iter().map(|r| r.points.len()).sum();
            eprintln!("{name} {n}²: {} rings, {pts} contour points", rings.len());
            g.bench_with_input(BenchmarkId::new(name, n), &m, |b, m| {
                b.iter(|| trace(black_box(m.view()), &TraceOptions::default()))
            });
        }
    }
    g.finish();
}

fn bench_smooth(c: &mut Criterion) {
    let ring = wobbly(10_000);
    let mut g = c.benchmark_group("scalespace/smooth_10k");
    for sigma in [1.0, 6.0, 30.0] {
        g.bench_with_input(BenchmarkId::new("direct", sigma), &sigma, |b, &s| {
            b.iter(|| smooth_closed_direct(black_box(&ring), s))
        });
        g.bench_with_input(BenchmarkId::new("fft", sigma), &sigma, |b, &s| {
            b.iter(|| smooth_closed_fft(black_box(&ring), s))
        });
    }
    g.bench_function("fuse_default", |b| {
        b.iter(|| fuse(black_box(&ring), &FusionOptions::default()))
    });
    g.finish();
}

fn bench_dp(c: &mut Criterion) {
    let mut g = c.benchmark_group("scalespace/dp_10k");
    let ring = wobbly(10_000);
    for tol in [0.8, 2.0] {
        g.bench_with_input(BenchmarkId::new("wobbly", tol), &tol, |b, &t| {
            b.iter(|| simplify_closed(black_box(&ring), t))
        });
    }
    // the longest traced contour of the 1024² blob, resampled to 10 000 points
    let m = blob(1024, 1024, 1);
    let rings = trace(m.view(), &TraceOptions::default());
    if let Some(longest) = rings.iter().max_by_key(|r| r.points.len()) {
        let len = neusoga_scalespace::ring_length(&longest.points, true);
        if let Ok(r) = resample_closed(&longest.points, len / 10_000.0) {
            g.bench_function("blob_contour_0.8", |b| {
                b.iter(|| simplify_closed(black_box(&r), 0.8))
            });
        }
    }
    g.finish();
}

fn bench_abstract(c: &mut Criterion) {
    let mut g = c.benchmark_group("scalespace/abstract_mask");
    g.sample_size(20);
    for (name, m) in [("blob", blob(1024, 1024, 1)), ("thin", thin(1024, 1024, 1))] {
        let opts = GeometryOptions::default();
        if let Ok(geo) = abstract_mask(m.view(), &opts) {
            eprintln!(
                "{name} 1024²: {} rings, {} control vertices, max deviation {:.3} px",
                geo.rings.len(),
                geo.control_vertices(),
                geo.max_deviation()
            );
        }
        g.bench_with_input(BenchmarkId::new(name, 1024), &m, |b, m| {
            b.iter(|| abstract_mask(black_box(m.view()), &opts))
        });
        let plain = GeometryOptions {
            prevent_crossings: false,
            ..Default::default()
        };
        g.bench_with_input(
            BenchmarkId::new(format!("{name}_no_crossing_checks"), 1024),
            &m,
            |b, m| b.iter(|| abstract_mask(black_box(m.view()), &plain)),
        );
    }
    // a 4-part partition of the blob (quadrants)
    let m = blob(1024, 1024, 1);
    let labels = ndarray::Array2::from_shape_fn(m.dim(), |(r, c)| {
        if m[[r, c]] {
            1 + (r >= 512) as u32 * 2 + (c >= 512) as u32
        } else {
            0
        }
    });
    g.bench_function("partition_blob_4_parts", |b| {
        b.iter(|| abstract_partition(black_box(labels.view()), &GeometryOptions::default()))
    });
    g.finish();
}

criterion_group!(benches, bench_trace, bench_smooth, bench_dp, bench_abstract);
criterion_main!(benches);
