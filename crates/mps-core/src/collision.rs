//! Collision between particles closer than a collision distance (the book's `collision()`).
//!
//! For a fluid particle `i` and every other active particle `j` with `|r_ij| < d_c`, in ascending `j`:
//! with `n̂ = r_ij/|r_ij|` and `v_n = (u_i − u_j)·n̂`, if `v_n > 0` (approaching),
//! `u_i −= (1 + e) m_j/(m_i + m_j) v_n n̂`, updating `u_i` as it goes and reading every `u_j` from
//! before the stage. Then `r_i += (u_new − u_old) Δt`. All masses are equal (`ρ`), walls never move.

use crate::neighbours::NeighbourList;
use crate::particles::{ParticleKind, Vector};
use rayon::prelude::*;

/// The book's collision model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionModel {
    /// Collision distance `d_c` \[m\].
    pub distance: f64,
    /// Coefficient of restitution `e`.
    pub restitution: f64,
}

/// Applies the collision model to fluid particles; `neighbours` must hold the pairs closer than
/// `model.distance` at the current positions. `after` is scratch for the new velocities.
#[allow(clippy::too_many_arguments)]
pub fn collide<const D: usize>(
    model: CollisionModel,
    density: f64,
    dt: f64,
    neighbours: &NeighbourList,
    kind: &[ParticleKind],
    position: &mut [Vector<D>],
    velocity: &mut [Vector<D>],
    after: &mut Vec<Vector<D>>,
) {
    let collision_distance2 = model.distance * model.distance;
    let (mi, mj, e) = (density, density, model.restitution);
    after.clear();
    after.resize(velocity.len(), Vector::zeros());
    let (pos, vel) = (&*position, &*velocity);
    after.par_iter_mut().enumerate().for_each(|(i, u_new)| {
        let mut u_i = vel[i];
        if kind[i] == ParticleKind::Fluid {
            for &j in neighbours.of(i) {
                let j = j as usize;
                let r_ij = pos[j] - pos[i];
                let distance2 = r_ij.norm_squared();
                if distance2 < collision_distance2 {
                    let distance = distance2.sqrt();
                    let mut force_dt = 0.0;
                    for d in 0..D {
                        force_dt += (u_i[d] - vel[j][d]) * (r_ij[d] / distance);
                    }
                    if force_dt > 0.0 {
                        force_dt *= (1.0 + e) * mi * mj / (mi + mj);
                        for d in 0..D {
                            u_i[d] -= (force_dt / mi) * (r_ij[d] / distance);
                        }
                    }
                }
            }
        }
        *u_new = u_i;
    });
    for i in 0..velocity.len() {
        if kind[i] == ParticleKind::Fluid {
            for d in 0..D {
                position[i][d] += (after[i][d] - velocity[i][d]) * dt;
            }
            velocity[i] = after[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::brute_force;

    /// Collides a fluid particle at the origin with a particle of `other` kind 0.4 l0 to its right
    /// (l0 = 0.01 m, Δt = 1 ms); returns the positions and velocities after the stage.
    fn collide_pair(
        other: ParticleKind,
        velocities: [Vector<2>; 2],
    ) -> (Vec<Vector<2>>, Vec<Vector<2>>) {
        let initial = vec![Vector::<2>::new(0.0, 0.0), Vector::<2>::new(0.004, 0.0)];
        let (mut position, mut velocity) = (initial.clone(), velocities.to_vec());
        let list = brute_force(&initial, &[true, true], 0.005);
        let model = CollisionModel {
            distance: 0.005,
            restitution: 0.2,
        };
        let kind = [ParticleKind::Fluid, other];
        collide(
            model,
            1000.0,
            0.001,
            &list,
            &kind,
            &mut position,
            &mut velocity,
            &mut Vec::new(),
        );
        (position, velocity)
    }

    #[test]
    fn approaching_pair_keeps_four_tenths_of_its_normal_speed() {
        let (p, v) = collide_pair(
            ParticleKind::Wall,
            [Vector::<2>::new(1.0, 0.5), Vector::<2>::zeros()],
        );
        assert!((v[0][0] - 0.4).abs() < 1e-15 && v[0][1] == 0.5);
        assert_eq!(v[1], Vector::<2>::zeros());
        assert!((p[0][0] - (0.0 - 0.6 * 0.001)).abs() < 1e-15);
    }

    #[test]
    fn separating_pair_is_untouched() {
        let before = [Vector::<2>::new(-1.0, 0.0), Vector::<2>::new(1.0, 0.0)];
        let (p, v) = collide_pair(ParticleKind::Fluid, before);
        assert_eq!(v, before.to_vec());
        assert_eq!(
            p,
            vec![Vector::<2>::new(0.0, 0.0), Vector::<2>::new(0.004, 0.0)]
        );
    }
}
