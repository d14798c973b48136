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
//!   ε_DP = `DP_FACTOR`·E is the tolerance of the control polygons, which have the fewest
//!   vertices under it ([`neusoga_scalespace::Simplification::FewestVertices`], per ring and
//!   per shared arc), and the kernel radius R is the largest radius whose corner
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
//!   Douglas–Peucker at ε_DP = 0.8 px; the kernel radius by the same rule with E = 1 px. Rings
//!   are kept down to a single pixel as in the error-bounded mode (the paper drops those under
//!   6 px perimeter), so the Betti check and the traced fallback keep them.
//!
//! After synthesis the Betti numbers of `{G ≥ 1/2}` (computed with
//! [`neusoga_areaspline::AreaSpline::sample_mask`], which evaluates G only near the control
//! polygons) are compared with the observation's. If they differ, the candidates
//! R₀·[`PipelineOptions::radius_step`]^k down to [`PipelineOptions::min_radius`] are searched
//! for the first (largest) radius that keeps them: R₁ next, then the floor, then bisection over
//! k between them. In the error-bounded mode the check also compares the two masks' boundaries:
//! every boundary pixel of the observation and of `{G ≥ 1/2}` must lie within 2E + √2 px of a
//! boundary pixel of the other mask ([`crate::metrics::far_boundary`]: E for stage G's tolerances, E for
//! the kernel's, half a pixel diagonal of quantisation per mask), so a spike, a slit or a sliver
//! thinner than the kernel, which G smooths away without changing the Betti numbers, makes the
//! search go on to smaller radii (it finds lost parts; it does not enforce E itself, which
//! stage G's fit may exceed by a fraction of a pixel on thin strokes, where smaller radii would
//! not help). If even the floor loses features with the fewest-vertex polygons, the search is
//! repeated with Douglas–Peucker's polygons at the same tolerance (stage G's last step redone,
//! [`neusoga_scalespace::refit`]), then with stage G's polygons of the finer bounds E/√2, E/2,
//! … down to 0.25 px (each over the radii that bound would search, with the check of E); the
//! report's kernel reason says which ([`PolygonFallback`]). If those fail too, stage G is
//! rerun with every ring keeping its
//! traced contour (exactly collinear points removed: the same polygon, whose pixel centres stay
//! inside at R ≤ 1/2 px) and the search repeated; otherwise (or if that fails too) the floor is
//! kept and the losses are reported. The report says which radii were tried, which was chosen
//! and why.
//!
//! Three shortcuts keep the search short where R₀ fails, usually at one-pixel holes:
//! * In the error-bounded mode, the control polygons themselves are then checked, sampled at
//!   the pixel centres ([`crate::metrics::rings_mask`], the limit of `{G ≥ 1/2}` as R → 0). If they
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
//! row bands of `{G ≥ 1/2}`). In addition ([`crate::schedule`]), when the segmenter keeps the mask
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

mod abstraction;
mod error;
mod options;

use std::time::Instant;

use neusoga_areaspline::{Grid, Rings};
use neusoga_percept::{IdentitySegmenter, Partitioner, Segmenter};
use neusoga_topo::{DefaultExtractor, TopologyExtractor};

pub use abstraction::{Abstraction, Timings};
pub use error::PipelineError;
pub(crate) use options::short_number;
pub use options::{
    corner_cut, Overlap, Parameters, PipelineOptions, Preset, CORNER_FACTOR, DP_FACTOR,
    KEEP_TRACED_AREA, KEEP_TRACED_WIDTH, MAX_RINGS, MIN_AREA_RATIO, MIN_RING_AREA, MIN_RING_LENGTH,
    SIGMA_FINE_FACTOR, TAU_FACTOR,
};

pub use crate::stages::{
    analyze_model, boundary_curve, build_model, compose_raster, KernelChoice, KernelReason,
    LostFeature, Metrics, PartsGeometry, PolygonFallback, RadiusOrigin, SearchSummary,
    TracedFallback, CURVE_SAMPLES, CURVE_TOLERANCE,
};

