//! ParaView output: one VTU file per frame and a `.pvd` series rewritten after every frame;
//! [`FrameOutput`] is the frame rule of a run, [`CaseOutput`] everything a run writes, and
//! [`read_series`] / [`read_vtu`] read the files back.

mod case_output;
mod folder;
mod pvd;
mod read;
mod snapshot;
mod summary;
mod vtu;

pub use case_output::CaseOutput;
pub use folder::{Claim, OutputFolder, MANIFEST};
pub use pvd::Series;
pub use read::{read_series, read_vtu, FrameArray, ReadError};
pub use snapshot::{default_range, draw, snapshot_path, SnapshotColor, SnapshotOutput, Snapshots};
pub use summary::RunRecord;
pub use vtu::write_vtu;

use crate::case::Field;
use crate::error::RunError;
use crate::particles::Particles;
use crate::run::{Observer, StopReason};
use crate::scheme::StepReport;
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Writes frames `<folder>/<name>_<NNNNNN>.vtu` and keeps `<folder>/<name>.pvd` valid after each.
#[derive(Debug)]
pub struct FrameWriter {
    folder: PathBuf,
    name: String,
    fields: Vec<Field>,
    series: Series,
}

impl FrameWriter {
    /// Creates the folder (and parents) for a new series.
    pub fn create(folder: &Path, name: &str, fields: &[Field]) -> Result<Self, RunError> {
        std::fs::create_dir_all(folder).map_err(|cause| RunError::Output {
            path: folder.to_owned(),
            cause,
        })?;
        Ok(FrameWriter {
            folder: folder.to_owned(),
            name: name.to_owned(),
            fields: fields.to_vec(),
            series: Series::default(),
        })
    }

    /// Continues the series of a checkpointed run: `frames` are the frames it had listed; every
    /// later frame file of the series and a diagnostic frame are removed, and the `.pvd` is
    /// rewritten to list `frames`.
    pub fn resume(
        folder: &Path,
        name: &str,
        fields: &[Field],
        frames: &[(f64, String)],
    ) -> Result<Self, RunError> {
        let io = |cause| RunError::Output {
            path: folder.to_owned(),
            cause,
        };
        let listed: std::collections::HashSet<&str> = frames.iter().map(|f| f.1.as_str()).collect();
        let prefix = format!("{name}_");
        for entry in std::fs::read_dir(folder).map_err(io)? {
            let entry = entry.map_err(io)?;
            let file = entry.file_name().to_string_lossy().into_owned();
            let frame = file
                .strip_prefix(&prefix)
                .and_then(|f| f.strip_suffix(".vtu"))
                .is_some_and(|k| k == "failed" || k.bytes().all(|b| b.is_ascii_digit()));
            if frame && !listed.contains(file.as_str()) {
                let path = entry.path();
                std::fs::remove_file(&path).map_err(|cause| RunError::Output { path, cause })?;
            }
        }
        let writer = FrameWriter {
            folder: folder.to_owned(),
            name: name.to_owned(),
            fields: fields.to_vec(),
            series: Series::from_frames(frames.to_vec()),
        };
        let series = writer.series_path();
        writer
            .series
            .write(&series)
            .map_err(|cause| RunError::Output {
                path: series,
                cause,
            })?;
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

    /// The `.pvd` path.
    pub fn series_path(&self) -> PathBuf {
        self.folder.join(format!("{}.pvd", self.name))
    }

    /// Writes the state of a failed run to `<folder>/<name>_failed.vtu`, a diagnostic frame that
    /// the `.pvd` series does not list.
    pub fn write_diagnostic<const D: usize>(
        &self,
        particles: &Particles<D>,
    ) -> Result<PathBuf, RunError> {
        let path = self.folder.join(format!("{}_failed.vtu", self.name));
        write_vtu(&path, particles, &self.fields).map_err(|cause| RunError::Output {
            path: path.clone(),
            cause,
        })?;
        Ok(path)
    }

    /// Writes one frame at `time` and rewrites the series file.
    pub fn write<const D: usize>(
        &mut self,
        particles: &Particles<D>,
        time: f64,
    ) -> Result<PathBuf, RunError> {
        let file = format!("{}_{:06}.vtu", self.name, self.series.len());
        let path = self.folder.join(&file);
        write_vtu(&path, particles, &self.fields).map_err(|cause| RunError::Output {
            path: path.clone(),
            cause,
        })?;
        self.series.push(time, file);
        let series = self.series_path();
        self.series
            .write(&series)
            .map_err(|cause| RunError::Output {
                path: series,
                cause,
            })?;
        Ok(path)
    }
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
        let written = self.writer.write(sim.particles(), sim.time());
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
        if sim.step_count() % self.interval == 0 {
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
        let written = self.writer.write_diagnostic(sim.particles());
        self.seconds += clock.elapsed().as_secs_f64();
        self.diagnostic = Some(written?);
        Ok(())
    }
}
