//! Reading a run's output files through the core (`mps_core::io::read_series`, `read_vtu`); the
//! pure-Python `mps.read_output` builds on these.

use mps_core::io::{read_series, read_vtu, ReadError};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

fn os_error(e: ReadError) -> PyErr {
    PyOSError::new_err(e.to_string())
}

/// The frames a `.pvd` series lists: `[(time, path), ...]`, paths resolved against its folder.
#[pyfunction]
pub(crate) fn read_pvd(path: PathBuf) -> PyResult<Vec<(f64, PathBuf)>> {
    read_series(&path).map_err(os_error)
}

/// The point arrays of a `.vtu` frame by name: `position` float64 (N, 3) (z = 0 in 2D), vectors
/// float64 (N, 3), scalars float64 (N,), bitwise the values written.
#[pyfunction]
pub(crate) fn read_frame<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let arrays = read_vtu(&path).map_err(os_error)?;
    let out = PyDict::new(py);
    for a in arrays {
        let points = a.values.len() / a.components.max(1);
        let values = PyArray1::from_vec(py, a.values);
        if a.components == 1 {
            out.set_item(a.name, values)?;
        } else {
            out.set_item(a.name, values.reshape([points, a.components])?)?;
        }
    }
    Ok(out)
}
