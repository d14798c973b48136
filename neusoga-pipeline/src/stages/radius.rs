//! The kernel radius: where the Betti check's search starts ([`RadiusPlan`]), the search over
//! the candidate radii ([`RadiusSearch`]), and what was chosen and why ([`KernelChoice`],
//! [`KernelReason`]).

use std::fmt;

use neusoga_areaspline::Kernel;
use neusoga_topo::Topology;
use serde::{Serialize, Serializer};

use super::synthesis::{Synthesis, Synthesiser};
use crate::check::Check;
use crate::pipeline::CORNER_FACTOR;
use crate::{PipelineError, PipelineOptions};

/// Where the first kernel radius R₀ came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RadiusOrigin {
    /// [`PipelineOptions::radius`] was given.
    Given {
        /// R, px.
        radius: f64,
    },
    /// The error budget's radius, at most the smallest core radius (R₀ is this radius, at
    /// least [`PipelineOptions::min_radius`]).
    ErrorBudget {
        /// The error budget's R, px.
        radius: f64,
        /// The corner rounding it keeps within, `CORNER_FACTOR`·E px.
        rounding: f64,
        /// The radius the smallest feature allows, px.
        features: f64,
    },
    /// The smallest core radius (at least [`PipelineOptions::min_radius`]), below the error
    /// budget's.
    FeatureSize {
        /// The smallest feature's R, px.
        radius: f64,
        /// The radius the error budget allows, px.
        budget: f64,
    },
}

impl RadiusOrigin {
    /// The radius the error budget allows (`None` when R was given).
    pub fn from_error(&self) -> Option<f64> {
        match *self {
            RadiusOrigin::Given { .. } => None,
            RadiusOrigin::ErrorBudget { radius, .. } => Some(radius),
            RadiusOrigin::FeatureSize { budget, .. } => Some(budget),
        }
    }

    /// The radius the smallest feature allows (`None` when R was given).
    pub fn from_features(&self) -> Option<f64> {
        match *self {
            RadiusOrigin::Given { .. } => None,
            RadiusOrigin::ErrorBudget { features, .. } => Some(features),
            RadiusOrigin::FeatureSize { radius, .. } => Some(radius),
        }
    }
}

impl fmt::Display for RadiusOrigin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            RadiusOrigin::Given { radius } => write!(f, "given: R = {radius}"),
            RadiusOrigin::ErrorBudget {
                radius, rounding, ..
            } => write!(
                f,
                "error budget: R = {radius:.3} px keeps the corner rounding within {rounding:.3} px ({CORNER_FACTOR}·E)"
            ),
            RadiusOrigin::FeatureSize { radius, budget } => write!(
                f,
                "feature size: R = {radius:.3} px, the smallest core radius (error budget allowed {budget:.3})"
            ),
        }
    }
}

/// How the Betti check searched, when it tried more than one radius.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSummary {
    /// The boundary check's reach `2E + √2` px, when it was on beside the Betti check.
    pub boundary_reach: Option<f64>,
    /// How many radii were tried.
    pub tried: usize,
    /// [`PipelineOptions::radius_step`].
    pub step: f64,
    /// [`PipelineOptions::min_radius`].
    pub floor: f64,
    /// The smallest void radius, when the radius at or below it was tried second.
    pub void_first: Option<f64>,
    /// The radius chosen, px.
    pub chosen: f64,
}

impl fmt::Display for SearchSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.boundary_reach {
            Some(reach) => write!(
                f,
                "the Betti and boundary check (boundaries within 2E + √2 = {reach:.2} px of each other)"
            )?,
            None => f.write_str("the Betti check")?,
        }
        write!(
            f,
            " tried {} radii (R·{}^k down to {}: ",
            self.tried, self.step, self.floor
        )?;
        match self.void_first {
            Some(v) => write!(
                f,
                "the first at or below the smallest void radius {v:.3} next, then the one above or bisection"
            )?,
            None => f.write_str("next step, floor, bisection")?,
        }
        write!(f, ") and chose R = {:.3}", self.chosen)
    }
}

