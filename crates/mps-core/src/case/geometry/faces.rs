//! The wetted face elements of a tank wall or an obstacle, which a force probe integrates the
//! pressure over ([`crate::forces`]): one element of side l0 in front of each wall particle of the
//! solid's outer row under the face, centred on the face (half a spacing in front of the row), kept
//! where the lattice point half a spacing in front of it is a place fluid can be.

use super::{lattice_points, Obstacle, Solids, Tank};
use crate::forces::FaceElement;
use crate::particles::Vector;

/// One of a tank's walls: the face at the lower or upper end of its inner box along an axis
/// (axis 1 lower: the floor; axis 1 upper: the lid of a closed top).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Side {
    /// The axis the face is normal to.
    pub axis: usize,
    /// Whether it is the face at the upper end.
    pub upper: bool,
}

/// The lattice index of `x` (a multiple of `spacing` up to rounding).
fn index(x: f64, spacing: f64) -> i64 {
    (x / spacing).round() as i64
}

/// Whether fluid can be at the lattice point `x`: inside a tank's inner box and no obstacle's.
fn wettable<const D: usize>(x: &Vector<D>, spacing: f64, solids: &Solids) -> bool {
    solids.tanks.iter().any(|t| t.holds(x, spacing))
        && solids
            .obstacles
            .iter()
            .all(|o| o.kind(x, spacing).is_none())
}

/// The elements of the face normal to `axis` at `face` with the fluid towards `sign`, one per
/// lattice index `lateral[d].0 ..= lateral[d].1` along each other axis `d` (the last axis fastest),
/// the wettable ones only.
fn face<const D: usize>(
    axis: usize,
    sign: f64,
    face: f64,
    lateral: [(i64, i64); D],
    spacing: f64,
    solids: &Solids,
) -> Vec<FaceElement> {
    let mut lo = lateral.map(|r| r.0);
    let mut hi = lateral.map(|r| r.1);
    (lo[axis], hi[axis]) = (0, 0);
    lattice_points::<D>(lo, hi, spacing)
        .filter_map(|mut point| {
            point[axis] = face;
            let mut front = point;
            front[axis] += 0.5 * spacing * sign;
            wettable(&front, spacing, solids).then(|| FaceElement {
                point: point.iter().copied().collect(),
                axis,
                sign,
            })
        })
        .collect()
}

impl Tank {
    /// The wetted elements of its wall `side`: in front of the wall particles of its inner wall
    /// row strictly between the other walls' inner rows (up to the top of the walls of an open
    /// top). A lid is the caller's to refuse on an open top.
    pub fn face_elements<const D: usize>(
        &self,
        side: Side,
        spacing: f64,
        solids: &Solids,
    ) -> Vec<FaceElement> {
        let rows = self.inner_wall_rows(spacing);
        let lateral =
            std::array::from_fn(|d| (index(rows[d].0, spacing) + 1, index(rows[d].1, spacing) - 1));
        let (row, sign) = if side.upper {
            (rows[side.axis].1, -1.0)
        } else {
            (rows[side.axis].0, 1.0)
        };
        face::<D>(
            side.axis,
            sign,
            row + 0.5 * spacing * sign,
            lateral,
            spacing,
            solids,
        )
    }
}

