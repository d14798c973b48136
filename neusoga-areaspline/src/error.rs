//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong in this crate. Every variant carries the offending values.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SplineError {
    /// The B-spline degree is outside `0..=MAX_DEGREE`.
    #[error("kernel degree {degree} is out of range 0..={max}")]
    Degree {
        /// The degree asked for.
        degree: usize,
        /// The largest supported degree ([`crate::MAX_DEGREE`]).
        max: usize,
    },
    /// A kernel size parameter (knot spacing `h`, radius `R`, `σ` or Li–Tian `δ`) is not a
    /// positive finite number.
    #[error("kernel {name} = {value} must be positive and finite")]
    KernelSize {
        /// Which parameter (`"h"`, `"radius"`, `"sigma"`, `"delta"`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// Li–Tian's box count `n` must be at least 1 (degree `n − 1 ≤ MAX_DEGREE`).
    #[error("Li–Tian box count n = {n} must be in 1..={max}")]
    BoxCount {
        /// The `n` asked for.
        n: usize,
        /// The largest supported `n`.
        max: usize,
    },
    /// A ring has fewer than three distinct vertices (after dropping consecutive repeats).
    #[error("ring {ring} has {distinct} distinct vertices; at least 3 are needed")]
    TooFewVertices {
        /// Index of the ring.
        ring: usize,
        /// Number of distinct consecutive vertices found.
        distinct: usize,
    },
    /// A vertex has a NaN or infinite coordinate.
    #[error("ring {ring}, vertex {vertex} has a non-finite coordinate ({x}, {y})")]
    NonFinite {
        /// Index of the ring.
        ring: usize,
        /// Index of the vertex in the ring.
        vertex: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// A ring's signed (shoelace) area is zero, relative to its size.
    #[error(
        "ring {ring} has zero area (shoelace area {area:e}, bounding-box diagonal {diagonal:e})"
    )]
    ZeroArea {
        /// Index of the ring.
        ring: usize,
        /// Its shoelace area.
        area: f64,
        /// Its bounding-box diagonal (the scale the area is compared with).
        diagonal: f64,
    },
    /// A sampling grid is empty or has a non-positive / non-finite spacing or origin.
    #[error("invalid grid: {reason} (x0 = {x0}, y0 = {y0}, dx = {dx}, dy = {dy}, cols = {cols}, rows = {rows})")]
    Grid {
        /// What is wrong.
        reason: &'static str,
        /// Grid origin x.
        x0: f64,
        /// Grid origin y.
        y0: f64,
        /// Column spacing.
        dx: f64,
        /// Row spacing.
        dy: f64,
        /// Number of columns.
        cols: usize,
        /// Number of rows.
        rows: usize,
    },
    /// Splines with different kernels cannot be summed.
    #[error("kernel mismatch: part {index} has degree {degree}, h = {h}, expected degree {expected_degree}, h = {expected_h}")]
    KernelMismatch {
        /// Index of the offending part.
        index: usize,
        /// Its degree.
        degree: usize,
        /// Its knot spacing.
        h: f64,
        /// The first part's degree.
        expected_degree: usize,
        /// The first part's knot spacing.
        expected_h: f64,
    },
    /// An operation that needs at least one spline got none.
    #[error("no splines given to {operation}")]
    NoParts {
        /// The operation (`"AreaSpline::sum"`, …).
        operation: &'static str,
    },
    /// A smooth (Li 2007) Boolean parameter is invalid.
    #[error("smooth Boolean parameter {name} = {value} is invalid: {reason}")]
    Smooth {
        /// `"delta"` or `"order"`.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// A model file is not valid JSON.
    #[error("model JSON syntax error: {message}")]
    Json {
        /// The parser's message (with line and column).
        message: String,
    },
    /// A model file declares another format version.
    #[error("unsupported model format {found:?}; this crate reads {expected:?}")]
    Format {
        /// The `format` value found.
        found: String,
        /// The format this crate reads ([`crate::MODEL_FORMAT`]).
        expected: &'static str,
    },
    /// A model field is missing or has the wrong type or value.
    #[error("model field `{field}`: {reason}")]
    ModelField {
        /// Path of the field, e.g. `kernel.degree` or `parts[2].rings[0][5]`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A model part's rings are invalid.
    #[error("model part {part} (id {id}): {source}")]
    Part {
        /// Index of the part in `parts`.
        part: usize,
        /// Its `id`.
        id: u64,
        /// The ring error.
        #[source]
        source: Box<SplineError>,
    },
    /// Writing a file failed.
    #[error("I/O error on {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The model cannot be exported as code in this form.
    #[error("cannot export the model: {reason}")]
    Export {
        /// Why, in words.
        reason: String,
    },
}