/// Why every ring kept its traced contour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TracedFallback {
    /// Whether the fitted control polygons failed the check even at the pixel centres (R → 0),
    /// so that no smaller radius was tried with them; otherwise no radius kept the topology
    /// with them.
    pub polygons_failed: bool,
    /// The radius the traced contours' search started at, when it was the smallest void
    /// radius.
    pub start: Option<f64>,
}

/// Why the kernel has its radius: where R₀ came from, how the Betti check searched, and
/// whether the traced contours replaced the fitted control polygons. `Display` gives the
/// sentence of `report.json`'s `kernel.reason`.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelReason {
    /// Where R₀ came from.
    pub origin: RadiusOrigin,
    /// The search, when more than one radius was tried.
    pub search: Option<SearchSummary>,
    /// The traced fallback, when it was taken.
    pub traced: Option<TracedFallback>,
    /// Which control polygons replaced the fitted ones, when those failed the check at every
    /// radius.
    pub polygons: Option<PolygonFallback>,
}

/// Control polygons that replaced the fitted ones when those failed the Betti and boundary
/// check at every radius (tried in this order, before the traced contours).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolygonFallback {
    /// Douglas–Peucker's polygons at the same tolerance (the fitted ones had the fewest
    /// vertices).
    DouglasPeucker,
    /// The fitted polygons of stage G at a finer error bound (px), checked as those of E.
    FinerBound(f64),
}

impl fmt::Display for PolygonFallback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PolygonFallback::DouglasPeucker => f.write_str(
                "; the fewest-vertex control polygons fail the check at every radius, so Douglas–Peucker's polygons at the same tolerance are used",
            ),
            PolygonFallback::FinerBound(e) => write!(
                f,
                "; the fitted control polygons fail the check at every radius, so stage G's polygons of the finer bound E = {e} px are used"
            ),
        }
    }
}

impl fmt::Display for KernelReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.origin)?;
        if let Some(s) = &self.search {
            write!(f, "; {s}")?;
        }
        if let Some(p) = &self.polygons {
            write!(f, "{p}")?;
        }
        if let Some(t) = &self.traced {
            f.write_str(if t.polygons_failed {
                "; the fitted control polygons fail the check even at the pixel centres (R → 0), so every ring keeps its traced contour"
            } else {
                "; no radius kept the topology with the fitted control polygons, so every ring keeps its traced contour"
            })?;
            if let Some(r) = t.start {
                write!(
                    f,
                    " (their search starts at the smallest void radius, R = {r:.3})"
                )?;
            }
        }
        Ok(())
    }
}

impl Serialize for KernelReason {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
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
    /// Why this radius (a sentence in `report.json`).
    pub reason: KernelReason,
}

/// The smallest finite positive radius (+∞ without one).
pub(crate) fn smallest_radius(radii: impl Iterator<Item = f64>) -> f64 {
    radii
        .filter(|r| r.is_finite() && *r > 0.0)
        .fold(f64::INFINITY, f64::min)
}

/// The first kernel radius R₀ of the Betti check and where it came from: the given one, else
/// the error budget's `r_err` bounded by the smallest core radius, at least `min_radius`.
/// `rounding`: the corner rounding the error budget allows, px (for the reason).
pub(crate) fn first_radius(
    options: &PipelineOptions,
    (r_err, rounding): (f64, f64),
    topology: &Topology,
) -> (f64, RadiusOrigin) {
    if let Some(radius) = options.radius {
        return (radius, RadiusOrigin::Given { radius });
    }
    let min_core = smallest_radius(topology.cores.iter().map(|c| c.radius));
    let r_feat = if min_core.is_finite() {
        min_core.max(options.min_radius)
    } else {
        r_err
    };
    let origin = if r_err <= r_feat {
        RadiusOrigin::ErrorBudget {
            radius: r_err,
            rounding,
            features: r_feat,
        }
    } else {
        RadiusOrigin::FeatureSize {
            radius: r_feat,
            budget: r_err,
        }
    };
    (r_err.min(r_feat).max(options.min_radius), origin)
}

