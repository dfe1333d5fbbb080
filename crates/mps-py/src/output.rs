//! Reading a run's output files through the core (`mps_core::io::read_series`, `read_vtu`); the
//! pure-Python `mps.read_output` builds on these.

use crate::case::PyCase;
use crate::operators::vectors_of;
use mps_core::io::{read_series, read_vtu, ReadError};
use mps_core::measures::FlowMeasures;
use mps_core::probes::pressures_at;
use mps_core::{with_simulation, DynSimulation, ParticleKind, Particles};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOSError, PyValueError};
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

/// The core's flow measures (`mps_core::measures::FlowMeasures`) of a frame of a run of `case`:
/// its positions and velocities float64 (N, D), kind codes int8, pressure and number density
/// float64 and surface flags bool (N,).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub(crate) fn frame_measures<'py>(
    py: Python<'py>,
    case: &PyCase,
    positions: PyReadonlyArray2<'_, f64>,
    velocities: PyReadonlyArray2<'_, f64>,
    kind: PyReadonlyArray1<'_, i8>,
    pressure: PyReadonlyArray1<'_, f64>,
    number_density: PyReadonlyArray1<'_, f64>,
    surface: PyReadonlyArray1<'_, bool>,
) -> PyResult<Bound<'py, PyDict>> {
    let case = &case.inner;
    let sim = DynSimulation::from_case(case);
    let n = with_simulation!(&sim, s => s.particles().len());
    let kinds = kinds_of(&kind, n)?;
    let scalars = scalars_of(n);
    scalars("pressure", pressure.len())?;
    scalars("number_density", number_density.len())?;
    scalars("surface", surface.len())?;
    let m = with_simulation!(&sim, s => {
        let state = Particles {
            position: vectors_of(&positions, Some(n), "positions")?,
            velocity: vectors_of(&velocities, Some(n), "velocities")?,
            pressure: pressure.as_array().to_vec(),
            number_density: number_density.as_array().to_vec(),
            kind: kinds,
            surface: surface.as_array().to_vec(),
        };
        FlowMeasures::of_state(&state, s.parameters(), case.tanks().first())
    });
    measures_dict(py, &m)
}

/// What a pressure probe at each of `points` (float64 (M, D)) reads in a frame of a run of
/// `case` [Pa], float64 (M,) (`mps_core::probes::pressures_at`): the frame's positions float64
/// (N, D), kind codes int8 and pressure float64 (N,).
#[pyfunction]
pub(crate) fn frame_pressure_at<'py>(
    py: Python<'py>,
    case: &PyCase,
    positions: PyReadonlyArray2<'_, f64>,
    kind: PyReadonlyArray1<'_, i8>,
    pressure: PyReadonlyArray1<'_, f64>,
    points: PyReadonlyArray2<'_, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let case = &case.inner;
    let n = kind.len();
    let kinds = kinds_of(&kind, n)?;
    scalars_of(n)("pressure", pressure.len())?;
    fn read<const D: usize>(
        positions: &PyReadonlyArray2<'_, f64>,
        kinds: Vec<ParticleKind>,
        pressure: &PyReadonlyArray1<'_, f64>,
        points: &PyReadonlyArray2<'_, f64>,
        spacing: f64,
    ) -> PyResult<Vec<f64>> {
        let mut state = Particles::new(
            vectors_of::<D>(positions, Some(kinds.len()), "positions")?,
            kinds,
        );
        state.pressure = pressure.as_array().to_vec();
        let points = vectors_of::<D>(points, None, "points")?;
        Ok(pressures_at(&state, &points, spacing))
    }
    let values = if case.dimension() == 2 {
        read::<2>(&positions, kinds, &pressure, &points, case.spacing())?
    } else {
        read::<3>(&positions, kinds, &pressure, &points, case.spacing())?
    };
    Ok(PyArray1::from_vec(py, values))
}

/// The particle kinds of int8 codes, `n` of them; `ValueError` for an unknown code or another
/// length.
fn kinds_of(kind: &PyReadonlyArray1<'_, i8>, n: usize) -> PyResult<Vec<ParticleKind>> {
    scalars_of(n)("kind", kind.len())?;
    kind.as_array()
        .iter()
        .map(|&c| {
            ParticleKind::from_code(i32::from(c))
                .ok_or_else(|| PyValueError::new_err(format!("kind: unknown code {c}")))
        })
        .collect()
}

/// A check that an array named `name` of length `len` has `n` entries (`ValueError` naming the
/// expected shape).
fn scalars_of(n: usize) -> impl Fn(&str, usize) -> PyResult<()> {
    move |name, len| {
        if len == n {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "{name}: expected shape ({n},), got ({len},)"
            )))
        }
    }
}

/// A `FlowMeasures` as a dict.
pub(crate) fn measures_dict<'py>(
    py: Python<'py>,
    m: &FlowMeasures,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("front", m.front)?;
    d.set_item("column_height", m.column_height)?;
    d.set_item("kinetic_energy", m.kinetic_energy)?;
    d.set_item("mechanical_energy", m.mechanical_energy)?;
    d.set_item("max_speed", m.max_speed)?;
    d.set_item("density_error_mean", m.density_error.mean)?;
    d.set_item("density_error_max", m.density_error.max)?;
    d.set_item("floor_pressure_noise", m.floor_pressure_noise)?;
    Ok(d)
}
