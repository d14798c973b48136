//! neusoga-topo benchmarks on the shared benchmark masks (1024², 4096²): Betti numbers (one
//! scan), full labelling, plateau-aware local maxima, cores (labelling + maxima + suppression),
//! the whole extraction given the EDT, and the medial axis (1024² only).
//!
//! Run: `cargo bench -p neusoga-benches --bench topo`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use neusoga_benches::masks;
use neusoga_topo::{
    betti_numbers, cores, cores_with_labels, extract_with, label, local_maxima, medial_axis,
    Connectivity, MedialOptions, TopologyOptions,
};

/// Baseline with OpenCV's algorithm (`dilate` 3×3 + `compare` + `argwhere`), written plainly:
/// separable 3×3 maximum into a full raster, then the pixels equal to it and > 0. No plateau
/// handling, no suppression.
fn dilate_compare(e: &ndarray::Array2<f32>) -> Vec<[usize; 2]> {
    let (rows, cols) = e.dim();
    let src = e.as_slice().expect("standard layout");
    let mut h = vec![0f32; rows * cols];
    for r in 0..rows {
        let s = &src[r * cols..(r + 1) * cols];
        let o = &mut h[r * cols..(r + 1) * cols];
        for c in 0..cols {
            let a = if c > 0 { s[c - 1] } else { f32::MIN };
            let b = if c + 1 < cols { s[c + 1] } else { f32::MIN };
            o[c] = a.max(s[c]).max(b);
        }
    }
    let mut out = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            let mut m = h[r * cols + c];
            if r > 0 {
                m = m.max(h[(r - 1) * cols + c]);
            }
            if r + 1 < rows {
                m = m.max(h[(r + 1) * cols + c]);
            }
            let v = src[r * cols + c];
            if v > 0.0 && v == m {
                out.push([r, c]);
            }
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    type Gen = fn(usize, usize, u64) -> ndarray::Array2<bool>;
    let kinds: [(&str, Gen); 3] = [
        ("blob", masks::blob),
        ("thin", masks::thin),
        ("thin_complement", masks::thin_complement),
    ];
    let opts = TopologyOptions::default();
    for n in [1024usize, 4096] {
        let mut g = c.benchmark_group(format!("topo_{n}"));
        if n > 1024 {
            g.sample_size(10);
            g.measurement_time(Duration::from_secs(8));
        } else {
            g.sample_size(30);
            g.measurement_time(Duration::from_secs(4));
        }
        g.warm_up_time(Duration::from_secs(1));
        for (name, gen) in kinds {
            let m = gen(n, n, 7);
            let edt = neusoga_edt::distance_transform(m.view());
            g.bench_with_input(BenchmarkId::new("betti_numbers", name), &m, |b, m| {
                b.iter(|| black_box(betti_numbers(m.view(), Connectivity::Eight)))
            });
            g.bench_with_input(BenchmarkId::new("label", name), &m, |b, m| {
                b.iter(|| black_box(label(m.view(), Connectivity::Eight)))
            });
            g.bench_with_input(
                BenchmarkId::new("dilate_compare_baseline", name),
                &edt,
                |b, e| b.iter(|| black_box(dilate_compare(e))),
            );
            g.bench_with_input(BenchmarkId::new("local_maxima", name), &edt, |b, e| {
                b.iter(|| black_box(local_maxima(e.view(), 0.0)))
            });
            let lab = label(m.view(), Connectivity::Eight);
            g.bench_with_input(
                BenchmarkId::new("cores_given_labels", name),
                &(&m, &edt),
                |b, (m, e)| {
                    b.iter(|| black_box(cores_with_labels(m.view(), e.view(), &lab, &opts)))
                },
            );
            g.bench_with_input(BenchmarkId::new("cores", name), &(&m, &edt), |b, (m, e)| {
                b.iter(|| black_box(cores(m.view(), e.view(), &opts).map(|c| c.0.len())))
            });
            g.bench_with_input(
                BenchmarkId::new("extract", name),
                &(&m, &edt),
                |b, (m, e)| b.iter(|| black_box(extract_with(m.view(), e.view(), &opts))),
            );
            if n == 1024 {
                g.bench_with_input(
                    BenchmarkId::new("medial_axis", name),
                    &(&m, &edt),
                    |b, (m, e)| {
                        b.iter(|| {
                            black_box(medial_axis(m.view(), e.view(), &MedialOptions::default()))
                        })
                    },
                );
            }
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
