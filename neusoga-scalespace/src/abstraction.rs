//! From a mask to oriented control polygons: trace, drop, resample, fuse, simplify.

use nalgebra::Point2;
use ndarray::ArrayView2;
use serde::{Deserialize, Serialize};

use crate::error::{check_nonneg, check_positive, GeomError};
use crate::fewest::Simplification;
use crate::refine::{settle, Curve, CurveSource, Simplify};
use crate::smooth::{fuse, resample_closed, Fusion, FusionOptions};
use crate::trace::{trace_up_to, Connectivity, Contour, TraceOptions};
use crate::{Ring, Rings};

/// All parameters of the geometry stage, with the paper's defaults.
///
/// Construct with struct update syntax: `GeometryOptions { dp_tolerance: 0.5, ..Default::default() }`,
/// or from [`GeometryOptions::DEFAULT`] with the `with_*` builder methods.
/// Lengths are in px (pixel coordinates, DESIGN §3), areas in px².
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeometryOptions {
    /// Foreground connectivity used by tracing. Default: [`Connectivity::Eight`].
    #[serde(with = "crate::trace::connectivity_name")]
    pub connectivity: Connectivity,
    /// Arc-length spacing of the resampled contour before fusion, px. Must be finite and
    /// `> 0`. Default: 1.0.
    pub resample_spacing: f64,
    /// The coarse/fine fusion (σ_c = 6, σ_f = 1.5, τ = 2, σ_w = 3 by default). Default:
    /// [`FusionOptions::DEFAULT`].
    pub fusion: FusionOptions,
    /// ε_DP: the simplification's tolerance, px: every dropped sample of a base curve lies
    /// within it of the control segment that replaces it. Default: 0.8.
    pub dp_tolerance: f64,
    /// How control polygons are simplified from their base curves under `dp_tolerance`: the
    /// paper's Douglas–Peucker, or the fewest vertices (the pipeline's error-bounded mode).
    /// Default: [`Simplification::DouglasPeucker`].
    #[serde(default)]
    pub simplification: Simplification,
    /// Traced rings with a perimeter below this are dropped (and reported), px (a 2×2 block
    /// has perimeter 6.83, a single pixel 2.83). Default: 6.0.
    pub min_ring_length: f64,
    /// Traced rings with |area| below this are dropped (and reported), px² (a single pixel's
    /// mid-edge ring has area 0.5, a 2×2 block 3.5). Default: 2.0.
    pub min_ring_area: f64,
    /// Add vertices where simplified rings would self-intersect, touch or cross each other, or
    /// collapse. With `false` the output is plain per-ring DP. Default: `true`.
    pub prevent_crossings: bool,
    /// Rings enclosing at most this |area| (px², of the traced ring) keep their traced contour
    /// as the control polygon, neither smoothed nor simplified; 0 is off (the paper's
    /// method). Smoothing shrinks tiny rings to a point and DP turns a one-pixel ring into a
    /// triangle through the pixel's centre, which the area spline then fills; the traced ring
    /// keeps every enclosed pixel centre ≥ 0.35 px inside. The pipeline's error-bounded mode
    /// uses 4.0 (a single pixel encloses 0.5, a 2×2 block 3.5). Default: 0.0.
    #[serde(default = "default_keep_traced_area")]
    pub keep_traced_area: f64,
    /// Rings whose mean width `2·|area| / perimeter` (px, of the traced ring) is at most this
    /// keep their traced contour too; 0 is off. One-pixel-wide slits and strokes, also
    /// diagonal staircases, have a mean width of 1–1.4: smoothing and DP pinch them at pixel
    /// centres, which splits or breaks them in the area spline. The pipeline's error-bounded
    /// mode uses 1.5. Default: 0.0.
    #[serde(default = "default_keep_traced_width")]
    pub keep_traced_width: f64,
    /// A control polygon must keep at least this fraction of its traced ring's |area|, else the
    /// ring falls back (hybrid → fine → traced curve) and gains vertices until it does; 0 is
    /// off (only collapse below `min(|area|/4, min_ring_area)` is prevented). Must lie in
    /// `[0, 1)`. Smoothing shrinks rings a few σ across to a fraction of their area, and the
    /// area spline then fills such holes; the pipeline's error-bounded mode uses 0.75.
    /// Default: 0.0.
    #[serde(default)]
    pub min_area_ratio: f64,
    /// The most traced rings (components and holes) [`abstract_mask`] takes; more is
    /// [`GeomError::TooManyRings`], found right after tracing, before the costly steps (random
    /// noise has a ring every few pixels). `None` is no limit. Default: `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_rings: Option<usize>,
}

