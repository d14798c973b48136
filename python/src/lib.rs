//! `neusoga._neusoga`: the Python extension of NeuSOGA (import it as `neusoga`).
//!
//! A thin layer over the Rust crates, with no logic of its own: numpy arrays in and out
//! (borrowed, not copied, where the layout allows), the interpreter lock released around every
//! computation, Rust errors turned into `ValueError` / `OSError` / `RuntimeError` with the
//! command line's one-line messages. The keyword options are those of the `neusoga` command
//! line, spelled with underscores, and have its defaults.
//!
//! * [`edt`]: `edt`, `squared_edt`, `signed_edt` (scipy's `distance_transform_edt` semantics);
//! * [`observation`]: `load` and `Observation`;
//! * [`abstraction`]: `abstract` and `Abstraction`;
//! * [`model`]: `Model`, evaluated, sampled and edited;
//! * [`jobs`]: `batch_plan` and `run_job`, the units `neusoga.dask` distributes.

use pyo3::prelude::*;

mod abstraction;
mod arrays;
mod edt;
mod errors;
mod jobs;
mod model;
mod observation;
mod options;

/// The extension module `neusoga._neusoga`.
#[pymodule]
fn _neusoga(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(edt::edt, m)?)?;
    m.add_function(wrap_pyfunction!(edt::squared_edt, m)?)?;
    m.add_function(wrap_pyfunction!(edt::signed_edt, m)?)?;
    m.add_function(wrap_pyfunction!(observation::load, m)?)?;
    m.add_function(wrap_pyfunction!(abstraction::abstract_observation, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::batch_plan, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::run_job, m)?)?;
    m.add_class::<observation::Observation>()?;
    m.add_class::<abstraction::Abstraction>()?;
    m.add_class::<model::Model>()?;
    Ok(())
}
