//! Topology-guided perception (stage P of NeuSOGA): the cores and voids found by the topology
//! stage prompt a segmenter, which returns coherent parts of the observation.
//!
//! # The boundary
//!
//! A [`Scene`] holds the observation mask (`ndarray::ArrayView2<bool>`, indexed `[row, col]`,
//! `true` inside), an optional RGB image of the same size, positive [`Prompt`]s (the cores) and
//! negative ones (the void nodes), and optionally the Euclidean distance transform of the mask.
//! A [`Segmenter`] turns it into a [`Segmentation`]: a list of [`Part`]s, each a mask of the
//! scene's shape with the indices of the positive prompts it answers, a score and the name of the
//! backend. [`SegmenterExt::or_else`] chains a fallback that is used when the first segmenter
//! errors or finds no part.
//!
//! # The partition contract
//!
//! Stage G sums the parts' fields, exact only for a partition of the mask. [`Partitioner`]
//! turns any set of [`Claim`]s (masks or logit maps, overlapping, incomplete, outside the
//! mask) into a partition of 8-connected parts, and [`SegmenterExt::partitioned`] applies it to
//! every answer of a segmenter; the [`partition`] module documents the rules.
//!
//! # Conventions
//!
//! Pixel (row r, col c) is the unit square [c, c+1] × [r, r+1]; its centre is (c + 0.5, r + 0.5);
//! x points right, y down. Prompt centres and radii are in these pixel units. Foreground is
//! 8-connected. Distances are in pixels.
//!
//! # Backends
//!
//! * [`IdentitySegmenter`] — the mask unchanged as one part answering every prompt (the paper's
//!   near-identity case on clean masks).
//! * [`PartSegmenter`] — a training-free part decomposition: a seeded watershed on −EDT from the
//!   positive prompts with neck-based merging. Its parts are a partition of the mask.
//! * `SamSegmenter` (feature `sam`) — Segment Anything through ONNX Runtime (`ort`, loaded
//!   dynamically), any SAM-compatible encoder/decoder pair. See the `sam` module and the crate
//!   README for getting the runtime and weights (`scripts/fetch-sam.sh`).
//!
//! ```
//! use ndarray::Array2;
//! use neusoga_percept::{PartSegmenter, Prompt, Scene, Segmenter, SegmenterExt, IdentitySegmenter};
//!
//! // A 9×9 square; its EDT computed naively (distance to the nearest outside pixel centre).
//! let mask = Array2::from_shape_fn((11, 11), |(r, c)| (1..10).contains(&r) && (1..10).contains(&c));
//! let edt = Array2::from_shape_fn((11, 11), |(r, c)| {
//!     if !mask[[r, c]] { return 0.0f32; }
//!     let mut best = f32::MAX;
//!     for ((rr, cc), &m) in mask.indexed_iter() {
//!         if !m {
//!             let (dr, dc) = (rr as f32 - r as f32, cc as f32 - c as f32);
//!             best = best.min((dr * dr + dc * dc).sqrt());
//!         }
//!     }
//!     best
//! });
//! let cores = [Prompt::at_pixel(5, 5, 5.0)];
//! let scene = Scene::new(mask.view()).with_prompts(&cores, &[]).with_distance(edt.view());
//! let mut seg = PartSegmenter::default().or_else(IdentitySegmenter);
//! let out = seg.segment(&scene)?;
//! assert_eq!(out.parts.len(), 1);
//! assert!(out.partition);
//! assert_eq!(out.parts[0].mask, mask);
//! # Ok::<(), neusoga_percept::PerceptError>(())
//! ```

mod error;
pub mod partition;
mod parts;
mod scene;

#[cfg(feature = "sam")]
pub mod sam;

pub use error::PerceptError;
pub use partition::{Claim, ClaimMap, PartitionOptions, PartitionReport, Partitioned, Partitioner};
pub use parts::{PartOptions, PartSegmenter};
pub use scene::{
    is_partition, Fallback, IdentitySegmenter, Part, Prompt, Scene, Segmentation, Segmenter,
    SegmenterExt, Step,
};

#[cfg(feature = "sam")]
pub use sam::{PromptMode, SamOptions, SamSegmenter};
