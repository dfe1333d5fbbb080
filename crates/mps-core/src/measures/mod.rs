//! Flow measures used by tests and reports.
//!
//! Front and column-height rules (stated in `docs/validation.md`): only fluid particles with at
//! least one other fluid particle within `radius` count (isolated droplets are ignored).
//! - front: the largest `x` of such a particle minus `x_wall`, the centre of the inner wall row.
//!   With particles of size l0 the volume edge is at `x + l0/2` and the wall face at `x_wall + l0/2`,
//!   so this is the distance from the wall face to the leading edge.
//! - column height: the largest `y − y_floor` of such a particle in the first column of fluid,
//!   `x − x_wall < 1.5 l0`; the same edge argument applies.

use crate::free_surface::covers_every_orthant;
use crate::neighbours::{CellGrid, NeighbourList};
use crate::particles::{ParticleKind, Particles};
use crate::reduce;

mod bodies;
mod pressure_noise;
pub use bodies::bulk_fluid;
pub use pressure_noise::{
    bottom_pressure_deviations, bottom_pressure_noise, floor_pressure_noise, FLOOR_FIT_RADIUS,
    FLOOR_ROWS, MIN_SPREAD,
};

/// The front rule's connectivity radius in l0: a fluid particle with another fluid particle this
/// close counts for the front and the column height; a wave gauge's surface reading links the
/// bulk's particles by it ([`bulk_fluid`]).
pub const CONNECTIVITY_RADIUS: f64 = 2.1;

/// The radius in l0 within which [`FlowMeasures`] looks for fluid around a particle in every
/// orthant ([`enclosed_surface_fraction`], [`enclosed_zero_pressure_fraction`]).
pub const ENCLOSURE_RADIUS: f64 = 2.1;

/// Whether each particle is a fluid particle with a fluid neighbour within `radius`.
pub fn connected_fluid<const D: usize>(particles: &Particles<D>, radius: f64) -> Vec<bool> {
    let fluid: Vec<bool> = particles
        .kind
        .iter()
        .map(|&k| k == ParticleKind::Fluid)
        .collect();
    let mut list = NeighbourList::default();
    CellGrid::new().search(&particles.position, &fluid, radius, &mut list);
    (0..particles.len())
        .map(|i| fluid[i] && !list.of(i).is_empty())
        .collect()
}

/// The fraction of fluid particles that are flagged free surface although fluid particles within
/// `radius` surround them: at least one in each of the `2^D` orthants around the particle (open
/// quadrants in 2D, octants in 3D: a neighbour with a zero offset component lies in none). Such
/// particles are inside the fluid; with the Dirichlet surface condition their zero pressure is a
/// spurious hole in the field.
pub fn enclosed_surface_fraction<const D: usize>(particles: &Particles<D>, radius: f64) -> f64 {
    enclosed_fraction(particles, radius, |i| particles.surface[i])
}

/// The fraction of fluid particles at `p = 0` (held there as free surface, or clamped from a
/// negative pressure) although fluid particles within `radius` surround them, as
/// [`enclosed_surface_fraction`] defines surrounded: the holes in the pressure field whatever
/// the surface condition.
pub fn enclosed_zero_pressure_fraction<const D: usize>(
    particles: &Particles<D>,
    radius: f64,
) -> f64 {
    enclosed_fraction(particles, radius, |i| particles.pressure[i] == 0.0)
}

/// The fraction of fluid particles for which `counted` holds and whose fluid neighbours within
/// `radius` cover every open orthant.
fn enclosed_fraction<const D: usize>(
    particles: &Particles<D>,
    radius: f64,
    counted: impl Fn(usize) -> bool,
) -> f64 {
    let count = (particles.kind.iter())
        .filter(|&&k| k == ParticleKind::Fluid)
        .count();
    if count == 0 {
        return 0.0;
    }
    enclosed(particles, radius, counted).len() as f64 / count as f64
}