use crate::observe::Observation;
use crate::schedule::{self, EarlyGeometry, EarlyInputs};
use crate::stages::geometry::Geometry;
use crate::stages::measure::Measured;
use crate::stages::ms;
use crate::stages::perception::Perception;
use crate::stages::radius::RadiusPlan;
use crate::stages::symbol::{self, Symbol, SymbolInputs};
use crate::stages::synthesis::{Rendered, Synthesis};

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
        Parameters::new(&self.options, rows, cols)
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

    /// [`Pipeline::run`] on the current thread: O → T → P → G → S, then the metrics.
    fn run_on_worker(&mut self, obs: &Observation) -> Result<Abstraction, PipelineError> {
        self.options.validate()?;
        let (rows, cols) = non_empty(obs)?;
        self.options.validate_for(rows, cols)?;
        let t_run = Instant::now();
        let mut timings = Timings::default();
        let mut params = self.parameters(rows, cols);
        let grid = Grid::pixel_centers(cols, rows);
        let options = &self.options;
        let budget = (
            options.radius_from_error(params.max_error),
            CORNER_FACTOR * params.max_error,
        );

        // O → T, and stage G of the mask beside them when the segmenter keeps the mask
        let early = self.segmenter.keeps_mask().then_some(EarlyInputs {
            options,
            geometry: &params.geometry,
            grid: &grid,
            guess: options.radius.unwrap_or(budget.0.max(options.min_radius)),
            budget,
        });
        let (edt, topology, early) =
            schedule::front(self.extractor.as_ref(), obs, early, &mut timings)?;
        check_ring_count(options, &topology)?;
        let plan = RadiusPlan::new(options, budget, &topology);

        // P, and the first synthesis of the mask's geometry beside it
        let (early, early_error, early_render) = split_early(early);
        let (perception, first) = schedule::perceive(
            self.segmenter.as_mut(),
            (options.overlap, &self.partitioner),
            obs,
            (&edt, &topology),
            options,
            early.as_ref().map(|(g, _)| (g, early_render)),
            plan.radii[0],
            &grid,
        );
        let perception = perception?;
        timings.segmentation = perception.ms;

        // G (the mask's, computed beside E and T, when the segmentation is the mask)
        let (geometry, first, first_ms) = schedule::geometry(
            (early, early_error, first),
            &perception,
            (&params.geometry, options.overlap),
            (rows, cols),
            &mut timings,
        )?;

        // S, with the Betti check (the synthesis beside the segmentation counts here)
        let t = Instant::now();
        let inputs = SymbolInputs {
            options,
            obs,
            topology: &topology,
            segmentation: &perception.segmentation,
            is_mask: perception.is_mask,
            grid: &grid,
            plan: &plan,
            geometry_options: &params.geometry,
        };
        let Chosen {
            model,
            field: field_g,
            mask: model_mask,
            kernel,
            geometry,
            tried,
            traced,
            polygons,
            refit_ms,
        } = chosen(symbol::symbol(&inputs, geometry, first)?, &mut params)?;
        // the fallback's stage G counts as geometry, its syntheses as symbol
        timings.geometry += refit_ms;
        timings.symbol = ms(t) - refit_ms + first_ms;

        let field = field_raster(options, &model, &grid, &mut timings)?;
        let kernel_choice = plan.choice(options, &kernel, tried, (traced, polygons));
        let measured = Measured {
            obs,
            topology: &topology,
            geometry: &geometry.parts,
            part_rings: &geometry.rings,
            model_mask: &model_mask,
            radius: kernel.radius(),
            reach: options.boundary_reach(),
        };
        if !any_object(&model_mask) {
            return Err(empty_model(obs, &measured));
        }
        let (boundary, metrics) = measure(options.metrics, &model, &measured, &mut timings)?;
        let (analysis, analysis_ms) =
            crate::stages::analysis::analysis(options.analysis, &model, &field, &boundary)?;
        timings.analysis = analysis_ms;
        timings.total = ms(t_run);
        let Perception {
            segmentation,
            partition,
            steps,
            ..
        } = perception;
        Ok(Abstraction {
            mask: obs.mask.clone(),
            image: obs.image.clone(),
            edt,
            topology,
            segmenter: self.segmenter.name().to_string(),
            segmentation,
            partition,
            segmentation_steps: steps,
            splines: part_splines(field_g, &model)?,
            geometry: geometry.parts,
            part_rings: geometry.rings,
            model,
            composition: geometry.composition,
            field,
            model_mask,
            boundary,
            kernel: kernel_choice,
            parameters: params,
            metrics,
            analysis,
            timings,
        })
    }
}

/// [`PipelineError::TooManyRings`] when the observation has more components and holes than
/// [`PipelineOptions::max_rings`].
fn check_ring_count(
    options: &PipelineOptions,
    topology: &neusoga_topo::Topology,
) -> Result<(), PipelineError> {
    let rings = topology.betti.b0 + topology.betti.b1;
    if rings > options.max_rings {
        return Err(PipelineError::TooManyRings {
            rings,
            limit: options.max_rings,
        });
    }
    Ok(())
}

/// What stage S settled on, its field built.
struct Chosen {
    model: neusoga_areaspline::Model,
    field: neusoga_areaspline::ModelField,
    mask: ndarray::Array2<bool>,
    kernel: neusoga_areaspline::Kernel,
    geometry: Geometry,
    tried: Vec<f64>,
    traced: Option<TracedFallback>,
    polygons: Option<PolygonFallback>,
    refit_ms: f64,
}

