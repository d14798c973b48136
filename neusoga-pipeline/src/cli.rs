//! Command-line interface of the `neusoga` tool (argument definitions; the commands live in
//! [`crate::commands`]).
//!
//! Exit codes: 0 success, 1 runtime failure (a stage failed, a file could not be written),
//! 2 bad input (bad arguments, unreadable or invalid input files). Errors are printed as one
//! line on stderr, `error: ...`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// NeuSOGA: turn masks, images, point clouds, meshes and COCO annotations into Implicit Area
/// Spline models F(x, y) = 0, with every stage of O → T → P → G → S visible.
#[derive(Debug, Parser)]
#[command(name = "neusoga", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the pipeline on one input and write model.json, model.svg, stages.png, edt.npy,
    /// field.npy, topology.json, report.json, analysis.json and analysis.svg (one subfolder
    /// per view when there are several).
    Run(RunArgs),
    /// Evaluate a saved model.json on a grid of any size and write field.npy or field.png.
    Eval(EvalArgs),
    /// Analyse a saved model.json: write analysis.json (exact invariants, symmetries, motifs,
    /// the structure graph) and analysis.svg.
    Analyze(AnalyzeArgs),
    /// Export a saved model.json as a self-contained evaluator of G and its gradient in C,
    /// Python, JavaScript, GLSL or WGSL.
    Export(ExportArgs),
    /// Compare two model.json files: descriptor distance, alignment, symmetric difference
    /// (JSON on stdout).
    Compare(CompareArgs),
    /// Index a collection of model.json files: each one's nearest neighbours and groups of
    /// similar models (index.json).
    Index(IndexArgs),
    /// Run many inputs (and views) in parallel; writes one folder per observation,
    /// reports.jsonl and a summary table. Every job runs; exit status 0 when all succeed, 2
    /// when every failure is bad input, 1 otherwise.
    Batch(BatchArgs),
    /// Edit a model in the browser: serves a local page on 127.0.0.1 (the field and F = 0 drawn
    /// live by a WebGL shader, control vertices dragged, added, deleted; undo, redo; Save writes
    /// model.json atomically, the previous file kept as model.json.bak).
    View(ViewArgs),
    /// Run the pipeline on built-in observations (a chair-like mesh, a lamp-like solid of
    /// revolution, a bicycle-like mask); no input files needed.
    Demo(DemoArgs),
}

/// Segmentation backends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SegmenterKind {
    /// The whole mask as one part (the paper's near-identity case).
    Identity,
    /// Training-free part decomposition (seeded watershed on the EDT): a true partition.
    Parts,
    /// Segment Anything through ONNX Runtime (needs the `sam` feature and model files).
    Sam,
}

/// Parameter presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PresetKind {
    /// Error-bounded: τ, Douglas–Peucker tolerance and kernel radius follow from --max-error.
    Default,
    /// The paper's parameters (σc = 6, σf = 1.5, τ = 2, σw = 3, DP 0.8 px) with σ's scaled by
    /// the observation's size / 512.
    Paper,
}

/// How parts that are not a partition of the observation (SAM's) are composed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CompositionKind {
    /// Made a partition of the observation and summed exactly (keeps the Betti numbers).
    Sum,
    /// Kept as given, Li's smooth union (C^n smooth maximum).
    SmoothUnion,
    /// The R-function union.
    RUnion,
}

/// Options of the observation layer.
#[derive(Debug, Clone, Args)]
pub struct ObserveArgs {
    /// Views of 3-D inputs: xy, xz, yz, all (the three principal views), a direction such as
    /// 1,1,1, or several separated by ';' (e.g. "xy;1,1,1").
    #[arg(long, value_name = "VIEW", default_value = "xy")]
    pub view: String,
    /// Canvas side in pixels for 3-D inputs.
    #[arg(long, value_name = "N", default_value_t = 512)]
    pub resolution: usize,
    /// Point clouds: leave out this fraction of the points, those farthest from the median,
    /// before fitting the canvas (0 to 0.5; far outliers otherwise shrink the rest).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub trim: f64,
    /// Mask images: a pixel is object when its luma (or alpha) is above this value (0-255).
    #[arg(long, value_name = "T", default_value_t = 127)]
    pub threshold: u8,
    /// Mask images: swap object and background.
    #[arg(long)]
    pub invert: bool,
    /// An RGB image of the observation (for SAM); for COCO also a folder of images.
    #[arg(long, value_name = "FILE")]
    pub image: Option<PathBuf>,
    /// Input format instead of guessing from the extension
    /// (mask, txt, xyz, ply, off, obj, coco).
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// COCO: select one annotation by its id.
    #[arg(long, value_name = "ID")]
    pub ann_id: Option<u64>,
    /// COCO: select the annotations of one image (union of instances).
    #[arg(long, value_name = "ID")]
    pub image_id: Option<u64>,
    /// COCO: restrict to one category by name (with --image-id), or take every instance of it.
    #[arg(long, value_name = "NAME")]
    pub category: Option<String>,
    /// COCO with --category alone: at most this many instances.
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
}

