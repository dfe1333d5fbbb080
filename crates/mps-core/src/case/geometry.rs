//! Particle generation on the lattice `(i·l0, j·l0[, k·l0])` by the book's box rule.
//!
//! A point `x` is inside a box `(a, b]` along an axis when `x > a + ε` and `x ≤ b + ε`, with
//! `ε = 0.01 l0` (the book's `EPS`; `0.6/0.025` is not 24 in f64). Axis 1 is vertical. For each
//! tank, in the book's order: the dummy region (inner box grown by wall + dummy layers) is dummy,
//! the wall region (grown by wall layers) is wall, for an open top the top `wall_layers` rows of the
//! whole dummy region are wall as well, and the inner box (unbounded upward for an open top) is
//! emptied; then fluid boxes are filled. Points are generated with axis 0 outermost, as the book's
//! loops, so particle indices follow the book's order.

use crate::particles::{ParticleKind, Particles, Vector};

/// A tank: walls and dummy walls around an inner box.
#[derive(Clone, Debug, PartialEq)]
pub struct Tank {
    /// Inner box lower corner \[m\].
    pub min: Vec<f64>,
    /// Inner box upper corner \[m\] (for an open top, the top of the walls).
    pub max: Vec<f64>,
    /// Wall layers.
    pub wall_layers: u32,
    /// Dummy layers.
    pub dummy_layers: u32,
    /// Whether the top is closed.
    pub closed_top: bool,
}

/// A block of fluid `(min, max]` \[m\].
#[derive(Clone, Debug, PartialEq)]
pub struct FluidBlock {
    /// Lower corner \[m\].
    pub min: Vec<f64>,
    /// Upper corner \[m\].
    pub max: Vec<f64>,
}

/// `(lower, upper]` intervals per axis (`f64::INFINITY` for unbounded).
struct Region<const D: usize> {
    lower: [f64; D],
    upper: [f64; D],
}

impl<const D: usize> Region<D> {
    fn contains(&self, x: &Vector<D>, eps: f64) -> bool {
        (0..D).all(|d| x[d] > self.lower[d] + eps && x[d] <= self.upper[d] + eps)
    }
}

impl Tank {
    fn grown<const D: usize>(&self, layers: u32, spacing: f64) -> Region<D> {
        let g = f64::from(layers) * spacing;
        let mut region = Region {
            lower: [0.0; D],
            upper: [0.0; D],
        };
        for d in 0..D {
            region.lower[d] = self.min[d] - g;
            region.upper[d] = self.max[d] + g;
        }
        if !self.closed_top {
            region.upper[1] = self.max[1];
        }
        region
    }

    /// Centre coordinates of the innermost wall rows: `(lower, upper)` per axis. A fluid centre
    /// beyond them (below the top of an open tank) is inside the wall.
    pub fn inner_wall_rows(&self, spacing: f64) -> Vec<(f64, f64)> {
        let eps = 0.01 * spacing;
        (0..self.min.len())
            .map(|d| {
                let lower = spacing * ((self.min[d] + eps) / spacing).floor();
                let upper = spacing * (((self.max[d] + eps) / spacing).floor() + 1.0);
                (lower, upper)
            })
            .collect()
    }

    /// Whether `x` lies beyond the inner wall rows, inside the wall band, below an open top.
    pub fn is_inside_wall<const D: usize>(&self, x: &Vector<D>, spacing: f64) -> bool {
        let rows = self.inner_wall_rows(spacing);
        let outer = self.grown::<D>(self.wall_layers + self.dummy_layers, spacing);
        let eps = 0.01 * spacing;
        if !outer.contains(x, eps) {
            return false;
        }
        (0..D).any(|d| {
            let beyond_upper = x[d] > rows[d].1 + eps && (d != 1 || self.closed_top);
            x[d] < rows[d].0 - eps || beyond_upper
        })
    }
}

impl FluidBlock {
    fn region<const D: usize>(&self) -> Region<D> {
        Region {
            lower: std::array::from_fn(|d| self.min[d]),
            upper: std::array::from_fn(|d| self.max[d]),
        }
    }
}

