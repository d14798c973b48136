//! Benchmarks of `neusoga-edt`: `distance_transform_with` (f32 output) on the shared benchmark
//! masks (`neusoga_benches::masks`: blob ≈ 40 %, thin ≈ 3 %, thin complement ≈ 97 % foreground)
//! at 512², 1024², 2048², 4032² and 4096², once serial (`parallel: false`, one thread) and once
//! on rayon's global pool (`parallel: true`; the pool has `RAYON_NUM_THREADS` threads, default one
//! per core). Throughput is reported in elements = pixels per second (Melem/s = Mpx/s).
//!
//! Run: `cargo bench -p neusoga-benches --bench edt` (optionally with a filter such as `1024`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use neusoga_benches::masks;
use neusoga_edt::{distance_transform_with, EdtOptions};
use std::hint::black_box;
use std::time::Duration;

fn bench_edt(c: &mut Criterion) {
    let kinds: [(&str, fn(usize, usize, u64) -> ndarray::Array2<bool>); 3] = [
        ("blob", masks::blob),
        ("thin", masks::thin),
        ("thin_complement", masks::thin_complement),
    ];
    for n in [512usize, 1024, 2048, 4032, 4096] {
        let mut group = c.benchmark_group(format!("edt/{n}"));
        group.throughput(Throughput::Elements((n * n) as u64));
        if n >= 2048 {
            group.sample_size(10);
            group.warm_up_time(Duration::from_millis(500));
            group.measurement_time(Duration::from_secs(4));
        } else {
            group.sample_size(20);
            group.measurement_time(Duration::from_secs(2));
        }
        for (name, make) in kinds {
            let mask = make(n, n, 2024);
            for (mode, parallel) in [("serial", false), ("parallel", true)] {
                let opts = EdtOptions::default().with_parallel(parallel);
                group.bench_with_input(BenchmarkId::new(name, mode), &mask, |b, m| {
                    b.iter(|| distance_transform_with(black_box(m.view()), &opts))
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, bench_edt);
criterion_main!(benches);
