//! Fidelity probes: the pipeline and the potrace CLI on the same observations, rasterised back
//! and scored by one metric code (`neusoga_pipeline::metrics`, pixel-centre rule), as the
//! examples `fidelity` and `front` print them.

use nalgebra::Point2;
use ndarray::Array2;
use neusoga_pipeline::metrics;
use neusoga_pipeline::observe::{
    self, CocoSelection, Instances, Observation, ObserveOptions, View,
};
use neusoga_pipeline::{Pipeline, PipelineOptions};
use neusoga_topo::{betti_numbers, Connectivity};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One method's result on one observation.
#[derive(Clone, Copy, Debug)]
pub struct Score {
    /// IoU of the observation with the output rasterised at the pixel centres.
    pub iou: f64,
    /// Symmetric Hausdorff distance between the observation's boundary and the curve, px.
    pub hausdorff: f64,
    /// Mean distance from the observation's boundary to the curve, px.
    pub mean: f64,
    /// Control points: polygon vertices (potrace: corners, with the collinear edge
    /// mid-points of its output dropped; Bézier output: every stored coordinate pair).
    pub points: usize,
    /// Whether the raster has the observation's Betti numbers (8-connected).
    pub betti_kept: bool,
}

/// The pipeline with `options` on `obs` (`None` when it fails).
pub fn ours(obs: &Observation, options: &PipelineOptions) -> Option<Score> {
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

/// What a probe needs besides its observations: a scratch folder (removed on drop) and
/// whether potrace runs.
#[derive(Debug)]
pub struct Probe {
    /// The scratch folder for potrace's input.
    pub dir: PathBuf,
    /// Whether the `potrace` binary runs ([`have_potrace`]).
    pub potrace: bool,
}

impl Probe {
    /// The probe `name` on the data folder `data`; `None`, with the reason printed, when the
    /// folder is absent. Prints when potrace's rows will be skipped.
    pub fn new(data: &Path, name: &str) -> Option<Probe> {
        if !data.is_dir() {
            println!(
                "skipped: no data folder at {} (pass one as the first argument)",
                data.display()
            );
            return None;
        }
        let potrace = have_potrace();
        if !potrace {
            println!("potrace is not on PATH: its rows are skipped");
        }
        let dir = std::env::temp_dir().join(format!("neusoga-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temporary folder");
        Some(Probe { dir, potrace })
    }
}

impl Drop for Probe {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Whether the `potrace` binary runs.
pub fn have_potrace() -> bool {
    Command::new("potrace").arg("--version").output().is_ok()
}

/// `mask` as a plain PBM (1 = black = object).
pub fn write_pbm(mask: &Array2<bool>, path: &Path) -> std::io::Result<()> {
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

/// The rings of potrace's GeoJSON output, in y-down pixel coordinates, without the repeated
/// closing point.
pub fn geojson_rings(text: &str, rows: usize) -> Option<Vec<Vec<Point2<f64>>>> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    let mut rings = Vec::new();
    let mut push_polygon = |poly: &serde_json::Value| -> Option<()> {
        for ring in poly.as_array()? {
            let mut pts: Vec<Point2<f64>> = ring
                .as_array()?
                .iter()
                .filter_map(|p| {
                    let p = p.as_array()?;
                    Some(Point2::new(p[0].as_f64()?, rows as f64 - p[1].as_f64()?))
                })
                .collect();
            if pts.len() > 1 && pts.first() == pts.last() {
                pts.pop();
            }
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
pub fn svg_points(svg: &str) -> usize {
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

/// The vertices of polygons: their points less those collinear with both neighbours.
pub fn polygon_vertices(rings: &[Vec<Point2<f64>>]) -> usize {
    rings
        .iter()
        .map(|r| {
            let n = r.len();
            (0..n)
                .filter(|&i| {
                    let (a, b, c) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
                    let cross = (b - a).perp(&(c - b));
                    cross.abs() > 1e-9 * (b - a).norm() * (c - b).norm()
                })
                .count()
        })
        .sum()
}

/// potrace (CLI) with `args` (e.g. `["-a", "0"]` for polygons) on `obs`, `dir` a scratch
/// folder. Polygons (`-a 0`) count their vertices, curves every stored coordinate pair.
pub fn potrace(obs: &Observation, dir: &Path, args: &[&str]) -> Option<Score> {
    let (rows, cols) = obs.mask.dim();
    let pbm = dir.join("in.pbm");
    write_pbm(&obs.mask, &pbm).ok()?;
    let run = |extra: &[&str]| {
        Command::new("potrace")
            .args(args)
            .args(extra)
            .arg(&pbm)
            .output()
            .ok()
            .filter(|o| o.status.success())
    };
    let geo = run(&["-b", "geojson", "-u", "100", "-o", "-"])?;
    let rings = geojson_rings(&String::from_utf8_lossy(&geo.stdout), rows)?;
    let polygons = args
        .windows(2)
        .any(|w| w[0] == "-a" && w[1].parse() == Ok(0.0));
    let points = if polygons {
        polygon_vertices(&rings)
    } else {
        let svg = run(&["-s", "-q", "-o", "-"])?;
        svg_points(&String::from_utf8_lossy(&svg.stdout))
    };
    let raster = neusoga_areaspline::rings_mask(&rings, rows, cols);
    let d = metrics::curve_distance(obs.mask.view(), &rings);
    let conn = Connectivity::Eight;
    Some(Score {
        iou: metrics::iou(obs.mask.view(), raster.view()),
        hausdorff: d.hausdorff,
        mean: d.mean,
        points,
        betti_kept: betti_numbers(raster.view(), conn) == betti_numbers(obs.mask.view(), conn),
    })
}

/// Every ModelNet40 file of `data` in the views xy, xz, yz and (1,1,1) at `resolution`².
pub fn modelnet(data: &Path, resolution: usize) -> Vec<Observation> {
    let files = crate::data::modelnet_files(data);
    let opts = ObserveOptions {
        resolution,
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

/// The largest instance of every image of `data/coco/COCO-MINI/instances_val2017.json`, at
/// native size (empty when the file is absent).
pub fn coco_largest(data: &Path) -> Vec<Observation> {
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
