//! [`PipelineOptions`], the presets, and the geometry [`Parameters`] they give an observation.

use neusoga_scalespace::{GeometryOptions, Simplification};
use serde::Serialize;

use super::PipelineError;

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

impl Overlap {
    /// How parts that are not one part and not a partition compose under this choice.
    pub(crate) fn union(self) -> neusoga_areaspline::Composition {
        match self {
            Overlap::SmoothUnion | Overlap::Partition => {
                neusoga_areaspline::Composition::SmoothUnion
            }
            Overlap::RUnion => neusoga_areaspline::Composition::RUnion,
        }
    }
}

/// The default [`PipelineOptions::max_rings`]: 50 000 rings (a 1024² mask of random noise
/// has about 72 000, a scanned page of text a few thousand).
pub const MAX_RINGS: usize = 50_000;

/// Options of [`crate::Pipeline`]; see the [`crate::pipeline`] documentation for how they
/// combine.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineOptions {
    /// Parameter mode. Default: [`Preset::ErrorBounded`].
    pub preset: Preset,
    /// Maximum boundary error E in px (error-bounded mode); finite, > 0, and at most the
    /// observation's larger side (a wider bound constrains nothing; checked by
    /// [`PipelineOptions::validate_for`]). Default: 1.0.
    pub max_error: f64,
    /// Kernel B-spline degree d, at most [`neusoga_areaspline::MAX_DEGREE`]. Default: 3 (C³
    /// field).
    pub degree: usize,
    /// Kernel radius R in px, finite and > 0; `None` chooses it ([`crate::pipeline`]).
    /// Default: `None`.
    pub radius: Option<f64>,
    /// Smallest R the Betti check may reduce to, px; finite, > 0. Default: 0.5.
    pub min_radius: f64,
    /// Factor applied to R at each Betti-check step, in (0, 1). Default: 0.75.
    pub radius_step: f64,
    /// Compare the Betti numbers of `{G ≥ 1/2}` with the observation's and reduce R until
    /// they agree; in the error-bounded mode also until the two masks' boundaries lie within
    /// 2E + √2 px of each other ([`crate::metrics::far_boundary`]). Default: `true`.
    pub betti_check: bool,
    /// Composition of parts that are not a partition. Default: [`Overlap::Partition`].
    pub overlap: Overlap,
    /// Geometry options to use instead of the preset's (advanced). Default: `None`.
    pub geometry: Option<GeometryOptions>,
    /// Compute the boundary curve and the metrics. Default: `true`.
    pub metrics: bool,
    /// Analyse the model ([`crate::Abstraction::analysis`]: invariants, symmetries, motifs,
    /// graph; for `analysis.json`). Default: `true`.
    pub analysis: bool,
    /// The most rings (components and holes of the observation) a run takes, ≥ 1; more is
    /// [`PipelineError::TooManyRings`], found by stage T before the costly stages (random noise
    /// has a ring every few pixels, and stages G and S cost about 0.2 ms per ring on one
    /// core). Default: [`MAX_RINGS`].
    pub max_rings: usize,
    /// Sample G at every pixel centre into [`crate::Abstraction::field`] (for `field.npy` and
    /// the stage panels); with `false` the field is a 0 × 0 array and the symbol stage costs
    /// only the Betti checks on `{G ≥ 1/2}`. Default: `true`.
    pub field: bool,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        PipelineOptions::DEFAULT
    }
}

impl PipelineOptions {
    /// The default options (each field's documentation gives its default).
    pub const DEFAULT: Self = PipelineOptions {
        preset: Preset::ErrorBounded,
        max_error: 1.0,
        degree: 3,
        radius: None,
        min_radius: 0.5,
        radius_step: 0.75,
        betti_check: true,
        overlap: Overlap::Partition,
        geometry: None,
        max_rings: MAX_RINGS,
        metrics: true,
        analysis: true,
        field: true,
    };

    /// Sets [`PipelineOptions::preset`].
    pub fn with_preset(mut self, preset: Preset) -> Self {
        self.preset = preset;
        self
    }

    /// Sets [`PipelineOptions::max_error`].
    pub fn with_max_error(mut self, max_error: f64) -> Self {
        self.max_error = max_error;
        self
    }

    /// Sets [`PipelineOptions::degree`].
    pub fn with_degree(mut self, degree: usize) -> Self {
        self.degree = degree;
        self
    }

    /// Sets [`PipelineOptions::radius`].
    pub fn with_radius(mut self, radius: Option<f64>) -> Self {
        self.radius = radius;
        self
    }

    /// Sets [`PipelineOptions::min_radius`].
    pub fn with_min_radius(mut self, min_radius: f64) -> Self {
        self.min_radius = min_radius;
        self
    }

    /// Sets [`PipelineOptions::radius_step`].
    pub fn with_radius_step(mut self, radius_step: f64) -> Self {
        self.radius_step = radius_step;
        self
    }

    /// Sets [`PipelineOptions::betti_check`].
    pub fn with_betti_check(mut self, yes: bool) -> Self {
        self.betti_check = yes;
        self
    }

    /// Sets [`PipelineOptions::overlap`].
    pub fn with_overlap(mut self, overlap: Overlap) -> Self {
        self.overlap = overlap;
        self
    }

    /// Sets [`PipelineOptions::analysis`].
    pub fn with_analysis(mut self, yes: bool) -> Self {
        self.analysis = yes;
        self
    }

    /// Sets [`PipelineOptions::geometry`].
    pub fn with_geometry(mut self, geometry: Option<GeometryOptions>) -> Self {
        self.geometry = geometry;
        self
    }

