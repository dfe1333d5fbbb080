//! Reading a run's output files through the core (`mps_core::io::read_series`, `read_vtu`); the
//! pure-Python `mps.read_output` builds on these.

use crate::case::PyCase;
use crate::operators::vectors_of;
use crate::simulation::named_vectors;
use mps_core::case::Case;
use mps_core::forces::force_readings;
use mps_core::io::{read_series, read_vtu, ReadError};
use mps_core::measures::FlowMeasures;
use mps_core::probes::{gauge_readings, pressures_at};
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
    let spacing = case.inner.spacing();
    let values = match frame_state(&case.inner, &positions, &kind, Some(&pressure))? {
        FrameState::Two(s) => pressures_at(&s, &vectors_of(&points, None, "points")?, spacing),
        FrameState::Three(s) => pressures_at(&s, &vectors_of(&points, None, "points")?, spacing),
    };
    Ok(PyArray1::from_vec(py, values))
}

/// What the wave gauges of `case` read in a frame of a run of it [m], in the case's order
/// (`mps_core::probes::gauge_readings`): the frame's positions float64 (N, D) and kind codes int8
/// (N,).
#[pyfunction]
pub(crate) fn frame_gauges(
    case: &PyCase,
    positions: PyReadonlyArray2<'_, f64>,
    kind: PyReadonlyArray1<'_, i8>,
) -> PyResult<Vec<f64>> {
    let case = &case.inner;
    let (gauges, spacing) = (case.gauges(), case.spacing());
    Ok(match frame_state(case, &positions, &kind, None)? {
        FrameState::Two(s) => gauge_readings(&s, gauges, spacing),
        FrameState::Three(s) => gauge_readings(&s, gauges, spacing),
    })
}

/// What the force probes of `case` read in a frame of a run of it [N; N per metre of depth in
/// 2D], by name, each a float64 (D,) array (`mps_core::forces::force_readings`): the frame's
/// positions float64 (N, D), kind codes int8 and pressure float64 (N,).
#[pyfunction]
pub(crate) fn frame_forces<'py>(
    py: Python<'py>,
    case: &PyCase,
    positions: PyReadonlyArray2<'_, f64>,
    kind: PyReadonlyArray1<'_, i8>,
    pressure: PyReadonlyArray1<'_, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let case = &case.inner;
    let (forces, spacing) = (case.forces(), case.spacing());
    let values = match frame_state(case, &positions, &kind, Some(&pressure))? {
        FrameState::Two(s) => force_readings(&s, forces, spacing),
        FrameState::Three(s) => force_readings(&s, forces, spacing),
    };
    named_vectors(py, forces, case.dimension(), values)
}

/// A frame's particles as the core's state, in the case's dimension.
enum FrameState {
    Two(Particles<2>),
    Three(Particles<3>),
}

/// The state of a frame of a run of `case` (velocities, number densities and surface flags
/// zero, and the pressure where not given): its positions float64 (N, D), kind codes int8 and
/// pressure float64 (N,).
fn frame_state(
    case: &Case,
    positions: &PyReadonlyArray2<'_, f64>,
    kind: &PyReadonlyArray1<'_, i8>,
    pressure: Option<&PyReadonlyArray1<'_, f64>>,
) -> PyResult<FrameState> {
    let n = kind.len();
    let kinds = kinds_of(kind, n)?;
    let pressure = match pressure {
        Some(p) => {
            scalars_of(n)("pressure", p.len())?;
            p.as_array().to_vec()
        }
        None => vec![0.0; n],
    };
    fn state<const D: usize>(
        positions: &PyReadonlyArray2<'_, f64>,
        kinds: Vec<ParticleKind>,
        pressure: Vec<f64>,
    ) -> PyResult<Particles<D>> {
        let position = vectors_of::<D>(positions, Some(kinds.len()), "positions")?;
        let mut state = Particles::new(position, kinds);
        state.pressure = pressure;
        Ok(state)
    }
    Ok(if case.dimension() == 2 {
        FrameState::Two(state(positions, kinds, pressure)?)
    } else {
        FrameState::Three(state(positions, kinds, pressure)?)
    })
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
    d.set_item("enclosed_surface", m.enclosed_surface)?;
    d.set_item("enclosed_zero_pressure", m.enclosed_zero_pressure)?;
    Ok(d)
}
