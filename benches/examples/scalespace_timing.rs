//! Quick median timings of the geometry stage on the shared benchmark masks (the same generators
//! as `cargo bench -p neusoga-benches --bench scalespace`).
//! Run with `cargo run --release -p neusoga-benches --example scalespace_timing`.

use std::time::Instant;

use neusoga_benches::curves::wobbly;
use neusoga_benches::masks::{blob, thin};
use neusoga_scalespace::{
    abstract_mask, fuse, resample_closed, simplify_closed, smooth_closed_direct, smooth_closed_fft,
    trace, FusionOptions, GeometryOptions, TraceOptions,
};

fn median_ms<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut v: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let opts = GeometryOptions::default();
    // `timing profile-trace` / `timing profile-abstract`: a long loop of one step, for `perf`.
    if let Some(what) = std::env::args().nth(1) {
        let m = blob(1024, 1024, 1);
        let t = thin(1024, 1024, 1);
        for _ in 0..400 {
            for mask in [&m, &t] {
                if what == "profile-trace" {
                    std::hint::black_box(trace(mask.view(), &TraceOptions::default()));
                } else {
                    std::hint::black_box(abstract_mask(mask.view(), &opts).ok());
                }
            }
        }
        return;
    }
    for n in [1024usize, 4096] {
        for (name, m) in [("blob", blob(n, n, 1)), ("thin", thin(n, n, 1))] {
            let rings = trace(m.view(), &TraceOptions::default());
            let pts: usize = rings.iter().map(|r| r.points.len()).sum();
            let reps = if n > 2000 { 11 } else { 41 };
            let t = median_ms(reps, || trace(m.view(), &TraceOptions::default()));
            println!(
                "trace {name} {n}²: {t:.3} ms ({} rings, {pts} points)",
                rings.len()
            );
            if n == 1024 {
                let g = abstract_mask(m.view(), &opts).unwrap_or_else(|e| panic!("{e}"));
                let t = median_ms(15, || abstract_mask(m.view(), &opts));
                let plain = GeometryOptions {
                    prevent_crossings: false,
                    ..opts
                };
                let tp = median_ms(15, || abstract_mask(m.view(), &plain));
                println!(
                    "abstract_mask {name} {n}²: {t:.3} ms (without crossing checks {tp:.3} ms): {} rings, {} control vertices, max dev {:.3} px (contour {:.3} px)",
                    g.rings.len(),
                    g.control_vertices(),
                    g.max_deviation(),
                    g.reports.iter().map(|r| r.max_deviation_contour).fold(0.0, f64::max)
                );
            }
        }
    }
    let ring = wobbly(10_000);
    for sigma in [1.0, 6.0, 30.0] {
        let d = median_ms(41, || smooth_closed_direct(&ring, sigma));
        let f = median_ms(41, || smooth_closed_fft(&ring, sigma));
        println!("smooth 10k σ={sigma}: direct {d:.3} ms, fft {f:.3} ms");
    }
    println!(
        "fuse 10k default: {:.3} ms",
        median_ms(41, || fuse(&ring, &FusionOptions::default()))
    );
    for tol in [0.8, 2.0] {
        println!(
            "dp 10k wobbly tol {tol}: {:.3} ms",
            median_ms(41, || simplify_closed(&ring, tol))
        );
    }
    let m = blob(1024, 1024, 1);
    let rings = trace(m.view(), &TraceOptions::default());
    if let Some(longest) = rings.iter().max_by_key(|r| r.points.len()) {
        let len = neusoga_scalespace::ring_length(&longest.points, true);
        if let Ok(r) = resample_closed(&longest.points, len / 10_000.0) {
            println!(
                "dp 10k blob contour tol 0.8: {:.3} ms",
                median_ms(41, || simplify_closed(&r, 0.8))
            );
        }
    }
}
