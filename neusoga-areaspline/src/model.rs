//! The symbolic model file `model.json` (DESIGN §5) and the field it describes.

use crate::compose::{BinOp, Smoothing};
use crate::levelset::level_set;
use crate::{AreaSpline, Field, Frame, Grid, Kernel, Rings, SplineError};
use nalgebra::{Matrix2, Point2, Vector2};
use ndarray::Array2;
use serde_json::{json, Map, Value};

/// The format tag this crate writes and reads.
pub const MODEL_FORMAT: &str = "neusoga/1";

/// How the parts' fields combine into the model's field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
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

fn get<'a>(obj: &'a Map<String, Value>, path: &str, key: &str) -> Result<&'a Value, SplineError> {
    match obj.get(key) {
        Some(v) if !v.is_null() => Ok(v),
        _ => Err(field_err(join(path, key), "missing")),
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn as_f64(v: &Value, path: &str) -> Result<f64, SplineError> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| field_err(path, format!("expected a finite number, found {v}")))
}

fn as_usize(v: &Value, path: &str) -> Result<usize, SplineError> {
    v.as_u64()
        .and_then(|x| usize::try_from(x).ok())
        .ok_or_else(|| field_err(path, format!("expected a non-negative integer, found {v}")))
}

fn as_obj<'a>(v: &'a Value, path: &str) -> Result<&'a Map<String, Value>, SplineError> {
    v.as_object()
        .ok_or_else(|| field_err(path, format!("expected an object, found {v}")))
}

fn as_arr<'a>(v: &'a Value, path: &str) -> Result<&'a Vec<Value>, SplineError> {
    v.as_array()
        .ok_or_else(|| field_err(path, format!("expected an array, found {v}")))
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
        let mut root = Map::new();
        root.insert("format".into(), json!(MODEL_FORMAT));
        root.insert(
            "kernel".into(),
            json!({"degree": self.kernel.degree(), "h": self.kernel.h(), "radius": self.kernel.radius()}),
        );
        root.insert("level".into(), json!(self.level));
        root.insert("composition".into(), json!(self.composition.as_str()));
        if let Some(d) = self.union_delta {
            root.insert("union_delta".into(), json!(d));
        }
        if let Some(im) = self.image {
            root.insert(
                "image".into(),
                json!({"width": im.width, "height": im.height}),
            );
        }
        if let Some(f) = self.frame {
            root.insert("frame".into(), json!({"pixel_to_world": f.pixel_to_world}));
        }
        let parts: Vec<Value> = self
            .parts
            .iter()
            .map(|p| {
                let rings: Vec<Value> = p
                    .rings
                    .iter()
                    .map(|r| Value::Array(r.iter().map(|q| json!([q.x, q.y])).collect()))
                    .collect();
                json!({"id": p.id, "rings": rings})
            })
            .collect();
        root.insert("parts".into(), Value::Array(parts));
        Value::Object(root)
    }

    /// The model as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_value()).unwrap_or_default()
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
        let root = as_obj(v, "(root)")?;
        let format = get(root, "", "format")?;
        let format = format
            .as_str()
            .ok_or_else(|| field_err("format", format!("expected a string, found {format}")))?;
        if format != MODEL_FORMAT {
            return Err(SplineError::Format {
                found: format.to_string(),
                expected: MODEL_FORMAT,
            });
        }
        let k = as_obj(get(root, "", "kernel")?, "kernel")?;
        let degree = as_usize(get(k, "kernel", "degree")?, "kernel.degree")?;
        let h = as_f64(get(k, "kernel", "h")?, "kernel.h")?;
        let radius = as_f64(get(k, "kernel", "radius")?, "kernel.radius")?;
        let kernel = Kernel::new(degree, h).map_err(|e| match e {
            SplineError::Degree { .. } => field_err("kernel.degree", e.to_string()),
            _ => field_err("kernel.h", e.to_string()),
        })?;
        if (kernel.radius() - radius).abs() > 1e-9 * kernel.radius() {
            return Err(field_err(
                "kernel.radius",
                format!(
                    "{radius} does not match (degree + 1)·h/2 = {}",
                    kernel.radius()
                ),
            ));
        }
        let level = as_f64(get(root, "", "level")?, "level")?;
        let comp = get(root, "", "composition")?;
        let composition = comp.as_str().and_then(Composition::parse).ok_or_else(|| {
            field_err(
                "composition",
                format!("expected \"sum\", \"smooth_union\" or \"r_union\", found {comp}"),
            )
        })?;
        let union_delta = match root.get("union_delta") {
            None | Some(Value::Null) => None,
            Some(d) => {
                let d = as_f64(d, "union_delta")?;
                Smoothing::new(d, Smoothing::DEFAULT_ORDER)
                    .map_err(|e| field_err("union_delta", e.to_string()))?;
                Some(d)
            }
        };
        let image = match root.get("image") {
            None | Some(Value::Null) => None,
            Some(im) => {
                let im = as_obj(im, "image")?;
                Some(ImageSize {
                    width: as_usize(get(im, "image", "width")?, "image.width")?,
                    height: as_usize(get(im, "image", "height")?, "image.height")?,
                })
            }
        };
        let frame = match root.get("frame") {
            None | Some(Value::Null) => None,
            Some(f) => {
                let f = as_obj(f, "frame")?;
                let a = as_arr(get(f, "frame", "pixel_to_world")?, "frame.pixel_to_world")?;
                if a.len() != 6 {
                    return Err(field_err(
                        "frame.pixel_to_world",
                        format!("expected 6 numbers, found {}", a.len()),
                    ));
                }
                let mut m = [0.0; 6];
                for (i, x) in a.iter().enumerate() {
                    m[i] = as_f64(x, &format!("frame.pixel_to_world[{i}]"))?;
                }
                Some(Frame { pixel_to_world: m })
            }
        };
        let parts_v = as_arr(get(root, "", "parts")?, "parts")?;
        let mut parts = Vec::with_capacity(parts_v.len());
        for (i, pv) in parts_v.iter().enumerate() {
            let path = format!("parts[{i}]");
            let po = as_obj(pv, &path)?;
            let idv = get(po, &path, "id")?;
            let id = idv.as_u64().ok_or_else(|| {
                field_err(
                    format!("{path}.id"),
                    format!("expected a non-negative integer, found {idv}"),
                )
            })?;
            let rpath = format!("{path}.rings");
            let rings_v = as_arr(get(po, &path, "rings")?, &rpath)?;
            let mut rings = Vec::with_capacity(rings_v.len());
            for (j, rv) in rings_v.iter().enumerate() {
                let rp = format!("{rpath}[{j}]");
                let pts = as_arr(rv, &rp)?;
                let mut ring = Vec::with_capacity(pts.len());
                for (q, pt) in pts.iter().enumerate() {
                    let pp = format!("{rp}[{q}]");
                    let xy = as_arr(pt, &pp)?;
                    if xy.len() != 2 {
                        return Err(field_err(pp, format!("expected [x, y], found {pt}")));
                    }
                    ring.push(Point2::new(
                        as_f64(&xy[0], &format!("{pp}[0]"))?,
                        as_f64(&xy[1], &format!("{pp}[1]"))?,
                    ));
                }
                rings.push(ring);
            }
            parts.push(ModelPart { id, rings });
        }
        let model = Model {
            kernel,
            level,
            composition,
            union_delta,
            image,
            frame,
            parts,
        };
        model.splines()?;
        Ok(model)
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
