//! # mps-core
//!
//! The Moving Particle Semi-implicit (MPS) method for incompressible free-surface flow
//! (Koshizuka & Oka, *Nucl. Sci. Eng.* 123, 1996), in the form of the sample program of
//! Koshizuka, Shibata & Murotani, *粒子法入門* (Maruzen 2014), generic over the dimension
//! `D = 2, 3`.
//!
//! Notation used in module docs: `l0` particle spacing, `r_ij = r_j − r_i`, `w_ij = w(|r_ij|, r_e)`,
//! `n⁰` and `λ` the lattice reference values of [`weight::ReferenceValues`].
//!
//! The crate is organised as the step reads: [`neighbours`] finds pairs, [`operators`] are the
//! discrete differential operators, [`collision`], [`free_surface`] and [`pressure`] are the stages
//! of [`scheme::step`], and [`simulation::Simulation`] owns the state and the reusable buffers.
//! [`case`] turns a TOML case file into a validated [`case::Case`]; [`run`] is the run loop the
//! command line and the Python package share; [`io`] writes ParaView files; [`checkpoint`] saves and restores a run.

pub mod artificial_viscosity;
pub mod case;
pub mod checkpoint;
pub mod collision;
pub mod domain;
pub mod elliptical_drop;
pub mod error;
pub mod forces;
pub mod free_surface;
pub mod io;
pub mod martin_moyce;
pub mod measures;
pub mod neighbours;
pub mod operators;
pub mod particles;
pub mod pressure;
pub mod probes;
pub mod reduce;
mod rows;
pub mod run;
pub mod scheme;
pub mod series;
pub mod shifting;
pub mod signal;
pub mod simulation;
pub mod spheric;
pub mod still_water;
pub mod time;
pub mod wall_friction;
pub mod wall_normals;
pub mod walls;
pub mod weight;

pub use error::{CaseError, RunError};
pub use particles::{ParticleKind, Particles, Vector};
pub use simulation::{DynSimulation, Simulation, StateError};
