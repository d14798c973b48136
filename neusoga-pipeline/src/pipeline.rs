//! The O → T → P → G → S composition.
//!
//! [`Pipeline::run`] takes an [`Observation`] and returns an [`Abstraction`] holding every
//! stage's output: the mask, its EDT, the topology (cores, voids, Betti numbers), the
//! segmentation, the traced and fused contours, the control polygons, the area splines of the
//! parts, the sampled field, the boundary curve `F = 0`, the metrics and per-stage timings.
//!
//! # Parameters
//!
//! Two modes ([`Preset`]):
//!
//! * [`Preset::ErrorBounded`] (default): the user gives a maximum boundary error `E` in px
//!   ([`PipelineOptions::max_error`], default 1.0). Then τ = `TAU_FACTOR`·E,
//!   ε_DP = `DP_FACTOR`·E, and the kernel radius R is the largest radius whose corner
//!   rounding (≈ `corner_cut(d)`·h at a right angle, R = (d+1)h/2) stays within
//!   `CORNER_FACTOR`·E, bounded by the smallest structural core radius (so thin parts survive)
//!   and at least [`PipelineOptions::min_radius`]. σ_c and σ_w keep the paper's values scaled
//!   by the observation's size / 512 (at least 1), σ_f is that scaled value but at most
//!   `SIGMA_FINE_FACTOR`·E (the fine curve must follow corners within the bound), and τ
//!   decides where the fine curve is kept.
//!   Rings down to a single pixel are kept, and tiny or one-pixel-wide rings (|area| ≤
//!   `KEEP_TRACED_AREA`, mean width ≤ `KEEP_TRACED_WIDTH`) keep their traced contour, so that
//!   the Betti check can preserve one-pixel holes, specks and slits; a control polygon keeps
//!   at least `MIN_AREA_RATIO` of its traced ring's area (small rings that smoothing shrinks
//!   fall back to less smoothed curves).
//! * [`Preset::Paper`]: the paper's σ_c = 6, σ_f = 1.5, σ_w = 3 scaled by size / 512, τ = 2,
//!   ε_DP = 0.8 px; the kernel radius by the same rule with E = 1 px.
//!
//! After synthesis the Betti numbers of `{G ≥ 1/2}` (computed with
//! [`neusoga_areaspline::AreaSpline::sample_mask`], which evaluates G only near the control
//! polygons) are compared with the observation's. If they differ, the candidates
//! R₀·[`PipelineOptions::radius_step`]^k down to [`PipelineOptions::min_radius`] are searched
//! for the first (largest) radius that keeps them: R₁ next, then the floor, then bisection over
//! k between them. In the error-bounded mode the check also compares the two masks' boundaries:
//! every boundary pixel of the observation and of `{G ≥ 1/2}` must lie within 2E + √2 px of a
//! boundary pixel of the other mask ([`metrics::far_boundary`]: E for stage G's tolerances, E for
//! the kernel's, half a pixel diagonal of quantisation per mask), so a spike, a slit or a sliver
//! thinner than the kernel, which G smooths away without changing the Betti numbers, makes the
//! search go on to smaller radii (it finds lost parts; it does not enforce E itself, which
//! stage G's fit may exceed by a fraction of a pixel on thin strokes, where smaller radii would
//! not help). If even the floor loses features, stage G is rerun with every ring keeping its
//! traced contour (exactly collinear points removed: the same polygon, whose pixel centres stay
//! inside at R ≤ 1/2 px) and the search repeated; otherwise (or if that fails too) the floor is
//! kept and the losses are reported. The report says which radii were tried, which was chosen
//! and why.
//!
//! Three shortcuts keep the search short where R₀ fails, usually at one-pixel holes:
//! * In the error-bounded mode, the control polygons themselves are then checked, sampled at
//!   the pixel centres ([`metrics::rings_mask`], the limit of `{G ≥ 1/2}` as R → 0). If they
//!   already fail, no smaller radius is tried with them and the traced contours are searched at
//!   once. The fitted floor is synthesised only if the traced search fails too, so the outcome
//!   is the one above whenever the smaller radii fail as the polygons do.
//! * The radius of the ladder at or below the smallest void radius (a one-pixel hole has void
//!   radius 1) is tried right after R₀, then the one above it (or the floor, then bisection),
//!   instead of R₁, the floor, bisection: the same answer when the check passes exactly below
//!   some radius. The traced contours' search starts at the smallest void radius itself (when
//!   that is below R₀): they keep a one-pixel hole up to R ≈ 1.1 and fill it beyond.
//! * A synthesis whose `{G ≥ 1/2}` equals the observation passes without computing its Betti
//!   numbers and boundaries (they are the observation's). One that differs from it on at most
//!   one pixel in 64 (usually a few hundred pixels along the boundary) is checked from those
//!   pixels alone: the boundary check looks only around them, and when they can be flipped one
//!   at a time, each a simple pixel ([`neusoga_topo::MaskDifference`]), its Betti numbers are
//!   the observation's without a labelling; otherwise its Euler number, from the same pixels,
//!   may already rule it out, and only then are its Betti numbers counted in full.
//!
//! When the rings are the traced contours of the observation (the identity segmentation's
//! traced fallback: one part, every ring traced, none dropped), `{G ≥ 1/2}` is computed as a
//! convolution of the mask, since their region is the union of its pixel squares with the
//! turning corners cut by right triangles of legs 1/2 and the kernel is a tensor product: a
//! few bit operations per pixel and about `2(2n + 1)` multiply-adds per pixel within
//! `n + 1 = ⌊R + 1/2⌋ + 1` px of the boundary, the same mask as the closed form's (a pixel with
//! `|G − 1/2| ≤ 10⁻⁹`, where the two roundings could disagree, sends the synthesis back to the
//! closed form).
//!
//! # Concurrency
//!
//! Every stage uses rayon inside (row blocks of the EDT, cores beside voids, rings of stage G,
//! row bands of `{G ≥ 1/2}`). In addition, when the segmenter keeps the mask
//! ([`Segmenter::keeps_mask`]: the identity), stage G of the mask does not depend on the
//! topology, so it runs as a rayon task beside the EDT and the topology, and the Betti check's
//! first synthesis (at R₀, which the cores fix) runs as a rayon task while the running thread
//! segments; both are used only if the segmentation is indeed the mask as its only part
//! (checked, so a segmenter that claims it wrongly still gets its own parts). Likewise, when
//! the topology extractor can take a labelling computed beforehand
//! ([`TopologyExtractor::labelling_connectivity`]), the running thread labels the mask's runs
//! while a rayon task computes the EDT. [`Timings::total`] is the wall time, which is then less
//! than the sum of the stage times.
//!
//! The running thread is one of rayon's workers: [`Pipeline::run`] called from outside the pool
//! moves the run onto a worker and waits (which is why the segmenter and the extractor are
//! `Send`). There every task above and every parallel loop is pushed onto that worker's own
//! queue: the other worker steals what it can, and what it has not taken the running worker
//! does itself, so no hand-over waits for a sleeping thread to wake up (on the 2-core dev box
//! that wait was up to ≈ 0.5 ms per hand-over; 1024² runs became 1–5 % faster, and 9–15 % on a
//! grid of strokes, whose Betti check tries several radii).
//!
//! # Composition of parts
//!
//! One part (identity segmenter) → one area spline. Any other segmentation is first made a
//! partition of the observation ([`Overlap::Partition`], the default: every mask pixel in
//! exactly one 8-connected part, by [`neusoga_percept::Partitioner`]); the rings of every part
//! then come from [`neusoga_scalespace::abstract_partition`], which simplifies each shared
//! boundary once, so `Σ part fields = whole field` exactly and the model's composition is
//! `sum`. The Betti check, the radius search and the traced fallback apply to that sum as to
//! one part (arcs of tiny or thin rings keep their traced points, as one part's rings do).
//! With [`Overlap::SmoothUnion`] or [`Overlap::RUnion`], parts that are not a partition keep
//! the segmenter's masks and their fields are combined by Li's smooth union or the R-union.

use std::time::Instant;

use nalgebra::Point2;
use ndarray::Array2;
use neusoga_areaspline::{
    AreaSpline, Composition, Grid, ImageSize, Kernel, LevelSetOptions, Model, ModelField,
    ModelPart, LEVEL,
};
use neusoga_edt::EdtOptions;
use neusoga_percept::{
    IdentitySegmenter, PartitionReport, Partitioner, Prompt, Scene, Segmentation, Segmenter, Step,
};
use neusoga_scalespace::{
    CurveSource, GeomError, GeometryOptions, MaskGeometry, PartitionGeometry,
};
use neusoga_topo::{
    betti_numbers, Betti, DefaultExtractor, RunLabels, Topology, TopologyExtractor,
};
use serde::Serialize;

use crate::metrics::{self, CurveDistance};
use crate::observe::Observation;

