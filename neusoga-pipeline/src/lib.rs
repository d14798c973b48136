//! NeuSOGA pipeline: observations (layer O), the O→T→P→G→S composition and the `neusoga` CLI.
//!
//! * [`observe`]: inputs (mask images, point clouds, meshes, COCO annotations) to
//!   [`observe::Observation`]s;
//! * [`pipeline`]: [`Pipeline`], [`PipelineOptions`], [`Abstraction`] — every stage's output,
//!   metrics and timings;
//! * [`artifacts`], [`canvas`], [`render`]: the files of DESIGN §5 (atomic writes, `.npy`,
//!   `stages.png`, `model.svg`, JSON);
//! * [`metrics`]: IoU, Hausdorff and mean boundary distance, compression;
//! * [`demo`]: built-in observations for `neusoga demo`;
//! * [`cli`] and [`commands`]: the `neusoga` command-line tool.

pub mod artifacts;
pub mod canvas;
mod check;
pub mod cli;
pub mod commands;
pub mod demo;
pub mod metrics;
pub mod observe;
pub mod output;
pub mod pipeline;
pub mod render;
mod schedule;
mod stages;

pub use pipeline::{Abstraction, Overlap, Pipeline, PipelineError, PipelineOptions, Preset};