/// The largest mean pressure \[Pa\] of the fluid neighbours within `radius` of a fluid particle
/// at `p = 0` that they surround (as [`enclosed_surface_fraction`] defines surrounded); 0 when
/// there is none. It tells a hole in a loaded region (neighbours at a high pressure) from a zero
/// in water that is itself near zero pressure (a thin sheet, a jet in flight).
pub fn enclosed_zero_pressure_surroundings<const D: usize>(
    particles: &Particles<D>,
    radius: f64,
) -> f64 {
    let zero = |i: usize| particles.pressure[i] == 0.0;
    (enclosed(particles, radius, zero).into_iter())
        .map(|(_, mean)| mean)
        .fold(0.0, f64::max)
}

/// The smallest ratio of a surface-flagged fluid particle's pressure to the mean pressure of the
/// fluid neighbours within `radius` that surround it, over those whose neighbours' mean exceeds
/// `floor` \[Pa\]; 1 when there is none. Under the empty-space surface condition a flagged
/// particle is an unknown of the pressure equation: a ratio near 1 says it carries the pressure
/// around it instead of a hole.
pub fn enclosed_surface_pressure_share<const D: usize>(
    particles: &Particles<D>,
    radius: f64,
    floor: f64,
) -> f64 {
    let flagged = |i: usize| particles.surface[i];
    (enclosed(particles, radius, flagged).into_iter())
        .filter(|&(_, mean)| mean > floor)
        .map(|(i, mean)| particles.pressure[i] / mean)
        .fold(1.0, f64::min)
}

/// The fluid particles for which `counted` holds and whose fluid neighbours within `radius` cover
/// every open orthant, each with the mean pressure of those neighbours.
fn enclosed<const D: usize>(
    particles: &Particles<D>,
    radius: f64,
    counted: impl Fn(usize) -> bool,
) -> Vec<(usize, f64)> {
    let fluid: Vec<bool> = (particles.kind.iter())
        .map(|&k| k == ParticleKind::Fluid)
        .collect();
    let mut list = NeighbourList::default();
    CellGrid::new().search(&particles.position, &fluid, radius, &mut list);
    (0..particles.len())
        .filter(|&i| fluid[i] && counted(i))
        .filter(|&i| {
            let offsets = (list.of(i).iter())
                .map(|&j| particles.position[j as usize] - particles.position[i]);
            covers_every_orthant(offsets)
        })
        .map(|i| {
            let around = list.of(i);
            let sum: f64 = around.iter().map(|&j| particles.pressure[j as usize]).sum();
            (i, sum / around.len() as f64)
        })
        .collect()
}

/// Front position \[m\] along axis 0 from the wall row at `x_wall` (see the module doc).
pub fn front_position<const D: usize>(particles: &Particles<D>, radius: f64, x_wall: f64) -> f64 {
    let counted = connected_fluid(particles, radius);
    (0..particles.len())
        .filter(|&i| counted[i])
        .map(|i| particles.position[i][0] - x_wall)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Column height \[m\] at the wall at `x_wall` above the floor row at `y_floor` (see the module doc).
pub fn column_height<const D: usize>(
    particles: &Particles<D>,
    radius: f64,
    spacing: f64,
    x_wall: f64,
    y_floor: f64,
) -> f64 {
    let counted = connected_fluid(particles, radius);
    (0..particles.len())
        .filter(|&i| counted[i] && particles.position[i][0] - x_wall < 1.5 * spacing)
        .map(|i| particles.position[i][1] - y_floor)
        .fold(0.0, f64::max)
}

/// Kinetic energy `Σ ½ ρ l0^D |u|²` of the fluid [J, per metre of depth in 2D].
pub fn kinetic_energy<const D: usize>(particles: &Particles<D>, density: f64, spacing: f64) -> f64 {
    let mass = density * spacing.powi(D as i32);
    reduce::sum(particles.len(), |i| {
        if particles.kind[i] == ParticleKind::Fluid {
            0.5 * mass * particles.velocity[i].norm_squared()
        } else {
            0.0
        }
    })
}

/// Largest fluid speed [m/s] (0 without fluid).
pub fn max_fluid_speed<const D: usize>(particles: &Particles<D>) -> f64 {
    reduce::max(particles.len(), |i| {
        if particles.kind[i] == ParticleKind::Fluid {
            particles.velocity[i].norm()
        } else {
            0.0
        }
    })
    .max(0.0)
}

/// Incompressibility error of the last pressure solve over inner (non-surface) fluid particles.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DensityError {
    /// Mean of `|n* − n⁰|/n⁰`.
    pub mean: f64,
    /// Maximum of `|n* − n⁰|/n⁰`.
    pub max: f64,
}