fn default_keep_traced_area() -> f64 {
    0.0
}

fn default_keep_traced_width() -> f64 {
    0.0
}

impl GeometryOptions {
    /// The paper's defaults, as a constant.
    pub const DEFAULT: Self = Self {
        connectivity: Connectivity::Eight,
        resample_spacing: 1.0,
        fusion: FusionOptions::DEFAULT,
        dp_tolerance: 0.8,
        simplification: Simplification::DouglasPeucker,
        min_ring_length: 6.0,
        min_ring_area: 2.0,
        prevent_crossings: true,
        keep_traced_area: 0.0,
        keep_traced_width: 0.0,
        min_area_ratio: 0.0,
        max_rings: None,
    };

    /// The simplification that stage G settles the curves with: method and tolerance.
    pub(crate) fn simplify(&self) -> Simplify {
        Simplify {
            method: self.simplification,
            tolerance: self.dp_tolerance,
        }
    }

    /// Sets [`GeometryOptions::max_rings`].
    pub fn with_max_rings(mut self, value: Option<usize>) -> Self {
        self.max_rings = value;
        self
    }

    /// Sets [`GeometryOptions::connectivity`].
    pub fn with_connectivity(mut self, value: Connectivity) -> Self {
        self.connectivity = value;
        self
    }

    /// Sets [`GeometryOptions::resample_spacing`].
    pub fn with_resample_spacing(mut self, value: f64) -> Self {
        self.resample_spacing = value;
        self
    }

    /// Sets [`GeometryOptions::fusion`].
    pub fn with_fusion(mut self, value: FusionOptions) -> Self {
        self.fusion = value;
        self
    }

    /// Sets [`GeometryOptions::dp_tolerance`].
    pub fn with_dp_tolerance(mut self, value: f64) -> Self {
        self.dp_tolerance = value;
        self
    }

    /// Sets [`GeometryOptions::simplification`].
    pub fn with_simplification(mut self, value: Simplification) -> Self {
        self.simplification = value;
        self
    }

    /// Sets [`GeometryOptions::min_ring_length`].
    pub fn with_min_ring_length(mut self, value: f64) -> Self {
        self.min_ring_length = value;
        self
    }

    /// Sets [`GeometryOptions::min_ring_area`].
    pub fn with_min_ring_area(mut self, value: f64) -> Self {
        self.min_ring_area = value;
        self
    }

    /// Sets [`GeometryOptions::prevent_crossings`].
    pub fn with_prevent_crossings(mut self, value: bool) -> Self {
        self.prevent_crossings = value;
        self
    }

    /// Sets [`GeometryOptions::keep_traced_area`].
    pub fn with_keep_traced_area(mut self, value: f64) -> Self {
        self.keep_traced_area = value;
        self
    }

    /// Sets [`GeometryOptions::keep_traced_width`].
    pub fn with_keep_traced_width(mut self, value: f64) -> Self {
        self.keep_traced_width = value;
        self
    }

    /// Sets [`GeometryOptions::min_area_ratio`].
    pub fn with_min_area_ratio(mut self, value: f64) -> Self {
        self.min_area_ratio = value;
        self
    }

