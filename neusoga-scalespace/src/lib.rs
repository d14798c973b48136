//! # neusoga-scalespace — stage G of NeuSOGA: from masks to sparse control polygons
//!
//! Contour tracing with hierarchy, Gaussian scale-space (coarse/fine) fusion and closed-ring
//! Douglas–Peucker, following the paper's "Adaptive Multi-Scale Geometric Abstraction". The crate
//! depends on no other NeuSOGA stage.
//!
//! ## Conventions (DESIGN §3)
//! - Masks are `ndarray` views indexed `[row, col]`; pixel `(r, c)` is the unit square
//!   `[c, c+1] × [r, r+1]`; x grows right, y grows down. All lengths are in px, areas in px².
//! - Rings are `Vec<Point2<f64>>`, closed implicitly (no repeated first point). Outer rings have
//!   positive shoelace area `½ Σ (x_i y_{i+1} − x_{i+1} y_i)`, holes negative: the region is on
//!   the mathematical left of the direction of travel.
//! - Foreground is 8-connected, background 4-connected, unless [`Connectivity::Four`] is chosen.
//! - Traced contour points are **mid-points of boundary pixel edges** ([`trace`] explains why).
//!
//! ## Stages and entry points
//! | step | function | defaults |
//! |---|---|---|
//! | border following with hierarchy | [`trace`] | 8-connected foreground |
//! | arc-length resampling | [`resample_closed`], [`resample_open`] | 1 px |
//! | periodic Gaussian smoothing | [`smooth_closed`] (direct or FFT, same result) | σ in samples |
//! | coarse/fine fusion | [`fuse`], [`FusionOptions`] | σ_c 6, σ_f 1.5, τ 2, σ_w 3 |
//! | closed-ring Douglas–Peucker | [`simplify_closed`] | ε_DP 0.8 px |
//! | or the fewest vertices under ε_DP | [`fewest_closed`], [`Simplification`] | Douglas–Peucker |
//! | all of it for a mask | [`abstract_mask`], [`GeometryOptions`] | the above |
//! | the last step again with other simplification options | [`refit`] | — |
//! | all of it for a partition | [`abstract_partition`] | the above |
//!
//! ## Tolerances
//! Douglas–Peucker and the fewest-vertex simplification keep every dropped sample within
//! `dp_tolerance` of its replacing segment.
//! The hybrid curve differs from the fine one by `(1 − W) ε ≤ ε`, which is at most `τ` where the
//! detail mask is off, so the control polygon's deviation from the fine contour is typically
//! below `τ + ε_DP`; [`RingReport::max_deviation`] reports the measured value per ring.
//!
//! ## Errors
//! Every fallible function returns [`GeomError`]. Empty masks give no rings; rings below
//! [`GeometryOptions::min_ring_length`] / [`GeometryOptions::min_ring_area`] are dropped and
//! listed in [`MaskGeometry::dropped`]. Nothing panics on user data.
//!
//! ## Features
//! `parallel` (default): [`abstract_mask`] resamples, fuses and simplifies the rings on rayon's
//! thread pool; the output is identical to the serial build.

mod abstraction;
mod error;
mod fewest;
mod intersect;
mod partition;
mod refine;
mod simplify;
mod smooth;
mod trace;

pub use abstraction::{
    abstract_mask, refit, DropReason, DroppedRing, GeometryOptions, MaskGeometry, RingReport,
};
pub use error::GeomError;
pub use fewest::{fewest_closed, fewest_open, Simplification, SCAN_LIMIT};
pub use partition::{
    abstract_partition, abstract_partition_within, trace_partition, Arc, ArcReport,
    BoundaryNetwork, PartitionGeometry, PartitionRing,
};
pub use refine::CurveSource;
pub use simplify::{
    closed_anchors, segment_distance_sq, simplify_closed, simplify_open, Simplified,
};
pub use smooth::{
    fuse, fuse_open_fixed, resample_closed, resample_open, smooth_closed, smooth_closed_direct,
    smooth_closed_fft, smooth_open_fixed, Fusion, FusionOptions, DIRECT_MAX_TAPS, TRUNCATE,
};
pub use trace::{trace, Connectivity, Contour, TraceOptions};

/// A closed polygon: its vertices in order, the last one joined to the first (the same type as
/// `neusoga_areaspline::Ring`, which the control polygons become).
pub type Ring = Vec<nalgebra::Point2<f64>>;

/// The rings of one region: outer rings with a positive shoelace area, holes with a negative
/// one.
pub type Rings = Vec<Ring>;

use nalgebra::Point2;

/// Shoelace area `½ Σ (x_i y_{i+1} − x_{i+1} y_i)` of a closed ring, px² (positive for outer
/// rings in pixel coordinates).
pub fn signed_area(ring: &[Point2<f64>]) -> f64 {
    let n = ring.len();
    if n < 3 {
        return 0.0;
    }
    // relative to the first point for accuracy far from the origin
    let o = ring[0];
    let mut s = 0.0;
    for i in 1..n - 1 {
        let a = ring[i] - o;
        let b = ring[i + 1] - o;
        s += a.x * b.y - b.x * a.y;
    }
    0.5 * s
}

/// Length of a polyline, px; `closed` adds the segment from the last point to the first.
pub fn ring_length(pts: &[Point2<f64>], closed: bool) -> f64 {
    let n = pts.len();
    if n < 2 {
        return 0.0;
    }
    let mut s: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    if closed {
        s += (pts[0] - pts[n - 1]).norm();
    }
    s
}

/// Is the closed ring simple (no two non-adjacent edges meet, adjacent edges meet only at their
/// shared vertex)? `O(n)` expected with a uniform grid.
pub fn is_simple(ring: &[Point2<f64>]) -> bool {
    intersect::conflicts(&[intersect::Poly {
        pts: ring,
        closed: true,
    }])
    .is_empty()
}

/// Do any two of the closed rings cross or touch, or is any of them not simple?
pub fn rings_conflict(rings: &[Vec<Point2<f64>>]) -> bool {
    let polys: Vec<intersect::Poly<'_>> = rings
        .iter()
        .map(|r| intersect::Poly {
            pts: r,
            closed: true,
        })
        .collect();
    !intersect::conflicts(&polys).is_empty()
}
