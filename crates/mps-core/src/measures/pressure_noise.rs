//! The particle-to-particle noise of the pressure field along the floor: how far each bottom-row
//! particle's pressure lies from the linear field that best fits its neighbours' pressures.
//!
//! A smooth field, the hydrostatic gradient across the rows or the rise of the pressure towards an
//! impact, is linear over a neighbourhood and leaves no deviation; what remains is the scatter from
//! one particle to the next, the noise a probe or a plot of the field shows.

use crate::case::Tank;
use crate::neighbours::{CellGrid, NeighbourList};
use crate::particles::{ParticleKind, Particles, Vector};
use crate::pressure::gradient::determinant;

/// The fluid rows along a tank's floor whose pressure noise the flow measures report
/// ([`super::FlowMeasures::floor_pressure_noise`]).
pub const FLOOR_ROWS: usize = 2;
/// The radius of those rows' linear fits, in l0.
pub const FLOOR_FIT_RADIUS: f64 = 2.1;

/// The least spread of a particle's neighbours for its fit to be taken: the determinant of the
/// covariance of their offsets (a mean over the neighbours) must be at least `(MIN_SPREAD l0²)^D`.
/// Two rows of a lattice give about 0.4 l0⁴ in 2D; neighbours nearly on one line give a fit that
/// extrapolates across it, and such a particle is not counted.
pub const MIN_SPREAD: f64 = 0.05;

/// For each particle, its pressure's deviation \[Pa\] from the least-squares linear fit
/// `p ≈ a + g·(r − r_i)` of the pressures of its neighbours, evaluated at its own centre (`p_i − a`),
/// or `None` where it is not counted. Counted are the fluid particles of the bottom `rows` rows:
/// centres below `floor + (rows + ½) spacing` along `y` (axis 1, the vertical of the default
/// gravity in 2D and 3D), `floor` being the height of the centres of the floor's top wall row.
/// Their neighbours are the other such particles within `radius`; a particle needs at least
/// `D + 1` of them, spread as [`MIN_SPREAD`] asks.
pub fn bottom_pressure_deviations<const D: usize>(
    particles: &Particles<D>,
    floor: f64,
    rows: usize,
    spacing: f64,
    radius: f64,
) -> Vec<Option<f64>> {
    let top = floor + (rows as f64 + 0.5) * spacing;
    let counted: Vec<bool> = (0..particles.len())
        .map(|i| particles.kind[i] == ParticleKind::Fluid && particles.position[i][1] < top)
        .collect();
    let mut list = NeighbourList::default();
    CellGrid::new().search(&particles.position, &counted, radius, &mut list);
    let min_det = (MIN_SPREAD * spacing * spacing).powi(D as i32);
    (0..particles.len())
        .map(|i| {
            let around = list.of(i);
            if !counted[i] || around.len() < D + 1 {
                return None;
            }
            let m = around.len() as f64;
            let offset = |j: u32| particles.position[j as usize] - particles.position[i];
            let pressure = |j: u32| particles.pressure[j as usize];
            let mean_offset = around.iter().map(|&j| offset(j)).sum::<Vector<D>>() / m;
            let mean_pressure = around.iter().map(|&j| pressure(j)).sum::<f64>() / m;
            let mut covariance = nalgebra::SMatrix::<f64, D, D>::zeros();
            let mut moment = Vector::<D>::zeros();
            for &j in around {
                let d = offset(j) - mean_offset;
                covariance += d * d.transpose() / m;
                moment += d * ((pressure(j) - mean_pressure) / m);
            }
            if determinant(&covariance) < min_det {
                return None;
            }
            let slope = covariance.try_inverse()? * moment;
            Some(particles.pressure[i] - (mean_pressure - slope.dot(&mean_offset)))
        })
        .collect()
}

/// The root mean square \[Pa\] of [`bottom_pressure_deviations`] over the particles counted;
/// `None` when none is.
pub fn bottom_pressure_noise<const D: usize>(
    particles: &Particles<D>,
    floor: f64,
    rows: usize,
    spacing: f64,
    radius: f64,
) -> Option<f64> {
    let deviations = bottom_pressure_deviations(particles, floor, rows, spacing, radius);
    let (count, squares) =
        (deviations.iter().flatten()).fold((0usize, 0.0), |(n, s), d| (n + 1, s + d * d));
    (count > 0).then(|| (squares / count as f64).sqrt())
}