    /// The smallest |area| a control polygon of a traced ring of signed area `area` may have:
    /// `max(min(|area|/4, min_ring_area), min_area_ratio·|area|)`.
    pub fn min_control_area(&self, area: f64) -> f64 {
        let a = area.abs();
        (0.25 * a)
            .min(self.min_ring_area.max(1e-9))
            .max(self.min_area_ratio * a)
    }

    /// Whether a traced ring of signed area `area` and perimeter `length` keeps its traced
    /// contour ([`GeometryOptions::keep_traced_area`], [`GeometryOptions::keep_traced_width`]).
    pub fn keeps_traced(&self, area: f64, length: f64) -> bool {
        let a = area.abs();
        (self.keep_traced_area > 0.0 && a <= self.keep_traced_area)
            || (self.keep_traced_width > 0.0
                && length > 0.0
                && 2.0 * a / length <= self.keep_traced_width)
    }
}

impl Default for GeometryOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl GeometryOptions {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), GeomError> {
        check_positive("resample_spacing", self.resample_spacing)?;
        self.fusion.validate()?;
        check_nonneg("dp_tolerance", self.dp_tolerance)?;
        check_nonneg("min_ring_length", self.min_ring_length)?;
        check_nonneg("min_ring_area", self.min_ring_area)?;
        check_nonneg("keep_traced_area", self.keep_traced_area)?;
        check_nonneg("keep_traced_width", self.keep_traced_width)?;
        if !(self.min_area_ratio >= 0.0 && self.min_area_ratio < 1.0) {
            return Err(GeomError::InvalidOption {
                name: "min_area_ratio",
                value: self.min_area_ratio,
                expected: "a value in [0, 1)",
            });
        }
        Ok(())
    }
}

/// Per-ring summary of the abstraction (written to `report.json` by the pipeline).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RingReport {
    /// Index of the traced ring in [`MaskGeometry::contours`].
    pub contour: usize,
    /// `true` for a hole ring (negative area).
    pub is_hole: bool,
    /// Index of the enclosing output ring (in [`MaskGeometry::rings`]), if any.
    pub parent: Option<usize>,
    /// Number of traced contour points (boundary pixel edges).
    pub contour_points: usize,
    /// Number of resampled points the fusion ran on.
    pub samples: usize,
    /// Number of control vertices in the output ring.
    pub control_vertices: usize,
    /// Maximum distance, px, of the fine contour's samples (the traced contour's points when
    /// `source` is [`CurveSource::Traced`]) from the control segment that replaces them: the error
    /// bound of the abstraction with respect to the fine contour.
    pub max_deviation: f64,
    /// Upper bound of the largest distance, px, from the traced contour's points (the mid-points
    /// of the boundary pixel edges) to the control polygon: the error with respect to the pixel
    /// boundary itself (which is within `1/(2√2)` px of the traced contour).
    pub max_deviation_contour: f64,
    /// Which curve was simplified.
    pub source: CurveSource,
    /// Shoelace area of the output ring, px² (positive outer, negative hole).
    pub area: f64,
    /// Shoelace area of the traced ring, px².
    pub contour_area: f64,
}

/// Why a traced ring was not abstracted.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum DropReason {
    /// Perimeter below [`GeometryOptions::min_ring_length`].
    TooShort {
        /// Its perimeter, px.
        length: f64,
    },
    /// |area| below [`GeometryOptions::min_ring_area`].
    TooSmall {
        /// Its |area|, px².
        area: f64,
    },
    /// Its enclosing ring was dropped.
    ParentDropped {
        /// Index of the dropped parent in [`MaskGeometry::contours`].
        parent: usize,
    },
}

impl std::fmt::Display for DropReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DropReason::TooShort { length } => write!(
                f,
                "perimeter {length:.2} px is below the minimum ring length (min_ring_length)"
            ),
            DropReason::TooSmall { area } => write!(
                f,
                "area {area:.2} px² is below the minimum ring area (min_ring_area)"
            ),
            DropReason::ParentDropped { parent } => {
                write!(f, "its enclosing ring {parent} was dropped")
            }
        }
    }
}

