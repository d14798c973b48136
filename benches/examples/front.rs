//! The rate–distortion front: control points against fidelity as the error bound E sweeps,
//! next to the potrace CLI's polygons (`-a 0`) and curves (defaults), on the same real
//! observations scored by one metric code ([`neusoga_benches::fidelity`]).
//!
//! Observations: every ModelNet40 file of the data folder in the views xy, xz, yz and (1,1,1)
//! at 512², and the largest instance of every image of `coco/COCO-MINI/instances_val2017.json`
//! at native size. For each E of the sweep (and `--preset paper`) it prints the medians of the
//! points, IoU, Hausdorff and mean distance, the share of masks whose Betti numbers are kept,
//! and the masks whose point count grows from one E to the next larger one (the sweep must be
//! monotone: none).
//!
//! Run: `cargo run --release -p neusoga-benches --example front [-- DATA_DIR [CSV|- [E,E,…]]]`;
//! with CSV it writes one row per method and dataset there, which `benches/plot_front.py` draws
//! (`docs/front.png`); the last argument replaces the sweep (`-`: no CSV). Needs the `potrace` binary on `PATH` for the potrace rows; skips with a
//! message when the data folder is absent. Not part of the tests: results go to
//! `docs/performance.md`.

use neusoga_benches::fidelity::{self, coco_largest, modelnet, ours, Probe, Score};
use neusoga_benches::median;
use neusoga_pipeline::{PipelineOptions, Preset};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The error bounds swept by default, px.
const SWEEP: [f64; 9] = [0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0, 5.6];

/// One method's scores over a dataset (`None`: the run failed).
struct Row {
    label: String,
    scores: Vec<Option<Score>>,
}

impl Row {
    fn medians(&self) -> (f64, f64, f64, f64, f64, usize) {
        let ok: Vec<&Score> = self.scores.iter().flatten().collect();
        let m = |f: fn(&Score) -> f64| median(ok.iter().map(|s| f(s)).collect());
        let kept = ok.iter().filter(|s| s.betti_kept).count();
        (
            m(|s| s.points as f64),
            m(|s| s.iou),
            m(|s| s.hausdorff),
            m(|s| s.mean),
            100.0 * kept as f64 / self.scores.len().max(1) as f64,
            self.scores.len() - ok.len(),
        )
    }
}

/// The masks (indices) whose point count at `next` exceeds that at `prev`, with both counts.
fn growth(prev: &Row, next: &Row) -> Vec<(usize, usize, usize)> {
    prev.scores
        .iter()
        .zip(&next.scores)
        .enumerate()
        .filter_map(|(k, (a, b))| match (a, b) {
            (Some(a), Some(b)) if b.points > a.points => Some((k, a.points, b.points)),
            _ => None,
        })
        .collect()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let data = PathBuf::from(args.next().unwrap_or("../shared/data".into()));
    let csv_path = args
        .next()
        .map(PathBuf::from)
        .filter(|p| p != Path::new("-"));
    let sweep_e: Vec<f64> = match args.next() {
        Some(list) => list
            .split(',')
            .map(|e| {
                e.trim()
                    .parse()
                    .expect("the sweep: comma-separated numbers")
            })
            .collect(),
        None => SWEEP.to_vec(),
    };
    let Some(probe) = Probe::new(&data, "front") else {
        return;
    };
    let (potrace, tmp) = (probe.potrace, &probe.dir);
    let mut csv = String::from("dataset,method,e,points,iou,hausdorff,mean,betti_kept_pct\n");
    for (name, observations) in [
        ("ModelNet40 512²", modelnet(&data, 512)),
        ("COCO-MINI largest instances", coco_largest(&data)),
    ] {
        let sweep: Vec<Row> = sweep_e
            .iter()
            .map(|&e| Row {
                label: format!("neusoga E = {e}"),
                scores: observations
                    .iter()
                    .map(|o| ours(o, &PipelineOptions::default().with_max_error(e)))
                    .collect(),
            })
            .collect();
        let mut others = vec![Row {
            label: "neusoga --preset paper".into(),
            scores: observations
                .iter()
                .map(|o| {
                    let paper = PipelineOptions {
                        preset: Preset::Paper,
                        ..PipelineOptions::default()
                    };
                    ours(o, &paper)
                })
                .collect(),
        }];
        if potrace {
            for (label, a) in [
                ("potrace -a 0 (polygons)", &["-a", "0"][..]),
                ("potrace (defaults, Bézier)", &[][..]),
            ] {
                others.push(Row {
                    label: label.into(),
                    scores: observations
                        .iter()
                        .map(|o| fidelity::potrace(o, tmp, a))
                        .collect(),
                });
            }
        }
        println!("\n{name}: {} observations", observations.len());
        println!("| method | points | IoU | Hausdorff px | mean px | Betti kept | failed | grew from the previous E |");
        println!("|---|---|---|---|---|---|---|---|");
        let mut grown = Vec::new();
        for (k, row) in sweep.iter().chain(&others).enumerate() {
            let (p, iou, h, mean, kept, failed) = row.medians();
            let grew = if k > 0 && k < sweep.len() {
                let g = growth(&sweep[k - 1], row);
                let count = g.len().to_string();
                grown.extend(
                    g.into_iter()
                        .map(|(m, a, b)| (m, sweep_e[k - 1], sweep_e[k], a, b)),
                );
                count
            } else {
                "–".into()
            };
            println!(
                "| {} | {p:.0} | {iou:.4} | {h:.2} | {mean:.3} | {kept:.0} % | {failed} | {grew} |",
                row.label
            );
            let e = sweep_e.get(k).map_or(String::new(), |e| e.to_string());
            let _ = writeln!(
                csv,
                "\"{name}\",\"{}\",{e},{p},{iou},{h},{mean},{kept}",
                row.label
            );
        }
        for (m, e0, e1, a, b) in grown {
            let o = &observations[m];
            println!(
                "grew: {} {} E {e0} → {e1}: {a} → {b} points",
                o.source, o.view
            );
        }
    }
    if let Some(path) = csv_path {
        std::fs::write(&path, csv).expect("writing the CSV");
        println!("\nwrote {}", path.display());
    }
}