/// τ = `TAU_FACTOR` · E in the error-bounded mode.
pub const TAU_FACTOR: f64 = 0.125;
/// ε_DP = `DP_FACTOR` · E in the error-bounded mode.
pub const DP_FACTOR: f64 = 0.5;
/// σ_f ≤ `SIGMA_FINE_FACTOR` · E in the error-bounded mode: the fine scale's Gaussian
/// rounds a corner by about σ_f, so it follows the error bound (the paper's σ_f = 1.5 px cut
/// sharp corners of real masks by 1–2 px whatever E was).
pub const SIGMA_FINE_FACTOR: f64 = 0.5;
/// The kernel's corner rounding may use `CORNER_FACTOR` · E.
pub const CORNER_FACTOR: f64 = 0.5;
/// Smallest ring perimeter kept by stage G in the error-bounded mode, px (a single pixel's
/// ring has 2.83).
pub const MIN_RING_LENGTH: f64 = 2.0;
/// Smallest ring |area| kept by stage G in the error-bounded mode, px² (a single pixel's ring
/// has 0.5).
pub const MIN_RING_AREA: f64 = 0.25;
/// Rings enclosing at most this |area| keep their traced contour in the error-bounded mode, px²
/// ([`GeometryOptions::keep_traced_area`]).
pub const KEEP_TRACED_AREA: f64 = 4.0;
/// Rings of mean width `2·|area|/perimeter` at most this keep their traced contour in the
/// error-bounded mode, px ([`GeometryOptions::keep_traced_width`]).
pub const KEEP_TRACED_WIDTH: f64 = 1.5;
/// Control polygons keep at least this fraction of their traced ring's area in the
/// error-bounded mode ([`GeometryOptions::min_area_ratio`]).
pub const MIN_AREA_RATIO: f64 = 0.75;

/// How far a 90° convex corner of a control polygon is cut by the boundary `G = 1/2`, in units
/// of the knot spacing h, for degree `d` (DESIGN §4: 0.33 h for d = 1 to 0.46 h for d = 3).
pub fn corner_cut(degree: usize) -> f64 {
    match degree {
        0 => 0.25,
        1 => 0.33,
        2 => 0.40,
        3 => 0.46,
        _ => 0.5,
    }
}

/// Parameter presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Parameters derived from a maximum boundary error (default).
    ErrorBounded,
    /// The paper's parameters, σ's scaled with the observation's size / 512.
    Paper,
}

/// How parts that are not a partition of the observation (overlapping, incomplete, outside
/// the mask, in several pieces: SAM's) are composed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Overlap {
    /// Made a partition of the observation ([`neusoga_percept::Partitioner`]) and summed
    /// exactly, so the model keeps the Betti numbers the one-part model keeps (default).
    Partition,
    /// Kept as the segmenter gave them and combined by Li's smooth union.
    SmoothUnion,
    /// The R-function union.
    RUnion,
}

/// How the model's parts are composed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CompositionMode {
    /// Sum of part fields (one part, or a true partition).
    Sum,
    /// Smooth union of overlapping parts.
    SmoothUnion,
    /// R-union of overlapping parts.
    RUnion,
}

/// Options of [`Pipeline`]; see the module documentation for how they combine.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineOptions {
    /// Parameter mode. Default [`Preset::ErrorBounded`].
    pub preset: Preset,
    /// Maximum boundary error E in px (error-bounded mode). Default 1.0.
    pub max_error: f64,
    /// Kernel B-spline degree d. Default 3 (C³ field).
    pub degree: usize,
    /// Kernel radius R in px; `None` (default) chooses it (module documentation).
    pub radius: Option<f64>,
    /// Smallest R the Betti check may reduce to, px. Default 0.5.
    pub min_radius: f64,
    /// Factor applied to R at each Betti-check step. Default 0.75.
    pub radius_step: f64,
    /// Compare the Betti numbers of `{G ≥ 1/2}` with the observation's and reduce R until
    /// they agree; in the error-bounded mode also until the two masks' boundaries lie within
    /// 2E + √2 px of each other ([`metrics::far_boundary`]). Default `true`.
    pub betti_check: bool,
    /// Composition of parts that are not a partition. Default [`Overlap::Partition`].
    pub overlap: Overlap,
    /// Geometry options to use instead of the preset's (advanced). Default `None`.
    pub geometry: Option<GeometryOptions>,
    /// Compute the boundary curve and the metrics. Default `true`.
    pub metrics: bool,
    /// Sample G at every pixel centre into [`Abstraction::field`] (for `field.npy` and the
    /// stage panels). Default `true`; with `false` the field is a 0 × 0 array and the symbol
    /// stage costs only the Betti checks on `{G ≥ 1/2}`.
    pub field: bool,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        PipelineOptions {
            preset: Preset::ErrorBounded,
            max_error: 1.0,
            degree: 3,
            radius: None,
            min_radius: 0.5,
            radius_step: 0.75,
            betti_check: true,
            overlap: Overlap::Partition,
            geometry: None,
            metrics: true,
            field: true,
        }
    }
}

impl PipelineOptions {
    /// Checks the options; the error names the first bad field.
    pub fn validate(&self) -> Result<(), PipelineError> {
        let bad = |field: &str, value: f64, expect: &str| PipelineError::InvalidOption {
            field: field.to_string(),
            value: value.to_string(),
            expected: expect.to_string(),
        };
        if !(self.max_error.is_finite() && self.max_error > 0.0) {
            return Err(bad("max_error", self.max_error, "a finite value > 0"));
        }
        if self.degree > neusoga_areaspline::MAX_DEGREE {
            return Err(bad(
                "degree",
                self.degree as f64,
                &format!("at most {}", neusoga_areaspline::MAX_DEGREE),
            ));
        }
        if let Some(r) = self.radius {
            if !(r.is_finite() && r > 0.0) {
                return Err(bad("radius", r, "a finite value > 0"));
            }
        }
        if !(self.min_radius.is_finite() && self.min_radius > 0.0) {
            return Err(bad("min_radius", self.min_radius, "a finite value > 0"));
        }
        if !(self.radius_step > 0.0 && self.radius_step < 1.0) {
            return Err(bad("radius_step", self.radius_step, "a value in (0, 1)"));
        }
        Ok(())
    }
}

/// Errors of [`Pipeline::run`].
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// An option is out of range.
    #[error("invalid option {field} = {value}: expected {expected}")]
    InvalidOption {
        /// The option.
        field: String,
        /// Its value.
        value: String,
        /// What was expected.
        expected: String,
    },
    /// The observation has no pixels or no object.
    #[error("empty observation {source_name}: {rows}x{cols} mask with {pixels} object pixels")]
    EmptyObservation {
        /// The observation's source.
        source_name: String,
        /// Mask rows.
        rows: usize,
        /// Mask columns.
        cols: usize,
        /// Object pixels.
        pixels: usize,
    },
    /// Stage E failed.
    #[error("distance transform failed: {0}")]
    Edt(#[from] neusoga_edt::EdtError),
    /// Stage T failed.
    #[error("topology stage failed: {0}")]
    Topology(#[from] neusoga_topo::TopoError),
    /// Stage P failed.
    #[error("segmentation stage failed: {0}")]
    Segmentation(#[from] neusoga_percept::PerceptError),
    /// Stage G failed.
    #[error("geometry stage failed: {0}")]
    Geometry(#[from] neusoga_scalespace::GeomError),
    /// Stage S failed.
    #[error("symbol stage failed: {0}")]
    Symbol(#[from] neusoga_areaspline::SplineError),
    /// Composition failed.
    #[error("composition failed: {0}")]
    Composition(String),
}

/// Time spent in each stage, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Timings {
    /// EDT of the mask.
    pub edt: f64,
    /// Topology (components, holes, cores, voids).
    pub topology: f64,
    /// Segmentation.
    pub segmentation: f64,
    /// Geometry (tracing, fusion, simplification).
    pub geometry: f64,
    /// Symbol: area splines and `{G ≥ 1/2}`, including Betti-check iterations.
    pub symbol: f64,
    /// The field raster G at pixel centres (0 when [`PipelineOptions::field`] is off).
    pub field: f64,
    /// Boundary curve F = 0.
    pub level_set: f64,
    /// Metrics.
    pub metrics: f64,
    /// Wall time of the whole run. Stages may overlap: with a segmenter that keeps the mask
    /// ([`Segmenter::keeps_mask`], e.g. the identity) the geometry of the mask runs concurrently
    /// with the EDT and the topology, and the first synthesis (counted in `symbol`) with the
    /// segmentation, so the stage times can add up to more.
    pub total: f64,
}

/// The kernel that was chosen and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KernelChoice {
    /// Degree d.
    pub degree: usize,
    /// Knot spacing h, px.
    pub h: f64,
    /// Support radius R = (d+1)h/2, px.
    pub radius: f64,
    /// σ = h·√((d+1)/12), px.
    pub sigma: f64,
    /// The radius the error budget allows (`None` when R was given).
    pub radius_from_error: Option<f64>,
    /// The radius the smallest feature allows (`None` when R was given).
    pub radius_from_features: Option<f64>,
    /// The first radius tried.
    pub initial_radius: f64,
    /// Radii tried by the Betti check, in the order tried (bisection: not necessarily
    /// decreasing; the chosen one is [`KernelChoice::radius`]).
    pub tried: Vec<f64>,
    /// Why this radius.
    pub reason: String,
}

/// The geometry-stage parameters used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parameters {
    /// The mode.
    pub preset: Preset,
    /// E, px (error-bounded mode; the nominal 1 px for the paper preset).
    pub max_error: f64,
    /// The size factor size/512 that the σ's were scaled by.
    pub scale: f64,
    /// The geometry options passed to stage G.
    pub geometry: GeometryOptions,
}

/// The geometry of the parts (stage G output).
#[derive(Debug, Clone)]
pub enum PartsGeometry {
    /// One abstraction per part (one part, or overlapping parts).
    Separate(Vec<MaskGeometry>),
    /// A true partition with shared arcs.
    Partition(Box<PartitionGeometry>),
}

/// Metrics of the model against the observation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// IoU of the observation mask and `{G ≥ 1/2}` at pixel centres.
    pub iou: f64,
    /// Distances between the observation's pixel boundary and the curve F = 0 (`None` for an
    /// empty curve).
    pub distance: Option<CurveDistance>,
    /// Betti numbers of the observation.
    pub betti_observation: Betti,
    /// Betti numbers of `{G ≥ 1/2}`.
    pub betti_model: Betti,
    /// Parts in the model.
    pub parts: usize,
    /// Control rings in the model (all parts).
    pub rings: usize,
    /// Control points in the model (all parts).
    pub control_points: usize,
    /// Boundary pixels of the observation.
    pub boundary_pixels: usize,
    /// Input points (points of a cloud, mesh vertices, ...; 0 when not applicable).
    pub input_points: usize,
    /// (input points, or boundary pixels when there are none) per control point.
    pub compression: f64,
    /// Holes of the observation missing from the model, and components, with the reason.
    pub lost: Vec<String>,
}