/// A traced ring that was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DroppedRing {
    /// Index in [`MaskGeometry::contours`].
    pub contour: usize,
    /// Why.
    pub reason: DropReason,
}

/// Output of [`abstract_mask`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MaskGeometry {
    /// Control polygons, oriented (outer positive area, holes negative), simple, pairwise
    /// non-crossing and non-touching (with `prevent_crossings`), parents before children.
    pub rings: Rings,
    /// One report per ring, same order.
    pub reports: Vec<RingReport>,
    /// Traced rings that were dropped.
    pub dropped: Vec<DroppedRing>,
    /// All traced rings ([`trace`]).
    pub contours: Vec<Contour>,
    /// Per output ring: the curve that was simplified (the hybrid curve unless a fallback was
    /// needed, see [`RingReport::source`]).
    pub fused: Vec<Ring>,
    /// Per output ring: the full fusion (coarse, fine, ε, M, W, hybrid).
    pub fusions: Vec<Fusion>,
}

impl MaskGeometry {
    /// Total number of control vertices.
    pub fn control_vertices(&self) -> usize {
        self.rings.iter().map(Vec::len).sum()
    }
    /// Largest [`RingReport::max_deviation`] (0 without rings).
    pub fn max_deviation(&self) -> f64 {
        self.reports
            .iter()
            .map(|r| r.max_deviation)
            .fold(0.0, f64::max)
    }
}

/// Decides which traced rings are kept.
pub(crate) fn drop_rings(
    contours: &[Contour],
    opts: &GeometryOptions,
) -> (Vec<usize>, Vec<DroppedRing>) {
    let mut dropped_flag = vec![false; contours.len()];
    let mut kept = Vec::new();
    let mut dropped = Vec::new();
    for (i, c) in contours.iter().enumerate() {
        let reason = if let Some(p) = c.parent.filter(|&p| dropped_flag[p]) {
            Some(DropReason::ParentDropped { parent: p })
        } else {
            let length = c.length();
            if length < opts.min_ring_length {
                Some(DropReason::TooShort { length })
            } else if c.signed_area.abs() < opts.min_ring_area || c.signed_area.abs() == 0.0 {
                Some(DropReason::TooSmall {
                    area: c.signed_area.abs(),
                })
            } else {
                None
            }
        };
        match reason {
            Some(reason) => {
                dropped_flag[i] = true;
                dropped.push(DroppedRing { contour: i, reason });
            }
            None => kept.push(i),
        }
    }
    (kept, dropped)
}