/// `|n* − n⁰|/n⁰` statistics over inner fluid particles, from the number densities stored by the
/// last step.
pub fn density_error<const D: usize>(particles: &Particles<D>, n0: f64) -> DensityError {
    let inner = |i: usize| particles.kind[i] == ParticleKind::Fluid && !particles.surface[i];
    let error = |i: usize| {
        if inner(i) {
            (particles.number_density[i] - n0).abs() / n0
        } else {
            0.0
        }
    };
    let count = reduce::sum(particles.len(), |i| if inner(i) { 1.0 } else { 0.0 });
    if count == 0.0 {
        return DensityError::default();
    }
    DensityError {
        mean: reduce::sum(particles.len(), error) / count,
        max: reduce::max(particles.len(), error),
    }
}

/// Mechanical energy of the fluid, kinetic plus potential `Σ ½ m |u|² − m g·r` [J, per metre of
/// depth in 2D]. Physically it can only decrease in a closed tank; a rise is the signature of a
/// numerical instability (the book program's energy grows before it blows up).
pub fn mechanical_energy<const D: usize>(
    particles: &Particles<D>,
    density: f64,
    spacing: f64,
    gravity: &crate::Vector<D>,
) -> f64 {
    let mass = density * spacing.powi(D as i32);
    kinetic_energy(particles, density, spacing)
        + reduce::sum(particles.len(), |i| {
            if particles.kind[i] == ParticleKind::Fluid {
                -mass * gravity.dot(&particles.position[i])
            } else {
                0.0
            }
        })
}

/// The measures of one state of a dam-break-like case, taken against the first tank's lower
/// `x` wall and floor (front and column height as in the module doc, radius
/// [`CONNECTIVITY_RADIUS`] l0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowMeasures {
    /// Front position from the wall face \[m\] (NaN without a tank).
    pub front: f64,
    /// Column height at that wall \[m\] (NaN without a tank).
    pub column_height: f64,
    /// Kinetic energy of the fluid [J, per metre of depth in 2D].
    pub kinetic_energy: f64,
    /// Kinetic plus potential energy of the fluid [J, per metre of depth in 2D].
    pub mechanical_energy: f64,
    /// Largest fluid speed [m/s].
    pub max_speed: f64,
    /// `|n* − n⁰|/n⁰` over inner fluid of the last step.
    pub density_error: DensityError,
    /// The particle-to-particle pressure noise along the floor \[Pa\] ([`floor_pressure_noise`];
    /// NaN without a tank).
    pub floor_pressure_noise: f64,
    /// The share of the fluid flagged free surface though fluid surrounds it within
    /// [`ENCLOSURE_RADIUS`] l0 ([`enclosed_surface_fraction`]).
    pub enclosed_surface: f64,
    /// The share of the fluid at `p = 0` though fluid surrounds it within [`ENCLOSURE_RADIUS`]
    /// l0 ([`enclosed_zero_pressure_fraction`]).
    pub enclosed_zero_pressure: f64,
}

impl FlowMeasures {
    /// The measures of `sim` against `tank` (a case's first: `case.tanks.first()`).
    pub fn of<const D: usize>(
        sim: &crate::Simulation<D>,
        tank: Option<&crate::case::Tank>,
    ) -> Self {
        FlowMeasures::of_state(sim.particles(), sim.parameters(), tank)
    }