/// Everything [`Pipeline::run`] produced.
#[derive(Debug, Clone)]
pub struct Abstraction {
    /// The observation mask.
    pub mask: Array2<bool>,
    /// The observation's RGB image, when it has one (panel 1 of `stages.png`, SAM's input).
    pub image: Option<image::RgbImage>,
    /// EDT of the mask (px): the distance of each object pixel to the nearest background pixel
    /// of the image; for a mask without background (the object fills the canvas), to the
    /// outside of the image (then the border is the object's boundary, as in stage G).
    pub edt: Array2<f32>,
    /// Stage T.
    pub topology: Topology,
    /// Stage P.
    pub segmentation: Segmentation,
    /// What the partition step changed in the segmenter's parts (`None` when it did not run:
    /// the identity, or a union composition).
    pub partition: Option<PartitionReport>,
    /// The segmenter's sub-steps and their times ([`Segmenter::steps`]), and the partition
    /// step's (`partition_check`).
    pub segmentation_steps: Vec<Step>,
    /// Stage G.
    pub geometry: PartsGeometry,
    /// Control rings per part (pixel coordinates, oriented).
    pub part_rings: Vec<Vec<Vec<Point2<f64>>>>,
    /// Area spline per part.
    pub splines: Vec<AreaSpline>,
    /// The symbolic model in pixel coordinates (what `model.json` holds).
    pub model: Model,
    /// How the parts compose.
    pub composition: CompositionMode,
    /// Field G sampled at pixel centres, `[row, col]` (0 × 0 when [`PipelineOptions::field`]
    /// is off).
    pub field: Array2<f64>,
    /// `{G ≥ 1/2}` at pixel centres, `[row, col]`: the model's mask (what the Betti check and
    /// the IoU use).
    pub model_mask: Array2<bool>,
    /// The boundary F = 0 (closed rings, pixel coordinates); empty without metrics.
    pub boundary: Vec<Vec<Point2<f64>>>,
    /// The kernel.
    pub kernel: KernelChoice,
    /// Stage-G parameters.
    pub parameters: Parameters,
    /// Metrics (`None` when disabled).
    pub metrics: Option<Metrics>,
    /// Per-stage timings.
    pub timings: Timings,
    /// The segmenter's name.
    pub segmenter: String,
}

/// The pipeline: a segmenter, a topology extractor and options.
///
/// `Send`: a pipeline can be moved to another thread (the segmenter and the extractor are
/// `Send`), and [`Pipeline::run`] uses that to run on one of rayon's workers.
pub struct Pipeline {
    segmenter: Box<dyn Segmenter + Send>,
    extractor: Box<dyn TopologyExtractor + Send>,
    /// The partition step of [`Overlap::Partition`]. Default [`Partitioner::default`].
    pub partitioner: Partitioner,
    /// The options.
    pub options: PipelineOptions,
}

impl std::fmt::Debug for Pipeline {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pipeline")
            .field("segmenter", &self.segmenter.name())
            .field("options", &self.options)
            .finish()
    }
}

