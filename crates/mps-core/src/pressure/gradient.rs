//! The minimum-pressure gradient of the book (`setMinimumPressure`, `calPressureGradient`):
//! `p̂_i = min(p_i, min_j p_j)` over fluid and wall neighbours within the gradient radius, then
//! `a_i = −(d/(n⁰ ρ)) Σ_j (p_j − p̂_i) r_ij w_ij / |r_ij|²` over fluid and wall neighbours.
//! Using `p̂_i` keeps every pair force repulsive.

use crate::neighbours::{Cutoff, NeighbourList};
use crate::operators::{gradient_with_base, Kernel};
use crate::particles::{ParticleKind, Vector};
use rayon::prelude::*;

/// `p̂_i` for fluid and wall particles (0 for others).
pub fn minimum_pressure<const D: usize>(
    position: &[Vector<D>],
    kind: &[ParticleKind],
    neighbours: &NeighbourList,
    radius: f64,
    pressure: &[f64],
    out: &mut [f64],
) {
    let cutoff = Cutoff::new(radius);
    out.par_iter_mut().enumerate().for_each(|(i, p_min)| {
        *p_min = 0.0;
        if !kind[i].has_pressure() {
            return;
        }
        // Without branches on the tests (their outcomes follow no pattern a branch predictor
        // learns): each neighbour's pressure is selected or not.
        let mut lowest = pressure[i];
        for &j in neighbours.of(i) {
            let j = j as usize;
            let take = kind[j].has_pressure()
                & cutoff.contains((position[j] - position[i]).norm_squared())
                & (lowest > pressure[j]);
            lowest = if take { pressure[j] } else { lowest };
        }
        *p_min = lowest;
    });
}

/// Pressure acceleration `−⟨∇p⟩_i/ρ` of fluid particles with the minimum-pressure base (zero for
/// other kinds).
#[allow(clippy::too_many_arguments)]
pub fn pressure_acceleration<const D: usize>(
    position: &[Vector<D>],
    kind: &[ParticleKind],
    neighbours: &NeighbourList,
    kernel: Kernel,
    n0_gradient: f64,
    density: f64,
    pressure: &[f64],
    minimum: &[f64],
    out: &mut [Vector<D>],
) {
    gradient_with_base(
        position,
        neighbours,
        kernel,
        n0_gradient,
        pressure,
        minimum,
        |i| kind[i] == ParticleKind::Fluid,
        |j| kind[j].has_pressure(),
        out,
    );
    out.par_iter_mut().for_each(|a| *a = -*a / density);
}