    /// Sets [`PipelineOptions::metrics`].
    pub fn with_metrics(mut self, yes: bool) -> Self {
        self.metrics = yes;
        self
    }

    /// Sets [`PipelineOptions::max_rings`].
    pub fn with_max_rings(mut self, value: usize) -> Self {
        self.max_rings = value;
        self
    }

    /// Sets [`PipelineOptions::field`].
    pub fn with_field(mut self, yes: bool) -> Self {
        self.field = yes;
        self
    }

    /// Checks the options against an observation of `rows × cols` pixels: `max_error` at most
    /// the larger side.
    pub fn validate_for(&self, rows: usize, cols: usize) -> Result<(), PipelineError> {
        let side = rows.max(cols);
        if self.max_error > side as f64 {
            return Err(PipelineError::InvalidOption {
                field: "max_error".into(),
                value: short_number(self.max_error),
                expected: format!(
                    "at most the observation's larger side, {side} px (a wider bound constrains nothing)"
                ),
            });
        }
        Ok(())
    }

    /// Checks the options; the error names the first bad field.
    pub fn validate(&self) -> Result<(), PipelineError> {
        let bad = |field: &str, value: f64, expect: &str| PipelineError::InvalidOption {
            field: field.to_string(),
            value: short_number(value),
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
        if self.max_rings == 0 {
            return Err(bad("max_rings", 0.0, "at least 1"));
        }
        Ok(())
    }

    /// The kernel radius whose corner rounding uses the error budget: `CORNER_FACTOR`·E of a
    /// 90° corner, R = (d+1)h/2 ([`corner_cut`]).
    pub(crate) fn radius_from_error(&self, max_error: f64) -> f64 {
        let d = self.degree;
        0.5 * (d as f64 + 1.0) * CORNER_FACTOR * max_error / corner_cut(d)
    }

    /// The reach of the boundary check, `2E + √2` px: with the check on in the error-bounded
    /// mode, a synthesis passes only if the boundaries of the observation and of `{G ≥ 1/2}`
    /// lie within it of each other ([`crate::metrics::far_boundary`]); `None` otherwise.
    pub(crate) fn boundary_reach(&self) -> Option<f64> {
        (self.betti_check && self.preset == Preset::ErrorBounded)
            .then_some(2.0 * self.max_error + std::f64::consts::SQRT_2)
    }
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

impl Parameters {
    /// The parameters `options` give an observation of `rows × cols` px.
    pub fn new(options: &PipelineOptions, rows: usize, cols: usize) -> Parameters {
        let o = options;
        let s = size_scale(rows, cols);
        let mut g = GeometryOptions::default();
        let (e, scale) = match o.preset {
            Preset::Paper => {
                g.fusion.sigma_coarse *= s;
                g.fusion.sigma_fine *= s;
                g.fusion.sigma_weight *= s;
                // the paper drops rings below 6 px perimeter; here the Betti check keeps them,
                // with the error-bounded mode's small-ring rules
                keep_small_rings(&mut g);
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
                g.simplification = Simplification::FewestVertices;
                keep_small_rings(&mut g);
                (o.max_error, s)
            }
        };
        if let Some(custom) = o.geometry {
            g = custom;
        }
        g.max_rings = Some(g.max_rings.map_or(o.max_rings, |m| m.min(o.max_rings)));
        Parameters {
            preset: o.preset,
            max_error: e,
            scale,
            geometry: g,
        }
    }
}

/// Keeps every ring down to a single pixel (perimeter 2.83, area 0.5), so that the Betti check
/// lowers R until such small holes and specks survive, and keeps one-pixel holes, specks and
/// slits as traced, so that their pixel centres stay inside their rings (smoothing and
/// simplification would pinch them); control polygons keep `MIN_AREA_RATIO` of their area.
fn keep_small_rings(g: &mut GeometryOptions) {
    g.min_ring_length = MIN_RING_LENGTH;
    g.min_ring_area = MIN_RING_AREA;
    g.keep_traced_area = KEEP_TRACED_AREA;
    g.keep_traced_width = KEEP_TRACED_WIDTH;
    g.min_area_ratio = MIN_AREA_RATIO;
}

/// σ scaling factor for an observation of `rows × cols` px: `max(rows, cols) / 512`, at least 1
/// in the error-bounded mode (so small canvases keep the paper's σ's).
fn size_scale(rows: usize, cols: usize) -> f64 {
    rows.max(cols) as f64 / 512.0
}

/// `x` for a message: as written (`2.5`, `-1`) in the usual range, in exponent form (`1e-300`)
/// where the decimal form would run to hundreds of digits.
pub(crate) fn short_number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::{Parameters, PipelineOptions, Preset, DP_FACTOR};
    use neusoga_scalespace::Simplification;

    #[test]
    fn the_error_bounded_mode_has_the_fewest_vertices_and_the_paper_douglas_peucker() {
        let bounded = Parameters::new(&PipelineOptions::default().with_max_error(2.0), 512, 512);
        assert_eq!(
            bounded.geometry.simplification,
            Simplification::FewestVertices
        );
        assert_eq!(bounded.geometry.dp_tolerance, DP_FACTOR * 2.0);
        let paper = Parameters::new(
            &PipelineOptions::default().with_preset(Preset::Paper),
            512,
            512,
        );
        assert_eq!(
            paper.geometry.simplification,
            Simplification::DouglasPeucker
        );
        assert_eq!(paper.geometry.dp_tolerance, 0.8);
    }
}
