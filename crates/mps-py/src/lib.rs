//! `mps._mps`: the Python module of the MPS toolbox, a thin adapter over `mps-core` (no formula,
//! default or check of its own). `python/mps/` re-exports it as `mps`.

mod case;
mod drop;
mod errors;
mod operators;
mod output;
mod progress;
mod signal;
mod simulation;
mod still_water;

use pyo3::prelude::*;

/// The compiled module.
#[pymodule]
fn _mps(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<case::PyCase>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<operators::PyOperators>()?;
    m.add_class::<drop::PyEllipticalDrop>()?;
    m.add_class::<still_water::PyStillWater>()?;
    m.add_function(wrap_pyfunction!(drop::elliptical_drop_exact, m)?)?;
    m.add_function(wrap_pyfunction!(output::read_pvd, m)?)?;
    m.add_function(wrap_pyfunction!(output::read_frame, m)?)?;
    m.add_function(wrap_pyfunction!(output::frame_measures, m)?)?;
    m.add_function(wrap_pyfunction!(output::frame_pressure_at, m)?)?;
    m.add_function(wrap_pyfunction!(output::frame_gauges, m)?)?;
    m.add_function(wrap_pyfunction!(output::frame_forces, m)?)?;
    m.add_function(wrap_pyfunction!(signal::sensor_measures, m)?)?;
    m.add_function(wrap_pyfunction!(signal::martin_moyce_errors, m)?)?;
    m.add_function(wrap_pyfunction!(signal::spheric_gauge_error, m)?)?;
    m.add_function(wrap_pyfunction!(case::option_sets, m)?)?;
    m.add_function(wrap_pyfunction!(case::option_set, m)?)?;
    m.add_function(wrap_pyfunction!(case::option_set_summary, m)?)?;
    Ok(())
}
