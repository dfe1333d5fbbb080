//! Operators are exact on a perfect lattice (D = 2 and 3).

use super::*;
use crate::neighbours::{CellGrid, NeighbourList};
use crate::particles::Vector;
use crate::weight::{ReferenceValues, WeightFunction};

/// The lattice spacing of the operator tests.
pub(crate) const L0: f64 = 0.1;

/// A (2·half+1)^D lattice of spacing L0 with its neighbour list at 3.1 l0 and the indices of the
/// particles whose 3.1 l0 neighbourhood is complete.
pub(crate) fn lattice<const D: usize>(half: i32) -> (Vec<Vector<D>>, NeighbourList, Vec<usize>) {
    let side = (2 * half + 1) as usize;
    let count = side.pow(D as u32);
    let positions: Vec<Vector<D>> = (0..count)
        .map(|mut k| {
            let mut p = Vector::<D>::zeros();
            for d in 0..D {
                p[d] = L0 * f64::from((k % side) as i32 - half);
                k /= side;
            }
            p
        })
        .collect();
    let mut list = NeighbourList::default();
    CellGrid::new().search(&positions, &vec![true; count], 3.1 * L0, &mut list);
    let interior = (0..count)
        .filter(|&i| {
            positions[i]
                .iter()
                .all(|x| x.abs() <= L0 * f64::from(half - 4) + 1e-12)
        })
        .collect();
    (positions, list, interior)
}

/// A deterministic stream of pseudo-random numbers in [−0.5, 0.5) (a 64-bit LCG) from `seed`.
pub(crate) fn uniform_noise(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// The standard weight at `ratio · L0`.
pub(crate) fn kernel(ratio: f64) -> Kernel {
    Kernel {
        radius: ratio * L0,
        weight: WeightFunction::Standard,
    }
}

/// The lattice values at the book's radii (2.1, 2.1, 3.1 L0).
pub(crate) fn reference<const D: usize>() -> ReferenceValues {
    ReferenceValues::lattice::<D>(L0, WeightFunction::Standard, 2.1 * L0, 2.1 * L0, 3.1 * L0)
}

fn interior_number_density_equals_n0<const D: usize>() {
    let (pos, list, interior) = lattice::<D>(6);
    let mut n = vec![0.0; pos.len()];
    number_density(&pos, &list, kernel(2.1), |_| true, |_| true, &mut n);
    for &i in &interior {
        assert!(
            (n[i] - reference::<D>().n0_density).abs() < 1e-12,
            "n = {}",
            n[i]
        );
    }
}

fn gradient_is_exact_for_linear_field<const D: usize>() {
    let (pos, list, interior) = lattice::<D>(6);
    let slope = Vector::<D>::from_fn(|d, _| 0.5 + d as f64);
    let field: Vec<f64> = pos.iter().map(|p| 3.0 + slope.dot(p)).collect();
    let mut g = vec![Vector::zeros(); pos.len()];
    gradient(
        &pos,
        &list,
        kernel(2.1),
        reference::<D>().n0_gradient,
        &field,
        &mut g,
    );
    for &i in &interior {
        assert!((g[i] - slope).norm() < 1e-10, "gradient {:?}", g[i]);
    }
}

fn laplacian_of_square_is_twice_dimension<const D: usize>() {
    let (pos, list, interior) = lattice::<D>(7);
    let r = reference::<D>();
    let square: Vec<f64> = pos.iter().map(|p| p.norm_squared()).collect();
    let constant = vec![4.2; pos.len()];
    let mut lap = vec![0.0; pos.len()];
    laplacian_scalar(
        &pos,
        &list,
        kernel(3.1),
        r.n0_laplacian,
        r.lambda,
        &square,
        &mut lap,
    );
    for &i in &interior {
        assert!(
            (lap[i] - 2.0 * D as f64).abs() < 1e-9,
            "laplacian {}",
            lap[i]
        );
    }
    laplacian_scalar(
        &pos,
        &list,
        kernel(3.1),
        r.n0_laplacian,
        r.lambda,
        &constant,
        &mut lap,
    );
    assert!(interior.iter().all(|&i| lap[i] == 0.0));
}

fn divergence_of_linear_field_is_its_trace<const D: usize>() {
    let (pos, list, interior) = lattice::<D>(6);
    let u: Vec<Vector<D>> = pos
        .iter()
        .map(|p| Vector::from_fn(|d, _| (d as f64 + 1.0) * p[d]))
        .collect();
    let mut div = vec![0.0; pos.len()];
    divergence(
        &pos,
        &list,
        kernel(2.1),
        reference::<D>().n0_gradient,
        &u,
        &mut div,
    );
    let trace: f64 = (1..=D).map(|k| k as f64).sum();
    for &i in &interior {
        assert!((div[i] - trace).abs() < 1e-10, "divergence {}", div[i]);
    }
}

#[test]
fn interior_number_density_equals_n0_2d() {
    interior_number_density_equals_n0::<2>();
}
#[test]
fn interior_number_density_equals_n0_3d() {
    interior_number_density_equals_n0::<3>();
}
#[test]
fn gradient_is_exact_for_linear_field_on_lattice_2d() {
    gradient_is_exact_for_linear_field::<2>();
}
#[test]
fn gradient_is_exact_for_linear_field_on_lattice_3d() {
    gradient_is_exact_for_linear_field::<3>();
}
#[test]
fn laplacian_of_square_is_2d_and_of_constant_is_0_2d() {
    laplacian_of_square_is_twice_dimension::<2>();
}
#[test]
fn laplacian_of_square_is_2d_and_of_constant_is_0_3d() {
    laplacian_of_square_is_twice_dimension::<3>();
}
#[test]
fn divergence_of_linear_field_is_its_trace_2d() {
    divergence_of_linear_field_is_its_trace::<2>();
}
#[test]
fn divergence_of_linear_field_is_its_trace_3d() {
    divergence_of_linear_field_is_its_trace::<3>();
}
