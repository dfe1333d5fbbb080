//! An implicit bulk viscosity in the quasi-compressible pressure equation: a damping of
//! compression and expansion that acts per unit time, so that the acoustic modes of the pressure
//! equation are damped at a rate that does not fall with the time step (`docs/method.md`).
//!
//! With the number-density source and `α > 0` the pressure equation reads
//! `α p_i − Δt² ⟨∇²p⟩_i/ρ = γ e*_i` with `e_i = (n_i − n⁰)/n⁰`: for the long waves, where the
//! `α` term dominates, the equation of state `p = ρ c² e*` with `c = sqrt(γ/(ρ α))`. A fixed
//! number-density error therefore rings as a sound wave of speed `c`, and what damps the wave is
//! only the implicit step, at a rate that halves when `Δt` is halved. The bulk viscosity adds the
//! pressure `ζ ė_i` of a compressing particle, `ė_i = (Dn_i/Dt)/n⁰` (the rate of the error,
//! `−∇·u` in the continuum), at the end of the step:
//!
//! `α p_i = γ e*_i + (e_i^{n+1} − e*_i) + τ ė_i^{n+1}`,  `τ = ζ α`,
//!
//! where the correction `u += −Δt ∇p/ρ` makes `e^{n+1} − e* = Δt² ⟨∇²p⟩/ρ` (the book's
//! equation) and `ė^{n+1} = ė* + Δt ⟨∇²p⟩/ρ`. So the assembled equation is
//!
//! `(α/Δt²) p_i − (1 + τ/Δt) ⟨∇²p⟩_i/ρ = (γ e*_i + τ ė*_i)/Δt²`,
//!
//! solved divided by `1 + τ/Δt` (the matrix keeps its Laplacian; `α` and the source are scaled),
//! with `ė*` from `Dn/Dt` at the predicted positions and velocities over every active neighbour
//! within the number-density radius ([`crate::operators::number_density_rate`], walls with
//! velocity 0). For the long waves this is `p = ρ c² e + ζ ė`: a wave of wavenumber `k` decays at
//! `ζ k²/(2ρ)` per second whatever `Δt`. For the short ones, where the Laplacian dominates, the
//! `τ` term removes the fraction `τ/(τ + Δt)` of the predicted compression rate, as a projection
//! would, never more than all of it. The time `τ` is given in acoustic crossing times of a particle
//! spacing, `τ = κ l0/c`, so that `ζ = κ ρ c l0/γ`: the same damping ratio at every resolution for
//! waves of the same length in particle spacings. In incompressible flow `ė = 0` and the term
//! does nothing; with `α = 0` (`c` infinite) `τ = 0` and it leaves the equation.
//!
//! # References
//! Stokes' bulk (volume) viscosity in the Navier–Stokes stress `σ = −p I + ζ (∇·u) I + …`; as
//! a numerical damping of compression linear in `∇·u`, Landshoff, R. (1955), *A numerical method
//! for treating fluid flow in the presence of shocks*, Los Alamos report LA-1930. Its implicit
//! form in the MPS pressure equation, through `Dn/Dt` (the higher-order source of Khayyer &
//! Gotoh 2009, [`crate::pressure::SourceTerm::HigherOrder`]), is this code's.

/// A bulk viscosity in the pressure equation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BulkViscosity {
    /// None (the book).
    #[default]
    None,
    /// The implicit bulk viscosity of the module doc.
    Implicit {
        /// `κ`: `τ = κ l0/c` in acoustic crossing times of one spacing.
        crossing_times: f64,
    },
}

impl BulkViscosity {
    /// `τ = ζ α` \[s\] for spacing `l0`, density `ρ`, compressibility `α` and relaxation `γ`
    /// (`c = sqrt(γ/(ρ α))`); 0 without a bulk viscosity, and 0 for `α = 0`, the incompressible
    /// limit (`c` infinite), where the term leaves the equation.
    pub fn time(&self, spacing: f64, density: f64, compressibility: f64, relaxation: f64) -> f64 {
        match *self {
            BulkViscosity::None => 0.0,
            BulkViscosity::Implicit { .. } if compressibility == 0.0 => 0.0,
            BulkViscosity::Implicit { crossing_times } => {
                let sound_speed = (relaxation / (density * compressibility)).sqrt();
                crossing_times * spacing / sound_speed
            }
        }
    }
}

