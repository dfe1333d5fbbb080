//! The exception hierarchy: `MpsError` with `CaseError` (`key`, `value`, `reason`) and `RunError`
//! (`step`, `time`, `reason`), built from the core's errors.

use mps_core::{CaseError as CoreCaseError, RunError as CoreRunError};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

// Created in module `mps` (which re-exports them), so that tracebacks and pickles name them
// `mps.CaseError` rather than the extension module's `_mps.…`.
pyo3::create_exception!(
    mps,
    MpsError,
    PyException,
    "Root of the errors of the mps package."
);
pyo3::create_exception!(
    mps,
    CaseError,
    MpsError,
    "A case that cannot be read or accepted; `key`, `value` and `reason` say which entry and why."
);
pyo3::create_exception!(
    mps,
    RunError,
    MpsError,
    "A run that had to stop; `step`, `time` and `reason` say where and why."
);

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("MpsError", py.get_type::<MpsError>())?;
    m.add("CaseError", py.get_type::<CaseError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    Ok(())
}

/// An exception instance of `class` with the message and attributes.
fn with_attributes<'py>(py: Python<'py>, error: PyErr, attributes: &[(&str, Py<PyAny>)]) -> PyErr {
    let value = error.value(py);
    for (name, v) in attributes {
        if let Err(e) = value.setattr(*name, v) {
            return e;
        }
    }
    error
}

/// `CaseError` for a core case error.
pub(crate) fn case_error(py: Python<'_>, e: &CoreCaseError) -> PyErr {
    let (key, value, reason) = match e {
        CoreCaseError::Invalid { key, value, reason } => {
            (key.clone(), value.clone(), reason.clone())
        }
        CoreCaseError::Missing { key, reason } => (key.clone(), String::new(), reason.clone()),
        CoreCaseError::Read { path, cause } => {
            ("path".into(), path.display().to_string(), cause.to_string())
        }
        CoreCaseError::Parse { message, .. } => (String::new(), String::new(), message.clone()),
    };
    let error = CaseError::new_err(e.to_string());
    let attributes = [
        ("key", key.into_pyobject(py).unwrap().into_any().unbind()),
        (
            "value",
            value.into_pyobject(py).unwrap().into_any().unbind(),
        ),
        (
            "reason",
            reason.into_pyobject(py).unwrap().into_any().unbind(),
        ),
    ];
    with_attributes(py, error, &attributes)
}

/// `RunError` for a core run error, at `step` and `time` when the error does not say; a restart
/// refused for a changed case key and output this build cannot write are a `CaseError`.
pub(crate) fn run_error(py: Python<'_>, e: &CoreRunError, step: u64, time: f64) -> PyErr {
    if let CoreRunError::Incompatible(case) | CoreRunError::Unsupported(case) = e {
        return case_error(py, case);
    }
    let (step, time) = match e {
        CoreRunError::Solve { step, time, .. }
        | CoreRunError::NonFinite { step, time, .. }
        | CoreRunError::Runaway { step, time, .. } => (*step, *time),
        _ => (step, time),
    };
    let error = RunError::new_err(e.to_string());
    let attributes = [
        ("step", step.into_pyobject(py).unwrap().into_any().unbind()),
        ("time", time.into_pyobject(py).unwrap().into_any().unbind()),
        (
            "reason",
            e.to_string().into_pyobject(py).unwrap().into_any().unbind(),
        ),
    ];
    with_attributes(py, error, &attributes)
}
