//! The computational domain: fluid particles that leave it become ghosts.

use crate::particles::{ParticleKind, Particles, Vector};

/// How far the default domain's top lies above the particles, in multiples of their height.
pub(crate) const HEADROOM: f64 = 10.0;

/// An axis-aligned box; a fluid particle whose centre leaves it becomes a
/// [`ParticleKind::Ghost`] and drops out of every interaction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain<const D: usize> {
    /// Lower corner \[m\].
    pub min: Vector<D>,
    /// Upper corner \[m\].
    pub max: Vector<D>,
}

impl<const D: usize> Domain<D> {
    /// Whether `p` lies inside (boundary included).
    pub fn contains(&self, p: &Vector<D>) -> bool {
        (0..D).all(|d| p[d] >= self.min[d] && p[d] <= self.max[d])
    }

    /// The default domain: the bounding box of `particles` padded by half a spacing, with its top
    /// (axis 1, against gravity) raised by ten times the box's height, so that splashes fall back
    /// in (a drop thrown up at `3·sqrt(2gH)` rises `9H`). Only particles that leave sideways or
    /// below, that is over a wall top and down outside the tank, become ghosts. The neighbour grid
    /// covers only the particles, so a tall domain costs nothing.
    pub fn around(particles: &Particles<D>, spacing: f64) -> Self {
        let mut min = Vector::<D>::repeat(f64::INFINITY);
        let mut max = Vector::<D>::repeat(f64::NEG_INFINITY);
        for p in &particles.position {
            min = min.inf(p);
            max = max.sup(p);
        }
        let height = max[1] - min[1];
        min.add_scalar_mut(-0.5 * spacing);
        max.add_scalar_mut(0.5 * spacing);
        max[1] += HEADROOM * height;
        Domain { min, max }
    }

    /// Turns fluid particles outside the domain into ghosts (velocity and pressure set to zero);
    /// returns how many.
    pub fn remove_escaped(&self, particles: &mut Particles<D>) -> usize {
        let mut count = 0;
        for i in 0..particles.len() {
            if particles.kind[i] == ParticleKind::Fluid && !self.contains(&particles.position[i]) {
                particles.kind[i] = ParticleKind::Ghost;
                particles.velocity[i] = Vector::zeros();
                particles.pressure[i] = 0.0;
                particles.surface[i] = false;
                count += 1;
            }
        }
        count
    }
}
