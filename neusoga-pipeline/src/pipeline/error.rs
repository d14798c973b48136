//! [`PipelineError`], the error of [`crate::Pipeline::run`].

/// Errors of [`crate::Pipeline::run`].
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// An option is out of range.
    #[error("invalid option {field} = {value}: expected {expected}")]
    InvalidOption {
        /// The option.
        field: String,
        /// Its value.
        value: String,
        /// What was expected.
        expected: String,
    },
    /// The observation has no pixels or no object.
    #[error("empty observation {source_name}: {rows}x{cols} mask with {pixels} object pixels")]
    EmptyObservation {
        /// The observation's source.
        source_name: String,
        /// Mask rows.
        rows: usize,
        /// Mask columns.
        cols: usize,
        /// Object pixels.
        pixels: usize,
    },
    /// Stage E failed.
    #[error("distance transform failed: {0}")]
    Edt(#[from] neusoga_edt::EdtError),
    /// Stage T failed.
    #[error("topology stage failed: {0}")]
    Topology(#[from] neusoga_topo::TopoError),
    /// Stage P failed.
    #[error("segmentation stage failed: {0}")]
    Segmentation(#[from] neusoga_percept::PerceptError),
    /// Stage G failed.
    #[error("geometry stage failed: {0}")]
    Geometry(#[from] neusoga_scalespace::GeomError),
    /// Stage S failed.
    #[error("symbol stage failed: {0}")]
    Symbol(#[from] neusoga_areaspline::SplineError),
}
