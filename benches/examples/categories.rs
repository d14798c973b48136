//! Leave-one-out nearest-neighbour category accuracy on the shared ModelNet40 views, from the
//! symbolic descriptors of the analysis against Hu's moments of the raw masks (OpenCV's
//! definition: `cv2.moments(mask, binaryImage=True)` → `cv2.HuMoments`, pixel `(r, c)` at
//! `(x, y) = (c, r)`), both as `−sign(h)·log₁₀|h|` with each component scaled by its standard
//! deviation over the collection (`neusoga_reason::index`).
//!
//! Run: `cargo run --release -p neusoga-benches --example categories -- ../shared/data [RES]`
//! (views xy, xz, yz, (1,1,1) of every file in `modelnet40/*/`, at `RES` px, default 512).

use neusoga_pipeline::observe::{load, ObserveOptions, View};
use neusoga_pipeline::reason::{hu_invariants, index, Descriptor, Moments, MAX_ORDER};
use neusoga_pipeline::{Pipeline, PipelineOptions};
use std::path::PathBuf;

/// Hu's invariants of a mask's pixels, as OpenCV computes them.
fn pixel_hu(mask: &ndarray::Array2<bool>) -> [f64; 7] {
    let (mut n, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for ((r, c), &v) in mask.indexed_iter() {
        if v {
            n += 1.0;
            sx += c as f64;
            sy += r as f64;
        }
    }
    let (cx, cy) = (sx / n, sy / n);
    let mut t = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
    for ((r, c), &v) in mask.indexed_iter() {
        if v {
            let (x, y) = (c as f64 - cx, r as f64 - cy);
            for (p, row) in t.iter_mut().enumerate() {
                for (q, m) in row.iter_mut().enumerate().take(MAX_ORDER + 1 - p) {
                    *m += x.powi(p as i32) * y.powi(q as i32);
                }
            }
        }
    }
    hu_invariants(&Moments::from_table(nalgebra::Point2::new(cx, cy), t))
}

/// The share of items whose nearest other has the same category.
fn loo_accuracy(descriptors: &[Descriptor], categories: &[String]) -> (usize, usize) {
    let idx = index(descriptors, 1);
    let hits = idx
        .neighbours
        .iter()
        .enumerate()
        .filter(|(i, nb)| {
            nb.first()
                .is_some_and(|n| categories[n.index] == categories[*i])
        })
        .count();
    (hits, descriptors.len())
}

fn main() {
    let mut args = std::env::args().skip(1);
    let data = PathBuf::from(args.next().unwrap_or_else(|| "../shared/data".into()));
    let res: usize = args.next().map_or(512, |s| s.parse().expect("RES"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(data.join("modelnet40"))
        .expect("modelnet40 folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .flat_map(|d| {
            std::fs::read_dir(d)
                .unwrap()
                .filter_map(|e| e.ok().map(|e| e.path()))
        })
        .collect();
    files.sort();
    let views = View::parse("xy;xz;yz;1,1,1").unwrap();
    let opts = ObserveOptions::default()
        .with_views(views)
        .with_resolution(res);
    let (mut ours, mut ours_hu, mut raw, mut cats) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for f in &files {
        let cat = f
            .parent()
            .unwrap()
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        for obs in load(f, &opts).expect("observation") {
            let a = Pipeline::new(PipelineOptions::default())
                .run(&obs)
                .expect("pipeline");
            let d = Descriptor::of(a.analysis.as_ref().expect("analysis"));
            ours.push(d);
            let mut hu_only = d;
            hu_only.0[7] = 0.0;
            hu_only.0[8] = 0.0;
            ours_hu.push(hu_only);
            let h = pixel_hu(&obs.mask);
            let mut b = [0.0; 9];
            for k in 0..7 {
                b[k] = neusoga_pipeline::reason::compare::log_hu(h[k]);
            }
            raw.push(Descriptor(b));
            cats.push(cat.clone());
        }
    }
    let report = |name: &str, d: &[Descriptor]| {
        let (hit, n) = loo_accuracy(d, &cats);
        println!(
            "{name:<52} {hit:>3} / {n} = {:.1} %",
            100.0 * hit as f64 / n as f64
        );
    };
    println!(
        "{} views of {} files at {res}²; leave-one-out 1-NN category accuracy:",
        cats.len(),
        files.len()
    );
    report(
        "symbolic descriptor (log Hu of G, elongation, compactness)",
        &ours,
    );
    report("log Hu of G alone", &ours_hu);
    report("log Hu of the raw masks (OpenCV's definition)", &raw);
}
