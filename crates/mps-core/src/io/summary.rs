//! The machine-readable run summary `<name>_summary.json`, written when a run ends, however it ends.

use crate::case::Case;
use crate::error::RunError;
use crate::simulation::Simulation;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What a run's summary file holds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunRecord {
    /// `finished`, `limit`, `interrupted` or `failed`.
    pub status: String,
    /// Why it ended (the error's message for a failed run).
    pub reason: String,
    /// Steps taken.
    pub steps: u64,
    /// The step the simulation was at when this run started: 0 for a new one, the checkpoint's
    /// step for a restart (this run took `steps − first_step` steps, in `wall_time`).
    pub first_step: u64,
    /// Simulated time reached \[s\].
    pub time: f64,
    /// Mean CG iterations per step.
    pub mean_iterations: f64,
    /// Largest CG iteration count of a step.
    pub max_iterations: usize,
    /// Fluid particles that left the domain.
    pub ghosts: usize,
    /// Wall time of this run \[s\] (the steps from `first_step` on).
    pub wall_time: f64,
    /// The code version.
    pub version: String,
    /// The case's warnings, as `mps check` prints them ([`Simulation::warnings`]); empty when
    /// there are none.
    pub warnings: Vec<String>,
}

impl RunRecord {
    /// The record of `sim`, a simulation of `case`, after a run from step `first_step` that ended
    /// with `status` for `reason`.
    pub fn of<const D: usize>(
        case: &Case,
        sim: &Simulation<D>,
        first_step: u64,
        status: &str,
        reason: &str,
        wall_time: f64,
    ) -> Self {
        let s = sim.statistics();
        RunRecord {
            status: status.to_owned(),
            reason: reason.to_owned(),
            steps: s.steps,
            first_step,
            time: sim.time(),
            mean_iterations: s.mean_iterations(),
            max_iterations: s.max_iterations,
            ghosts: s.ghosts,
            wall_time,
            version: env!("CARGO_PKG_VERSION").to_owned(),
            warnings: sim.warnings(case),
        }
    }

    /// Writes `<folder>/<name>_summary.json` (a temporary file renamed into place).
    pub fn write(&self, folder: &Path, name: &str) -> Result<PathBuf, RunError> {
        let path = folder.join(format!("{name}_summary.json"));
        let tmp = folder.join(format!("{name}_summary.json.tmp"));
        let io = |cause| RunError::Output {
            path: path.clone(),
            cause,
        };
        let mut text = serde_json::to_string_pretty(self).map_err(|e| io(e.into()))?;
        text.push('\n');
        std::fs::File::create(&tmp)
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .and_then(|_| std::fs::rename(&tmp, &path))
            .map_err(io)?;
        Ok(path)
    }
}
