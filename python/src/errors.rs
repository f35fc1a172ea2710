//! Simulator and dataset errors as Python exceptions: a bad argument is a `ValueError`, a file
//! that cannot be read an `OSError`, with the simulator's own message (which names the file).

use pyo3::PyErr;
use pyo3::exceptions::{PyOSError, PyValueError};

/// A `ValueError` with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A simulator error as Python sees it.
pub fn sim_error(e: sim::SimError) -> PyErr {
    let message = e.to_string();
    match e {
        sim::SimError::Io { .. } => PyOSError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// An interface-crate error (datasets, actions) as Python sees it.
pub fn api_error(e: hearth_api::ApiError) -> PyErr {
    PyValueError::new_err(e.to_string())
}