/// The kind the tanks give the lattice point `x` (`None`: empty).
fn tank_kind<const D: usize>(x: &Vector<D>, spacing: f64, tanks: &[Tank]) -> Option<ParticleKind> {
    let eps = 0.01 * spacing;
    let mut kind = None;
    for tank in tanks {
        let dummy = tank.grown::<D>(tank.wall_layers + tank.dummy_layers, spacing);
        if dummy.contains(x, eps) {
            kind = Some(ParticleKind::DummyWall);
        }
        if tank.grown::<D>(tank.wall_layers, spacing).contains(x, eps) {
            kind = Some(ParticleKind::Wall);
        }
        if !tank.closed_top {
            let mut top_rows = dummy;
            top_rows.lower[1] = tank.max[1] - f64::from(tank.wall_layers) * spacing;
            if top_rows.contains(x, eps) {
                kind = Some(ParticleKind::Wall);
            }
        }
        let mut inner = tank.grown::<D>(0, spacing);
        if !tank.closed_top {
            inner.upper[1] = f64::INFINITY;
        }
        if inner.contains(x, eps) {
            kind = None;
        }
    }
    kind
}

fn classify<const D: usize>(
    x: &Vector<D>,
    spacing: f64,
    tanks: &[Tank],
    fluid: &[FluidBlock],
) -> Option<ParticleKind> {
    let eps = 0.01 * spacing;
    if fluid.iter().any(|b| b.region::<D>().contains(x, eps)) {
        Some(ParticleKind::Fluid)
    } else {
        tank_kind(x, spacing, tanks)
    }
}

/// A fluid block that takes lattice points of a tank's wall or dummy layers.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidOverWall {
    /// Index of the fluid block.
    pub block: usize,
    /// Index of a tank whose layers hold the point.
    pub tank: usize,
    /// The first such point \[m\].
    pub point: Vec<f64>,
}

/// The first fluid block (in order) that covers a lattice point the tanks make wall or dummy wall:
/// the fluid would replace those wall particles, which is never meant (a fluid box drawn over
/// the walls). Only the blocks' own lattice points are visited.
pub fn fluid_over_walls<const D: usize>(
    spacing: f64,
    tanks: &[Tank],
    fluid: &[FluidBlock],
) -> Option<FluidOverWall> {
    let eps = 0.01 * spacing;
    fluid.iter().enumerate().find_map(|(block, b)| {
        let region = b.region::<D>();
        let lo: [i64; D] = std::array::from_fn(|d| (b.min[d] / spacing).floor() as i64);
        let hi: [i64; D] = std::array::from_fn(|d| (b.max[d] / spacing).ceil() as i64 + 1);
        lattice_points(lo, hi, spacing).find_map(|x| {
            let wall = region.contains(&x, eps) && tank_kind(&x, spacing, tanks).is_some();
            wall.then(|| FluidOverWall {
                block,
                tank: tanks
                    .iter()
                    .position(|t| tank_kind(&x, spacing, std::slice::from_ref(t)).is_some())
                    .unwrap_or(0),
                point: x.iter().copied().collect(),
            })
        })
    })
}

/// The lattice points `l0·index` for `lo ≤ index ≤ hi` per axis, axis 0 outermost (the book's
/// loop order).
fn lattice_points<const D: usize>(
    lo: [i64; D],
    hi: [i64; D],
    spacing: f64,
) -> impl Iterator<Item = Vector<D>> {
    let mut index = Some(lo).filter(|_| (0..D).all(|d| lo[d] <= hi[d]));
    std::iter::from_fn(move || {
        let current = index?;
        // Odometer with the last axis fastest.
        let mut next = current;
        index = (0..D).rev().find_map(|d| {
            if next[d] < hi[d] {
                next[d] += 1;
                Some(next)
            } else {
                next[d] = lo[d];
                None
            }
        });
        Some(Vector::<D>::from_fn(|d, _| spacing * current[d] as f64))
    })
}