/// The default `--sam-max-prompts`: `SamOptions::DEFAULT.max_prompts` (the `sam` feature's).
pub const SAM_MAX_PROMPTS: usize = 256;

/// The default `--sam-max-points`: `SamOptions::DEFAULT.max_points` (the `sam` feature's).
pub const SAM_MAX_POINTS: usize = 512;

/// Options of the pipeline itself.
#[derive(Debug, Clone, Args)]
pub struct PipelineArgs {
    /// Segmentation backend.
    #[arg(long, value_enum, default_value_t = SegmenterKind::Identity)]
    pub segmenter: SegmenterKind,
    /// SAM image encoder (ONNX); default from $NEUSOGA_SAM_ENCODER.
    #[arg(long, value_name = "FILE")]
    pub sam_encoder: Option<PathBuf>,
    /// SAM prompt decoder (ONNX); default from $NEUSOGA_SAM_DECODER.
    #[arg(long, value_name = "FILE")]
    pub sam_decoder: Option<PathBuf>,
    /// A folder of SAM image embeddings reused across runs (keyed by the image and the model
    /// files; the encoder runs once per image).
    #[arg(long, value_name = "DIR")]
    pub sam_cache: Option<PathBuf>,
    /// SAM: the most cores that prompt the decoder (each costs one or two decoder runs).
    #[arg(long, value_name = "N", default_value_t = SAM_MAX_PROMPTS)]
    pub sam_max_prompts: usize,
    /// SAM: the most points in one decoder run (its memory grows with their square).
    #[arg(long, value_name = "N", default_value_t = SAM_MAX_POINTS)]
    pub sam_max_points: usize,
    /// Print ONNX Runtime's own log lines (SAM) on stderr.
    #[arg(long)]
    pub verbose: bool,
    /// Parameter preset.
    #[arg(long, value_enum, default_value_t = PresetKind::Default)]
    pub preset: PresetKind,
    /// Maximum boundary error E in px (default preset).
    #[arg(
        long,
        value_name = "E",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub max_error: f64,
    /// B-spline degree of the kernel (0 = box; C^d smooth field).
    #[arg(long, value_name = "D", default_value_t = 3)]
    pub degree: usize,
    /// Kernel support radius R in px (default: chosen from the feature size and the error bound).
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Do not reduce R when the model's Betti numbers differ from the observation's (nor, in the
    /// error-bounded mode, when the model's boundary strays more than 2E + √2 px from the mask's).
    #[arg(long)]
    pub no_betti_check: bool,
    /// Refuse observations with more rings (components and holes) than this, before the
    /// costly stages: noise-like masks (a 1024² random mask has about 72 000).
    #[arg(long, value_name = "N", default_value_t = crate::pipeline::MAX_RINGS)]
    pub max_rings: usize,
    /// How parts that are not a partition of the observation are composed.
    #[arg(long, value_enum, default_value_t = CompositionKind::Sum)]
    pub composition: CompositionKind,
    /// Also write model_world.json: the model in the observation's world units (through its frame).
    #[arg(long)]
    pub world: bool,
}

/// `neusoga run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Input file: mask image, .txt/.xyz/.ply point cloud, .off/.obj/.ply mesh, COCO .json.
    #[arg(value_name = "INPUT")]
    pub input: PathBuf,
    /// Output folder: created, or replaced whole by this run's files once they are all written
    /// (an existing folder must be empty or an earlier run's).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Observation options.
    #[command(flatten)]
    pub observe: ObserveArgs,
    /// Pipeline options.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
}

/// `neusoga analyze`.
#[derive(Debug, Clone, Args)]
pub struct AnalyzeArgs {
    /// A model.json written by `neusoga run`.
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// Output folder (created if needed); analysis.json and analysis.svg go into it.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Languages of `neusoga export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LanguageKind {
    /// C99: `neusoga_value(x, y)`, `neusoga_gradient(x, y, out)`.
    C,
    /// Python 3: `value(x, y)`, `gradient(x, y)` (floats or numpy arrays).
    Python,
    /// JavaScript ES module: `value(x, y)`, `gradient(x, y)`.
    Js,
    /// GLSL ES 3.00 / GLSL 3.30: `float neusoga_value(vec2 p)`, `vec2 neusoga_gradient(vec2 p)`.
    Glsl,
    /// WGSL: `fn neusoga_value(p: vec2<f32>) -> f32`, `fn neusoga_gradient(p: vec2<f32>) -> vec2<f32>`.
    Wgsl,
}

/// `neusoga export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    /// A model.json written by `neusoga run`.
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// The language of the evaluator.
    #[arg(long, value_enum)]
    pub lang: LanguageKind,
    /// Write the source here (atomically) instead of to stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `neusoga compare`.
