//! `Model`: the symbol, evaluated, sampled and edited from Python.

use std::path::PathBuf;

use nalgebra::Point2;
use ndarray::{ArrayD, IxDyn};
use neusoga_pipeline::areaspline::{self, Field, ModelField};
use neusoga_pipeline::artifacts;
use neusoga_pipeline::commands;
use neusoga_pipeline::reason::{self, AnalysisOptions};
use numpy::{IntoPyArray, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::{PyIndexError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::PyType;
use rayon::prelude::*;

use crate::arrays::{broadcast, ring_array, ring_points};
use crate::errors;

/// An Implicit Area Spline model: kernel, composition, parts and their control rings.
#[pyclass(module = "neusoga", frozen, eq)]
#[derive(Debug)]
pub(crate) struct Model {
    model: areaspline::Model,
    field: ModelField,
}

impl PartialEq for Model {
    fn eq(&self, other: &Self) -> bool {
        self.model == other.model
    }
}

impl Model {
    /// The model, its field built (which checks every ring).
    pub(crate) fn new(model: areaspline::Model) -> PyResult<Model> {
        let field = model.field().map_err(errors::value)?;
        Ok(Model { model, field })
    }

    /// `f` at every point of `x` and `y` broadcast, `width` outputs per point, in parallel with
    /// the interpreter lock released; the result has shape `shape + tail`.
    fn evaluate<'py>(
        &self,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
        tail: &[usize],
        f: impl Fn(&ModelField, Point2<f64>, &mut [f64]) + Sync + Send,
    ) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, bool)> {
        let py = x.py();
        let b = broadcast(x, y)?;
        let (xs, ys) = (b.x.readonly(), b.y.readonly());
        let (xs, ys) = (xs.as_slice()?, ys.as_slice()?);
        let width: usize = tail.iter().product();
        let out = py.detach(|| {
            let mut out = vec![0.0; xs.len() * width];
            out.par_chunks_mut(width.max(1))
                .zip(xs.par_iter().zip(ys.par_iter()))
                .for_each(|(o, (&x, &y))| f(&self.field, Point2::new(x, y), o));
            out
        });
        let shape: Vec<usize> = b.shape.iter().chain(tail).copied().collect();
        let a = ArrayD::from_shape_vec(IxDyn(&shape), out).map_err(errors::value)?;
        Ok((a.into_pyarray(py), b.scalar))
    }
}

#[pymethods]
impl Model {
    /// A model from the text of a model.json.
    #[classmethod]
    fn from_json(_cls: &Bound<'_, PyType>, text: &str) -> PyResult<Model> {
        Model::new(areaspline::Model::from_json(text).map_err(errors::value)?)
    }

    /// A model read from a model.json file.
    #[classmethod]
    fn load(_cls: &Bound<'_, PyType>, path: PathBuf) -> PyResult<Model> {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| PyOSError::new_err(format!("cannot read {}: {e}", path.display())))?;
        let m = areaspline::Model::from_json(&text)
            .map_err(|e| errors::value(format!("{}: {e}", path.display())))?;
        Model::new(m)
    }

    /// The model.json text.
    fn to_json(&self) -> String {
        self.model.to_json()
    }

