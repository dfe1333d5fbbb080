//! The particles that carry a pressure binned into cubic cells of a probe's radius, so that a
//! probe at a point looks at the `3^D` cells around it instead of at every particle. The
//! particles it finds are summed in ascending index order, as [`super::probe_pressure`] sums
//! them: the reading is the same to the bit.

use crate::particles::{Particles, Vector};

/// Cells over the bounding box of the fluid and wall particles, each listing its particles in
/// ascending index order.
pub(super) struct PressureCells<const D: usize> {
    lower: [f64; D],
    edge: f64,
    dims: [usize; D],
    /// `members[starts[c]..starts[c + 1]]` are the particles of cell `c`.
    starts: Vec<u32>,
    members: Vec<u32>,
}

impl<const D: usize> PressureCells<D> {
    /// Bins the fluid and wall particles with finite positions into cells of edge `radius`; `None`
    /// when their bounding box would take more than `4 n + 64` cells for `n` of them (a particle
    /// thrown far from the rest), where scanning every particle is the cheaper way.
    pub(super) fn new(particles: &Particles<D>, radius: f64) -> Option<Self> {
        let carrying: Vec<u32> = (0..particles.len())
            .filter(|&i| {
                particles.kind[i].has_pressure()
                    && particles.position[i].iter().all(|x| x.is_finite())
            })
            .map(|i| i as u32)
            .collect();
        let mut lower = [f64::INFINITY; D];
        let mut upper = [f64::NEG_INFINITY; D];
        for &i in &carrying {
            let x = &particles.position[i as usize];
            for d in 0..D {
                lower[d] = lower[d].min(x[d]);
                upper[d] = upper[d].max(x[d]);
            }
        }
        let mut dims = [1usize; D];
        let mut cells = 1.0f64;
        for d in 0..D {
            let span = if carrying.is_empty() {
                0.0
            } else {
                upper[d] - lower[d]
            };
            let n = (span / radius).floor() + 1.0;
            cells *= n;
            if cells > 4.0 * carrying.len() as f64 + 64.0 {
                return None;
            }
            dims[d] = n as usize;
        }
        let mut grid = PressureCells {
            lower,
            edge: radius,
            dims,
            starts: vec![0; cells as usize + 1],
            members: vec![0; carrying.len()],
        };
        let keys: Vec<usize> = carrying
            .iter()
            .map(|&i| grid.key(&particles.position[i as usize]))
            .collect();
        for &k in &keys {
            grid.starts[k + 1] += 1;
        }
        for c in 0..cells as usize {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut next = grid.starts.clone();
        for (&i, &k) in carrying.iter().zip(&keys) {
            grid.members[next[k] as usize] = i;
            next[k] += 1;
        }
        Some(grid)
    }

    fn cell_of(&self, x: f64, d: usize) -> usize {
        (((x - self.lower[d]) / self.edge).floor().max(0.0) as usize).min(self.dims[d] - 1)
    }

    fn key(&self, x: &Vector<D>) -> usize {
        (0..D).fold(0, |key, d| key * self.dims[d] + self.cell_of(x[d], d))
    }

    /// The particles within a cell of `point`'s (any that can be within `radius` of it), in
    /// ascending index order.
    pub(super) fn around(&self, point: &Vector<D>) -> Vec<u32> {
        let mut lo = [0usize; D];
        let mut hi = [0usize; D];
        for d in 0..D {
            let reach = [point[d] - self.edge, point[d] + self.edge];
            let top = self.lower[d] + self.edge * self.dims[d] as f64;
            if !(reach[1] >= self.lower[d] && reach[0] <= top) {
                return Vec::new();
            }
            lo[d] = self.cell_of(reach[0], d);
            hi[d] = self.cell_of(reach[1], d);
        }
        let mut found = Vec::new();
        let mut cell = lo;
        loop {
            let key = (0..D).fold(0, |key, d| key * self.dims[d] + cell[d]);
            let (a, b) = (self.starts[key] as usize, self.starts[key + 1] as usize);
            found.extend_from_slice(&self.members[a..b]);
            // Odometer over the box of cells, the last axis fastest.
            let Some(d) = (0..D).rev().find(|&d| cell[d] < hi[d]) else {
                break;
            };
            cell[d] += 1;
            cell[d + 1..].copy_from_slice(&lo[d + 1..]);
        }
        found.sort_unstable();
        found
    }
}
