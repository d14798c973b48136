//! The `neusoga` subcommands (`run`, `eval`, `batch`, `demo`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use neusoga_areaspline::Grid;
use rayon::prelude::*;

use crate::artifacts::{self, ArtifactError};
use crate::cli::{
    AnalyzeArgs, BatchArgs, Cli, Command, CompareArgs, CompositionKind, DemoArgs, EvalArgs,
    ExportArgs, IndexArgs, LanguageKind, ObserveArgs, PipelineArgs, PresetKind, RunArgs,
    SegmenterKind, ViewArgs,
};
use crate::demo;
use crate::observe::{
    self, CocoSelection, Format, Instances, Observation, ObserveOptions, PointOptions, View,
};
use crate::outdir::OutputDir;
use crate::output::{OutputOptions, Report, RunFiles};
use crate::pipeline::{
    short_number, Abstraction, Overlap, Pipeline, PipelineError, PipelineOptions, Preset,
};
use neusoga_areaspline::Model;
use neusoga_percept::PerceptError;

/// A command failure, classified for the exit code.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input (exit code 2): bad arguments, unreadable or invalid input files.
    #[error("{0}")]
    BadInput(String),
    /// Runtime failure (exit code 1): a stage failed, a file could not be written.
    #[error("{0}")]
    Runtime(String),
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::BadInput(_) => 2,
            CliError::Runtime(_) => 1,
        }
    }
}

impl From<ArtifactError> for CliError {
    fn from(e: ArtifactError) -> Self {
        match e {
            ArtifactError::NotOutputFolder { .. } => CliError::BadInput(e.to_string()),
            _ => CliError::Runtime(e.to_string()),
        }
    }
}

/// `s` displayed on one line: every run of whitespace (line breaks included) made one space.
pub fn one_line(s: impl std::fmt::Display) -> String {
    s.to_string()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// Run a parsed command line.
pub fn execute(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(a) => run(&a),
        Command::Eval(a) => eval(&a),
        Command::Analyze(a) => analyze(&a),
        Command::Export(a) => export(&a),
        Command::Compare(a) => compare(&a),
        Command::Index(a) => index(&a),
        Command::Batch(a) => batch(&a),
        Command::View(a) => view(&a),
        Command::Demo(a) => demo_cmd(&a),
    }
}

/// Observation options from the command line.
pub fn observe_options(a: &ObserveArgs) -> Result<ObserveOptions, CliError> {
    // the canvas within the pixel budget: 8192² = MAX_PIXELS
    let largest = (observe::MAX_PIXELS as f64).sqrt() as usize;
    if a.resolution < 8 || a.resolution > largest {
        return Err(CliError::BadInput(format!(
            "invalid --resolution {}: expected 8 to {largest} (a canvas of at most {} pixels)",
            a.resolution,
            observe::MAX_PIXELS
        )));
    }
    let views = View::parse(&a.view).map_err(|e| CliError::BadInput(one_line(e)))?;
    let format = match a.format.as_deref() {
        None => None,
        Some(f) => Some(match f.to_ascii_lowercase().as_str() {
            "mask" | "image" => Format::MaskImage,
            "txt" | "modelnet" => Format::ModelNetTxt,
            "xyz" => Format::Xyz,
            "ply" => Format::Ply,
            "off" => Format::Off,
            "obj" => Format::Obj,
            "coco" | "json" => Format::Coco,
            other => {
                return Err(CliError::BadInput(format!(
                    "invalid --format {other:?}: expected mask, txt, xyz, ply, off, obj or coco"
                )))
            }
        }),
    };
    let coco = match (a.ann_id, a.image_id, &a.category) {
        (Some(id), None, None) => CocoSelection::Annotation(id),
        (None, Some(image_id), cat) => CocoSelection::Image {
            image_id,
            category: cat.clone(),
            instances: Instances::All,
        },
        (None, None, Some(name)) => CocoSelection::Category {
            name: name.clone(),
            limit: a.limit,
        },
        (None, None, None) => CocoSelection::None,
        _ => {
            return Err(CliError::BadInput(
                "--ann-id cannot be combined with --image-id or --category".into(),
            ))
        }
    };
    Ok(ObserveOptions {
        resolution: a.resolution,
        views,
        threshold: a.threshold,
        invert: a.invert,
        image: a.image.clone(),
        format,
        coco,
        points: PointOptions {
            trim: a.trim,
            ..PointOptions::DEFAULT
        },
        ..ObserveOptions::default()
    })
}

