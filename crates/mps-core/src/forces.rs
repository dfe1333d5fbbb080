//! Force probes: the force the water's pressure exerts on a tank wall or an obstacle \[N; N per
//! metre of depth in 2D\], the wall probe's pressure integrated over the solid's wetted faces.
//!
//! A solid's face lies half a spacing in front of the centres of its outer row of wall particles.
//! It is cut into elements of side l0 (of length l0 in 2D), one in front of each wall particle of
//! that row ([`crate::case::Tank::face_elements`], [`crate::case::Obstacle::face_elements`]); an
//! element is kept where the lattice point half a spacing in front of it is a place fluid can be
//! (inside a tank's inner box and outside every obstacle), so that a face against another solid
//! (an obstacle's base on the floor, the floor under it) carries no load. Element `e`, centred at
//! `x_e` with the unit normal `n_e` into the fluid, reads the pressure probe's `p_e` there
//! ([`crate::probes`]: the bounded-weight average over fluid and wall particles within 2.1 l0) and
//! pushes the solid with `−p_e A n_e`, `A = l0^(D−1)`:
//!
//! `F = −A Σ_e p_e n_e`
//!
//! An element with no fluid or wall particle in range (NaN) adds nothing. The pressure is a gauge
//! pressure (zero at the free surface), so `F` is the net force with the air's pressure on the
//! solid's dry side. In still water a tank's floor carries the water's weight and a side wall
//! `ρ g H²/2` per metre of its width (`tests/probes.rs`).

use crate::particles::{Particles, Vector};
use crate::probes::pressures_at;

/// One element of a solid's face: its centre on the face and its normal into the fluid.
#[derive(Clone, Debug, PartialEq)]
pub struct FaceElement {
    /// Centre \[m\] (one component per dimension).
    pub point: Vec<f64>,
    /// The axis the normal lies along.
    pub axis: usize,
    /// The normal's sign along it: `+1` when the fluid lies towards larger coordinates.
    pub sign: f64,
}

/// A named force probe: the faces of a tank wall or an obstacle.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceProbe {
    /// Column names start with it.
    pub name: String,
    /// The solid, as a case file names it (`geometry.tank[0] x_max`, `geometry.obstacle[1]`).
    pub solid: String,
    /// The wetted face elements, in a fixed order (the order of the sum).
    pub elements: Vec<FaceElement>,
    /// An element's area, `l0^(D−1)` \[m²; m in 2D\].
    pub area: f64,
}

impl ForceProbe {
    /// The wetted faces' area \[m²; m in 2D\].
    pub fn wetted_area(&self) -> f64 {
        self.elements.len() as f64 * self.area
    }
}

/// The units of a force probe in `dimension` dimensions: its CSV columns' suffix, its reading's
/// unit in words and its area's unit (`("N_per_m", "N per metre of depth", "m")` in 2D).
pub fn units(dimension: usize) -> (&'static str, &'static str, &'static str) {
    match dimension {
        2 => ("N_per_m", "N per metre of depth", "m"),
        _ => ("N", "N", "m²"),
    }
}

/// What each of `forces` reads now: `D` components per probe, in their order \[N; N/m in 2D\]
/// (see the module doc). Every element's pressure is read in one pass ([`pressures_at`]) and each
/// probe sums its elements in their order, so the result is the same for any thread count.
pub fn force_readings<const D: usize>(
    particles: &Particles<D>,
    forces: &[ForceProbe],
    spacing: f64,
) -> Vec<f64> {
    let points: Vec<Vector<D>> = forces
        .iter()
        .flat_map(|f| &f.elements)
        .map(|e| Vector::<D>::from_fn(|d, _| e.point[d]))
        .collect();
    let mut pressures = pressures_at(particles, &points, spacing).into_iter();
    let mut readings = Vec::with_capacity(D * forces.len());
    for force in forces {
        let mut total = [0.0; D];
        for (element, p) in force.elements.iter().zip(pressures.by_ref()) {
            if p.is_finite() {
                total[element.axis] -= element.sign * p * force.area;
            }
        }
        readings.extend(total);
    }
    readings
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleKind;

    /// A 2D floor of three elements under a uniform pressure and a wall element beside a linear
    /// one: the floor is pushed down by p A per element, the wall outwards by the pressure at its
    /// centre; an element out of range adds nothing.
    #[test]
    fn a_force_is_the_probed_pressure_times_the_area_against_the_normal() {
        let l0 = 0.1;
        let mut position = Vec::new();
        for i in 0..8 {
            for j in 0..6 {
                position.push(Vector::<2>::new(l0 * i as f64, l0 * j as f64));
            }
        }
        let n = position.len();
        let mut s = Particles::new(position, vec![ParticleKind::Fluid; n]);
        s.pressure.fill(500.0);
        let element = |x: f64, y: f64, axis, sign| FaceElement {
            point: vec![x, y],
            axis,
            sign,
        };
        let floor = ForceProbe {
            name: "floor".into(),
            solid: "test".into(),
            elements: vec![
                element(0.3, 0.05, 1, 1.0),
                element(0.4, 0.05, 1, 1.0),
                element(0.5, 0.05, 1, 1.0),
                element(9.0, 9.0, 1, 1.0),
            ],
            area: l0,
        };
        let mut wall = floor.clone();
        wall.name = "wall".into();
        wall.elements = vec![element(0.75, 0.25, 0, -1.0)];
        let f = force_readings(&s, &[floor.clone(), wall.clone()], l0);
        assert_eq!(f.len(), 4);
        assert!(
            (f[0]).abs() < 1e-12 && (f[1] + 3.0 * 500.0 * l0).abs() < 1e-9,
            "{f:?}"
        );
        assert!(
            (f[2] - 500.0 * l0).abs() < 1e-9 && f[3].abs() < 1e-12,
            "{f:?}"
        );
        // The linear field p = 1000 y is read at the element's height on a symmetric patch.
        for i in 0..n {
            s.pressure[i] = 1000.0 * s.position[i][1];
        }
        let centre = ForceProbe {
            elements: vec![element(0.4, 0.25, 0, -1.0)],
            ..wall
        };
        let f = force_readings(&s, &[centre], l0);
        assert!((f[0] - 250.0 * l0).abs() < 1e-9, "{f:?}");
    }
}