    /// Writes model.json to `path` atomically (a temporary file, then a rename).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let mut text = self.model.to_json();
        text.push('\n');
        artifacts::write_atomic(&path, text.as_bytes()).map_err(errors::artifact)
    }

    /// G on a grid, as `neusoga eval`: `width` × `height` pixels (default: the model's image
    /// size times `scale`), pixel (r, c) at model coordinates ((c + ½)/scale, (r + ½)/scale).
    #[pyo3(signature = (width = None, height = None, scale = 1.0))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        width: Option<usize>,
        height: Option<usize>,
        scale: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let size = match (width, height) {
            (Some(w), Some(h)) => Some((w, h)),
            (None, None) => None,
            _ => return Err(errors::value("give both width and height, or neither")),
        };
        let grid = commands::eval_grid(&self.model, size, scale).map_err(errors::cli)?;
        let g = py
            .detach(|| self.field.sample(&grid))
            .map_err(errors::value)?;
        Ok(g.into_pyarray(py))
    }

    /// G at (x, y): floats or arrays of any broadcastable shapes; a float for two floats.
    fn value<'py>(&self, x: &Bound<'py, PyAny>, y: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        let (a, scalar) = self.evaluate(x, y, &[], |f, p, o| o[0] = f.value(p))?;
        if scalar {
            return Ok(a.get_item(())?.unbind());
        }
        Ok(a.into_any().unbind())
    }

    /// ∇G at (x, y): shape `(..., 2)`, `(∂x, ∂y)`.
    fn gradient<'py>(
        &self,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (a, _) = self.evaluate(x, y, &[2], |f, p, o| {
            let g = f.gradient(p);
            o.copy_from_slice(&[g.x, g.y]);
        })?;
        Ok(a)
    }

    /// The Hessian of G at (x, y): shape `(..., 2, 2)`, `[[∂xx, ∂xy], [∂xy, ∂yy]]`.
    fn hessian<'py>(
        &self,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (a, _) = self.evaluate(x, y, &[2, 2], |f, p, o| {
            let h = f.hessian(p);
            o.copy_from_slice(&[h[(0, 0)], h[(0, 1)], h[(1, 0)], h[(1, 1)]]);
        })?;
        Ok(a)
    }

    /// The area: ∫G, the signed area of the control rings, for a sum; the area of {G ≥ ½} for
    /// a union composition (whose integral diverges).
    #[getter]
    fn area(&self, py: Python<'_>) -> PyResult<f64> {
        if self.field.is_sum() {
            return Ok(self.field.parts().iter().map(|s| s.area()).sum());
        }
        let a = py
            .detach(|| reason::analyze(&self.model, &AnalysisOptions::DEFAULT))
            .map_err(errors::value)?;
        Ok(a.invariants.area)
    }

    /// The control rings per part: `parts[i][j]` is ring j of part i, an `(n, 2)` array of
    /// (x, y) (outer rings counter-clockwise, holes clockwise in y-down pixel coordinates).
    #[getter]
    fn parts<'py>(&self, py: Python<'py>) -> Vec<Vec<Bound<'py, PyArray2<f64>>>> {
        let ring = |r: &Vec<Point2<f64>>| ring_array(py, r);
        self.model
            .parts
            .iter()
            .map(|p| p.rings.iter().map(ring).collect())
            .collect()
    }

    /// Every control ring, parts in order.
    #[getter]
    fn rings<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        let rings = self.model.parts.iter().flat_map(|p| &p.rings);
        rings.map(|r| ring_array(py, r)).collect()
    }

    /// The kernel's B-spline degree d (the field is C^d).
    #[getter]
    fn degree(&self) -> usize {
        self.model.kernel.degree()
    }

    /// The kernel's support radius R = (d + 1)·h/2, px.
    #[getter]
    fn radius(&self) -> f64 {
        self.model.kernel.radius()
    }

    /// `"sum"`, `"smooth-union"` or `"r-union"`.
    #[getter]
    fn composition(&self) -> &'static str {
        self.model.composition.as_str()
    }

    /// The observation's size `(width, height)`, or `None`.
    #[getter]
    fn image_size(&self) -> Option<(usize, usize)> {
        self.model.image.map(|im| (im.width, im.height))
    }

    /// A new model with vertex `index` of ring `ring` of part `part` moved to `xy`.
    fn with_vertex(
        &self,
        part: usize,
        ring: usize,
        index: usize,
        xy: &Bound<'_, PyAny>,
    ) -> PyResult<Model> {
        let (x, y): (f64, f64) = xy.extract()?;
        let mut m = self.model.clone();
        let parts = m.parts.len();
        let p = m.parts.get_mut(part).ok_or_else(|| {
            PyIndexError::new_err(format!("part {part} out of range (the model has {parts})"))
        })?;
        let rings = p.rings.len();
        let r = p.rings.get_mut(ring).ok_or_else(|| {
            PyIndexError::new_err(format!(
                "ring {ring} out of range (part {part} has {rings})"
            ))
        })?;
        let n = r.len();
        let v = r.get_mut(index).ok_or_else(|| {
            PyIndexError::new_err(format!("vertex {index} out of range (ring {ring} has {n})"))
        })?;
        *v = Point2::new(x, y);
        Model::new(m)
    }

    /// A new model with the rings of part `part` replaced by `rings` (each an `(n, 2)` array).
    fn with_rings(&self, part: usize, rings: Vec<Bound<'_, PyAny>>) -> PyResult<Model> {
        let mut m = self.model.clone();
        let parts = m.parts.len();
        let p = m.parts.get_mut(part).ok_or_else(|| {
            PyIndexError::new_err(format!("part {part} out of range (the model has {parts})"))
        })?;
        p.rings = rings.iter().map(ring_points).collect::<PyResult<_>>()?;
        Model::new(m)
    }

    /// The boundary F = 0 traced on the grid of `sample` (same arguments): closed rings, `(n, 2)`
    /// arrays of (x, y) in model coordinates.
    #[pyo3(signature = (width = None, height = None, scale = 1.0))]
    fn level_set<'py>(
        &self,
        py: Python<'py>,
        width: Option<usize>,
        height: Option<usize>,
        scale: f64,
    ) -> PyResult<Vec<Bound<'py, PyArray2<f64>>>> {
        let size = width.zip(height);
        let grid = commands::eval_grid(&self.model, size, scale).map_err(errors::cli)?;
        let rings = py
            .detach(|| self.model.boundary(&grid))
            .map_err(errors::value)?;
        Ok(rings.iter().map(|r| ring_array(py, r)).collect())
    }

    /// analysis.json as a dict: exact invariants, symmetries, motifs, the structure graph.
    fn analyze<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let a = py
            .detach(|| reason::analyze(&self.model, &AnalysisOptions::DEFAULT))
            .map_err(errors::value)?;
        py.import("json")?.call_method1("loads", (a.to_json(),))
    }

    /// Pickled as its JSON (for multiprocessing and Dask).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let from_json = slf.get_type().getattr("from_json")?;
        Ok((from_json, (slf.get().model.to_json(),)))
    }

    fn __repr__(&self) -> String {
        let points: usize = self
            .model
            .parts
            .iter()
            .flat_map(|p| &p.rings)
            .map(Vec::len)
            .sum();
        format!(
            "Model(parts={}, control_points={points}, degree={}, radius={}, composition={:?})",
            self.model.parts.len(),
            self.model.kernel.degree(),
            self.model.kernel.radius(),
            self.model.composition.as_str()
        )
    }
}