/// Adds the bulk-viscous term of time `tau` to the source `b_i` of every `i` with `target(i)` and
/// divides the equation by `1 + τ/Δt`: `b_i ← (b_i + τ ė*_i/Δt²)/(1 + τ/Δt)` with
/// `ė*_i = rate_i/n⁰` (`rate`: `Dn_i/Dt`). Returns the factor `1/(1 + τ/Δt)` for `α`.
pub fn add_bulk_viscosity(
    tau: f64,
    dt: f64,
    n0: f64,
    rate: &[f64],
    target: impl Fn(usize) -> bool,
    source: &mut [f64],
) -> f64 {
    let scale = 1.0 / (1.0 + tau / dt);
    for (i, (b, r)) in source.iter_mut().zip(rate).enumerate() {
        if target(i) {
            *b = (*b + tau * r / (n0 * dt * dt)) * scale;
        }
    }
    scale
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `τ = κ l0/c` with the default's c = sqrt(0.2/(1000 · 5e-7)) = 20 m/s.
    #[test]
    fn time_is_crossing_times_of_a_spacing_at_the_sound_speed() {
        let b = BulkViscosity::Implicit {
            crossing_times: 1.0,
        };
        let tau = b.time(0.01, 1000.0, 5e-7, 0.2);
        assert!((tau - 5e-4).abs() < 1e-15, "{tau}");
        let half = BulkViscosity::Implicit {
            crossing_times: 0.5,
        };
        assert!((half.time(0.02, 1000.0, 5e-7, 0.2) - 5e-4).abs() < 1e-15);
        assert_eq!(BulkViscosity::None.time(0.01, 1000.0, 5e-7, 0.2), 0.0);
        assert_eq!(b.time(0.01, 1000.0, 0.0, 0.2), 0.0);
    }

    /// The source gains `τ ė/Δt²` and the equation is divided by `1 + τ/Δt`; untargeted entries
    /// keep their value.
    #[test]
    fn source_gains_the_rate_term_and_the_equation_is_scaled() {
        let (tau, dt, n0) = (5e-4, 1e-3, 6.0);
        let rate = [0.3, -1.2, 2.0];
        let mut source = [10.0, 20.0, 30.0];
        let scale = add_bulk_viscosity(tau, dt, n0, &rate, |i| i != 2, &mut source);
        assert!((scale - 1.0 / 1.5).abs() < 1e-15);
        let expect = |b: f64, r: f64| (b + tau * r / (n0 * dt * dt)) / 1.5;
        assert!((source[0] - expect(10.0, 0.3)).abs() < 1e-12);
        assert!((source[1] - expect(20.0, -1.2)).abs() < 1e-12);
        assert_eq!(source[2], 30.0);
    }

    /// The damping rate \[1/s\] of a plane sound wave of length `wavelength` through one step of
    /// the scheme, linearised: the state is the density error `e` and the velocity amplitude `w`
    /// (`∂e/∂t = −k w`); the prediction moves `e* = e − Δt k w`, the pressure solves
    /// `(α + (1 + τ/Δt) Δt² k²/ρ) p = γ e* + τ ė*` with `ė* = −k w`, and the correction gives
    /// `w += Δt k p/ρ`, `e = e* − (Δt² k²/ρ) p`. The rate is `−ln|λ|/Δt` for the larger eigenvalue
    /// `λ` of that step.
    fn damping_rate(wavelength: f64, dt: f64, tau: f64) -> f64 {
        let (density, alpha, gamma) = (1000.0, 5e-7, 0.2);
        let k = 2.0 * std::f64::consts::PI / wavelength;
        let beta = dt * dt * k * k / density;
        let step = |e: f64, w: f64| {
            let predicted = e - dt * k * w;
            let p = (gamma * predicted - tau * k * w) / (alpha + beta * (1.0 + tau / dt));
            (predicted - beta * p, w + dt * k * p / density)
        };
        let ((a, c), (b, d)) = (step(1.0, 0.0), step(0.0, 1.0));
        let (trace, det) = (a + d, a * d - b * c);
        let discriminant = trace * trace - 4.0 * det;
        let largest = if discriminant < 0.0 {
            det.sqrt()
        } else {
            (trace.abs() + discriminant.sqrt()) / 2.0
        };
        -largest.ln() / dt
    }

    /// With the default's constants (c = 20 m/s, l0 = 0.01 m): without the bulk viscosity a tank
    /// wave 0.3–0.6 m long is damped at a rate that falls with `Δt` (by more than half from 1 to
    /// 0.25 ms); with `κ = 1` the rate does not fall.
    #[test]
    fn bulk_viscosity_keeps_the_damping_of_long_waves_as_the_step_is_shortened() {
        let tau = BulkViscosity::Implicit {
            crossing_times: 1.0,
        }
        .time(0.01, 1000.0, 5e-7, 0.2);
        for wavelength in [0.6, 0.3] {
            let rates = |tau: f64| [1e-3, 5e-4, 2.5e-4].map(|dt| damping_rate(wavelength, dt, tau));
            let (without, with) = (rates(0.0), rates(tau));
            eprintln!("λ = {wavelength} m, Δt = 1 / 0.5 / 0.25 ms: without {without:.1?} 1/s, with {with:.1?} 1/s");
            assert!(without[2] < 0.5 * without[0], "without: {without:?}");
            assert!(with[2] > 0.9 * with[0], "with: {with:?}");
        }
    }
}
