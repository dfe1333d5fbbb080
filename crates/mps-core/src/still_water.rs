//! Still water: the measures of a tank of water left at rest that the still-water targets are
//! scored on (`docs/validation.md` §5 and §7), from a run's states however they were obtained (a
//! [`Simulation`] stepped in Rust or Python, or the frames it wrote).
//!
//! The water is the fluid of the start, on its lattice: its bottom row (centres within 0.01 l0 of
//! the lowest), its top row's centres at `y_top`, its depth `H = y_top − y_bottom + l0` from the
//! floor face to the surface half a spacing above the top row, and `h = H − l0/2`, the head over
//! the bottom row's centres. The vertical is the second axis, as gravity is in the cases. From
//! time `settled` on, each sample adds:
//!
//! - the largest speed of the fluid;
//! - the bottom row's mean pressure;
//! - the spatial scatter: the standard deviation over the fluid not flagged free surface of
//!   `p_i − ρ g (y_top + l0/2 − y_i)`, the pressure less the hydrostatic one from the initial
//!   surface.
//!
//! The figures ([`StillWaterFigures`]): the largest speed against the target's limit
//! `0.05 sqrt(g H)`; the time mean of the bottom row's mean against `ρ g h` and its standard
//! deviation over time (the noise), in % of `ρ g h`; the time mean of the spatial scatter in % of
//! `ρ g h`; and, at the last sample, the surface drift (the mean over the lattice's columns of
//! their highest fluid centre, less that at the start, in l0), the highest fluid centre's drift
//! (in l0) and the mean `n*/n⁰ − 1` of the fluid not flagged free surface, in %. The columns' mean
//! is the validation matrix's drift; where the top layer re-packs off the lattice (the coarse 3D
//! tank) a column left without a particle in it reads a layer low, and the highest centre, which
//! reads the top of the layer, is the tests' measure.

use crate::particles::{ParticleKind, Particles, Vector};
use crate::simulation::Simulation;
use std::collections::BTreeMap;

/// One state of the particles: every particle's arrays, in the order of the start.
#[derive(Clone, Copy, Debug)]
pub struct StillState<'a, const D: usize> {
    /// Centre positions \[m\].
    pub position: &'a [Vector<D>],
    /// Velocities \[m/s\].
    pub velocity: &'a [Vector<D>],
    /// Pressures \[Pa\].
    pub pressure: &'a [f64],
    /// Number densities `n*` of the last solve.
    pub number_density: &'a [f64],
    /// Free-surface flags.
    pub surface: &'a [bool],
}

impl<'a, const D: usize> From<&'a Particles<D>> for StillState<'a, D> {
    fn from(p: &'a Particles<D>) -> Self {
        StillState {
            position: &p.position,
            velocity: &p.velocity,
            pressure: &p.pressure,
            number_density: &p.number_density,
            surface: &p.surface,
        }
    }
}

/// The figures of a still-water run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StillWaterFigures {
    /// The fluid's largest speed from `settled` on \[m/s\].
    pub speed: f64,
    /// The target's limit on it, `0.05 sqrt(g H)` \[m/s\].
    pub speed_limit: f64,
    /// The time mean of the bottom row's mean pressure against `ρ g h` (%).
    pub bottom_error: f64,
    /// The standard deviation over time of the bottom row's mean pressure, % of `ρ g h`.
    pub bottom_noise: f64,
    /// The time mean of the spatial scatter, % of `ρ g h`.
    pub spatial_noise: f64,
    /// The surface's height (the mean over the lattice's columns of their highest fluid centre)
    /// at the last sample less at the start \[l0\].
    pub drift: f64,
    /// The highest fluid centre at the last sample less at the start \[l0\].
    pub top_drift: f64,
    /// The mean `n*/n⁰ − 1` of the fluid not flagged free surface at the last sample (%).
    pub density_error: f64,
}