/// Pipeline options from the command line.
pub fn pipeline_options(a: &PipelineArgs) -> Result<PipelineOptions, CliError> {
    let o = PipelineOptions {
        preset: match a.preset {
            PresetKind::Default => Preset::ErrorBounded,
            PresetKind::Paper => Preset::Paper,
        },
        max_error: a.max_error,
        degree: a.degree,
        radius: a.radius,
        betti_check: !a.no_betti_check,
        max_rings: a.max_rings,
        overlap: match a.composition {
            CompositionKind::Sum => Overlap::Partition,
            CompositionKind::SmoothUnion => Overlap::SmoothUnion,
            CompositionKind::RUnion => Overlap::RUnion,
        },
        ..PipelineOptions::default()
    };
    o.validate().map_err(|e| CliError::BadInput(one_line(e)))?;
    Ok(o)
}

/// A pipeline for the command line's segmenter choice.
pub fn build_pipeline(a: &PipelineArgs) -> Result<Pipeline, CliError> {
    let opts = pipeline_options(a)?;
    let p = Pipeline::new(opts);
    Ok(match a.segmenter {
        SegmenterKind::Identity => p,
        SegmenterKind::Parts => {
            p.with_segmenter(Box::new(neusoga_percept::PartSegmenter::default()))
        }
        SegmenterKind::Sam => p.with_segmenter(sam_segmenter(a)?),
    })
}

#[cfg(feature = "sam")]
fn sam_segmenter(a: &PipelineArgs) -> Result<Box<dyn neusoga_percept::Segmenter + Send>, CliError> {
    use neusoga_percept::{SamOptions, SamSegmenter};
    let env = |v: &str| std::env::var_os(v).map(PathBuf::from);
    let enc = a.sam_encoder.clone().or_else(|| env("NEUSOGA_SAM_ENCODER"));
    let dec = a.sam_decoder.clone().or_else(|| env("NEUSOGA_SAM_DECODER"));
    let (Some(enc), Some(dec)) = (enc, dec) else {
        return Err(CliError::BadInput(
            "--segmenter sam needs --sam-encoder FILE and --sam-decoder FILE (or $NEUSOGA_SAM_ENCODER and $NEUSOGA_SAM_DECODER)".into(),
        ));
    };
    let options = SamOptions {
        cache: a.sam_cache.clone(),
        max_prompts: a.sam_max_prompts,
        max_points: a.sam_max_points,
        runtime_log: a.verbose,
        ..SamOptions::default()
    };
    let s = SamSegmenter::from_files(&enc, &dec, options)
        .map_err(|e| CliError::BadInput(one_line(e)))?;
    Ok(Box::new(s))
}

#[cfg(not(feature = "sam"))]
fn sam_segmenter(
    _a: &PipelineArgs,
) -> Result<Box<dyn neusoga_percept::Segmenter + Send>, CliError> {
    Err(CliError::BadInput(
        "--segmenter sam is not available: this neusoga was built without the `sam` feature (rebuild with --features sam)".into(),
    ))
}

