//! The pipeline's speed goal checked against the potrace CLI on the same machine, in the same
//! minutes: "a 1024² mask to a model (no artifacts written) in no more than twice the time the
//! potrace CLI takes to trace the same bitmap".
//!
//! Shared virtual machines drift by 1.5–2× within minutes, so two timings taken a minute apart
//! say little about their ratio. This probe interleaves finely: in every round and for every
//! mask it times `K` runs of `potrace -s` on the mask's PBM (process start, reading and the
//! SVG written included, as a user runs it), then `K` runs of [`Pipeline::run`] with the
//! criterion benchmark's options (`PipelineOptions { metrics: false, field: false, analysis: false }`; the
//! previous [`neusoga_pipeline::Abstraction`] is dropped inside the timing), then `K` potrace
//! runs again, and takes the ratio of the pipeline's median to the mean of the two potrace
//! medians around it. The result per mask is the median of the per-round ratios, with their
//! range.
//!
//! Masks (1024², `neusoga_benches::masks`): the shared blob and thin strokes (seed 1) every
//! benchmark uses, whose potrace timings match the issue's own figures (filled blob, thin
//! strokes), and the pipeline benchmark's wavy blob and grid of strokes.
//!
//! Real masks as well, when the data folder is there (`../shared/data`, or the third argument):
//! every ModelNet40 file of `modelnet40/` projected in the view xy at 1024² (the CLI's
//! `--resolution 1024`), or with `VIEWS` = `all` in the views xy, xz, yz and (1,1,1) (the CLI's
//! `--view all`), one case each, summarised together after the table. With a fifth argument
//! `coco`, also every polygon annotation of `coco/COCO-MINI/instances_val2017.json` with an
//! area of at least 20 000 px², its polygons scaled so that their bounding box spans 90 % of a
//! 1024² canvas, centred, and rasterised ([`observe::rasterize_polygons`]): natural objects'
//! outlines at the goal's size, summarised apart.
//!
//! Run: `cargo run --release -p neusoga-benches --example speed_vs_potrace [-- ROUNDS [K [DATA
//! [VIEWS [coco]]]]]` (defaults 10 rounds, K = 9, DATA = `../shared/data`, VIEWS = `xy`; run
//! from the workspace root or `benches/`). Needs the `potrace` binary on `PATH` (Debian: `apt-get install
//! potrace`); without it the probe says so and exits. Not part of the tests: results go to
//! `docs/performance.md`.

