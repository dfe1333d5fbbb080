//! The accuracy options' formulas pinned on lattices and jittered point sets, D = 2 and 3: the
//! number-density rate (HS, ECS), the higher-order Laplacian (HL), the CMPS and corrected (GC)
//! gradients, the empty-space surface condition, the bulk viscosity.

use super::*;
use crate::free_surface::{PressureRole, SurfaceCondition};
use crate::neighbours::{CellGrid, NeighbourList};
use crate::operators::tests::{kernel, lattice, reference, L0};
use crate::operators::{number_density, number_density_rate, Kernel};
use crate::particles::{ParticleKind, Vector};
use crate::weight::WeightFunction;

/// A lattice moved by a deterministic jitter of up to `amplitude · l0` per component.
fn jittered<const D: usize>(
    half: i32,
    amplitude: f64,
) -> (Vec<Vector<D>>, NeighbourList, Vec<usize>) {
    let (mut pos, _, interior) = lattice::<D>(half);
    for (k, p) in pos.iter_mut().enumerate() {
        for d in 0..D {
            let phase = (k * 7 + d * 13) as f64;
            p[d] += amplitude * L0 * (phase * 1.618).sin();
        }
    }
    let mut list = NeighbourList::default();
    CellGrid::new().search(&pos, &vec![true; pos.len()], 3.1 * L0, &mut list);
    (pos, list, interior)
}

fn rate_is_the_time_derivative_of_the_number_density<const D: usize>() {
    // Dn/Dt along u(x) equals a centred difference of n along the motion, on a jittered set.
    let (pos, list, interior) = jittered::<D>(5, 0.1);
    let u: Vec<Vector<D>> = pos
        .iter()
        .map(|p| Vector::from_fn(|d, _| (p[(d + 1) % D] * 3.0).sin() - 0.5 * p[d]))
        .collect();
    let k = kernel(2.1);
    let mut rate = vec![0.0; pos.len()];
    number_density_rate(&pos, &u, &list, k, |_| true, |_| true, &mut rate);
    let density_at = |delta: f64| {
        let moved: Vec<Vector<D>> = pos.iter().zip(&u).map(|(p, v)| p + v * delta).collect();
        let mut n = vec![0.0; pos.len()];
        number_density(&moved, &list, k, |_| true, |_| true, &mut n);
        n
    };
    let delta = 1e-6;
    let (ahead, behind) = (density_at(delta), density_at(-delta));
    for &i in &interior {
        let difference = (ahead[i] - behind[i]) / (2.0 * delta);
        assert!(
            (rate[i] - difference).abs() < 1e-5 * difference.abs().max(1.0),
            "particle {i}: rate {} against {difference}",
            rate[i]
        );
    }
    // A uniform compression u = −c x on the lattice: Dn/Dt = c d K > 0, and the HS source is
    // positive (a compressed particle gets a pressure maximum).
    let (pos, list, interior) = lattice::<D>(5);
    let c = 0.3;
    let u: Vec<Vector<D>> = pos.iter().map(|p| -p * c).collect();
    number_density_rate(&pos, &u, &list, k, |_| true, |_| true, &mut rate);
    let expected = c * D as f64 * reference::<D>().variational;
    let kind = vec![ParticleKind::Fluid; pos.len()];
    let n0 = reference::<D>().n0_density;
    let n = vec![n0; pos.len()];
    let (dt, mut scratch, mut b) = (1e-3, Vec::new(), vec![0.0; pos.len()]);
    let start_density: Vec<f64> = vec![1.02 * n0; pos.len()];
    let start_rate = vec![-0.5; pos.len()];
    let inputs = SourceInputs {
        dt,
        n0,
        number_density: &n,
        position: &pos,
        velocity: &u,
        neighbours: &list,
        density_kernel: k,
        gradient_kernel: k,
        n0_gradient: n0,
        kind: &kind,
        start_density: &start_density,
        start_rate: &start_rate,
    };
    SourceTerm::HigherOrder {}.evaluate(&inputs, |_| true, &mut scratch, &mut b);
    for &i in &interior {
        assert!((rate[i] - expected).abs() < 1e-9 * expected, "{}", rate[i]);
        assert!(
            (b[i] - expected / (n0 * dt)).abs() < 1e-9 * b[i],
            "HS b = {}",
            b[i]
        );
    }
    // ECS adds |e| k + |k| e with e = 0.02, k = −0.5: 0.02·(−0.5) + 0.5·0.02 = 0.
    SourceTerm::ErrorCompensating {}.evaluate(&inputs, |_| true, &mut scratch, &mut b);
    for &i in &interior {
        assert!(
            (b[i] - expected / (n0 * dt)).abs() < 1e-9 * b[i],
            "ECS b = {}",
            b[i]
        );
    }
    // With k = +0.5 it adds 2·0.02·0.5 = 0.02 (a growing, too dense particle is pushed apart).
    let start_rate = vec![0.5; pos.len()];
    let inputs = SourceInputs {
        start_rate: &start_rate,
        ..inputs
    };
    SourceTerm::ErrorCompensating {}.evaluate(&inputs, |_| true, &mut scratch, &mut b);
    for &i in &interior {
        let want = (expected + 0.02) / (n0 * dt);
        assert!(
            (b[i] - want).abs() < 1e-9 * want,
            "ECS b = {} against {want}",
            b[i]
        );
    }
}

