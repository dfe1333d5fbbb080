//! Time-step control: fixed (the book) or adaptive by Courant number and viscous limit.

/// The Courant number `u Δt/l0` above which a fixed step is warned about
/// ([`TimeStepping::courant_warning`]).
pub const COURANT_WARNING: f64 = 1.0;

/// How each step's `Δt` is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStepping {
    /// The same `Δt` every step (the book: 0.001 s).
    Fixed {
        /// `Δt` \[s\].
        dt: f64,
    },
    /// `Δt = min(max_dt, C·l0/u_max, C_ν·l0²/ν)`, with `u_max` the largest fluid speed at the start
    /// of the step.
    Adaptive {
        /// Upper bound on `Δt` \[s\].
        max_dt: f64,
        /// Courant number `C`.
        courant: f64,
        /// Viscous (diffusion) number `C_ν`.
        viscous: f64,
    },
}

impl TimeStepping {
    /// The Courant number `u Δt/l0` of a fixed step at the speed `u` (`None` for an adaptive
    /// step, which holds its own).
    pub fn courant_number(&self, speed: f64, spacing: f64) -> Option<f64> {
        match *self {
            TimeStepping::Fixed { dt } => Some(speed * dt / spacing),
            TimeStepping::Adaptive { .. } => None,
        }
    }

    /// The warning for a fixed step whose Courant number at `speed` exceeds
    /// [`COURANT_WARNING`]: at that speed a particle moves past the neighbours its pressure acts
    /// through within one step. `None` for a smaller number and for an adaptive step.
    pub fn courant_warning(&self, speed: f64, spacing: f64) -> Option<String> {
        let courant = self.courant_number(speed, spacing)?;
        let TimeStepping::Fixed { dt } = *self else {
            return None;
        };
        (courant > COURANT_WARNING).then(|| {
            format!(
                "time.step.dt = {dt} s is a Courant number u Δt/l0 above {COURANT_WARNING}: \
                 at {speed:.3} m/s a particle moves more than a spacing per step, past the \
                 neighbours its pressure acts through; shorten dt"
            )
        })
    }

    /// The steps a run of a fixed step takes from 0 to `end` \[s\] (its clock: step `k` ends at
    /// `k·Δt`, the last one or two shortened by [`TimeStepping::dt`]); `None` for an adaptive step,
    /// or beyond 2⁵³ steps.
    pub fn fixed_step_count(&self, end: f64) -> Option<u64> {
        let TimeStepping::Fixed { dt: fixed } = *self else {
            return None;
        };
        let whole = (end / fixed).floor();
        if whole >= 2f64.powi(53) {
            return None;
        }
        // Every step but the last few is whole, with more than two steps left: start there.
        let mut steps = (whole as u64).saturating_sub(3);
        let mut time = steps as f64 * fixed;
        while time < end * (1.0 - 1e-12) {
            let dt = self.dt(0.0, 1.0, 0.0, end - time);
            steps += 1;
            time = if dt == fixed {
                steps as f64 * fixed
            } else {
                time + dt
            };
        }
        Some(steps)
    }

    /// `Δt` for a step starting with fluid speed `max_speed`, with `remaining` seconds to the end:
    /// the step lands on the end when less than a step is left, and when less than two steps are
    /// left the last two share the remainder equally, so that no step is shorter than half a step
    /// (the correction turns the number-density error into a velocity `Δr/Δt`: a sliver of a last
    /// step would kick the fluid).
    pub fn dt(&self, max_speed: f64, spacing: f64, viscosity: f64, remaining: f64) -> f64 {
        let dt = match *self {
            TimeStepping::Fixed { dt } => dt,
            TimeStepping::Adaptive {
                max_dt,
                courant,
                viscous,
            } => {
                let mut dt = max_dt;
                if max_speed > 0.0 {
                    dt = dt.min(courant * spacing / max_speed);
                }
                if viscosity > 0.0 {
                    dt = dt.min(viscous * spacing * spacing / viscosity);
                }
                dt
            }
        };
        // Land on `end` instead of overshooting it by a sliver (round-off in the sum of steps).
        if remaining < dt * (1.0 + 1e-6) {
            remaining.max(0.0)
        } else if remaining < 2.0 * dt {
            0.5 * remaining
        } else {
            dt
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adaptive_step_takes_the_tightest_limit() {
        let t = TimeStepping::Adaptive {
            max_dt: 1e-3,
            courant: 0.2,
            viscous: 0.125,
        };
        assert_eq!(t.dt(0.0, 0.01, 0.0, 1.0), 1e-3);
        assert!((t.dt(10.0, 0.01, 0.0, 1.0) - 2e-4).abs() < 1e-18);
        assert!((t.dt(0.0, 0.01, 1.0, 1.0) - 1.25e-5).abs() < 1e-18);
        assert_eq!(t.dt(0.0, 0.01, 0.0, 4e-4), 4e-4);
    }

    #[test]
    fn a_fixed_step_has_a_courant_number_and_an_adaptive_one_none() {
        let fixed = TimeStepping::Fixed { dt: 1e-3 };
        assert!((fixed.courant_number(3.0, 0.01).unwrap() - 0.3).abs() < 1e-15);
        let adaptive = TimeStepping::Adaptive {
            max_dt: 1e-3,
            courant: 0.2,
            viscous: 0.125,
        };
        assert_eq!(adaptive.courant_number(3.0, 0.01), None);
    }

    #[test]
    fn a_fixed_step_above_a_courant_number_of_one_is_warned_about() {
        let warning = |dt: f64| TimeStepping::Fixed { dt }.courant_warning(3.0, 0.01);
        assert_eq!(warning(1e-3), None);
        assert_eq!(warning(0.01 / 3.0), None);
        let text = warning(0.01).unwrap();
        assert!(
            text.contains("time.step.dt = 0.01 s") && text.contains("3.000 m/s"),
            "{text}"
        );
        let adaptive = TimeStepping::Adaptive {
            max_dt: 1.0,
            courant: 0.2,
            viscous: 0.125,
        };
        assert_eq!(adaptive.courant_warning(3.0, 0.01), None);
    }

    #[test]
    fn the_last_two_steps_share_a_remainder_below_two_steps() {
        let t = TimeStepping::Fixed { dt: 1e-3 };
        assert_eq!(t.dt(0.0, 0.01, 0.0, 1.0), 1e-3);
        assert_eq!(t.dt(0.0, 0.01, 0.0, 2e-3), 1e-3);
        assert_eq!(t.dt(0.0, 0.01, 0.0, 1.1e-3), 0.55e-3);
        // Round-off in the sum of steps does not split the last step.
        assert_eq!(
            t.dt(0.0, 0.01, 0.0, 1e-3 * (1.0 + 1e-9)),
            1e-3 * (1.0 + 1e-9)
        );
    }
}
