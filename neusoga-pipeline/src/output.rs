//! The files of a run (DESIGN §5): `model.json`, `model.svg`, `stages.png`, `edt.npy`,
//! `field.npy`, `topology.json`, `report.json` (and `model_world.json` on request).
//!
//! [`RunFiles::build`] renders every file into memory first; [`RunFiles::write`] then writes each
//! one atomically. A run that fails before writing leaves nothing; an interrupted write leaves
//! only complete files.

use std::path::Path;

use nalgebra::Point2;
use neusoga_areaspline::{Composition, Kernel, Model, ModelPart};
use serde::{Deserialize, Serialize};

use crate::artifacts::{self, ArtifactError};
use crate::observe::{Frame, Observation};
use crate::pipeline::{self, Abstraction, KernelChoice, Parameters, PartsGeometry, Timings};
use crate::render;
use crate::Warning;

/// The model of an abstraction re-expressed in world units through `frame`: every ring point
/// mapped by the frame (rings reversed when the frame flips orientation, so outer rings keep a
/// positive area, DESIGN §3), the kernel's h scaled by `√|det|` (exact for similarity frames,
/// which is what the observation layer produces). The result has no image size and no frame:
/// its coordinates are already the world's.
pub fn world_model(model: &Model, frame: &Frame) -> Result<Model, neusoga_areaspline::SplineError> {
    let scale = frame.determinant().abs().sqrt();
    let flip = frame.flips_orientation();
    let kernel = Kernel::new(model.kernel.degree(), model.kernel.h() * scale)?;
    let parts = model
        .parts
        .iter()
        .map(|p| ModelPart {
            id: p.id,
            rings: p
                .rings
                .iter()
                .map(|r| {
                    let mut pts: Vec<Point2<f64>> = r.iter().map(|q| frame.apply(*q)).collect();
                    if flip {
                        pts.reverse();
                    }
                    pts
                })
                .collect(),
        })
        .collect();
    let mut m = Model::new(kernel, parts);
    m.composition = model.composition;
    m.union_delta = model.union_delta;
    m.level = model.level;
    Ok(m)
}

/// `{b0, b1}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct BettiPair {
    /// Components.
    pub b0: usize,
    /// Holes.
    pub b1: usize,
}

/// `report.json` (DESIGN §5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The input (observation source).
    pub input: String,
    /// The view.
    pub view: String,
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
    /// Segmenter name.
    pub segmenter: String,
    /// `error_bounded` or `paper`.
    pub mode: pipeline::Preset,
    /// Parameters of stage G.
    pub parameters: Parameters,
    /// Composition of the parts.
    pub composition: Composition,
    /// Betti numbers of the observation.
    pub betti_observation: BettiPair,
    /// Betti numbers of `{G ≥ 1/2}`.
    pub betti_model: BettiPair,
    /// Betti numbers agree.
    pub betti_preserved: bool,
    /// IoU of the mask and `{G ≥ 1/2}`.
    pub iou: f64,
    /// Symmetric Hausdorff distance, px (observation boundary vs F = 0); `null` for an empty
    /// curve.
    pub hausdorff: Option<f64>,
    /// Symmetric mean distance, px.
    pub mean_distance: Option<f64>,
    /// Directed maxima: observation → curve and curve → observation, px.
    pub hausdorff_directed: Option<[f64; 2]>,
    /// Parts.
    pub parts: usize,
    /// Stage P: the parts the model is made of and how they were resolved.
    pub segmentation: SegmentationEntry,
    /// Rings.
    pub rings: usize,
    /// Control points.
    pub control_points: usize,
    /// Input points of the source (0 for masks).
    pub input_points: usize,
    /// Boundary pixels of the observation.
    pub boundary_pixels: usize,
    /// Input points (or boundary pixels) per control point.
    pub compression: f64,
    /// The kernel and why.
    pub kernel: KernelChoice,
    /// Features of the observation lost in the model, with reasons.
    pub lost: Vec<pipeline::LostFeature>,
    /// What the run did that its user may not expect ([`Observation::warnings`], then
    /// [`Warning::TopologyChanged`] when the Betti numbers differ).
    pub warnings: Vec<Warning>,
    /// Milliseconds per stage.
    pub timings_ms: Timings,
}