/// Load observations, classifying errors as bad input.
pub fn load(input: &Path, opts: &ObserveOptions) -> Result<Vec<Observation>, CliError> {
    let obs = observe::load(input, opts).map_err(|e| CliError::BadInput(one_line(e)))?;
    if obs.is_empty() {
        return Err(CliError::BadInput(format!(
            "{}: no observation selected",
            input.display()
        )));
    }
    Ok(obs)
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Runs the pipeline on one observation; a failure is bad input or a runtime error as for the
/// command line, its message prefixed with the observation's source and view.
pub fn run_one(pipeline: &mut Pipeline, o: &Observation) -> Result<Abstraction, CliError> {
    pipeline.run(o).map_err(|e| {
        let msg = format!("{} ({}): {}", o.source, o.view, one_line(&e));
        match e {
            PipelineError::EmptyObservation { .. }
            | PipelineError::EmptyModel { .. }
            | PipelineError::TooManyRings { .. }
            | PipelineError::Geometry(neusoga_scalespace::GeomError::TooManyRings { .. })
            | PipelineError::Segmentation(
                PerceptError::TooManyPrompts { .. }
                | PerceptError::TooManyPoints { .. }
                | PerceptError::ElongatedImage { .. },
            )
            | PipelineError::InvalidOption { .. } => CliError::BadInput(msg),
            _ => CliError::Runtime(msg),
        }
    })
}

/// [`run_one`], then the observation's files rendered (nothing is written).
pub fn process_one(
    pipeline: &mut Pipeline,
    o: &Observation,
    out: OutputOptions,
) -> Result<RunFiles, CliError> {
    let a = run_one(pipeline, o)?;
    Ok(RunFiles::build(o, &a, out)?)
}

/// Run the pipeline on each observation and render the files (nothing is written).
fn process(
    pipeline: &mut Pipeline,
    observations: &[Observation],
    out: OutputOptions,
) -> Result<Vec<(Observation, RunFiles)>, CliError> {
    observations
        .iter()
        .map(|o| Ok((o.clone(), process_one(pipeline, o, out)?)))
        .collect()
}

/// The folder name of each observation of one input: its view, sanitised, repeats numbered
/// (`coco`, `coco-1`, …).
pub fn folder_names(observations: &[Observation]) -> Vec<String> {
    // Repeated names (COCO categories give several observations of one "view") are numbered.
    numbered(observations.iter().map(|o| sanitize(&o.view)).collect())
}

fn summary_line(r: &Report) -> String {
    format!(
        "{:<40} {:>8} iou {:.4}  hausdorff {:>6}  mean {:>6}  betti {}/{} -> {}/{}  parts {}  points {}  {:.1} ms",
        truncate(&r.input, 40),
        r.view,
        r.iou,
        r.hausdorff.map(|h| format!("{h:.2}")).unwrap_or_else(|| "-".into()),
        r.mean_distance.map(|h| format!("{h:.2}")).unwrap_or_else(|| "-".into()),
        r.betti_observation.b0,
        r.betti_observation.b1,
        r.betti_model.b0,
        r.betti_model.b1,
        r.parts,
        r.control_points,
        r.timings_ms.total
    )
}

fn truncate(s: &str, n: usize) -> String {
    let c: Vec<char> = s.chars().collect();
    if c.len() <= n {
        s.to_string()
    } else {
        let tail: String = c[c.len() - (n - 1)..].iter().collect();
        format!("…{tail}")
    }
}

/// Adds to each observation the options of the command line that do not apply to `input`.
pub fn note_ignored_options(
    observations: &mut [Observation],
    o: &ObserveArgs,
    p: &PipelineArgs,
    input: &Path,
    oopts: &ObserveOptions,
) {
    let format = oopts.format.or_else(|| Format::from_path(input).ok());
    let ignored = crate::applies::ignored_options(o, p, format);
    for obs in observations {
        obs.warnings.extend(ignored.iter().cloned());
    }
}

/// A report's warnings as `warning: …` lines on stderr.
fn print_warnings(r: &Report) {
    for w in &r.warnings {
        eprintln!("warning: {} ({}): {w}", r.input, r.view);
    }
}

/// `neusoga run`.
pub fn run(a: &RunArgs) -> Result<(), CliError> {
    let oopts = observe_options(&a.observe)?;
    let mut pipeline = build_pipeline(&a.pipeline)?;
    let mut observations = load(&a.input, &oopts)?;
    note_ignored_options(&mut observations, &a.observe, &a.pipeline, &a.input, &oopts);
    let out = OutputOptions {
        world: a.pipeline.world,
        reports_only: false,
    };
    // Everything is computed before anything is written, and published as one folder.
    let staged = OutputDir::begin(&a.out)?;
    let done = process(&mut pipeline, &observations, out)?;
    let names = folder_names(&observations);
    for ((_, files), name) in done.iter().zip(&names) {
        let dir = if done.len() == 1 {
            staged.path().to_path_buf()
        } else {
            staged.path().join(name)
        };
        files.write(&dir)?;
    }
    staged.publish()?;
    for (_, files) in &done {
        if let Some(r) = &files.report {
            print_warnings(r);
            println!("{}", summary_line(r));
        }
    }
    Ok(())
}

/// Parse `WxH`.
pub fn parse_size(s: &str) -> Result<(usize, usize), CliError> {
    let bad = || {
        CliError::BadInput(format!(
            "invalid --size {s:?}: expected WxH such as 512x512"
        ))
    };
    let (w, h) = s
        .to_ascii_lowercase()
        .split_once('x')
        .map(|(a, b)| (a.trim().to_string(), b.trim().to_string()))
        .ok_or_else(bad)?;
    let w: usize = w.parse().map_err(|_| bad())?;
    let h: usize = h.parse().map_err(|_| bad())?;
    if w == 0 || h == 0 || w > MAX_EVAL_SIDE || h > MAX_EVAL_SIDE {
        return Err(CliError::BadInput(format!(
            "invalid --size {s:?}: each side must be 1 to {MAX_EVAL_SIDE}"
        )));
    }
    Ok((w, h))
}

/// The largest side, px, of the grid `eval` samples, however it is given (`--size`, or the
/// model's image size times `--scale`): a 16384² grid of f64 is 2 GiB.
pub const MAX_EVAL_SIDE: usize = 16384;

/// The model's image size times `scale`, each side checked against [`MAX_EVAL_SIDE`].
fn scaled_size(width: usize, height: usize, scale: f64) -> Result<(usize, usize), CliError> {
    let side = |n: usize| ((n as f64 * scale).round()).max(1.0);
    let (w, h) = (side(width), side(height));
    if w > MAX_EVAL_SIDE as f64 || h > MAX_EVAL_SIDE as f64 {
        return Err(CliError::BadInput(format!(
            "the model's {width}x{height} image at --scale {} is {}x{} px; each side must be 1 to {MAX_EVAL_SIDE} (lower --scale or give --size)",
            short_number(scale),
            short_number(w),
            short_number(h)
        )));
    }
    Ok((w as usize, h as usize))
}

/// The grid `eval` samples `model` on: `size` (W, H) or else the model's image size times
/// `scale`; output pixel (r, c) has its centre at model coordinates ((c + ½)/S, (r + ½)/S).
pub fn eval_grid(
    model: &Model,
    size: Option<(usize, usize)>,
    scale: f64,
) -> Result<Grid, CliError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(CliError::BadInput(format!(
            "invalid --scale {}: expected a finite value > 0",
            short_number(scale)
        )));
    }
    let (w, h) = match size {
        Some((w, h)) if w == 0 || h == 0 || w > MAX_EVAL_SIDE || h > MAX_EVAL_SIDE => {
            return Err(CliError::BadInput(format!(
                "invalid size {w}x{h}: each side must be 1 to {MAX_EVAL_SIDE}"
            )))
        }
        Some(s) => s,
        None => match model.image {
            Some(im) => scaled_size(im.width, im.height, scale)?,
            None => {
                return Err(CliError::BadInput(
                    "the model has no image size; give --size WxH".into(),
                ))
            }
        },
    };
    let s = scale;
    Ok(Grid::new(0.5 / s, 0.5 / s, 1.0 / s, 1.0 / s, w, h))
}