#[test]
fn rate_is_the_time_derivative_of_the_number_density_2d() {
    rate_is_the_time_derivative_of_the_number_density::<2>();
}
#[test]
fn rate_is_the_time_derivative_of_the_number_density_3d() {
    rate_is_the_time_derivative_of_the_number_density::<3>();
}

fn higher_order_laplacian_coefficient<const D: usize>() {
    let r = reference::<D>();
    let c = PressureCoefficients {
        kernel: Kernel {
            radius: 3.1 * L0,
            weight: WeightFunction::Bounded {
                min_distance: 0.5 * L0,
            },
        },
        n0_laplacian: r.n0_laplacian,
        lambda: r.lambda,
        density: 1000.0,
        compressibility: 0.0,
        spacing: L0,
        laplacian: PressureLaplacian::HigherOrder,
        surface_condition: SurfaceCondition::Dirichlet,
    };
    let re = 3.1 * L0;
    for distance in [0.7 * L0, L0, 2.5 * L0] {
        let want = (5.0 - D as f64) * re / (r.n0_laplacian * distance.powi(3));
        let got = c.laplacian.coefficient::<D>(&c, distance);
        assert!((got - want).abs() < 1e-12 * want, "{got} against {want}");
    }
    // Held at r_min below it.
    assert_eq!(
        c.laplacian.coefficient::<D>(&c, 0.2 * L0),
        c.laplacian.coefficient::<D>(&c, 0.5 * L0)
    );
    // On the lattice at 3.1 l0, Σ_j c_ij (|x_j|² − |x_i|²) of HL is (5 − d) r_e Σ_j 1/r_j / n⁰:
    // 7.4265 in 2D and 6.4918 in 3D against the exact 2d = 4 and 6 (the book's λ makes its own
    // Laplacian exact there). HL is not consistent on the lattice at this radius; pinned so that a
    // change of the formula shows.
    let (pos, list, interior) = lattice::<D>(6);
    let i = interior[interior.len() / 2];
    let sum: f64 = list
        .of(i)
        .iter()
        .map(|&j| {
            let d = (pos[j as usize] - pos[i]).norm();
            let p = pos[j as usize].norm_squared() - pos[i].norm_squared();
            if d < re {
                c.laplacian.coefficient::<D>(&c, d) * p
            } else {
                0.0
            }
        })
        .sum();
    let pinned = if D == 2 {
        7.426546994084571
    } else {
        6.491799847181959
    };
    assert!((sum - pinned).abs() < 1e-9, "HL lattice Laplacian {sum}");
}

#[test]
fn higher_order_laplacian_coefficient_2d() {
    higher_order_laplacian_coefficient::<2>();
}
#[test]
fn higher_order_laplacian_coefficient_3d() {
    higher_order_laplacian_coefficient::<3>();
}

fn gradients<const D: usize>() {
    let (pos, list, interior) = jittered::<D>(5, 0.15);
    let n = pos.len();
    let kind = vec![ParticleKind::Fluid; n];
    let slope = Vector::<D>::from_fn(|d, _| 2.0 - d as f64);
    let p: Vec<f64> = pos.iter().map(|x| 5.0 + slope.dot(x)).collect();
    let n0 = reference::<D>().n0_gradient;
    let k = kernel(2.1);
    let density = 2.0;
    let mut a = vec![Vector::zeros(); n];
    // GC with base p̂_i = p_i: the gradient of a linear field is exact on a jittered set, where the
    // book's (d/n⁰) form is not.
    corrected_pressure_acceleration(&pos, &kind, &list, k, n0, density, &p, &p, &mut a);
    let mut book = vec![Vector::zeros(); n];
    pressure_acceleration(&pos, &kind, &list, k, n0, density, &p, &p, &mut book);
    let mut book_error = 0.0f64;
    for &i in &interior {
        let want = -slope / density;
        assert!((a[i] - want).norm() < 1e-10, "GC {:?}", a[i]);
        book_error = book_error.max((book[i] - want).norm() / want.norm());
    }
    assert!(
        book_error > 0.01,
        "the book's gradient is inexact here: {book_error}"
    );
    // CMPS: pair forces equal and opposite (Σ a = 0 over a set of fluid particles), any field.
    let mut minimum = vec![0.0; n];
    let q: Vec<f64> = pos
        .iter()
        .map(|x| 1e3 * (x.norm() * 9.0).cos().abs())
        .collect();
    minimum_pressure(&pos, &kind, &list, 2.1 * L0, &q, &mut minimum);
    cmps_pressure_acceleration(&pos, &kind, &list, k, n0, density, &q, &minimum, &mut a);
    let total: Vector<D> = a.iter().sum();
    let scale: f64 = a.iter().map(|v| v.norm()).sum();
    assert!(
        total.norm() < 1e-12 * scale,
        "momentum {total:?} of {scale}"
    );
    pressure_acceleration(&pos, &kind, &list, k, n0, density, &q, &minimum, &mut book);
    let book_total: Vector<D> = book.iter().sum();
    assert!(
        book_total.norm() > 1e-6 * scale,
        "the book's is not antisymmetric"
    );
    // On the lattice with a uniform pressure CMPS, like the book's, gives no force inside.
    let (pos, list, interior) = lattice::<D>(5);
    let uniform = vec![7.0; pos.len()];
    let kind = vec![ParticleKind::Fluid; pos.len()];
    let mut a = vec![Vector::zeros(); pos.len()];
    cmps_pressure_acceleration(
        &pos, &kind, &list, k, n0, density, &uniform, &uniform, &mut a,
    );
    assert!(interior.iter().all(|&i| a[i].norm() < 1e-12));
}

