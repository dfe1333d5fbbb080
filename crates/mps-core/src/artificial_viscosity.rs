//! Artificial viscosity: a damping of the relative motion of approaching particle pairs that acts
//! per unit time, so that the acoustic modes of the quasi-compressible pressure equation are damped
//! at a rate that does not depend on the time step (`docs/method.md`, `docs/validation.md` §7).
//!
//! Monaghan's (1992) viscous pair term `Π_ij = −α c μ_ij/ρ` for approaching pairs
//! (`u_ij·r_ij < 0`, `u_ij = u_i − u_j`, `r_ij = r_i − r_j`), 0 otherwise, with
//! `μ_ij = h u_ij·r_ij/(r_ij² + 0.01 h²)`, enters the SPH momentum equation beside the pressures,
//! `−Σ_j m_j (p_i/ρ² + p_j/ρ² + Π_ij) ∇_i W_ij`. Here it enters the variational pressure gradient
//! (`crate::pressure::variational`) the same way, as the pair pressure `q_ij = ρ² Π_ij =
//! −α ρ c μ_ij` beside `p_i + p_j`:
//!
//! `a_i = (1/(ρ K)) Σ_j q_ij w′(r_ij) e_ij`,  `e_ij = (r_j − r_i)/r_ij`,
//!
//! over the fluid and wall neighbours within the number-density radius `r_e` (their `q_ij`
//! multiplied by the boundary factor `f_b` for walls), with the number-density kernel, its
//! lattice `K` and `h = r_e/2` (the SPH kernels' support is `2h`). `q_ij > 0` for an approaching
//! pair, so the term pushes it apart; it vanishes for a rigid translation or rotation
//! (`u_ij·r_ij = 0`) and between separating particles, and the pair terms are equal and opposite
//! (linear momentum is conserved). The carrying over of the SPH term into the MPS variational
//! gradient is this code's.
//!
//! A wall particle's velocity in its pair with fluid particle `i` is 0 ([`WallMotion::NoSlip`]:
//! the pair also damps `i`'s motion along the wall, a friction whose reach is the kernel's, so it
//! falls with the spacing) or `i`'s velocity less its part along the wall normal `n_j`,
//! `u_i − (u_i·n_j) n_j` ([`WallMotion::FreeSlip`]: the pair damps only the approach across the
//! wall face, as a free-slip wall's ghost particles, which carry the fluid's tangential velocity,
//! do). `n_j` is [`crate::wall_normals::wall_normals`]'s.
//!
//! # References
//! Monaghan, J. J. (1992), Smoothed particle hydrodynamics, *Annu. Rev. Astron. Astrophys.* 30,
//! 543–574 (the viscous term `Π_ij`, here without its quadratic `β μ²` part). The boundary
//! factor is DualSPHysics's `ViscoBoundFactor` ("multiply viscosity value for fluid-boundary
//! interaction", 1 by default there). The free-slip wall velocity follows the free-slip ghost
//! particles of Colagrossi, A. & Landrini, M. (2003), Numerical simulation of interfacial flows
//! by smoothed particle hydrodynamics, *J. Comput. Phys.* 191, 448–475 (a fluid particle's
//! mirror image across the wall keeps its tangential velocity and reverses its normal one); giving
//! fixed wall particles the fluid particle's tangential velocity, and the normals from the wall
//! particles' distribution, is this code's.

use crate::neighbours::{Cutoff, NeighbourList};
use crate::operators::Kernel;
use crate::particles::{ParticleKind, Vector};
use rayon::prelude::*;

/// Which artificial viscosity acts in the explicit stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ArtificialViscosity {
    /// None (the book).
    #[default]
    None,
    /// Monaghan's (1992) term of the module doc.
    Monaghan {
        /// α of `Π_ij = −α c μ_ij/ρ`.
        alpha: f64,
        /// The sound speed `c` \[m/s\].
        sound_speed: f64,
        /// `f_b`: the factor on `q_ij` of fluid–wall pairs (1 unless given).
        #[serde(default = "unit_factor")]
        boundary_factor: f64,
        /// How wall particles move in fluid–wall pairs (at rest unless given).
        #[serde(default)]
        walls: WallMotion,
    },
}

