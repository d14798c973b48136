//! Stage S as a whole: the Betti check's radius search over the fitted control polygons and,
//! in the error-bounded mode when no radius keeps the topology with them, over Douglas–Peucker's
//! polygons at the same tolerance (when the fitted ones have the fewest vertices), over the
//! polygons of the finer bounds E/√2, E/2, … ([`MIN_FALLBACK_ERROR`]), then over the traced
//! contours (every ring kept as traced: the same polygon, whose pixel centres stay inside at
//! R ≤ 1/2 px).

use std::time::Instant;

use neusoga_areaspline::Grid;
use neusoga_percept::Segmentation;
use neusoga_scalespace::{GeometryOptions, Simplification};
use neusoga_topo::Topology;

use super::geometry::{abstract_parts, refit_traced, Geometry};
use super::ms;
use super::radius::{ladder, PolygonFallback, RadiusPlan, RadiusSearch, TracedFallback};
use super::synthesis::{Synthesis, Synthesiser, TracedRegion};
use crate::check::Check;
use crate::observe::Observation;
use crate::pipeline::{Parameters, CORNER_FACTOR};
use crate::{PipelineError, PipelineOptions, Preset};

/// What stage S works on besides the geometry.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SymbolInputs<'a> {
    /// The pipeline's options.
    pub(crate) options: &'a PipelineOptions,
    /// The observation.
    pub(crate) obs: &'a Observation,
    /// Its topology.
    pub(crate) topology: &'a Topology,
    /// The parts (for the traced geometry of a partition).
    pub(crate) segmentation: &'a Segmentation,
    /// Whether the parts are the mask as one part.
    pub(crate) is_mask: bool,
    /// The pixel centres.
    pub(crate) grid: &'a Grid,
    /// The radii to search.
    pub(crate) plan: &'a RadiusPlan,
    /// Stage G's options.
    pub(crate) geometry_options: &'a GeometryOptions,
}

/// What stage S gives.
#[derive(Debug)]
pub(crate) struct Symbol {
    /// The synthesis chosen.
    pub(crate) synthesis: Synthesis,
    /// The geometry it was made of (the traced one after the fallback).
    pub(crate) geometry: Geometry,
    /// Stage G's options of the traced geometry, when the fallback was taken.
    pub(crate) traced_options: Option<GeometryOptions>,
    /// The radii tried, in order.
    pub(crate) tried: Vec<f64>,
    /// Why the traced contours were taken, when they were.
    pub(crate) traced: Option<TracedFallback>,
    /// The control polygons that replaced the fitted ones, if any.
    pub(crate) polygons: Option<PolygonFallback>,
    /// The time of the traced geometry, ms (it counts as stage G).
    pub(crate) refit_ms: f64,
}

/// Stage S: the search over the fitted control polygons (`first`: the synthesis at R₀ when it
/// was computed beforehand), then the traced fallback when it applies and the fitted polygons
/// fail at every radius.
pub(crate) fn symbol(
    inputs: &SymbolInputs<'_>,
    geometry: Geometry,
    first: Option<Synthesis>,
) -> Result<Symbol, PipelineError> {
    let (o, obs, plan) = (inputs.options, inputs.obs, inputs.plan);
    let can_fall_back = o.betti_check && o.geometry.is_none();
    let observed = (inputs.topology.betti, inputs.topology.connectivity);
    let mut tried = Vec::new();
    let check = Check::new(o, obs, observed, &geometry.parts);
    let fitted = Synthesiser {
        options: o,
        obs,
        part_rings: &geometry.rings,
        composition: geometry.composition,
        grid: inputs.grid,
        traced: None,
    };
    let (chosen, gave_up) = plan
        .search(can_fall_back)
        .run(&fitted, &check, &mut tried, first)?;
    if chosen.passes || !can_fall_back {
        return Ok(Symbol {
            synthesis: chosen,
            geometry,
            traced_options: None,
            tried,
            traced: None,
            polygons: None,
            refit_ms: 0.0,
        });
    }
    let (replaced, mut refit_ms) = polygon_fallbacks(inputs, &geometry, &fitted, &mut tried)?;
    if let Some((synthesis, geometry, options, fallback)) = replaced {
        return Ok(Symbol {
            synthesis,
            geometry,
            traced_options: Some(options),
            tried,
            traced: None,
            polygons: Some(fallback),
            refit_ms,
        });
    }

    let t = Instant::now();
    let mut traced_options = *inputs.geometry_options;
    traced_options.keep_traced_area = f64::MAX;
    let traced = refit_traced(
        &geometry,
        inputs.segmentation,
        (inputs.geometry_options, &traced_options),
        o.overlap,
        obs.mask.dim(),
    )?;
    refit_ms += ms(t);
    // Traced contours reproduce every pixel-scale hole, which fills once R exceeds about the
    // hole's radius (a one-pixel hole: void radius 1, kept up to R ≈ 1.1): their search starts
    // at most at the smallest void radius.
    let (start, radii) = match o.radius {
        None if plan.min_void < plan.initial => {
            let start = plan.min_void.max(o.min_radius);
            (Some(start), ladder(o, start))
        }
        _ => (None, plan.radii.clone()),
    };
    // one part of traced contours of the observation: {G ≥ 1/2} by convolution
    let region = inputs
        .is_mask
        .then(|| {
            TracedRegion::of(
                &traced.parts,
                &obs.mask,
                geometry.composition,
                &traced_options,
            )
        })
        .flatten();
    let traced_check = Check::new(o, obs, observed, &traced.parts);
    let traced_synthesiser = Synthesiser {
        part_rings: &traced.rings,
        traced: region,
        ..fitted
    };
    let search = RadiusSearch {
        radii,
        hint: None,
        give_up: false,
    };
    let (by_traced, _) = search.run(&traced_synthesiser, &traced_check, &mut tried, None)?;
    if by_traced.passes {
        return Ok(Symbol {
            synthesis: by_traced,
            geometry: traced,
            traced_options: Some(traced_options),
            tried,
            traced: Some(TracedFallback {
                polygons_failed: gave_up,
                start,
            }),
            polygons: None,
            refit_ms,
        });
    }
    // as if the fitted search had gone on when it gave up: its floor loses the least
    let synthesis = if gave_up {
        let floor = plan.radii[plan.radii.len() - 1];
        tried.push(floor);
        fitted.synthesise(floor, &check)?
    } else {
        chosen
    };
    Ok(Symbol {
        synthesis,
        geometry,
        traced_options: None,
        tried,
        traced: None,
        polygons: None,
        refit_ms,
    })
}

