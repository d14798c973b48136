//! NeuSOGA pipeline: observations (layer O), the O→T→P→G→S composition and the `neusoga` CLI.
//!
//! This crate is also the facade of the workspace: the stage crates are re-exported as
//! [`edt`], [`topo`], [`percept`], [`scalespace`] and [`areaspline`], so one dependency reaches
//! all of them.
//!
//! ```
//! use neusoga_pipeline::{observe::Observation, Pipeline, PipelineOptions};
//!
//! // a 48 × 48 ring: one component, one hole
//! let mask = ndarray::Array2::from_shape_fn((48, 48), |(r, c)| {
//!     let d2 = (r as f64 - 23.5).powi(2) + (c as f64 - 23.5).powi(2);
//!     (64.0..400.0).contains(&d2)
//! });
//! let obs = Observation::from_mask(mask, "ring");
//! let a = Pipeline::new(PipelineOptions::default()).run(&obs)?;
//! let m = a.metrics.as_ref().expect("metrics are on by default");
//! assert_eq!((m.betti_model.b0, m.betti_model.b1), (1, 1));
//! assert!(m.iou > 0.95);
//! // the symbol: closed-form, resolution-independent, editable through its control points
//! let json = a.model.to_json();
//! let back = neusoga_pipeline::areaspline::Model::from_json(&json)?;
//! assert_eq!(back.parts.len(), 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! * [`observe`]: inputs (mask images, point clouds, meshes, COCO annotations) to
//!   [`observe::Observation`]s;
//! * [`pipeline`]: [`Pipeline`], [`PipelineOptions`], [`Abstraction`] — every stage's output,
//!   metrics and timings;
//! * [`artifacts`], [`canvas`], [`render`], [`output`]: the files of DESIGN §5 (atomic writes,
//!   `.npy`, `stages.png`, `model.svg`, JSON);
//! * [`metrics`]: IoU, Hausdorff and mean boundary distance, compression;
//! * [`demo`]: built-in observations for `neusoga demo`;
//! * [`view`]: `neusoga view`, the browser editor of a model;
//! * [`cli`] and [`commands`]: the `neusoga` command-line tool.

pub mod applies;
pub mod artifacts;
pub mod canvas;
mod check;
pub mod cli;
pub mod commands;
pub mod demo;
pub mod metrics;
pub mod observe;
pub mod outdir;
pub mod output;
pub mod pipeline;
pub mod render;
mod schedule;
mod stages;
pub mod view;
pub mod warning;

pub use pipeline::{Abstraction, Overlap, Pipeline, PipelineError, PipelineOptions, Preset};
pub use warning::Warning;

/// Stage S: symbol — the Implicit Area Spline and its models ([`neusoga_areaspline`]).
pub use neusoga_areaspline as areaspline;
/// Stage E: the exact Euclidean distance transform ([`neusoga_edt`]).
pub use neusoga_edt as edt;
/// Stage P: perception — the segmenters and the partition step ([`neusoga_percept`]).
pub use neusoga_percept as percept;
/// After stage S: invariants, symmetries, motifs and graph of the model ([`neusoga_reason`]).
pub use neusoga_reason as reason;
/// Stage G: geometry — contours fused across scales, control polygons
/// ([`neusoga_scalespace`]).
pub use neusoga_scalespace as scalespace;
/// Stage T: topology — components, holes, Betti numbers, cores, voids ([`neusoga_topo`]).
pub use neusoga_topo as topo;