/// A model.json read and parsed, every failure one line of bad input.
fn read_model(path: &Path) -> Result<Model, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        let why = if e.kind() == std::io::ErrorKind::InvalidData {
            "not UTF-8 text; expected a model.json written by `neusoga run`".to_string()
        } else {
            one_line(e)
        };
        CliError::BadInput(format!("cannot read {}: {why}", path.display()))
    })?;
    Model::from_json(&text)
        .map_err(|e| CliError::BadInput(format!("{}: {}", path.display(), one_line(e))))
}

/// `neusoga analyze`: `analysis.json` and `analysis.svg` of a model ([`crate::pipeline::analyze_model`]), the
/// same as `neusoga run` writes for it.
pub fn analyze(a: &AnalyzeArgs) -> Result<(), CliError> {
    let (model, analysis) = analysed(&a.model)?;
    artifacts::create_dir_all(&a.out).map_err(|e| CliError::Runtime(e.to_string()))?;
    let mut json = analysis.to_json();
    json.push('\n');
    let path = a.out.join("analysis.json");
    artifacts::write_atomic(&path, json.as_bytes())
        .map_err(|e| CliError::Runtime(e.to_string()))?;
    let svg = neusoga_reason::svg::to_svg(&analysis, &model);
    artifacts::write_atomic(&a.out.join("analysis.svg"), svg.as_bytes())
        .map_err(|e| CliError::Runtime(e.to_string()))?;
    println!("{}", path.display());
    Ok(())
}

/// A model.json read and analysed, every failure one line of bad input.
fn analysed(path: &Path) -> Result<(Model, neusoga_reason::Analysis), CliError> {
    let model = read_model(path)?;
    if let Some(im) = model.image {
        if im.width as f64 * im.height as f64 > crate::observe::MAX_PIXELS as f64 {
            return Err(CliError::BadInput(format!(
                "{}: the model's image is {}x{} px, more than the {} px an analysis samples",
                path.display(),
                im.width,
                im.height,
                crate::observe::MAX_PIXELS
            )));
        }
    }
    let analysis = crate::pipeline::analyze_model(&model)
        .map_err(|e| CliError::BadInput(format!("{}: {}", path.display(), one_line(e))))?;
    Ok((model, analysis))
}