impl Report {
    /// The report of an abstraction (`None` when metrics were disabled).
    pub fn new(obs: &Observation, a: &Abstraction) -> Option<Report> {
        let m = a.metrics.as_ref()?;
        let (rows, cols) = a.mask.dim();
        let bp = |b: neusoga_topo::Betti| BettiPair { b0: b.b0, b1: b.b1 };
        Some(Report {
            input: obs.source.clone(),
            view: obs.view.clone(),
            width: cols,
            height: rows,
            segmenter: a.segmenter.clone(),
            mode: a.parameters.preset,
            parameters: a.parameters.clone(),
            composition: a.model.composition,
            betti_observation: bp(m.betti_observation),
            betti_model: bp(m.betti_model),
            betti_preserved: m.betti_observation == m.betti_model,
            iou: m.iou,
            hausdorff: m.distance.map(|d| d.hausdorff),
            mean_distance: m.distance.map(|d| d.mean),
            hausdorff_directed: m
                .distance
                .map(|d| [d.observation_to_curve, d.curve_to_observation]),
            parts: m.parts,
            segmentation: SegmentationEntry::new(a),
            rings: m.rings,
            control_points: m.control_points,
            input_points: m.input_points,
            boundary_pixels: m.boundary_pixels,
            compression: m.compression,
            kernel: a.kernel.clone(),
            lost: m.lost.clone(),
            warnings: warnings(obs, m),
            timings_ms: a.timings,
        })
    }
}

/// The observation's warnings, and the change of Betti numbers.
fn warnings(obs: &Observation, m: &pipeline::Metrics) -> Vec<Warning> {
    let mut warnings = obs.warnings.clone();
    let (o, g) = (m.betti_observation, m.betti_model);
    if o != g {
        warnings.push(Warning::TopologyChanged {
            observed: [o.b0, o.b1],
            model: [g.b0, g.b1],
        });
    }
    warnings
}

/// One part of the segmentation in `report.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartEntry {
    /// Index of the part in `model.json`'s `parts`.
    pub id: usize,
    /// Pixels.
    pub area: usize,
    /// Indices of the cores (`topology.json`'s `cores`) whose prompts it answers.
    pub prompts: Vec<usize>,
    /// The backend's score.
    pub score: f32,
}

/// Stage P in `report.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentationEntry {
    /// Backend that produced the parts.
    pub backend: String,
    /// Whether the parts partition the observation (then the model is their exact sum).
    pub partition: bool,
    /// The parts.
    pub parts: Vec<PartEntry>,
    /// Length of the control polygons' seams between two parts, px (0 with one part).
    pub seam_length: f64,
    /// What the partition step changed in the segmenter's parts (`null` when it did not run).
    pub resolution: Option<neusoga_percept::PartitionReport>,
    /// The segmenter's sub-steps (SAM: `encoder` or `cache_read`, `cache_write`, `decoder`
    /// with its calls, `partition`) and the pipeline's `partition_check`, ms.
    pub steps: Vec<neusoga_percept::Step>,
}

impl SegmentationEntry {
    /// The entry of an abstraction.
    pub fn new(a: &Abstraction) -> Self {
        let seg = &a.segmentation;
        let seam_length = match &a.geometry {
            PartsGeometry::Partition(pg) => pg
                .network
                .arcs
                .iter()
                .zip(&pg.arcs)
                .filter(|(arc, _)| arc.left != 0 && arc.right != 0)
                .map(|(arc, ctrl)| neusoga_scalespace::ring_length(ctrl, arc.closed))
                .sum(),
            PartsGeometry::Separate(_) => 0.0,
        };
        SegmentationEntry {
            backend: seg.backend.clone(),
            partition: seg.partition,
            parts: seg
                .parts
                .iter()
                .enumerate()
                .map(|(id, p)| PartEntry {
                    id,
                    area: p.area(),
                    prompts: p.prompts.clone(),
                    score: p.score,
                })
                .collect(),
            seam_length,
            resolution: a.partition,
            steps: a.segmentation_steps.clone(),
        }
    }
}

