//! How well each segmenter isolates objects, and what the partition keeps of the whole.
//!
//! Observations: for every image of `DATA/coco/COCO-MINI/instances_val2017.json` that is in
//! `DATA/coco/images/val2017` and has at least two non-crowd instances of ≥ 1 500 px, the union
//! of all its instances with the image attached (as `neusoga run ANN --image-id ID --image
//! DIR`). For each segmenter (identity, parts, and sam when built with `--features sam` and
//! `scripts/fetch-sam.sh`'s environment is set):
//!
//! * **recall** — the share of the ≥ 1 500 px instances whose best part (the part whose control
//!   polygons, sampled at the pixel centres, have the highest IoU with the instance's mask)
//!   reaches IoU ≥ 0.5; **mean IoU** — the mean of those best-part IoUs;
//! * **Betti kept** — observations whose model `{G ≥ 1/2}` has the observation's Betti numbers;
//!   **ΔIoU / ΔHausdorff** — the largest difference of the model's IoU and Hausdorff distance
//!   against the observation from the identity path's on the same observation;
//! * **time** — median wall time of `Pipeline::run`, and of stage P alone.
//!
//! Run: `cargo run --release -p neusoga-benches --features sam --example segmenters [-- DATA_DIR
//! [--instances] [--sam-cache DIR]]` (`--instances` also prints one line per instance and
//! segmenter; `--sam-cache` reuses SAM's image embeddings from that folder, so a second run
//! times a warm cache; `--oracle` adds SAM's answers to each instance's own box and innermost
//! point, the ceiling of any prompt strategy with this decoder). Skips with a message when the
//! data folder is absent. Results go to `docs/performance.md`.

use neusoga_benches::median;
use std::path::{Path, PathBuf};
use std::time::Instant;

use ndarray::Array2;
use neusoga_pipeline::metrics;
use neusoga_pipeline::observe::{self, CocoFile, CocoSelection, Instances, ObserveOptions};
use neusoga_pipeline::{Abstraction, Pipeline, PipelineOptions};

/// Smallest instance that is scored, px.
const MIN_INSTANCE: usize = 1500;

/// One observation: the union of an image's instances, and the instances scored.
struct Case {
    image_id: u64,
    obs: observe::Observation,
    instances: Vec<(u64, Array2<bool>)>,
}

/// One segmenter's result on one case.
struct Outcome {
    best: Vec<f64>,
    betti_kept: bool,
    iou: f64,
    hausdorff: f64,
    total_ms: f64,
    segmentation_ms: f64,
    parts: usize,
}

fn cases(data: &Path) -> Vec<Case> {
    let ann = data.join("coco/COCO-MINI/instances_val2017.json");
    let images = data.join("coco/images/val2017");
    let Ok(file) = CocoFile::open(&ann) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for img in &file.images {
        if img.file_name.is_empty() || !images.join(&img.file_name).is_file() {
            continue;
        }
        let instances: Vec<(u64, Array2<bool>)> = file
            .annotations
            .iter()
            .filter(|a| a.image_id == img.id && !a.iscrowd)
            .filter_map(|a| Some((a.id, file.mask(&ann, a).ok()?)))
            .filter(|(_, m)| m.iter().filter(|&&b| b).count() >= MIN_INSTANCE)
            .collect();
        if instances.len() < 2 {
            continue;
        }
        let opts = ObserveOptions {
            coco: CocoSelection::Image {
                image_id: img.id,
                category: None,
                instances: Instances::All,
            },
            image: Some(images.clone()),
            ..ObserveOptions::default()
        };
        if let Ok(mut obs) = observe::load(&ann, &opts) {
            if let Some(obs) = obs.pop() {
                out.push(Case {
                    image_id: img.id,
                    obs,
                    instances,
                });
            }
        }
    }
    out.sort_by_key(|c| c.image_id);
    out
}

fn score(case: &Case, a: &Abstraction, total_ms: f64) -> Outcome {
    let (rows, cols) = a.mask.dim();
    let part_masks: Vec<Array2<bool>> = a
        .part_rings
        .iter()
        .map(|rings| metrics::rings_mask(rings, rows, cols))
        .collect();
    let best = case
        .instances
        .iter()
        .map(|(_, inst)| {
            part_masks
                .iter()
                .map(|p| metrics::iou(p.view(), inst.view()))
                .fold(0.0, f64::max)
        })
        .collect();
    let m = a.metrics.as_ref().expect("metrics are on");
    Outcome {
        best,
        betti_kept: m.betti_model == m.betti_observation,
        iou: m.iou,
        hausdorff: m.distance.map_or(f64::INFINITY, |d| d.hausdorff),
        total_ms,
        segmentation_ms: a.timings.segmentation,
        parts: a.part_rings.len(),
    }
}