/// A sample the measure cannot take.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StillInputError {
    /// An array's length is not the start's particle count.
    #[error("{name} has {len} values, the start {expected} particles: every array holds every particle, in the start's order")]
    Length {
        /// The array.
        name: &'static str,
        /// Its length.
        len: usize,
        /// The start's particle count.
        expected: usize,
    },
    /// A value of the fluid is not finite.
    #[error("{name}[{index}] = {value}: the fluid's values must be finite")]
    NotFinite {
        /// The array.
        name: &'static str,
        /// The particle.
        index: usize,
        /// The first component that is not finite.
        value: f64,
    },
    /// The time is not finite.
    #[error("time = {0}: must be a finite number")]
    Time(f64),
    /// A scale (spacing, density, gravity, n⁰) is not a positive finite number.
    #[error("{0} = {1}: must be a positive finite number")]
    Scale(&'static str, f64),
    /// The settling time is not finite.
    #[error("settled = {0}: must be a finite number")]
    Settled(f64),
    /// The start holds no fluid particle.
    #[error("the start holds no fluid particle")]
    NoFluid,
}

/// The still-water measure of a run, sample by sample.
#[derive(Clone, Debug)]
pub struct StillWater {
    particles: usize,
    fluid: Vec<usize>,
    bottom_row: Vec<usize>,
    spacing: f64,
    rho_g: f64,
    /// `y_top + l0/2`: the initial surface.
    surface_level: f64,
    /// `ρ g h`.
    head_pressure: f64,
    speed_limit: f64,
    n0: f64,
    settled: f64,
    initial_surface: f64,
    initial_top: f64,
    speed: f64,
    bottom_means: Vec<f64>,
    scatter: Vec<f64>,
    /// The last sample's surface, highest centre and density error.
    last: Option<(f64, f64, f64)>,
}

fn positive(name: &'static str, value: f64) -> Result<(), StillInputError> {
    match value.is_finite() && value > 0.0 {
        true => Ok(()),
        false => Err(StillInputError::Scale(name, value)),
    }
}

fn mean(values: impl ExactSizeIterator<Item = f64>) -> f64 {
    let n = values.len() as f64;
    values.sum::<f64>() / n
}

impl StillWater {
    /// The measure of `simulation` from its present state, the start, measuring from time
    /// `settled` \[s\] on, with the simulation's spacing, density, gravity and lattice number
    /// density.
    pub fn of<const D: usize>(
        simulation: &Simulation<D>,
        settled: f64,
    ) -> Result<Self, StillInputError> {
        let p = simulation.parameters();
        Self::checked(
            &simulation.particles().position,
            &simulation.particles().kind,
            p.spacing,
            p.density,
            p.gravity.norm(),
            p.reference.n0_density,
            settled,
        )
    }

    /// The measure of the start `position`, `kind` on a lattice of `spacing` \[m\], for a fluid
    /// of `density` \[kg/m³\] under `gravity` \[m/s²\] with the lattice number density `n0`,
    /// measuring from time `settled` \[s\] on.
    pub fn checked<const D: usize>(
        position: &[Vector<D>],
        kind: &[ParticleKind],
        spacing: f64,
        density: f64,
        gravity: f64,
        n0: f64,
        settled: f64,
    ) -> Result<Self, StillInputError> {
        positive("spacing", spacing)?;
        positive("density", density)?;
        positive("gravity", gravity)?;
        positive("n0", n0)?;
        if !settled.is_finite() {
            return Err(StillInputError::Settled(settled));
        }
        if kind.len() != position.len() {
            return Err(StillInputError::Length {
                name: "kind",
                len: kind.len(),
                expected: position.len(),
            });
        }
        let fluid: Vec<usize> = (0..kind.len())
            .filter(|&i| kind[i] == ParticleKind::Fluid)
            .collect();
        if fluid.is_empty() {
            return Err(StillInputError::NoFluid);
        }
        finite("positions", position, &fluid)?;
        let y = |i: usize| position[i][1];
        let bottom = fluid.iter().map(|&i| y(i)).fold(f64::INFINITY, f64::min);
        let top = fluid
            .iter()
            .map(|&i| y(i))
            .fold(f64::NEG_INFINITY, f64::max);
        let bottom_row = (fluid.iter().copied())
            .filter(|&i| (y(i) - bottom).abs() < 0.01 * spacing)
            .collect();
        let rho_g = density * gravity;
        let surface_level = top + 0.5 * spacing;
        Ok(StillWater {
            particles: position.len(),
            initial_surface: column_surface(position, &fluid, spacing),
            initial_top: top,
            fluid,
            bottom_row,
            spacing,
            rho_g,
            surface_level,
            head_pressure: rho_g * (surface_level - bottom),
            speed_limit: 0.05 * (gravity * (top - bottom + spacing)).sqrt(),
            n0,
            settled,
            speed: 0.0,
            bottom_means: Vec::new(),
            scatter: Vec::new(),
            last: None,
        })
    }

