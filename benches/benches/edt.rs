//! Benchmarks of `neusoga-edt`: `distance_transform_with` (f32 output) on the shared benchmark
//! masks (`neusoga_benches::masks`: blob ≈ 40 %, thin ≈ 3 %, thin complement ≈ 97 % foreground)
//! at 512², 1024², 2048², 4032² and 4096², once serial (`parallel: false`, one thread) and once
//! on rayon's global pool (`parallel: true`; the pool has `RAYON_NUM_THREADS` threads, default one
//! per core). Throughput is reported in elements = pixels per second (Melem/s = Mpx/s).
//!
//! Run: `cargo bench -p neusoga-benches --bench edt` (optionally with a filter such as `1024`).
//!
//! With `NEUSOGA_EDT_CPU_TIME=1` in the environment it skips criterion and prints a table instead:
//! per size and mask, the median (and minimum) CPU time of the calling thread for the serial
//! transform (Linux `/proc/thread-self/schedstat`; wall time where that is unreadable), and the
//! median wall time of the parallel one. CPU time is much less disturbed by other processes on a
//! shared machine than wall time; `benches/peers_edt.py` prints the same figures for the peers.

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use neusoga_benches::masks;
use neusoga_edt::{distance_transform_with, EdtOptions};
use std::hint::black_box;
use std::time::Duration;

/// A benchmark mask generator: `(rows, cols, seed) -> mask`.
type MaskGen = fn(usize, usize, u64) -> ndarray::Array2<bool>;

fn bench_edt(c: &mut Criterion) {
    let kinds: [(&str, MaskGen); 3] = [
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

/// CPU time of the calling thread in seconds, if the kernel exposes it.
fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn cpu_time_table() {
    let sizes: Vec<usize> = std::env::var("NEUSOGA_EDT_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|t| t.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![512, 1024, 2048, 4032, 4096]);
    let kinds: [(&str, MaskGen); 3] = [
        ("blob", masks::blob),
        ("thin", masks::thin),
        ("thin_complement", masks::thin_complement),
    ];
    let clock = if thread_cpu_seconds().is_some() {
        "thread CPU"
    } else {
        "wall"
    };
    println!("size  kind             serial {clock} ms (median / min)  Mpx/s   parallel wall ms (median)");
    for n in sizes {
        let reps = if n <= 1024 { 15 } else { 7 };
        for (name, make) in kinds {
            let mask = make(n, n, 2024);
            let serial = EdtOptions::default().with_parallel(false);
            let parallel = EdtOptions::default();
            // Batches of `inner` runs per sample, so that a sample lasts ≥ ~50 ms and the clock's
            // granularity (one scheduler tick on some kernels) does not matter.
            let t0 = std::time::Instant::now();
            let _ = black_box(distance_transform_with(mask.view(), &serial));
            let once = t0.elapsed().as_secs_f64();
            let inner = ((0.05 / once.max(1e-6)).ceil() as usize).clamp(1, 1000);
            let mut ser: Vec<f64> = (0..reps)
                .map(|_| {
                    let (c0, t0) = (thread_cpu_seconds(), std::time::Instant::now());
                    for _ in 0..inner {
                        let _ = black_box(distance_transform_with(black_box(mask.view()), &serial));
                    }
                    let total = match (c0, thread_cpu_seconds()) {
                        (Some(a), Some(b)) => (b - a) * 1e3,
                        _ => t0.elapsed().as_secs_f64() * 1e3,
                    };
                    total / inner as f64
                })
                .collect();
            let mut par: Vec<f64> = (0..reps)
                .map(|_| {
                    let t0 = std::time::Instant::now();
                    let _ = black_box(distance_transform_with(black_box(mask.view()), &parallel));
                    t0.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            let min = ser.iter().copied().fold(f64::INFINITY, f64::min);
            let med = median(&mut ser);
            println!(
                "{n:<5} {name:<16} {med:10.2} / {min:8.2}              {:8.1}   {:10.2}",
                (n * n) as f64 / med / 1e3,
                median(&mut par)
            );
        }
    }
}

criterion_group!(benches, bench_edt);

fn main() {
    if std::env::var_os("NEUSOGA_EDT_CPU_TIME").is_some() {
        cpu_time_table();
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
