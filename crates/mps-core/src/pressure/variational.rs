//! The variational pressure gradient, a scheme option (`[scheme] pressure_gradient =
//! "variational"`, off in both presets): the pressure force as the transpose of the number
//! density's Jacobian.
//!
//! Read the pressure as the Lagrange multiplier of the constraints `n_i = n⁰`. The force the
//! constraints exert on particle `k` is `−Σ_i p_i ∂n_i/∂r_k`; with `n_i = Σ_j w(|r_j − r_i|)` this
//! is a sum of equal and opposite pair forces,
//!
//! `a_k = (1/(ρ K)) Σ_j (p_k + p_j) w′(r_kj) e_kj`,  `e_kj = (r_j − r_k)/r_kj`,
//!
//! over every neighbour `j` in `n_k` (dummy walls enter with `p_j = 0`: they carry no pressure, but
//! they are in `n_k`), with the number-density kernel and `K = −(1/d) Σ_j w′(r_j) r_j` over the
//! lattice ([`crate::weight::ReferenceValues::variational`]), which makes the gradient of a linear
//! pressure field exact on the lattice. Since `w′ < 0`, positive pressures push pairs apart, as the
//! book's minimum-pressure gradient does; unlike it, the pair forces are antisymmetric (linear
//! momentum is conserved) and have no background: the book's form pushes every pair apart with
//! `p_i − p̂_i` (about `2ρ g l0` in still water) whatever the arrangement, which makes a resting
//! square lattice unstable and keeps still water boiling (`docs/validation.md` §5). With the bounded
//! weight `w′ = 0` below `r_min`: pairs that close are left to the collision model.
//!
//! `K` is the lattice's; a disordered packing at the same number density has a larger local
//! `−(1/d) Σ_j w′ r` (13.5 % in a settled 3D tank over 2.1 l0, 1.6 % over 3.1 l0), which scales the
//! force per pascal up and the pressure that balances gravity down by as much: the hydrostatic cases
//! pair this gradient with a number-density radius of 3.1 l0 (`docs/validation.md` §5). The
//! option `pressure_gradient = "variational_normalised"` ([`VariationalScale::Local`]) divides
//! each pair by its particles' own `K` instead ([`local_k`], never below the lattice's), which
//! makes the gradient of a linear field exact wherever a support is whole, isotropic and at least
//! as dense as the lattice: the scalar form of the corrective
//! matrix of Randles & Libersky (1996) and Khayyer & Gotoh (2011), pair-averaged so that the forces
//! stay equal and opposite as Bonet & Lok (1999) do for the corrected kernel gradient (the form is
//! this code's).
//!
//! The idea is that of the Hamiltonian MPS method of Suzuki, Koshizuka & Oka (2007), *Comput.
//! Methods Appl. Mech. Engrg.* 196, 2876–2894 (pressure forces derived from the number-density
//! constraint); here only the force is taken from it, the pressure still comes from the book's
//! Poisson equation.

use crate::neighbours::NeighbourList;
use crate::operators::Kernel;
use crate::particles::{ParticleKind, Vector};
use rayon::prelude::*;

/// Which pressure gradient accelerates the fluid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PressureGradient {
    /// The book's minimum-pressure gradient ([`super::pressure_acceleration`]).
    #[default]
    MinimumPressure,
    /// The variational gradient of this module ([`variational_pressure_acceleration`]).
    Variational,
    /// The momentum-conserving CMPS gradient of Khayyer & Gotoh (2008)
    /// ([`super::gradient::cmps_pressure_acceleration`]).
    Cmps,
    /// The corrected gradient (GC) of Khayyer & Gotoh (2011)
    /// ([`super::gradient::corrected_pressure_acceleration`]).
    Corrected,
    /// The variational gradient with each pair's force divided by the local `K` of the pair
    /// instead of the lattice's ([`VariationalScale::Local`]).
    VariationalNormalised,
}

/// The `K` that divides the variational pair forces.
#[derive(Clone, Copy, Debug)]
pub enum VariationalScale<'a> {
    /// The lattice's `K` ([`crate::weight::ReferenceValues::variational`]) for every pair.
    Lattice(f64),
    /// Each particle's own `K_i` ([`local_k`], never below the lattice's): a pair of fluid
    /// particles is divided by `(K_i + K_j)/2`, so that the pair forces stay equal and opposite,
    /// a fluid particle's pair with a wall or dummy particle (which does not move) by `K_i`.
    Local(&'a [f64]),
}

