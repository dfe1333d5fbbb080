//! Particle generation on the lattice `(i·l0, j·l0[, k·l0])` by the book's box rule.
//!
//! A point `x` is inside a box `(a, b]` along an axis when `x > a + ε` and `x ≤ b + ε`, with
//! `ε = 0.01 l0` (the book's `EPS`; `0.6/0.025` is not 24 in f64). Axis 1 is vertical. For each
//! tank, in the book's order: the dummy region (inner box grown by wall + dummy layers) is dummy,
//! the wall region (grown by wall layers) is wall, for an open top the top `wall_layers` rows of the
//! whole dummy region are wall as well, and the inner box (unbounded upward for an open top) is
//! emptied; then obstacles are filled (their outer `wall_layers` rows wall, the core dummy) and
//! fluid boxes are filled. Points are generated with axis 0 outermost, as the book's loops, so
//! particle indices follow the book's order.

mod faces;
mod fluid;
mod placement;

pub use faces::Side;
pub use fluid::{FluidBlock, FluidShape, LinearVelocity};

pub use placement::{fluid_over_walls, outside_tanks, FluidOverWall, OutsideTanks};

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

/// A solid box inside a tank: the lattice points in `(min, max]`, as a fluid block would take
/// them, the outer `wall_layers` rows wall particles and the rest dummy walls. Its faces lie half
/// a spacing outside its outer rows, like a tank's.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Lower corner \[m\].
    pub min: Vec<f64>,
    /// Upper corner \[m\].
    pub max: Vec<f64>,
    /// Wall layers under each face.
    pub wall_layers: u32,
}

impl Obstacle {
    /// Centre coordinates of the outer rows: `(lower, upper)` per axis.
    pub fn outer_rows(&self, spacing: f64) -> Vec<(f64, f64)> {
        let eps = 0.01 * spacing;
        (0..self.min.len())
            .map(|d| {
                let lower = spacing * (((self.min[d] + eps) / spacing).floor() + 1.0);
                let upper = spacing * ((self.max[d] + eps) / spacing).floor();
                (lower, upper)
            })
            .collect()
    }

    /// Its wall and dummy particles `[wall, dummy]` (before other obstacles or fluid overlap it).
    pub fn counts<const D: usize>(&self, spacing: f64) -> [usize; 2] {
        let mut counts = [0; 2];
        for x in points_around::<D>(&self.min, &self.max, spacing) {
            match self.kind(&x, spacing) {
                Some(ParticleKind::Wall) => counts[0] += 1,
                Some(_) => counts[1] += 1,
                None => {}
            }
        }
        counts
    }

    /// The kind the obstacle gives the lattice point `x` (`None`: outside it).
    fn kind<const D: usize>(&self, x: &Vector<D>, spacing: f64) -> Option<ParticleKind> {
        let eps = 0.01 * spacing;
        if !Region::<D>::of(&self.min, &self.max).contains(x, eps) {
            return None;
        }
        let depth = f64::from(self.wall_layers) * spacing;
        let rows = self.outer_rows(spacing);
        let near_face =
            (0..D).any(|d| x[d] < rows[d].0 + depth - eps || x[d] > rows[d].1 - depth + eps);
        Some(if near_face {
            ParticleKind::Wall
        } else {
            ParticleKind::DummyWall
        })
    }
}

/// `(lower, upper]` intervals per axis (`f64::INFINITY` for unbounded).
struct Region<const D: usize> {
    lower: [f64; D],
    upper: [f64; D],
}

impl<const D: usize> Region<D> {
    /// The box `(min, max]` of corners with `D` components.
    fn of(min: &[f64], max: &[f64]) -> Self {
        Region {
            lower: std::array::from_fn(|d| min[d]),
            upper: std::array::from_fn(|d| max[d]),
        }
    }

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

