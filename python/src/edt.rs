//! `edt`, `squared_edt`, `signed_edt`: the exact Euclidean distance transform.

use ndarray::{Array2, ArrayView2};
use neusoga_pipeline::edt::{
    distance_transform_with, signed_distance, squared_distance_transform, EdtError, EdtOptions,
};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::arrays::bool_mask;
use crate::errors;

/// The spacing `[row, col]` of scipy's `sampling`: `None` (1, 1), one number for both axes, or
/// one per axis.
fn spacing(sampling: Option<&Bound<'_, PyAny>>) -> PyResult<EdtOptions> {
    let [row, col] = match sampling {
        None => [1.0, 1.0],
        Some(s) => match s.extract::<f64>() {
            Ok(v) => [v, v],
            Err(_) => s.extract::<[f64; 2]>().map_err(|_| {
                errors::value(format!(
                    "invalid sampling {}: expected a number or one per axis (row, col)",
                    s.repr().map(|r| r.to_string()).unwrap_or_default()
                ))
            })?,
        },
    };
    Ok(EdtOptions::DEFAULT.with_spacing(row, col))
}

/// One transform of `mask` with the interpreter lock released; the mask is borrowed when it is
/// a numpy bool array.
fn transform<'py, T: numpy::Element + Send>(
    py: Python<'py>,
    mask: &Bound<'py, PyAny>,
    sampling: Option<&Bound<'py, PyAny>>,
    f: impl Fn(ArrayView2<'_, bool>, &EdtOptions) -> Result<Array2<T>, EdtError> + Send + Sync,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let opts = spacing(sampling)?;
    let mask = bool_mask(mask)?;
    let ro = mask.readonly();
    let view = ro.as_array();
    let out = py.detach(|| f(view, &opts)).map_err(errors::value)?;
    Ok(out.into_pyarray(py))
}

/// The Euclidean distance of every nonzero pixel to the nearest zero pixel, as
/// `scipy.ndimage.distance_transform_edt(mask, sampling)` but float32 (within 1 ulp of the
/// correctly rounded distance); +inf everywhere when the mask has no zero pixel.
#[pyfunction]
#[pyo3(signature = (mask, sampling = None))]
pub(crate) fn edt<'py>(
    py: Python<'py>,
    mask: &Bound<'py, PyAny>,
    sampling: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    transform(py, mask, sampling, distance_transform_with)
}

/// The squared distances, float64 (exact integers with unit sampling).
#[pyfunction]
#[pyo3(signature = (mask, sampling = None))]
pub(crate) fn squared_edt<'py>(
    py: Python<'py>,
    mask: &Bound<'py, PyAny>,
    sampling: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    transform(py, mask, sampling, squared_distance_transform)
}

/// The signed distance, positive inside: `edt(mask)` on nonzero pixels, `-edt(~mask)` on zero
/// pixels, float32.
#[pyfunction]
#[pyo3(signature = (mask, sampling = None))]
pub(crate) fn signed_edt<'py>(
    py: Python<'py>,
    mask: &Bound<'py, PyAny>,
    sampling: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    transform(py, mask, sampling, signed_distance)
}
