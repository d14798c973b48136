//! numpy arrays to and from the crates' types.

use nalgebra::Point2;
use ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `obj` as a 2-D numpy bool array: borrowed when it already is one, otherwise converted as
/// scipy does (`numpy.asarray(obj).astype(bool)`: nonzero is object).
pub(crate) fn bool_mask<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<bool>>> {
    if let Ok(a) = obj.cast::<PyArray2<bool>>() {
        return Ok(a.clone());
    }
    let np = obj.py().import("numpy")?;
    let a = np.call_method1("asarray", (obj,))?;
    let a = if a.getattr("dtype")?.getattr("kind")?.extract::<String>()? == "b" {
        a
    } else {
        a.call_method1("astype", ("bool",))?
    };
    let ndim: usize = a.getattr("ndim")?.extract()?;
    if ndim != 2 {
        let shape: Vec<usize> = a.getattr("shape")?.extract()?;
        return Err(PyValueError::new_err(format!(
            "expected a 2-D mask (rows, cols), got an array of shape {shape:?}"
        )));
    }
    Ok(a.cast_into::<PyArray2<bool>>()?)
}

/// The mask as an owned array (any layout).
pub(crate) fn owned_mask(obj: &Bound<'_, PyAny>) -> PyResult<Array2<bool>> {
    let a = bool_mask(obj)?;
    let ro = a.readonly();
    Ok(ro.as_array().to_owned())
}

/// A ring as an `(n, 2)` float64 array of `(x, y)` rows.
pub(crate) fn ring_array<'py>(py: Python<'py>, ring: &[Point2<f64>]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((ring.len(), 2), |(i, k)| ring[i][k]).into_pyarray(py)
}

/// An `(n, 2)` array (or nested sequence) of `(x, y)` rows as a ring.
pub(crate) fn ring_points(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Point2<f64>>> {
    let np = obj.py().import("numpy")?;
    let a = np.call_method1("asarray", (obj, "float64"))?;
    let a = a.cast_into::<PyArray2<f64>>().map_err(|_| {
        PyValueError::new_err("invalid ring: expected an (n, 2) array of (x, y) rows")
    })?;
    let ro = a.readonly();
    let v = ro.as_array();
    if v.ncols() != 2 {
        return Err(PyValueError::new_err(format!(
            "invalid ring of shape {:?}: expected (n, 2) rows of (x, y)",
            v.shape()
        )));
    }
    Ok(v.rows()
        .into_iter()
        .map(|r| Point2::new(r[0], r[1]))
        .collect())
}

/// Coordinates broadcast against each other (numpy's rules), as flat contiguous float64 arrays,
/// and their common shape; `scalar` when both were scalars.
pub(crate) struct Broadcast<'py> {
    /// x, flat and contiguous.
    pub(crate) x: Bound<'py, PyArrayDyn<f64>>,
    /// y, flat and contiguous, as long as x.
    pub(crate) y: Bound<'py, PyArrayDyn<f64>>,
    /// The common shape.
    pub(crate) shape: Vec<usize>,
    /// Both inputs were scalars (0-d).
    pub(crate) scalar: bool,
}

/// `x` and `y` broadcast ([`Broadcast`]).
pub(crate) fn broadcast<'py>(
    x: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
) -> PyResult<Broadcast<'py>> {
    let np = x.py().import("numpy")?;
    let as_f64 = |v: &Bound<'py, PyAny>| np.call_method1("asarray", (v, "float64"));
    let pair = np.call_method1("broadcast_arrays", (as_f64(x)?, as_f64(y)?))?;
    let shape: Vec<usize> = pair.get_item(0)?.getattr("shape")?.extract()?;
    // flat and contiguous (`ravel` copies only what is not)
    let flat = |i: usize| -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let a = np.call_method1("ravel", (pair.get_item(i)?,))?;
        Ok(a.cast_into::<PyArrayDyn<f64>>()?)
    };
    let (xa, ya) = (flat(0)?, flat(1)?);
    Ok(Broadcast {
        scalar: shape.is_empty(),
        x: xa,
        y: ya,
        shape,
    })
}
