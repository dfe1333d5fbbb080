//! A running simulation: particles, parameters, time, and the workspace the step reuses.

use crate::case::{geometry, Case};
use crate::checkpoint::Checkpoint;
use crate::collision::CollisionModel;
use crate::domain::Domain;
use crate::error::RunError;
use crate::measures;
use crate::operators::Kernel;
use crate::particles::{ParticleKind, Particles, Vector};
use crate::run::RunawayGuard;
use crate::scheme::{self, SchemeParameters, StageProfile, StepError, StepReport, Workspace};
use crate::time::TimeStepping;
use crate::weight::ReferenceValues;
use std::path::PathBuf;

/// Running totals over the steps taken.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunStatistics {
    /// Steps taken.
    pub steps: u64,
    /// Sum of CG iterations.
    pub total_iterations: u64,
    /// Largest CG iteration count of one step.
    pub max_iterations: usize,
    /// Fluid particles turned into ghosts so far.
    pub ghosts: usize,
}

impl RunStatistics {
    /// Mean CG iterations per step.
    pub fn mean_iterations(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.total_iterations as f64 / self.steps as f64
        }
    }
}

/// A state [`Simulation::set_positions`] or [`Simulation::set_velocities`] refuses.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StateError {
    /// Not one value per particle.
    #[error("{got} {quantity} given for {expected} particles")]
    Length {
        /// `positions` or `velocities`.
        quantity: &'static str,
        /// Particles.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A non-finite component.
    #[error("particle {particle}: non-finite {quantity}")]
    NonFinite {
        /// Particle index.
        particle: usize,
        /// `position` or `velocity`.
        quantity: &'static str,
    },
    /// A wall or dummy particle changed: they are fixed, part of the geometry.
    #[error("particle {particle} is a {kind:?} particle, fixed by the geometry: its {quantity} cannot change")]
    Fixed {
        /// Particle index.
        particle: usize,
        /// Its kind.
        kind: ParticleKind,
        /// `position` or `velocity`.
        quantity: &'static str,
    },
}

/// A simulation in `D` dimensions: the state, the constants of the step and the buffers it reuses.
/// Read through its accessors; [`crate::run::run`] drives it with observers, [`Simulation::step`]
/// takes one step.
#[derive(Debug)]
pub struct Simulation<const D: usize> {
    particles: Particles<D>,
    parameters: SchemeParameters<D>,
    domain: Domain<D>,
    time_step: TimeStepping,
    end_time: f64,
    time: f64,
    statistics: RunStatistics,
    workspace: Workspace<D>,
    profile: StageProfile,
    guard: RunawayGuard,
    free_fall_speed: f64,
}

impl<const D: usize> Simulation<D> {
    /// Builds the particles and parameters of `case` (`case.dimension` must be `D`).
    pub fn from_case(case: &Case) -> Self {
        const { assert!(D == 2 || D == 3) };
        assert_eq!(case.dimension, D, "case dimension");
        let l0 = case.spacing;
        let s = case.scheme;
        let weight = s.weight.at_spacing(l0);
        let kernel = |ratio: f64| Kernel {
            radius: ratio * l0,
            weight,
        };
        let parameters = SchemeParameters {
            spacing: l0,
            density: case.density,
            viscosity: case.viscosity,
            gravity: Vector::from_fn(|d, _| case.gravity[d]),
            number_density: kernel(s.radius_number_density),
            gradient: kernel(s.radius_gradient),
            laplacian: kernel(s.radius_laplacian),
            reference: ReferenceValues::lattice::<D>(
                l0,
                weight,
                s.radius_number_density * l0,
                s.radius_gradient * l0,
                s.radius_laplacian * l0,
            ),
            collision: CollisionModel {
                distance: s.collision_distance * l0,
                restitution: s.restitution,
            },
            surface_threshold: s.surface_threshold,
            surface_detection: s.surface_detection,
            shifting: s.shifting,
            compressibility: s.compressibility,
            source: s.source,
            pressure_gradient: s.pressure_gradient,
            laplacian_model: s.laplacian,
            surface_condition: s.surface_condition,
            artificial_viscosity: s.artificial_viscosity,
            wall_friction: s.wall_friction,
            bulk_viscosity_time: s.bulk_viscosity.time(
                l0,
                case.density,
                s.compressibility,
                s.source.relaxation().unwrap_or(0.0),
            ),
            solver: case.solver,
            walls: if s.wall_reflection {
                crate::walls::Walls::new(&case.solids(), l0, s.collision_distance * l0)
            } else {
                crate::walls::Walls::default()
            },
        };
        let particles = geometry::generate::<D>(l0, &case.solids(), &case.fluid);
        let guard = RunawayGuard::new(&case.guard, &particles, &parameters.gravity, l0);
        let free_fall_speed = crate::run::free_fall_speed(&particles, &parameters.gravity, l0);
        let domain = match &case.domain {
            Some((min, max)) => Domain {
                min: Vector::from_fn(|d, _| min[d]),
                max: Vector::from_fn(|d, _| max[d]),
            },
            None => Domain::around(&particles, l0),
        };
        Simulation {
            particles,
            parameters,
            domain,
            time_step: case.time_step,
            end_time: case.end_time,
            time: 0.0,
            statistics: RunStatistics::default(),
            workspace: Workspace::default(),
            profile: StageProfile::default(),
            guard,
            free_fall_speed,
        }
    }