/// The segmenters to compare: name and pipeline.
fn pipelines(sam_cache: Option<PathBuf>) -> Vec<(&'static str, Pipeline)> {
    let options = PipelineOptions::default();
    let mut out = vec![
        ("identity", Pipeline::new(options.clone())),
        (
            "parts",
            Pipeline::new(options.clone())
                .with_segmenter(Box::new(neusoga_percept::PartSegmenter::default())),
        ),
    ];
    out.extend(sam_pipeline(options, sam_cache));
    out
}

/// SAM's pipeline, when the runtime and weights are there.
#[cfg(feature = "sam")]
fn sam_pipeline(
    options: PipelineOptions,
    sam_cache: Option<PathBuf>,
) -> Option<(&'static str, Pipeline)> {
    match neusoga_percept::SamSegmenter::from_env(neusoga_percept::SamOptions {
        cache: sam_cache,
        ..neusoga_percept::SamOptions::default()
    }) {
        Ok(sam) => Some(("sam", Pipeline::new(options).with_segmenter(Box::new(sam)))),
        Err(e) => {
            println!("sam skipped: {e}");
            None
        }
    }
}

/// SAM prompted with what only the annotation knows: each instance's box, and the box with the
/// instance's innermost pixel. Prints recall at IoU 0.5 and the mean IoU of those answers
/// against the instances: no prompt drawn from the union mask can do better on average.
#[cfg(feature = "sam")]
fn sam_oracle(cases: &[Case], sam_cache: Option<PathBuf>) {
    use neusoga_percept::sam::DecoderPrompt;
    let mut sam = match neusoga_percept::SamSegmenter::from_env(neusoga_percept::SamOptions {
        cache: sam_cache,
        ..neusoga_percept::SamOptions::default()
    }) {
        Ok(sam) => sam,
        Err(e) => return println!("sam oracle skipped: {e}"),
    };
    let (mut boxed, mut pointed) = (Vec::new(), Vec::new());
    for case in cases {
        let Some(image) = &case.obs.image else {
            continue;
        };
        let Ok(embedding) = sam.embed(image) else {
            continue;
        };
        for (_, inst) in &case.instances {
            let d = neusoga_pipeline::edt::distance_transform(inst.view());
            let mut inner = ((0, 0), f32::MIN);
            let mut b = [usize::MAX, usize::MAX, 0, 0];
            for ((r, c), &v) in inst.indexed_iter() {
                if v {
                    b = [b[0].min(c), b[1].min(r), b[2].max(c + 1), b[3].max(r + 1)];
                    if d[[r, c]] > inner.1 {
                        inner = ((r, c), d[[r, c]]);
                    }
                }
            }
            let bbox = Some(b.map(|x| x as f64));
            let point = [[inner.0 .1 as f64 + 0.5, inner.0 .0 as f64 + 0.5]];
            for (points, out) in [(&[][..], &mut boxed), (&point[..], &mut pointed)] {
                let prompt = DecoderPrompt {
                    positive: points,
                    negative: &[],
                    bbox,
                };
                if let Ok(p) = sam.decode_prompt(&embedding, &prompt) {
                    out.push(metrics::iou(p.mask.view(), inst.view()));
                }
            }
        }
    }
    for (name, v) in [("box", &boxed), ("box + innermost point", &pointed)] {
        let hit = v.iter().filter(|&&x| x >= 0.5).count();
        let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
        println!(
            "sam oracle ({name}): {hit} / {} at IoU ≥ 0.5, mean IoU {mean:.3}",
            v.len()
        );
    }
}

/// The SAM oracle: not built in.
#[cfg(not(feature = "sam"))]
fn sam_oracle(_cases: &[Case], _sam_cache: Option<PathBuf>) {
    println!("sam oracle skipped: build with --features sam");
}