/// What to write: public fields, a [`Default`] (also [`OutputOptions::DEFAULT`]: every file of
/// DESIGN §5, no world model) and `with_*` builder methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputOptions {
    /// Also write `model_world.json`, the model in world units. Default: `false`.
    pub world: bool,
    /// Write only `report.json` (no model, figures or rasters). Default: `false`.
    pub reports_only: bool,
}

impl OutputOptions {
    /// The defaults, as a constant: those of the command line without `--world` and
    /// `--reports-only`.
    pub const DEFAULT: Self = Self {
        world: false,
        reports_only: false,
    };

    /// Sets [`OutputOptions::world`].
    pub fn with_world(mut self, value: bool) -> Self {
        self.world = value;
        self
    }

    /// Sets [`OutputOptions::reports_only`].
    pub fn with_reports_only(mut self, value: bool) -> Self {
        self.reports_only = value;
        self
    }
}

impl Default for OutputOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The rendered files of one observation.
#[derive(Debug, Clone)]
pub struct RunFiles {
    /// `(file name, bytes)`.
    pub files: Vec<(String, Vec<u8>)>,
    /// The report.
    pub report: Option<Report>,
}

impl RunFiles {
    /// Render every file of DESIGN §5 into memory.
    pub fn build(
        obs: &Observation,
        a: &Abstraction,
        opts: OutputOptions,
    ) -> Result<RunFiles, ArtifactError> {
        let mut files = Vec::new();
        if !opts.reports_only {
            let mut json = a.model.to_json();
            if !json.ends_with('\n') {
                json.push('\n');
            }
            files.push(("model.json".to_string(), json.into_bytes()));
        }
        if opts.world && !opts.reports_only {
            let w = world_model(&a.model, &obs.frame)
                .map_err(|e| ArtifactError::Npy(format!("world model: {e}")))?;
            let mut json = w.to_json();
            json.push('\n');
            files.push(("model_world.json".to_string(), json.into_bytes()));
        }
        let report = Report::new(obs, a);
        if let Some(r) = &report {
            files.push((
                "report.json".to_string(),
                artifacts::to_json_bytes(r, "report.json")?,
            ));
        }
        if !opts.reports_only {
            let control: Vec<Vec<Point2<f64>>> = a.part_rings.iter().flatten().cloned().collect();
            let (rows, cols) = a.mask.dim();
            let svg = neusoga_areaspline::to_svg(&control, &a.boundary, cols as f64, rows as f64);
            files.push(("model.svg".to_string(), svg.into_bytes()));
            let png = render::stages(a)
                .to_png()
                .map_err(|message| ArtifactError::Image {
                    path: "stages.png".into(),
                    message,
                })?;
            files.push(("stages.png".to_string(), png));
            files.push(("edt.npy".to_string(), artifacts::npy_bytes(&a.edt)));
            files.push(("field.npy".to_string(), artifacts::npy_bytes(&a.field)));
            files.push((
                "topology.json".to_string(),
                artifacts::to_json_bytes(&a.topology, "topology.json")?,
            ));
            if let Some(analysis) = &a.analysis {
                let mut json = analysis.to_json();
                json.push('\n');
                files.push(("analysis.json".to_string(), json.into_bytes()));
                let svg = neusoga_reason::svg::to_svg(analysis, &a.model);
                files.push(("analysis.svg".to_string(), svg.into_bytes()));
            }
        }
        Ok(RunFiles { files, report })
    }

    /// Write every file into `dir` (created if needed), each atomically.
    pub fn write(&self, dir: &Path) -> Result<(), ArtifactError> {
        artifacts::create_dir_all(dir)?;
        for (name, bytes) in &self.files {
            artifacts::write_atomic(&dir.join(name), bytes)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_defaults_and_builders() {
        assert_eq!(OutputOptions::DEFAULT, OutputOptions::default());
        let o = OutputOptions::DEFAULT
            .with_world(true)
            .with_reports_only(true);
        assert!(o.world && o.reports_only);
        assert!(!OutputOptions::DEFAULT.with_world(true).reports_only);
    }
}
