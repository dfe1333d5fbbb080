//! The frames of a run in every format its case asks for ([`FrameFormat`]), and the frame rule
//! of a run ([`FrameOutput`]).

use super::pvd::Series;
use super::write_vtu;
use crate::case::{Case, FrameFormat};
use crate::error::{CaseError, RunError};
use crate::particles::Particles;
use crate::run::{Observer, StopReason};
use crate::scheme::StepReport;
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Whether this build writes HDF5 (the cargo feature `hdf5` of mps-core).
pub const HDF5_AVAILABLE: bool = cfg!(feature = "hdf5");

/// The refusal of `hdf5` output by a build without it.
fn hdf5_unavailable(case: &Case) -> RunError {
    let names: Vec<_> = (case.output_formats.iter())
        .map(|f| format!("\"{}\"", f.name()))
        .collect();
    RunError::Unsupported(CaseError::Invalid {
        key: "output.formats".into(),
        value: format!("[{}]", names.join(", ")),
        reason: "this build writes no HDF5 (mps-core was built without its cargo feature \
                 `hdf5`; the Python package reads HDF5 through h5py but writes only VTU): \
                 use [\"vtu\"]"
            .into(),
    })
}

#[cfg(feature = "hdf5")]
fn write_hdf5_frame<const D: usize>(
    path: &Path,
    index: usize,
    sim: (&Particles<D>, f64, u64),
    case: &Case,
) -> Result<(), RunError> {
    let (particles, time, step) = sim;
    super::write_h5part_frame(path, index, step, time, particles, &case.output_fields).map_err(
        |cause| RunError::Output {
            path: path.to_owned(),
            cause,
        },
    )
}

#[cfg(not(feature = "hdf5"))]
fn write_hdf5_frame<const D: usize>(
    _path: &Path,
    _index: usize,
    _sim: (&Particles<D>, f64, u64),
    case: &Case,
) -> Result<(), RunError> {
    Err(hdf5_unavailable(case))
}

/// Writes frames `<folder>/<name>_<NNNNNN>.vtu` and/or `.h5` and keeps the series files
/// (`<folder>/<name>.pvd`, `<folder>/<name>.h5part`) valid after each.
#[derive(Debug)]
pub struct FrameWriter {
    folder: PathBuf,
    case: Case,
    series: Series,
}

impl FrameWriter {
    /// Refuses formats this build cannot write (HDF5 without the feature) or an empty list
    /// ([`RunError::Unsupported`]), before anything is written.
    pub fn check_formats(case: &Case) -> Result<(), RunError> {
        if case.output_formats.is_empty() {
            return Err(RunError::Unsupported(CaseError::Invalid {
                key: "output.formats".into(),
                value: "[]".into(),
                reason: "at least one frame format is needed".into(),
            }));
        }
        if case.output_formats.contains(&FrameFormat::Hdf5) && !HDF5_AVAILABLE {
            return Err(hdf5_unavailable(case));
        }
        Ok(())
    }

    /// Creates the folder (and parents) for a new series of `case`'s frames; a case asking for
    /// HDF5 from a build without it is refused ([`RunError::Unsupported`]).
    pub fn create(folder: &Path, case: &Case) -> Result<Self, RunError> {
        FrameWriter::check_formats(case)?;
        std::fs::create_dir_all(folder).map_err(|cause| RunError::Output {
            path: folder.to_owned(),
            cause,
        })?;
        Ok(FrameWriter {
            folder: folder.to_owned(),
            case: case.clone(),
            series: Series::default(),
        })
    }

