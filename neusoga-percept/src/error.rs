//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong while segmenting an observation.
///
/// Every variant carries the offending values, so that the message alone says what to fix. The
/// ONNX Runtime errors of the `sam` backend are converted into strings here because `ort`'s own
/// error type is neither `Send` nor `Sync`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PerceptError {
    /// The observation mask has no pixel at all (zero rows or columns).
    #[error("the observation mask is empty ({rows}×{cols} pixels)")]
    EmptyMask {
        /// Rows of the mask.
        rows: usize,
        /// Columns of the mask.
        cols: usize,
    },
    /// The RGB image of the scene does not have the mask's size.
    #[error("the scene image is {image_width}×{image_height} pixels but the mask is {mask_width}×{mask_height} (width×height)")]
    ImageShape {
        /// Image width.
        image_width: u32,
        /// Image height.
        image_height: u32,
        /// Mask width (columns).
        mask_width: usize,
        /// Mask height (rows).
        mask_height: usize,
    },
    /// A segmenter that needs the Euclidean distance transform of the mask got none.
    #[error("the {backend} segmenter needs the scene's distance transform (Scene::distance, the EDT of the mask) but none was given")]
    MissingDistance {
        /// Name of the segmenter.
        backend: String,
    },
    /// The distance transform does not have the mask's shape.
    #[error("the distance transform is {found_rows}×{found_cols} but the mask is {rows}×{cols} (rows×cols)")]
    DistanceShape {
        /// Rows of the mask.
        rows: usize,
        /// Columns of the mask.
        cols: usize,
        /// Rows of the distance array.
        found_rows: usize,
        /// Columns of the distance array.
        found_cols: usize,
    },
    /// The distance transform holds a negative or non-finite value.
    #[error("the distance transform holds {value} at (row {row}, col {col}); values must be finite and ≥ 0")]
    InvalidDistance {
        /// Row of the value.
        row: usize,
        /// Column of the value.
        col: usize,
        /// The value.
        value: f32,
    },
    /// A prompt is not finite or lies outside the image.
    #[error("{kind} prompt {index} at (x {x}, y {y}) radius {radius} is not finite or lies outside the {width}×{height} image")]
    InvalidPrompt {
        /// "positive" or "negative".
        kind: &'static str,
        /// Index into the scene's prompt list.
        index: usize,
        /// x coordinate (pixels).
        x: f64,
        /// y coordinate (pixels).
        y: f64,
        /// Radius (pixels).
        radius: f64,
        /// Image width.
        width: usize,
        /// Image height.
        height: usize,
    },
    /// An option is outside its valid range.
    #[error("option {name} = {value} is invalid: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Its value, printed.
        value: String,
        /// The valid range.
        reason: &'static str,
    },
    /// The ONNX Runtime shared library could not be found or loaded, or is too old.
    #[error("ONNX Runtime could not be loaded from {path:?}: {message} (set ORT_DYLIB_PATH to libonnxruntime {needed} or newer; scripts/fetch-sam.sh installs one)")]
    Runtime {
        /// Path that was tried (empty when none was configured).
        path: PathBuf,
        /// The minimum ONNX Runtime version this build needs, e.g. `1.31.x`.
        needed: String,
        /// What went wrong.
        message: String,
    },
    /// A model file does not exist.
    #[error("the SAM {role} model {path:?} does not exist (set NEUSOGA_SAM_{env} or run scripts/fetch-sam.sh)")]
    ModelMissing {
        /// "encoder" or "decoder".
        role: &'static str,
        /// Environment-variable suffix (`ENCODER` / `DECODER`).
        env: &'static str,
        /// The path.
        path: PathBuf,
    },
    /// A model's inputs or outputs are not those of a SAM-compatible export.
    #[error("the SAM {role} model {path:?} does not match: expected {expected}; found {found}")]
    ModelMismatch {
        /// "encoder" or "decoder".
        role: &'static str,
        /// The model path.
        path: PathBuf,
        /// What was expected.
        expected: String,
        /// What the model declares.
        found: String,
    },
    /// A scene with more positive prompts than `SamOptions::max_prompts` (feature `sam`).
    #[error("{prompts} prompts (cores) for SAM, more than max_prompts = {limit}: each costs one or two decoder runs")]
    TooManyPrompts {
        /// The scene's positive prompts.
        prompts: usize,
        /// The limit.
        limit: usize,
    },
    /// A decoder run with more points than `SamOptions::max_points` (feature `sam`).
    #[error("a SAM decoder run with {points} points (positives, negatives and the box), more than max_points = {limit}: the decoder's memory grows with their square")]
    TooManyPoints {
        /// The points the run needs.
        points: usize,
        /// The limit.
        limit: usize,
    },
    /// An image too elongated for SAM: its shorter side scales to no pixel.
    #[error("a {width}×{height} image is too elongated for SAM: its shorter side scales to 0 of the encoder's {input_size} px (at most {}:1)", 2 * input_size)]
    ElongatedImage {
        /// Image width, px.
        width: usize,
        /// Image height, px.
        height: usize,
        /// The encoder's input size `S`.
        input_size: usize,
    },
    /// ONNX Runtime reported an error (message of `ort::Error`).
    #[error("ONNX Runtime failed while {context}: {message}")]
    Onnx {
        /// What was being done.
        context: String,
        /// ONNX Runtime's message.
        message: String,
    },
    /// A claim handed to the partition step does not have the mask's shape.
    #[error(
        "claim {index} is {found_rows}×{found_cols} but the mask is {rows}×{cols} (rows×cols)"
    )]
    ClaimShape {
        /// Index of the claim.
        index: usize,
        /// Rows of the mask.
        rows: usize,
        /// Columns of the mask.
        cols: usize,
        /// Rows of the claim's map.
        found_rows: usize,
        /// Columns of the claim's map.
        found_cols: usize,
    },
    /// A logit map (or its threshold) handed to the partition step holds a non-finite value.
    #[error("claim {index}: the {what} at (row {row}, col {col}) is {value}; logits and thresholds must be finite")]
    InvalidLogit {
        /// Index of the claim.
        index: usize,
        /// Row of the value (0 for the threshold).
        row: usize,
        /// Column of the value (0 for the threshold).
        col: usize,
        /// The value.
        value: f32,
        /// `"logit"` or `"threshold"`.
        what: &'static str,
    },
    /// The SAM embedding cache could not be read or written.
    #[error("the SAM embedding cache at {path:?} failed while {message}")]
    Cache {
        /// The file or folder.
        path: PathBuf,
        /// What was being done, and the system's message.
        message: String,
    },
    /// Both segmenters of a fallback chain failed.
    #[error("{primary} failed ({primary_error}) and the fallback {fallback} failed too: {fallback_error}")]
    FallbackFailed {
        /// Name of the first segmenter.
        primary: String,
        /// Its error.
        primary_error: Box<PerceptError>,
        /// Name of the fallback.
        fallback: String,
        /// The fallback's error.
        fallback_error: Box<PerceptError>,
    },
}
