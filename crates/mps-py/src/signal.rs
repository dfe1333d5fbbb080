//! `mps.sensor_measures`, `mps.martin_moyce_errors` and `mps.spheric_gauge_error`: the
//! validation's wall-sensor measures of a pressure series (`mps_core::signal::SensorMeasures`),
//! its Martin & Moyce errors of a front and column-height series (`mps_core::martin_moyce`) and
//! its SPHERIC Test 2 error of a gauge series (`mps_core::spheric`), so that a series read from a
//! run's CSV or gathered from a `Simulation` is measured by the code that measures the validation
//! matrix.

use mps_core::martin_moyce::{Errors, WIDTH};
use mps_core::signal::SensorMeasures;
use mps_core::spheric::{checked_gauge_error, END};
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The measures of `pressure` [Pa] at `times` [s] for a column of `height` [m] of a fluid of
/// `density` [kg/m³] under `gravity` [m/s²], in units of ρgH and T = t·sqrt(g/H): a dict with
/// `fluctuation` and `plateau` (floats, NaN when the series misses their window) and `impact`
/// (T, or None) and `peak` ((T, p/ρgH), or None).
#[pyfunction]
#[pyo3(signature = (times, pressure, *, height, density, gravity))]
pub(crate) fn sensor_measures<'py>(
    py: Python<'py>,
    times: PyReadonlyArray1<'_, f64>,
    pressure: PyReadonlyArray1<'_, f64>,
    height: f64,
    density: f64,
    gravity: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (times, pressure) = (copy(&times), copy(&pressure));
    let m = SensorMeasures::checked(&times, &pressure, density, gravity, height)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let d = PyDict::new(py);
    d.set_item("fluctuation", m.fluctuation)?;
    d.set_item("plateau", m.plateau)?;
    d.set_item("impact", m.impact)?;
    d.set_item("peak", m.peak)?;
    Ok(d)
}

/// A copy of any float64 array (a column of a 2D array is not contiguous).
fn copy(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

/// The rows of a float64 (K, 2) array of points; `ValueError` naming `what` otherwise.
fn points(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<(f64, f64)>> {
    let shape = a.shape();
    if shape[1] != 2 {
        return Err(PyValueError::new_err(format!(
            "{what}: expected shape (K, 2), got ({}, {})",
            shape[0], shape[1]
        )));
    }
    Ok(a.as_array()
        .rows()
        .into_iter()
        .map(|r| (r[0], r[1]))
        .collect())
}

/// The Martin & Moyce errors in % of a run's `front` and `column_height` [m] at `times` [s] under
/// `gravity` [m/s²] for a column of `width` [m] (n² = 2; None: Martin & Moyce's 2.25 in), against the experiment's
/// `front_reference` (T, Z) and `height_reference` (τ, H), float64 (K, 2): a dict with the
/// front's `raw` and `shifted` errors and the `height` error, each NaN where the series stops
/// short of its window.
#[pyfunction]
#[pyo3(signature = (times, front, column_height, *, gravity, front_reference, height_reference, width = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn martin_moyce_errors<'py>(
    py: Python<'py>,
    times: PyReadonlyArray1<'_, f64>,
    front: PyReadonlyArray1<'_, f64>,
    column_height: PyReadonlyArray1<'_, f64>,
    gravity: f64,
    front_reference: PyReadonlyArray2<'_, f64>,
    height_reference: PyReadonlyArray2<'_, f64>,
    width: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let fronts = points(&front_reference, "front_reference")?;
    let heights = points(&height_reference, "height_reference")?;
    let (times, front, height) = (copy(&times), copy(&front), copy(&column_height));
    let e = Errors::checked_series(
        &times,
        &front,
        &height,
        gravity,
        width.unwrap_or(WIDTH),
        &fronts,
        &heights,
    )
    .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let d = PyDict::new(py);
    d.set_item("raw", e.raw)?;
    d.set_item("shifted", e.shifted)?;
    d.set_item("height", e.height)?;
    Ok(d)
}

/// The SPHERIC Test 2 error in % of a gauge's `heights` [m] (NaN: dry, read as 0) at `times` [s]
/// against the experiment's readings `reference` (t, h), float64 (K, 2): the mean over the
/// samples of |h − h_exp|, h_exp the first reading at or after each sample's time, divided by the
/// largest reading up to `end` [s] (None: the validation's 1.5 s).
#[pyfunction]
#[pyo3(signature = (times, heights, reference, *, end = None))]
pub(crate) fn spheric_gauge_error(
    times: PyReadonlyArray1<'_, f64>,
    heights: PyReadonlyArray1<'_, f64>,
    reference: PyReadonlyArray2<'_, f64>,
    end: Option<f64>,
) -> PyResult<f64> {
    let reference = points(&reference, "reference")?;
    checked_gauge_error(
        &copy(&times),
        &copy(&heights),
        &reference,
        end.unwrap_or(END),
    )
    .map_err(|e| PyValueError::new_err(e.to_string()))
}