/// `−∇p/ρ` of fluid particles in the variational form (zero for other kinds). `kernel` is the
/// number-density kernel; `k` is [`crate::weight::ReferenceValues::variational`]; `neighbours` must
/// cover the kernel's radius.
#[allow(clippy::too_many_arguments)]
pub fn variational_pressure_acceleration<const D: usize>(
    position: &[Vector<D>],
    kind: &[ParticleKind],
    neighbours: &NeighbourList,
    kernel: Kernel,
    k: VariationalScale,
    density: f64,
    pressure: &[f64],
    out: &mut [Vector<D>],
) {
    // The lattice's `K` divides the sum (so that its rounding is that of one division).
    let scale = match k {
        VariationalScale::Lattice(k) => 1.0 / (density * k),
        VariationalScale::Local(_) => 1.0 / density,
    };
    let pair_scale = |i: usize, j: usize| match k {
        VariationalScale::Lattice(_) => 1.0,
        VariationalScale::Local(k) if kind[j] == ParticleKind::Fluid => 1.0 / (0.5 * (k[i] + k[j])),
        VariationalScale::Local(k) => 1.0 / k[i],
    };
    out.par_iter_mut().enumerate().for_each(|(i, a)| {
        *a = Vector::zeros();
        if kind[i] != ParticleKind::Fluid {
            return;
        }
        for &j in neighbours.of(i) {
            let j = j as usize;
            let r_ij = position[j] - position[i];
            let distance = r_ij.norm_squared().sqrt();
            let p_j = if kind[j].has_pressure() {
                pressure[j]
            } else {
                0.0
            };
            let f = (pressure[i] + p_j) * kernel.weight.derivative(distance, kernel.radius)
                / distance
                * pair_scale(i, j);
            *a += r_ij * f;
        }
        *a *= scale;
    });
}

