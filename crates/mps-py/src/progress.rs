//! A one-line progress display on stderr for `Simulation.run(progress=...)`.

use mps_core::run::{Observer, StopReason};
use mps_core::scheme::StepReport;
use mps_core::{RunError, Simulation};
use std::io::Write;
use std::time::{Duration, Instant};

/// Rewrites one stderr line at most four times a second: simulated time against the end, step,
/// wall time and the estimate of the time left.
pub(crate) struct Progress {
    started: Instant,
    shown: Option<Instant>,
    start_time: f64,
}

impl Progress {
    pub(crate) fn new() -> Self {
        Progress {
            started: Instant::now(),
            shown: None,
            start_time: 0.0,
        }
    }

    fn show<const D: usize>(&mut self, sim: &Simulation<D>) {
        let wall = self.started.elapsed().as_secs_f64();
        let (time, end) = (sim.time(), sim.end_time());
        let done = (time - self.start_time) / (end - self.start_time).max(f64::MIN_POSITIVE);
        let left = if done > 0.0 {
            wall * (1.0 - done) / done
        } else {
            f64::NAN
        };
        let _ = write!(
            std::io::stderr(),
            "\rt = {time:.4} / {end} s ({:.1} %), step {}, {wall:.1} s wall, about {left:.0} s left   ",
            100.0 * time / end,
            sim.step_count()
        );
        self.shown = Some(Instant::now());
    }
}

impl<const D: usize> Observer<D> for Progress {
    fn start(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        self.start_time = sim.time();
        self.show(sim);
        Ok(())
    }

    fn after_step(&mut self, sim: &Simulation<D>, _report: &StepReport) -> Result<(), RunError> {
        if self
            .shown
            .is_none_or(|t| t.elapsed() > Duration::from_millis(250))
        {
            self.show(sim);
        }
        Ok(())
    }

    fn finish(&mut self, sim: &Simulation<D>, _reason: StopReason) -> Result<(), RunError> {
        self.show(sim);
        let _ = writeln!(std::io::stderr());
        Ok(())
    }

    fn failed(&mut self, _sim: &Simulation<D>, _error: &RunError) -> Result<(), RunError> {
        let _ = writeln!(std::io::stderr());
        Ok(())
    }
}
