//! Operator implementations (formulas in the module doc of [`crate::operators`]).

use crate::neighbours::NeighbourList;
use crate::particles::Vector;
use crate::weight::WeightFunction;
use rayon::prelude::*;

/// A weight function with its effective radius `r_e` \[m\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel {
    /// Effective radius \[m\].
    pub radius: f64,
    /// Weight function.
    pub weight: WeightFunction,
}

impl Kernel {
    /// `w(r)` for this radius.
    #[inline]
    pub fn weight(&self, distance: f64) -> f64 {
        self.weight.eval(distance, self.radius)
    }
}

/// Calls `add(j, w_ij)` for every neighbour `j` of `i` with `include(j)`, in list order.
#[inline]
fn for_each_weight<const D: usize>(
    positions: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    i: usize,
    include: &impl Fn(usize) -> bool,
    mut add: impl FnMut(usize, f64),
) {
    for &j in neighbours.of(i) {
        let j = j as usize;
        if include(j) {
            let distance = (positions[j] - positions[i]).norm_squared().sqrt();
            add(j, kernel.weight(distance));
        }
    }
}

/// Number density `n_i = Σ_{j≠i, include(j)} w_ij` for every `i` with `target(i)`; 0 elsewhere.
pub fn number_density<const D: usize>(
    positions: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    target: impl Fn(usize) -> bool + Sync,
    include: impl Fn(usize) -> bool + Sync,
    out: &mut [f64],
) {
    out.par_iter_mut().enumerate().for_each(|(i, n)| {
        *n = 0.0;
        if target(i) {
            for_each_weight(positions, neighbours, kernel, i, &include, |_, w| *n += w);
        }
    });
}

/// Gradient with a per-particle base value: `(d/n⁰) Σ_j (φ_j − base_i) r_ij w_ij / |r_ij|²`
/// over neighbours with `include(j)`, for every `i` with `target(i)` (zero elsewhere).
///
/// With `base = φ` this is the standard gradient; with `base_i = min(φ_i, min_j φ_j)` it is the
/// book's minimum-pressure gradient, which keeps the pressure force repulsive.
#[allow(clippy::too_many_arguments)]
pub fn gradient_with_base<const D: usize>(
    positions: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    n0: f64,
    field: &[f64],
    base: &[f64],
    target: impl Fn(usize) -> bool + Sync,
    include: impl Fn(usize) -> bool + Sync,
    out: &mut [Vector<D>],
) {
    let a = D as f64 / n0;
    out.par_iter_mut().enumerate().for_each(|(i, g)| {
        *g = Vector::zeros();
        if !target(i) {
            return;
        }
        for &j in neighbours.of(i) {
            let j = j as usize;
            if !include(j) {
                continue;
            }
            let r_ij = positions[j] - positions[i];
            let distance2 = r_ij.norm_squared();
            let distance = distance2.sqrt();
            if distance < kernel.radius {
                let w = kernel.weight(distance);
                let p_ij = (field[j] - base[i]) / distance2;
                for d in 0..D {
                    g[d] += r_ij[d] * p_ij * w;
                }
            }
        }
        *g *= a;
    });
}

/// Standard gradient `⟨∇φ⟩_i` of a scalar field at every point, over all listed neighbours.
pub fn gradient<const D: usize>(
    positions: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    n0: f64,
    field: &[f64],
    out: &mut [Vector<D>],
) {
    gradient_with_base(
        positions,
        neighbours,
        kernel,
        n0,
        field,
        field,
        |_| true,
        |_| true,
        out,
    );
}

/// Divergence `⟨∇·u⟩_i` of a vector field at every point, over all listed neighbours.
pub fn divergence<const D: usize>(
    positions: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    n0: f64,
    field: &[Vector<D>],
    out: &mut [f64],
) {
    let a = D as f64 / n0;
    out.par_iter_mut().enumerate().for_each(|(i, div)| {
        *div = 0.0;
        for &j in neighbours.of(i) {
            let j = j as usize;
            let r_ij = positions[j] - positions[i];
            let distance2 = r_ij.norm_squared();
            let distance = distance2.sqrt();
            *div += (field[j] - field[i]).dot(&r_ij) * kernel.weight(distance) / distance2;
        }
        *div *= a;
    });
}

/// Time derivative of the number density along the motion, `Dn_i/Dt = Σ_j w′(r_ij) (r_ij·u_ij)/r_ij`
/// (`u_ij = u_j − u_i`), over neighbours with `include(j)`, for every `i` with `target(i)` (zero
/// elsewhere): the higher-order source of Khayyer & Gotoh (2009). For the standard weight this is
/// `−r_e Σ_j (r_ij·u_ij)/r³`; with the bounded weight `w′ = 0` below `r_min`.
#[allow(clippy::too_many_arguments)]
pub fn number_density_rate<const D: usize>(
    positions: &[Vector<D>],
    velocities: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    target: impl Fn(usize) -> bool + Sync,
    include: impl Fn(usize) -> bool + Sync,
    out: &mut [f64],
) {
    out.par_iter_mut().enumerate().for_each(|(i, rate)| {
        *rate = 0.0;
        if !target(i) {
            return;
        }
        for &j in neighbours.of(i) {
            let j = j as usize;
            if include(j) {
                let r_ij = positions[j] - positions[i];
                let distance = r_ij.norm_squared().sqrt();
                let slope = kernel.weight.derivative(distance, kernel.radius);
                *rate += slope * r_ij.dot(&(velocities[j] - velocities[i])) / distance;
            }
        }
    });
}

/// Laplacian of a vector field: `(2d/(λ n⁰)) Σ_{j, include(j)} (u_j − u_i) w_ij` for every `i` with
/// `target(i)` (zero elsewhere). The scheme uses it for viscosity, with the book's operation order
/// (sum of `(u_j − u_i) w`, then one multiply).
#[allow(clippy::too_many_arguments)]
pub fn laplacian<const D: usize>(
    positions: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    n0: f64,
    lambda: f64,
    field: &[Vector<D>],
    target: impl Fn(usize) -> bool + Sync,
    include: impl Fn(usize) -> bool + Sync,
    out: &mut [Vector<D>],
) {
    let a = 2.0 * D as f64 / (n0 * lambda);
    out.par_iter_mut().enumerate().for_each(|(i, lap)| {
        *lap = Vector::zeros();
        if !target(i) {
            return;
        }
        for_each_weight(positions, neighbours, kernel, i, &include, |j, w| {
            for d in 0..D {
                lap[d] += (field[j][d] - field[i][d]) * w;
            }
        });
        *lap *= a;
    });
}

/// Laplacian of a scalar field at every point, over all listed neighbours.
pub fn laplacian_scalar<const D: usize>(
    positions: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    n0: f64,
    lambda: f64,
    field: &[f64],
    out: &mut [f64],
) {
    let a = 2.0 * D as f64 / (n0 * lambda);
    out.par_iter_mut().enumerate().for_each(|(i, lap)| {
        *lap = 0.0;
        for_each_weight(positions, neighbours, kernel, i, &|_| true, |j, w| {
            *lap += (field[j] - field[i]) * w;
        });
        *lap *= a;
    });
}
