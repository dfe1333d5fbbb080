//! `mps.StillWater`: the still-water measures of the validation (`mps_core::still_water`) of a
//! run's states, from a `Simulation` or the frames `mps.read_output` reads, so that a tank driven
//! from Python is scored by the code that scores the validation matrix.

use crate::case::PyCase;
use crate::operators::vectors_of;
use mps_core::still_water::{StillInputError, StillState, StillWater};
use mps_core::{with_simulation, DynSimulation};
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn value_error(e: StillInputError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A still-water run of a case, measured from its start: `StillWater(case, *, settled=1.0)`.
#[pyclass(name = "StillWater", module = "mps._mps")]
pub(crate) struct PyStillWater {
    inner: StillWater,
    dimension: usize,
}

impl PyStillWater {
    #[allow(clippy::too_many_arguments)]
    fn add_in<const D: usize>(
        &mut self,
        t: f64,
        positions: &PyReadonlyArray2<'_, f64>,
        velocities: &PyReadonlyArray2<'_, f64>,
        pressure: &PyReadonlyArray1<'_, f64>,
        number_density: &PyReadonlyArray1<'_, f64>,
        surface: &PyReadonlyArray1<'_, bool>,
    ) -> PyResult<()> {
        let position = vectors_of::<D>(positions, None, "positions")?;
        let velocity = vectors_of::<D>(velocities, None, "velocities")?;
        let (pressure, number_density, surface) = (
            pressure.as_array().to_vec(),
            number_density.as_array().to_vec(),
            surface.as_array().to_vec(),
        );
        let state = StillState {
            position: &position,
            velocity: &velocity,
            pressure: &pressure,
            number_density: &number_density,
            surface: &surface,
        };
        self.inner.checked_record(t, state).map_err(value_error)
    }
}

#[pymethods]
impl PyStillWater {
    /// The measure of a run of `case` from the case's start, its fluid on the lattice, with the
    /// case's spacing, density, gravity and lattice number density; the time series from time
    /// `settled` [s] on.
    #[new]
    #[pyo3(signature = (case, *, settled = 1.0))]
    fn new(case: &PyCase, settled: f64) -> PyResult<Self> {
        let sim = DynSimulation::from_case(&case.inner);
        let inner = with_simulation!(&sim, s => StillWater::of(s, settled)).map_err(value_error)?;
        Ok(PyStillWater {
            inner,
            dimension: case.inner.dimension(),
        })
    }

    /// Adds the state at time `t` [s]: every particle's `positions` and `velocities` float64
    /// (N, D), `pressure` and `number_density` float64 (N,) and `surface` bool (N,), in the
    /// start's order (a `Simulation`'s arrays, or a frame's).
    #[pyo3(signature = (t, positions, velocities, pressure, number_density, surface))]
    fn add(
        &mut self,
        t: f64,
        positions: PyReadonlyArray2<'_, f64>,
        velocities: PyReadonlyArray2<'_, f64>,
        pressure: PyReadonlyArray1<'_, f64>,
        number_density: PyReadonlyArray1<'_, f64>,
        surface: PyReadonlyArray1<'_, bool>,
    ) -> PyResult<()> {
        let (r, v, p, n, s) = (
            &positions,
            &velocities,
            &pressure,
            &number_density,
            &surface,
        );
        match self.dimension {
            2 => self.add_in::<2>(t, r, v, p, n, s),
            _ => self.add_in::<3>(t, r, v, p, n, s),
        }
    }

    /// The figures, as the validation matrix scores them; None before a state from `settled` on.
    /// A dict: `speed` (the fluid's largest speed [m/s]) and `speed_limit` (0.05 sqrt(g H)),
    /// `bottom_error` (the bottom row's time-mean pressure against ρgh, %), `bottom_noise` (its
    /// std over time, % of ρgh), `spatial_noise` (the time mean of the std over the inner fluid
    /// of p − ρg(y_surface − y), % of ρgh), `drift` (the mean over the lattice's columns of their
    /// highest fluid centre at the last state less at the start [l0]), `top_drift` (the highest
    /// fluid centre's [l0]) and `density_error` (the inner fluid's mean n*/n⁰ − 1 then, %).
    fn figures<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(f) = self.inner.figures() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("speed", f.speed)?;
        d.set_item("speed_limit", f.speed_limit)?;
        d.set_item("bottom_error", f.bottom_error)?;
        d.set_item("bottom_noise", f.bottom_noise)?;
        d.set_item("spatial_noise", f.spatial_noise)?;
        d.set_item("drift", f.drift)?;
        d.set_item("top_drift", f.top_drift)?;
        d.set_item("density_error", f.density_error)?;
        Ok(Some(d))
    }
}