#[test]
fn corrected_gradient_is_exact_and_cmps_conserves_momentum_2d() {
    gradients::<2>();
}
#[test]
fn corrected_gradient_is_exact_and_cmps_conserves_momentum_3d() {
    gradients::<3>();
}

fn mixed_source_is_divergence_plus_density_part<const D: usize>() {
    // On the lattice with u = c x (divergence c·d) and n* = 1.01 n⁰:
    // b = −c d/Δt + γ·0.01/Δt².
    let (pos, list, interior) = lattice::<D>(5);
    let c = 0.7;
    let u: Vec<Vector<D>> = pos.iter().map(|p| p * c).collect();
    let r = reference::<D>();
    let n = vec![1.01 * r.n0_density; pos.len()];
    let kind = vec![ParticleKind::Fluid; pos.len()];
    let (dt, gamma) = (2e-3, 0.05);
    let inputs = SourceInputs {
        dt,
        n0: r.n0_density,
        number_density: &n,
        position: &pos,
        velocity: &u,
        neighbours: &list,
        density_kernel: kernel(2.1),
        gradient_kernel: kernel(2.1),
        n0_gradient: r.n0_gradient,
        kind: &kind,
        start_density: &[],
        start_rate: &[],
    };
    let (mut scratch, mut b) = (Vec::new(), vec![0.0; pos.len()]);
    SourceTerm::Mixed { relaxation: gamma }.evaluate(&inputs, |i| i % 2 == 0, &mut scratch, &mut b);
    let want = -c * D as f64 / dt + gamma * 0.01 / (dt * dt);
    for &i in &interior {
        let expected = if i % 2 == 0 { want } else { 0.0 };
        assert!(
            (b[i] - expected).abs() < 1e-9 * want.abs(),
            "b = {} against {expected}",
            b[i]
        );
    }
}

#[test]
fn mixed_source_is_divergence_plus_density_part_2d() {
    mixed_source_is_divergence_plus_density_part::<2>();
}
#[test]
fn mixed_source_is_divergence_plus_density_part_3d() {
    mixed_source_is_divergence_plus_density_part::<3>();
}