    /// The measures of a state `s` (a frame read back, say) of a simulation with `parameters`.
    pub fn of_state<const D: usize>(
        s: &Particles<D>,
        p: &crate::scheme::SchemeParameters<D>,
        tank: Option<&crate::case::Tank>,
    ) -> Self {
        let l0 = p.spacing;
        let rows = tank.map(|t| t.inner_wall_rows(l0));
        let (front, column_height) = match rows {
            Some(rows) => (
                front_position(s, CONNECTIVITY_RADIUS * l0, rows[0].0),
                column_height(s, CONNECTIVITY_RADIUS * l0, l0, rows[0].0, rows[1].0),
            ),
            None => (f64::NAN, f64::NAN),
        };
        FlowMeasures {
            front,
            column_height,
            kinetic_energy: kinetic_energy(s, p.density, l0),
            mechanical_energy: mechanical_energy(s, p.density, l0, &p.gravity),
            max_speed: max_fluid_speed(s),
            density_error: density_error(s, p.reference.n0_density),
            floor_pressure_noise: tank.map_or(f64::NAN, |t| floor_pressure_noise(s, t, l0)),
            enclosed_surface: enclosed_surface_fraction(s, ENCLOSURE_RADIUS * l0),
            enclosed_zero_pressure: enclosed_zero_pressure_fraction(s, ENCLOSURE_RADIUS * l0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Vector;

    /// A fluid lattice block of `side^D` particles at unit spacing, pressure 1 everywhere but at
    /// one interior particle and one corner particle, which are at 0 and flagged surface.
    fn block<const D: usize>(side: usize) -> (Particles<D>, [usize; 2]) {
        let count = side.pow(D as u32);
        let position = (0..count)
            .map(|k| Vector::<D>::from_fn(|d, _| ((k / side.pow(d as u32)) % side) as f64))
            .collect();
        let mut particles = Particles::new(position, vec![ParticleKind::Fluid; count]);
        particles.pressure.fill(1.0);
        let centre = (0..D).map(|d| (side / 2) * side.pow(d as u32)).sum();
        for i in [centre, 0] {
            particles.pressure[i] = 0.0;
            particles.surface[i] = true;
        }
        (particles, [centre, 0])
    }

    fn enclosed_counts_the_interior_hole_only<const D: usize>() {
        let (mut particles, [centre, _]) = block::<D>(5);
        let one = 1.0 / particles.len() as f64;
        assert_eq!(enclosed_surface_fraction(&particles, 2.1), one);
        assert_eq!(enclosed_zero_pressure_fraction(&particles, 2.1), one);
        // Flagged but carrying a pressure (the empty-space condition): a flag, not a hole.
        particles.pressure[centre] = 0.5;
        assert_eq!(enclosed_surface_fraction(&particles, 2.1), one);
        assert_eq!(enclosed_zero_pressure_fraction(&particles, 2.1), 0.0);
        // Flagged, carrying half its neighbours' pressure of 1 (the corner's 0 is not among them).
        assert_eq!(enclosed_surface_pressure_share(&particles, 2.1, 0.9), 0.5);
        assert_eq!(enclosed_surface_pressure_share(&particles, 2.1, 1.0), 1.0);
        // Clamped to zero but not flagged: a hole, not a flag, in water at pressure 1.
        particles.pressure[centre] = 0.0;
        particles.surface[centre] = false;
        assert_eq!(enclosed_surface_fraction(&particles, 2.1), 0.0);
        assert_eq!(enclosed_zero_pressure_fraction(&particles, 2.1), one);
        assert_eq!(enclosed_zero_pressure_surroundings(&particles, 2.1), 1.0);
        particles.pressure.fill(0.0);
        assert_eq!(enclosed_zero_pressure_surroundings(&particles, 2.1), 0.0);
    }

    #[test]
    fn enclosed_fractions_count_the_interior_hole_only_2d() {
        enclosed_counts_the_interior_hole_only::<2>();
    }

    #[test]
    fn enclosed_fractions_count_the_interior_hole_only_3d() {
        enclosed_counts_the_interior_hole_only::<3>();
    }
}