    /// Adds the state at `time` \[s\]: from `settled` on to the time series, and as the last state
    /// to the drift and the density error.
    pub fn record<const D: usize>(&mut self, time: f64, s: StillState<'_, D>) {
        if time >= self.settled {
            let fluid = self.fluid.iter();
            self.speed = (fluid.map(|&i| s.velocity[i].norm())).fold(self.speed, f64::max);
            self.bottom_means
                .push(mean(self.bottom_row.iter().map(|&i| s.pressure[i])));
            let deviation: Vec<f64> = (self.fluid.iter())
                .filter(|&&i| !s.surface[i])
                .map(|&i| s.pressure[i] - self.rho_g * (self.surface_level - s.position[i][1]))
                .collect();
            let m = mean(deviation.iter().copied());
            let variance = mean(deviation.iter().map(|d| (d - m).powi(2)));
            self.scatter.push(variance.sqrt());
        }
        let inner: Vec<f64> = (self.fluid.iter())
            .filter(|&&i| !s.surface[i])
            .map(|&i| s.number_density[i] / self.n0 - 1.0)
            .collect();
        let density = mean(inner.into_iter());
        let surface = column_surface(s.position, &self.fluid, self.spacing);
        let top = (self.fluid.iter().map(|&i| s.position[i][1])).fold(f64::NEG_INFINITY, f64::max);
        self.last = Some((surface, top, density));
    }

    /// [`Self::record`] after checking the state: every array of the start's length, the fluid's
    /// values and the time finite.
    pub fn checked_record<const D: usize>(
        &mut self,
        time: f64,
        state: StillState<'_, D>,
    ) -> Result<(), StillInputError> {
        if !time.is_finite() {
            return Err(StillInputError::Time(time));
        }
        let lengths = [
            ("positions", state.position.len()),
            ("velocities", state.velocity.len()),
            ("pressure", state.pressure.len()),
            ("number_density", state.number_density.len()),
            ("surface", state.surface.len()),
        ];
        if let Some(&(name, len)) = lengths.iter().find(|(_, len)| *len != self.particles) {
            return Err(StillInputError::Length {
                name,
                len,
                expected: self.particles,
            });
        }
        finite("positions", state.position, &self.fluid)?;
        finite("velocities", state.velocity, &self.fluid)?;
        let scalars = |name, values: &[f64]| {
            let bad = self.fluid.iter().find(|&&i| !values[i].is_finite());
            bad.map_or(Ok(()), |&index| {
                Err(StillInputError::NotFinite {
                    name,
                    index,
                    value: values[index],
                })
            })
        };
        scalars("pressure", state.pressure)?;
        scalars("number_density", state.number_density)?;
        self.record(time, state);
        Ok(())
    }

    /// The figures, or None before a sample from `settled` on.
    pub fn figures(&self) -> Option<StillWaterFigures> {
        let (surface, top, density) = self.last?;
        if self.bottom_means.is_empty() {
            return None;
        }
        let bottom = mean(self.bottom_means.iter().copied());
        let variance = mean(self.bottom_means.iter().map(|m| (m - bottom).powi(2)));
        let rho_g_h = self.head_pressure;
        Some(StillWaterFigures {
            speed: self.speed,
            speed_limit: self.speed_limit,
            bottom_error: 100.0 * (bottom - rho_g_h) / rho_g_h,
            bottom_noise: 100.0 * variance.sqrt() / rho_g_h,
            spatial_noise: 100.0 * self.scatter.iter().sum::<f64>()
                / self.scatter.len() as f64
                / rho_g_h,
            drift: (surface - self.initial_surface) / self.spacing,
            top_drift: (top - self.initial_top) / self.spacing,
            density_error: 100.0 * density,
        })
    }
}

/// The first fluid particle with a component of `values` that is not finite.
fn finite<const D: usize>(
    name: &'static str,
    values: &[Vector<D>],
    fluid: &[usize],
) -> Result<(), StillInputError> {
    for &index in fluid {
        if let Some(&value) = values[index].iter().find(|v| !v.is_finite()) {
            return Err(StillInputError::NotFinite { name, index, value });
        }
    }
    Ok(())
}