impl Default for Pipeline {
    fn default() -> Self {
        Pipeline::new(PipelineOptions::default())
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// σ scaling factor for an observation of `rows × cols` px: `max(rows, cols) / 512`, at least 1
/// in the error-bounded mode (so small canvases keep the paper's σ's).
fn size_scale(rows: usize, cols: usize) -> f64 {
    rows.max(cols) as f64 / 512.0
}

/// One synthesis of the radius search: the model, its field (`None` when `{G ≥ 1/2}` came
/// from the convolution of traced contours, which does not need it: it is built for the chosen
/// synthesis only), `{G ≥ 1/2}`, the kernel, and whether the Betti numbers were kept.
type Synthesis = (Model, Option<ModelField>, Array2<bool>, Kernel, bool);

/// A synthesis before the check: [`Synthesis`] without the verdict.
type Rendered = (Model, Option<ModelField>, Array2<bool>, Kernel);

impl Pipeline {
    /// A pipeline with the identity segmenter and the default topology extractor.
    pub fn new(options: PipelineOptions) -> Self {
        Pipeline {
            segmenter: Box::new(IdentitySegmenter),
            extractor: Box::new(DefaultExtractor::default()),
            partitioner: Partitioner::default(),
            options,
        }
    }

    /// Replace the segmenter.
    pub fn with_segmenter(mut self, segmenter: Box<dyn Segmenter + Send>) -> Self {
        self.segmenter = segmenter;
        self
    }

    /// Replace the topology extractor.
    pub fn with_extractor(mut self, extractor: Box<dyn TopologyExtractor + Send>) -> Self {
        self.extractor = extractor;
        self
    }

    /// The segmenter's name.
    pub fn segmenter_name(&self) -> &str {
        self.segmenter.name()
    }

    /// The geometry parameters for an observation of `rows × cols` px.
    pub fn parameters(&self, rows: usize, cols: usize) -> Parameters {
        let o = &self.options;
        let s = size_scale(rows, cols);
        let mut g = GeometryOptions::default();
        let (e, scale) = match o.preset {
            Preset::Paper => {
                g.fusion.sigma_coarse *= s;
                g.fusion.sigma_fine *= s;
                g.fusion.sigma_weight *= s;
                (1.0, s)
            }
            Preset::ErrorBounded => {
                let s = s.max(1.0);
                g.fusion.sigma_coarse *= s;
                g.fusion.sigma_fine *= s;
                g.fusion.sigma_weight *= s;
                g.fusion.sigma_fine = g.fusion.sigma_fine.min(SIGMA_FINE_FACTOR * o.max_error);
                g.fusion.tau = TAU_FACTOR * o.max_error;
                g.dp_tolerance = DP_FACTOR * o.max_error;
                // Keep every ring down to a single pixel (perimeter 2.83, area 0.5): the Betti
                // check then lowers R until such small holes and specks survive.
                g.min_ring_length = MIN_RING_LENGTH;
                g.min_ring_area = MIN_RING_AREA;
                // ... and keep one-pixel holes, specks and slits as traced, so that their pixel
                // centres stay inside their rings (smoothing and DP would pinch them)
                g.keep_traced_area = KEEP_TRACED_AREA;
                g.keep_traced_width = KEEP_TRACED_WIDTH;
                g.min_area_ratio = MIN_AREA_RATIO;
                (o.max_error, s)
            }
        };
        if let Some(custom) = o.geometry {
            g = custom;
        }
        Parameters {
            preset: o.preset,
            max_error: e,
            scale,
            geometry: g,
        }
    }

    /// Stage G for the segmentation's parts: one part, a partition (shared arcs), or
    /// separately abstracted overlapping parts.
    #[allow(clippy::type_complexity)]
    fn geometry(
        &self,
        segmentation: &Segmentation,
        geometry_options: &GeometryOptions,
        rows: usize,
        cols: usize,
    ) -> Result<(PartsGeometry, Vec<Vec<Vec<Point2<f64>>>>, CompositionMode), PipelineError> {
        Ok(if segmentation.parts.len() == 1 {
            let g = neusoga_scalespace::abstract_mask(
                segmentation.parts[0].mask.view(),
                geometry_options,
            )?;
            let rings = vec![g.rings.clone()];
            (
                PartsGeometry::Separate(vec![g]),
                rings,
                CompositionMode::Sum,
            )
        } else if segmentation.partition {
            // the union as one part, whose control polygons the partition keeps: the sum of
            // the parts is then the one-part model's field
            let labels = segmentation.labels(rows, cols);
            let union = labels.mapv(|l| l != 0);
            let whole = neusoga_scalespace::abstract_mask(union.view(), geometry_options)?;
            let (pg, _) = neusoga_scalespace::abstract_partition_within(
                labels.view(),
                &whole,
                geometry_options,
            )?;
            let rings = pg.parts.clone();
            (
                PartsGeometry::Partition(Box::new(pg)),
                rings,
                CompositionMode::Sum,
            )
        } else {
            let mut gs = Vec::new();
            for p in &segmentation.parts {
                gs.push(neusoga_scalespace::abstract_mask(
                    p.mask.view(),
                    geometry_options,
                )?);
            }
            let rings = gs.iter().map(|g| g.rings.clone()).collect();
            let comp = match self.options.overlap {
                Overlap::SmoothUnion | Overlap::Partition => CompositionMode::SmoothUnion,
                Overlap::RUnion => CompositionMode::RUnion,
            };
            (PartsGeometry::Separate(gs), rings, comp)
        })
    }

    /// The Betti-check search over the candidate radii: the first (largest) radius whose
    /// `{G ≥ 1/2}` has the Betti numbers `target` (and passes the boundary check): R₀, then R₁,
    /// then the floor, then bisection. Returns the model, its mask, the kernel, and whether the
    /// topology was kept, and whether the search gave up after R₀: with `give_up`, when R₀
    /// fails and the control polygons themselves fail the check at the pixel centres
    /// ([`polygons_pass`]), no smaller radius is tried (the caller has a fallback). `hint`: the
    /// index of the radius expected to be the answer when R₀ fails (from the smallest void);
    /// it is tried second, then the radius above it, or the floor, then bisection, instead of
    /// R₁, the floor, bisection: the same answer when the check passes exactly below some
    /// radius, in fewer syntheses when the hint is right. `first`: the synthesis at
    /// `radii[0]`, when it was computed beforehand (beside the segmentation).
    #[allow(clippy::too_many_arguments)]
    fn radius_search(
        &self,
        part_rings: &[Vec<Vec<Point2<f64>>>],
        radii: &[f64],
        check: &Check<'_>,
        composition: CompositionMode,
        grid: &Grid,
        tried: &mut Vec<f64>,
        first: Option<Synthesis>,
        give_up: bool,
        hint: Option<usize>,
        traced: Option<TracedRegion<'_>>,
    ) -> Result<(Synthesis, bool), PipelineError> {
        let options = &self.options;
        let precomputed = first.inspect(|_| tried.push(radii[0]));
        let mut synthesise = |k: usize| -> Result<Synthesis, PipelineError> {
            tried.push(radii[k]);
            synthesise(
                options,
                part_rings,
                radii[k],
                check,
                composition,
                grid,
                traced,
            )
        };
        let first = match precomputed {
            Some(f) => f,
            None => synthesise(0)?,
        };
        let last_k = radii.len() - 1;
        if first.4 || last_k == 0 {
            return Ok((first, false));
        }
        if give_up && !polygons_pass(part_rings, check) {
            return Ok((first, true));
        }
        // the largest passing radius between a failing index `lo` and a passing `hi`
        fn bisect(
            synthesise: &mut impl FnMut(usize) -> Result<Synthesis, PipelineError>,
            mut lo: usize,
            mut hi: usize,
            mut best: Synthesis,
        ) -> Result<(Synthesis, bool), PipelineError> {
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                let r = synthesise(mid)?;
                if r.4 {
                    hi = mid;
                    best = r;
                } else {
                    lo = mid;
                }
            }
            Ok((best, false))
        }
        if let Some(h) = hint.filter(|&h| h >= 2 && h <= last_k) {
            // the hinted radius, then the one above it (the usual case: the hint is the answer)
            // or the floor, then bisection
            let at_hint = synthesise(h)?;
            if at_hint.4 {
                let above = synthesise(h - 1)?;
                return if above.4 {
                    bisect(&mut synthesise, 0, h - 1, above)
                } else {
                    Ok((at_hint, false))
                };
            }
            if h == last_k {
                return Ok((at_hint, false));
            }
            let at_floor = synthesise(last_k)?;
            return if at_floor.4 {
                bisect(&mut synthesise, h, last_k, at_floor)
            } else {
                Ok((at_floor, false))
            };
        }
        // one step down first (the usual case: a slightly smaller kernel suffices), then the
        // floor, then bisection between the two
        let second = synthesise(1)?;
        if second.4 || last_k == 1 {
            return Ok((second, false));
        }
        let at_floor = synthesise(last_k)?;
        if !at_floor.4 {
            // no radius keeps the topology: the floor loses the least (reported in `lost`)
            return Ok((at_floor, false));
        }
        bisect(&mut synthesise, 1, last_k, at_floor)
    }

    /// Stages E and T, timed into `timings`.
    fn front(
        &mut self,
        obs: &Observation,
        timings: &mut Timings,
    ) -> Result<(Array2<f32>, Topology), PipelineError> {
        let mask = &obs.mask;
        // A mask without background (the object fills the canvas) gets its distances to the
        // outside of the image, whose border is then the object's boundary, as stage G closes
        // shapes at the border; otherwise every distance would be +∞ (no core, and a distance
        // array no segmenter accepts). `any` stops at the first background pixel.
        let edt_options =
            EdtOptions::default().with_outside_is_background(!mask.iter().any(|&b| !b));
        let transform = move || neusoga_edt::distance_transform_with(mask.view(), &edt_options);
        // EDT, and beside it (on this thread, which would otherwise wait for rayon's workers)
        // the labelling, when the extractor can take one computed beforehand.
        let t = Instant::now();
        let mut edt_ms = 0.0;
        let mut edt = None;
        let labels = rayon::in_place_scope(|s| {
            let (edt, edt_ms) = (&mut edt, &mut edt_ms);
            s.spawn(move |_| {
                *edt = Some(transform());
                *edt_ms = ms(t);
            });
            let conn = self.extractor.labelling_connectivity()?;
            let t_l = Instant::now();
            Some((RunLabels::new(mask.view(), conn), ms(t_l)))
        });
        let edt = match edt {
            Some(e) => e?,
            None => transform()?,
        };
        timings.edt = edt_ms;

        // Topology (the labelling counts here, although it ran beside the EDT).
        let t = Instant::now();
        let topology = match &labels {
            Some((l, _)) => self
                .extractor
                .extract_labelled(mask.view(), edt.view(), l)?,
            None => self.extractor.extract(mask.view(), edt.view())?,
        };
        timings.topology = ms(t) + labels.as_ref().map_or(0.0, |l| l.1);

        Ok((edt, topology))
    }

    /// Run every stage on `obs`.
    ///
    /// Called from outside rayon's pool, the run moves onto one of its workers (the calling
    /// thread waits): there, the stages' parallel parts are tasks on that worker's own queue,
    /// which it goes on with itself when no other worker has taken them, instead of waiting
    /// for a sleeping worker to wake up at every hand-over.
    pub fn run(&mut self, obs: &Observation) -> Result<Abstraction, PipelineError> {
        if rayon::current_thread_index().is_some() {
            self.run_on_worker(obs)
        } else {
            rayon::scope(|_| self.run_on_worker(obs))
        }
    }

    /// [`Pipeline::run`] on the current thread.
    fn run_on_worker(&mut self, obs: &Observation) -> Result<Abstraction, PipelineError> {
        self.options.validate()?;
        let mask = &obs.mask;
        let (rows, cols) = mask.dim();
        // the search stops at the first object pixel: the error is raised only when there is none
        if rows == 0 || cols == 0 || !any_object(mask) {
            return Err(PipelineError::EmptyObservation {
                source_name: obs.source.clone(),
                rows,
                cols,
                pixels: 0,
            });
        }
        let mut timings = Timings::default();
        let t_run = Instant::now();
        let mut params = self.parameters(rows, cols);

        // With a segmenter that keeps the mask, stage G of the mask does not wait for stages
        // E, T and the segmentation: it runs on the other core meanwhile. Right after it, on
        // that core, the first synthesis of the Betti check is rendered: at R₀ if stages E and
        // T are done by then, else at the radius the cores most likely give, the error
        // budget's (or the given radius), when the mask is thick enough for that (`thick`).
        // Only its check is left for after the segmentation; a rendering at another radius
        // than R₀ is discarded. All of it is used only if the segmentation is indeed the mask
        // as one part.
        let speculate = self.segmenter.keeps_mask();
        let d = self.options.degree;
        let r_err = 0.5 * (d as f64 + 1.0) * CORNER_FACTOR * params.max_error / corner_cut(d);
        let guess = self
            .options
            .radius
            .unwrap_or_else(|| r_err.max(self.options.min_radius));
        // the first radius itself, once stages E and T are done
        let known = std::sync::OnceLock::new();
        let grid = Grid::pixel_centers(cols, rows);
        let mut early: Option<(Result<MaskGeometry, GeomError>, f64)> = None;
        let mut early_render: Option<(f64, Result<Rendered, PipelineError>, f64)> = None;
        // (`front` borrows the pipeline mutably)
        let options = self.options.clone();
        let (edt, topology) = rayon::in_place_scope(|s| {
            if speculate {
                let (early, early_render) = (&mut early, &mut early_render);
                let (options, g, grid, known) = (&options, &params.geometry, &grid, &known);
                s.spawn(move |_| {
                    let t = Instant::now();
                    let r = neusoga_scalespace::abstract_mask(mask.view(), g);
                    let ms_g = ms(t);
                    if let Ok(g) = &r {
                        let t = Instant::now();
                        let radius = match known.get() {
                            Some(&r0) => Some(r0),
                            None => thick(&g.contours, guess).then_some(guess),
                        };
                        if let Some(radius) = radius {
                            let part = std::slice::from_ref(&g.rings);
                            let rendered = render(
                                options,
                                part,
                                radius,
                                obs,
                                CompositionMode::Sum,
                                grid,
                                None,
                            );
                            *early_render = Some((radius, rendered, ms(t)));
                        }
                    }
                    *early = Some((r, ms_g));
                });
            }
            let front = self.front(obs, &mut timings);
            if let Ok((_, topology)) = &front {
                // (ignored when already set: it is set only here)
                let _ = known.set(first_radius(&options, r_err, topology).0);
            }
            front
        })?;

        // The kernel radii of the Betti check (from the topology's cores).
        let betti_obs = topology.betti;
        let conn = topology.connectivity;
        // The smallest void radius bounds the first radius of the traced fallback's search (below)
        let min_void = smallest_radius(topology.voids.iter().map(|v| v.radius));
        let (initial, from_error, from_features) = first_radius(&self.options, r_err, &topology);
        // Candidate radii R₀·step^k down to the floor; the Betti check picks the first (largest)
        // that keeps the topology: R₀, then R₁, then the floor, then bisection over k between
        // them (at most 3 + ⌈log₂ K⌉ syntheses instead of K + 1; usually 1 or 2).
        let floor = self.options.min_radius;
        let ladder = |first: f64| {
            let mut radii = vec![first];
            if self.options.betti_check {
                while let Some(&last) = radii.last().filter(|&&r| r > floor * (1.0 + 1e-12)) {
                    radii.push((last * self.options.radius_step).max(floor));
                }
            }
            radii
        };
        let radii = ladder(initial);

        // The early geometry as one part, and its stage G error (reported only if it is used).
        let mut early_error = None;
        let early = match early {
            Some((Ok(g), ms_g)) => {
                let rings: Vec<Vec<Vec<Point2<f64>>>> = vec![g.rings.clone()];
                Some((PartsGeometry::Separate(vec![g]), rings, ms_g))
            }
            Some((Err(e), _)) => {
                early_error = Some(e);
                None
            }
            None => None,
        };

        // Segmentation on this thread, and beside it, on rayon's workers, the synthesis at R₀
        // from the early geometry.
        let mut first: Option<(Result<Synthesis, PipelineError>, f64)> = None;
        let segmentation = {
            let options = &self.options;
            let segmenter = &mut self.segmenter;
            let partitioner = &self.partitioner;
            let (grid, radius, early, edt, topology) = (&grid, radii[0], &early, &edt, &topology);
            rayon::in_place_scope(|s| {
                if let Some((g, rings, _)) = early {
                    let first = &mut first;
                    // the rendering done beside stages E and T, if at this radius
                    let rendered = early_render
                        .take()
                        .filter(|e| e.0 == radius)
                        .map(|(_, r, ms_r)| (r, ms_r));
                    s.spawn(move |_| {
                        let t = Instant::now();
                        let check = Check {
                            options,
                            obs,
                            observed: betti_obs,
                            target: achievable_betti(betti_obs, g),
                            conn,
                        };
                        let (r, before) = match rendered {
                            Some((r, ms_r)) => (r.map(|x| checked(x, &check)), ms_r),
                            None => (
                                synthesise(
                                    options,
                                    rings,
                                    radius,
                                    &check,
                                    CompositionMode::Sum,
                                    grid,
                                    None,
                                ),
                                0.0,
                            ),
                        };
                        *first = Some((r, before + ms(t)));
                    });
                }
                segment(
                    segmenter.as_mut(),
                    (options.overlap, partitioner),
                    obs,
                    edt,
                    topology,
                )
            })
        };
        let ((segmentation, partition, segmentation_steps), segmentation_ms) = segmentation?;
        timings.segmentation = segmentation_ms;
        let is_mask = segmentation.parts.len() == 1 && same_mask(&segmentation.parts[0].mask, mask);

        // Geometry.
        let t = Instant::now();
        let mut first_ms = 0.0;
        let (mut geometry, mut part_rings, composition, first) = match (is_mask, early, early_error)
        {
            (true, _, Some(e)) => return Err(e.into()),
            (true, Some((g, rings, ms_g)), None) => {
                timings.geometry = ms_g;
                let first = match first {
                    Some((r, ms_s)) => {
                        first_ms = ms_s;
                        Some(r?)
                    }
                    None => None,
                };
                (g, rings, CompositionMode::Sum, first)
            }
            _ => {
                let (g, rings, c) = self.geometry(&segmentation, &params.geometry, rows, cols)?;
                timings.geometry = ms(t);
                (g, rings, c, None)
            }
        };

        // Symbol, with the Betti check (the synthesis beside the segmentation counts here).
        let t = Instant::now();
        // The topology the control polygons can carry: the observation's, less the rings that
        // stage G dropped (reported in `lost`); reducing R cannot bring those back.
        let check_for = |geometry: &PartsGeometry| Check {
            options: &self.options,
            obs,
            observed: betti_obs,
            target: achievable_betti(betti_obs, geometry),
            conn,
        };
        // Error-bounded mode: if the fitted control polygons lose the topology (or a part
        // thinner than the kernel) at every radius down to the floor (a pinched neck or slit
        // the check cannot restore), stage G again with every ring kept as traced, whose pixel
        // centres stay inside at R ≤ 1/2 px.
        let can_fall_back = self.options.betti_check
            && self.options.preset == Preset::ErrorBounded
            && self.options.geometry.is_none();
        let mut tried = Vec::new();
        let check = check_for(&geometry);
        // when R₀ fails, a one-pixel hole is the usual cause: the first radius not above the
        // smallest void radius is tried next
        let void_hint = radii.iter().position(|&r| r <= min_void * (1.0 + 1e-12));
        let ((mut model, mut field_g, mut model_mask, mut kernel, ok), gave_up) = self
            .radius_search(
                &part_rings,
                &radii,
                &check,
                composition,
                &grid,
                &mut tried,
                first,
                can_fall_back,
                void_hint,
                None,
            )?;
        let mut traced_fallback = false;
        let mut traced_start = None;
        let mut extra_geometry = 0.0;
        if !ok && can_fall_back {
            let t_geom = Instant::now();
            let mut g = params.geometry;
            g.keep_traced_area = f64::MAX;
            let (g2, r2) = match &geometry {
                // the same traced rings and fusions, only simplified differently
                PartsGeometry::Separate(gs) => {
                    let gs2 = gs
                        .iter()
                        .map(|x| neusoga_scalespace::refit(x, &params.geometry, &g))
                        .collect::<Result<Vec<_>, _>>()?;
                    let rings = gs2.iter().map(|x| x.rings.clone()).collect();
                    (PartsGeometry::Separate(gs2), rings)
                }
                PartsGeometry::Partition(_) => {
                    let (g2, r2, _) = self.geometry(&segmentation, &g, rows, cols)?;
                    (g2, r2)
                }
            };
            extra_geometry = ms(t_geom);
            let check2 = check_for(&g2);
            // Traced contours reproduce every pixel-scale hole, which fills once R exceeds about
            // the hole's radius (a one-pixel hole: void radius 1, kept up to R ≈ 1.1): their
            // search starts at most at the smallest void radius.
            let traced_radii = match self.options.radius {
                None if min_void < initial => {
                    traced_start = Some(min_void.max(floor));
                    ladder(min_void.max(floor))
                }
                _ => radii.clone(),
            };
            // one part of traced contours of the observation: {G ≥ 1/2} by convolution
            let region = if is_mask {
                TracedRegion::of(&g2, mask, composition, &g)
            } else {
                None
            };
            let ((m2, f2, mask2, k2, ok2), _) = self.radius_search(
                &r2,
                &traced_radii,
                &check2,
                composition,
                &grid,
                &mut tried,
                None,
                false,
                None,
                region,
            )?;
            if ok2 {
                (geometry, part_rings, model, field_g, model_mask, kernel) =
                    (g2, r2, m2, f2, mask2, k2);
                params.geometry = g;
                traced_fallback = true;
            } else if gave_up {
                // as if the fitted search had gone on: its floor loses the least
                let floor_r = radii[radii.len() - 1];
                tried.push(floor_r);
                (model, field_g, model_mask, kernel, _) = synthesise(
                    &self.options,
                    &part_rings,
                    floor_r,
                    &check,
                    composition,
                    &grid,
                    None,
                )?;
            }
        }
        // the chosen synthesis's field, when its mask came by convolution
        let field_g = match field_g {
            Some(f) => f,
            None => model.field()?,
        };
        // the fallback's stage G counts as geometry, its syntheses as symbol
        timings.geometry += extra_geometry;
        timings.symbol = ms(t) - extra_geometry + first_ms;
        let t = Instant::now();
        let field = if self.options.field {
            compose_raster(&model, &grid)?
        } else {
            Array2::zeros((0, 0))
        };
        timings.field = ms(t);
        let mut reason = match (self.options.radius, from_error, from_features) {
            (Some(r), _, _) => format!("given: R = {r}"),
            (None, Some(re), Some(rf)) => {
                if re <= rf {
                    format!(
                        "error budget: R = {re:.3} px keeps the corner rounding within {:.3} px ({}·E)",
                        CORNER_FACTOR * params.max_error,
                        CORNER_FACTOR
                    )
                } else {
                    format!("feature size: R = {rf:.3} px, the smallest core radius (error budget allowed {re:.3})")
                }
            }
            _ => String::new(),
        };
        if tried.len() > 1 {
            let check = match boundary_reach(&self.options) {
                Some(reach) => format!(
                    "the Betti and boundary check (boundaries within 2E + √2 = {reach:.2} px of each other)"
                ),
                None => "the Betti check".to_string(),
            };
            if !reason.is_empty() {
                reason.push_str("; ");
            }
            let order = if void_hint.is_some_and(|h| h >= 2) {
                format!("the first at or below the smallest void radius {min_void:.3} next, then the one above or bisection")
            } else {
                "next step, floor, bisection".to_string()
            };
            reason.push_str(&format!(
                "{check} tried {} radii (R·{}^k down to {}: {order}) and chose R = {:.3}",
                tried.len(),
                self.options.radius_step,
                self.options.min_radius,
                kernel.radius()
            ));
        }
        let reason = match (traced_fallback, gave_up) {
            (true, true) => format!("{reason}; the fitted control polygons fail the check even at the pixel centres (R → 0), so every ring keeps its traced contour"),
            (true, false) => format!("{reason}; no radius kept the topology with the fitted control polygons, so every ring keeps its traced contour"),
            _ => reason,
        };
        let reason = match traced_start {
            Some(r) if traced_fallback => {
                format!("{reason} (their search starts at the smallest void radius, R = {r:.3})")
            }
            _ => reason,
        };
        let kernel_choice = KernelChoice {
            degree: kernel.degree(),
            h: kernel.h(),
            radius: kernel.radius(),
            sigma: kernel.sigma(),
            radius_from_error: from_error,
            radius_from_features: from_features,
            initial_radius: initial,
            tried,
            reason,
        };

        // Boundary curve and metrics.
        let mut boundary = Vec::new();
        let mut metrics_out = None;
        if self.options.metrics {
            let t = Instant::now();
            boundary = boundary_curve(&model, rows, cols)?;
            timings.level_set = ms(t);
            let t = Instant::now();
            let betti_model = betti_numbers(model_mask.view(), conn);
            let dist = metrics::curve_distance(mask.view(), &boundary);
            let control_points: usize = part_rings.iter().flatten().map(Vec::len).sum();
            let rings_n: usize = part_rings.iter().map(Vec::len).sum();
            let boundary_pixels = metrics::boundary_pixel_count(mask.view());
            let input = if obs.input_points > 0 {
                obs.input_points
            } else {
                boundary_pixels
            };
            let mut lost = lost_features(&topology, &geometry, &model_mask, betti_model);
            if let Some(reach) = boundary_reach(&self.options) {
                if let Some(f) = metrics::far_boundary(mask.view(), model_mask.view(), reach) {
                    let (what, other) = if f.in_first {
                        ("observation's", "model's {G ≥ 1/2}")
                    } else {
                        ("model's {G ≥ 1/2}", "observation's")
                    };
                    let [r, c] = f.pixel;
                    lost.push(format!(
                        "boundary: pixel ({:.1}, {:.1}) on the {what} boundary is more than 2E + √2 = {reach:.2} px from the {other} boundary at every radius tried (a part thinner than the kernel, R = {:.3} px)",
                        c as f64 + 0.5,
                        r as f64 + 0.5,
                        kernel.radius()
                    ));
                }
            }
            metrics_out = Some(Metrics {
                iou: metrics::iou(mask.view(), model_mask.view()),
                distance: dist.hausdorff.is_finite().then_some(dist),
                betti_observation: betti_obs,
                betti_model,
                parts: part_rings.len(),
                rings: rings_n,
                control_points,
                boundary_pixels,
                input_points: obs.input_points,
                compression: metrics::compression(input, control_points),
                lost,
            });
            timings.metrics = ms(t);
        }
        timings.total = ms(t_run);
        Ok(Abstraction {
            mask: mask.clone(),
            image: obs.image.clone(),
            edt,
            topology,
            segmenter: self.segmenter.name().to_string(),
            segmentation,
            partition,
            segmentation_steps,
            geometry,
            part_rings,
            // a union's field holds the part splines, and so does a one-part sum
            splines: if !field_g.is_sum() || model.parts.len() == 1 {
                field_g.into_parts()
            } else {
                model.splines()?
            },
            model,
            composition,
            field,
            model_mask,
            boundary,
            kernel: kernel_choice,
            parameters: params,
            metrics: metrics_out,
            timings,
        })
    }
}

impl CompositionMode {
    /// The areaspline crate's composition.
    pub fn to_model(self) -> Composition {
        match self {
            CompositionMode::Sum => Composition::Sum,
            CompositionMode::SmoothUnion => Composition::SmoothUnion,
            CompositionMode::RUnion => Composition::RUnion,
        }
    }

