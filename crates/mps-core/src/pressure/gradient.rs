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

/// The corrected-gradient (GC) moment matrix is used only while its determinant is at least this
/// fraction of the lattice's `(n⁰/d)^d`; below it (a particle with neighbours on one side only,
/// where the matrix is nearly singular) the uncorrected `(d/n⁰) I` is used. A guard of this
/// implementation, not a constant of the paper (which inverts any non-singular matrix).
pub const CORRECTED_GRADIENT_MIN_DETERMINANT: f64 = 0.1;

/// The CMPS gradient: `a_i = −(d/(n⁰ρ)) Σ_j [(p_i + p_j) − (p̂_i + p̂_j)] r_ij w_ij / r_ij²` over fluid
/// and wall neighbours, `p̂` from [`minimum_pressure`]. The pair factor is symmetric in `i` and
/// `j`, so pair forces are equal and opposite (linear momentum is conserved); each pair still
/// repels (`p − p̂ ≥ 0`).
///
/// # References
/// Khayyer, A. & Gotoh, H. (2008), Development of CMPS method for accurate water-surface tracking
/// in breaking waves, *Coastal Engineering Journal* 50, 179–207.
#[allow(clippy::too_many_arguments)]
pub fn cmps_pressure_acceleration<const D: usize>(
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
    let scale = -(D as f64) / (n0_gradient * density);
    out.par_iter_mut().enumerate().for_each(|(i, a)| {
        *a = Vector::zeros();
        if kind[i] != ParticleKind::Fluid {
            return;
        }
        for &j in neighbours.of(i) {
            let j = j as usize;
            if !kind[j].has_pressure() {
                continue;
            }
            let r_ij = position[j] - position[i];
            let distance2 = r_ij.norm_squared();
            let w = kernel.weight(distance2.sqrt());
            let pair = (pressure[i] + pressure[j]) - (minimum[i] + minimum[j]);
            *a += r_ij * (pair * w / distance2);
        }
        *a *= scale;
    });
}

/// The corrected gradient (GC): `a_i = −(1/ρ) C_i Σ_j (p_j − p̂_i) r_ij w_ij / r_ij²` with the
/// moment matrix `C_i = (Σ_j w_ij r_ij ⊗ r_ij / r_ij²)⁻¹` over the same fluid and wall neighbours,
/// which makes the gradient of any linear field exact on any particle arrangement (on the lattice
/// `C_i = (d/n⁰) I`, the book's gradient). Where the matrix is nearly singular (see
/// [`CORRECTED_GRADIENT_MIN_DETERMINANT`]) the book's `(d/n⁰)` is used. Pair forces are not
/// antisymmetric (momentum is not conserved exactly).
///
/// # References
/// Khayyer, A. & Gotoh, H. (2011), Enhancement of stability and accuracy of the moving particle
/// semi-implicit method, *J. Comput. Phys.* 230, 3093–3118.
#[allow(clippy::too_many_arguments)]
pub fn corrected_pressure_acceleration<const D: usize>(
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
    let lattice = n0_gradient / D as f64;
    let min_det = CORRECTED_GRADIENT_MIN_DETERMINANT * lattice.powi(D as i32);
    out.par_iter_mut().enumerate().for_each(|(i, a)| {
        *a = Vector::zeros();
        if kind[i] != ParticleKind::Fluid {
            return;
        }
        let mut moment = nalgebra::SMatrix::<f64, D, D>::zeros();
        let mut sum = Vector::<D>::zeros();
        for &j in neighbours.of(i) {
            let j = j as usize;
            if !kind[j].has_pressure() {
                continue;
            }
            let r_ij = position[j] - position[i];
            let distance2 = r_ij.norm_squared();
            let w = kernel.weight(distance2.sqrt()) / distance2;
            moment += (r_ij * r_ij.transpose()) * w;
            sum += r_ij * ((pressure[j] - minimum[i]) * w);
        }
        let gradient = match moment.try_inverse() {
            Some(inverse) if determinant(&moment) >= min_det => inverse * sum,
            _ => sum / lattice,
        };
        *a = -gradient / density;
    });
}

/// The determinant of a 2×2 or 3×3 matrix.
pub(crate) fn determinant<const D: usize>(m: &nalgebra::SMatrix<f64, D, D>) -> f64 {
    match D {
        2 => m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)],
        _ => {
            m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
                - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
                + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
        }
    }
}
