//! The MPS differential operators over any point set (Koshizuka & Oka 1996).
//!
//! With `d` the dimension, `r_ij = r_j − r_i`, `w_ij = w(|r_ij|, r_e)`:
//!
//! - number density `n_i = Σ_{j≠i} w_ij`;
//! - gradient `⟨∇φ⟩_i = (d/n⁰) Σ_{j≠i} (φ_j − φ̂_i) r_ij w_ij / |r_ij|²` with `φ̂_i = φ_i` (standard)
//!   or a per-particle base value (the minimum-pressure gradient);
//! - divergence `⟨∇·u⟩_i = (d/n⁰) Σ_{j≠i} (u_j − u_i)·r_ij w_ij / |r_ij|²`;
//! - Laplacian `⟨∇²φ⟩_i = (2d/(λ n⁰)) Σ_{j≠i} (φ_j − φ_i) w_ij`;
//! - rate of the number density `Dn_i/Dt = Σ_{j≠i} w′(|r_ij|) (r_ij·(u_j − u_i))/|r_ij|`.
//!
//! Each function loops over the given [`NeighbourList`](crate::neighbours::NeighbourList) (built for a radius ≥ `r_e`; pairs beyond
//! `r_e` weigh 0), writes only slot `i` of its output (gather-only, so thread-count independent) and
//! takes an `include(j)` filter where the scheme needs to exclude kinds of neighbours.
//!
//! Exactness on a perfect lattice (tests below, D = 2 and 3): the gradient of a linear field is exact,
//! the Laplacian of `|x|²` is `2d` and of a constant 0, interior number density equals `n⁰`.

mod kernels;
mod points;

pub use kernels::{
    divergence, gradient, gradient_with_base, laplacian, laplacian_scalar, number_density,
    number_density_rate, Kernel,
};
pub use points::{PointSet, PointSetError};

#[cfg(test)]
pub(crate) mod tests;
