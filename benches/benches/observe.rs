//! Observation-layer benchmarks: a 10 000-point cloud file to a 512² mask, and a 40 000-vertex
//! OFF file to a 1024² silhouette. Inputs are generated here (a torus-knot-like tube surface),
//! written to the system temp folder, and loaded through `observe::load` (parse + project +
//! rasterise or splat + EDT closing).

use std::f64::consts::TAU;
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use neusoga_pipeline::observe::{self, ObserveOptions, View};

/// A point on a tube of radius 0.25 around a (2,3) torus knot, at parameters (s, t) in [0,1)².
fn tube(s: f64, t: f64) -> [f64; 3] {
    let curve = |s: f64| {
        let a = TAU * s;
        let r = 1.0 + 0.4 * (3.0 * a).cos();
        [
            r * (2.0 * a).cos(),
            r * (2.0 * a).sin(),
            0.4 * (3.0 * a).sin(),
        ]
    };
    let c = curve(s);
    let d = curve(s + 1e-4);
    let tan = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
    let n = (tan[0] * tan[0] + tan[1] * tan[1] + tan[2] * tan[2]).sqrt();
    let tan = [tan[0] / n, tan[1] / n, tan[2] / n];
    // A normal frame from the z axis.
    let mut nx = [-tan[1], tan[0], 0.0];
    let l = (nx[0] * nx[0] + nx[1] * nx[1]).sqrt().max(1e-9);
    nx = [nx[0] / l, nx[1] / l, 0.0];
    let b = [
        tan[1] * nx[2] - tan[2] * nx[1],
        tan[2] * nx[0] - tan[0] * nx[2],
        tan[0] * nx[1] - tan[1] * nx[0],
    ];
    let (ct, st) = ((TAU * t).cos() * 0.25, (TAU * t).sin() * 0.25);
    [
        c[0] + ct * nx[0] + st * b[0],
        c[1] + ct * nx[1] + st * b[1],
        c[2] + ct * nx[2] + st * b[2],
    ]
}

fn write_inputs() -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("neusoga-observe-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // 10 000 points on the tube, ModelNet40 .txt layout (with dummy normals).
    let mut txt = String::new();
    let (ns, nt) = (400, 25);
    for i in 0..ns {
        for j in 0..nt {
            let p = tube(
                (i as f64 + 0.37 * (j % 3) as f64) / ns as f64,
                j as f64 / nt as f64,
            );
            writeln!(txt, "{:.6},{:.6},{:.6},0.0,0.0,1.0", p[0], p[1], p[2]).unwrap();
        }
    }
    let txt_path = dir.join("cloud.txt");
    std::fs::write(&txt_path, txt).unwrap();
    // A 40 000-vertex mesh of the same tube: 400 x 100 grid, quads as OFF polygons.
    let (ms, mt) = (400, 100);
    let mut off = format!("OFF\n{} {} 0\n", ms * mt, ms * mt);
    for i in 0..ms {
        for j in 0..mt {
            let p = tube(i as f64 / ms as f64, j as f64 / mt as f64);
            writeln!(off, "{:.6} {:.6} {:.6}", p[0], p[1], p[2]).unwrap();
        }
    }
    for i in 0..ms {
        for j in 0..mt {
            let a = i * mt + j;
            let b = i * mt + (j + 1) % mt;
            let c = ((i + 1) % ms) * mt + (j + 1) % mt;
            let d = ((i + 1) % ms) * mt + j;
            writeln!(off, "4 {a} {b} {c} {d}").unwrap();
        }
    }
    let off_path = dir.join("mesh.off");
    std::fs::write(&off_path, off).unwrap();
    (txt_path, off_path)
}

fn bench(c: &mut Criterion) {
    let (txt, off) = write_inputs();
    let cloud_opts = ObserveOptions {
        resolution: 512,
        views: vec![View::Xy],
        ..Default::default()
    };
    let mesh_opts = ObserveOptions {
        resolution: 1024,
        views: vec![View::Xy],
        ..Default::default()
    };
    let mut g = c.benchmark_group("observe");
    g.sample_size(20);
    g.bench_function("cloud_10k_txt_to_512", |b| {
        b.iter(|| black_box(observe::load(&txt, &cloud_opts).unwrap()))
    });
    g.bench_function("off_40k_vertices_to_1024", |b| {
        b.iter(|| black_box(observe::load(&off, &mesh_opts).unwrap()))
    });
    let pts = observe::load_points(&txt).unwrap();
    g.bench_function("cloud_10k_project_only_512", |b| {
        b.iter(|| {
            black_box(observe::project_points(&pts, &View::Xy, &cloud_opts, "bench").unwrap())
        })
    });
    let mesh = observe::load_mesh(&off).unwrap();
    g.bench_function("mesh_40k_project_only_1024", |b| {
        b.iter(|| black_box(observe::project_mesh(&mesh, &View::Xy, &mesh_opts, "bench").unwrap()))
    });
    g.finish();
    let _ = std::fs::remove_dir_all(txt.parent().unwrap());
}

criterion_group!(benches, bench);
criterion_main!(benches);