/// The candidate radii of the Betti check: `first`, then `first·step^k` down to the floor
/// (only `first` with the check off).
pub(crate) fn ladder(options: &PipelineOptions, first: f64) -> Vec<f64> {
    let floor = options.min_radius;
    let mut radii = vec![first];
    if options.betti_check {
        while let Some(&last) = radii.last().filter(|&&r| r > floor * (1.0 + 1e-12)) {
            radii.push((last * options.radius_step).max(floor));
        }
    }
    radii
}

/// The Betti check's search over candidate radii: the first (largest) radius whose
/// `{G ≥ 1/2}` passes the check: R₀, then R₁, then the floor, then bisection. With `hint`
/// (the index of the radius expected to be the answer when R₀ fails, from the smallest void),
/// that radius is tried second, then the one above it, or the floor, then bisection: the same
/// answer when the check passes exactly below some radius, in fewer syntheses when the hint
/// is right. With `give_up`, when R₀ fails and the control polygons themselves fail the check
/// at the pixel centres ([`Check::polygons_pass`]), no smaller radius is tried (the caller has
/// a fallback).
#[derive(Debug, Clone)]
pub(crate) struct RadiusSearch {
    /// The candidate radii, largest first ([`ladder`]).
    pub(crate) radii: Vec<f64>,
    /// The index expected to be the answer when the first fails.
    pub(crate) hint: Option<usize>,
    /// Give up after R₀ when the polygons themselves fail.
    pub(crate) give_up: bool,
}

impl RadiusSearch {
    /// The search; `first`: the synthesis at `radii[0]`, when it was computed beforehand.
    /// Every radius synthesised is pushed onto `tried`. Returns the synthesis chosen and
    /// whether the search gave up after R₀.
    pub(crate) fn run(
        &self,
        synthesiser: &Synthesiser<'_>,
        check: &Check<'_>,
        tried: &mut Vec<f64>,
        first: Option<Synthesis>,
    ) -> Result<(Synthesis, bool), PipelineError> {
        let radii = &self.radii;
        let precomputed = first.inspect(|_| tried.push(radii[0]));
        let mut at = |k: usize| -> Result<Synthesis, PipelineError> {
            tried.push(radii[k]);
            synthesiser.synthesise(radii[k], check)
        };
        let first = match precomputed {
            Some(f) => f,
            None => at(0)?,
        };
        let last_k = radii.len() - 1;
        if first.passes || last_k == 0 {
            return Ok((first, false));
        }
        if self.give_up && !check.polygons_pass(synthesiser.part_rings) {
            return Ok((first, true));
        }
        let found = match self.hint.filter(|&h| h >= 2 && h <= last_k) {
            Some(h) => hinted(&mut at, h, last_k)?,
            None => stepped(&mut at, last_k)?,
        };
        Ok((found, false))
    }
}

/// The hinted radius `h`, then the one above it (the usual case: the hint is the answer) or
/// the floor, then bisection.
fn hinted(
    at: &mut impl FnMut(usize) -> Result<Synthesis, PipelineError>,
    h: usize,
    last_k: usize,
) -> Result<Synthesis, PipelineError> {
    let at_hint = at(h)?;
    if at_hint.passes {
        let above = at(h - 1)?;
        return if above.passes {
            bisect(at, 0, h - 1, above)
        } else {
            Ok(at_hint)
        };
    }
    if h == last_k {
        return Ok(at_hint);
    }
    let at_floor = at(last_k)?;
    if at_floor.passes {
        bisect(at, h, last_k, at_floor)
    } else {
        Ok(at_floor)
    }
}