/// `K_i = max(−(1/d) Σ_j w′(r_ij) r_ij, K⁰)` of each fluid particle over all its neighbours in
/// `kernel`'s radius (0 for other kinds), `K⁰` = `lattice`
/// ([`crate::weight::ReferenceValues::variational`]). The floor keeps the lattice's scale where a
/// support is cut by the free surface: renormalising there would strengthen the push on the thinly
/// supported surface layer, which lifts it (the top quarter of a 3D tank then reads 20 % under
/// ρ g h).
pub fn local_k<const D: usize>(
    position: &[Vector<D>],
    kind: &[ParticleKind],
    neighbours: &NeighbourList,
    kernel: Kernel,
    lattice: f64,
    out: &mut [f64],
) {
    out.par_iter_mut().enumerate().for_each(|(i, k)| {
        *k = 0.0;
        if kind[i] != ParticleKind::Fluid {
            return;
        }
        for &j in neighbours.of(i) {
            let distance = (position[j as usize] - position[i]).norm_squared().sqrt();
            *k -= kernel.weight.derivative(distance, kernel.radius) * distance;
        }
        *k = (*k / D as f64).max(lattice);
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::operators::tests::lattice;
    use crate::weight::{ReferenceValues, WeightFunction};

    fn kernel(l0: f64) -> Kernel {
        Kernel {
            radius: 2.1 * l0,
            weight: WeightFunction::Bounded {
                min_distance: 0.5 * l0,
            },
        }
    }

    /// The lattice's `K` for spacing `l0`.
    fn lattice_k<const D: usize>(l0: f64) -> f64 {
        ReferenceValues::lattice::<D>(l0, kernel(l0).weight, 2.1 * l0, 2.1 * l0, 3.1 * l0)
            .variational
    }

    fn neighbours_within<const D: usize>(position: &[Vector<D>], radius: f64) -> NeighbourList {
        let mut neighbours = NeighbourList::default();
        crate::neighbours::CellGrid::new().search(
            position,
            &vec![true; position.len()],
            radius,
            &mut neighbours,
        );
        neighbours
    }

    /// The test lattice of side 6 with its positions multiplied by `factor`, its neighbours
    /// within 3.1 l0 and `l0`, the unscaled spacing.
    fn scaled_lattice<const D: usize>(factor: f64) -> (Vec<Vector<D>>, NeighbourList, f64) {
        let (position, _, _) = lattice::<D>(6);
        let l0 = (position[1] - position[0]).norm();
        let position: Vec<Vector<D>> = position.iter().map(|x| x * factor).collect();
        let neighbours = neighbours_within(&position, 3.1 * l0);
        (position, neighbours, l0)
    }

    /// The accelerations with the lattice's `K`, or with each particle's own when `local`.
    fn accelerations<const D: usize>(
        position: &[Vector<D>],
        kind: &[ParticleKind],
        neighbours: &NeighbourList,
        l0: f64,
        pressure: &[f64],
        local: bool,
    ) -> Vec<Vector<D>> {
        let lattice = lattice_k::<D>(l0);
        let mut k = vec![0.0; position.len()];
        local_k(position, kind, neighbours, kernel(l0), lattice, &mut k);
        let scale = if local {
            VariationalScale::Local(&k)
        } else {
            VariationalScale::Lattice(lattice)
        };
        let mut out = vec![Vector::zeros(); position.len()];
        variational_pressure_acceleration(
            position,
            kind,
            neighbours,
            kernel(l0),
            scale,
            1000.0,
            pressure,
            &mut out,
        );
        out
    }

    fn exact_for_a_linear_field_on_the_lattice<const D: usize>() {
        let (position, neighbours, interior) = lattice::<D>(6);
        let l0 = (position[1] - position[0]).norm();
        let slope = Vector::<D>::from_fn(|d, _| 300.0 + 100.0 * d as f64);
        let pressure: Vec<f64> = position.iter().map(|x| 5000.0 + slope.dot(x)).collect();
        let kind = vec![ParticleKind::Fluid; position.len()];
        let a = accelerations(&position, &kind, &neighbours, l0, &pressure, false);
        for &i in &interior {
            assert!((a[i] + slope / 1000.0).norm() < 1e-9, "a = {:?}", a[i]);
        }
    }

    #[test]
    fn variational_gradient_is_exact_for_a_linear_field_on_the_lattice_2d() {
        exact_for_a_linear_field_on_the_lattice::<2>();
    }

    #[test]
    fn variational_gradient_is_exact_for_a_linear_field_on_the_lattice_3d() {
        exact_for_a_linear_field_on_the_lattice::<3>();
    }

    /// On a lattice compressed by 5 % the local `K` exceeds the lattice's: the normalised gradient
    /// of a linear field is still exact where the supports are whole, the lattice-scaled one is
    /// too large by the ratio of the two `K`.
    fn normalised_is_exact_on_a_compressed_lattice<const D: usize>() {
        let (position, neighbours, l0) = scaled_lattice::<D>(0.95);
        let slope = Vector::<D>::from_fn(|d, _| 300.0 + 100.0 * d as f64);
        let pressure: Vec<f64> = position.iter().map(|x| 5000.0 + slope.dot(x)).collect();
        let kind = vec![ParticleKind::Fluid; position.len()];
        let normalised = accelerations(&position, &kind, &neighbours, l0, &pressure, true);
        let scaled = accelerations(&position, &kind, &neighbours, l0, &pressure, false);
        let centre: Vec<usize> = (0..position.len())
            .filter(|&i| position[i].amax() <= l0 + 1e-12)
            .collect();
        assert_eq!(centre.len(), 3usize.pow(D as u32));
        let exact = -slope / 1000.0;
        for &i in &centre {
            assert!(
                (normalised[i] - exact).norm() < 1e-9 * exact.norm(),
                "a = {:?}",
                normalised[i]
            );
            assert!(
                scaled[i].norm() > 1.05 * exact.norm(),
                "lattice K: {:?} against {exact:?}",
                scaled[i]
            );
        }
    }

    #[test]
    fn normalised_variational_gradient_is_exact_on_a_compressed_lattice_2d() {
        normalised_is_exact_on_a_compressed_lattice::<2>();
    }

    #[test]
    fn normalised_variational_gradient_is_exact_on_a_compressed_lattice_3d() {
        normalised_is_exact_on_a_compressed_lattice::<3>();
    }

    /// Where a support holds less than the lattice's (an expanded lattice, the truncated supports at
    /// its edge) the local `K` is the lattice's, so the normalised gradient is the lattice-`K` one.
    #[test]
    fn local_k_is_never_below_the_lattice_k() {
        for factor in [1.0, 1.05] {
            let (position, neighbours, l0) = scaled_lattice::<2>(factor);
            let lattice_k = lattice_k::<2>(l0);
            let kind = vec![ParticleKind::Fluid; position.len()];
            let mut k = vec![0.0; position.len()];
            local_k(&position, &kind, &neighbours, kernel(l0), lattice_k, &mut k);
            // Every support is the lattice's (up to rounding), an expanded or a truncated one.
            assert!(
                k.iter()
                    .all(|&k| k >= lattice_k && k <= lattice_k * (1.0 + 1e-12)),
                "factor {factor}: {k:?} against {lattice_k}"
            );
        }
    }

    /// Pair forces are equal and opposite: the total pressure force on a cloud of fluid particles
    /// vanishes, whatever the positions and pressures (the book's gradient does not have this),
    /// with the lattice's `K` and with the local one.
    #[test]
    fn variational_pair_forces_conserve_momentum() {
        let (mut position, _, _) = lattice::<2>(5);
        let l0 = (position[1] - position[0]).norm();
        let mut random = crate::operators::tests::uniform_noise(12345);
        for x in &mut position {
            *x += Vector::<2>::new(random(), random()) * 0.6 * l0;
        }
        let pressure: Vec<f64> = position.iter().map(|_| 1000.0 * (random() + 0.5)).collect();
        let kind = vec![ParticleKind::Fluid; position.len()];
        let neighbours = neighbours_within(&position, 3.1 * l0);
        for local in [false, true] {
            let a = accelerations(&position, &kind, &neighbours, l0, &pressure, local);
            let total: Vector<2> = a.iter().sum();
            let scale: f64 = a.iter().map(|v| v.norm()).sum();
            assert!(scale > 1.0, "forces act ({scale})");
            assert!(
                total.norm() < 1e-12 * scale,
                "net force {total:?} against {scale} (local K: {local})"
            );
        }
    }
}
