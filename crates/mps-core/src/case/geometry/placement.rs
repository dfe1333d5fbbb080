//! Where fluid blocks and obstacles lie against the walls: fluid drawn over a wall (refused by
//! the case) and fluid or an obstacle outside every tank (warned about).

use super::{points_in, tank_kind, FluidBlock, Solids};
use crate::particles::Vector;

/// A fluid block that takes lattice points of a tank's wall or dummy layers or of an obstacle.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidOverWall {
    /// Index of the fluid block.
    pub block: usize,
    /// The case-file key of the tank or obstacle that holds the point
    /// (`geometry.tank[k]`, `geometry.obstacle[k]`).
    pub solid: String,
    /// The first such point \[m\].
    pub point: Vec<f64>,
}

/// The first fluid block (in order) that covers a lattice point the tanks or obstacles make wall
/// or dummy wall: the fluid would replace those wall particles, which is never meant (a fluid box
/// drawn over the walls). Only the blocks' own lattice points are visited.
pub fn fluid_over_walls<const D: usize>(
    spacing: f64,
    solids: &Solids,
    fluid: &[FluidBlock],
) -> Option<FluidOverWall> {
    fluid.iter().enumerate().find_map(|(block, b)| {
        b.lattice_points::<D>(spacing).find_map(|x| {
            let obstacle = solids
                .obstacles
                .iter()
                .position(|o| o.kind(&x, spacing).is_some());
            let tank = || {
                solids
                    .tanks
                    .iter()
                    .position(|t| tank_kind(&x, spacing, std::slice::from_ref(t)).is_some())
            };
            let solid = match obstacle {
                Some(k) => format!("geometry.obstacle[{k}]"),
                None => format!("geometry.tank[{}]", tank()?),
            };
            Some(FluidOverWall {
                block,
                solid,
                point: x.iter().copied().collect(),
            })
        })
    })
}

/// A fluid block or obstacle with lattice points in no tank's inner box.
#[derive(Clone, Debug, PartialEq)]
pub struct OutsideTanks {
    /// Its case-file key (`geometry.fluid[k]`, `geometry.obstacle[k]`).
    pub key: String,
    /// Its lattice points outside every tank's inner box.
    pub outside: usize,
    /// All its lattice points.
    pub points: usize,
}

/// The fluid blocks with lattice points outside every tank's inner box (open tops unbounded
/// upward), which no wall holds, and the obstacles with every point outside, which stand where no
/// tank's fluid is; nothing for a case without tanks.
pub fn outside_tanks<const D: usize>(
    spacing: f64,
    solids: &Solids,
    fluid: &[FluidBlock],
) -> Vec<OutsideTanks> {
    if solids.tanks.is_empty() {
        return Vec::new();
    }
    let count = |key: String, points: &mut dyn Iterator<Item = Vector<D>>| {
        let mut counted = OutsideTanks {
            key,
            outside: 0,
            points: 0,
        };
        for x in points {
            counted.points += 1;
            if !solids.tanks.iter().any(|t| t.holds(&x, spacing)) {
                counted.outside += 1;
            }
        }
        counted
    };
    let blocks = fluid.iter().enumerate().map(|(k, b)| {
        let counted = count(
            format!("geometry.fluid[{k}]"),
            &mut b.lattice_points::<D>(spacing),
        );
        Some(counted).filter(|c| c.outside > 0)
    });
    let obstacles = solids.obstacles.iter().enumerate().map(|(k, o)| {
        let counted = count(
            format!("geometry.obstacle[{k}]"),
            &mut points_in::<D>(&o.min, &o.max, spacing),
        );
        Some(counted).filter(|c| c.outside == c.points)
    });
    blocks.chain(obstacles).flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::super::tests::{book_tank, only};
    use super::super::{Obstacle, Tank};
    use super::*;

    #[test]
    fn fluid_over_walls_finds_blocks_that_take_wall_points() {
        let l0 = 0.025;
        let block = |min: [f64; 2], max: [f64; 2]| FluidBlock::cuboid(min.to_vec(), max.to_vec());
        let tank = [book_tank(0.6)];
        let inside = block([0.0, 0.0], [0.25, 0.5]);
        // A drop above the open top and a column filling the inner box up to the side walls.
        let above = block([0.4, 0.7], [0.6, 0.9]);
        let full = block([0.0, 0.0], [1.0, 0.3]);
        assert_eq!(
            fluid_over_walls::<2>(l0, &only(&tank), &[inside.clone(), above, full]),
            None
        );
        let into_floor = block([0.3, -0.05], [0.4, 0.1]);
        let found = fluid_over_walls::<2>(l0, &only(&tank), &[inside, into_floor]).unwrap();
        assert_eq!((found.block, found.solid.as_str()), (1, "geometry.tank[0]"));
        assert!((found.point[0] - 0.325).abs() < 1e-12 && (found.point[1] + 0.025).abs() < 1e-12);
    }

    #[test]
    fn fluid_and_obstacles_outside_every_tank_are_found_in_2d_and_3d() {
        let l0 = 0.1;
        let block = |min: &[f64], max: &[f64]| FluidBlock::cuboid(min.to_vec(), max.to_vec());
        let obstacle = |min: &[f64], max: &[f64]| Obstacle {
            min: min.to_vec(),
            max: max.to_vec(),
            wall_layers: 1,
        };
        // 2D, open tank (0, 1] × (0, 0.6]: fluid above its top is held, beside it is not.
        let tank = [book_tank(0.6)];
        let fluid = [
            block(&[0.0, 0.0], &[0.2, 0.9]),
            block(&[0.8, 0.0], &[1.3, 0.2]),
        ];
        let obstacles = [
            obstacle(&[1.5, 0.0], &[1.7, 0.2]),
            obstacle(&[0.9, 0.0], &[1.3, 0.2]),
        ];
        let solids = Solids {
            tanks: &tank,
            obstacles: &obstacles,
        };
        let found = outside_tanks::<2>(l0, &solids, &fluid);
        let counts: Vec<_> = found
            .iter()
            .map(|o| (o.key.as_str(), o.outside, o.points))
            .collect();
        // Block 1 has 5 × 2 points, 3 × 2 of them beyond x = 1; obstacle 1 reaches into the
        // tank, obstacle 0 has none of its 2 × 2 points in it.
        assert_eq!(
            counts,
            [("geometry.fluid[1]", 6, 10), ("geometry.obstacle[0]", 4, 4)]
        );
        assert!(outside_tanks::<2>(l0, &only(&[]), &fluid).is_empty());
        // 3D, closed tank (0, 1] × (0, 0.6] × (0, 0.5]: fluid over its lid is not held.
        let tank = [Tank {
            min: vec![0.0; 3],
            max: vec![1.0, 0.6, 0.5],
            closed_top: true,
            ..book_tank(0.6)
        }];
        let fluid = [
            block(&[0.0, 0.0, 0.0], &[0.2, 0.3, 0.5]),
            block(&[0.0, 0.5, 0.0], &[0.2, 0.8, 0.2]),
        ];
        let found = outside_tanks::<3>(l0, &only(&tank), &fluid);
        assert_eq!(found.len(), 1);
        assert_eq!(
            (found[0].key.as_str(), found[0].outside, found[0].points),
            ("geometry.fluid[1]", 2 * 2 * 2, 2 * 3 * 2)
        );
    }
}