    /// From the areaspline crate's composition.
    pub fn from_model(c: Composition) -> Self {
        match c {
            Composition::Sum => CompositionMode::Sum,
            Composition::SmoothUnion => CompositionMode::SmoothUnion,
            Composition::RUnion => CompositionMode::RUnion,
        }
    }
}

/// The symbolic model (pixel coordinates) of part rings with a kernel and a composition,
/// recording the observation's size and frame.
pub fn build_model(
    part_rings: &[Vec<Vec<Point2<f64>>>],
    kernel: &Kernel,
    composition: CompositionMode,
    width: usize,
    height: usize,
    frame: Option<&crate::observe::Frame>,
) -> Model {
    let parts = part_rings
        .iter()
        .enumerate()
        .map(|(i, rings)| ModelPart {
            id: i as u64,
            rings: rings.clone(),
        })
        .collect();
    let mut m = Model::new(kernel.clone(), parts);
    m.composition = composition.to_model();
    m.image = Some(ImageSize { width, height });
    m.frame = frame.map(|f| neusoga_areaspline::Frame {
        pixel_to_world: f.pixel_to_world,
    });
    m
}

/// Sample the composed field of a model on `grid`.
pub fn compose_raster(model: &Model, grid: &Grid) -> Result<Array2<f64>, PipelineError> {
    Ok(model.field()?.sample(grid)?)
}

/// Where [`boundary_curve`] stops its Newton steps: `|G − 1/2| ≤ 10⁻⁶`. Across a straight
/// part of the boundary `|∇G|` is the 1-D kernel's peak (`4/(3R)` for degree 3), so a vertex
/// is then within about `10⁻⁶·R` px of the exact curve, far below the metrics' `SAMPLE_STEP`
/// of 0.25 px; the library default (`10⁻¹²`) costs about one more field evaluation per vertex.
pub const CURVE_TOLERANCE: f64 = 1e-6;

/// The boundary `G = 1/2` of a model as closed rings: the field is sampled every `1/k` px,
/// `k = ⌈1 / clamp(R/2, 0.25, 1)⌉`, on a canvas grown by `⌈R + 2⌉` px on each side (so
/// curves close even for shapes touching the image border), contoured by marching squares and
/// projected by Newton steps onto the exact curve ([`neusoga_areaspline::level_set_with`]) until
/// `|G − 1/2| ≤` [`CURVE_TOLERANCE`]. The grid contains every pixel centre, so every component
/// and hole of `{G ≥ 1/2}` sampled at the pixel centres (the model mask) gets its curve,
/// however small.
pub fn boundary_curve(
    model: &Model,
    rows: usize,
    cols: usize,
) -> Result<Vec<Vec<Point2<f64>>>, PipelineError> {
    // Kernels narrower than 2 px make features smaller than a pixel: trace them on a finer grid.
    let k = (1.0 / (model.kernel.radius() / 2.0).clamp(0.25, 1.0)).ceil();
    let step = 1.0 / k;
    let pad = (model.kernel.radius() + 2.0).ceil();
    let n = |len: usize| ((len as f64 + 2.0 * pad) * k).ceil() as usize + 1;
    let grid = Grid::new(0.5 - pad, 0.5 - pad, step, step, n(cols), n(rows));
    let field = model.field()?;
    let raster = field.sample(&grid)?;
    let options = LevelSetOptions {
        tolerance: CURVE_TOLERANCE,
        ..LevelSetOptions::default()
    };
    let mut curves =
        neusoga_areaspline::level_set_with(&field, &raster, &grid, model.level, &options)?;
    curves.retain(|c| c.len() >= 3);
    Ok(curves)
}

/// What the segmentation stage gives: the segmentation, the partition step's report, and
/// the segmenter's sub-steps.
type SegmentStage = (Segmentation, Option<PartitionReport>, Vec<Step>);

/// The segmentation stage: the topology's cores and voids as prompts, the EDT as the distance
/// array; a segmenter that finds nothing falls back to the whole mask. With
/// [`Overlap::Partition`], parts other than the mask itself are made a partition of it
/// (`partitioner`, whose report is returned). Returns the time, ms.
fn segment(
    segmenter: &mut dyn Segmenter,
    (overlap, partitioner): (Overlap, &Partitioner),
    obs: &Observation,
    edt: &Array2<f32>,
    topology: &Topology,
) -> Result<(SegmentStage, f64), PipelineError> {
    let t = Instant::now();
    let mask = &obs.mask;
    let positive: Vec<Prompt> = topology
        .cores
        .iter()
        .map(|c| Prompt::new(c.center[0], c.center[1], c.radius))
        .collect();
    let negative: Vec<Prompt> = topology
        .voids
        .iter()
        .map(|v| Prompt::new(v.center[0], v.center[1], v.radius))
        .collect();
    let mut scene = Scene::new(mask.view()).with_prompts(&positive, &negative);
    // (a segmenter that keeps the mask has no use for the distances, whose check would scan
    // every pixel)
    if !segmenter.keeps_mask() {
        scene = scene.with_distance(edt.view());
    }
    if let Some(img) = &obs.image {
        scene = scene.with_image(img);
    }
    let mut segmentation = segmenter.segment(&scene)?;
    let mut steps = segmenter.steps();
    if segmentation.parts.is_empty() {
        // A segmenter that finds nothing: fall back to the whole mask.
        segmentation = IdentitySegmenter.segment(&scene)?;
    }
    let is_mask = segmentation.parts.len() == 1 && same_mask(&segmentation.parts[0].mask, mask);
    let mut report = None;
    if overlap == Overlap::Partition && !is_mask {
        let t_p = Instant::now();
        let (s, r) = partitioner.partition(mask.view(), segmentation)?;
        segmentation = s;
        report = Some(r);
        steps.push(Step {
            name: "partition_check",
            ms: ms(t_p),
            count: 1,
        });
    }
    Ok(((segmentation, report, steps), ms(t)))
}

/// What a synthesis is checked against: the observation, its Betti numbers, the Betti numbers
/// the control polygons can carry (`target`), the connectivity and the options (whether the
/// Betti check and the boundary check are on).
struct Check<'a> {
    options: &'a PipelineOptions,
    obs: &'a Observation,
    observed: Betti,
    target: Betti,
    conn: neusoga_topo::Connectivity,
}