/// The whole geometry stage for one part mask: trace ([`trace`]), drop tiny rings, resample
/// ([`resample_closed`]), fuse ([`fuse`]), simplify (closed-ring Douglas–Peucker,
/// [`simplify_closed`](crate::simplify_closed)) and make the control polygons simple and
/// pairwise disjoint.
///
/// Guarantees (with `prevent_crossings`, the default): every output ring is simple, has the
/// orientation of its traced ring (outer positive, hole negative), and no two rings cross or touch.
/// If the hybrid curve of a ring already self-intersects, crosses another ring's curve, flips or
/// collapses (possible for thin slivers and rings ~1 px apart, since Gaussian smoothing moves
/// curves by up to σ²·curvature/2), that ring falls back to its fine curve and then to its traced
/// contour ([`RingReport::source`]). Vertices are then added (the farthest sample of the offending
/// segment's span) until no simplified segment conflicts with another.
///
/// An empty mask gives no rings. Errors only for out-of-range options.
///
/// ```
/// use ndarray::Array2;
/// use neusoga_scalespace::{abstract_mask, GeometryOptions};
/// let mask = Array2::from_shape_fn((64, 64), |(r, c)| {
///     let (y, x) = (r as f64 - 31.5, c as f64 - 31.5);
///     x * x + y * y < 25.0 * 25.0
/// });
/// let g = abstract_mask(mask.view(), &GeometryOptions::default()).unwrap();
/// assert_eq!(g.rings.len(), 1);
/// assert!(g.reports[0].control_vertices < 40 && g.reports[0].area > 0.0);
/// ```
pub fn abstract_mask(
    mask: ArrayView2<bool>,
    opts: &GeometryOptions,
) -> Result<MaskGeometry, GeomError> {
    opts.validate()?;
    let limit = opts.max_rings.unwrap_or(usize::MAX);
    let trace_options = TraceOptions {
        connectivity: opts.connectivity,
    };
    let contours = trace_up_to(mask, &trace_options, limit);
    if contours.len() > limit {
        return Err(GeomError::TooManyRings { limit });
    }
    let (kept, dropped) = drop_rings(&contours, opts);
    // resample and fuse every kept ring (independent: concurrently with `parallel`)
    let build = |&ci: &usize| -> Result<Fusion, GeomError> {
        let samples = resample_closed(&contours[ci].points, opts.resample_spacing)?;
        fuse(&samples, &opts.fusion)
    };
    #[cfg(feature = "parallel")]
    let built: Vec<Result<Fusion, GeomError>> = {
        use rayon::prelude::*;
        kept.par_iter().map(build).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let built: Vec<Result<Fusion, GeomError>> = kept.iter().map(build).collect();
    let fusions = built
        .into_iter()
        .collect::<Result<Vec<Fusion>, GeomError>>()?;
    Ok(simplify_rings(contours, kept, dropped, fusions, opts))
}

/// Stage G again on the traced rings and fusions of an earlier [`abstract_mask`] run, with
/// options that differ only in how the rings become control polygons (`dp_tolerance`,
/// `prevent_crossings`, `keep_traced_area`, `keep_traced_width`, `min_area_ratio`): the
/// result equals `abstract_mask(mask, opts)` on the same mask, without tracing, resampling
/// and fusing again. `earlier`: the options that gave `g`; the error
/// [`GeomError::InvalidOption`] names the first of `connectivity`, `resample_spacing`,
/// `fusion`, `min_ring_length`, `min_ring_area` that differs (those decide the traced rings,
/// the dropped ones and the fusions).
///
/// ```
/// use ndarray::Array2;
/// use neusoga_scalespace::{abstract_mask, refit, GeometryOptions};
/// let mask = Array2::from_shape_fn((64, 64), |(r, c)| {
///     let (y, x) = (r as f64 - 31.5, c as f64 - 31.5);
///     x * x + y * y < 25.0 * 25.0 && !(r == 31 && c == 31)
/// });
/// let fitted = GeometryOptions { min_ring_area: 0.25, min_ring_length: 2.0, ..Default::default() };
/// let traced = GeometryOptions { keep_traced_area: f64::MAX, ..fitted };
/// let g = abstract_mask(mask.view(), &fitted).unwrap();
/// assert_eq!(refit(&g, &fitted, &traced).unwrap(), abstract_mask(mask.view(), &traced).unwrap());
/// let coarser = GeometryOptions { resample_spacing: 2.0, ..traced };
/// assert!(refit(&g, &fitted, &coarser).is_err());
/// ```
pub fn refit(
    g: &MaskGeometry,
    earlier: &GeometryOptions,
    opts: &GeometryOptions,
) -> Result<MaskGeometry, GeomError> {
    opts.validate()?;
    let differs = |name: &'static str, value: f64| GeomError::InvalidOption {
        name,
        value,
        expected: "the value of the run being refitted",
    };
    if opts.connectivity != earlier.connectivity {
        let eight = |c: Connectivity| if c == Connectivity::Eight { 8.0 } else { 4.0 };
        return Err(differs("connectivity", eight(opts.connectivity)));
    }
    for (name, a, b) in [
        (
            "resample_spacing",
            opts.resample_spacing,
            earlier.resample_spacing,
        ),
        (
            "fusion.sigma_coarse",
            opts.fusion.sigma_coarse,
            earlier.fusion.sigma_coarse,
        ),
        (
            "fusion.sigma_fine",
            opts.fusion.sigma_fine,
            earlier.fusion.sigma_fine,
        ),
        ("fusion.tau", opts.fusion.tau, earlier.fusion.tau),
        (
            "fusion.sigma_weight",
            opts.fusion.sigma_weight,
            earlier.fusion.sigma_weight,
        ),
        (
            "min_ring_length",
            opts.min_ring_length,
            earlier.min_ring_length,
        ),
        ("min_ring_area", opts.min_ring_area, earlier.min_ring_area),
    ] {
        if a.to_bits() != b.to_bits() {
            return Err(differs(name, a));
        }
    }
    if opts.fusion != earlier.fusion {
        return Err(differs("fusion", f64::NAN));
    }
    let kept: Vec<usize> = g.reports.iter().map(|r| r.contour).collect();
    Ok(simplify_rings(
        g.contours.clone(),
        kept,
        g.dropped.clone(),
        g.fusions.clone(),
        opts,
    ))
}