/// One step down first (the usual case: a slightly smaller kernel suffices), then the floor,
/// then bisection between the two; when no radius passes, the floor (it loses the least).
fn stepped(
    at: &mut impl FnMut(usize) -> Result<Synthesis, PipelineError>,
    last_k: usize,
) -> Result<Synthesis, PipelineError> {
    let second = at(1)?;
    if second.passes || last_k == 1 {
        return Ok(second);
    }
    let at_floor = at(last_k)?;
    if !at_floor.passes {
        return Ok(at_floor);
    }
    bisect(at, 1, last_k, at_floor)
}

/// The largest passing radius between a failing index `lo` and a passing `hi` (`best`).
fn bisect(
    at: &mut impl FnMut(usize) -> Result<Synthesis, PipelineError>,
    mut lo: usize,
    mut hi: usize,
    mut best: Synthesis,
) -> Result<Synthesis, PipelineError> {
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        let r = at(mid)?;
        if r.passes {
            hi = mid;
            best = r;
        } else {
            lo = mid;
        }
    }
    Ok(best)
}

/// Where the Betti check's search starts and what it searches: R₀ and where it came from,
/// the candidate radii, and the smallest void radius with the index of the first candidate
/// at or below it (tried right after R₀: a one-pixel hole is the usual cause of a failure).
#[derive(Debug, Clone)]
pub(crate) struct RadiusPlan {
    /// R₀, px.
    pub(crate) initial: f64,
    /// Where R₀ came from.
    pub(crate) origin: RadiusOrigin,
    /// The candidate radii ([`ladder`]).
    pub(crate) radii: Vec<f64>,
    /// The smallest void radius, px (+∞ without a void).
    pub(crate) min_void: f64,
    /// The first candidate at or below it.
    pub(crate) void_hint: Option<usize>,
}

impl RadiusPlan {
    /// The plan for `topology`, with the error budget's radius and corner rounding `budget`.
    pub(crate) fn new(options: &PipelineOptions, budget: (f64, f64), topology: &Topology) -> Self {
        let min_void = smallest_radius(topology.voids.iter().map(|v| v.radius));
        let (initial, origin) = first_radius(options, budget, topology);
        let radii = ladder(options, initial);
        let void_hint = radii.iter().position(|&r| r <= min_void * (1.0 + 1e-12));
        RadiusPlan {
            initial,
            origin,
            radii,
            min_void,
            void_hint,
        }
    }

    /// The search over [`RadiusPlan::radii`], hinted by the smallest void.
    pub(crate) fn search(&self, give_up: bool) -> RadiusSearch {
        RadiusSearch {
            radii: self.radii.clone(),
            hint: self.void_hint,
            give_up,
        }
    }

    /// How the search went, for the kernel's reason (`None` when one radius was tried).
    pub(crate) fn summary(
        &self,
        options: &PipelineOptions,
        tried: usize,
        chosen: f64,
    ) -> Option<SearchSummary> {
        (tried > 1).then(|| SearchSummary {
            boundary_reach: options.boundary_reach(),
            tried,
            step: options.radius_step,
            floor: options.min_radius,
            void_first: self
                .void_hint
                .is_some_and(|h| h >= 2)
                .then_some(self.min_void),
            chosen,
        })
    }

    /// The kernel chosen, with the radii `tried` and why (`traced`: the traced fallback, when
    /// it was taken; `polygons`: the polygons that replaced the fitted ones, if any).
    pub(crate) fn choice(
        &self,
        options: &PipelineOptions,
        kernel: &Kernel,
        tried: Vec<f64>,
        (traced, polygons): (Option<TracedFallback>, Option<PolygonFallback>),
    ) -> KernelChoice {
        KernelChoice {
            degree: kernel.degree(),
            h: kernel.h(),
            radius: kernel.radius(),
            sigma: kernel.sigma(),
            radius_from_error: self.origin.from_error(),
            radius_from_features: self.origin.from_features(),
            initial_radius: self.initial,
            reason: KernelReason {
                origin: self.origin,
                search: self.summary(options, tried.len(), kernel.radius()),
                traced,
                polygons,
            },
            tried,
        }
    }
}
