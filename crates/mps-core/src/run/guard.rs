//! The runaway guard: stops a run whose state is no longer a flow (a blow-up) instead of letting
//! it finish with garbage.
//!
//! Checked after every step, over fluid particles:
//! - speed above `max_speed` (default `3·sqrt(2 g H₀ + U₀²)`, three times the free-fall speed
//!   from the initial fluid height `H₀`, measured along gravity from the lowest to the highest
//!   fluid particle plus one spacing, at the largest starting speed `U₀`; no limit for water at
//!   rest without gravity unless given);
//! - more than `max_ghost_fraction` of the fluid turned to ghosts (default 0.1);
//! - `n*/n⁰` above `max_density_ratio` on a non-surface fluid particle (default 2).

use crate::particles::{ParticleKind, Particles, Vector};

/// The guard's case keys (`[guard]`), as resolved: `None` for a derived default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuardOptions {
    /// Fluid speed limit [m/s]; `None`: `3·sqrt(2 g H₀ + U₀²)` ([`free_fall_speed`]).
    pub max_speed: Option<f64>,
    /// Largest fraction of the initial fluid that may have become ghosts.
    pub max_ghost_fraction: f64,
    /// Largest `n*/n⁰` of a non-surface fluid particle.
    pub max_density_ratio: f64,
}

impl Default for GuardOptions {
    fn default() -> Self {
        GuardOptions {
            max_speed: None,
            max_ghost_fraction: 0.1,
            max_density_ratio: 2.0,
        }
    }
}

/// The guard's limits for one simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunawayGuard {
    /// Fluid speed limit [m/s] (infinite: none).
    pub max_speed: f64,
    /// Ghosts allowed (a count of particles).
    pub max_ghosts: usize,
    /// Largest `n*/n⁰` of a non-surface fluid particle.
    pub max_density_ratio: f64,
}

/// What tripped the guard.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuardTrip {
    /// The particle (for the ghost count: the last one that became a ghost).
    pub particle: usize,
    /// `speed` [m/s], `ghosts` (a count) or `n*/n0`.
    pub quantity: &'static str,
    /// Its value.
    pub value: f64,
    /// The limit it exceeded.
    pub limit: f64,
    /// The case key of the limit.
    pub key: &'static str,
}

impl std::fmt::Display for GuardTrip {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "particle {}: {} = {:.6e} exceeds {} = {:.6e}",
            self.particle, self.quantity, self.value, self.key, self.limit
        )
    }
}

/// `sqrt(2 g H₀ + U₀²)`, the speed of a fall from the fluid's initial height `H₀` (its extent
/// along gravity plus one spacing) starting at `U₀`, the largest speed of a fluid particle at the
/// start (0 for water at rest): the scale of the flow's speeds (a dam break's `sqrt(2 g H₀)`; 0
/// without fluid, or at rest without gravity).
pub fn free_fall_speed<const D: usize>(
    particles: &Particles<D>,
    gravity: &Vector<D>,
    spacing: f64,
) -> f64 {
    let start = (0..particles.len())
        .filter(|&i| particles.kind[i] == ParticleKind::Fluid)
        .map(|i| particles.velocity[i].norm_squared())
        .fold(0.0, f64::max);
    (2.0 * gravity.norm() * initial_fluid_height(particles, gravity, spacing) + start).sqrt()
}

/// `H₀`: the fluid's extent along gravity plus one spacing (0 without fluid or gravity).
pub fn initial_fluid_height<const D: usize>(
    particles: &Particles<D>,
    gravity: &Vector<D>,
    spacing: f64,
) -> f64 {
    let g = gravity.norm();
    if g == 0.0 {
        return 0.0;
    }
    let up = -gravity / g;
    let heights = (0..particles.len())
        .filter(|&i| particles.kind[i] == ParticleKind::Fluid)
        .map(|i| up.dot(&particles.position[i]));
    let (lo, hi) = heights.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), h| {
        (lo.min(h), hi.max(h))
    });
    if lo > hi {
        0.0
    } else {
        hi - lo + spacing
    }
}

