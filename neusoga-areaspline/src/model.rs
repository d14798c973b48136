//! The symbolic model file `model.json` (DESIGN §5) and the field it describes.

use crate::compose::{BinOp, Smoothing};
use crate::levelset::level_set;
use crate::{AreaSpline, Field, Frame, Grid, Kernel, Rings, SplineError};
use nalgebra::{Matrix2, Point2, Vector2};
use ndarray::Array2;
use serde_json::Value;

mod file;
use file::{FormatTag, FrameFile, ImageFile, KernelFile, ModelFile, PartFile};

/// The format tag this crate writes and reads.
pub const MODEL_FORMAT: &str = "neusoga/1";

/// How the parts' fields combine into the model's field (JSON: `"sum"`, `"smooth_union"`,
/// `"r_union"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Composition {
    /// Exact sum `Σ G_i` of a partition (disjoint parts), via [`AreaSpline::sum`].
    #[default]
    Sum,
    /// Li's smooth union `max_δ` folded over the parts (overlapping parts), blend width
    /// [`Model::union_delta`].
    SmoothUnion,
    /// R-function union folded over the parts.
    RUnion,
}

impl Composition {
    /// The JSON name: `"sum"`, `"smooth_union"` or `"r_union"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Composition::Sum => "sum",
            Composition::SmoothUnion => "smooth_union",
            Composition::RUnion => "r_union",
        }
    }

    /// Parses a JSON name.
    pub fn parse(s: &str) -> Option<Composition> {
        match s {
            "sum" => Some(Composition::Sum),
            "smooth_union" => Some(Composition::SmoothUnion),
            "r_union" => Some(Composition::RUnion),
            _ => None,
        }
    }
}

/// Size of the observation image, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ImageSize {
    /// Width (columns).
    pub width: usize,
    /// Height (rows).
    pub height: usize,
}

/// One part of a model: an id and its oriented rings (pixel coordinates).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelPart {
    /// The part's id.
    pub id: u64,
    /// Its rings (outer positive, holes negative shoelace area).
    pub rings: Rings,
}

/// The symbolic model: kernel, level, composition, optional image size and frame, parts.
///
/// JSON (DESIGN §5; `image`, `frame` and `union_delta` optional, unknown fields ignored):
/// ```json
/// { "format": "neusoga/1",
///   "kernel": { "degree": 3, "h": 2.0, "radius": 4.0 },
///   "level": 0.5,
///   "composition": "sum",
///   "union_delta": 0.1,
///   "image": { "width": 512, "height": 512 },
///   "frame": { "pixel_to_world": [1, 0, 0, 0, 1, 0] },
///   "parts": [ { "id": 0, "rings": [ [[0, 0], [10, 0], [10, 10]] ] } ] }
/// ```
/// `kernel.radius` must equal `(degree + 1)·h/2` (relative tolerance 1e-9). Numbers are
/// written in shortest round-trip form, so `to_json` → `from_json` is exact.
///
/// ```
/// use nalgebra::Point2;
/// use neusoga_areaspline::{Kernel, Model, ModelPart, Grid};
/// let ring = vec![Point2::new(2.0, 2.0), Point2::new(14.0, 3.0), Point2::new(8.0, 13.0)];
/// let m = Model::new(Kernel::new(3, 1.0)?, vec![ModelPart { id: 0, rings: vec![ring] }]);
/// let back = Model::from_json(&m.to_json())?;
/// assert_eq!(back, m);
/// let field = back.sample(&Grid::pixel_centers(16, 16))?;
/// assert!(field[[6, 8]] > 0.5);
/// # Ok::<(), neusoga_areaspline::SplineError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The kernel.
    pub kernel: Kernel,
    /// The boundary level of `G` (0.5 for the area spline's `F = G − 1/2`).
    pub level: f64,
    /// How the parts combine.
    pub composition: Composition,
    /// Blend width `δ` of the smooth union (`None`: [`Smoothing::DEFAULT_DELTA`]); the order is
    /// [`Smoothing::DEFAULT_ORDER`].
    pub union_delta: Option<f64>,
    /// The observation's size, if any.
    pub image: Option<ImageSize>,
    /// The pixel → world frame, if any.
    pub frame: Option<Frame>,
    /// The parts.
    pub parts: Vec<ModelPart>,
}