/// `neusoga export`: the model's evaluator as source code, to stdout or `--out`.
pub fn export(a: &ExportArgs) -> Result<(), CliError> {
    let model = read_model(&a.model)?;
    let lang = match a.lang {
        LanguageKind::C => neusoga_areaspline::Language::C,
        LanguageKind::Python => neusoga_areaspline::Language::Python,
        LanguageKind::Js => neusoga_areaspline::Language::Js,
        LanguageKind::Glsl => neusoga_areaspline::Language::Glsl,
        LanguageKind::Wgsl => neusoga_areaspline::Language::Wgsl,
    };
    let code = neusoga_areaspline::export(&model, lang)
        .map_err(|e| CliError::BadInput(format!("{}: {}", a.model.display(), one_line(e))))?;
    match &a.out {
        Some(path) => {
            artifacts::write_atomic(path, code.as_bytes())
                .map_err(|e| CliError::Runtime(e.to_string()))?;
            println!("{}", path.display());
        }
        None => print!("{code}"),
    }
    Ok(())
}

/// `neusoga compare`: the comparison of two models as JSON on stdout.
pub fn compare(a: &CompareArgs) -> Result<(), CliError> {
    let (ma, aa) = analysed(&a.a)?;
    let (mb, ab) = analysed(&a.b)?;
    let c = neusoga_reason::compare(&ma, &aa, &mb, &ab);
    let json = serde_json::to_string_pretty(&c).map_err(|e| CliError::Runtime(e.to_string()))?;
    println!("{json}");
    Ok(())
}

/// The model.json files named or found under `paths` (folders searched recursively, in
/// name order).
fn model_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CliError> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), CliError> {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| {
                CliError::BadInput(format!("cannot read {}: {}", dir.display(), one_line(e)))
            })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out)?;
            } else if p.file_name().is_some_and(|n| n == "model.json") {
                out.push(p);
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            walk(p, &mut out)?;
        } else if p.is_file() {
            out.push(p.clone());
        } else {
            return Err(CliError::BadInput(format!(
                "{}: no such file or folder",
                p.display()
            )));
        }
    }
    if out.len() < 2 {
        return Err(CliError::BadInput(format!(
            "found {} model.json file(s); an index needs at least 2",
            out.len()
        )));
    }
    Ok(out)
}