/// The smallest error bound whose polygons [`polygon_fallbacks`] tries, px.
pub(crate) const MIN_FALLBACK_ERROR: f64 = 0.25;

/// A passing synthesis, its geometry, stage G's options and which fallback gave it.
type Replaced = (Synthesis, Geometry, GeometryOptions, PolygonFallback);

/// When the fitted polygons fail at every radius, before the traced contours: Douglas–Peucker's
/// polygons at the same tolerance (when the fitted ones have the fewest vertices), searched over
/// the same radii, then stage G's polygons of the bounds E/√2, E/2, E/(2√2), E/4, … down to
/// [`MIN_FALLBACK_ERROR`], each searched over the radii that bound would search; all with the
/// check of E, which is looser than the finer bound's own: when the pipeline at one of those
/// bounds passes with its fitted polygons, the pipeline at E finds polygons here too, with no
/// more points than the first such bound's. Returns the first that passes, if any, and the time
/// of their stage G, ms.
fn polygon_fallbacks(
    inputs: &SymbolInputs<'_>,
    geometry: &Geometry,
    fitted: &Synthesiser<'_>,
    tried: &mut Vec<f64>,
) -> Result<(Option<Replaced>, f64), PipelineError> {
    let (o, obs) = (inputs.options, inputs.obs);
    let (rows, cols) = obs.mask.dim();
    let mut refit_ms = 0.0;
    let base = *inputs.geometry_options;
    if base.simplification == Simplification::FewestVertices {
        let t = Instant::now();
        let dp_options = GeometryOptions {
            simplification: Simplification::DouglasPeucker,
            ..base
        };
        let dp = refit_traced(
            geometry,
            inputs.segmentation,
            (&base, &dp_options),
            o.overlap,
            (rows, cols),
        )?;
        refit_ms += ms(t);
        if let Some(s) = search_with(inputs, inputs.plan, &dp, fitted, tried)? {
            let fallback = PolygonFallback::DouglasPeucker;
            return Ok((Some((s, dp, dp_options, fallback)), refit_ms));
        }
    }
    // the paper preset has no error bound to refine; E/√2, E/2 (exactly), E/(2√2), E/4, …
    let finer = (1..)
        .map(|k: i32| {
            let halves = o.max_error / 2f64.powi(k / 2);
            if k % 2 == 1 {
                halves / std::f64::consts::SQRT_2
            } else {
                halves
            }
        })
        .take_while(|&e| o.preset == Preset::ErrorBounded && e >= MIN_FALLBACK_ERROR);
    for e in finer {
        let t = Instant::now();
        let finer_options = o.clone().with_max_error(e);
        let options = Parameters::new(&finer_options, rows, cols).geometry;
        let finer = abstract_parts(inputs.segmentation, &options, o.overlap, (rows, cols))?;
        refit_ms += ms(t);
        let budget = (finer_options.radius_from_error(e), CORNER_FACTOR * e);
        let plan = RadiusPlan::new(&finer_options, budget, inputs.topology);
        if let Some(s) = search_with(inputs, &plan, &finer, fitted, tried)? {
            let fallback = PolygonFallback::FinerBound(e);
            return Ok((Some((s, finer, options, fallback)), refit_ms));
        }
    }
    Ok((None, refit_ms))
}

/// The radius search of stage S over the polygons of `geometry` and the radii of `plan`, with
/// the check of E: the passing synthesis, if any.
fn search_with(
    inputs: &SymbolInputs<'_>,
    plan: &RadiusPlan,
    geometry: &Geometry,
    fitted: &Synthesiser<'_>,
    tried: &mut Vec<f64>,
) -> Result<Option<Synthesis>, PipelineError> {
    let observed = (inputs.topology.betti, inputs.topology.connectivity);
    let check = Check::new(inputs.options, inputs.obs, observed, &geometry.parts);
    let synthesiser = Synthesiser {
        part_rings: &geometry.rings,
        ..*fitted
    };
    let (found, _) = plan.search(true).run(&synthesiser, &check, tried, None)?;
    Ok(found.passes.then_some(found))
}