impl Check<'_> {
    /// Whether `mask` (a candidate `{G ≥ 1/2}`) passes: its Betti numbers are `target` and,
    /// with the boundary check on, its boundary and the observation's lie within the reach of
    /// each other. A mask equal to the observation has the observation's Betti numbers and
    /// boundary, so only `observed == target` is left to check.
    ///
    /// A candidate usually differs from the observation on a few hundred pixels along the
    /// boundary. Those are listed in one comparison ([`neusoga_topo::MaskDifference`]), the
    /// boundary check looks only around them, and when they can be flipped one at a time, each
    /// a simple pixel, the candidate has the observation's Betti numbers without a labelling.
    /// Otherwise its Euler number, also from those pixels, may already differ from the
    /// target's (a filled or an opened hole); only if it does not is the candidate labelled.
    /// Beyond [`DIFFERENCE_LIMIT`] of the pixels both checks are made in full.
    fn passes(&self, mask: &Array2<bool>) -> bool {
        let options = self.options;
        if same_mask(mask, &self.obs.mask) {
            return !options.betti_check || self.observed == self.target;
        }
        let limit = mask.len() / DIFFERENCE_LIMIT;
        if let Some(d) = neusoga_topo::MaskDifference::new(self.obs.mask.view(), mask.view(), limit)
        {
            let betti_ok = || {
                if !options.betti_check {
                    return true;
                }
                let f = d.deformation(self.conn);
                if f.simple {
                    self.observed == self.target
                } else if self.observed.euler() + f.euler_change != self.target.euler() {
                    false // the Euler number b0 − b1 already differs from the target's
                } else {
                    betti_numbers(mask.view(), self.conn) == self.target
                }
            };
            let boundary_ok = || {
                boundary_reach(options).is_none_or(|reach| {
                    let far = metrics::far_boundary_among(
                        self.obs.mask.view(),
                        mask.view(),
                        reach,
                        d.differing(),
                    );
                    far.is_none()
                })
            };
            // concurrently when there is enough to do for both
            let (betti_ok, boundary_ok) = if d.differing().len() >= CONCURRENT_CHECKS {
                rayon::join(betti_ok, boundary_ok)
            } else {
                (betti_ok(), boundary_ok())
            };
            return betti_ok && boundary_ok;
        }
        self.passes_in_full(mask)
    }

    /// [`Check::passes`] by a labelling of `mask` and a comparison of the whole masks'
    /// boundaries, concurrently.
    fn passes_in_full(&self, mask: &Array2<bool>) -> bool {
        let options = self.options;
        // the Betti numbers and the boundary check, concurrently
        let (betti_ok, boundary_ok) = rayon::join(
            || !options.betti_check || betti_numbers(mask.view(), self.conn) == self.target,
            || {
                boundary_reach(options).is_none_or(|reach| {
                    metrics::far_boundary(self.obs.mask.view(), mask.view(), reach).is_none()
                })
            },
        );
        betti_ok && boundary_ok
    }
}