fn field_err(field: impl Into<String>, reason: impl Into<String>) -> SplineError {
    SplineError::ModelField {
        field: field.into(),
        reason: reason.into(),
    }
}

/// `T` read from `v` by its serde derive; a shape error names the field's path (a missing
/// field's own name included: `kernel.degree`, not `kernel`).
fn shaped<T: serde::de::DeserializeOwned>(v: &Value) -> Result<T, SplineError> {
    serde_path_to_error::deserialize(v).map_err(|e| {
        let path = e.path().to_string();
        let reason = e.inner().to_string();
        let field = match reason
            .strip_prefix("missing field `")
            .and_then(|r| r.strip_suffix('`'))
        {
            Some(name) if path == "." => name.to_string(),
            Some(name) => format!("{path}.{name}"),
            None if path == "." => "(root)".to_string(),
            None => path,
        };
        field_err(field, reason)
    })
}

/// The kernel of `kernel`, its `radius` checked against `(degree + 1)·h/2` (relative
/// tolerance 1e-9).
fn checked_kernel(k: &KernelFile) -> Result<Kernel, SplineError> {
    let kernel = Kernel::new(k.degree, k.h).map_err(|e| match e {
        SplineError::Degree { .. } => field_err("kernel.degree", e.to_string()),
        _ => field_err("kernel.h", e.to_string()),
    })?;
    let radius = k.radius;
    if (kernel.radius() - radius).abs() > 1e-9 * kernel.radius() {
        return Err(field_err(
            "kernel.radius",
            format!(
                "{radius} does not match (degree + 1)·h/2 = {}",
                kernel.radius()
            ),
        ));
    }
    Ok(kernel)
}

impl Model {
    /// A model with `level = 0.5`, `composition = Sum` and no image, frame or union width.
    pub fn new(kernel: Kernel, parts: Vec<ModelPart>) -> Model {
        Model {
            kernel,
            level: crate::LEVEL,
            composition: Composition::Sum,
            union_delta: None,
            image: None,
            frame: None,
            parts,
        }
    }

    /// The model as a JSON value (DESIGN §5).
    pub fn to_value(&self) -> Value {
        serde_json::to_value(self.to_file()).unwrap_or(Value::Null)
    }

