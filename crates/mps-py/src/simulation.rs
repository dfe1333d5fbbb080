//! `mps.Simulation`: a running simulation on its own thread pool, stepped by the core's run loop.

use crate::case::PyCase;
use crate::errors::run_error;
use crate::operators::{array_of, vectors_of};
use crate::output::measures_dict;
use crate::progress::Progress;
use mps_core::case::Case;
use mps_core::checkpoint::{Checkpoint, OutputState};
use mps_core::forces::{force_readings, ForceProbe};
use mps_core::io::{CaseOutput, RunRecord};
use mps_core::measures::FlowMeasures;
use mps_core::probes::{gauge_readings, pressures_at, probe_readings};
use mps_core::run::{Observer, RunControl, StopReason};
use mps_core::scheme::StepReport;
use mps_core::{with_simulation, DynSimulation, RunError, Simulation};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike2, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, RecvTimeoutError, SyncSender};
use std::sync::Mutex;
use std::time::Duration;

/// A simulation of a case (`Simulation(case, threads=None)`).
#[pyclass(name = "Simulation", module = "mps._mps", unsendable)]
pub(crate) struct PySimulation {
    case: Case,
    inner: DynSimulation,
    pool: rayon::ThreadPool,
    last: Option<StepReport>,
}

/// Asks the Python thread to call the callback every `every` steps, and waits for it: the
/// callback runs on the thread that called `run` (where Python objects belong), between two steps.
struct Callback {
    every: Option<u64>,
    requests: SyncSender<(u64, f64)>,
    replies: Receiver<()>,
    last: Option<StepReport>,
}

impl<const D: usize> Observer<D> for Callback {
    fn after_step(&mut self, sim: &Simulation<D>, report: &StepReport) -> Result<(), RunError> {
        self.last = Some(*report);
        if self
            .every
            .is_some_and(|every| sim.step_count().is_multiple_of(every))
            && self.requests.send((sim.step_count(), sim.time())).is_ok()
        {
            // The Python thread replies once the callback has returned (or raised, which sets
            // the stop flag before the reply).
            let _ = self.replies.recv();
        }
        Ok(())
    }
}

fn report_dict<'py>(py: Python<'py>, r: &StepReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("dt", r.dt)?;
    d.set_item("iterations", r.solve.iterations)?;
    d.set_item("residual", r.solve.relative_residual)?;
    d.set_item("unknowns", r.unknowns)?;
    d.set_item("new_ghosts", r.new_ghosts)?;
    Ok(d)
}

