//! The crate's error type.

/// Everything that can go wrong in a transform. Every variant carries the offending values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EdtError {
    /// A spacing component is not a finite number greater than zero.
    #[error(
        "invalid spacing (row {row}, col {col}): both components must be finite and greater than zero"
    )]
    InvalidSpacing {
        /// Spacing between rows as given.
        row: f64,
        /// Spacing between columns as given.
        col: f64,
    },
    /// The mask has no background (`false`) pixel and the outside is not background, so there is
    /// no nearest background pixel to report (only returned by [`crate::feature_transform`]; the
    /// distance transforms return `+∞` instead).
    #[error(
        "the {rows}x{cols} mask has no background (false) pixel, so no pixel has a nearest background pixel"
    )]
    NoBackground {
        /// Number of rows of the mask.
        rows: usize,
        /// Number of columns of the mask.
        cols: usize,
    },
    /// [`crate::feature_transform`] was asked to treat the outside as background: the nearest
    /// background may then lie outside the array, which `[u32; 2]` coordinates cannot express.
    #[error(
        "feature transform of the {rows}x{cols} mask with outside_is_background = true: the nearest background may lie outside the array; pad the mask with one false pixel on each side instead"
    )]
    FeatureOutside {
        /// Number of rows of the mask.
        rows: usize,
        /// Number of columns of the mask.
        cols: usize,
    },
    /// The mask has a dimension that `u32` feature coordinates cannot address.
    #[error("the {rows}x{cols} mask is too large for u32 feature coordinates")]
    TooLarge {
        /// Number of rows of the mask.
        rows: usize,
        /// Number of columns of the mask.
        cols: usize,
    },
    /// A run of [`crate::deepest`] is empty, lies outside the mask, or does not come after
    /// the run before it (runs are sorted by row, then start, and do not overlap).
    #[error(
        "run {start}..{end} of row {row} is empty, outside the {rows}x{cols} mask, or not after the run before it"
    )]
    InvalidRun {
        /// Row of the run.
        row: usize,
        /// First column of the run.
        start: usize,
        /// Column after the run's last.
        end: usize,
        /// Number of rows of the mask.
        rows: usize,
        /// Number of columns of the mask.
        cols: usize,
    },
}