/// A candidate `{G ≥ 1/2}` that differs from the observation on more than one pixel in this
/// many is checked by a full labelling and a full comparison of the boundaries
/// ([`Check::passes`]).
const DIFFERENCE_LIMIT: usize = 64;

/// From this many differing pixels on, [`Check::passes`] runs its two checks concurrently.
const CONCURRENT_CHECKS: usize = 256;

/// Whether the control polygons themselves, sampled at the pixel centres (the union over the
/// parts of [`metrics::rings_mask`], the limit of `{G ≥ 1/2}` as R → 0), pass `check`.
fn polygons_pass(part_rings: &[Vec<Vec<Point2<f64>>>], check: &Check<'_>) -> bool {
    let (rows, cols) = check.obs.mask.dim();
    let mut parts = part_rings
        .iter()
        .map(|r| metrics::rings_mask(r, rows, cols));
    let Some(mut mask) = parts.next() else {
        return check.passes(&Array2::from_elem((rows, cols), false));
    };
    for m in parts {
        mask.zip_mut_with(&m, |a, &b| *a |= b);
    }
    check.passes(&mask)
}

/// Rings that are exactly the traced contours of `mask` (one part, every ring
/// [`CurveSource::Traced`], none dropped, traced with eight-connectivity if `eight`): their
/// `{G ≥ 1/2}` at the pixel centres is a convolution of the mask ([`crate::traced`]).
#[derive(Clone, Copy)]
struct TracedRegion<'a> {
    mask: &'a Array2<bool>,
    eight: bool,
}

impl<'a> TracedRegion<'a> {
    /// The region of `geometry` when it is one part of traced contours of `mask`, summed.
    fn of(
        geometry: &PartsGeometry,
        mask: &'a Array2<bool>,
        composition: CompositionMode,
        options: &GeometryOptions,
    ) -> Option<TracedRegion<'a>> {
        match geometry {
            PartsGeometry::Separate(gs) if gs.len() == 1 && composition == CompositionMode::Sum => {
                let g = &gs[0];
                (g.dropped.is_empty() && g.reports.iter().all(|r| r.source == CurveSource::Traced))
                    .then_some(TracedRegion {
                        mask,
                        eight: options.connectivity == neusoga_scalespace::Connectivity::Eight,
                    })
            }
            _ => None,
        }
    }
}

/// Whether every component that `contours` bound (an outer ring less the holes directly in
/// it) has an area of at least `r` times its perimeter, holes included: a strip of
/// half-width `r` has about that ratio, and a disc of radius `2r`. A mask this thick has,
/// most likely, no structural core of a radius below `r` (a thinner part or component brings
/// the ratio of its component down), so that the first radius of the Betti check is the
/// error budget's.
fn thick(contours: &[neusoga_scalespace::Contour], r: f64) -> bool {
    let mut area = vec![0.0f64; contours.len()];
    let mut perimeter = vec![0.0f64; contours.len()];
    for (i, c) in contours.iter().enumerate() {
        let k = if c.is_hole {
            match c.parent {
                Some(k) if k < contours.len() => k,
                _ => continue,
            }
        } else {
            i
        };
        // (holes have negative areas)
        area[k] += c.signed_area;
        perimeter[k] += c.length();
    }
    contours
        .iter()
        .zip(area.iter().zip(&perimeter))
        .all(|(c, (&a, &p))| c.is_hole || a >= r * p)
}

/// The smallest finite positive radius (+∞ without one).
fn smallest_radius(radii: impl Iterator<Item = f64>) -> f64 {
    radii
        .filter(|r| r.is_finite() && *r > 0.0)
        .fold(f64::INFINITY, f64::min)
}

/// The first kernel radius R₀ of the Betti check, with the radii the error budget and the
/// feature size allow (`None` when the radius is given): the given one, else the error
/// budget's `r_err` bounded by the smallest core radius, at least `min_radius`.
fn first_radius(
    options: &PipelineOptions,
    r_err: f64,
    topology: &Topology,
) -> (f64, Option<f64>, Option<f64>) {
    match options.radius {
        Some(r) => (r, None, None),
        None => {
            let min_core = smallest_radius(topology.cores.iter().map(|c| c.radius));
            let r_feat = if min_core.is_finite() {
                min_core.max(options.min_radius)
            } else {
                r_err
            };
            (
                r_err.min(r_feat).max(options.min_radius),
                Some(r_err),
                Some(r_feat),
            )
        }
    }
}

/// One synthesis of the Betti-check search: the model at `radius`, its field (not built when
/// `{G ≥ 1/2}` comes by convolution), `{G ≥ 1/2}` on `grid`, the kernel, and whether the mask
/// passes `check` ([`Check::passes`]). `traced`: the rings' region when they are traced
/// contours (`grid` is then the pixel centres of its mask).
fn synthesise(
    options: &PipelineOptions,
    part_rings: &[Vec<Vec<Point2<f64>>>],
    radius: f64,
    check: &Check<'_>,
    composition: CompositionMode,
    grid: &Grid,
    traced: Option<TracedRegion<'_>>,
) -> Result<Synthesis, PipelineError> {
    let rendered = render(
        options,
        part_rings,
        radius,
        check.obs,
        composition,
        grid,
        traced,
    )?;
    Ok(checked(rendered, check))
}

/// A rendered synthesis with the verdict of `check` on its `{G ≥ 1/2}`.
fn checked((model, field, model_mask, kernel): Rendered, check: &Check<'_>) -> Synthesis {
    let ok = check.passes(&model_mask);
    (model, field, model_mask, kernel, ok)
}

/// The model of `part_rings` with the kernel of radius `radius`, and its `{G ≥ 1/2}` at the
/// pixel centres of `obs` (`grid`), before any check.
fn render(
    options: &PipelineOptions,
    part_rings: &[Vec<Vec<Point2<f64>>>],
    radius: f64,
    obs: &Observation,
    composition: CompositionMode,
    grid: &Grid,
    traced: Option<TracedRegion<'_>>,
) -> Result<Rendered, PipelineError> {
    let (rows, cols) = obs.mask.dim();
    let kernel = Kernel::from_radius(options.degree, radius)?;
    let model = build_model(
        part_rings,
        &kernel,
        composition,
        cols,
        rows,
        Some(&obs.frame),
    );
    // {G ≥ 1/2} directly: G is evaluated only near the control polygons, or for traced
    // contours by convolution of their mask (the closed form decides near-ties; LEVEL is 1/2)
    let by_convolution =
        traced.and_then(|t| crate::traced::traced_level_mask(t.mask, t.eight, &kernel));
    let (field, model_mask) = match by_convolution {
        Some(m) => (None, m),
        None => {
            let field = model.field()?;
            let m = field.sample_mask(grid, LEVEL)?;
            (Some(field), m)
        }
    };
    Ok((model, field, model_mask, kernel))
}