/// The end of stage G: the kept traced rings `kept` (indices into `contours`) with their
/// fusions become control polygons (simplified, made simple and pairwise disjoint), with
/// their reports.
fn simplify_rings(
    contours: Vec<Contour>,
    kept: Vec<usize>,
    dropped: Vec<DroppedRing>,
    fusions: Vec<Fusion>,
    opts: &GeometryOptions,
) -> MaskGeometry {
    let mut curves: Vec<Curve> = kept
        .iter()
        .zip(&fusions)
        .map(|(&ci, f)| {
            let c = &contours[ci];
            let sign = if c.signed_area > 0.0 { 1 } else { -1 };
            let exact = opts.keeps_traced(c.signed_area, c.length());
            Curve {
                candidates: vec![f.hybrid.clone(), f.fine.clone(), c.points.clone()],
                reference: vec![1, 1, 2],
                closed: true,
                sign,
                min_area: opts.min_control_area(c.signed_area),
                level: if exact { 2 } else { 0 },
                exact,
                keep: Vec::new(),
                scale: 1.0,
            }
        })
        .collect();
    settle(&mut curves, opts.simplify(), opts.prevent_crossings);
    // ring index of each kept contour, for parent links
    let mut ring_of = vec![None; contours.len()];
    for (k, &ci) in kept.iter().enumerate() {
        ring_of[ci] = Some(k);
    }
    // each ring's control polygon and report (its deviations are most of the cost), ring by
    // ring in parallel, in ring order
    let one = |(k, (&ci, cu)): (usize, (&usize, &Curve))| {
        let c = &contours[ci];
        let ring = cu.control();
        let source = match cu.level {
            0 => CurveSource::Hybrid,
            1 => CurveSource::Fine,
            _ => CurveSource::Traced,
        };
        let report = RingReport {
            contour: ci,
            is_hole: c.is_hole,
            parent: c.parent.and_then(|p| ring_of[p]),
            contour_points: c.points.len(),
            samples: fusions[k].hybrid.len(),
            control_vertices: ring.len(),
            max_deviation: cu.max_deviation(),
            max_deviation_contour: contour_deviation(cu, &c.points),
            source,
            area: crate::signed_area(&ring),
            contour_area: c.signed_area,
        };
        (ring, report, cu.base().to_vec())
    };
    #[cfg(feature = "parallel")]
    let per_ring: Vec<_> = {
        use rayon::prelude::*;
        kept.par_iter()
            .zip(curves.par_iter())
            .enumerate()
            .map(one)
            .collect()
    };
    #[cfg(not(feature = "parallel"))]
    let per_ring: Vec<_> = kept.iter().zip(&curves).enumerate().map(one).collect();
    let mut rings = Vec::with_capacity(per_ring.len());
    let mut reports = Vec::with_capacity(per_ring.len());
    let mut fused = Vec::with_capacity(per_ring.len());
    for (ring, report, base) in per_ring {
        rings.push(ring);
        reports.push(report);
        fused.push(base);
    }
    MaskGeometry {
        rings,
        reports,
        dropped,
        contours,
        fused,
        fusions,
    }
}