#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    /// The first model.json (the frame of the result).
    #[arg(value_name = "A")]
    pub a: PathBuf,
    /// The second model.json (aligned onto the first).
    #[arg(value_name = "B")]
    pub b: PathBuf,
}

/// `neusoga index`.
#[derive(Debug, Clone, Args)]
pub struct IndexArgs {
    /// model.json files, or folders searched for them (recursively).
    #[arg(value_name = "PATH", required = true)]
    pub paths: Vec<PathBuf>,
    /// Output folder (created if needed); index.json goes into it.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Nearest neighbours listed per model.
    #[arg(long, value_name = "K", default_value_t = 5)]
    pub k: usize,
}

/// `neusoga eval`.
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    /// A model.json written by `neusoga run`.
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// Output grid size WxH in pixels (default: the model's image size times --scale).
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Scale from the model's pixel coordinates to the output grid.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub scale: f64,
    /// Output file: .npy (f64 G at pixel centres) or .png (G as grey levels).
    #[arg(long, short, value_name = "FILE")]
    pub out: PathBuf,
}

/// `neusoga batch`.
#[derive(Debug, Clone, Args)]
pub struct BatchArgs {
    /// Input files.
    #[arg(value_name = "INPUTS", required = true)]
    pub inputs: Vec<PathBuf>,
    /// Output folder: one subfolder per observation, reports.jsonl, summary.txt; published whole
    /// when every job has run (an existing folder must be empty or an earlier run's).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Parallel jobs, 1 to 256 (default: the number of cores; never more than the jobs).
    #[arg(long, short, value_name = "N")]
    pub jobs: Option<usize>,
    /// Write only report.json per observation (no figures, no rasters).
    #[arg(long)]
    pub reports_only: bool,
    /// Run only shard I of N (0 ≤ I < N): the jobs (input, view) whose index in the batch is I
    /// modulo N, for the array jobs of a cluster scheduler (give each shard its own --out).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Observation options.
    #[command(flatten)]
    pub observe: ObserveArgs,
    /// Pipeline options.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
}

/// `neusoga view`.
#[derive(Debug, Clone, Args)]
pub struct ViewArgs {
    /// A model.json, or a `neusoga run` output folder (the observation then shows under it and
    /// a save is measured against it).
    #[arg(value_name = "PATH")]
    pub path: PathBuf,
    /// The port on 127.0.0.1 (0: any free port; the address is printed).
    #[arg(long, value_name = "P", default_value_t = 8765)]
    pub port: u16,
}

/// `neusoga demo`.
#[derive(Debug, Clone, Args)]
pub struct DemoArgs {
    /// Output folder, one subfolder per demo observation (replaced whole, as for `run`).
    #[arg(long, short, value_name = "DIR")]
    pub out: PathBuf,
    /// Canvas side in pixels.
    #[arg(long, value_name = "N", default_value_t = 512)]
    pub resolution: usize,
    /// Pipeline options.
    #[command(flatten)]
    pub pipeline: PipelineArgs,
}

/// The observation and pipeline options of an empty command line: the defaults every
/// front end (the CLI, the Python package) shares.
#[derive(Debug, Parser)]
#[command(name = "neusoga")]
struct Defaults {
    #[command(flatten)]
    observe: ObserveArgs,
    #[command(flatten)]
    pipeline: PipelineArgs,
}

impl Defaults {
    fn parse_empty() -> Defaults {
        // an empty command line always parses: every argument has a default
        Defaults::try_parse_from(["neusoga"]).unwrap_or_else(|e| unreachable!("{e}"))
    }
}

impl Default for ObserveArgs {
    /// The command line's defaults (`--view xy --resolution 512 …`).
    fn default() -> Self {
        Defaults::parse_empty().observe
    }
}

impl Default for PipelineArgs {
    /// The command line's defaults (`--segmenter identity --preset default --max-error 1 …`).
    fn default() -> Self {
        Defaults::parse_empty().pipeline
    }
}

#[cfg(test)]
mod default_tests {
    use super::*;

    #[test]
    fn defaults_are_the_command_lines() {
        let o = ObserveArgs::default();
        assert_eq!(
            (o.view.as_str(), o.resolution, o.threshold),
            ("xy", 512, 127)
        );
        let p = PipelineArgs::default();
        assert_eq!(p.segmenter, SegmenterKind::Identity);
        assert_eq!((p.max_error, p.degree, p.radius), (1.0, 3, None));
        assert_eq!(p.composition, CompositionKind::Sum);
    }
}

#[cfg(all(test, feature = "sam"))]
mod tests {
    #[test]
    fn sam_limits_default_to_the_segmenter_defaults() {
        let d = neusoga_percept::SamOptions::DEFAULT;
        assert_eq!(super::SAM_MAX_PROMPTS, d.max_prompts);
        assert_eq!(super::SAM_MAX_POINTS, d.max_points);
    }
}