/// The chosen synthesis of stage S with its field (built here when its mask came by
/// convolution); the traced fallback's stage-G options go into `params`.
fn chosen(symbol: Symbol, params: &mut Parameters) -> Result<Chosen, PipelineError> {
    let Symbol {
        synthesis: Synthesis { rendered, .. },
        geometry,
        traced_options,
        tried,
        traced,
        polygons,
        refit_ms,
    } = symbol;
    if let Some(g) = traced_options {
        params.geometry = g;
    }
    let Rendered {
        model,
        field,
        mask,
        kernel,
    } = rendered;
    let field = match field {
        Some(f) => f,
        None => model.field()?,
    };
    Ok(Chosen {
        model,
        field,
        mask,
        kernel,
        geometry,
        tried,
        traced,
        polygons,
        refit_ms,
    })
}

/// [`PipelineError::EmptyModel`] with the reasons the model lost everything (the components
/// lost are the whole model: the reasons are the rest).
fn empty_model(obs: &Observation, measured: &Measured<'_>) -> PipelineError {
    PipelineError::EmptyModel {
        pixels: obs.mask.iter().filter(|&&b| b).count(),
        lost: measured
            .lost(neusoga_topo::Betti { b0: 0, b1: 0 }, &[])
            .into_iter()
            .filter(|l| !matches!(l, LostFeature::Components { .. }))
            .collect(),
    }
}

/// The parts' splines: a union's field holds them, and so does a one-part sum; otherwise
/// they are built from the model.
fn part_splines(
    field: neusoga_areaspline::ModelField,
    model: &neusoga_areaspline::Model,
) -> Result<Vec<neusoga_areaspline::AreaSpline>, PipelineError> {
    Ok(if !field.is_sum() || model.parts.len() == 1 {
        field.into_parts()
    } else {
        model.splines()?
    })
}

/// G at every pixel centre when [`PipelineOptions::field`] is on (else a 0 × 0 array), timed
/// into `timings.field`.
fn field_raster(
    options: &PipelineOptions,
    model: &neusoga_areaspline::Model,
    grid: &Grid,
    timings: &mut Timings,
) -> Result<ndarray::Array2<f64>, PipelineError> {
    let t = Instant::now();
    let field = if options.field {
        compose_raster(model, grid)?
    } else {
        ndarray::Array2::zeros((0, 0))
    };
    timings.field = ms(t);
    Ok(field)
}

/// With `on`, the boundary curve `F = 0` and the metrics of `measured`, timed into
/// `timings.level_set` and `timings.metrics`; otherwise no curve and no metrics.
fn measure(
    on: bool,
    model: &neusoga_areaspline::Model,
    measured: &Measured<'_>,
    timings: &mut Timings,
) -> Result<(Rings, Option<Metrics>), PipelineError> {
    if !on {
        return Ok((Rings::new(), None));
    }
    let (rows, cols) = measured.obs.mask.dim();
    let t = Instant::now();
    let boundary = boundary_curve(model, rows, cols)?;
    timings.level_set = ms(t);
    let t = Instant::now();
    let metrics = measured.metrics(&boundary);
    timings.metrics = ms(t);
    Ok((boundary, Some(metrics)))
}

/// The mask's size, or [`PipelineError::EmptyObservation`] when it has no pixel or no object
/// pixel (the search stops at the first object pixel).
fn non_empty(obs: &Observation) -> Result<(usize, usize), PipelineError> {
    let (rows, cols) = obs.mask.dim();
    if rows == 0 || cols == 0 || !any_object(&obs.mask) {
        return Err(PipelineError::EmptyObservation {
            source_name: obs.source.clone(),
            rows,
            cols,
            pixels: 0,
        });
    }
    Ok((rows, cols))
}

/// Whether `mask` has a `true` pixel: 64 pixels per vectorised test in standard layout (an
/// object far down a large canvas costs a fraction of a pixel-by-pixel search).
fn any_object(mask: &ndarray::Array2<bool>) -> bool {
    match mask.as_slice() {
        Some(s) => s.chunks(64).any(|c| c.iter().fold(false, |a, &b| a | b)),
        None => mask.iter().any(|&b| b),
    }
}

/// The early geometry as one part with its time, its stage G error (reported only if it is
/// used), and its first rendering.
#[allow(
    clippy::type_complexity,
    reason = "three named parts of one early result, each used once"
)]
fn split_early(
    early: Option<EarlyGeometry>,
) -> (
    Option<(Geometry, f64)>,
    Option<neusoga_scalespace::GeomError>,
    Option<schedule::EarlyRender>,
) {
    match early {
        Some(EarlyGeometry {
            geometry: Ok(g),
            ms,
            render,
        }) => (Some((Geometry::of_mask(g), ms)), None, render),
        Some(EarlyGeometry {
            geometry: Err(e), ..
        }) => (None, Some(e), None),
        None => (None, None, None),
    }
}
