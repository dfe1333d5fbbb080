//! Monaghan's (1994) elliptical drop (`cases/elliptical_drop_2d.toml`): a circle of water of radius
//! `R` without gravity or walls, started in the strain `u = −A₀ x, v = A₀ y`, stays an ellipse with
//! semi-axes `a` (along x) and `b = R²/a`, and
//!
//! `dA/dt = A² (a⁴ − R⁴)/(a⁴ + R⁴)`, `da/dt = −a A`,
//!
//! with the pressure `p = p₀ (1 − x²/a² − y²/b²)`, `p₀ = ρ a² (A² − dA/dt)/2` at the centre
//! (J. J. Monaghan (1994), *J. Comput. Phys.* 110, 399–406; the ODE as PySPH's
//! `elliptical_drop.py` integrates it). The exact motion is affine, `x(t) = x(0) a/R`,
//! `y(t) = y(0) b/R`, for every particle, so a run's semi-axes are measured from the fluid's second
//! moments about its centroid, `a = R sqrt(⟨x²⟩(t)/⟨x²⟩(0))` ([`semi_axes`]), whatever the lattice
//! does to the circle's edge.

use crate::particles::{ParticleKind, Particles};

/// The exact drop at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropState {
    /// Semi-axis along x \[m\].
    pub a: f64,
    /// Semi-axis along y \[m\].
    pub b: f64,
    /// The strain rate `A` \[1/s\].
    pub strain_rate: f64,
    /// The centre pressure `p₀` \[Pa\].
    pub centre_pressure: f64,
}

/// RK4 steps per unit of `A₀ t` in [`exact`].
const STEPS_PER_UNIT: f64 = 20_000.0;

/// The exact drop of `radius` \[m\] started at the strain rate `strain_rate` \[1/s\] at time `t`
/// \[s\], for water of `density` \[kg/m³\] (classical RK4).
pub fn exact(radius: f64, strain_rate: f64, density: f64, t: f64) -> DropState {
    let r4 = radius.powi(4);
    let rate = |a: f64, big: f64| big * big * (a.powi(4) - r4) / (a.powi(4) + r4);
    let derivative = |(a, big): (f64, f64)| (-a * big, rate(a, big));
    let steps = (STEPS_PER_UNIT * (strain_rate * t).abs()).ceil().max(1.0);
    let h = t / steps;
    let mut y = (radius, strain_rate);
    for _ in 0..steps as u64 {
        let k1 = derivative(y);
        let k2 = derivative((y.0 + 0.5 * h * k1.0, y.1 + 0.5 * h * k1.1));
        let k3 = derivative((y.0 + 0.5 * h * k2.0, y.1 + 0.5 * h * k2.1));
        let k4 = derivative((y.0 + h * k3.0, y.1 + h * k3.1));
        y.0 += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        y.1 += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    let (a, big) = y;
    DropState {
        a,
        b: radius * radius / a,
        strain_rate: big,
        centre_pressure: 0.5 * density * a * a * (big * big - rate(a, big)),
    }
}

/// `(⟨x²⟩, ⟨y²⟩)` of the fluid particles about their centroid \[m²\].
pub fn second_moments<const D: usize>(particles: &Particles<D>) -> (f64, f64) {
    let fluid: Vec<usize> = (0..particles.len())
        .filter(|&i| particles.kind[i] == ParticleKind::Fluid)
        .collect();
    let n = fluid.len() as f64;
    let mean = |d: usize| fluid.iter().map(|&i| particles.position[i][d]).sum::<f64>() / n;
    let (cx, cy) = (mean(0), mean(1));
    let moment = |d: usize, c: f64| {
        fluid
            .iter()
            .map(|&i| (particles.position[i][d] - c).powi(2))
            .sum::<f64>()
            / n
    };
    (moment(0, cx), moment(1, cy))
}

/// The semi-axes `(a, b)` \[m\] of a drop of `radius` whose second moments were `initial` at the
/// start and are `now` ([`second_moments`]).
pub fn semi_axes(radius: f64, initial: (f64, f64), now: (f64, f64)) -> (f64, f64) {
    (
        radius * (now.0 / initial.0).sqrt(),
        radius * (now.1 / initial.1).sqrt(),
    )
}

/// The radius \[m\] of the circle of the area `l0²` per fluid particle of `particles` holds (the
/// radius the drop's lattice points stand for).
pub fn equivalent_radius<const D: usize>(particles: &Particles<D>, spacing: f64) -> f64 {
    let n = particles.count(ParticleKind::Fluid) as f64;
    spacing * (n / std::f64::consts::PI).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The integration agrees with the independent RK4 table of a unit drop at A₀ = 100 1/s
    /// (`tests/data/elliptical_drop_monaghan1994_exact.csv`, ρ = 1); at t = 0 the centre carries
    /// `ρ R² A₀²/2`.
    #[test]
    fn the_exact_drop_follows_the_tabulated_integration() {
        let text = include_str!("../../../tests/data/elliptical_drop_monaghan1994_exact.csv");
        let rows: Vec<Vec<f64>> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
            .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
            .collect();
        assert!(rows.len() > 40);
        for row in rows {
            let s = exact(1.0, 100.0, 1.0, row[0]);
            for (got, want) in [s.a, s.b, s.strain_rate, s.centre_pressure]
                .iter()
                .zip(&row[1..])
            {
                // The table has six significant digits.
                assert!(
                    (got - want).abs() <= 1e-5 * want.abs(),
                    "t = {}: {got} against {want}",
                    row[0]
                );
            }
        }
        let start = exact(0.1, 10.0, 1000.0, 0.0);
        assert!(start.a == 0.1 && (start.b - 0.1).abs() < 1e-15);
        assert!((start.centre_pressure - 500.0).abs() < 1e-9);
    }
}