    /// The simulation of `case` continued from `checkpoint` (taken from a run of the same case,
    /// see [`Checkpoint::check_case`]): the state it holds on the constants, domain and guard
    /// built from the case, so that stepping on is bitwise the uninterrupted run. The checkpoint's
    /// fixed particles must be those the case generates.
    pub fn resume(case: &Case, checkpoint: &Checkpoint) -> Result<Self, RunError> {
        let refuse = |reason: String| RunError::Checkpoint {
            path: PathBuf::from(&checkpoint.case_name),
            reason,
        };
        let particles = checkpoint.particles::<D>().map_err(refuse)?;
        let mut sim = Simulation::from_case(case);
        let fixed = |s: &Particles<D>| -> Vec<(usize, [u64; D])> {
            (0..s.len())
                .filter(|&i| matches!(s.kind[i], ParticleKind::Wall | ParticleKind::DummyWall))
                .map(|i| (i, s.position[i].data.0[0].map(f64::to_bits)))
                .collect()
        };
        if particles.len() != sim.particles.len() || fixed(&particles) != fixed(&sim.particles) {
            return Err(refuse(format!(
                "its {} particles are not those of the case's geometry ({} particles)",
                particles.len(),
                sim.particles.len()
            )));
        }
        sim.particles = particles;
        sim.time = checkpoint.time;
        sim.statistics = checkpoint.statistics;
        Ok(sim)
    }

    /// Sets every particle's position \[m\] (fluid and ghosts; wall and dummy particles must keep
    /// theirs). The neighbour list is dropped, so the next step is exactly that of a simulation
    /// built from this state.
    pub fn set_positions(&mut self, positions: &[Vector<D>]) -> Result<(), StateError> {
        self.check_state(positions, "position", |s| &s.position)?;
        self.particles.position.copy_from_slice(positions);
        self.workspace.neighbours = Default::default();
        Ok(())
    }

    /// Sets every particle's velocity \[m/s\] (wall and dummy particles must keep theirs, 0).
    pub fn set_velocities(&mut self, velocities: &[Vector<D>]) -> Result<(), StateError> {
        self.check_state(velocities, "velocity", |s| &s.velocity)?;
        self.particles.velocity.copy_from_slice(velocities);
        self.workspace.neighbours = Default::default();
        Ok(())
    }

    fn check_state(
        &self,
        values: &[Vector<D>],
        quantity: &'static str,
        current: impl Fn(&Particles<D>) -> &Vec<Vector<D>>,
    ) -> Result<(), StateError> {
        let s = &self.particles;
        if values.len() != s.len() {
            return Err(StateError::Length {
                quantity: if quantity == "position" {
                    "positions"
                } else {
                    "velocities"
                },
                expected: s.len(),
                got: values.len(),
            });
        }
        if let Some(particle) = values.iter().position(|v| !v.iter().all(|x| x.is_finite())) {
            return Err(StateError::NonFinite { particle, quantity });
        }
        let fixed = |k: ParticleKind| matches!(k, ParticleKind::Wall | ParticleKind::DummyWall);
        let old = current(s);
        match (0..s.len()).find(|&i| fixed(s.kind[i]) && values[i] != old[i]) {
            Some(particle) => Err(StateError::Fixed {
                particle,
                kind: s.kind[particle],
                quantity,
            }),
            None => Ok(()),
        }
    }

