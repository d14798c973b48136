//! [`Abstraction`], everything a run produces, and its [`Timings`].

use ndarray::Array2;
use neusoga_areaspline::{AreaSpline, Composition, Model, Rings};
use neusoga_percept::{PartitionReport, Segmentation, Step};
use neusoga_topo::Topology;
use serde::Serialize;

use super::Parameters;
use crate::stages::{KernelChoice, Metrics, PartsGeometry};

/// Time spent in each stage, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Timings {
    /// EDT of the mask.
    pub edt: f64,
    /// Topology (components, holes, cores, voids).
    pub topology: f64,
    /// Segmentation.
    pub segmentation: f64,
    /// Geometry (tracing, fusion, simplification).
    pub geometry: f64,
    /// Symbol: area splines and `{G ≥ 1/2}`, including Betti-check iterations.
    pub symbol: f64,
    /// The field raster G at pixel centres (0 when [`crate::PipelineOptions::field`] is off).
    pub field: f64,
    /// Boundary curve F = 0.
    pub level_set: f64,
    /// Metrics.
    pub metrics: f64,
    /// The analysis (invariants, symmetries, motifs, graph).
    pub analysis: f64,
    /// Wall time of the whole run. Stages may overlap: with a segmenter that keeps the mask
    /// ([`neusoga_percept::Segmenter::keeps_mask`], e.g. the identity) the geometry of the mask runs concurrently
    /// with the EDT and the topology, and the first synthesis (counted in `symbol`) with the
    /// segmentation, so the stage times can add up to more.
    pub total: f64,
}

/// Everything [`crate::Pipeline::run`] produced.
#[derive(Debug, Clone)]
pub struct Abstraction {
    /// The observation mask.
    pub mask: Array2<bool>,
    /// The observation's RGB image, when it has one (panel 1 of `stages.png`, SAM's input).
    pub image: Option<image::RgbImage>,
    /// EDT of the mask (px): the distance of each object pixel to the nearest background pixel
    /// of the image; for a mask without background (the object fills the canvas), to the
    /// outside of the image (then the border is the object's boundary, as in stage G).
    pub edt: Array2<f32>,
    /// Stage T.
    pub topology: Topology,
    /// Stage P.
    pub segmentation: Segmentation,
    /// What the partition step changed in the segmenter's parts (`None` when it did not run:
    /// the identity, or a union composition).
    pub partition: Option<PartitionReport>,
    /// The segmenter's sub-steps and their times ([`neusoga_percept::Segmenter::steps`]), and the partition
    /// step's (`partition_check`).
    pub segmentation_steps: Vec<Step>,
    /// Stage G.
    pub geometry: PartsGeometry,
    /// Control rings per part (pixel coordinates, oriented).
    pub part_rings: Vec<Rings>,
    /// Area spline per part.
    pub splines: Vec<AreaSpline>,
    /// The symbolic model in pixel coordinates (what `model.json` holds).
    pub model: Model,
    /// How the parts compose.
    pub composition: Composition,
    /// Field G sampled at pixel centres, `[row, col]` (0 × 0 when [`crate::PipelineOptions::field`]
    /// is off).
    pub field: Array2<f64>,
    /// `{G ≥ 1/2}` at pixel centres, `[row, col]`: the model's mask (what the Betti check and
    /// the IoU use).
    pub model_mask: Array2<bool>,
    /// The boundary F = 0 (closed rings, pixel coordinates); empty without metrics.
    pub boundary: Rings,
    /// The kernel.
    pub kernel: KernelChoice,
    /// Stage-G parameters.
    pub parameters: Parameters,
    /// Metrics (`None` when disabled).
    pub metrics: Option<Metrics>,
    /// The model's invariants, symmetries, motifs and graph (`None` when
    /// [`crate::PipelineOptions::analysis`] is off).
    pub analysis: Option<neusoga_reason::Analysis>,
    /// Per-stage timings.
    pub timings: Timings,
    /// The segmenter's name.
    pub segmenter: String,
}
