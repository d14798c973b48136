//! Exact invariants of a model's field `G`: area, centroid, central moments, Hu's seven
//! invariants, principal axes, and the length and Betti numbers of its boundary.

use crate::Moments;
use nalgebra::Point2;
use neusoga_areaspline::Rings;
use serde::Serialize;

/// The central moments `μ_pq = ∫∫ (x − x̄)^p (y − ȳ)^q G` of orders 2 to 4 (`μ00` is the
/// area, `μ10 = μ01 = 0`), in pixel units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(missing_docs, reason = "each field is the moment its name says")]
pub struct CentralMoments {
    pub mu20: f64,
    pub mu11: f64,
    pub mu02: f64,
    pub mu30: f64,
    pub mu21: f64,
    pub mu12: f64,
    pub mu03: f64,
    pub mu40: f64,
    pub mu31: f64,
    pub mu22: f64,
    pub mu13: f64,
    pub mu04: f64,
}

impl CentralMoments {
    /// The orders 2 to 4 of moments taken about the centroid.
    pub fn from_moments(m: &Moments) -> CentralMoments {
        CentralMoments {
            mu20: m.get(2, 0),
            mu11: m.get(1, 1),
            mu02: m.get(0, 2),
            mu30: m.get(3, 0),
            mu21: m.get(2, 1),
            mu12: m.get(1, 2),
            mu03: m.get(0, 3),
            mu40: m.get(4, 0),
            mu31: m.get(3, 1),
            mu22: m.get(2, 2),
            mu13: m.get(1, 3),
            mu04: m.get(0, 4),
        }
    }
}

/// One principal axis of `G`: an eigenvector of its second central moments.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PrincipalAxis {
    /// Direction in degrees in `[0, 180)`, from +x toward +y (y down in the pixel frame).
    pub angle_deg: f64,
    /// The width of the boundary `{G = level}` measured along this direction (max − min of
    /// its points projected on the axis), in pixels; 0 without a boundary.
    pub extent: f64,
    /// The standard deviation of `G` along the axis, `√(λ / area)` with `λ` the eigenvalue.
    pub sigma: f64,
}

/// Betti numbers of the region `{G ≥ level}`: components and holes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Betti {
    /// Connected components (boundary rings of positive area).
    pub b0: usize,
    /// Holes (boundary rings of negative area).
    pub b1: usize,
}

/// The invariants of a model's field `G` ([`crate::analyze`]).
///
/// The moments are those of `G` itself, not of its region: `G = χ_P ∗ K`, so its second
/// central moments are the polygons' plus `area · σ²` on the diagonal (`σ` the kernel
/// factor's standard deviation). For a sum of parts they are exact (closed form, rounding
/// aside). A smooth or R-function union does not vanish far from its parts (its integral over
/// the plane diverges): its moments are those of the region `{G ≥ level}`, by Green's
/// theorem on the traced boundary ([`Invariants::exact`] is then false).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Invariants {
    /// `∫∫ G` (px²).
    pub area: f64,
    /// The centroid `(x̄, ȳ)` of `G` (px).
    pub centroid: [f64; 2],
    /// The central moments of orders 2 to 4.
    pub central_moments: CentralMoments,
    /// Hu's seven moment invariants of `G`, from the normalised central moments
    /// `η_pq = μ_pq / μ00^{1 + (p+q)/2}`: invariant under translation, rotation and uniform
    /// scaling of the model with its kernel; `hu[6]` changes sign under reflection.
    pub hu: [f64; 7],
    /// The major then the minor axis (for isotropic second moments the major axis is at 0°).
    pub principal_axes: [PrincipalAxis; 2],
    /// The length of the boundary `{G = level}` (px), from its traced level set.
    pub perimeter: f64,
    /// Betti numbers of `{G ≥ level}`, from its traced level set.
    pub betti: Betti,
    /// Whether the moments are those of `G` in closed form (a sum of parts) rather than those
    /// of the traced region (a union composition).
    pub exact: bool,
    /// The moments of `G` up to order 4 about the centroid.
    #[serde(skip)]
    pub moments: Moments,
}

