//! # neusoga-areaspline — the Implicit Area Spline
//!
//! Exact, closed-form, `C^d`-smooth, additive implicit fields of polygons:
//!
//! ```text
//! G_P(p) = ∫∫ χ_P(q) K(p − q) dq ∈ [0, 1],     F_P = G_P − 1/2,     boundary F_P = 0
//! ```
//!
//! where `K(z) = B(z₁) B(z₂)` is a tensor product of centred uniform B-splines of degree `d`
//! and knot spacing `h` ([`Kernel`]). This crate depends on no other NeuSOGA stage.
//!
//! ## Conventions
//! * Points are `nalgebra::Point2<f64>`; rings are `Vec<Point2<f64>>`, closed implicitly (no
//!   repeated first vertex). Any units work; the NeuSOGA pipeline uses pixel coordinates with
//!   x to the right and y down (pixel `(r, c)` is `[c, c+1] × [r, r+1]`).
//! * Orientation: a ring with positive shoelace area `A = ½ Σ (x_i y_{i+1} − x_{i+1} y_i)` is
//!   an outer boundary, negative a hole. Inside is positive: `F = G − 1/2 > 0` inside.
//! * Rasters are `ndarray::Array2<f64>` indexed `[row, col]`, sampled on a [`Grid`] at
//!   `(x0 + c·dx, y0 + r·dy)`.
//!
//! ## The mathematics (how `G` is evaluated)
//! By Green's theorem `G_P = Σ_edges E(a, b)` with, for the edge `a → b`, `e = b − a`,
//! `α = p₁ − a₁`, `β = p₂ − a₂` and `C(t) = ∫_{−∞}^t B`:
//!
//! ```text
//! E(a,b)(p) = −e₂ ∫₀¹ C(α − t e₁) B(β − t e₂) dt
//! ∇E        = (−e₂, e₁) ∫₀¹ B(α − t e₁) B(β − t e₂) dt          (summed over closed rings)
//! H₁₁ = −e₂ ∫ B′(x)B(y),   H₁₂ = −e₂ ∫ B(x)B′(y),   H₂₂ = e₁ ∫ B(x)B′(y)
//! ```
//!
//! Between consecutive breakpoints (where `α − t e₁` or `β − t e₂` crosses a knot
//! `−R + j h`), the integrand is a polynomial of degree `≤ 2d + 1`, so Gauss–Legendre with
//! `d + 1` nodes per piece is exact: `G` is computed in closed form (no truncated-power finite
//! differences, which lose all precision on real shapes). Exact shortcuts: horizontal edges
//! contribute 0 to `G`; an edge whose y-range misses `(p₂ − R, p₂ + R)` contributes 0; the
//! part of an edge at `x ≥ p₁ + R` contributes 0, and the part at `x ≤ p₁ − R` contributes
//! `C(s₁) − C(s₀)` in closed form (`C ≡ 1` there). `E(b, a) = −E(a, b)`: each undirected edge
//! is evaluated in one canonical orientation, and the edge multiset is merged before
//! evaluation, so shared edges of a partition cancel exactly and [`AreaSpline::sum`] of a
//! partition equals the whole bit for bit.
//!
//! Properties (all tested): `0 ≤ G ≤ 1` for simple rings; `G = 1` deep inside and `0` far
//! outside; `G = 1/2` exactly on an edge whose R-window meets no other edge; `∫G = area`;
//! `G` is `C^d`, with the `(d+1)`-th derivative jumping across lines through axis-parallel
//! edges; gradient and Hessian equal finite differences; raster equals point evaluation.
//!
//! Geometry of the boundary `G = 1/2`: straight parts of edges are reproduced exactly; convex
//! corners are cut and reflex corners filled by about `0.33 h` (`d = 1`) to `0.46 h`
//! (`d = 3`) at 90°; strips narrower than about `0.6 h … 0.8 h` vanish.
//!
//! ## Point evaluation
//! [`Field::value`], [`Field::gradient`] and [`Field::hessian`] of an [`AreaSpline`] visit only
//! the edges near the point, through an index built on the first point query (square bins of
//! at least `R`, about two edges per bin). The gradient and the Hessian vanish for edges
//! outside the kernel's support. The value also receives the far-left constants
//! `φ(b₂) − φ(a₂)`, `φ(y) = C(p₂ − y)`, of every edge left of the window. Along a closed ring
//! those telescope, so their sum over all edges at `x < X` (a lattice line just left of
//! `p₁ − R`) reduces to the ring's crossings of `x = X`, `± φ(y_c)`. The crossings above the
//! window (`φ = 1`) are counted once per lattice node when the index is built; the rest lie
//! next to the point and are corrected edge by edge. The value is therefore exact at a cost
//! set by the edges around the point, not by how many lie in its row. It equals the plain sum
//! over all edges to `10⁻¹²` (tested on lattice-aligned rings, where vertices and vertical
//! edges lie on the index's lines).
//!
//! ## Raster evaluation
//! [`AreaSpline::sample`] evaluates each non-horizontal edge only on the samples of its
//! R-grown band; for samples further right on the same row, the edge's contribution is a
//! per-row constant that goes into a carry array, prefix-summed once per row. The cost is
//! `O(Σ_e (|Δx| + 2R)(|Δy| + 2R) + pixels)`. It agrees with point evaluation up to
//! summation order (`≤ 10⁻¹²` absolute; every per-edge term is bit-identical).
//!
//! [`AreaSpline::sample_mask`] gives the super-level set `{G ≥ level}` without the `f64` raster:
//! `G` is evaluated (exactly as above) only at samples where every one of three boxes around
//! the sample (a square, a tall and a wide rectangle, sized so that the kernel's mass inside
//! exceeds `max(level, 1 − level)`) meets an edge; every other sample is decided by the winding
//! number of the rings; at level 1/2 also every sample whose support square meets a single
//! edge (the half-plane rule: the kernel is point-symmetric). Exact for rings whose winding
//! number is 0 or 1 (otherwise it thresholds [`AreaSpline::sample`]);
//! [`AreaSpline::sample_mask_with_stats`] counts the evaluations.
//!
//! ## Example
//! ```
//! use nalgebra::Point2;
//! use neusoga_areaspline::{AreaSpline, Field, Grid, Kernel};
//! let tri = vec![Point2::new(2.0, 2.0), Point2::new(30.0, 4.0), Point2::new(10.0, 28.0)];
//! let g = AreaSpline::new(vec![tri], Kernel::from_radius(3, 3.0)?)?;
//! let raster = g.sample(&Grid::pixel_centers(32, 32))?;
//! assert!((raster[[10, 12]] - g.value(Point2::new(12.5, 10.5))).abs() < 1e-12);
//! # Ok::<(), neusoga_areaspline::SplineError>(())
//! ```