/// `neusoga index`: `index.json` of a collection of models.
pub fn index(a: &IndexArgs) -> Result<(), CliError> {
    if a.k == 0 {
        return Err(CliError::BadInput(
            "invalid --k 0: expected at least 1".into(),
        ));
    }
    let files = model_files(&a.paths)?;
    let descriptors: Vec<neusoga_reason::Descriptor> = files
        .iter()
        .map(|f| analysed(f).map(|(_, an)| neusoga_reason::Descriptor::of(&an)))
        .collect::<Result<_, _>>()?;
    let idx = neusoga_reason::index(&descriptors, a.k);
    let name = |i: usize| files[i].display().to_string();
    let models: Vec<serde_json::Value> = files
        .iter()
        .enumerate()
        .map(|(i, f)| {
            serde_json::json!({
                "path": f.display().to_string(),
                "descriptor": descriptors[i].0,
                "neighbours": idx.neighbours[i].iter().map(|n| serde_json::json!({
                    "path": name(n.index), "distance": n.distance
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let groups: Vec<Vec<String>> = idx
        .groups
        .iter()
        .map(|g| g.iter().map(|&i| name(i)).collect())
        .collect();
    let doc = serde_json::json!({
        "format": "neusoga-index/1",
        "scale": idx.scale,
        "link": idx.link,
        "models": models,
        "groups": groups,
    });
    artifacts::create_dir_all(&a.out).map_err(|e| CliError::Runtime(e.to_string()))?;
    let path = a.out.join("index.json");
    let mut json =
        serde_json::to_string_pretty(&doc).map_err(|e| CliError::Runtime(e.to_string()))?;
    json.push('\n');
    artifacts::write_atomic(&path, json.as_bytes())
        .map_err(|e| CliError::Runtime(e.to_string()))?;
    println!("{}", path.display());
    Ok(())
}

/// `neusoga eval`.
pub fn eval(a: &EvalArgs) -> Result<(), CliError> {
    let model = read_model(&a.model)?;
    let size = a.size.as_deref().map(parse_size).transpose()?;
    let grid = eval_grid(&model, size, a.scale)?;
    let field = model
        .sample(&grid)
        .map_err(|e| CliError::BadInput(format!("{}: {}", a.model.display(), one_line(e))))?;
    let (h, w) = field.dim();
    let ext = a
        .out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "npy" => artifacts::write_npy(&a.out, &field)?,
        "png" => {
            let img = image::GrayImage::from_fn(w as u32, h as u32, |x, y| {
                let g = field[[y as usize, x as usize]].clamp(0.0, 1.0);
                image::Luma([(g * 255.0).round() as u8])
            });
            let mut buf = std::io::Cursor::new(Vec::new());
            img.write_to(&mut buf, image::ImageFormat::Png)
                .map_err(|e| {
                    CliError::Runtime(format!(
                        "cannot encode {}: {}",
                        a.out.display(),
                        one_line(e)
                    ))
                })?;
            artifacts::write_atomic(&a.out, &buf.into_inner())?;
        }
        _ => {
            return Err(CliError::BadInput(format!(
                "invalid --out {}: expected a .npy or .png file name",
                a.out.display()
            )))
        }
    }
    Ok(())
}

/// The most threads `batch --jobs` starts (more than the machine's cores only queue up).
pub const MAX_JOBS: usize = 256;

/// A failed batch job: its line in the summary, and whether it failed on bad input.
#[derive(Debug, Clone)]
struct JobFailure {
    line: String,
    bad_input: bool,
}

/// A batch job's index and its reports (or its failure).
type JobResult = (usize, Result<Vec<Report>, JobFailure>);

/// One unit of batch work: an input, and the view for a 3-D input.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchJob {
    /// The input file.
    pub input: PathBuf,
    /// The one view to project (3-D inputs), `None` for every other input.
    pub view: Option<View>,
    /// The folder-name stem of the input, unique within the batch: its folders are
    /// `STEM-NAME`, NAME from [`folder_names`].
    pub stem: String,
}

/// Folder-name stems for `inputs`, unique within the batch: the file stem, with as many parent
/// folders as tell inputs of the same stem apart (`a_chair`, `b_chair`), then a counter for
/// inputs given twice.
fn unique_stems(inputs: &[PathBuf]) -> Vec<String> {
    let parts: Vec<Vec<String>> = inputs
        .iter()
        .map(|p| {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            let parents = p
                .parent()
                .into_iter()
                .flat_map(|d| d.components().rev())
                .filter_map(|c| match c {
                    std::path::Component::Normal(n) => Some(n.to_string_lossy().into_owned()),
                    _ => None,
                });
            stem.into_iter()
                .chain(parents)
                .map(|s| sanitize(&s))
                .collect()
        })
        .collect();
    let name = |i: usize, depth: usize| {
        let mut v: Vec<&str> = parts[i].iter().take(depth).map(String::as_str).collect();
        v.reverse();
        v.join("_")
    };
    let mut depth = vec![1usize; inputs.len()];
    loop {
        let names: Vec<String> = (0..inputs.len()).map(|i| name(i, depth[i])).collect();
        let mut grew = false;
        for i in 0..inputs.len() {
            // another input (not the same one given twice) of this name
            let shared = (0..inputs.len()).any(|j| names[j] == names[i] && parts[j] != parts[i]);
            if shared && depth[i] < parts[i].len() {
                depth[i] += 1;
                grew = true;
            }
        }
        if !grew {
            return numbered(names);
        }
    }
}

/// `names` with `-1`, `-2`, … appended to repeats.
fn numbered(mut names: Vec<String>) -> Vec<String> {
    let mut seen = std::collections::HashMap::new();
    for n in names.iter_mut() {
        let k = seen.entry(n.clone()).or_insert(0usize);
        if *k > 0 {
            *n = format!("{n}-{k}");
        }
        *k += 1;
    }
    names
}

/// The jobs of a batch: one per (3-D input, view) of `oopts.views`, in input order then view
/// order; every other input is one job.
pub fn batch_jobs(inputs: &[PathBuf], oopts: &ObserveOptions) -> Vec<BatchJob> {
    let stems = unique_stems(inputs);
    let mut jobs = Vec::new();
    for (input, stem) in inputs.iter().zip(stems) {
        let fmt = oopts.format.or_else(|| Format::from_path(input).ok());
        let is_3d = matches!(
            fmt,
            Some(Format::ModelNetTxt | Format::Xyz | Format::Ply | Format::Off | Format::Obj)
        );
        let views: Vec<Option<View>> = if is_3d {
            oopts.views.iter().map(|v| Some(*v)).collect()
        } else {
            vec![None]
        };
        for view in views {
            jobs.push(BatchJob {
                input: input.clone(),
                view,
                stem: stem.clone(),
            });
        }
    }
    jobs
}

/// `I/N` of `--shard`: `(I, N)` with `0 ≤ I < N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), CliError> {
    let bad = |why: &str| CliError::BadInput(format!("invalid --shard {s:?}: {why}"));
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| bad("expected I/N such as 0/4"))?;
    let i: usize = i
        .trim()
        .parse()
        .map_err(|_| bad("expected I/N such as 0/4"))?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| bad("expected I/N such as 0/4"))?;
    if n == 0 || i >= n {
        return Err(bad("expected 0 ≤ I < N"));
    }
    Ok((i, n))
}

/// The jobs whose index is `i` modulo `n`: shard `i` of `n`, the shards together every job
/// exactly once.
pub fn shard(jobs: Vec<BatchJob>, (i, n): (usize, usize)) -> Vec<BatchJob> {
    jobs.into_iter()
        .enumerate()
        .filter(|(k, _)| k % n == i)
        .map(|(_, j)| j)
        .collect()
}

/// The worker threads for `jobs` work items: `--jobs` (default: the cores), at most the items
/// and [`MAX_JOBS`].
fn job_threads(jobs: Option<usize>, items: usize) -> Result<usize, CliError> {
    let n = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if n == 0 || n > MAX_JOBS {
        return Err(CliError::BadInput(format!(
            "invalid --jobs {n}: expected 1 to {MAX_JOBS}"
        )));
    }
    Ok(n.min(items.max(1)))
}

/// Runs one batch job, writing its folders under `out`.
fn batch_job(
    a: &BatchArgs,
    oopts: &ObserveOptions,
    job: &BatchJob,
    out: &Path,
    out_opts: OutputOptions,
) -> Result<Vec<Report>, CliError> {
    let mut o = oopts.clone();
    if let Some(v) = job.view {
        o.views = vec![v];
    }
    let mut observations = load(&job.input, &o)?;
    note_ignored_options(&mut observations, &a.observe, &a.pipeline, &job.input, &o);
    let mut pipeline = build_pipeline(&a.pipeline)?;
    let done = process(&mut pipeline, &observations, out_opts)?;
    let names = folder_names(&observations);
    let mut reps = Vec::new();
    for ((_, files), name) in done.iter().zip(&names) {
        files.write(&out.join(format!("{}-{name}", job.stem)))?;
        reps.extend(files.report.clone());
    }
    Ok(reps)
}

/// Runs every job on `threads` workers, with a progress bar; results in job order.
fn run_jobs(
    a: &BatchArgs,
    oopts: &ObserveOptions,
    jobs: &[BatchJob],
    threads: usize,
    out: &Path,
) -> Result<Vec<JobResult>, CliError> {
    let bar = indicatif::ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} [{elapsed_precise}, eta {eta}] {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Runtime(format!("cannot start {threads} threads: {e}")))?;
    let results: Mutex<Vec<JobResult>> = Mutex::new(Vec::new());
    let out_opts = OutputOptions {
        world: a.pipeline.world,
        reports_only: a.reports_only,
    };
    pool.install(|| {
        jobs.par_iter().enumerate().for_each(|(i, job)| {
            let label = format!(
                "{}{}",
                job.input.display(),
                job.view.map(|v| format!(" [{v}]")).unwrap_or_default()
            );
            let entry = batch_job(a, oopts, job, out, out_opts).map_err(|e| JobFailure {
                line: format!("{label}: {e}"),
                bad_input: e.exit_code() == 2,
            });
            match &entry {
                Err(e) => bar.suspend(|| eprintln!("error: {}", e.line)),
                Ok(reports) => bar.suspend(|| reports.iter().for_each(print_warnings)),
            }
            if let Ok(mut g) = results.lock() {
                g.push((i, entry));
            }
            bar.inc(1);
        });
    });
    bar.finish_and_clear();
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(i, _)| *i);
    Ok(results)
}