impl Invariants {
    /// The invariants from the moments of `G` about its centroid and the traced boundary
    /// `{G = level}` (oriented rings: outer positive, holes negative).
    pub fn new(moments: Moments, exact: bool, boundary: &Rings) -> Invariants {
        let c = moments.origin();
        let central = CentralMoments::from_moments(&moments);
        let area = moments.get(0, 0);
        Invariants {
            area,
            centroid: [c.x, c.y],
            central_moments: central,
            hu: hu_invariants(&moments),
            principal_axes: principal_axes(&central, area, c, boundary),
            perimeter: boundary.iter().map(|r| ring_length(r)).sum(),
            betti: betti(boundary),
            exact,
            moments,
        }
    }
}

/// Hu's seven invariants of moments taken about the centroid, from the normalised central
/// moments `η_pq = μ_pq / μ00^{1 + (p+q)/2}` (Hu 1962; OpenCV's `HuMoments` of the same
/// moments).
pub fn hu_invariants(m: &Moments) -> [f64; 7] {
    let m00 = m.get(0, 0);
    let eta = |p: usize, q: usize| m.get(p, q) / m00.powf(1.0 + (p + q) as f64 / 2.0);
    let (n20, n02, n11) = (eta(2, 0), eta(0, 2), eta(1, 1));
    let (n30, n03, n21, n12) = (eta(3, 0), eta(0, 3), eta(2, 1), eta(1, 2));
    let (a, b) = (n30 + n12, n21 + n03);
    let (c, d) = (n30 - 3.0 * n12, 3.0 * n21 - n03);
    [
        n20 + n02,
        (n20 - n02).powi(2) + 4.0 * n11 * n11,
        c * c + d * d,
        a * a + b * b,
        c * a * (a * a - 3.0 * b * b) + d * b * (3.0 * a * a - b * b),
        (n20 - n02) * (a * a - b * b) + 4.0 * n11 * a * b,
        d * a * (a * a - 3.0 * b * b) - c * b * (3.0 * a * a - b * b),
    ]
}

/// The eigenvectors of the second central moments, with the boundary's extent along each.
fn principal_axes(
    m: &CentralMoments,
    area: f64,
    c: Point2<f64>,
    boundary: &Rings,
) -> [PrincipalAxis; 2] {
    let (a, b, d) = (m.mu20, m.mu11, m.mu02);
    let half_diff = 0.5 * (a - d);
    let r = half_diff.hypot(b);
    let (l1, l2) = (0.5 * (a + d) + r, 0.5 * (a + d) - r);
    let theta = 0.5 * b.atan2(half_diff);
    let axis = |t: f64, l: f64| PrincipalAxis {
        angle_deg: crate::angle_deg(t),
        extent: extent_along(boundary, c, t),
        sigma: (l.max(0.0) / area).sqrt(),
    };
    [
        axis(theta, l1),
        axis(theta + std::f64::consts::FRAC_PI_2, l2),
    ]
}

/// max − min of the boundary's vertices projected on the direction `t` (radians).
fn extent_along(boundary: &Rings, c: Point2<f64>, t: f64) -> f64 {
    let (s, co) = t.sin_cos();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for p in boundary.iter().flatten() {
        let v = (p.x - c.x) * co + (p.y - c.y) * s;
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if hi >= lo {
        hi - lo
    } else {
        0.0
    }
}

/// The length of a closed polyline.
pub(crate) fn ring_length(ring: &[Point2<f64>]) -> f64 {
    let n = ring.len();
    (0..n).map(|i| (ring[(i + 1) % n] - ring[i]).norm()).sum()
}

/// Outer rings are components, holes are holes (each bounded component of a planar region
/// has one outer boundary, each hole one inner boundary).
fn betti(boundary: &Rings) -> Betti {
    let (mut b0, mut b1) = (0, 0);
    for r in boundary {
        let a = neusoga_areaspline::shoelace(r);
        if a > 0.0 {
            b0 += 1;
        } else if a < 0.0 {
            b1 += 1;
        }
    }
    Betti { b0, b1 }
}
