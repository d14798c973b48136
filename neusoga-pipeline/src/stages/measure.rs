//! The boundary curve `F = 0` of a model and its metrics against the observation: IoU,
//! distances, Betti numbers, compression, and the features it lost.

use std::fmt;

use ndarray::Array2;
use neusoga_areaspline::{Grid, LevelSetOptions, Model, Rings};
use neusoga_scalespace::DropReason;
use neusoga_topo::{betti_numbers, label, Betti, Connectivity, Topology};
use serde::Serialize;

use super::PartsGeometry;
use crate::metrics::{self, CurveDistance};
use crate::observe::Observation;
use crate::PipelineError;

/// Where [`boundary_curve`] stops its Newton steps: `|G − 1/2| ≤ 10⁻⁶`. Across a straight
/// part of the boundary `|∇G|` is the 1-D kernel's peak (`4/(3R)` for degree 3), so a vertex
/// is then within about `10⁻⁶·R` px of the exact curve, far below the metrics' `SAMPLE_STEP`
/// of 0.25 px; the library default (`10⁻¹²`) costs about one more field evaluation per vertex.
pub const CURVE_TOLERANCE: f64 = 1e-6;

/// About the most field samples [`boundary_curve`] takes on a grid finer than the pixels
/// (`k²·rows·cols`, the padding aside): 2^24 (128 MiB of f64), so the finer grid is used up to
/// 1024² px at `k = 4` and 2048² at `k = 2`; canvases of 4096² px and more are traced at pixel
/// spacing (8 bytes per pixel).
pub const CURVE_SAMPLES: usize = 1 << 24;

/// The boundary `G = 1/2` of a model as closed rings: the field is sampled every `1/k` px,
/// `k = ⌈1 / clamp(R/2, 0.25, 1)⌉` but at most `⌊√(CURVE_SAMPLES / (rows·cols))⌋` and at least
/// 1, on a canvas grown by `⌈R + 2⌉` px on each side (so curves close even for shapes touching
/// the image border), contoured by marching squares and
/// projected by Newton steps onto the exact curve ([`neusoga_areaspline::level_set_with`]) until
/// `|G − 1/2| ≤` [`CURVE_TOLERANCE`]. The grid contains every pixel centre, so every component
/// and hole of `{G ≥ 1/2}` sampled at the pixel centres (the model mask) gets its curve,
/// however small.
pub fn boundary_curve(model: &Model, rows: usize, cols: usize) -> Result<Rings, PipelineError> {
    // Kernels narrower than 2 px make features smaller than a pixel: trace them on a finer grid,
    // of at most CURVE_SAMPLES samples unless that is coarser than the pixels.
    let wanted = (1.0 / (model.kernel.radius() / 2.0).clamp(0.25, 1.0)).ceil();
    let affordable = (CURVE_SAMPLES as f64 / (rows as f64 * cols as f64))
        .sqrt()
        .floor();
    let k = wanted.min(affordable).max(1.0);
    let step = 1.0 / k;
    let pad = (model.kernel.radius() + 2.0).ceil();
    let n = |len: usize| ((len as f64 + 2.0 * pad) * k).ceil() as usize + 1;
    let grid = Grid::new(0.5 - pad, 0.5 - pad, step, step, n(cols), n(rows));
    let field = model.field()?;
    let raster = field.sample(&grid)?;
    let options = LevelSetOptions {
        tolerance: CURVE_TOLERANCE,
        ..LevelSetOptions::default()
    };
    let mut curves =
        neusoga_areaspline::level_set_with(&field, &raster, &grid, model.level, &options)?;
    curves.retain(|c| c.len() >= 3);
    Ok(curves)
}

/// Sample the composed field of a model on `grid`.
pub fn compose_raster(model: &Model, grid: &Grid) -> Result<Array2<f64>, PipelineError> {
    Ok(model.field()?.sample(grid)?)
}