/// Generates the particles of `tanks` and `fluid` (corners must have `D` components).
pub fn generate<const D: usize>(
    spacing: f64,
    tanks: &[Tank],
    fluid: &[FluidBlock],
) -> Particles<D> {
    let mut lo = [i64::MAX; D];
    let mut hi = [i64::MIN; D];
    let mut extend = |min: &[f64], max: &[f64], grow: f64| {
        for d in 0..D {
            lo[d] = lo[d].min(((min[d] - grow) / spacing).floor() as i64 - 1);
            hi[d] = hi[d].max(((max[d] + grow) / spacing).ceil() as i64 + 1);
        }
    };
    for t in tanks {
        extend(
            &t.min,
            &t.max,
            f64::from(t.wall_layers + t.dummy_layers) * spacing,
        );
    }
    for b in fluid {
        extend(&b.min, &b.max, 0.0);
    }
    let (mut position, mut kind) = (Vec::new(), Vec::new());
    for x in lattice_points(lo, hi, spacing) {
        if let Some(k) = classify(&x, spacing, tanks, fluid) {
            position.push(x);
            kind.push(k);
        }
    }
    Particles::new(position, kind)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn book_tank(top: f64) -> Tank {
        Tank {
            min: vec![0.0, 0.0],
            max: vec![1.0, top],
            wall_layers: 2,
            dummy_layers: 2,
            closed_top: false,
        }
    }

    fn counts<const D: usize>(p: &Particles<D>) -> [usize; 3] {
        [
            p.count(ParticleKind::Fluid),
            p.count(ParticleKind::Wall),
            p.count(ParticleKind::DummyWall),
        ]
    }

    #[test]
    fn thesis_geometry_has_1250_456_456_particles() {
        let fluid = [FluidBlock {
            min: vec![0.0, 0.0],
            max: vec![0.25, 0.5],
        }];
        assert_eq!(
            counts(&generate::<2>(0.01, &[book_tank(0.6)], &fluid)),
            [1250, 456, 456]
        );
    }

    #[test]
    fn book_geometry_has_200_192_192_particles() {
        let fluid = [FluidBlock {
            min: vec![0.0, 0.0],
            max: vec![0.25, 0.5],
        }];
        let p = generate::<2>(0.025, &[book_tank(0.6)], &fluid);
        assert_eq!(counts(&p), [200, 192, 192]);
        // The book's first particle is the dummy at (−3 l0, −3 l0).
        assert_eq!(p.kind[0], ParticleKind::DummyWall);
        assert!((p.position[0] - Vector::<2>::new(-0.075, -0.075)).norm() < 1e-15);
    }

    #[test]
    fn fluid_over_walls_finds_blocks_that_take_wall_points() {
        let l0 = 0.025;
        let block = |min: [f64; 2], max: [f64; 2]| FluidBlock {
            min: min.to_vec(),
            max: max.to_vec(),
        };
        let tank = [book_tank(0.6)];
        let inside = block([0.0, 0.0], [0.25, 0.5]);
        // A drop above the open top and a column filling the inner box up to the side walls.
        let above = block([0.4, 0.7], [0.6, 0.9]);
        let full = block([0.0, 0.0], [1.0, 0.3]);
        assert_eq!(
            fluid_over_walls::<2>(l0, &tank, &[inside.clone(), above, full]),
            None
        );
        let into_floor = block([0.3, -0.05], [0.4, 0.1]);
        let found = fluid_over_walls::<2>(l0, &tank, &[inside, into_floor]).unwrap();
        assert_eq!((found.block, found.tank), (1, 0));
        assert!((found.point[0] - 0.325).abs() < 1e-12 && (found.point[1] + 0.025).abs() < 1e-12);
    }

    #[test]
    fn inside_wall_test_uses_the_inner_rows() {
        let t = book_tank(0.6);
        let l0 = 0.01;
        assert!(!t.is_inside_wall(&Vector::<2>::new(0.004, 0.3), l0));
        assert!(t.is_inside_wall(&Vector::<2>::new(-0.004, 0.3), l0));
        assert!(t.is_inside_wall(&Vector::<2>::new(1.013, 0.3), l0));
        assert!(!t.is_inside_wall(&Vector::<2>::new(1.009, 0.3), l0));
        assert!(t.is_inside_wall(&Vector::<2>::new(0.5, -0.002), l0));
        assert!(!t.is_inside_wall(&Vector::<2>::new(-0.004, 0.65), l0));
    }
}