/// The reach of the boundary check, `2E + √2` px: with the check on in the error-bounded mode,
/// a synthesis passes only if the boundaries of the observation and of `{G ≥ 1/2}` lie within
/// it of each other ([`metrics::far_boundary`]); `None` otherwise.
fn boundary_reach(options: &PipelineOptions) -> Option<f64> {
    (options.betti_check && options.preset == Preset::ErrorBounded)
        .then_some(2.0 * options.max_error + std::f64::consts::SQRT_2)
}

/// Whether `mask` has a `true` pixel: 64 pixels per vectorised test in standard layout (an
/// object far down a large canvas costs a fraction of a pixel-by-pixel search).
fn any_object(mask: &Array2<bool>) -> bool {
    match mask.as_slice() {
        Some(s) => s.chunks(64).any(|c| c.iter().fold(false, |a, &b| a | b)),
        None => mask.iter().any(|&b| b),
    }
}

/// `a == b`, as one memory comparison when both are in standard layout.
fn same_mask(a: &Array2<bool>, b: &Array2<bool>) -> bool {
    match (a.as_slice(), b.as_slice()) {
        (Some(x), Some(y)) => a.dim() == b.dim() && x == y,
        _ => a == b,
    }
}

/// The observation's Betti numbers less the rings that stage G dropped.
fn achievable_betti(observed: Betti, geometry: &PartsGeometry) -> Betti {
    let mut b = observed;
    if let PartsGeometry::Separate(gs) = geometry {
        for g in gs {
            for d in &g.dropped {
                match g.contours.get(d.contour) {
                    Some(c) if c.is_hole => b.b1 = b.b1.saturating_sub(1),
                    Some(_) => b.b0 = b.b0.saturating_sub(1),
                    None => {}
                }
            }
        }
    }
    b
}

fn lost_features(
    topology: &Topology,
    geometry: &PartsGeometry,
    model_mask: &Array2<bool>,
    betti_model: Betti,
) -> Vec<String> {
    let mut lost = Vec::new();
    if let PartsGeometry::Separate(gs) = geometry {
        for g in gs {
            for d in &g.dropped {
                let c = g.contours.get(d.contour);
                let kind = if c.map(|c| c.is_hole).unwrap_or(false) {
                    "hole"
                } else {
                    "component"
                };
                lost.push(format!(
                    "{kind} ring {} dropped by stage G: {:?}",
                    d.contour, d.reason
                ));
            }
        }
    }
    // Holes whose void centre is inside {G ≥ 1/2}.
    for v in &topology.voids {
        let [r, c] = v.pixel;
        if model_mask.get((r, c)).copied().unwrap_or(false) {
            lost.push(format!(
                "hole {} (void at ({:.1}, {:.1}), radius {:.2} px) is filled in the model",
                v.hole, v.center[0], v.center[1], v.radius
            ));
        }
    }
    if betti_model.b0 < topology.betti.b0 {
        lost.push(format!(
            "{} component(s) lost (b0 {} -> {})",
            topology.betti.b0 - betti_model.b0,
            topology.betti.b0,
            betti_model.b0
        ));
    }
    lost
}

#[cfg(test)]
mod tests {
    use super::{thick, Check, PipelineOptions};
    use crate::observe::Observation;
    use ndarray::Array2;
    use neusoga_scalespace::{trace, TraceOptions};
    use neusoga_topo::{betti_numbers, Connectivity};

    fn contours(mask: &Array2<bool>) -> Vec<neusoga_scalespace::Contour> {
        trace(mask.view(), &TraceOptions::default())
    }

    /// The area-to-perimeter test of the early rendering: a 40 px square (ratio ≈ 10) is thick
    /// at 2.17 px, a 3 px wide strip (≈ 1.4) is not, nor the square with a hole that leaves a
    /// 3 px frame, nor the square beside a small second component (each component counts).
    #[test]
    fn thick_asks_every_component() {
        let r = 2.17;
        let square = Array2::from_shape_fn((60, 60), |(y, x)| {
            (10..50).contains(&y) && (10..50).contains(&x)
        });
        assert!(thick(&contours(&square), r));
        let strip = Array2::from_shape_fn((60, 60), |(y, x)| {
            (10..50).contains(&y) && (10..13).contains(&x)
        });
        assert!(!thick(&contours(&strip), r));
        let frame = Array2::from_shape_fn((60, 60), |(y, x)| {
            square[[y, x]] && !((13..47).contains(&y) && (13..47).contains(&x))
        });
        assert!(!thick(&contours(&frame), r));
        // the square's frame is thick again once the hole is small
        let holed = Array2::from_shape_fn((60, 60), |(y, x)| {
            square[[y, x]] && !((28..32).contains(&y) && (28..32).contains(&x))
        });
        assert!(thick(&contours(&holed), r));
        let mut two = square.clone();
        for y in 53..56 {
            for x in 53..56 {
                two[[y, x]] = true;
            }
        }
        assert!(!thick(&contours(&two), r));
    }

    /// The check of a candidate by its differences (simple flips, the boundary around them)
    /// gives the answer of the full labelling and boundary comparison: candidates that move the
    /// boundary, punch holes, fill them, join or add components, or grow a spike, with targets
    /// that agree with the observation or not, for both connectivities.
    #[test]
    fn the_check_by_differences_agrees_with_the_full_check() {
        let (rows, cols) = (175, 225);
        let ring = |cr: f64, cc: f64, r0: f64, r1: f64| {
            Array2::from_shape_fn((rows, cols), move |(r, c)| {
                let d = ((r as f64 - cr).powi(2) + (c as f64 - cc).powi(2)).sqrt();
                d >= r0 && d <= r1
            })
        };
        let or = |a: &Array2<bool>, b: &Array2<bool>| {
            Array2::from_shape_fn((rows, cols), |i| a[i] || b[i])
        };
        let obs_mask = or(&ring(88.0, 75.0, 15.0, 50.0), &ring(75.0, 180.0, 0.0, 22.0));
        let mut candidates = vec![
            obs_mask.clone(),
            // the boundary moved by a pixel or two
            or(&ring(88.0, 75.0, 14.0, 51.5), &ring(75.0, 180.0, 0.0, 21.0)),
            or(&ring(88.3, 74.6, 16.0, 49.0), &ring(75.0, 180.0, 0.0, 23.0)),
            // the hole filled, the second component gone, the two joined
            or(&ring(88.0, 75.0, 0.0, 50.0), &ring(75.0, 180.0, 0.0, 22.0)),
            ring(88.0, 75.0, 15.0, 50.0),
            or(&ring(88.0, 75.0, 15.0, 50.0), &ring(75.0, 160.0, 0.0, 36.0)),
        ];
        // a hole punched, a speck added, a one-pixel spike of 8 px, a long slit
        let mut punched = obs_mask.clone();
        punched[[88, 40]] = false;
        candidates.push(punched);
        // and one two pixels inside the boundary (within the boundary check's reach)
        let mut pinhole = obs_mask.clone();
        pinhole[[88, 28]] = false;
        candidates.push(pinhole);
        let mut speck = obs_mask.clone();
        speck[[3, 3]] = true;
        candidates.push(speck.clone());
        // a speck added and a pinhole punched: the Euler number is kept, not the Betti numbers
        let mut both = speck.clone();
        both[[88, 28]] = false;
        candidates.push(both);
        let mut spike = obs_mask.clone();
        for c in 125..133 {
            spike[[88, c]] = true;
        }
        candidates.push(spike);
        let mut slit = obs_mask.clone();
        for r in 40..80 {
            slit[[r, 75]] = false;
        }
        candidates.push(slit);
        // noise along the boundary, sparse and dense
        for (seed, every) in [(7u64, 5u64), (11, 2), (13, 1)] {
            let mut st = seed;
            let mut m = obs_mask.clone();
            for r in 1..rows - 1 {
                for c in 1..cols - 1 {
                    st = st
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let edge = obs_mask[[r - 1, c]] != obs_mask[[r + 1, c]]
                        || obs_mask[[r, c - 1]] != obs_mask[[r, c + 1]];
                    if edge && (st >> 33) % every == 0 {
                        m[[r, c]] = !m[[r, c]];
                    }
                }
            }
            candidates.push(m);
        }
        let obs = Observation::from_mask(obs_mask.clone(), "rings");
        let options = PipelineOptions::default();
        // the paths taken: beyond the limit, a simple deformation, flips that are not simple
        // with a change of the Euler number, and without one
        let limit = obs_mask.len() / super::DIFFERENCE_LIMIT;
        let mut paths = [0usize; 4];
        for m in &candidates[1..] {
            paths[match neusoga_topo::MaskDifference::new(obs_mask.view(), m.view(), limit) {
                None => 0,
                Some(d) if d.deformation(Connectivity::Eight).simple => 1,
                Some(d) if d.deformation(Connectivity::Eight).euler_change != 0 => 2,
                Some(_) => 3,
            }] += 1;
        }
        assert!(paths.iter().all(|&n| n > 0), "{paths:?}");
        let mut verdicts = [0usize; 2];
        for conn in [Connectivity::Eight, Connectivity::Four] {
            let observed = betti_numbers(obs_mask.view(), conn);
            for target in [observed, neusoga_topo::Betti { b0: 1, b1: 1 }] {
                let check = Check {
                    options: &options,
                    obs: &obs,
                    observed,
                    target,
                    conn,
                };
                for (k, m) in candidates.iter().enumerate() {
                    let fast = check.passes(m);
                    assert_eq!(
                        fast,
                        check.passes_in_full(m),
                        "candidate {k}, {conn:?}, {target:?}"
                    );
                    verdicts[usize::from(fast)] += 1;
                }
            }
        }
        // both verdicts occur
        assert!(verdicts[0] > 0 && verdicts[1] > 0, "{verdicts:?}");
    }
}