impl PySimulation {
    fn time_and_step(&self) -> (f64, u64) {
        with_simulation!(&self.inner, s => (s.time(), s.step_count()))
    }
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (case, threads = None))]
    fn new(py: Python<'_>, case: &PyCase, threads: Option<usize>) -> PyResult<Self> {
        let pool = thread_pool(threads)?;
        let case = case.inner.clone();
        let inner = pool.install(|| DynSimulation::from_case(&case));
        let courant = with_simulation!(&inner, s => s.courant_warning());
        for warning in case.geometry_warnings().into_iter().chain(courant) {
            user_warning(py, warning)?;
        }
        Ok(PySimulation {
            case,
            inner,
            pool,
            last: None,
        })
    }

    /// The simulation of `case` continued from the checkpoint file at `path` (written by
    /// `save_checkpoint` or a run's output); `case` may differ from the checkpointed case only in
    /// `time.end` (else `CaseError` naming the key). Stepping on is bitwise the uninterrupted run.
    #[staticmethod]
    #[pyo3(signature = (case, path, threads = None))]
    fn load_checkpoint(
        py: Python<'_>,
        case: &PyCase,
        path: std::path::PathBuf,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        let pool = thread_pool(threads)?;
        let case = case.inner.clone();
        let resumed = Checkpoint::read(&path).and_then(|saved| {
            saved.check_case(&case).map_err(RunError::Incompatible)?;
            pool.install(|| DynSimulation::resume(&case, &saved))
        });
        let inner = resumed.map_err(|e| run_error(py, &e, 0, 0.0))?;
        Ok(PySimulation {
            case,
            inner,
            pool,
            last: None,
        })
    }

    /// Writes the whole state to a checkpoint file at `path` (a temporary file renamed into
    /// place), from which `Simulation.load_checkpoint` continues.
    fn save_checkpoint(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let (time, step) = self.time_and_step();
        let saved = with_simulation!(&self.inner, s => Checkpoint::of(s, &self.case, OutputState::default()));
        saved
            .write(&path)
            .map_err(|e| run_error(py, &e, step, time))
    }

    /// Takes one step; raises `RunError` if it fails.
    fn step<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (time, step) = self.time_and_step();
        let (inner, pool) = (&mut self.inner, &self.pool);
        let result = py.detach(|| pool.install(|| with_simulation!(inner, s => s.step())));
        let report = result.map_err(|e| run_error(py, &e, step + 1, time))?;
        self.last = Some(report);
        report_dict(py, &report)
    }

    /// Runs to the case's end time, or to `until` [s], or for `steps` more steps (showing progress on
    /// stderr if `progress`, by default when stderr is a terminal), with the runaway
    /// guard (unless `keep_going`), calling `callback(step, time)` every `every` steps (on this
    /// thread, between two steps; the simulation is busy meanwhile, so reading its state there
    /// raises `RuntimeError`: run in chunks, `run(steps=k)`, to measure as it goes) and writing
    /// the case's output files when `output` is true (into a folder holding no other run's files,
    /// unless `overwrite`: then those are removed first; with `restart` the run in that folder
    /// continues from its newest checkpoint, replacing this simulation's state, and what it wrote
    /// after that checkpoint is dropped). Returns why it stopped: `"finished"`,
    /// `"limit"` or `"interrupted"`. Ctrl-C stops it after the step in progress with
    /// `KeyboardInterrupt`; an exception in the callback propagates the same way; the simulation
    /// stays at its last completed step.
    #[pyo3(signature = (until = None, steps = None, every = 1, callback = None, output = false, progress = None, keep_going = false, overwrite = false, restart = false))]
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        py: Python<'_>,
        until: Option<f64>,
        steps: Option<u64>,
        every: u64,
        callback: Option<Py<PyAny>>,
        output: bool,
        progress: Option<bool>,
        keep_going: bool,
        overwrite: bool,
        restart: bool,
    ) -> PyResult<&'static str> {
        use std::io::IsTerminal;
        let mut progress =
            (progress.unwrap_or_else(|| std::io::stderr().is_terminal())).then(Progress::new);
        if every == 0 {
            return Err(PyValueError::new_err("every must be at least 1"));
        }
        if until.is_some_and(f64::is_nan) {
            return Err(PyValueError::new_err("until = nan: must be a time [s]"));
        }
        if restart && (overwrite || !output) {
            return Err(PyValueError::new_err(
                "restart needs output=True and excludes overwrite=True",
            ));
        }
        let (time, step) = self.time_and_step();
        let folder = &self.case.output_folder();
        let mut files = match (output, restart) {
            (false, _) => None,
            (true, false) => Some(
                CaseOutput::create(&self.case, folder, overwrite)
                    .map_err(|e| run_error(py, &e, step, time))?,
            ),
            (true, true) => {
                let (case, pool) = (&self.case, &self.pool);
                let resumed = CaseOutput::resume(case, folder).and_then(|(files, saved)| {
                    Ok((files, pool.install(|| DynSimulation::resume(case, &saved))?))
                });
                let (files, inner) = resumed.map_err(|e| run_error(py, &e, step, time))?;
                self.inner = inner;
                Some(files)
            }
        };
        if files.is_some() && until.is_none() {
            for warning in self.case.snapshot_warnings() {
                user_warning(py, warning)?;
            }
        }
        let step = self.time_and_step().1;
        let stop = AtomicBool::new(false);
        let error: Mutex<Option<PyErr>> = Mutex::new(None);
        let (requests, calls) = sync_channel::<(u64, f64)>(0);
        let (reply, replies) = sync_channel::<()>(0);
        let mut observer = Callback {
            every: callback.as_ref().map(|_| every),
            requests,
            replies,
            last: None,
        };
        let control = RunControl {
            max_steps: steps.map(|n| step + n),
            until,
            stop: Some(&stop),
            keep_going,
        };
        let (inner, pool) = (&mut self.inner, &self.pool);
        let done = AtomicBool::new(false);
        let clock = std::time::Instant::now();
        let keep = |e: PyErr| {
            error.lock().expect("error slot").get_or_insert(e);
            stop.store(true, Ordering::Relaxed);
        };
        // The run goes on a thread of its own while this one, holding no GIL but between callback
        // calls, looks for signals (Python runs its signal handlers on the main thread only) and
        // calls the callback when the run asks.
        let outcome: Result<StopReason, RunError> = py.detach(|| {
            let calls = calls; // moved in: a receiver is used by one thread only
            std::thread::scope(|scope| {
                let worker = scope.spawn(|| {
                    let outcome = pool.install(|| {
                        with_simulation!(inner, s => {
                            let mut observers: Vec<&mut dyn Observer<_>> = match files.as_mut() {
                                Some(f) => f.observers(),
                                None => Vec::new(),
                            };
                            observers.push(&mut observer);
                            if let Some(p) = progress.as_mut() {
                                observers.push(p);
                            }
                            mps_core::run::run(s, &mut observers, &control)
                        })
                    });
                    done.store(true, Ordering::Release);
                    outcome
                });
                while !done.load(Ordering::Acquire) {
                    match calls.recv_timeout(Duration::from_millis(20)) {
                        Ok((step, time)) => {
                            let called = Python::attach(|py| match &callback {
                                Some(f) => f.call1(py, (step, time)).map(|_| ()),
                                None => Ok(()),
                            });
                            if let Err(e) = called {
                                keep(e);
                            }
                            let _ = reply.send(());
                        }
                        Err(RecvTimeoutError::Timeout) => {}
                        Err(RecvTimeoutError::Disconnected) => break,
                    }
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        keep(e);
                    }
                }
                worker.join().expect("the run thread panicked")
            })
        });
        self.last = observer.last.or(self.last);
        if output {
            let wall = clock.elapsed().as_secs_f64();
            let record = with_simulation!(&self.inner, s => match &outcome {
                Ok(reason) => RunRecord::of(&self.case, s, step, reason.name(), reason.describe(), wall),
                Err(e) => RunRecord::of(&self.case, s, step, "failed", &e.to_string(), wall),
            });
            let (time, step) = self.time_and_step();
            record
                .write(self.case.output_folder(), self.case.name())
                .map_err(|e| run_error(py, &e, step, time))?;
        }
        if let Some(e) = error.into_inner().expect("error slot") {
            return Err(e);
        }
        let (time, step) = self.time_and_step();
        outcome
            .map(StopReason::name)
            .map_err(|e| run_error(py, &e, step, time))
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.time_and_step().0
    }

    /// Steps taken.
    #[getter]
    fn step_count(&self) -> u64 {
        self.time_and_step().1
    }

    /// Whether the end time is reached.
    #[getter]
    fn finished(&self) -> bool {
        with_simulation!(&self.inner, s => s.finished())
    }

    /// The case.
    #[getter]
    fn case(&self) -> PyCase {
        PyCase {
            inner: self.case.clone(),
        }
    }

    /// The last step's report (`dt`, `iterations`, `residual`, `unknowns`, `new_ghosts`), or None.
    #[getter]
    fn last_step<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.last.as_ref().map(|r| report_dict(py, r)).transpose()
    }

    /// Totals: steps, CG iterations (total, max, mean), ghosts, and wall time per stage [s].
    #[getter]
    fn statistics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (statistics, profile) =
            with_simulation!(&self.inner, s => (s.statistics(), *s.profile()));
        let d = PyDict::new(py);
        d.set_item("steps", statistics.steps)?;
        d.set_item("total_iterations", statistics.total_iterations)?;
        d.set_item("max_iterations", statistics.max_iterations)?;
        d.set_item("mean_iterations", statistics.mean_iterations())?;
        d.set_item("ghosts", statistics.ghosts)?;
        let stages = PyDict::new(py);
        for stage in mps_core::scheme::Stage::ALL {
            stages.set_item(stage.name(), profile.seconds(stage))?;
        }
        d.set_item("stages", stages)?;
        Ok(d)
    }

    /// Positions [m], float64 (N, D), a copy.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        with_simulation!(&self.inner, s => array_of(py, &s.particles().position))
    }

    /// Sets the positions from float64 (N, D) (walls and dummies must keep theirs); the next step
    /// is that of a simulation built from this state.
    #[setter]
    fn set_positions(&mut self, positions: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        with_simulation!(&mut self.inner, s => {
            let v = vectors_of(&positions, Some(s.particles().len()), "positions")?;
            s.set_positions(&v).map_err(|e| PyValueError::new_err(e.to_string()))
        })
    }

    /// Sets the velocities from float64 (N, D) (walls and dummies must keep theirs, 0).
    #[setter]
    fn set_velocities(&mut self, velocities: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        with_simulation!(&mut self.inner, s => {
            let v = vectors_of(&velocities, Some(s.particles().len()), "velocities")?;
            s.set_velocities(&v).map_err(|e| PyValueError::new_err(e.to_string()))
        })
    }

    /// The core's flow measures of the current state (`mps_core::measures::FlowMeasures`):
    /// `front` and `column_height` [m] at the first tank's lower-x wall, `kinetic_energy` and
    /// `mechanical_energy` [J, per metre of depth in 2D], `max_speed` [m/s], and
    /// `density_error_mean` / `density_error_max` (|n* − n⁰|/n⁰ over inner fluid), and
    /// `floor_pressure_noise` [Pa] (the particle-to-particle pressure noise of the two fluid rows
    /// above the first tank's floor), and `enclosed_surface` / `enclosed_zero_pressure` (the
    /// shares of the fluid flagged free surface, and at p = 0, though fluid surrounds them).
    fn measures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = with_simulation!(&self.inner, s => FlowMeasures::of(s, self.case.tanks().first()));
        measures_dict(py, &m)
    }

    /// What the case's pressure probes read now [Pa], by name in the case's order: the values a
    /// row of `<case>_pressure.csv` holds at this state.
    fn probes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (case, spacing) = (&self.case, self.case.spacing());
        let values = self.pool.install(|| {
            with_simulation!(&self.inner, s => probe_readings(s.particles(), case.probes(), spacing))
        });
        let names = case.probes().iter().map(|p| p.name.as_str());
        named(py, names, values)
    }

    /// What the case's wave gauges read now [m], by name in the case's order: the values a row of
    /// `<case>_gauges.csv` holds at this state.
    fn gauges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (case, spacing) = (&self.case, self.case.spacing());
        let values = self.pool.install(|| {
            with_simulation!(&self.inner, s => gauge_readings(s.particles(), case.gauges(), spacing))
        });
        let names = case.gauges().iter().map(|g| g.name.as_str());
        named(py, names, values)
    }

    /// What the case's force probes read now [N; N per metre of depth in 2D], by name in the
    /// case's order, each a float64 (D,) array: the values a row of `<case>_forces.csv` holds at
    /// this state (`mps_core::forces`).
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (case, spacing) = (&self.case, self.case.spacing());
        let values = self.pool.install(|| {
            with_simulation!(&self.inner, s => force_readings(s.particles(), case.forces(), spacing))
        });
        named_vectors(py, case.forces(), case.dimension(), values)
    }

    /// What a pressure probe at each of `points` ((M, D), an array or nested lists) reads now
    /// [Pa], float64 (M,): the kernel-weighted mean of the fluid and wall pressures within 2.1 l0
    /// of the point, NaN where none is (`mps_core::probes::probe_pressure`).
    fn pressure_at<'py>(
        &self,
        py: Python<'py>,
        points: PyArrayLike2<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let spacing = self.case.spacing();
        let values = with_simulation!(&self.inner, s => {
            let points = vectors_of(&points, None, "points")?;
            self.pool.install(|| pressures_at(s.particles(), &points, spacing))
        });
        Ok(PyArray1::from_vec(py, values))
    }

    /// Velocities [m/s], float64 (N, D), a copy.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        with_simulation!(&self.inner, s => array_of(py, &s.particles().velocity))
    }

    /// Pressure [Pa], float64 (N,), a copy.
    #[getter]
    fn pressure<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        with_simulation!(&self.inner, s => PyArray1::from_slice(py, &s.particles().pressure))
    }

    /// Number density n* of the last step, float64 (N,), a copy.
    #[getter]
    fn number_density<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        with_simulation!(&self.inner, s => PyArray1::from_slice(py, &s.particles().number_density))
    }

    /// Kind codes, int8 (N,): 0 fluid, 2 wall, 3 dummy, −1 ghost.
    #[getter]
    fn kind<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i8>> {
        with_simulation!(&self.inner, s => {
            let codes: Vec<i8> = s.particles().kind.iter().map(|k| k.code() as i8).collect();
            PyArray1::from_vec(py, codes)
        })
    }

    /// Free-surface flags of the last step, bool (N,).
    #[getter]
    fn surface<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        with_simulation!(&self.inner, s => PyArray1::from_slice(py, &s.particles().surface))
    }

    /// Persistent particle ids, uint32 (N,) (the index: particles are never reordered).
    #[getter]
    fn id<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        let n = with_simulation!(&self.inner, s => s.particles().len());
        PyArray1::from_vec(py, (0..n as u32).collect())
    }

    fn __repr__(&self) -> String {
        let (time, step) = self.time_and_step();
        format!(
            "Simulation(case={:?}, time={time}, step_count={step})",
            self.case.name()
        )
    }
}

/// `values` by `names`, in their order.
fn named<'py, 'a>(
    py: Python<'py>,
    names: impl Iterator<Item = &'a str>,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, value) in names.zip(values) {
        d.set_item(name, value)?;
    }
    Ok(d)
}

/// `{name: float64 (D,) array}` of force probes and their readings, `D` values per probe.
pub(crate) fn named_vectors<'py>(
    py: Python<'py>,
    forces: &[ForceProbe],
    dimension: usize,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (force, value) in forces.iter().zip(values.chunks(dimension)) {
        d.set_item(&force.name, PyArray1::from_slice(py, value))?;
    }
    Ok(d)
}

/// The core's pool of `threads` threads (None: one per core); its refusals as `ValueError`.
fn thread_pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    mps_core::run::thread_pool(threads).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Issues `text` as a Python `UserWarning`.
fn user_warning(py: Python<'_>, text: String) -> PyResult<()> {
    let message = std::ffi::CString::new(text).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    PyErr::warn(py, &category, &message, 1)
}
