//! `load` and `Observation`.

use std::path::PathBuf;

use ndarray::Array3;
use neusoga_pipeline::commands;
use neusoga_pipeline::observe;
use numpy::{IntoPyArray, PyArray2, PyArray3, PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::owned_mask;
use crate::errors;
use crate::options::{Options, OBSERVE_KEYS};

/// One observation: a binary mask, optionally the RGB image it came from, and its frame.
#[pyclass(module = "neusoga", frozen)]
#[derive(Debug, Clone)]
pub(crate) struct Observation {
    pub(crate) inner: observe::Observation,
}

/// An `(rows, cols, 3)` uint8 array as an RGB image of the mask's size.
pub(crate) fn rgb_image(
    image: &Bound<'_, PyAny>,
    rows: usize,
    cols: usize,
) -> PyResult<image::RgbImage> {
    let a = image.cast::<PyArray3<u8>>().map_err(|_| {
        PyValueError::new_err("invalid image: expected a (rows, cols, 3) uint8 numpy array")
    })?;
    let shape = a.shape().to_vec();
    if shape != [rows, cols, 3] {
        return Err(PyValueError::new_err(format!(
            "invalid image of shape {shape:?}: expected ({rows}, {cols}, 3), the mask's size"
        )));
    }
    let ro = a.readonly();
    let pixels: Vec<u8> = ro.as_array().iter().copied().collect();
    image::RgbImage::from_raw(cols as u32, rows as u32, pixels)
        .ok_or_else(|| PyValueError::new_err("invalid image: size overflow"))
}

#[pymethods]
impl Observation {
    /// An observation of a mask (any 2-D array; nonzero is object) and optionally its RGB
    /// image, in pixel units.
    #[new]
    #[pyo3(signature = (mask, *, image = None, name = "mask"))]
    fn new(
        mask: &Bound<'_, PyAny>,
        image: Option<&Bound<'_, PyAny>>,
        name: &str,
    ) -> PyResult<Self> {
        let mut inner = observe::Observation::from_mask(owned_mask(mask)?, name);
        if let Some(im) = image {
            let (rows, cols) = inner.mask.dim();
            inner.image = Some(rgb_image(im, rows, cols)?);
        }
        Ok(Observation { inner })
    }

    /// The object mask, `[row, col]`, a new bool array.
    #[getter]
    fn mask<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        self.inner.mask.to_pyarray(py)
    }

    /// The RGB image, `(rows, cols, 3)` uint8, or `None`.
    #[getter]
    fn image<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray3<u8>>> {
        self.inner.image.as_ref().map(|im| {
            let (w, h) = im.dimensions();
            Array3::from_shape_vec((h as usize, w as usize, 3), im.as_raw().clone())
                .map(|a| a.into_pyarray(py))
                .ok()
        })?
    }

    /// The pixel → world map `(a, b, c, d, e, f)`: `x' = a·x + b·y + c`, `y' = d·x + e·y + f`.
    #[getter]
    fn frame(&self) -> (f64, f64, f64, f64, f64, f64) {
        let [a, b, c, d, e, f] = self.inner.frame.pixel_to_world;
        (a, b, c, d, e, f)
    }

    /// Where it came from (the file, with `#ann=ID` etc. for COCO selections).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.source
    }

    /// The view (`xy`, `xz`, `yz`, `d1,1,1`), `image` for rasters, `coco` for annotations.
    #[getter]
    fn view(&self) -> &str {
        &self.inner.view
    }

    /// Size of the input: points, vertices, polygon vertices or boundary pixels.
    #[getter]
    fn input_points(&self) -> usize {
        self.inner.input_points
    }

    /// What loading did that one may not expect, one sentence each.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings.iter().map(|w| w.to_string()).collect()
    }

    fn __repr__(&self) -> String {
        let (rows, cols) = self.inner.mask.dim();
        format!(
            "Observation(name={:?}, view={:?}, mask={rows}x{cols})",
            self.inner.source, self.inner.view
        )
    }
}

/// Every observation of the input file at `path` (mask image, point cloud, mesh, COCO
/// annotations), as `neusoga run` reads it.
#[pyfunction]
#[pyo3(signature = (path, **options))]
pub(crate) fn load(
    py: Python<'_>,
    path: PathBuf,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<Observation>> {
    let o = Options::from_kwargs(options, &[OBSERVE_KEYS], "load()")?;
    let oopts = commands::observe_options(&o.observe).map_err(errors::cli)?;
    let loaded = py
        .detach(|| observe::load(&path, &oopts))
        .map_err(errors::observe)?;
    if loaded.is_empty() {
        return Err(PyValueError::new_err(format!(
            "{}: no observation selected",
            path.display()
        )));
    }
    Ok(loaded
        .into_iter()
        .map(|inner| Observation { inner })
        .collect())
}