    /// The model as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_file()).unwrap_or_default()
    }

    /// Parses `model.json`. Errors name the offending field (`kernel.degree`,
    /// `parts[1].rings[0][3]`, …); another `format` is [`SplineError::Format`]; rings are
    /// validated as by [`AreaSpline::new`] ([`SplineError::Part`]).
    pub fn from_json(text: &str) -> Result<Model, SplineError> {
        let v: Value = serde_json::from_str(text).map_err(|e| SplineError::Json {
            message: e.to_string(),
        })?;
        Model::from_value(&v)
    }

    /// Parses a JSON value (see [`Model::from_json`]).
    pub fn from_value(v: &Value) -> Result<Model, SplineError> {
        let tag: FormatTag = shaped(v)?;
        if tag.format != MODEL_FORMAT {
            return Err(SplineError::Format {
                found: tag.format,
                expected: MODEL_FORMAT,
            });
        }
        let model = Model::from_file(shaped(v)?)?;
        model.splines()?;
        Ok(model)
    }

    fn to_file(&self) -> ModelFile {
        let k = &self.kernel;
        ModelFile {
            composition: self.composition,
            format: MODEL_FORMAT.to_string(),
            frame: self.frame.map(|f| FrameFile {
                pixel_to_world: f.pixel_to_world,
            }),
            image: self.image.map(|im| ImageFile {
                height: im.height,
                width: im.width,
            }),
            kernel: KernelFile {
                degree: k.degree(),
                h: k.h(),
                radius: k.radius(),
            },
            level: self.level,
            parts: self
                .parts
                .iter()
                .map(|p| PartFile {
                    id: p.id,
                    rings: p
                        .rings
                        .iter()
                        .map(|r| r.iter().map(|q| [q.x, q.y]).collect())
                        .collect(),
                })
                .collect(),
            union_delta: self.union_delta,
        }
    }

    /// The checks the file's shape cannot say: the kernel's parameters and radius, the blend
    /// width (JSON numbers are finite already).
    fn from_file(f: ModelFile) -> Result<Model, SplineError> {
        let kernel = checked_kernel(&f.kernel)?;
        let union_delta = match f.union_delta {
            None => None,
            Some(d) => {
                Smoothing::new(d, Smoothing::DEFAULT_ORDER)
                    .map_err(|e| field_err("union_delta", e.to_string()))?;
                Some(d)
            }
        };
        let parts = f
            .parts
            .into_iter()
            .map(|p| ModelPart {
                id: p.id,
                rings: p
                    .rings
                    .into_iter()
                    .map(|r| r.into_iter().map(|[x, y]| Point2::new(x, y)).collect())
                    .collect(),
            })
            .collect();
        Ok(Model {
            kernel,
            level: f.level,
            composition: f.composition,
            union_delta,
            image: f.image.map(|im| ImageSize {
                width: im.width,
                height: im.height,
            }),
            frame: f.frame.map(|fr| Frame {
                pixel_to_world: fr.pixel_to_world,
            }),
            parts,
        })
    }

    /// One area spline per part (ring errors as [`SplineError::Part`]).
    pub fn splines(&self) -> Result<Vec<AreaSpline>, SplineError> {
        self.parts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                AreaSpline::new(p.rings.clone(), self.kernel.clone()).map_err(|e| {
                    SplineError::Part {
                        part: i,
                        id: p.id,
                        source: Box::new(e),
                    }
                })
            })
            .collect()
    }

    /// The model's field (see [`ModelField`]).
    pub fn field(&self) -> Result<ModelField, SplineError> {
        let mut parts = self.splines()?;
        let op = match self.composition {
            Composition::Sum => {
                let sum = match parts.len() {
                    0 => AreaSpline::new(Vec::new(), self.kernel.clone())?,
                    // the sum of one spline is that spline (its edges are already merged)
                    1 => parts.remove(0),
                    _ => AreaSpline::sum(&parts)?,
                };
                return Ok(ModelField {
                    parts: vec![sum],
                    op: None,
                });
            }
            Composition::SmoothUnion => BinOp::SmoothMax(Smoothing::new(
                self.union_delta.unwrap_or(Smoothing::DEFAULT_DELTA),
                Smoothing::DEFAULT_ORDER,
            )?),
            Composition::RUnion => BinOp::RUnion,
        };
        Ok(ModelField {
            parts,
            op: Some(op),
        })
    }

    /// `G` of the model sampled on `grid` (`[row, col]`); for the pipeline's `field.npy` use
    /// `grid = Grid::pixel_centers(width, height)` ([`Model::pixel_grid`]).
    pub fn sample(&self, grid: &Grid) -> Result<Array2<f64>, SplineError> {
        self.field()?.sample(grid)
    }

    /// The pixel-centre grid of [`Model::image`], if set.
    pub fn pixel_grid(&self) -> Option<Grid> {
        self.image
            .map(|im| Grid::pixel_centers(im.width, im.height))
    }

    /// The boundary `{G = level}` traced on `grid` ([`crate::level_set`]).
    pub fn boundary(&self, grid: &Grid) -> Result<Rings, SplineError> {
        let f = self.field()?;
        let raster = f.sample(grid)?;
        level_set(&f, &raster, grid, self.level)
    }
}

