//! Area spline benchmarks: point evaluation (value, gradient, Hessian) and exact raster
//! evaluation of a 130-vertex blob on `[−1, 1]²`, the issue's anchor (`d = 1`, `h = 0.03`,
//! i.e. Li–Tian `n = 2`, `δ = 0.015`) plus `d = 2, 3` with the same `h`.
//!
//! Threads: the raster path uses rayon's global pool; run once with `RAYON_NUM_THREADS=1`
//! and once with `RAYON_NUM_THREADS=2` (the benchmark ids carry the thread count):
//!
//! ```text
//! RAYON_NUM_THREADS=1 cargo bench -p neusoga-benches --bench areaspline
//! RAYON_NUM_THREADS=2 cargo bench -p neusoga-benches --bench areaspline -- raster
//! ```

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::Point2;
use neusoga_areaspline::{AreaSpline, Field, Grid, Kernel};
use std::hint::black_box;
use std::time::Duration;

/// The anchor shape: a smooth star-like blob of 130 vertices inside `[−1, 1]²`, positive
/// orientation.
fn blob(n: usize) -> Vec<Point2<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = 0.62
                + 0.18 * (3.0 * t).sin()
                + 0.08 * (5.0 * t + 1.0).cos()
                + 0.04 * (11.0 * t).sin();
            Point2::new(r * t.cos(), r * t.sin())
        })
        .collect()
}

/// Pixel centres of an `n × n` image covering `[−1, 1]²`.
fn grid(n: usize) -> Grid {
    let d = 2.0 / n as f64;
    Grid::new(-1.0 + 0.5 * d, -1.0 + 0.5 * d, d, d, n, n)
}

/// Process CPU time (user + system, all threads) from `/proc/self/stat`, in seconds; `None`
/// where unavailable. Used to report a load-independent cost next to criterion's wall times,
/// because the development box is shared.
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn threads() -> String {
    std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "all".into())
}

fn raster(c: &mut Criterion) {
    let th = threads();
    let mut g = c.benchmark_group("areaspline/raster");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    for d in 1..=3usize {
        let spline = AreaSpline::new(vec![blob(130)], Kernel::new(d, 0.03).unwrap()).unwrap();
        for n in [512usize, 1024] {
            let gr = grid(n);
            let (_, st) = spline.sample_with_stats(&gr).unwrap();
            eprintln!(
                "d={d} {n}²: {:.3} edges evaluated per pixel, {} row carries",
                st.edges_per_pixel(),
                st.row_carries
            );
            if let Some(c0) = cpu_seconds() {
                let t0 = std::time::Instant::now();
                let reps = if n == 1024 { 20 } else { 60 };
                for _ in 0..reps {
                    black_box(spline.sample(&gr).unwrap());
                }
                let wall = t0.elapsed().as_secs_f64() / reps as f64;
                if let Some(c1) = cpu_seconds() {
                    eprintln!(
                        "d={d} {n}² threads={th}: CPU {:.1} ms per call, wall {:.1} ms per call ({reps} calls)",
                        (c1 - c0) / reps as f64 * 1e3,
                        wall * 1e3
                    );
                }
            }
            g.bench_with_input(
                BenchmarkId::new(format!("d{d}_threads{th}"), format!("{n}x{n}")),
                &gr,
                |b, gr| b.iter(|| black_box(spline.sample(black_box(gr)).unwrap())),
            );
        }
    }
    g.finish();
}

fn points(c: &mut Criterion) {
    let mut g = c.benchmark_group("areaspline/point");
    g.sample_size(20).measurement_time(Duration::from_secs(2));
    // 1000 points spread over the blob's box (inside, near the boundary and outside)
    let pts: Vec<Point2<f64>> = (0..1000)
        .map(|i| {
            let a = (i as f64 * 0.618_033_988_75).fract();
            let b = (i as f64 * 0.754_877_666_25).fract();
            Point2::new(-1.0 + 2.0 * a, -1.0 + 2.0 * b)
        })
        .collect();
    for d in 1..=3usize {
        let spline = AreaSpline::new(vec![blob(130)], Kernel::new(d, 0.03).unwrap()).unwrap();
        g.bench_function(format!("value_d{d}_x1000"), |b| {
            b.iter(|| pts.iter().map(|&p| spline.value(black_box(p))).sum::<f64>())
        });
        g.bench_function(format!("value_gradient_d{d}_x1000"), |b| {
            b.iter(|| {
                pts.iter()
                    .map(|&p| spline.value(black_box(p)) + spline.gradient(black_box(p)).x)
                    .sum::<f64>()
            })
        });
        g.bench_function(format!("value_gradient_hessian_d{d}_x1000"), |b| {
            b.iter(|| {
                pts.iter()
                    .map(|&p| {
                        spline.value(black_box(p))
                            + spline.gradient(black_box(p)).x
                            + spline.hessian(black_box(p))[(0, 0)]
                    })
                    .sum::<f64>()
            })
        });
    }
    // Many small rings (a 64 × 64 lattice of squares, 16 384 edges): every row of the box
    // crosses ~128 edges, which a query must not visit one by one.
    let squares: Vec<Vec<Point2<f64>>> = (0..64 * 64)
        .map(|i| {
            let (x, y) = ((i % 64) as f64 * 8.0, (i / 64) as f64 * 8.0);
            vec![
                Point2::new(x, y),
                Point2::new(x + 4.0, y),
                Point2::new(x + 4.0, y + 4.0),
                Point2::new(x, y + 4.0),
            ]
        })
        .collect();
    let spline = AreaSpline::new(squares, Kernel::new(3, 1.0).unwrap()).unwrap();
    let pts: Vec<Point2<f64>> = pts
        .iter()
        .map(|p| Point2::new(256.0 + 256.0 * p.x, 256.0 + 256.0 * p.y))
        .collect();
    g.bench_function("value_gradient_d3_squares4096_x1000", |b| {
        b.iter(|| {
            pts.iter()
                .map(|&p| spline.value(black_box(p)) + spline.gradient(black_box(p)).x)
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(benches, raster, points);
criterion_main!(benches);