    /// Continues the series of a checkpointed run: `frames` are the frames it had listed; every
    /// later frame file of the series and a diagnostic frame are removed, and the series files
    /// are rewritten to list `frames`.
    pub fn resume(folder: &Path, case: &Case, frames: &[(f64, String)]) -> Result<Self, RunError> {
        let mut writer = FrameWriter::create(folder, case)?;
        let io = |cause| RunError::Output {
            path: folder.to_owned(),
            cause,
        };
        let listed: std::collections::HashSet<&str> = frames.iter().map(|f| f.1.as_str()).collect();
        let prefix = format!("{}_", case.name);
        for entry in std::fs::read_dir(folder).map_err(io)? {
            let entry = entry.map_err(io)?;
            let file = entry.file_name().to_string_lossy().into_owned();
            let stem = [".vtu", ".h5"]
                .into_iter()
                .find_map(|suffix| file.strip_suffix(suffix));
            let frame = stem.is_some_and(|stem| {
                stem.strip_prefix(&prefix).is_some_and(|k| {
                    (k == "failed" || k.bytes().all(|b| b.is_ascii_digit()))
                        && !listed.contains(stem)
                })
            });
            if frame {
                let path = entry.path();
                std::fs::remove_file(&path).map_err(|cause| RunError::Output { path, cause })?;
            }
        }
        writer.series = Series::from_frames(frames.to_vec());
        writer.write_series()?;
        Ok(writer)
    }

    /// The series written so far.
    pub fn series(&self) -> &Series {
        &self.series
    }

    /// Number of frames written.
    pub fn frames(&self) -> usize {
        self.series.len()
    }

    /// The series file of `format`: `<name>.pvd` or `<name>.h5part`.
    pub fn series_path_of(&self, format: FrameFormat) -> PathBuf {
        let extension = match format {
            FrameFormat::Vtu => "pvd",
            FrameFormat::Hdf5 => "h5part",
        };
        self.folder.join(format!("{}.{extension}", self.case.name))
    }

    /// The series file of the first format the case lists.
    pub fn series_path(&self) -> PathBuf {
        self.series_path_of(self.case.output_formats[0])
    }

    /// Rewrites the series file of every format.
    fn write_series(&self) -> Result<(), RunError> {
        for &format in &self.case.output_formats {
            let path = self.series_path_of(format);
            let written = match format {
                FrameFormat::Vtu => self.series.write(&path),
                #[cfg(feature = "hdf5")]
                FrameFormat::Hdf5 => {
                    super::write_h5part_index(&path, &self.case, self.series.frames())
                }
                #[cfg(not(feature = "hdf5"))]
                FrameFormat::Hdf5 => return Err(hdf5_unavailable(&self.case)),
            };
            written.map_err(|cause| RunError::Output { path, cause })?;
        }
        Ok(())
    }

    /// Writes `particles` as frame `index` to `<folder>/<stem>.<format>` in every format; returns
    /// the file of the first.
    fn write_files<const D: usize>(
        &self,
        stem: &str,
        index: usize,
        sim: (&Particles<D>, f64, u64),
    ) -> Result<PathBuf, RunError> {
        let mut first = None;
        for &format in &self.case.output_formats {
            let path = match format {
                FrameFormat::Vtu => {
                    let path = self.folder.join(format!("{stem}.vtu"));
                    write_vtu(&path, sim.0, &self.case.output_fields).map_err(|cause| {
                        RunError::Output {
                            path: path.clone(),
                            cause,
                        }
                    })?;
                    path
                }
                FrameFormat::Hdf5 => {
                    let path = self.folder.join(format!("{stem}.h5"));
                    write_hdf5_frame(&path, index, sim, &self.case)?;
                    path
                }
            };
            first.get_or_insert(path);
        }
        Ok(first.unwrap_or_else(|| self.folder.join(stem)))
    }

    /// Writes the state of a failed run to `<folder>/<name>_failed.vtu` / `.h5`, a diagnostic
    /// frame that the series do not list.
    pub fn write_diagnostic<const D: usize>(
        &self,
        particles: &Particles<D>,
        time: f64,
        step: u64,
    ) -> Result<PathBuf, RunError> {
        let stem = format!("{}_failed", self.case.name);
        self.write_files(&stem, 0, (particles, time, step))
    }