/// The field of a [`Model`]: the exact sum of its parts, or a left fold of a union operation
/// over the parts' area splines (`((G₀ ∪ G₁) ∪ G₂) …`).
#[derive(Debug, Clone)]
pub struct ModelField {
    parts: Vec<AreaSpline>,
    op: Option<BinOp>,
}

impl ModelField {
    /// The area splines combined (one for a sum).
    pub fn parts(&self) -> &[AreaSpline] {
        &self.parts
    }

    /// Whether the field is the exact sum of the model's parts (then [`ModelField::parts`] holds
    /// that one sum), rather than a union of them (then it holds every part's spline, in order).
    pub fn is_sum(&self) -> bool {
        self.op.is_none()
    }

    /// The area splines combined, by value.
    pub fn into_parts(self) -> Vec<AreaSpline> {
        self.parts
    }

    /// Samples the field on `grid`: the exact fast raster of each part, combined pointwise
    /// with the same fold as [`Field::value`] (so it equals point evaluation up to the
    /// raster tolerance of [`AreaSpline::sample`]).
    pub fn sample(&self, grid: &Grid) -> Result<Array2<f64>, SplineError> {
        let mut it = self.parts.iter();
        let Some(first) = it.next() else {
            grid.validate()?;
            return Ok(Array2::zeros((grid.rows, grid.cols)));
        };
        let mut acc = first.sample(grid)?;
        if let Some(op) = &self.op {
            for p in it {
                let r = p.sample(grid)?;
                acc.zip_mut_with(&r, |a, &b| *a = op.value(*a, b));
            }
        }
        Ok(acc)
    }

    /// `{value ≥ level}` on `grid`: [`AreaSpline::sample_mask`] for a sum (one merged spline),
    /// otherwise the thresholded [`ModelField::sample`].
    pub fn sample_mask(&self, grid: &Grid, level: f64) -> Result<Array2<bool>, SplineError> {
        match (&self.op, self.parts.as_slice()) {
            (None, [only]) => only.sample_mask(grid, level),
            _ => Ok(self.sample(grid)?.mapv(|g| g >= level)),
        }
    }
}

impl Field for ModelField {
    fn value(&self, p: Point2<f64>) -> f64 {
        let mut it = self.parts.iter();
        let Some(first) = it.next() else { return 0.0 };
        let mut v = first.value(p);
        if let Some(op) = &self.op {
            for q in it {
                v = op.value(v, q.value(p));
            }
        }
        v
    }

    fn gradient(&self, p: Point2<f64>) -> Vector2<f64> {
        let mut it = self.parts.iter();
        let Some(first) = it.next() else {
            return Vector2::zeros();
        };
        let mut g = first.gradient(p);
        // the value is needed only to combine parts (not for a sum: one spline)
        if let Some(op) = &self.op {
            let mut v = first.value(p);
            for q in it {
                let (vb, gb) = (q.value(p), q.gradient(p));
                g = op.gradient(v, vb, g, gb);
                v = op.value(v, vb);
            }
        }
        g
    }

    fn hessian(&self, p: Point2<f64>) -> Matrix2<f64> {
        let mut it = self.parts.iter();
        let Some(first) = it.next() else {
            return Matrix2::zeros();
        };
        let mut h = first.hessian(p);
        // the value and the gradient are needed only to combine parts
        if let Some(op) = &self.op {
            let (mut v, mut g) = (first.value(p), first.gradient(p));
            for q in it {
                let (vb, gb, hb) = (q.value(p), q.gradient(p), q.hessian(p));
                h = op.hessian(v, vb, g, gb, h, hb);
                g = op.gradient(v, vb, g, gb);
                v = op.value(v, vb);
            }
        }
        h
    }
}