/// SAM's pipeline: not built in.
#[cfg(not(feature = "sam"))]
fn sam_pipeline(
    _options: PipelineOptions,
    _sam_cache: Option<PathBuf>,
) -> Option<(&'static str, Pipeline)> {
    println!("sam skipped: build with --features sam");
    None
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let data = PathBuf::from(args.first().cloned().unwrap_or("../shared/data".into()));
    let per_instance = args.iter().any(|a| a == "--instances");
    let oracle = args.iter().any(|a| a == "--oracle");
    let sam_cache = args
        .iter()
        .position(|a| a == "--sam-cache")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from);
    if !data.is_dir() {
        println!("skipped: no data folder at {}", data.display());
        return;
    }
    let cases = cases(&data);
    let n_inst: usize = cases.iter().map(|c| c.instances.len()).sum();
    println!(
        "{} observations (COCO-MINI images with ≥ 2 instances of ≥ {MIN_INSTANCE} px), {n_inst} instances",
        cases.len()
    );
    let mut results: Vec<(&str, Vec<Option<Outcome>>)> = Vec::new();
    if oracle {
        sam_oracle(&cases, sam_cache.clone());
    }
    for (name, mut pipeline) in pipelines(sam_cache) {
        let outcomes = cases
            .iter()
            .map(|case| {
                let t = Instant::now();
                match pipeline.run(&case.obs) {
                    Ok(a) => Some(score(case, &a, t.elapsed().as_secs_f64() * 1e3)),
                    Err(e) => {
                        println!("{name} failed on image {}: {e}", case.image_id);
                        None
                    }
                }
            })
            .collect();
        results.push((name, outcomes));
    }
    println!();
    println!("| segmenter | instances matched at IoU ≥ 0.5 | mean best-part IoU | Betti numbers kept | max ΔIoU / ΔHausdorff vs identity | median parts | median time (stage P) |");
    println!("|---|---|---|---|---|---|---|");
    let identity = &results[0].1;
    for (name, outcomes) in &results {
        let ok: Vec<&Outcome> = outcomes.iter().flatten().collect();
        let best: Vec<f64> = ok.iter().flat_map(|o| o.best.iter().copied()).collect();
        let matched = best.iter().filter(|&&b| b >= 0.5).count();
        let mean = best.iter().sum::<f64>() / best.len().max(1) as f64;
        let kept = ok.iter().filter(|o| o.betti_kept).count();
        let (mut d_iou, mut d_h) = (0.0f64, 0.0f64);
        for (o, i) in outcomes.iter().zip(identity) {
            if let (Some(o), Some(i)) = (o, i) {
                d_iou = d_iou.max(i.iou - o.iou);
                d_h = d_h.max(o.hausdorff - i.hausdorff);
            }
        }
        println!(
            "| {name} | {matched} / {} ({:.0} %) | {mean:.3} | {kept} / {} | {d_iou:.4} / {d_h:.2} px | {:.0} | {:.0} ms ({:.0} ms) |",
            best.len(),
            100.0 * matched as f64 / best.len().max(1) as f64,
            outcomes.len(),
            median(ok.iter().map(|o| o.parts as f64).collect()),
            median(ok.iter().map(|o| o.total_ms).collect()),
            median(ok.iter().map(|o| o.segmentation_ms).collect()),
        );
    }
    if per_instance {
        println!();
        println!(
            "| image | {} |",
            results
                .iter()
                .map(|r| format!("{} IoU / Hausdorff / Betti", r.0))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        println!("|---|{}", "---|".repeat(results.len()));
        for (k, case) in cases.iter().enumerate() {
            let cells: Vec<String> = results
                .iter()
                .map(|(_, o)| {
                    o[k].as_ref().map_or("failed".into(), |o| {
                        format!(
                            "{:.4} / {:.2} / {}",
                            o.iou,
                            o.hausdorff,
                            if o.betti_kept { "kept" } else { "lost" }
                        )
                    })
                })
                .collect();
            println!("| {} | {} |", case.image_id, cells.join(" | "));
        }
        println!();
        println!(
            "| image | annotation | {} |",
            results.iter().map(|r| r.0).collect::<Vec<_>>().join(" | ")
        );
        println!("|---|---|{}", "---|".repeat(results.len()));
        for (k, case) in cases.iter().enumerate() {
            for (j, (ann, _)) in case.instances.iter().enumerate() {
                let cells: Vec<String> = results
                    .iter()
                    .map(|(_, o)| {
                        o[k].as_ref()
                            .map_or("failed".into(), |o| format!("{:.3}", o.best[j]))
                    })
                    .collect();
                println!("| {} | {ann} | {} |", case.image_id, cells.join(" | "));
            }
        }
    }
}
