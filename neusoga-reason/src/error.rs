//! The crate's error type.

use neusoga_areaspline::SplineError;
use thiserror::Error;

/// Everything that can go wrong in this crate. Every variant carries the offending values.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReasonError {
    /// The model has no part: there is nothing to analyse.
    #[error("the model has no parts; there is nothing to analyse")]
    NoParts,
    /// A vertex of the model is NaN or infinite.
    #[error("part {part} ring {ring} vertex {vertex} is ({x}, {y}); coordinates must be finite")]
    NonFinite {
        /// Index of the part in the model.
        part: usize,
        /// Index of the ring in the part.
        ring: usize,
        /// Index of the vertex in the ring.
        vertex: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// `∫G` is not positive (the rings cancel, or the holes outweigh the outer rings), so the
    /// centroid and the normalised invariants are undefined.
    #[error("the model's area ∫G = {area} is not positive; its invariants are undefined")]
    NoArea {
        /// The area found.
        area: f64,
    },
    /// An option is out of its range.
    #[error("option {name} = {value} is out of range: {expected}")]
    Option {
        /// The option's name.
        name: &'static str,
        /// Its value, as given.
        value: f64,
        /// The accepted range, in words.
        expected: &'static str,
    },
    /// The model's field could not be built or sampled.
    #[error(transparent)]
    Spline(#[from] SplineError),
}

impl ReasonError {
    /// `Err(ReasonError::Option { … })`: the option `name` is `value`, not in `expected`.
    pub(crate) fn out_of_range(
        name: &'static str,
        value: f64,
        expected: &'static str,
    ) -> Result<(), ReasonError> {
        Err(ReasonError::Option {
            name,
            value,
            expected,
        })
    }
}
