//! Fluid blocks: the lattice points of a box `(min, max]`, or of the ellipse (ellipsoid in 3D)
//! inscribed in it, and the velocity its particles start with.

use super::{points_in, Region};
use crate::particles::Vector;

/// Which of its box's lattice points a fluid block fills.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FluidShape {
    /// Every lattice point in `(min, max]` (the book's box rule).
    #[default]
    Box,
    /// The points of the box's rule that lie in the ellipse (2D) or ellipsoid (3D) inscribed in
    /// it: centre `c = (min + max)/2`, semi-axes `h = (max − min)/2`, `Σ ((x − c)/h)² ≤ 1`.
    Ellipsoid,
}

impl FluidShape {
    /// Its name in a case file's `shape`.
    pub fn name(self) -> &'static str {
        match self {
            FluidShape::Box => "box",
            FluidShape::Ellipsoid => "ellipsoid",
        }
    }
}

/// A linear velocity field `u(x) = u_c + G (x − c)` about the block's centre `c` \[m/s\].
#[derive(Clone, Debug, PartialEq)]
pub struct LinearVelocity {
    /// `u_c`, the velocity at the centre \[m/s\] (one component per dimension).
    pub centre: Vec<f64>,
    /// `G`, by rows: `gradient[i][j] = ∂u_i/∂x_j` \[1/s\].
    pub gradient: Vec<Vec<f64>>,
}

impl LinearVelocity {
    /// Component `i` at the offset `offset(j)` from the centre along each axis `j` \[m/s\].
    fn component(&self, i: usize, offset: impl Fn(usize) -> f64) -> f64 {
        let gradient = self.gradient[i].iter().enumerate();
        self.centre[i] + gradient.map(|(j, g)| g * offset(j)).sum::<f64>()
    }
}

/// A block of fluid: the lattice points of `shape` in the box `(min, max]` \[m\].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FluidBlock {
    /// Lower corner \[m\].
    pub min: Vec<f64>,
    /// Upper corner \[m\].
    pub max: Vec<f64>,
    /// Which of the box's points it fills.
    pub shape: FluidShape,
    /// The velocity its particles start with (`None`: at rest).
    pub velocity: Option<LinearVelocity>,
}

impl FluidBlock {
    /// The box `(min, max]` filled, at rest.
    pub fn cuboid(min: Vec<f64>, max: Vec<f64>) -> Self {
        FluidBlock {
            min,
            max,
            ..FluidBlock::default()
        }
    }

    /// Whether the lattice point `x` is one of its points (`eps`: the box rule's tolerance).
    pub(super) fn contains<const D: usize>(&self, x: &Vector<D>, eps: f64) -> bool {
        Region::<D>::of(&self.min, &self.max).contains(x, eps) && self.in_shape(x)
    }

    /// The box's centre along axis `d` \[m\].
    fn centre(&self, d: usize) -> f64 {
        0.5 * (self.min[d] + self.max[d])
    }

    /// `((x − c)/h)²` along axis `d`, `h` the box's half-width: the ellipsoid's term.
    fn ellipsoid_term(&self, d: usize, x: f64) -> f64 {
        ((x - self.centre(d)) / (0.5 * (self.max[d] - self.min[d]))).powi(2)
    }

    fn in_shape<const D: usize>(&self, x: &Vector<D>) -> bool {
        match self.shape {
            FluidShape::Box => true,
            FluidShape::Ellipsoid => {
                (0..D).map(|d| self.ellipsoid_term(d, x[d])).sum::<f64>() <= 1.0 + 1e-9
            }
        }
    }

    /// Whether it holds a lattice point, found without visiting them: along each axis the box rule
    /// allows the indices `k` with `min + ε < k l0 ≤ max + ε`; an ellipsoid's sum of squares is
    /// separable, so its smallest value over the box's points is that of the allowed index
    /// nearest the centre on each axis.
    pub fn holds_a_lattice_point(&self, spacing: f64) -> bool {
        let eps = 0.01 * spacing;
        let mut sum = 0.0;
        for d in 0..self.min.len() {
            let lo = ((self.min[d] + eps) / spacing).floor() + 1.0;
            let hi = ((self.max[d] + eps) / spacing).floor();
            if lo > hi || lo.is_nan() || hi.is_nan() {
                return false;
            }
            if self.shape == FluidShape::Ellipsoid {
                let nearest = (self.centre(d) / spacing).round().clamp(lo, hi);
                sum += self.ellipsoid_term(d, spacing * nearest);
            }
        }
        sum <= 1.0 + 1e-9
    }