/// `reports.jsonl` and `summary.txt` of the results, and the failures.
fn summarise(results: &[JobResult]) -> Result<(Vec<u8>, String, Vec<JobFailure>), CliError> {
    let mut jsonl = Vec::new();
    let mut summary = String::new();
    let mut failures = Vec::new();
    let mut ok = Vec::new();
    for (_, r) in results {
        match r {
            Ok(reps) => {
                for rep in reps {
                    let line =
                        serde_json::to_string(rep).map_err(|e| CliError::Runtime(e.to_string()))?;
                    jsonl.extend_from_slice(line.as_bytes());
                    jsonl.push(b'\n');
                    summary.push_str(&summary_line(rep));
                    summary.push('\n');
                    ok.push(rep);
                }
            }
            Err(e) => failures.push(e.clone()),
        }
    }
    if !ok.is_empty() {
        let n = ok.len() as f64;
        let mut ious: Vec<f64> = ok.iter().map(|r| r.iou).collect();
        ious.sort_by(f64::total_cmp);
        let kept = ok.iter().filter(|r| r.betti_preserved).count();
        let pts: usize = ok.iter().map(|r| r.control_points).sum();
        let ms: f64 = ok.iter().map(|r| r.timings_ms.total).sum();
        summary.push_str(&format!(
            "{} observations: median IoU {:.4}, min IoU {:.4}, Betti kept {}/{}, mean control points {:.1}, mean {:.1} ms\n",
            ok.len(),
            ious[ious.len() / 2],
            ious[0],
            kept,
            ok.len(),
            pts as f64 / n,
            ms / n
        ));
    }
    for f in &failures {
        summary.push_str(&format!("FAILED {}\n", f.line));
    }
    summary.push_str(&format!("{} failure(s)\n", failures.len()));
    Ok((jsonl, summary, failures))
}