/// The mean over the lattice's columns (the horizontal coordinates rounded to whole spacings) of
/// their highest fluid centre \[m\].
fn column_surface<const D: usize>(position: &[Vector<D>], fluid: &[usize], spacing: f64) -> f64 {
    let mut columns: BTreeMap<[i64; D], f64> = BTreeMap::new();
    for &i in fluid {
        let r = position[i];
        let key = std::array::from_fn(|d| match d {
            1 => 0,
            _ => (r[d] / spacing).round() as i64,
        });
        let top = columns.entry(key).or_insert(f64::NEG_INFINITY);
        *top = top.max(r[1]);
    }
    mean(columns.values().copied())
}

#[cfg(test)]
mod tests {
    use super::*;

    const L0: f64 = 0.01;
    const RHO_G: f64 = 1000.0 * 9.8;

    /// A block of fluid `n` particles a side on the lattice, its bottom row at y = 0, over a row
    /// of wall particles, at rest, with the hydrostatic pressure from the surface half a spacing
    /// above its top row, the lattice number density and the top row flagged surface.
    fn tank<const D: usize>(n: usize) -> Particles<D> {
        let (mut position, mut kind) = (Vec::new(), Vec::new());
        let cells = (0..D).fold(1, |c, _| c * n);
        for k in 0..cells {
            let mut rest = k;
            let r = Vector::<D>::from_fn(|_, _| {
                let c = rest % n;
                rest /= n;
                c as f64 * L0
            });
            position.push(r);
            kind.push(ParticleKind::Fluid);
            if r[1] == 0.0 {
                position.push(r - Vector::<D>::from_fn(|d, _| if d == 1 { L0 } else { 0.0 }));
                kind.push(ParticleKind::Wall);
            }
        }
        let mut p = Particles::new(position, kind);
        let surface = (n as f64 - 0.5) * L0;
        for i in 0..p.len() {
            let y = p.position[i][1];
            p.pressure[i] = RHO_G * (surface - y);
            p.number_density[i] = 6.0;
            p.surface[i] = p.kind[i] == ParticleKind::Fluid && y > (n as f64 - 1.5) * L0;
        }
        p
    }

    fn measure<const D: usize>(start: &Particles<D>, settled: f64) -> StillWater {
        StillWater::checked(&start.position, &start.kind, L0, 1000.0, 9.8, 6.0, settled).unwrap()
    }

    fn hydrostatic_water_reads_no_error_and_a_raised_surface_its_drift<const D: usize>() {
        let start = tank::<D>(6);
        let mut still = measure(&start, 1.0);
        assert_eq!(still.figures(), None, "no sample yet");
        let mut moving = start.clone();
        moving.velocity[0][0] = 0.5;
        still.record(0.5, (&moving).into());
        assert_eq!(still.figures(), None, "no sample from `settled` on");
        let mut state = start.clone();
        let top = state.len() - 1;
        assert_eq!(state.kind[top], ParticleKind::Fluid);
        state.velocity[top][1] = 0.02;
        for i in 0..state.len() {
            if state.kind[i] == ParticleKind::Fluid {
                state.position[i][1] += 0.5 * L0;
                state.number_density[i] = 6.3;
            }
        }
        // The scatter is measured against the initial surface: a raised column reads its
        // hydrostatic pressure half a spacing low everywhere, which is no scatter.
        state
            .pressure
            .iter_mut()
            .for_each(|p| *p -= 0.5 * L0 * RHO_G);
        still.record(1.0, (&state).into());
        let f = still.figures().unwrap();
        let h = 5.5 * L0;
        assert_eq!(f.speed, 0.02, "the speed before `settled` is not counted");
        assert!((f.speed_limit - 0.05 * (9.8 * 6.0 * L0).sqrt()).abs() < 1e-15);
        assert!(
            (f.bottom_error - 100.0 * (-0.5 * L0 / h)).abs() < 1e-9,
            "{f:?}"
        );
        assert_eq!(f.bottom_noise, 0.0);
        assert!(f.spatial_noise.abs() < 1e-9, "{f:?}");
        assert!((f.drift - 0.5).abs() < 1e-12, "{f:?}");
        assert!((f.top_drift - 0.5).abs() < 1e-12, "{f:?}");
        assert!((f.density_error - 5.0).abs() < 1e-9, "{f:?}");
    }

