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

use nalgebra::Point2;
use ndarray::Array2;
use neusoga_benches::median;
use neusoga_pipeline::metrics;
use neusoga_pipeline::observe::{
    self, CocoSelection, Instances, Observation, ObserveOptions, View,
};
use neusoga_pipeline::{Pipeline, PipelineOptions, Preset};
use neusoga_topo::{betti_numbers, Connectivity};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One method's result on one observation.
#[derive(Clone, Copy)]
struct Score {
    iou: f64,
    hausdorff: f64,
    mean: f64,
    points: usize,
    betti_kept: bool,
}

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

/// The pipeline with `options` on `obs`.
fn ours(obs: &Observation, options: &PipelineOptions) -> Option<Score> {
    let mut p = Pipeline::new(options.clone());
    let a = p.run(obs).ok()?;
    let m = a.metrics?;
    Some(Score {
        iou: m.iou,
        hausdorff: m.distance.map_or(f64::INFINITY, |d| d.hausdorff),
        mean: m.distance.map_or(f64::INFINITY, |d| d.mean),
        points: m.control_points,
        betti_kept: m.betti_model == m.betti_observation,
    })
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

/// `mask` as a plain PBM (1 = black = object).
fn write_pbm(mask: &Array2<bool>, path: &Path) -> std::io::Result<()> {
    let (rows, cols) = mask.dim();
    let mut s = format!("P1\n{cols} {rows}\n");
    for r in 0..rows {
        for c in 0..cols {
            s.push(if mask[[r, c]] { '1' } else { '0' });
            s.push(if c + 1 == cols { '\n' } else { ' ' });
        }
    }
    std::fs::write(path, s)
}

/// The rings of potrace's GeoJSON output, in y-down pixel coordinates.
fn geojson_rings(text: &str, rows: usize) -> Option<Vec<Vec<Point2<f64>>>> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    let mut rings = Vec::new();
    let mut push_polygon = |poly: &serde_json::Value| -> Option<()> {
        for ring in poly.as_array()? {
            let pts: Vec<Point2<f64>> = ring
                .as_array()?
                .iter()
                .filter_map(|p| {
                    let p = p.as_array()?;
                    Some(Point2::new(p[0].as_f64()?, rows as f64 - p[1].as_f64()?))
                })
                .collect();
            if pts.len() >= 3 {
                rings.push(pts);
            }
        }
        Some(())
    };
    for f in v["features"].as_array()? {
        let g = &f["geometry"];
        match g["type"].as_str()? {
            "Polygon" => push_polygon(&g["coordinates"])?,
            "MultiPolygon" => {
                for poly in g["coordinates"].as_array()? {
                    push_polygon(poly)?;
                }
            }
            _ => {}
        }
    }
    Some(rings)
}

/// Coordinate pairs in the path data of potrace's SVG output.
fn svg_points(svg: &str) -> usize {
    let mut n = 0;
    for part in svg.split(" d=\"").skip(1) {
        let d = part.split('"').next().unwrap_or("");
        n += d
            .split(|c: char| c.is_ascii_alphabetic() || c.is_whitespace())
            .filter(|t| !t.is_empty())
            .count();
    }
    n / 2
}

/// potrace (CLI, defaults) on `obs`.
fn potrace(obs: &Observation, dir: &Path) -> Option<Score> {
    let (rows, cols) = obs.mask.dim();
    let pbm = dir.join("in.pbm");
    write_pbm(&obs.mask, &pbm).ok()?;
    let geo = Command::new("potrace")
        .args(["-b", "geojson", "-u", "100", "-o", "-"])
        .arg(&pbm)
        .output()
        .ok()?;
    let svg = Command::new("potrace")
        .args(["-s", "-q", "-o", "-"])
        .arg(&pbm)
        .output()
        .ok()?;
    if !geo.status.success() || !svg.status.success() {
        return None;
    }
    let rings = geojson_rings(&String::from_utf8_lossy(&geo.stdout), rows)?;
    let raster = neusoga_areaspline::rings_mask(&rings, rows, cols);
    let d = metrics::curve_distance(obs.mask.view(), &rings);
    let conn = Connectivity::Eight;
    Some(Score {
        iou: metrics::iou(obs.mask.view(), raster.view()),
        hausdorff: d.hausdorff,
        mean: d.mean,
        points: svg_points(&String::from_utf8_lossy(&svg.stdout)),
        betti_kept: betti_numbers(raster.view(), conn) == betti_numbers(obs.mask.view(), conn),
    })
}

fn modelnet(data: &Path) -> Vec<Observation> {
    let files = neusoga_benches::data::modelnet_files(data);
    let opts = ObserveOptions {
        resolution: 512,
        views: vec![
            View::Xy,
            View::Xz,
            View::Yz,
            View::Direction([1.0, 1.0, 1.0]),
        ],
        ..ObserveOptions::default()
    };
    files
        .iter()
        .filter_map(|f| observe::load(f, &opts).ok())
        .flatten()
        .collect()
}

fn coco(data: &Path) -> Vec<Observation> {
    let path = data.join("coco/COCO-MINI/instances_val2017.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    let mut ids: Vec<u64> = v["images"]
        .as_array()
        .map(|a| a.iter().filter_map(|i| i["id"].as_u64()).collect())
        .unwrap_or_default();
    ids.sort_unstable();
    ids.iter()
        .filter_map(|&image_id| {
            let opts = ObserveOptions {
                coco: CocoSelection::Image {
                    image_id,
                    category: None,
                    instances: Instances::Largest,
                },
                ..ObserveOptions::default()
            };
            observe::load(&path, &opts).ok()
        })
        .flatten()
        .collect()
}

fn main() {
    let data = PathBuf::from(std::env::args().nth(1).unwrap_or("../shared/data".into()));
    if !data.is_dir() {
        println!(
            "skipped: no data folder at {} (pass one as the first argument)",
            data.display()
        );
        return;
    }
    let have_potrace = Command::new("potrace").arg("--version").output().is_ok();
    if !have_potrace {
        println!("potrace is not on PATH: its rows are skipped");
    }
    let tmp = std::env::temp_dir().join(format!("neusoga-fidelity-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temporary folder");
    let default = PipelineOptions::default();
    let paper = PipelineOptions {
        preset: Preset::Paper,
        ..PipelineOptions::default()
    };
    for (name, observations) in [
        ("ModelNet40 512²", modelnet(&data)),
        ("COCO-MINI", coco(&data)),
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
                add("potrace 1.16 CLI, defaults", 6, potrace(obs, &tmp));
            }
        }
        println!("\n{name}: {} observations", observations.len());
        println!("| method | n | IoU median | Hausdorff px median | mean px | points median | Betti kept |");
        println!("|---|---|---|---|---|---|---|");
        for (label, c) in &cols {
            println!("{}", c.row(label));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}
