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
    /// The model has no pixel although the observation has some (every ring was dropped, or
    /// the kernel smoothed every part away): a degenerate result, not a model.
    #[error(
        "the model is empty although the observation has {pixels} object pixel(s): {}",
        lost_sentence(lost)
    )]
    EmptyModel {
        /// The observation's object pixels.
        pixels: usize,
        /// What the model lost, with the reason.
        lost: Vec<crate::stages::LostFeature>,
    },
    /// The observation has more rings than [`crate::PipelineOptions::max_rings`] allows.
    #[error(
        "the observation has {rings} rings (components and holes), more than max_rings = {limit}: a noise-like mask, whose cost grows with its rings (raise the limit to run it anyway)"
    )]
    TooManyRings {
        /// Its rings, `b0 + b1`.
        rings: usize,
        /// The limit.
        limit: usize,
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
    /// The analysis of the model failed.
    #[error("analysis: {0}")]
    Analysis(#[from] neusoga_reason::ReasonError),
}

/// The first lost feature as the reason, with how many more there are.
fn lost_sentence(lost: &[crate::stages::LostFeature]) -> String {
    match lost {
        [] => "every part was smoothed away (try a smaller --radius or the default preset)".into(),
        [one] => one.to_string(),
        [first, rest @ ..] => format!("{first} (and {} more)", rest.len()),
    }
}