    /// Particle state.
    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }

    /// Scheme constants.
    pub fn parameters(&self) -> &SchemeParameters<D> {
        &self.parameters
    }

    /// Domain outside which fluid becomes ghost.
    pub fn domain(&self) -> &Domain<D> {
        &self.domain
    }

    /// Time-step control.
    pub fn time_step(&self) -> TimeStepping {
        self.time_step
    }

    /// The free-fall speed `sqrt(2 g H₀ + U₀²)` \[m/s\] of the case's initial fluid
    /// ([`crate::run::free_fall_speed`]); a resumed run keeps its case's, whatever the fluid's
    /// height now.
    pub fn free_fall_speed(&self) -> f64 {
        self.free_fall_speed
    }

    /// The warning for a fixed step above a Courant number of one at the free-fall speed
    /// ([`TimeStepping::courant_warning`], [`Simulation::free_fall_speed`]).
    pub fn courant_warning(&self) -> Option<String> {
        self.time_step
            .courant_warning(self.free_fall_speed, self.parameters.spacing)
    }

    /// What `case`, the case of this simulation, warns of ([`Case::warnings`]), then the time
    /// step's warning: what `mps check` prints and a run's summary keeps.
    pub fn warnings(&self, case: &Case) -> Vec<String> {
        case.warnings()
            .into_iter()
            .chain(self.courant_warning())
            .collect()
    }

    /// End time \[s\].
    pub fn end_time(&self) -> f64 {
        self.end_time
    }

    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.statistics.steps
    }

    /// Totals over the steps taken.
    pub fn statistics(&self) -> RunStatistics {
        self.statistics
    }

    /// Wall time per stage so far.
    pub fn profile(&self) -> &StageProfile {
        &self.profile
    }

    /// The buffers of the last step: its neighbour lists and pressure system.
    pub fn workspace(&self) -> &Workspace<D> {
        &self.workspace
    }

    /// The runaway guard's limits.
    pub fn guard(&self) -> &RunawayGuard {
        &self.guard
    }

    /// Checks the state against the runaway guard (see [`RunawayGuard`]).
    pub fn check_guard(&self) -> Result<(), RunError> {
        self.guard
            .check(&self.particles, self.parameters.reference.n0_density)
            .map_err(|trip| RunError::Runaway {
                step: self.statistics.steps,
                time: self.time,
                trip,
            })
    }

    /// Whether the end time is reached.
    pub fn finished(&self) -> bool {
        self.time >= self.end_time * (1.0 - 1e-12)
    }

    /// Advances one step. On error the state is that of the failed step (not to be continued).
    pub fn step(&mut self) -> Result<StepReport, RunError> {
        // The step's dozens of parallel loops each cost a cross-thread hand-off (a blocking wait of
        // the caller) when called from outside the rayon pool; running the whole step as one job
        // on a pool thread pays that once per step. On a pool thread this runs in place.
        rayon::scope(|_| self.step_in_pool())
    }

    fn step_in_pool(&mut self) -> Result<StepReport, RunError> {
        let step = self.statistics.steps + 1;
        let time = self.time;
        let p = &self.parameters;
        let dt = self.time_step.dt(
            measures::max_fluid_speed(&self.particles),
            p.spacing,
            p.viscosity,
            self.end_time - time,
        );
        let report = scheme::step(
            p,
            &self.domain,
            dt,
            &mut self.particles,
            &mut self.workspace,
            &mut self.profile,
        )
        .map_err(|e| match e {
            StepError::Solve(cause) => RunError::Solve { step, time, cause },
            StepError::NonFinite { particle, quantity } => RunError::NonFinite {
                step,
                time,
                particle,
                quantity,
            },
        })?;
        self.statistics.steps = step;
        self.statistics.total_iterations += report.solve.iterations as u64;
        self.statistics.max_iterations =
            self.statistics.max_iterations.max(report.solve.iterations);
        self.statistics.ghosts += report.new_ghosts;
        self.time = match self.time_step {
            TimeStepping::Fixed { dt: fixed } if dt == fixed => step as f64 * fixed,
            _ => time + dt,
        };
        Ok(report)
    }
}

/// A simulation of either dimension; the case file's `dimension` is dispatched here, once.
#[derive(Debug)]
pub enum DynSimulation {
    /// 2D.
    Two(Simulation<2>),
    /// 3D.
    Three(Simulation<3>),
}

/// Calls `$body` with `$sim` bound to the inner `Simulation<D>` of a [`DynSimulation`].
#[macro_export]
macro_rules! with_simulation {
    ($dyn:expr, $sim:ident => $body:expr) => {
        match $dyn {
            $crate::DynSimulation::Two($sim) => $body,
            $crate::DynSimulation::Three($sim) => $body,
        }
    };
}

impl DynSimulation {
    /// Builds the simulation of `case` in its dimension.
    pub fn from_case(case: &Case) -> Self {
        match case.dimension {
            2 => DynSimulation::Two(Simulation::from_case(case)),
            _ => DynSimulation::Three(Simulation::from_case(case)),
        }
    }

    /// [`Simulation::resume`] in the case's dimension.
    pub fn resume(case: &Case, checkpoint: &Checkpoint) -> Result<Self, RunError> {
        Ok(match case.dimension {
            2 => DynSimulation::Two(Simulation::resume(case, checkpoint)?),
            _ => DynSimulation::Three(Simulation::resume(case, checkpoint)?),
        })
    }
}