use ndarray::Array2;
use neusoga_benches::masks;
use neusoga_pipeline::observe::{
    self, CocoFile, CocoSegmentation, Observation, ObserveOptions, View,
};
use neusoga_pipeline::{Pipeline, PipelineOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// Writes `mask` as a binary PBM (P4): one bit per pixel, most significant first, 1 = black =
/// foreground (potrace traces the black pixels), rows padded to whole bytes.
fn write_pbm(mask: &Array2<bool>, path: &Path) -> std::io::Result<()> {
    let (rows, cols) = mask.dim();
    let mut bytes = format!("P4\n{cols} {rows}\n").into_bytes();
    for row in mask.outer_iter() {
        let mut byte = 0u8;
        for (c, &v) in row.iter().enumerate() {
            byte |= u8::from(v) << (7 - c % 8);
            if c % 8 == 7 {
                bytes.push(byte);
                byte = 0;
            }
        }
        if cols % 8 != 0 {
            bytes.push(byte);
        }
    }
    std::fs::File::create(path)?.write_all(&bytes)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median wall time of `k` runs of `potrace -s PBM -o SVG`, in ms.
fn potrace_ms(pbm: &Path, svg: &Path, k: usize) -> Result<f64, String> {
    let mut times = Vec::with_capacity(k);
    for _ in 0..k {
        let t = Instant::now();
        let status = Command::new("potrace")
            .arg("-s")
            .arg(pbm)
            .arg("-o")
            .arg(svg)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .map_err(|e| format!("cannot run potrace: {e}"))?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        if !status.success() {
            return Err(format!("potrace failed on {}: {status}", pbm.display()));
        }
    }
    Ok(median(times))
}

/// Median wall time of `k` runs of the pipeline on `obs`, in ms.
fn pipeline_ms(p: &mut Pipeline, obs: &Observation, k: usize) -> Result<f64, String> {
    let mut last = None;
    let mut times = Vec::with_capacity(k);
    for _ in 0..k {
        let t = Instant::now();
        drop(last.take());
        last = Some(
            p.run(obs)
                .map_err(|e| format!("the pipeline failed on {}: {e}", obs.source))?,
        );
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    Ok(median(times))
}

/// Where a mask comes from (each kind is summarised apart).
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Synthetic,
    ModelNet,
    Coco,
}

struct Case {
    name: String,
    kind: Kind,
    obs: Observation,
    pbm: PathBuf,
    ratios: Vec<f64>,
    ours: Vec<f64>,
    potrace: Vec<f64>,
}

/// The command line: rounds, runs per timing, data folder, views, COCO or not.
struct Args {
    rounds: usize,
    k: usize,
    data: PathBuf,
    views: Vec<View>,
    coco: bool,
}

/// `ROUNDS [K [DATA [VIEWS [coco]]]]`; a bad argument exits 2 with one line.
fn parse_args() -> Args {
    let mut args = std::env::args().skip(1);
    let rounds: usize = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(10)
        .max(1);
    let k: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(9).max(1);
    let data = args.next().map(PathBuf::from).unwrap_or_else(|| {
        ["../shared/data", "../../shared/data"]
            .iter()
            .map(PathBuf::from)
            .find(|p| p.is_dir())
            .unwrap_or_else(|| PathBuf::from("../shared/data"))
    });
    let views_arg = args.next();
    let coco = match args.next().as_deref() {
        None => false,
        Some("coco") => true,
        Some(other) => {
            eprintln!("error: the fifth argument must be `coco`, not `{other}`");
            std::process::exit(2);
        }
    };
    let views = match views_arg.as_deref() {
        None | Some("xy") => vec![View::Xy],
        Some("all") => vec![
            View::Xy,
            View::Xz,
            View::Yz,
            View::Direction([1.0, 1.0, 1.0]),
        ],
        Some(other) => {
            eprintln!("error: views must be `xy` or `all`, not `{other}`");
            std::process::exit(2);
        }
    };
    Args {
        rounds,
        k,
        data,
        views,
        coco,
    }
}

/// The synthetic masks, then the real ones the data holds (said so when none).
fn inputs(args: &Args) -> Vec<(String, Kind, Array2<bool>)> {
    let mut inputs: Vec<(String, Kind, Array2<bool>)> = [
        ("shared blob", masks::blob(1024, 1024, 1)),
        ("shared thin", masks::thin(1024, 1024, 1)),
        ("wavy blob", masks::wavy_blob(1024)),
        ("grid strokes", masks::grid_strokes(1024)),
    ]
    .into_iter()
    .map(|(n, m)| (n.to_string(), Kind::Synthetic, m))
    .collect();
    let real = modelnet_1024(&args.data, &args.views);
    if real.is_empty() {
        println!(
            "no ModelNet40 files under {}: the real masks are skipped",
            args.data.display()
        );
    }
    inputs.extend(
        real.into_iter()
            .map(|o| (format!("{} {}", o.source, o.view), Kind::ModelNet, o.mask)),
    );
    if args.coco {
        let masks = coco_1024(&args.data);
        if masks.is_empty() {
            println!(
                "no COCO-MINI polygons under {}: skipped",
                args.data.display()
            );
        }
        inputs.extend(masks.into_iter().map(|(n, m)| (n, Kind::Coco, m)));
    }
    inputs
}

/// Each input's PBM written into `dir`, as a case without timings.
fn cases(inputs: Vec<(String, Kind, Array2<bool>)>, dir: &Path) -> Result<Vec<Case>, String> {
    let mut cases = Vec::new();
    for (i, (name, kind, mask)) in inputs.into_iter().enumerate() {
        let pbm = dir.join(format!("case{i}.pbm"));
        write_pbm(&mask, &pbm).map_err(|e| format!("cannot write {}: {e}", pbm.display()))?;
        cases.push(Case {
            obs: Observation::from_mask(mask, name.clone()),
            name,
            kind,
            pbm,
            ratios: Vec::new(),
            ours: Vec::new(),
            potrace: Vec::new(),
        });
    }
    Ok(cases)
}

/// The warm-up, then `rounds` rounds of potrace, the pipeline, potrace per case, printed.
fn time_rounds(cases: &mut [Case], args: &Args, svg: &Path) -> Result<(), String> {
    let (rounds, k) = (args.rounds, args.k);
    let mut p = Pipeline::new(PipelineOptions {
        metrics: false,
        field: false,
        analysis: false,
        ..PipelineOptions::default()
    });
    // warm-up: page cache, allocator, rayon's threads
    for c in cases.iter() {
        potrace_ms(&c.pbm, svg, 2)?;
        pipeline_ms(&mut p, &c.obs, 2)?;
    }
    println!("{rounds} rounds, {k} runs per timing; ms and ratio per round and mask:");
    for round in 1..=rounds {
        let mut line = format!("round {round:>2}:");
        let mut real_line = String::new();
        for c in cases.iter_mut() {
            let before = potrace_ms(&c.pbm, svg, k)?;
            let ours = pipeline_ms(&mut p, &c.obs, k)?;
            let after = potrace_ms(&c.pbm, svg, k)?;
            let pot = 0.5 * (before + after);
            c.ratios.push(ours / pot);
            c.ours.push(ours);
            c.potrace.push(pot);
            if c.kind != Kind::Synthetic {
                real_line.push_str(&format!(" {:.2}", ours / pot));
            } else {
                line.push_str(&format!(
                    "  {} {ours:.1}/{pot:.1} = {:.2}×",
                    c.name,
                    ours / pot
                ));
            }
        }
        println!("{line}");
        if !real_line.is_empty() {
            println!("          real masks, ratios:{real_line}");
        }
    }
    Ok(())
}

/// The table of every case: medians and ranges of both timings and of their ratio.
fn print_table(cases: &[Case]) {
    println!();
    println!("| 1024² mask | pipeline median (range), ms | potrace CLI median (range), ms | ratio median (range) | rounds ≤ 2× |");
    println!("|---|---|---|---|---|");
    for c in cases {
        let range = |v: &[f64]| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        };
        let (o0, o1) = range(&c.ours);
        let (p0, p1) = range(&c.potrace);
        let (r0, r1) = range(&c.ratios);
        let met = c.ratios.iter().filter(|&&r| r <= 2.0).count();
        println!(
            "| {} | {:.1} ({o0:.1}–{o1:.1}) | {:.1} ({p0:.1}–{p1:.1}) | {:.2}× ({r0:.2}–{r1:.2}×) | {met} of {} |",
            c.name,
            median(c.ours.clone()),
            median(c.potrace.clone()),
            median(c.ratios.clone()),
            c.ratios.len()
        );
    }
}

/// The summary of the real masks of each kind.
fn print_real(cases: &[Case]) {
    for (kind, what) in [
        (Kind::ModelNet, "ModelNet40 views at 1024²"),
        (Kind::Coco, "COCO-MINI polygons scaled into 1024²"),
    ] {
        let real: Vec<&Case> = cases.iter().filter(|c| c.kind == kind).collect();
        if real.is_empty() {
            continue;
        }
        let all: Vec<f64> = real.iter().flat_map(|c| c.ratios.iter().copied()).collect();
        let medians: Vec<f64> = real.iter().map(|c| median(c.ratios.clone())).collect();
        let worst = medians.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let met = all.iter().filter(|&&r| r <= 2.0).count();
        println!();
        println!(
            "real masks ({} {what}): ratio median {:.2}×, largest per-mask median {worst:.2}×, {met} of {} rounds ≤ 2×",
            real.len(),
            median(all.clone()),
            all.len()
        );
    }
}

fn main() {
    let args = parse_args();
    if Command::new("potrace")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_err()
    {
        println!("skipped: no `potrace` on PATH (Debian: apt-get install potrace)");
        return;
    }
    let dir = std::env::temp_dir().join(format!("neusoga-vs-potrace-{}", std::process::id()));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        std::process::exit(1);
    }
    let svg = dir.join("out.svg");
    let inputs = inputs(&args);
    let result = cases(inputs, &dir).and_then(|mut cases| {
        time_rounds(&mut cases, &args, &svg)?;
        Ok(cases)
    });
    let _ = std::fs::remove_dir_all(&dir);
    let cases = match result {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    print_table(&cases);
    print_real(&cases);
}

/// The polygon annotations of `data/coco/COCO-MINI/instances_val2017.json` with an area of at
/// least 20 000 px², each scaled (aspect kept) so that its bounding box spans 90 % of a 1024²
/// canvas, centred, and rasterised; none when the file is missing or unreadable (said so).
fn coco_1024(data: &Path) -> Vec<(String, Array2<bool>)> {
    const SIDE: f64 = 1024.0;
    let path = data.join("coco/COCO-MINI/instances_val2017.json");
    if !path.is_file() {
        return Vec::new();
    }
    let file = match CocoFile::open(&path) {
        Ok(f) => f,
        Err(e) => {
            println!("skipped {}: {e}", path.display());
            return Vec::new();
        }
    };
    let mut out = Vec::new();
    for a in &file.annotations {
        let CocoSegmentation::Polygons(polygons) = &a.segmentation else {
            continue;
        };
        if a.area < 20_000.0 {
            continue;
        }
        let (mut x0, mut y0) = (f64::INFINITY, f64::INFINITY);
        let (mut x1, mut y1) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for xy in polygons.iter().flat_map(|p| p.chunks_exact(2)) {
            (x0, x1) = (x0.min(xy[0]), x1.max(xy[0]));
            (y0, y1) = (y0.min(xy[1]), y1.max(xy[1]));
        }
        let extent = (x1 - x0).max(y1 - y0);
        if extent.is_nan() || extent <= 0.0 {
            continue;
        }
        let s = 0.9 * SIDE / extent;
        let (ox, oy) = (0.5 * (SIDE - s * (x1 - x0)), 0.5 * (SIDE - s * (y1 - y0)));
        let scaled: Vec<Vec<f64>> = polygons
            .iter()
            .map(|p| {
                p.chunks_exact(2)
                    .flat_map(|xy| [(xy[0] - x0) * s + ox, (xy[1] - y0) * s + oy])
                    .collect()
            })
            .collect();
        let name = format!("COCO annotation {}", a.id);
        out.push((name, observe::rasterize_polygons(&scaled, 1024, 1024)));
    }
    out
}

/// Every ModelNet40 file under `data/modelnet40/*/` in `views` at 1024² (sorted by path;
/// files that fail to load are skipped with a message).
fn modelnet_1024(data: &Path, views: &[View]) -> Vec<Observation> {
    let files = neusoga_benches::data::modelnet_files(data);
    let opts = ObserveOptions {
        resolution: 1024,
        views: views.to_vec(),
        ..ObserveOptions::default()
    };
    files
        .iter()
        .filter_map(|f| match observe::load(f, &opts) {
            Ok(o) => Some(o),
            Err(e) => {
                println!("skipped {}: {e}", f.display());
                None
            }
        })
        .flatten()
        .collect()
}