    /// Its lattice points, axis 0 outermost.
    pub fn lattice_points<const D: usize>(
        &self,
        spacing: f64,
    ) -> impl Iterator<Item = Vector<D>> + '_ {
        points_in::<D>(&self.min, &self.max, spacing).filter(|x| self.in_shape(x))
    }

    /// Whether the starting speed, and its square, are finite at every corner of its box (so
    /// everywhere in it: the field is linear).
    pub fn starting_speeds_are_finite(&self) -> bool {
        let Some(v) = &self.velocity else {
            return true;
        };
        let d = self.min.len();
        (0..1usize << d).all(|corner| {
            let offset = |k: usize| {
                let x = if corner >> k & 1 == 1 {
                    self.max[k]
                } else {
                    self.min[k]
                };
                x - self.centre(k)
            };
            let square: f64 = (0..d).map(|i| v.component(i, offset).powi(2)).sum();
            square.is_finite()
        })
    }

    /// The velocity a particle of it starts with at `x` \[m/s\].
    pub fn velocity_at<const D: usize>(&self, x: &Vector<D>) -> Vector<D> {
        match &self.velocity {
            None => Vector::<D>::zeros(),
            Some(v) => Vector::<D>::from_fn(|i, _| v.component(i, |j| x[j] - self.centre(j))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle of radius 10 l0 inscribed in its box holds the lattice points within 10 l0 of
    /// its centre but the two its box's rule leaves out; it starts in the strain `u = (−A x, A y)`
    /// about its centre. A sphere does the same in 3D.
    #[test]
    fn an_ellipse_holds_the_lattice_points_inside_it_and_starts_with_its_velocity() {
        let l0 = 0.01;
        let mut circle = FluidBlock::cuboid(vec![-0.1, -0.1], vec![0.1, 0.1]);
        circle.shape = FluidShape::Ellipsoid;
        circle.velocity = Some(LinearVelocity {
            centre: vec![0.0, 0.0],
            gradient: vec![vec![-10.0, 0.0], vec![0.0, 10.0]],
        });
        let points: Vec<Vector<2>> = circle.lattice_points::<2>(l0).collect();
        let inside = (-10i32..=10)
            .flat_map(|i| (-10i32..=10).map(move |j| (i, j)))
            .filter(|&(i, j)| i * i + j * j <= 100)
            .count();
        // (−0.1, 0.1] excludes the row and column at −0.1.
        assert_eq!(points.len(), inside - 2);
        assert_eq!(points.len(), 315);
        assert!(points.iter().all(|x| x.norm() <= 0.1 + 1e-12));
        let u = circle.velocity_at(&Vector::<2>::new(0.05, -0.02));
        assert!(
            (u[0] + 0.5).abs() < 1e-12 && (u[1] + 0.2).abs() < 1e-12,
            "{u:?}"
        );
        // A sphere of 3.5 l0 in 3D holds the lattice points within 3.5 l0 of its centre.
        let mut ball = FluidBlock::cuboid(vec![-0.035; 3], vec![0.035; 3]);
        ball.shape = FluidShape::Ellipsoid;
        let within = (-3i32..=3)
            .flat_map(|i| {
                (-3i32..=3).flat_map(move |j| (-3i32..=3).map(move |k| i * i + j * j + k * k))
            })
            .filter(|&r2| 4 * r2 <= 49)
            .count();
        assert_eq!(ball.lattice_points::<3>(l0).count(), within);
        assert!(within > 150 && within < 7 * 7 * 7);
        // Whether a block holds a point is found without visiting them, for any size.
        assert!(circle.holds_a_lattice_point(l0) && ball.holds_a_lattice_point(l0));
        let mut corners = FluidBlock::cuboid(vec![0.024, 0.024], vec![0.051, 0.051]);
        assert!(corners.holds_a_lattice_point(0.025));
        corners.shape = FluidShape::Ellipsoid;
        assert!(!corners.holds_a_lattice_point(0.025));
        assert_eq!(corners.lattice_points::<2>(0.025).count(), 0);
        let mut huge = FluidBlock::cuboid(vec![-1e6, -1e6, -1e6], vec![1e6, 1e6, 1e6]);
        huge.shape = FluidShape::Ellipsoid;
        assert!(huge.holds_a_lattice_point(l0));
        assert!(!FluidBlock::cuboid(vec![0.001, 0.0], vec![0.009, 1e6]).holds_a_lattice_point(l0));
        // A box at rest fills every point of its rule and starts still.
        let block = FluidBlock::cuboid(vec![0.0, 0.0], vec![0.05, 0.03]);
        assert_eq!(block.lattice_points::<2>(l0).count(), 15);
        assert_eq!(
            block.velocity_at(&Vector::<2>::new(0.01, 0.01)),
            Vector::<2>::zeros()
        );
    }
}
