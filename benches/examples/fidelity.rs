//! Fidelity of the pipeline against potrace on the same real observations, measured the same
//! way: IoU of the mask with the method's output rasterised at the pixel centres, symmetric
//! Hausdorff and mean distance (px) from the observation's boundary (pixel crack edges) to the
//! method's curve (`neusoga_pipeline::metrics::curve_distance` for both), Betti numbers kept,
//! and stored points.
//!
//! Observations: every ModelNet40 file of `../shared/data/modelnet40` in the views xy, xz, yz
//! and (1,1,1) at 512², and the largest instance of every image of
//! `../shared/data/coco/COCO-MINI/instances_val2017.json` at native size.
//!
//! Methods: the error-bounded default (E = 1 px), `--preset paper`, the paper preset with a
//! coarser Douglas–Peucker tolerance (to compare at a given control-point count), and the
//! potrace CLI with its defaults (turdsize 2, alphamax 1, opticurve): its curves come from
//! `-b geojson -u 100` (flattened Béziers, y up), its stored points from the SVG path of
//! `-s -q` (every coordinate pair: one per move or line, three per Bézier).
//!
//! Run: `cargo run --release -p neusoga-benches --example fidelity [-- DATA_DIR]` (needs the
//! `potrace` binary on `PATH` for the potrace rows; skips with a message when the data folder
//! is absent). Not part of the tests: results go to `docs/performance.md`.

use neusoga_benches::fidelity::{self, coco_largest, modelnet, ours, Probe, Score};
use neusoga_benches::median;
use neusoga_pipeline::observe::Observation;
use neusoga_pipeline::{Pipeline, PipelineOptions, Preset};
use std::path::PathBuf;

/// The scores of one method on one dataset.
#[derive(Default)]
struct Column {
    scores: Vec<Score>,
    failures: usize,
}

impl Column {
    fn row(&self, name: &str) -> String {
        let s = &self.scores;
        let f = |g: fn(&Score) -> f64| s.iter().map(g).collect::<Vec<f64>>();
        let min = f(|x| x.iou).into_iter().fold(f64::INFINITY, f64::min);
        let hmax = f(|x| x.hausdorff).into_iter().fold(0.0, f64::max);
        format!(
            "| {name} | {} | {:.4} (min {:.3}) | {:.2} (max {:.1}) | {:.2} | {:.0} | {}/{} |",
            s.len(),
            median(f(|x| x.iou)),
            min,
            median(f(|x| x.hausdorff)),
            hmax,
            median(f(|x| x.mean)),
            median(f(|x| x.points as f64)),
            s.iter().filter(|x| x.betti_kept).count(),
            s.len() + self.failures,
        )
    }
}

/// The paper preset with Douglas–Peucker tolerance `dp` px (σ's scaled as the preset does).
fn paper_with_dp(obs: &Observation, dp: f64) -> Option<Score> {
    let base = PipelineOptions {
        preset: Preset::Paper,
        ..PipelineOptions::default()
    };
    let (rows, cols) = obs.mask.dim();
    let mut g = Pipeline::new(base.clone()).parameters(rows, cols).geometry;
    g.dp_tolerance = dp;
    ours(
        obs,
        &PipelineOptions {
            geometry: Some(g),
            ..base
        },
    )
}

fn main() {
    let data = PathBuf::from(std::env::args().nth(1).unwrap_or("../shared/data".into()));
    let Some(probe) = Probe::new(&data, "fidelity") else {
        return;
    };
    let (have_potrace, tmp) = (probe.potrace, &probe.dir);
    let default = PipelineOptions::default();
    let paper = PipelineOptions {
        preset: Preset::Paper,
        ..PipelineOptions::default()
    };
    for (name, observations) in [
        ("ModelNet40 512²", modelnet(&data, 512)),
        ("COCO-MINI", coco_largest(&data)),
    ] {
        let mut cols: Vec<(String, Column)> = Vec::new();
        let mut add = |label: &str, k: usize, s: Option<Score>| {
            if cols.len() <= k {
                cols.push((label.to_string(), Column::default()));
            }
            match s {
                Some(s) => cols[k].1.scores.push(s),
                None => cols[k].1.failures += 1,
            }
        };
        for obs in &observations {
            add("error-bounded E = 1 (default)", 0, ours(obs, &default));
            add("--preset paper", 1, ours(obs, &paper));
            add("paper, DP 1.6 px", 2, paper_with_dp(obs, 1.6));
            for (k, e) in [0.5, 0.6, 0.75].into_iter().enumerate() {
                let o = PipelineOptions {
                    max_error: e,
                    ..PipelineOptions::default()
                };
                add(&format!("error-bounded E = {e}"), 3 + k, ours(obs, &o));
            }
            if have_potrace {
                add(
                    "potrace 1.16 CLI, defaults",
                    6,
                    fidelity::potrace(obs, tmp, &[]),
                );
            }
        }
        println!("\n{name}: {} observations", observations.len());
        println!("| method | n | IoU median | Hausdorff px median | mean px | points median | Betti kept |");
        println!("|---|---|---|---|---|---|---|");
        for (label, c) in &cols {
            println!("{}", c.row(label));
        }
    }
}
