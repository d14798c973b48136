//! `batch_plan` and `run_job`: the jobs of `neusoga batch`, one at a time, for `neusoga.dask`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use neusoga_pipeline::commands::{self, CliError};
use neusoga_pipeline::observe::Observation;
use neusoga_pipeline::outdir::OutputDir;
use neusoga_pipeline::output::OutputOptions;
use neusoga_pipeline::Pipeline;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::options::{Options, OBSERVE_KEYS, PIPELINE_KEYS};

/// The jobs of `neusoga batch INPUTS…` with these options, in its order: `(input, view, stem)`,
/// one per (3-D input, view), `view` `None` for every other input. Raises on invalid options,
/// before any work.
#[pyfunction]
#[pyo3(signature = (inputs, **options))]
pub(crate) fn batch_plan(
    inputs: Vec<PathBuf>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<(PathBuf, Option<String>, String)>> {
    let o = Options::from_kwargs(options, &[OBSERVE_KEYS, PIPELINE_KEYS], "batch_plan()")?;
    let oopts = commands::observe_options(&o.observe).map_err(errors::cli)?;
    commands::build_pipeline(&o.pipeline).map_err(errors::cli)?;
    let jobs = commands::batch_jobs(&inputs, &oopts);
    Ok(jobs
        .into_iter()
        .map(|j| (j.input, j.view.map(|v| v.name()), j.stem))
        .collect())
}

/// What became of one observation of a job.
struct Row {
    /// Its folder under the output folder (`None` when the input could not be loaded).
    folder: Option<String>,
    /// `done`, `skipped` (its report.json was there) or `failed`.
    status: &'static str,
    /// report.json's text.
    report: Option<String>,
    /// The exception type and the one-line message of a failure.
    error: Option<(&'static str, String)>,
}

impl Row {
    fn failed(folder: Option<String>, e: CliError) -> Row {
        let kind = match e {
            CliError::BadInput(_) => "ValueError",
            CliError::Runtime(_) => "RuntimeError",
        };
        Row {
            folder,
            status: "failed",
            report: None,
            error: Some((kind, e.to_string())),
        }
    }

    fn into_dict<'py>(
        self,
        py: Python<'py>,
        input: &Path,
        view: Option<&str>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("input", input)?;
        d.set_item("view", view)?;
        d.set_item("folder", self.folder)?;
        d.set_item("status", self.status)?;
        d.set_item("report", self.report)?;
        d.set_item("error_type", self.error.as_ref().map(|e| e.0))?;
        d.set_item("error", self.error.map(|e| e.1))?;
        Ok(d)
    }
}

/// The job's observations, as `neusoga batch` loads them (ignored options noted).
fn observations(o: &Options, input: &Path) -> Result<Vec<Observation>, CliError> {
    let oopts = commands::observe_options(&o.observe)?;
    let mut obs = commands::load(input, &oopts)?;
    commands::note_ignored_options(&mut obs, &o.observe, &o.pipeline, input, &oopts);
    Ok(obs)
}

/// One observation run and its folder published whole; report.json's text.
fn publish(
    pipeline: &mut Pipeline,
    obs: &Observation,
    dir: &Path,
    out: OutputOptions,
) -> Result<String, CliError> {
    let files = commands::process_one(pipeline, obs, out)?;
    let staged = OutputDir::begin(dir)?;
    files.write(staged.path())?;
    staged.publish()?;
    let report = files.report.map(|r| serde_json::to_string(&r));
    report
        .transpose()
        .map_err(|e| CliError::Runtime(e.to_string()))
        .map(Option::unwrap_or_default)
}

/// One observation's row: skipped when `resume` and its report.json exists, else run; a panic
/// is a failed row too.
fn row(
    pipeline: &mut Pipeline,
    obs: &Observation,
    folder: String,
    out_dir: &Path,
    (resume, out): (bool, OutputOptions),
) -> Row {
    let dir = out_dir.join(&folder);
    if resume {
        if let Ok(text) = std::fs::read_to_string(dir.join("report.json")) {
            return Row {
                folder: Some(folder),
                status: "skipped",
                report: Some(text),
                error: None,
            };
        }
    }
    let run = catch_unwind(AssertUnwindSafe(|| publish(pipeline, obs, &dir, out)));
    match run {
        Ok(Ok(report)) => Row {
            folder: Some(folder),
            status: "done",
            report: Some(report),
            error: None,
        },
        Ok(Err(e)) => Row::failed(Some(folder), e),
        Err(_) => Row::failed(
            Some(folder),
            CliError::Runtime(format!("{}: internal error (panic)", obs.source)),
        ),
    }
}

/// Every row of one job.
fn rows(o: &Options, input: &Path, stem: &str, out_dir: &Path, resume: bool) -> Vec<Row> {
    let loaded = observations(o, input);
    let pipeline = commands::build_pipeline(&o.pipeline);
    let (obs, mut pipeline) = match (loaded, pipeline) {
        (Ok(obs), Ok(p)) => (obs, p),
        (Err(e), _) | (_, Err(e)) => return vec![Row::failed(None, e)],
    };
    let out = OutputOptions::DEFAULT.with_world(o.pipeline.world);
    let names = commands::folder_names(&obs);
    obs.iter()
        .zip(names)
        .map(|(ob, name)| {
            let folder = format!("{stem}-{name}");
            row(&mut pipeline, ob, folder, out_dir, (resume, out))
        })
        .collect()
}

/// Runs one job of [`batch_plan`] as `neusoga batch` does, each observation into
/// `out_dir/STEM-NAME` published whole; returns one dict per observation: `input`, `view`,
/// `folder`, `status` (`done`, `skipped`, `failed`), `report` (report.json's text), `error_type`
/// and `error`. Never raises for a failing input: its row holds the error.
#[pyfunction]
#[pyo3(signature = (input, view, stem, out_dir, resume = true, **options))]
pub(crate) fn run_job<'py>(
    py: Python<'py>,
    input: PathBuf,
    view: Option<String>,
    stem: String,
    out_dir: PathBuf,
    resume: bool,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let mut o = Options::from_kwargs(options, &[OBSERVE_KEYS, PIPELINE_KEYS], "run_job()")?;
    if let Some(v) = &view {
        o.observe.view = v.clone();
    }
    let rows = py.detach(|| rows(&o, &input, &stem, &out_dir, resume));
    rows.into_iter()
        .map(|r| r.into_dict(py, &input, view.as_deref()))
        .collect()
}
