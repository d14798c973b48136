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
    betti_numbers, cores, extract_with, label, local_maxima, medial_axis, Connectivity,
    MedialOptions, TopologyOptions,
};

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
            g.bench_with_input(BenchmarkId::new("local_maxima", name), &edt, |b, e| {
                b.iter(|| black_box(local_maxima(e.view(), 0.0)))
            });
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