/// A feature of the observation that the model does not have. `Display` gives the sentence
/// of `report.json`'s `lost`.
#[derive(Debug, Clone, PartialEq)]
pub enum LostFeature {
    /// Stage G dropped a ring.
    DroppedRing {
        /// Whether the ring bounds a hole (else a component).
        hole: bool,
        /// Its index among the part's traced contours.
        ring: usize,
        /// Why stage G dropped it.
        reason: DropReason,
    },
    /// A hole of the observation that no hole of `{G ≥ 1/2}` overlaps.
    FilledHole {
        /// The hole's index in the topology.
        hole: usize,
        /// The void's centre `[x, y]`, px.
        center: [f64; 2],
        /// The void's radius, px.
        radius: f64,
    },
    /// Components missing from `{G ≥ 1/2}`.
    Components {
        /// The observation's b0.
        observed: usize,
        /// The model's b0.
        model: usize,
    },
    /// A boundary pixel of one mask farther than the boundary check's reach from the other's.
    FarBoundary {
        /// The pixel `[row, col]`.
        pixel: [usize; 2],
        /// Whether it lies on the observation's boundary (else on the model's).
        on_observation: bool,
        /// The reach `2E + √2`, px.
        reach: f64,
        /// The kernel radius, px.
        radius: f64,
    },
}

impl fmt::Display for LostFeature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LostFeature::DroppedRing { hole, ring, reason } => {
                let kind = if *hole { "hole" } else { "component" };
                write!(f, "{kind} ring {ring} dropped by stage G: {reason}")
            }
            LostFeature::FilledHole {
                hole,
                center,
                radius,
            } => write!(
                f,
                "hole {hole} (void at ({:.1}, {:.1}), radius {radius:.2} px) is filled in the model",
                center[0], center[1]
            ),
            LostFeature::Components { observed, model } => write!(
                f,
                "{} component(s) lost (b0 {observed} -> {model})",
                observed - model
            ),
            LostFeature::FarBoundary {
                pixel: [r, c],
                on_observation,
                reach,
                radius,
            } => {
                let (what, other) = if *on_observation {
                    ("observation's", "model's {G ≥ 1/2}")
                } else {
                    ("model's {G ≥ 1/2}", "observation's")
                };
                write!(
                    f,
                    "boundary: pixel ({:.1}, {:.1}) on the {what} boundary is more than 2E + √2 = {reach:.2} px from the {other} boundary at every radius tried (a part thinner than the kernel, R = {radius:.3} px)",
                    *c as f64 + 0.5,
                    *r as f64 + 0.5,
                )
            }
        }
    }
}

impl Serialize for LostFeature {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// Metrics of the model against the observation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// IoU of the observation mask and `{G ≥ 1/2}` at pixel centres.
    pub iou: f64,
    /// Distances between the observation's pixel boundary and the curve F = 0 (`None` for an
    /// empty curve).
    pub distance: Option<CurveDistance>,
    /// Betti numbers of the observation.
    pub betti_observation: Betti,
    /// Betti numbers of `{G ≥ 1/2}`.
    pub betti_model: Betti,
    /// Parts in the model.
    pub parts: usize,
    /// Control rings in the model (all parts).
    pub rings: usize,
    /// Control points in the model (all parts).
    pub control_points: usize,
    /// Boundary pixels of the observation.
    pub boundary_pixels: usize,
    /// Input points (points of a cloud, mesh vertices, ...; 0 when not applicable).
    pub input_points: usize,
    /// (input points, or boundary pixels when there are none) per control point.
    pub compression: f64,
    /// Holes of the observation missing from the model, and components, with the reason.
    pub lost: Vec<LostFeature>,
}