    /// The box its wall and dummy particles fill: the inner box grown by every layer (for an
    /// open top, up to the top of the walls), `(min, max)`.
    pub fn outer_box(&self, spacing: f64) -> (Vec<f64>, Vec<f64>) {
        fn bounds<const D: usize>(region: Region<D>) -> (Vec<f64>, Vec<f64>) {
            (region.lower.to_vec(), region.upper.to_vec())
        }
        let layers = self.wall_layers + self.dummy_layers;
        if self.min.len() == 3 {
            bounds(self.grown::<3>(layers, spacing))
        } else {
            bounds(self.grown::<2>(layers, spacing))
        }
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

    /// Whether the lattice point `x` lies in its inner box, where it holds fluid (unbounded
    /// upward for an open top).
    fn holds<const D: usize>(&self, x: &Vector<D>, spacing: f64) -> bool {
        let mut inner = self.grown::<D>(0, spacing);
        if !self.closed_top {
            inner.upper[1] = f64::INFINITY;
        }
        inner.contains(x, 0.01 * spacing)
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
        if tank.holds(x, spacing) {
            kind = None;
        }
    }
    kind
}

/// The kind the walls (tanks, then obstacles over them) give the lattice point `x`.
fn solid_kind<const D: usize>(
    x: &Vector<D>,
    spacing: f64,
    solids: &Solids,
) -> Option<ParticleKind> {
    solids
        .obstacles
        .iter()
        .rev()
        .find_map(|o| o.kind(x, spacing))
        .or_else(|| tank_kind(x, spacing, solids.tanks))
}

/// The kind of the lattice point `x` and its starting velocity: fluid with the velocity of the
/// first block that holds it, else what the solids make it, at rest (`None`: empty).
fn classify<const D: usize>(
    x: &Vector<D>,
    spacing: f64,
    solids: &Solids,
    fluid: &[FluidBlock],
) -> Option<(ParticleKind, Vector<D>)> {
    let eps = 0.01 * spacing;
    match fluid.iter().find(|b| b.contains(x, eps)) {
        Some(b) => Some((ParticleKind::Fluid, b.velocity_at(x))),
        None => solid_kind(x, spacing, solids).map(|k| (k, Vector::<D>::zeros())),
    }
}

/// The walls of a case: its tanks and the obstacles inside them.
#[derive(Clone, Copy, Debug)]
pub struct Solids<'a> {
    /// Tanks.
    pub tanks: &'a [Tank],
    /// Obstacles.
    pub obstacles: &'a [Obstacle],
}

/// The lattice points the book's box rule puts in `(min, max]`.
fn points_in<const D: usize>(
    min: &[f64],
    max: &[f64],
    spacing: f64,
) -> impl Iterator<Item = Vector<D>> {
    let region = Region::<D>::of(min, max);
    let eps = 0.01 * spacing;
    points_around::<D>(min, max, spacing).filter(move |x| region.contains(x, eps))
}

