//! The crate's error type.

/// Everything that can go wrong in this crate. Every variant names the offending values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeomError {
    /// A ring or arc has fewer points than the operation needs.
    #[error("{what} has {len} points, at least {min} are needed")]
    TooFewPoints {
        /// What was given ("ring", "arc", ...).
        what: &'static str,
        /// Number of points given.
        len: usize,
        /// Minimum number of points.
        min: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("point {index} is not finite: ({x}, {y})")]
    NonFinite {
        /// Index of the point in its ring.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// All points of a ring coincide, so it has no length to resample or smooth along.
    #[error("{what} of {len} points has zero length")]
    ZeroLength {
        /// What was given ("ring", "arc", ...).
        what: &'static str,
        /// Number of points given.
        len: usize,
    },
    /// A label is larger than the number of pixels (labels must be `1..=k` for `k` parts).
    #[error("label {label} is larger than the number of pixels {pixels}; use labels 1..=k")]
    LabelOutOfRange {
        /// The largest label found.
        label: u32,
        /// Number of pixels of the label image.
        pixels: usize,
    },
    /// The mask has more rings than [`crate::GeometryOptions::max_rings`] allows.
    #[error("the mask has more than {limit} rings (components and holes), the limit")]
    TooManyRings {
        /// The limit.
        limit: usize,
    },
    /// An option is out of range.
    #[error("option `{name}` = {value} is out of range: {expected}")]
    InvalidOption {
        /// Name of the option (field path, e.g. `fusion.sigma_coarse`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the option accepts.
        expected: &'static str,
    },
}

pub(crate) fn check_points(
    pts: &[nalgebra::Point2<f64>],
    what: &'static str,
    min: usize,
) -> Result<(), GeomError> {
    if pts.len() < min {
        return Err(GeomError::TooFewPoints {
            what,
            len: pts.len(),
            min,
        });
    }
    for (index, p) in pts.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(GeomError::NonFinite {
                index,
                x: p.x,
                y: p.y,
            });
        }
    }
    Ok(())
}

pub(crate) fn check_nonneg(name: &'static str, value: f64) -> Result<(), GeomError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(GeomError::InvalidOption {
            name,
            value,
            expected: "a finite number >= 0",
        })
    }
}

pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<(), GeomError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GeomError::InvalidOption {
            name,
            value,
            expected: "a finite number > 0",
        })
    }
}