/// What the metrics compare: the observation, its topology and stage G's output, and the
/// model's `{G ≥ 1/2}`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Measured<'a> {
    /// The observation.
    pub(crate) obs: &'a Observation,
    /// Its topology.
    pub(crate) topology: &'a Topology,
    /// Stage G's parts.
    pub(crate) geometry: &'a PartsGeometry,
    /// Each part's control rings.
    pub(crate) part_rings: &'a [Rings],
    /// `{G ≥ 1/2}` at the pixel centres.
    pub(crate) model_mask: &'a Array2<bool>,
    /// The kernel radius, px.
    pub(crate) radius: f64,
    /// The boundary check's reach, when it was on.
    pub(crate) reach: Option<f64>,
}

impl Measured<'_> {
    /// The metrics, with the model's boundary curve F = 0.
    pub(crate) fn metrics(&self, boundary: &Rings) -> Metrics {
        let mask = &self.obs.mask;
        let conn: Connectivity = self.topology.connectivity;
        let (betti_model, filled) = self.model_holes(conn);
        let dist = metrics::curve_distance(mask.view(), boundary);
        let control_points: usize = self.part_rings.iter().flatten().map(Vec::len).sum();
        let rings: usize = self.part_rings.iter().map(Vec::len).sum();
        let boundary_pixels = metrics::boundary_pixel_count(mask.view());
        let input = if self.obs.input_points > 0 {
            self.obs.input_points
        } else {
            boundary_pixels
        };
        Metrics {
            iou: metrics::iou(mask.view(), self.model_mask.view()),
            distance: dist.hausdorff.is_finite().then_some(dist),
            betti_observation: self.topology.betti,
            betti_model,
            parts: self.part_rings.len(),
            rings,
            control_points,
            boundary_pixels,
            input_points: self.obs.input_points,
            compression: metrics::compression(input, control_points),
            lost: self.lost(betti_model, &filled),
        }
    }

    /// The model's Betti numbers and the observation's holes (indices) that no hole of the
    /// model overlaps: those are filled, whatever became of their void's centre (a hole that
    /// shrank to a pixel beside it is kept).
    fn model_holes(&self, conn: Connectivity) -> (Betti, Vec<usize>) {
        if self.topology.betti.b1 == 0 {
            return (betti_numbers(self.model_mask.view(), conn), Vec::new());
        }
        let model = label(self.model_mask.view(), conn);
        let observed = label(self.obs.mask.view(), conn);
        let mut kept = vec![false; observed.holes.len()];
        ndarray::Zip::from(&observed.hole_labels)
            .and(&model.hole_labels)
            .for_each(|&o, &m| {
                if o != 0 && m != 0 {
                    kept[o as usize - 1] = true;
                }
            });
        let filled = (0..kept.len()).filter(|&h| !kept[h]).collect();
        (model.betti(), filled)
    }

    /// The rings stage G dropped, the holes `filled` ([`Measured::model_holes`]), the
    /// components lost, and a boundary pixel beyond the boundary check's reach.
    pub(crate) fn lost(&self, betti_model: Betti, filled: &[usize]) -> Vec<LostFeature> {
        let mut lost = Vec::new();
        if let PartsGeometry::Separate(gs) = self.geometry {
            for g in gs {
                for d in &g.dropped {
                    lost.push(LostFeature::DroppedRing {
                        hole: g.contours.get(d.contour).is_some_and(|c| c.is_hole),
                        ring: d.contour,
                        reason: d.reason,
                    });
                }
            }
        }
        for v in &self.topology.voids {
            if filled.binary_search(&v.hole).is_ok() {
                lost.push(LostFeature::FilledHole {
                    hole: v.hole,
                    center: v.center,
                    radius: v.radius,
                });
            }
        }
        let observed = self.topology.betti.b0;
        if betti_model.b0 < observed {
            lost.push(LostFeature::Components {
                observed,
                model: betti_model.b0,
            });
        }
        if let Some(reach) = self.reach {
            let far = metrics::far_boundary(self.obs.mask.view(), self.model_mask.view(), reach);
            if let Some(f) = far {
                lost.push(LostFeature::FarBoundary {
                    pixel: f.pixel,
                    on_observation: f.in_first,
                    reach,
                    radius: self.radius,
                });
            }
        }
        lost
    }
}
