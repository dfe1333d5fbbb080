//! Progress display: an indicatif bar on a terminal, a plain line every 10 % otherwise.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mps_core::run::{Observer, StopReason};
use mps_core::scheme::StepReport;
use mps_core::{RunError, Simulation};
use std::io::IsTerminal;
use std::time::Instant;

/// Reports simulated time, step, ETA and CG iterations (the direct solver has none).
pub(crate) struct Progress {
    bar: Option<ProgressBar>,
    iterative: bool,
    end_time: f64,
    next_line: f64,
    start: Instant,
    enabled: bool,
}

impl Progress {
    pub(crate) fn new(end_time: f64, iterative: bool, enabled: bool) -> Self {
        let bar = (enabled && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::with_draw_target(Some(1_000_000), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} ETA {eta}")
                    .expect("valid template"),
            );
            bar
        });
        Progress {
            bar,
            iterative,
            end_time,
            next_line: 0.1,
            start: Instant::now(),
            enabled,
        }
    }

    fn update(&mut self, time: f64, step: u64, iterations: usize) {
        let fraction = (time / self.end_time).clamp(0.0, 1.0);
        // Formatted only when shown: a step allocates nothing here otherwise.
        let message = || {
            let solve = if self.iterative {
                format!("CG {iterations}")
            } else {
                "direct".to_owned()
            };
            format!("t = {time:.4} s  step {step}  {solve}")
        };
        if let Some(bar) = &self.bar {
            bar.set_position((fraction * 1e6) as u64);
            bar.set_message(message());
        } else if self.enabled && fraction >= self.next_line {
            let message = message();
            let elapsed = self.start.elapsed().as_secs_f64();
            let eta = elapsed * (1.0 - fraction) / fraction.max(1e-12);
            eprintln!(
                "{:>3.0}%  {message}  elapsed {elapsed:.1} s  ETA {eta:.1} s",
                fraction * 100.0
            );
            self.next_line += 0.1;
        }
    }

    fn clear(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl<const D: usize> Observer<D> for Progress {
    fn after_step(&mut self, sim: &Simulation<D>, report: &StepReport) -> Result<(), RunError> {
        self.update(sim.time(), sim.step_count(), report.solve.iterations);
        Ok(())
    }

    fn finish(&mut self, _sim: &Simulation<D>, _reason: StopReason) -> Result<(), RunError> {
        self.clear();
        Ok(())
    }

    fn failed(&mut self, _sim: &Simulation<D>, _error: &RunError) -> Result<(), RunError> {
        self.clear();
        Ok(())
    }
}