/// [`bottom_pressure_noise`] \[Pa\] of the [`FLOOR_ROWS`] fluid rows above `tank`'s floor, fit
/// radius [`FLOOR_FIT_RADIUS`] l0; NaN when no particle is counted.
pub fn floor_pressure_noise<const D: usize>(
    particles: &Particles<D>,
    tank: &Tank,
    spacing: f64,
) -> f64 {
    let floor = tank.inner_wall_rows(spacing)[1].0;
    bottom_pressure_noise(
        particles,
        floor,
        FLOOR_ROWS,
        spacing,
        FLOOR_FIT_RADIUS * spacing,
    )
    .unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RADIUS: f64 = 2.1;

    /// A fluid lattice at unit spacing, `side` particles along every horizontal axis and 4 rows
    /// from height `y` = 1 (the floor's wall row at 0), pressure `field(r)`.
    fn tank<const D: usize>(side: usize, field: impl Fn(&Vector<D>) -> f64) -> Particles<D> {
        let count = side.pow(D as u32 - 1) * 5;
        let position: Vec<Vector<D>> = (0..count)
            .map(|k| {
                let mut rest = k;
                Vector::<D>::from_fn(|d, _| {
                    let n = if d == 1 { 5 } else { side };
                    let c = rest % n;
                    rest /= n;
                    c as f64
                })
            })
            .collect();
        let kind = (position.iter())
            .map(|r| match r[1] {
                0.0 => ParticleKind::Wall,
                _ => ParticleKind::Fluid,
            })
            .collect();
        let mut particles = Particles::new(position, kind);
        particles.pressure = particles.position.iter().map(field).collect();
        particles
    }

    fn linear<const D: usize>(r: &Vector<D>) -> f64 {
        1000.0 + (0..D).map(|d| (d as f64 + 2.0) * 37.0 * r[d]).sum::<f64>()
    }

    fn a_linear_field_has_no_noise<const D: usize>() {
        let particles = tank::<D>(9, linear);
        let deviations = bottom_pressure_deviations(&particles, 0.0, 2, 1.0, RADIUS);
        for (i, d) in deviations.iter().enumerate() {
            let height = particles.position[i][1];
            // The two fluid rows above the wall row count, the wall and the rows above do not.
            assert_eq!(d.is_some(), height == 1.0 || height == 2.0, "particle {i}");
            if let Some(d) = d {
                assert!(d.abs() < 1e-9, "particle {i}: {d}");
            }
        }
        assert!(bottom_pressure_noise(&particles, 0.0, 2, 1.0, RADIUS).unwrap() < 1e-9);
    }

    fn a_spike_deviates_by_its_height<const D: usize>() {
        let spike = |r: &Vector<D>| (0..D).all(|d| r[d] == if d == 1 { 1.0 } else { 4.0 });
        let particles = tank::<D>(9, |r| linear(r) + if spike(r) { 50.0 } else { 0.0 });
        let deviations = bottom_pressure_deviations(&particles, 0.0, 2, 1.0, RADIUS);
        let k = particles.position.iter().position(spike).unwrap();
        // Its neighbours lie on the linear field: its fit is that field.
        assert!((deviations[k].unwrap() - 50.0).abs() < 1e-9);
        // The spike enters only the fits of the particles it neighbours.
        for (i, d) in deviations.iter().enumerate() {
            let far = (particles.position[i] - particles.position[k]).norm() >= RADIUS;
            if let (Some(d), true) = (d, far) {
                assert!(d.abs() < 1e-9, "particle {i}: {d}");
            }
        }
        let noise = bottom_pressure_noise(&particles, 0.0, 2, 1.0, RADIUS).unwrap();
        let counted = deviations.iter().flatten().count() as f64;
        assert!(noise >= 50.0 / counted.sqrt() && noise < 50.0, "{noise}");
        // Pressures above the bottom rows do not count.
        let mut high = particles.clone();
        for i in 0..high.len() {
            if high.position[i][1] > 2.0 {
                high.pressure[i] = -1e6 * i as f64;
            }
        }
        assert_eq!(
            bottom_pressure_noise(&high, 0.0, 2, 1.0, RADIUS),
            Some(noise)
        );
    }

    #[test]
    fn a_linear_field_has_no_noise_2d() {
        a_linear_field_has_no_noise::<2>();
    }

    #[test]
    fn a_linear_field_has_no_noise_3d() {
        a_linear_field_has_no_noise::<3>();
    }

    #[test]
    fn a_spike_deviates_by_its_height_2d() {
        a_spike_deviates_by_its_height::<2>();
    }

    #[test]
    fn a_spike_deviates_by_its_height_3d() {
        a_spike_deviates_by_its_height::<3>();
    }

    #[test]
    fn particles_on_one_line_are_not_counted() {
        // One row: every neighbourhood is collinear, no fit is taken.
        let particles = tank::<2>(9, linear);
        let deviations = bottom_pressure_deviations(&particles, 0.0, 1, 1.0, RADIUS);
        assert!(deviations.iter().all(Option::is_none));
        assert_eq!(bottom_pressure_noise(&particles, 0.0, 1, 1.0, RADIUS), None);
    }
}