impl RunawayGuard {
    /// The limits of `options` for the initial `particles`.
    pub fn new<const D: usize>(
        options: &GuardOptions,
        particles: &Particles<D>,
        gravity: &Vector<D>,
        spacing: f64,
    ) -> Self {
        let speed = free_fall_speed(particles, gravity, spacing);
        let derived = if speed > 0.0 {
            3.0 * speed
        } else {
            f64::INFINITY
        };
        let fluid = particles.count(ParticleKind::Fluid);
        RunawayGuard {
            max_speed: options.max_speed.unwrap_or(derived),
            max_ghosts: (options.max_ghost_fraction * fluid as f64).floor() as usize,
            max_density_ratio: options.max_density_ratio,
        }
    }

    /// The first limit `particles` exceed, if any (particles in index order: speed, then `n*/n⁰`;
    /// the ghost count last).
    pub fn check<const D: usize>(
        &self,
        particles: &Particles<D>,
        n0: f64,
    ) -> Result<(), GuardTrip> {
        let mut ghosts = 0;
        let mut last_ghost = 0;
        for i in 0..particles.len() {
            match particles.kind[i] {
                ParticleKind::Fluid => {
                    let speed = particles.velocity[i].norm();
                    if speed > self.max_speed {
                        return Err(GuardTrip {
                            particle: i,
                            quantity: "speed",
                            value: speed,
                            limit: self.max_speed,
                            key: "guard.max_speed",
                        });
                    }
                    let ratio = particles.number_density[i] / n0;
                    if !particles.surface[i] && ratio > self.max_density_ratio {
                        return Err(GuardTrip {
                            particle: i,
                            quantity: "n*/n0",
                            value: ratio,
                            limit: self.max_density_ratio,
                            key: "guard.max_density_ratio",
                        });
                    }
                }
                ParticleKind::Ghost => {
                    ghosts += 1;
                    last_ghost = i;
                }
                _ => {}
            }
        }
        if ghosts > self.max_ghosts {
            return Err(GuardTrip {
                particle: last_ghost,
                quantity: "ghosts",
                value: ghosts as f64,
                limit: self.max_ghosts as f64,
                key: "guard.max_ghost_fraction",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column() -> Particles<2> {
        let position = (0..10)
            .map(|k| Vector::<2>::new(0.0, 0.01 * k as f64))
            .collect();
        Particles::new(position, vec![ParticleKind::Fluid; 10])
    }

    #[test]
    fn default_speed_limit_is_three_free_fall_speeds_from_the_fluid_height() {
        let s = column();
        let g = Vector::<2>::new(0.0, -9.8);
        assert!((initial_fluid_height(&s, &g, 0.01) - 0.1).abs() < 1e-12);
        let guard = RunawayGuard::new(&GuardOptions::default(), &s, &g, 0.01);
        assert!((guard.max_speed - 3.0 * (2.0 * 9.8 * 0.1f64).sqrt()).abs() < 1e-12);
        assert_eq!(guard.max_ghosts, 1);
        let none = RunawayGuard::new(&GuardOptions::default(), &s, &Vector::zeros(), 0.01);
        assert_eq!(none.max_speed, f64::INFINITY);
    }

    #[test]
    fn each_limit_trips() {
        let g = Vector::<2>::new(0.0, -9.8);
        let mut s = column();
        s.number_density.iter_mut().for_each(|n| *n = 1.0);
        let guard = RunawayGuard::new(&GuardOptions::default(), &s, &g, 0.01);
        assert_eq!(guard.check(&s, 1.0), Ok(()));
        let mut fast = s.clone();
        fast.velocity[4] = Vector::<2>::new(0.0, -5.0);
        let trip = guard.check(&fast, 1.0).unwrap_err();
        assert_eq!((trip.particle, trip.quantity), (4, "speed"));
        let mut dense = s.clone();
        dense.number_density[7] = 2.5;
        assert_eq!(guard.check(&dense, 1.0).unwrap_err().quantity, "n*/n0");
        dense.surface[7] = true;
        assert_eq!(guard.check(&dense, 1.0), Ok(()));
        let mut lost = s.clone();
        lost.kind[2] = ParticleKind::Ghost;
        assert_eq!(guard.check(&lost, 1.0), Ok(()));
        lost.kind[3] = ParticleKind::Ghost;
        let trip = guard.check(&lost, 1.0).unwrap_err();
        assert_eq!(
            (trip.particle, trip.quantity, trip.value),
            (3, "ghosts", 2.0)
        );
    }
}
