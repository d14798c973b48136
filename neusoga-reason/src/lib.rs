//! # neusoga-reason — reasoning on area-spline models
//!
//! Operates on the symbol alone (a [`neusoga_areaspline::Model`], as in `model.json`):
//!
//! * **Exact invariants** ([`Invariants`]): area, centroid, central moments up to order 4, Hu's
//!   seven invariants and the principal axes of the field `G` itself, in closed form. Each
//!   ring's moments come from Green's theorem edge by edge ([`Moments::of_rings`]); since
//!   `G = χ_P ∗ K` and the kernel is a tensor product of centred factors with moments `μ_k`
//!   ([`kernel_moments`]), `M_pq(G) = Σ C(p,i) C(q,j) M_ij(χ_P) μ_{p−i} μ_{q−j}`
//!   ([`Moments::convolved`]). The length and the Betti numbers of `F = 0` come from its
//!   traced level set.
//! * **Symmetry discovery** ([`Symmetry`]): mirror axes and the rotation order about the
//!   centroid, each scored by the L1 distance between `G` and `G ∘ T` ([`symmetry`] module
//!   docs say how exactly).
//! * **Repeated motifs** ([`Motif`]): rings of the same shape up to a similarity, each member
//!   with the transform from the group's representative and the residual ([`motifs`] module
//!   docs).
//! * **The structure graph** ([`Graph`]): parts and rings as nodes; `boundary`, `contains`,
//!   `adjacent`, `mirror` and `same_motif` edges ([`graph`] module docs).
//! * **Comparison** ([`compare()`], [`Descriptor`]): a distance between models' invariants,
//!   and the symmetric difference after aligning one onto the other.
//!
//! [`analyze`] does all but the comparison; [`Analysis::to_json`] writes `analysis.json`
//! (`"format": "neusoga-analysis/1"`) and [`svg::to_svg`] draws it (`analysis.svg`). Angles are
//! in degrees in `[0, 180)`, from +x toward +y in the pixel frame (y down).

mod analysis;
pub mod compare;
mod error;
pub mod graph;
mod invariants;
mod moments;
pub mod motifs;
pub mod svg;
pub mod symmetry;

pub use analysis::{analyze, analyze_sampled, Analysis, AnalysisOptions, ANALYSIS_FORMAT};
pub use compare::{compare, index, Comparison, Descriptor, Index, Neighbour};
pub use error::ReasonError;
pub use graph::{structure_graph, Edge, Graph, Node};
pub use invariants::{hu_invariants, Betti, CentralMoments, Invariants, PrincipalAxis};
pub use moments::{kernel_moments, Moments, MAX_ORDER};
pub use motifs::{motifs, Motif, MotifMember, MotifOptions};
pub use symmetry::{FieldSamples, Reflection, Rotation, Symmetry, SymmetryOptions};

/// An angle in radians as degrees in `[0, 180)` (a direction of a line).
pub(crate) fn angle_deg(t: f64) -> f64 {
    let d = t.to_degrees().rem_euclid(180.0);
    if d >= 180.0 {
        0.0
    } else {
        d
    }
}
