//! `abstract` and `Abstraction`.

use std::path::PathBuf;

use neusoga_pipeline::commands;
use neusoga_pipeline::outdir::OutputDir;
use neusoga_pipeline::output::{OutputOptions, Report, RunFiles};
use numpy::{PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::owned_mask;
use crate::errors;
use crate::model::Model;
use crate::observation::{rgb_image, Observation};
use crate::options::{Options, PIPELINE_KEYS};

/// Everything one run of the pipeline produced.
#[pyclass(module = "neusoga", frozen)]
#[derive(Debug)]
pub(crate) struct Abstraction {
    /// The observation run (shared with the caller's `Observation`, not copied).
    observation: Py<Observation>,
    run: neusoga_pipeline::Abstraction,
    world: bool,
}

/// `value` serialised and parsed by Python's `json` (a dict, as the JSON file holds).
pub(crate) fn json_value<'py>(
    py: Python<'py>,
    value: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(errors::value)?;
    py.import("json")?.call_method1("loads", (text,))
}

impl Abstraction {
    fn obs(&self) -> &neusoga_pipeline::observe::Observation {
        &self.observation.get().inner
    }

    fn files(&self) -> PyResult<RunFiles> {
        let out = OutputOptions::DEFAULT.with_world(self.world);
        RunFiles::build(self.obs(), &self.run, out).map_err(errors::artifact)
    }
}

#[pymethods]
impl Abstraction {
    /// The symbolic model (what model.json holds).
    #[getter]
    fn model(&self) -> PyResult<Model> {
        Model::new(self.run.model.clone())
    }

    /// report.json as a dict (`None` when metrics are off).
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        Report::new(self.obs(), &self.run)
            .map(|r| json_value(py, &r))
            .transpose()
    }

    /// topology.json as a dict.
    #[getter]
    fn topology<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_value(py, &self.run.topology)
    }

    /// analysis.json as a dict (`None` when the analysis is off).
    #[getter]
    fn analysis<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(a) = &self.run.analysis else {
            return Ok(None);
        };
        let text = a.to_json();
        py.import("json")?.call_method1("loads", (text,)).map(Some)
    }

    /// The EDT of the mask, float32 (edt.npy).
    #[getter]
    fn edt<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f32>> {
        self.run.edt.to_pyarray(py)
    }

    /// G at pixel centres, float64 (field.npy).
    #[getter]
    fn field<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.run.field.to_pyarray(py)
    }

    /// `{G ≥ ½}` at pixel centres: the model's own mask.
    #[getter]
    fn model_mask<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        self.run.model_mask.to_pyarray(py)
    }

    /// The segmenter's parts, one bool mask each.
    #[getter]
    fn parts<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<bool>>> {
        let parts = &self.run.segmentation.parts;
        parts.iter().map(|p| p.mask.to_pyarray(py)).collect()
    }

    /// The observation it was made of.
    #[getter]
    fn observation(&self, py: Python<'_>) -> Py<Observation> {
        self.observation.clone_ref(py)
    }

    /// Writes the files of `neusoga run` (model.json, model.svg, stages.png, edt.npy,
    /// field.npy, topology.json, report.json, analysis.json, analysis.svg) into `dir`, published
    /// whole as the command line does (an existing `dir` must be empty or an earlier run's).
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        py.detach(|| {
            let files = self.files()?;
            let staged = OutputDir::begin(&dir).map_err(errors::artifact)?;
            files.write(staged.path()).map_err(errors::artifact)?;
            staged.publish().map_err(errors::artifact)
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Abstraction(name={:?}, view={:?}, parts={}, control_points={})",
            self.obs().source,
            self.obs().view,
            self.run.model.parts.len(),
            self.run
                .part_rings
                .iter()
                .flatten()
                .map(Vec::len)
                .sum::<usize>()
        )
    }
}

/// The observation to run: an `Observation` (shared, unless `image` replaces its image), or a
/// mask array (with `image`, an RGB array).
fn observation_of<'py>(
    obj: &Bound<'py, PyAny>,
    image: Option<&Bound<'py, PyAny>>,
) -> PyResult<Py<Observation>> {
    let py = obj.py();
    let mut inner = match (obj.cast::<Observation>(), image) {
        (Ok(o), None) => return Ok(o.clone().unbind()),
        (Ok(o), Some(_)) => o.get().inner.clone(),
        (Err(_), _) => neusoga_pipeline::observe::Observation::from_mask(owned_mask(obj)?, "array"),
    };
    if let Some(im) = image {
        let (rows, cols) = inner.mask.dim();
        inner.image = Some(rgb_image(im, rows, cols)?);
    }
    Py::new(py, Observation { inner })
}

/// Runs the pipeline (O → T → P → G → S) on a mask or an `Observation`.
#[pyfunction]
#[pyo3(name = "abstract", signature = (observation, *, image = None, **options))]
pub(crate) fn abstract_observation(
    py: Python<'_>,
    observation: &Bound<'_, PyAny>,
    image: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Abstraction> {
    let o = Options::from_kwargs(options, &[PIPELINE_KEYS], "abstract()")?;
    let obs = observation_of(observation, image)?;
    let mut pipeline = commands::build_pipeline(&o.pipeline).map_err(errors::cli)?;
    let inner = &obs.get().inner;
    let run = py
        .detach(|| commands::run_one(&mut pipeline, inner))
        .map_err(errors::cli)?;
    Ok(Abstraction {
        observation: obs,
        run,
        world: o.pipeline.world,
    })
}