/// [`SurfaceCondition::EmptySpace`] on the lower half of a lattice block, its top row the free
/// surface: surface particles become unknowns with no source, and the empty share of a surface
/// row's neighbourhood fills its diagonal up to the full lattice's, `2d/(λρ)` with the book's
/// Laplacian (so `p_i` is the weighted mean of its neighbours with the empty space at 0).
fn empty_space_rows<const D: usize>() {
    let (block, _, _) = lattice::<D>(5);
    let mut position: Vec<Vector<D>> = block.into_iter().filter(|p| p[1] < 1e-12).collect();
    position.push(Vector::from_element(100.0 * L0)); // an isolated splash particle
    let count = position.len();
    let mut list = NeighbourList::default();
    CellGrid::new().search(&position, &vec![true; count], 3.1 * L0, &mut list);
    let surface = |p: &Vector<D>| p[1] > -1e-12;
    let role: Vec<PressureRole> = (position.iter())
        .map(|p| match surface(p) {
            true => PressureRole::Surface,
            false => PressureRole::Inner,
        })
        .collect();
    let r = reference::<D>();
    let (dt, density, alpha) = (1e-3, 1000.0, 1e-7);
    let coefficients = |surface_condition| PressureCoefficients {
        kernel: kernel(3.1),
        n0_laplacian: r.n0_laplacian,
        lambda: r.lambda,
        density,
        compressibility: alpha,
        spacing: L0,
        laplacian: PressureLaplacian::Standard,
        surface_condition,
    };
    let (connected, source) = (vec![true; count], vec![1.0; count]);
    let mut system = PressureSystem::default();
    let assemble = |system: &mut PressureSystem, condition| {
        let c = coefficients(condition);
        system.assemble::<D>(&c, dt, &position, &list, &role, &connected, &source);
    };
    assemble(&mut system, SurfaceCondition::Dirichlet);
    let inner = role.iter().filter(|&&r| r == PressureRole::Inner).count();
    assert_eq!(system.len(), inner);
    let dirichlet = system.matrix().to_dense();
    let dirichlet_rows = system.particle_of.clone();

    assemble(&mut system, SurfaceCondition::EmptySpace);
    assert_eq!(system.len(), count, "every particle is an unknown");
    let a = system.matrix().to_dense();
    let full = 2.0 * D as f64 / (r.lambda * density);
    assert!(
        (PressureLaplacian::Standard.lattice_sum::<D>(&coefficients(SurfaceCondition::EmptySpace))
            - full * density)
            .abs()
            < 1e-9 * full * density
    );
    for (row, &i) in system.particle_of.iter().enumerate() {
        let i = i as usize;
        if role[i] == PressureRole::Surface {
            assert_eq!(system.rhs[row], 0.0, "no source on a surface row");
            let diagonal = a[(row, row)] - alpha / (dt * dt);
            assert!(
                (diagonal - full).abs() < 1e-9 * full,
                "surface particle {i}: diagonal {diagonal} against 2d/(λρ) = {full}"
            );
        } else {
            // An inner row keeps the Dirichlet diagonal and gains the surface neighbours.
            let old = dirichlet_rows
                .iter()
                .position(|&k| k as usize == i)
                .unwrap();
            assert_eq!(a[(row, row)], dirichlet[(old, old)]);
            assert_eq!(system.rhs[row], 1.0);
        }
        let off: f64 = (0..count).filter(|&k| k != row).map(|k| a[(row, k)]).sum();
        assert!(
            off <= 0.0 && a[(row, row)] + off > 0.0,
            "diagonally dominant row {row}"
        );
    }
    // The isolated particle's row is its diagonal alone: p = 0 there.
    let splash = system.unknown_of[count - 1] as usize;
    assert!((0..count).all(|k| k == splash || a[(splash, k)] == 0.0));
}

#[test]
fn empty_space_rows_2d() {
    empty_space_rows::<2>();
}
#[test]
fn empty_space_rows_3d() {
    empty_space_rows::<3>();
}

fn bulk_viscosity_is_the_stiff_limit_pressure_zeta_times_the_rate<const D: usize>() {
    // A uniform compression u = −c x of the lattice: n = n⁰, so the number-density source is 0,
    // and ė = (Dn/Dt)/n⁰ = c d K/n⁰. Where the α term dominates the equation, p = b Δt²/α with
    // the scaled b and α: the bulk-viscous pressure ζ ė = τ ė/α, the same at every Δt.
    let (pos, list, interior) = lattice::<D>(5);
    let c = 0.3;
    let u: Vec<Vector<D>> = pos.iter().map(|p| -p * c).collect();
    let k = kernel(2.1);
    let r = reference::<D>();
    let mut rate = vec![0.0; pos.len()];
    number_density_rate(&pos, &u, &list, k, |_| true, |_| true, &mut rate);
    let rate_of_error = c * D as f64 * r.variational / r.n0_density;
    let (alpha, density, relaxation) = (5e-7, 1000.0, 0.2);
    let tau = BulkViscosity::Implicit {
        crossing_times: 1.0,
    }
    .time(L0, density, alpha, relaxation);
    for dt in [1e-3, 2.5e-4] {
        let mut b = vec![0.0; pos.len()];
        let scale = add_bulk_viscosity(tau, dt, r.n0_density, &rate, |_| true, &mut b);
        assert!((scale - 1.0 / (1.0 + tau / dt)).abs() < 1e-15);
        for &i in &interior {
            let p = b[i] * dt * dt / (alpha * scale);
            let want = tau * rate_of_error / alpha;
            assert!(
                (p - want).abs() < 1e-9 * want,
                "Δt {dt}: p {p} against {want}"
            );
        }
    }
}

#[test]
fn bulk_viscosity_is_the_stiff_limit_pressure_zeta_times_the_rate_2d() {
    bulk_viscosity_is_the_stiff_limit_pressure_zeta_times_the_rate::<2>();
}

#[test]
fn bulk_viscosity_is_the_stiff_limit_pressure_zeta_times_the_rate_3d() {
    bulk_viscosity_is_the_stiff_limit_pressure_zeta_times_the_rate::<3>();
}