// `!(a < b)` is deliberate throughout: it is also true when a value is NaN.
#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(a < b)` is also true when a value is NaN, which is what is meant"
)]

pub mod compose;
mod error;
pub mod export;
mod field;
mod frame;
mod grid;
mod kernel;
mod levelset;
mod model;
mod rings_mask;
mod spline;
pub mod svg;
mod traced;

pub use compose::{
    RIntersection, RUnion, SmoothDifference, SmoothIntersection, SmoothUnion, Smoothing,
};
pub use error::SplineError;
pub use export::{export, glsl_edge_texture, CodeWriter, ExportData, Language};
pub use field::{Field, LEVEL};
pub use frame::Frame;
pub use grid::Grid;
pub use kernel::{Kernel, MAX_DEGREE};
pub use levelset::{level_set, level_set_with, LevelSetOptions};
pub use model::{Composition, ImageSize, Model, ModelField, ModelPart, MODEL_FORMAT};
pub use rings_mask::rings_mask;
pub use spline::{sample_field, shoelace, AreaSpline, RasterStats};
pub use svg::{to_svg, to_svg_with, write_svg, SvgStyle};
pub use traced::{traced_level_mask, traced_level_mask_with, TRACED_TIE};

/// A closed polygon: its vertices in order, the last one joined to the first.
pub type Ring = Vec<nalgebra::Point2<f64>>;

/// The rings of one region: outer rings with a positive shoelace area, holes with a negative
/// one (DESIGN §3).
pub type Rings = Vec<Ring>;