    #[test]
    fn hydrostatic_water_reads_no_error_and_a_raised_surface_its_drift_2d_and_3d() {
        hydrostatic_water_reads_no_error_and_a_raised_surface_its_drift::<2>();
        hydrostatic_water_reads_no_error_and_a_raised_surface_its_drift::<3>();
    }

    /// A top particle moved to its neighbour's column, 0.3 l0 up: the highest centre rises by
    /// 0.3 l0; of the 5 columns, the one it left reads a layer low and the one it joined 0.3 l0
    /// high.
    #[test]
    fn a_top_particle_off_its_column_moves_the_columns_mean_and_the_highest_centre() {
        let start = tank::<2>(5);
        let mut still = measure(&start, 0.0);
        let mut state = start.clone();
        let top = (0..state.len())
            .find(|&i| state.position[i] == Vector::<2>::new(2.0 * L0, 4.0 * L0))
            .unwrap();
        state.position[top] += Vector::<2>::new(L0, 0.3 * L0);
        still.record(0.0, (&state).into());
        let f = still.figures().unwrap();
        assert!((f.top_drift - 0.3).abs() < 1e-12, "{f:?}");
        assert!((f.drift - (0.3 - 1.0) / 5.0).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn the_bottom_rows_mean_over_time_gives_the_error_and_the_noise() {
        let start = tank::<2>(4);
        let mut still = measure(&start, 0.0);
        let h = 3.5 * L0;
        for offset in [0.02, -0.01] {
            let mut state = start.clone();
            state
                .pressure
                .iter_mut()
                .for_each(|p| *p += offset * RHO_G * h);
            still.record(1.0, (&state).into());
        }
        let f = still.figures().unwrap();
        assert!((f.bottom_error - 0.5).abs() < 1e-9, "{f:?}");
        assert!((f.bottom_noise - 1.5).abs() < 1e-9, "{f:?}");
        assert!(f.spatial_noise.abs() < 1e-9, "{f:?}");
        // One inner particle 1 % of ρgh high: the scatter of the inner fluid (12 particles in 2D
        // with the top row flagged) is that particle's deviation from their mean.
        let mut state = start.clone();
        let inner = (0..state.len())
            .find(|&i| state.kind[i] == ParticleKind::Fluid && !state.surface[i])
            .unwrap();
        state.pressure[inner] += 0.01 * RHO_G * h;
        let mut still = measure(&start, 0.0);
        still.record(0.0, (&state).into());
        let std = 0.01 * (11.0f64).sqrt() / 12.0;
        let f = still.figures().unwrap();
        assert!((f.spatial_noise - 100.0 * std).abs() < 1e-9, "{f:?}");
    }

    #[test]
    fn bad_input_is_refused_naming_it() {
        let start = tank::<2>(3);
        let refused = |spacing, density, gravity, n0, settled| {
            StillWater::checked(
                &start.position,
                &start.kind,
                spacing,
                density,
                gravity,
                n0,
                settled,
            )
            .unwrap_err()
            .to_string()
        };
        assert_eq!(
            refused(0.0, 1000.0, 9.8, 6.0, 1.0),
            "spacing = 0: must be a positive finite number"
        );
        assert!(refused(L0, 1000.0, -9.8, 6.0, 1.0).starts_with("gravity = -9.8"));
        assert!(refused(L0, 1000.0, 9.8, 6.0, f64::NAN).starts_with("settled = NaN"));
        let walls = vec![ParticleKind::Wall; start.len()];
        let none = StillWater::checked(&start.position, &walls, L0, 1e3, 9.8, 6.0, 1.0);
        assert_eq!(none.unwrap_err(), StillInputError::NoFluid);
        let mut still = measure(&start, 0.0);
        let mut state = start.clone();
        state.pressure.pop();
        let e = still.checked_record(0.0, (&state).into()).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "pressure has {} values, the start {} particles: every array holds every particle, in the start's order",
                start.len() - 1,
                start.len()
            )
        );
        let mut state = start.clone();
        state.velocity[2][1] = f64::INFINITY;
        let e = still.checked_record(0.0, (&state).into()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "velocities[2] = inf: the fluid's values must be finite"
        );
        let e = still.checked_record(f64::NAN, (&start).into()).unwrap_err();
        assert_eq!(e.to_string(), "time = NaN: must be a finite number");
    }
}
