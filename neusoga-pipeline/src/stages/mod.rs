//! The stages the pipeline composes, O → T → P → G → S, one module each:
//!
//! * [`topology`]: stages E and T (the EDT and the topology);
//! * [`perception`]: stage P (the segmentation, made a partition);
//! * [`geometry`]: stage G (the control polygons of the parts);
//! * [`synthesis`]: stage S (the area splines at a radius, `{G ≥ 1/2}`, the check's verdict);
//! * [`symbol`]: stage S as a whole (the radius search, then the traced fallback);
//! * [`radius`]: the Betti check's search over the kernel radius and the kernel's reason;
//! * [`measure`]: the boundary curve `F = 0` and the metrics;
//! * [`analysis`]: the model's invariants, symmetries, motifs and graph (`neusoga-reason`).
//!
//! Which stages run beside which is [`crate::schedule`]'s business, not theirs.

pub(crate) mod analysis;
pub(crate) mod geometry;
pub(crate) mod measure;
pub(crate) mod perception;
pub(crate) mod radius;
pub(crate) mod symbol;
pub(crate) mod synthesis;
pub(crate) mod topology;

use std::time::Instant;

use ndarray::Array2;

pub use analysis::analyze_model;
pub use geometry::PartsGeometry;
pub use measure::{
    boundary_curve, compose_raster, LostFeature, Metrics, CURVE_SAMPLES, CURVE_TOLERANCE,
};
pub use radius::{
    KernelChoice, KernelReason, PolygonFallback, RadiusOrigin, SearchSummary, TracedFallback,
};
pub use synthesis::build_model;

/// Milliseconds since `t`.
pub(crate) fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// `a == b`, as one memory comparison when both are in standard layout.
pub(crate) fn same_mask(a: &Array2<bool>, b: &Array2<bool>) -> bool {
    match (a.as_slice(), b.as_slice()) {
        (Some(x), Some(y)) => a.dim() == b.dim() && x == y,
        _ => a == b,
    }
}