/// The lattice points of a box `[min, max]` with a margin of a spacing: a superset of the points
/// the book's box rule puts in `(min, max]`.
fn points_around<const D: usize>(
    min: &[f64],
    max: &[f64],
    spacing: f64,
) -> impl Iterator<Item = Vector<D>> {
    let lo: [i64; D] = std::array::from_fn(|d| (min[d] / spacing).floor() as i64);
    let hi: [i64; D] = std::array::from_fn(|d| (max[d] / spacing).ceil() as i64 + 1);
    lattice_points(lo, hi, spacing)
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

/// Generates the particles of the solids and `fluid` (corners must have `D` components), each
/// fluid particle with the starting velocity of the first block that holds it.
pub fn generate<const D: usize>(
    spacing: f64,
    solids: &Solids,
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
    for t in solids.tanks {
        extend(
            &t.min,
            &t.max,
            f64::from(t.wall_layers + t.dummy_layers) * spacing,
        );
    }
    for o in solids.obstacles {
        extend(&o.min, &o.max, 0.0);
    }
    for b in fluid {
        extend(&b.min, &b.max, 0.0);
    }
    let (mut position, mut kind, mut velocity) = (Vec::new(), Vec::new(), Vec::new());
    for x in lattice_points(lo, hi, spacing) {
        if let Some((k, u)) = classify(&x, spacing, solids, fluid) {
            position.push(x);
            kind.push(k);
            velocity.push(u);
        }
    }
    let mut particles = Particles::new(position, kind);
    particles.velocity = velocity;
    particles
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn book_tank(top: f64) -> Tank {
        Tank {
            min: vec![0.0, 0.0],
            max: vec![1.0, top],
            wall_layers: 2,
            dummy_layers: 2,
            closed_top: false,
        }
    }

    /// The solids of `tanks` without obstacles.
    pub(super) fn only(tanks: &[Tank]) -> Solids<'_> {
        Solids {
            tanks,
            obstacles: &[],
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
        let fluid = [FluidBlock::cuboid(vec![0.0, 0.0], vec![0.25, 0.5])];
        assert_eq!(
            counts(&generate::<2>(0.01, &only(&[book_tank(0.6)]), &fluid)),
            [1250, 456, 456]
        );
    }

    #[test]
    fn book_geometry_has_200_192_192_particles() {
        let fluid = [FluidBlock::cuboid(vec![0.0, 0.0], vec![0.25, 0.5])];
        let p = generate::<2>(0.025, &only(&[book_tank(0.6)]), &fluid);
        assert_eq!(counts(&p), [200, 192, 192]);
        // The book's first particle is the dummy at (−3 l0, −3 l0).
        assert_eq!(p.kind[0], ParticleKind::DummyWall);
        assert!((p.position[0] - Vector::<2>::new(-0.075, -0.075)).norm() < 1e-15);
    }

    #[test]
    fn an_obstacle_takes_its_box_points_with_wall_rows_around_a_dummy_core() {
        let l0 = 0.01;
        let tank = [book_tank(0.6)];
        // 6 × 5 points in 2D, 6 × 5 × 4 in 3D; two wall layers leave a 2 × 1 (× 0) dummy core.
        let obstacle = Obstacle {
            min: vec![0.5, 0.0],
            max: vec![0.56, 0.05],
            wall_layers: 2,
        };
        let fluid = [FluidBlock::cuboid(vec![0.0, 0.0], vec![0.25, 0.5])];
        let with = Solids {
            tanks: &tank,
            obstacles: std::slice::from_ref(&obstacle),
        };
        let bare = counts(&generate::<2>(l0, &only(&tank), &fluid));
        let solid = counts(&generate::<2>(l0, &with, &fluid));
        assert_eq!(solid, [bare[0], bare[1] + 28, bare[2] + 2]);
        assert_eq!(obstacle.counts::<2>(l0), [28, 2]);
        assert_eq!(obstacle.outer_rows(l0), vec![(0.51, 0.56), (0.01, 0.05)]);
        let tank3 = [Tank {
            min: vec![0.0, 0.0, 0.0],
            max: vec![1.0, 0.6, 0.1],
            wall_layers: 2,
            dummy_layers: 2,
            closed_top: false,
        }];
        let obstacle3 = Obstacle {
            min: vec![0.5, 0.0, 0.0],
            max: vec![0.56, 0.05, 0.04],
            wall_layers: 2,
        };
        let fluid3 = [FluidBlock::cuboid(
            vec![0.0, 0.0, 0.0],
            vec![0.25, 0.5, 0.1],
        )];
        let bare = counts(&generate::<3>(l0, &only(&tank3), &fluid3));
        let with3 = Solids {
            tanks: &tank3,
            obstacles: std::slice::from_ref(&obstacle3),
        };
        assert_eq!(
            counts(&generate::<3>(l0, &with3, &fluid3)),
            [bare[0], bare[1] + 120, bare[2]]
        );
        // Fluid over the obstacle is found and named.
        let over = [FluidBlock::cuboid(vec![0.45, 0.0], vec![0.52, 0.1])];
        let found = fluid_over_walls::<2>(l0, &with, &over).unwrap();
        assert_eq!(found.solid, "geometry.obstacle[0]");
        assert!((found.point[0] - 0.51).abs() < 1e-12 && (found.point[1] - 0.01).abs() < 1e-12);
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