impl Obstacle {
    /// The wetted elements of its faces, lower then upper along axis 0, then along 1 (and 2): in
    /// front of every particle of each outer row, edges and corners included.
    pub fn face_elements<const D: usize>(&self, spacing: f64, solids: &Solids) -> Vec<FaceElement> {
        let rows = self.outer_rows(spacing);
        let lateral =
            std::array::from_fn(|d| (index(rows[d].0, spacing), index(rows[d].1, spacing)));
        let mut elements = Vec::new();
        for (axis, &(lower, upper)) in rows.iter().enumerate() {
            for (row, sign) in [(lower, -1.0), (upper, 1.0)] {
                let at = row + 0.5 * spacing * sign;
                elements.extend(face::<D>(axis, sign, at, lateral, spacing, solids));
            }
        }
        elements
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank(max: Vec<f64>, closed_top: bool) -> Tank {
        Tank {
            min: vec![0.0; max.len()],
            max,
            wall_layers: 2,
            dummy_layers: 2,
            closed_top,
        }
    }

    /// In a 2D tank 1 m wide with walls 0.6 m high (l0 = 0.1) the floor has ten elements across its
    /// width and a side wall six up to its top, each centred on the face; a block on the floor
    /// takes the floor under it and its own base out, and its top and sides are wetted.
    #[test]
    fn faces_cover_the_wetted_walls_and_skip_what_a_solid_covers_2d() {
        let l0 = 0.1;
        let t = tank(vec![1.0, 0.6], false);
        let alone = Solids {
            tanks: std::slice::from_ref(&t),
            obstacles: &[],
        };
        let floor = t.face_elements::<2>(
            Side {
                axis: 1,
                upper: false,
            },
            l0,
            &alone,
        );
        assert_eq!(floor.len(), 10);
        assert!(floor.iter().all(|e| e.axis == 1 && e.sign == 1.0));
        assert!((floor[0].point[0] - 0.1).abs() < 1e-12 && (floor[9].point[0] - 1.0).abs() < 1e-12);
        assert!(floor.iter().all(|e| (e.point[1] - 0.05).abs() < 1e-12));
        let right = t.face_elements::<2>(
            Side {
                axis: 0,
                upper: true,
            },
            l0,
            &alone,
        );
        assert_eq!(right.len(), 6);
        assert!(right
            .iter()
            .all(|e| (e.point[0] - 1.05).abs() < 1e-12 && e.sign == -1.0));
        // A block of 2 × 2 lattice points on the floor, x ∈ (0.4, 0.6], y ∈ (0, 0.2].
        let block = Obstacle {
            min: vec![0.4, 0.0],
            max: vec![0.6, 0.2],
            wall_layers: 1,
        };
        let both = Solids {
            tanks: std::slice::from_ref(&t),
            obstacles: std::slice::from_ref(&block),
        };
        let floor = t.face_elements::<2>(
            Side {
                axis: 1,
                upper: false,
            },
            l0,
            &both,
        );
        assert_eq!(floor.len(), 8);
        assert!(floor.iter().all(|e| e.point[0] < 0.45 || e.point[0] > 0.65));
        let faces = block.face_elements::<2>(l0, &both);
        // Two on each side, two on top, none at the base.
        assert_eq!(faces.len(), 6);
        let on = |axis: usize, sign: f64| {
            faces
                .iter()
                .filter(|e| e.axis == axis && e.sign == sign)
                .count()
        };
        assert_eq!(
            [on(0, -1.0), on(0, 1.0), on(1, -1.0), on(1, 1.0)],
            [2, 2, 0, 2]
        );
        let top: Vec<_> = faces.iter().filter(|e| e.axis == 1).collect();
        assert!(top.iter().all(|e| (e.point[1] - 0.25).abs() < 1e-12));
    }

    /// In 3D a closed tank's lid has an element per inner column and a free-standing cube has
    /// its six faces of l0² elements; with the cube on the floor its base is gone.
    #[test]
    fn faces_of_a_closed_tank_and_a_cube_3d() {
        let l0 = 0.1;
        let t = tank(vec![0.5, 0.4, 0.5], true);
        let alone = Solids {
            tanks: std::slice::from_ref(&t),
            obstacles: &[],
        };
        let lid = t.face_elements::<3>(
            Side {
                axis: 1,
                upper: true,
            },
            l0,
            &alone,
        );
        assert_eq!(lid.len(), 25);
        assert!(lid
            .iter()
            .all(|e| (e.point[1] - 0.45).abs() < 1e-12 && e.sign == -1.0));
        let z_min = t.face_elements::<3>(
            Side {
                axis: 2,
                upper: false,
            },
            l0,
            &alone,
        );
        assert_eq!(z_min.len(), 20);
        let floating = Obstacle {
            min: vec![0.1, 0.1, 0.0],
            max: vec![0.3, 0.3, 0.2],
            wall_layers: 1,
        };
        fn with<'a>(t: &'a Tank, o: &'a Obstacle) -> Solids<'a> {
            Solids {
                tanks: std::slice::from_ref(t),
                obstacles: std::slice::from_ref(o),
            }
        }
        let cube = floating.face_elements::<3>(l0, &with(&t, &floating));
        // Its z_min face lies on the tank's z_min wall face: unwetted.
        assert_eq!(cube.len(), 5 * 4);
        let grounded = Obstacle {
            min: vec![0.1, 0.0, 0.1],
            max: vec![0.3, 0.2, 0.3],
            wall_layers: 1,
        };
        let cube = grounded.face_elements::<3>(l0, &with(&t, &grounded));
        assert_eq!(cube.len(), 5 * 4);
        assert!(cube.iter().all(|e| !(e.axis == 1 && e.sign == -1.0)));
    }
}
