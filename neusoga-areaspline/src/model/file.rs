//! The shape of `model.json` as serde-derived structs; [`Model`](super::Model) converts to and
//! from it and adds the checks a shape cannot say (format tag, kernel radius, ring validity).
//!
//! The fields are declared in alphabetical order, the order `model.json` has always been
//! written in.

use serde::{Deserialize, Serialize};

use super::Composition;

/// Only the format tag, read first so that another version is reported as such.
#[derive(Deserialize)]
pub(super) struct FormatTag {
    pub(super) format: String,
}

/// The whole file.
#[derive(Serialize, Deserialize)]
pub(super) struct ModelFile {
    pub(super) composition: Composition,
    pub(super) format: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) frame: Option<FrameFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) image: Option<ImageFile>,
    pub(super) kernel: KernelFile,
    pub(super) level: f64,
    pub(super) parts: Vec<PartFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) union_delta: Option<f64>,
}

/// `kernel`: the degree, the box width and the support radius `(degree + 1)·h/2`.
#[derive(Serialize, Deserialize)]
pub(super) struct KernelFile {
    pub(super) degree: usize,
    pub(super) h: f64,
    pub(super) radius: f64,
}

/// `image`: the observation's size in pixels.
#[derive(Serialize, Deserialize)]
pub(super) struct ImageFile {
    pub(super) height: usize,
    pub(super) width: usize,
}

/// `frame`: the row-major 2×3 pixel → world affine map.
#[derive(Serialize, Deserialize)]
pub(super) struct FrameFile {
    pub(super) pixel_to_world: [f64; 6],
}

/// One entry of `parts`.
#[derive(Serialize, Deserialize)]
pub(super) struct PartFile {
    pub(super) id: u64,
    pub(super) rings: Vec<Vec<[f64; 2]>>,
}