impl ArtificialViscosity {
    /// Whether its fluid–wall pairs need [`wall_normals`](crate::wall_normals::wall_normals).
    pub fn needs_wall_normals(self) -> bool {
        matches!(
            self,
            ArtificialViscosity::Monaghan {
                walls: WallMotion::FreeSlip,
                ..
            }
        )
    }
}

/// The velocity of a wall particle in its pair with a fluid particle (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WallMotion {
    /// At rest: the pair damps the whole approach, the motion along the wall included.
    #[default]
    NoSlip,
    /// The fluid particle's velocity along the wall: the pair damps only the approach across the
    /// wall face.
    FreeSlip,
}

/// The neighbours gathered at a time by [`add_artificial_viscosity`].
const BLOCK: usize = 64;

fn unit_factor() -> f64 {
    1.0
}

/// Adds the artificial viscosity's acceleration of fluid particles to `out` (see the module doc).
/// `kernel` is the number-density kernel, `k` its lattice `K`
/// ([`crate::weight::ReferenceValues::variational`]); `neighbours` must cover the kernel's radius;
/// `wall_normal` is [`crate::wall_normals::wall_normals`]'s where the model [needs it](ArtificialViscosity::needs_wall_normals),
/// otherwise it is not read (may be empty).
#[allow(clippy::too_many_arguments)]
pub fn add_artificial_viscosity<const D: usize>(
    model: ArtificialViscosity,
    position: &[Vector<D>],
    velocity: &[Vector<D>],
    kind: &[ParticleKind],
    wall_normal: &[Vector<D>],
    neighbours: &NeighbourList,
    kernel: Kernel,
    k: f64,
    density: f64,
    out: &mut [Vector<D>],
) {
    let ArtificialViscosity::Monaghan {
        alpha,
        sound_speed,
        boundary_factor,
        walls,
    } = model
    else {
        return;
    };
    let h = 0.5 * kernel.radius;
    let (q_scale, eta2) = (alpha * density * sound_speed * h, 0.01 * h * h);
    let cutoff = Cutoff::new(kernel.radius);
    out.par_iter_mut().enumerate().for_each(|(i, a)| {
        if kind[i] != ParticleKind::Fluid {
            return;
        }
        let mut sum = Vector::<D>::zeros();
        // The pairs that act (approaching, within the radius, with a pressure-carrying
        // neighbour), gathered block by block without a branch, as `extend_where` does: whether
        // a listed pair approaches follows no pattern a branch predictor learns, and the
        // divisions are then spent on the acting pairs alone.
        let mut acting = [(0_usize, 0.0, 0.0); BLOCK];
        for block in neighbours.of(i).chunks(BLOCK) {
            let mut count = 0;
            for &j in block {
                let j = j as usize;
                let r_ij = position[j] - position[i];
                // With r_ij = r_j − r_i here, u_ij·(r_i − r_j) = (u_j − u_i)·r_ij.
                let (u_j, factor) = match (kind[j], walls) {
                    (ParticleKind::Fluid, _) => (velocity[j], 1.0),
                    (_, WallMotion::NoSlip) => (Vector::zeros(), boundary_factor),
                    (_, WallMotion::FreeSlip) => {
                        let (u, n) = (velocity[i], wall_normal[j]);
                        (u - n * n.dot(&u), boundary_factor)
                    }
                };
                let approach = (u_j - velocity[i]).dot(&r_ij);
                acting[count] = (j, approach, factor);
                // `&`, not `&&`: the tests are evaluated, not branched on.
                let inside = cutoff.contains(r_ij.norm_squared());
                count += usize::from(kind[j].has_pressure() & (approach < 0.0) & inside);
            }
            for &(j, approach, factor) in &acting[..count] {
                let r_ij = position[j] - position[i];
                let distance2 = r_ij.norm_squared();
                let distance = distance2.sqrt();
                let q = -factor * q_scale * approach / (distance2 + eta2);
                sum += r_ij * (q * kernel.weight.derivative(distance, kernel.radius) / distance);
            }
        }
        *a += sum / (density * k);
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::brute_force;
    use crate::operators::tests::{lattice, uniform_noise, L0};
    use crate::wall_normals::tests::{at, corner_solid};
    use crate::wall_normals::wall_normals;
    use crate::weight::WeightFunction;

    const RHO: f64 = 1000.0;
    const MODEL: ArtificialViscosity = ArtificialViscosity::Monaghan {
        alpha: 0.01,
        sound_speed: 20.0,
        boundary_factor: 1.0,
        walls: WallMotion::NoSlip,
    };

    fn kernel() -> Kernel {
        Kernel {
            radius: 3.1 * L0,
            weight: WeightFunction::Bounded {
                min_distance: 0.5 * L0,
            },
        }
    }

    fn accelerate<const D: usize>(
        position: &[Vector<D>],
        velocity: &[Vector<D>],
        kind: &[ParticleKind],
    ) -> Vec<Vector<D>> {
        accelerate_with(MODEL, position, velocity, kind)
    }

    fn accelerate_with<const D: usize>(
        model: ArtificialViscosity,
        position: &[Vector<D>],
        velocity: &[Vector<D>],
        kind: &[ParticleKind],
    ) -> Vec<Vector<D>> {
        let list = brute_force(position, &vec![true; position.len()], 3.1 * L0);
        let normals = wall_normals(position, kind, &list, kernel());
        let mut out = vec![Vector::<D>::zeros(); position.len()];
        add_artificial_viscosity(
            model,
            position,
            velocity,
            kind,
            &normals,
            &list,
            kernel(),
            2.5,
            RHO,
            &mut out,
        );
        out
    }

    /// The pair formula by hand: two fluid particles `distance` apart on the first axis, closing
    /// at `speed`; the acceleration of the first.
    fn pair_by_hand(distance: f64, speed: f64) -> f64 {
        let (h, k) = (0.5 * kernel().radius, 2.5);
        let mu = h * (speed * -distance) / (distance * distance + 0.01 * h * h);
        let q = -0.01 * RHO * 20.0 * mu;
        let w_prime = kernel().weight.derivative(distance, kernel().radius);
        q * w_prime / (RHO * k)
    }

    fn pair_formula<const D: usize>() {
        use ParticleKind::Fluid;
        let x = |v: f64| Vector::<D>::from_fn(|d, _| if d == 0 { v } else { 0.0 });
        let position = [x(0.0), x(1.2 * L0)];
        // Closing at 0.3 m/s: pushed apart, equal and opposite.
        let a = accelerate(&position, &[x(0.2), x(-0.1)], &[Fluid, Fluid]);
        let want = pair_by_hand(1.2 * L0, 0.3);
        assert!(want < 0.0);
        assert!((a[0][0] - want).abs() < 1e-12 * want.abs(), "{a:?} {want}");
        assert_eq!(a[1][0], -a[0][0]);
        assert!((1..D).all(|d| a[0][d] == 0.0));
        // Separating, or moving together: nothing.
        let apart = accelerate(&position, &[x(-0.2), x(0.1)], &[Fluid, Fluid]);
        assert_eq!(apart, vec![Vector::<D>::zeros(); 2]);
        let together = accelerate(&position, &[x(0.5), x(0.5)], &[Fluid, Fluid]);
        assert_eq!(together, vec![Vector::<D>::zeros(); 2]);
        // Against a wall particle (velocity taken as 0) the fluid particle alone is pushed.
        let wall = accelerate(&position, &[x(0.3), x(7.0)], &[Fluid, ParticleKind::Wall]);
        assert!((wall[0][0] - want).abs() < 1e-12 * want.abs());
        assert_eq!(wall[1], Vector::<D>::zeros());
        // The boundary factor scales the fluid–wall pair alone.
        let factor = |f: f64| ArtificialViscosity::Monaghan {
            alpha: 0.01,
            sound_speed: 20.0,
            boundary_factor: f,
            walls: WallMotion::NoSlip,
        };
        let (velocity, wall_kinds) = ([x(0.3), x(7.0)], [Fluid, ParticleKind::Wall]);
        let half = accelerate_with(factor(0.5), &position, &velocity, &wall_kinds);
        assert!((half[0][0] - 0.5 * want).abs() < 1e-12 * want.abs());
        let off = accelerate_with(factor(0.0), &position, &velocity, &wall_kinds);
        assert_eq!(off[0], Vector::<D>::zeros());
        let fluid = accelerate_with(factor(0.0), &position, &[x(0.2), x(-0.1)], &[Fluid, Fluid]);
        assert_eq!(fluid[0][0], a[0][0]);
        // Dummies carry no pressure and no viscous pair term; out of range nothing either.
        let dummy = accelerate(
            &position,
            &[x(0.3), x(0.0)],
            &[Fluid, ParticleKind::DummyWall],
        );
        assert_eq!(dummy[0], Vector::<D>::zeros());
        let far = accelerate(&[x(0.0), x(3.2 * L0)], &[x(0.3), x(0.0)], &[Fluid, Fluid]);
        assert_eq!(far[0], Vector::<D>::zeros());
        // The model `None` adds nothing.
        let list = brute_force(&position, &[true, true], 3.1 * L0);
        let mut out = vec![x(1.0); 2];
        add_artificial_viscosity(
            ArtificialViscosity::None,
            &position,
            &[x(0.2), x(-0.1)],
            &[Fluid, Fluid],
            &[],
            &list,
            kernel(),
            2.5,
            RHO,
            &mut out,
        );
        assert_eq!(out, vec![x(1.0); 2]);
    }

    /// On jittered fluid, wall and dummy particles with random velocities and a list that reaches
    /// beyond the kernel's radius (as a Verlet list's skin does) and holds more than one block of
    /// neighbours, the acceleration is, bit for bit, the plain loop over the list that skips the
    /// pairs that do not act.
    fn gathered_pairs_equal_the_plain_loop<const D: usize>(half: i32, list_radius: f64) {
        let mut random = uniform_noise(11);
        let (mut position, _, _) = lattice::<D>(half);
        for r in &mut position {
            *r += Vector::<D>::from_fn(|_, _| 0.4 * L0 * random());
        }
        let kinds = [
            ParticleKind::Fluid,
            ParticleKind::Fluid,
            ParticleKind::Wall,
            ParticleKind::DummyWall,
        ];
        let kind: Vec<ParticleKind> = (0..position.len()).map(|i| kinds[i % 4]).collect();
        let velocity: Vec<Vector<D>> = (0..position.len())
            .map(|_| Vector::<D>::from_fn(|_, _| random()))
            .collect();
        let list = brute_force(&position, &vec![true; position.len()], list_radius);
        assert!((0..position.len()).any(|i| list.of(i).len() > 2 * BLOCK));
        let mut got = vec![Vector::<D>::zeros(); position.len()];
        add_artificial_viscosity(
            MODEL,
            &position,
            &velocity,
            &kind,
            &[],
            &list,
            kernel(),
            2.5,
            RHO,
            &mut got,
        );
        let (radius, h) = (kernel().radius, 0.5 * kernel().radius);
        let (q_scale, eta2) = (0.01 * RHO * 20.0 * h, 0.01 * h * h);
        for i in (0..position.len()).filter(|&i| kind[i] == ParticleKind::Fluid) {
            let mut sum = Vector::<D>::zeros();
            for &j in list.of(i) {
                let j = j as usize;
                let u_j = match kind[j] {
                    ParticleKind::Fluid => velocity[j],
                    ParticleKind::Wall => Vector::zeros(),
                    _ => continue,
                };
                let r_ij = position[j] - position[i];
                let approach = (u_j - velocity[i]).dot(&r_ij);
                let distance = r_ij.norm_squared().sqrt();
                if approach >= 0.0 || distance >= radius {
                    continue;
                }
                let q = -q_scale * approach / (r_ij.norm_squared() + eta2);
                sum += r_ij * (q * kernel().weight.derivative(distance, radius) / distance);
            }
            assert_eq!(got[i], sum / (RHO * 2.5), "particle {i}");
        }
    }

    #[test]
    fn gathered_pairs_equal_the_plain_loop_2d() {
        gathered_pairs_equal_the_plain_loop::<2>(8, 7.0 * L0);
    }

    #[test]
    fn gathered_pairs_equal_the_plain_loop_3d() {
        gathered_pairs_equal_the_plain_loop::<3>(3, 4.0 * L0);
    }

    #[test]
    fn approaching_pair_is_pushed_apart_by_the_formula_2d() {
        pair_formula::<2>();
    }

    #[test]
    fn approaching_pair_is_pushed_apart_by_the_formula_3d() {
        pair_formula::<3>();
    }

    /// A jittered block of fluid particles with random velocities: the pair terms cancel (linear
    /// momentum), and a rigid rotation of the block is not damped.
    fn momentum_and_rotation<const D: usize>() {
        let mut random = uniform_noise(7);
        let (mut position, _, _) = lattice::<D>(if D == 2 { 4 } else { 2 });
        for r in &mut position {
            *r += Vector::<D>::from_fn(|_, _| 0.3 * L0 * random());
        }
        let kind = vec![ParticleKind::Fluid; position.len()];
        let velocity: Vec<Vector<D>> = (0..position.len())
            .map(|_| Vector::<D>::from_fn(|_, _| random()))
            .collect();
        let a = accelerate(&position, &velocity, &kind);
        let total = a.iter().fold(Vector::<D>::zeros(), |s, a| s + a);
        let scale = a.iter().map(|a| a.norm()).fold(0.0, f64::max);
        assert!(scale > 0.0);
        assert!(total.norm() < 1e-12 * scale, "{total:?} against {scale}");
        // Rotation about the first two axes: u = ω × r has u_ij·r_ij = 0 for every pair.
        let rotation: Vec<Vector<D>> = position
            .iter()
            .map(|r| Vector::<D>::from_fn(|d, _| [-r[1], r[0], 0.0][d] * 3.0))
            .collect();
        let spin = accelerate(&position, &rotation, &kind);
        assert!(spin.iter().all(|a| a.norm() < 1e-9 * scale), "{spin:?}");
    }

    #[test]
    fn pair_terms_conserve_momentum_and_leave_a_rigid_rotation_alone_2d() {
        momentum_and_rotation::<2>();
    }

    #[test]
    fn pair_terms_conserve_momentum_and_leave_a_rigid_rotation_alone_3d() {
        momentum_and_rotation::<3>();
    }

    /// A fluid particle one spacing above the floor's wall row, whose wall neighbours all have the
    /// floor's normal: free-slip walls leave its motion along the floor alone and damp its
    /// approach across it as walls at rest do.
    fn free_slip_damps_the_approach_alone<const D: usize>() {
        let (position, kind) = corner_solid::<D>(&[at(5.0, 0.0)]);
        let fluid = position.len() - 1;
        let free = ArtificialViscosity::Monaghan {
            alpha: 0.01,
            sound_speed: 20.0,
            boundary_factor: 1.0,
            walls: WallMotion::FreeSlip,
        };
        let push = |model: ArtificialViscosity, u: [f64; 2]| {
            let mut velocity = vec![Vector::<D>::zeros(); position.len()];
            velocity[fluid] = at::<D>(u[0] / L0, u[1] / L0);
            accelerate_with(model, &position, &velocity, &kind)[fluid]
        };
        let along = push(MODEL, [0.5, 0.0]);
        assert!(
            along[0] < 0.0,
            "walls at rest brake the motion along them: {along:?}"
        );
        let scale = along.norm();
        assert!(push(free, [0.5, 0.0]).norm() < 1e-12 * scale);
        for u in [[0.0, -0.5], [0.5, -0.5]] {
            let (slip, rest) = (push(free, u), push(MODEL, [0.0, u[1]]));
            assert!(rest[1] > 0.0);
            assert!(
                (slip - rest).norm() < 1e-12 * rest.norm(),
                "{slip:?} {rest:?}"
            );
        }
    }

    #[test]
    fn free_slip_walls_damp_only_the_approach_across_the_wall_2d() {
        free_slip_damps_the_approach_alone::<2>();
    }

    #[test]
    fn free_slip_walls_damp_only_the_approach_across_the_wall_3d() {
        free_slip_damps_the_approach_alone::<3>();
    }
}