    /// Writes one frame at `time` (simulation step `step`) and rewrites the series files.
    pub fn write<const D: usize>(
        &mut self,
        particles: &Particles<D>,
        time: f64,
        step: u64,
    ) -> Result<PathBuf, RunError> {
        let index = self.series.len();
        let stem = format!("{}_{index:06}", self.case.name);
        let path = self.write_files(&stem, index, (particles, time, step))?;
        self.series.push(time, stem);
        self.write_series()?;
        Ok(path)
    }
}

/// The frames [`FrameOutput`] writes over a run of `steps` steps from the start, every
/// `interval` steps: the initial state, each multiple of `interval`, and the final state.
pub fn frame_count(steps: u64, interval: u64) -> u64 {
    let interval = interval.max(1);
    1 + steps / interval + u64::from(!steps.is_multiple_of(interval))
}

/// The frame rule of a run as an [`Observer`]: the initial state, every `interval` steps, and the
/// final state; on failure a diagnostic frame ([`FrameWriter::write_diagnostic`]).
#[derive(Debug)]
pub struct FrameOutput {
    writer: FrameWriter,
    interval: u64,
    last_frame_step: Option<u64>,
    resumed: bool,
    seconds: f64,
    diagnostic: Option<PathBuf>,
}

impl FrameOutput {
    /// Frames of `writer` every `interval` (≥ 1) steps.
    pub fn new(writer: FrameWriter, interval: u64) -> Self {
        FrameOutput {
            writer,
            interval: interval.max(1),
            last_frame_step: None,
            resumed: false,
            seconds: 0.0,
            diagnostic: None,
        }
    }

    /// The frame rule continuing a checkpointed run whose last frame was at `last_frame_step`:
    /// no initial frame (the run's state at the start is already written or is not a frame step).
    pub fn resume(writer: FrameWriter, interval: u64, last_frame_step: Option<u64>) -> Self {
        FrameOutput {
            last_frame_step,
            resumed: true,
            ..FrameOutput::new(writer, interval)
        }
    }

    /// The step of the last frame written.
    pub fn last_frame_step(&self) -> Option<u64> {
        self.last_frame_step
    }

    /// The writer (frames written, the series path).
    pub fn writer(&self) -> &FrameWriter {
        &self.writer
    }

    /// Wall time spent writing \[s\].
    pub fn seconds(&self) -> f64 {
        self.seconds
    }

    /// The diagnostic frame of a failed run, once written.
    pub fn diagnostic(&self) -> Option<&Path> {
        self.diagnostic.as_deref()
    }

    fn frame<const D: usize>(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        let clock = Instant::now();
        let written = self
            .writer
            .write(sim.particles(), sim.time(), sim.step_count());
        self.seconds += clock.elapsed().as_secs_f64();
        self.last_frame_step = Some(sim.step_count());
        written.map(|_| ())
    }
}

impl<const D: usize> Observer<D> for FrameOutput {
    fn start(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        if self.resumed {
            return Ok(());
        }
        self.frame(sim)
    }

    fn after_step(&mut self, sim: &Simulation<D>, _report: &StepReport) -> Result<(), RunError> {
        if sim.step_count().is_multiple_of(self.interval) {
            self.frame(sim)?;
        }
        Ok(())
    }

    fn finish(&mut self, sim: &Simulation<D>, _reason: StopReason) -> Result<(), RunError> {
        if self.last_frame_step != Some(sim.step_count()) {
            self.frame(sim)?;
        }
        Ok(())
    }

    fn failed(&mut self, sim: &Simulation<D>, _error: &RunError) -> Result<(), RunError> {
        let clock = Instant::now();
        let written = self
            .writer
            .write_diagnostic(sim.particles(), sim.time(), sim.step_count());
        self.seconds += clock.elapsed().as_secs_f64();
        self.diagnostic = Some(written?);
        Ok(())
    }
}