/// [`RingReport::max_deviation_contour`]: maps every traced point to its arc-length position on
/// the resampled ring (samples start at the first traced point at equal steps).
fn contour_deviation(cu: &Curve, traced: &[Point2<f64>]) -> f64 {
    let n = cu.base().len();
    if cu.level == 2 {
        let pos: Vec<f64> = (0..traced.len()).map(|j| j as f64).collect();
        return cu.deviation_of(traced, &pos);
    }
    let len = crate::ring_length(traced, true);
    if len <= 0.0 || n == 0 {
        return 0.0;
    }
    let step = len / n as f64;
    let mut s = 0.0;
    let mut pos = Vec::with_capacity(traced.len());
    for j in 0..traced.len() {
        pos.push((s / step).min(n as f64 - 1e-9));
        s += (traced[(j + 1) % traced.len()] - traced[j]).norm();
    }
    cu.deviation_of(traced, &pos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_rings_stops_at_the_limit() {
        // 2×2 blocks 2 px apart: 64 components
        let mask = ndarray::Array2::from_shape_fn((32, 32), |(r, c)| r % 4 < 2 && c % 4 < 2);
        let all = abstract_mask(mask.view(), &GeometryOptions::DEFAULT).unwrap();
        assert_eq!(all.contours.len(), 64);
        let exact = GeometryOptions::DEFAULT.with_max_rings(Some(64));
        assert_eq!(abstract_mask(mask.view(), &exact).unwrap(), all);
        let under = GeometryOptions::DEFAULT.with_max_rings(Some(63));
        let e = abstract_mask(mask.view(), &under).unwrap_err();
        assert!(matches!(e, GeomError::TooManyRings { limit: 63 }), "{e}");
        assert!(e.to_string().contains("more than 63 rings"), "{e}");
        // the traced prefix stops one ring past the limit
        let first = trace_up_to(mask.view(), &TraceOptions::default(), 10);
        assert_eq!(first.len(), 11);
        assert_eq!(
            first[..],
            crate::trace(mask.view(), &TraceOptions::default())[..11]
        );
    }

    #[test]
    fn options_defaults_builders_and_validation() {
        assert_eq!(GeometryOptions::DEFAULT, GeometryOptions::default());
        assert_eq!(FusionOptions::DEFAULT, FusionOptions::default());
        assert_eq!(TraceOptions::DEFAULT, TraceOptions::default());

        let t = TraceOptions::DEFAULT.with_connectivity(Connectivity::Four);
        assert_eq!(t.connectivity, Connectivity::Four);

        let f = FusionOptions::DEFAULT.with_tau(0.5).with_sigma_fine(1.0);
        assert_eq!(f.tau, 0.5);
        assert_eq!(f.sigma_fine, 1.0);
        assert_eq!(f.sigma_coarse, FusionOptions::DEFAULT.sigma_coarse);
        assert!(f.validate().is_ok());
        assert!(FusionOptions::DEFAULT
            .with_sigma_weight(-1.0)
            .validate()
            .is_err());

        let g = GeometryOptions::DEFAULT
            .with_dp_tolerance(0.5)
            .with_prevent_crossings(false)
            .with_fusion(f)
            .with_min_area_ratio(0.75);
        assert_eq!(g.dp_tolerance, 0.5);
        assert!(!g.prevent_crossings);
        assert_eq!(g.fusion, f);
        assert_eq!(g.min_area_ratio, 0.75);
        assert!(g.validate().is_ok());
        assert!(GeometryOptions::DEFAULT
            .with_resample_spacing(0.0)
            .validate()
            .is_err());
    }
}