/// `neusoga batch`: every job runs (a failing one does not stop the others), the folder is
/// published whole; the status is 0 when every job succeeded, 2 when every failure was bad
/// input, 1 otherwise.
pub fn batch(a: &BatchArgs) -> Result<(), CliError> {
    let oopts = observe_options(&a.observe)?;
    // Validate the pipeline options once (and the segmenter availability).
    build_pipeline(&a.pipeline)?;
    let jobs = batch_jobs(&a.inputs, &oopts);
    let jobs = match &a.shard {
        Some(s) => shard(jobs, parse_shard(s)?),
        None => jobs,
    };
    let threads = job_threads(a.jobs, jobs.len())?;
    let staged = OutputDir::begin(&a.out)?;
    let results = run_jobs(a, &oopts, &jobs, threads, staged.path())?;
    let (jsonl, summary, failures) = summarise(&results)?;
    artifacts::write_atomic(&staged.path().join("reports.jsonl"), &jsonl)?;
    artifacts::write_atomic(&staged.path().join("summary.txt"), summary.as_bytes())?;
    staged.publish()?;
    let mut stdout = std::io::stdout().lock();
    let _ = stdout.write_all(summary.as_bytes());
    if failures.is_empty() {
        return Ok(());
    }
    let message = format!("{} of {} job(s) failed", failures.len(), jobs.len());
    if failures.iter().all(|f| f.bad_input) {
        Err(CliError::BadInput(message))
    } else {
        Err(CliError::Runtime(message))
    }
}

/// `neusoga view`: serves the editor until the process is stopped.
pub fn view(a: &ViewArgs) -> Result<(), CliError> {
    let viewer = crate::view::Viewer::open(&a.path)?;
    let opts = crate::view::ViewOptions {
        port: a.port,
        ..crate::view::ViewOptions::DEFAULT
    };
    viewer.serve(opts, |addr| {
        println!(
            "neusoga view: http://{addr}/ editing {} (Ctrl+C to stop)",
            viewer.model_path().display()
        );
        let _ = std::io::stdout().flush();
    })
}

/// `neusoga demo`.
pub fn demo_cmd(a: &DemoArgs) -> Result<(), CliError> {
    if a.resolution < 32 || a.resolution > 4096 {
        return Err(CliError::BadInput(format!(
            "invalid --resolution {}: expected 32 to 4096",
            a.resolution
        )));
    }
    let mut pipeline = build_pipeline(&a.pipeline)?;
    let observations =
        demo::demo_observations(a.resolution).map_err(|e| CliError::Runtime(one_line(e)))?;
    let out = OutputOptions {
        world: a.pipeline.world,
        reports_only: false,
    };
    let staged = OutputDir::begin(&a.out)?;
    let done = process(&mut pipeline, &observations, out)?;
    for (o, files) in &done {
        files.write(&staged.path().join(sanitize(&o.source)))?;
    }
    staged.publish()?;
    for (_, files) in &done {
        if let Some(r) = &files.report {
            print_warnings(r);
            println!("{}", summary_line(r));
        }
    }
    Ok(())
}
