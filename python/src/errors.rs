//! Rust errors as Python exceptions, with the command line's one-line messages.

use neusoga_pipeline::artifacts::ArtifactError;
use neusoga_pipeline::commands::{one_line, CliError};
use neusoga_pipeline::observe::ObserveError;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// Bad input (`ValueError`) or a failure of the run itself (`RuntimeError`), as the command
/// line's exit codes 2 and 1.
pub(crate) fn cli(e: CliError) -> PyErr {
    match e {
        CliError::BadInput(m) => PyValueError::new_err(m),
        CliError::Runtime(m) => PyRuntimeError::new_err(m),
    }
}

/// A file that cannot be read is an `OSError` (`FileNotFoundError` when it is missing); a file
/// that holds no valid observation is a `ValueError`.
pub(crate) fn observe(e: ObserveError) -> PyErr {
    let message = one_line(&e);
    match &e {
        ObserveError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(message)
        }
        ObserveError::Io { .. } | ObserveError::NotAFile { .. } => PyOSError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// A file or folder that cannot be written is an `OSError`; a folder a run may not replace is a
/// `ValueError` (as for the command line).
pub(crate) fn artifact(e: ArtifactError) -> PyErr {
    let message = one_line(&e);
    match &e {
        ArtifactError::Io { .. } | ArtifactError::Busy { .. } => PyOSError::new_err(message),
        ArtifactError::NotOutputFolder { .. } => PyValueError::new_err(message),
        _ => PyRuntimeError::new_err(message),
    }
}

/// Any other invalid value (`ValueError`).
pub(crate) fn value(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(one_line(e))
}
