//! The thesis case (`cases/dam_break_2d.toml`, 2 s) of each option set: robustness (max speed,
//! ghosts), the mechanical energy, and the particle-to-particle pressure noise along the floor.
//! With `--thesis-only` the matrix writes these alone, for every set in one run ([`only_table`]).

use super::{case, cost, run, trip};
use mps_core::case::SchemeOptions;
use mps_core::measures::{
    floor_pressure_noise, max_fluid_speed, mechanical_energy, FLOOR_FIT_RADIUS, FLOOR_ROWS,
};
use mps_core::{ParticleKind, Simulation};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::time::Instant;

/// Steps between two samples of the pressure noise.
const SAMPLE_STEPS: u64 = 10;

/// What the thesis case measured.
pub struct Thesis {
    /// Largest fluid speed [m/s].
    pub speed: f64,
    /// Largest rise of the mechanical energy over 0.05 s [%].
    rise: f64,
    ghosts: usize,
    /// Time mean of the bottom rows' pressure noise [% of ρgH₀].
    noise: f64,
}

/// Runs the thesis case with `scheme` to its end, or the guard's trip.
pub fn thesis(scheme: SchemeOptions) -> Result<Thesis, String> {
    let c = case("dam_break_2d.toml", scheme, &[]);
    let l0 = c.spacing();
    let tank = &c.tanks()[0];
    let mut sim = Simulation::<2>::from_case(&c);
    let p = sim.particles();
    let fluid_y = (0..p.len())
        .filter(|&i| p.kind[i] == ParticleKind::Fluid)
        .map(|i| p.position[i][1]);
    let (bottom, top) = fluid_y.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    let rho_g_h = c.density() * sim.parameters().gravity.norm() * (top - bottom + l0);
    let energy = |s: &Simulation<2>| {
        mechanical_energy(s.particles(), c.density(), l0, &s.parameters().gravity)
    };
    let (mut speed, mut rise, mut last) = (0.0f64, f64::NEG_INFINITY, energy(&sim));
    let mut noise = Vec::new();
    if let Some(trip) = run(&mut sim, |s| {
        speed = speed.max(max_fluid_speed(s.particles()));
        if s.step_count() % 50 == 0 {
            let e = energy(s);
            rise = rise.max(100.0 * (e - last) / last.abs());
            last = e;
        }
        if s.step_count() % SAMPLE_STEPS == 0 {
            let sample = floor_pressure_noise(s.particles(), tank, l0);
            noise.extend(Some(sample).filter(|n| n.is_finite()));
        }
    }) {
        return Err(trip);
    }
    Ok(Thesis {
        speed,
        rise,
        ghosts: sim.statistics().ghosts,
        noise: 100.0 * noise.iter().sum::<f64>() / noise.len() as f64 / rho_g_h,
    })
}

/// What the table says of the measures.
fn preamble() -> String {
    format!("Targets: finite, max speed ≤ 9.39 m/s, mechanical energy not rising. Pressure noise along the floor: the particle-to-particle noise of the fluid's bottom {FLOOR_ROWS} rows, the root mean square over their particles of `p_i` less the least-squares linear fit of the pressures of the bottom-row particles within {FLOOR_FIT_RADIUS} l0 around it, evaluated at its centre (`mps_core::measures::floor_pressure_noise`, a column of the diagnostics CSV: a linear field, the hydrostatic gradient across the rows included, reads 0), sampled every {SAMPLE_STEPS} steps over the run, its time mean in % of ρgH₀ (H₀ = 0.5 m, the column's height); no target.")
}

/// One table row: the thesis measures of set `name`, then `extra` cells.
fn row(name: &str, thesis: &Result<Thesis, String>, extra: &[String]) -> String {
    let cells = match thesis {
        Ok(t) => format!(
            "{:.2} m/s | {:+.3} % | {} | {:.2} %",
            t.speed, t.rise, t.ghosts, t.noise
        ),
        Err(e) => format!("{} | | |", trip(e)),
    };
    let extra: String = extra.iter().map(|c| format!(" {c} |")).collect();
    format!("| {name} | {cells} |{extra}")
}

/// The thesis section of the full matrix: each row's measures with its cost per step.
pub fn section(
    rows: &[(&str, &Result<Thesis, String>, Option<f64>)],
    legacy: Option<f64>,
) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "\n## Thesis case (`cases/dam_break_2d.toml`, 2 s)\n\n{} Cost per step: at most 1.5× `legacy`, measured after the other runs, on one thread, in {} interleaved rounds of every set and `legacy` (median; `legacy` {}).\n\n| set | max speed | largest energy rise over 0.05 s | ghosts | pressure noise along the floor | ms per step | × legacy |\n|---|---|---|---|---|---|---|", preamble(), cost::ROUNDS, legacy.map_or("tripped".into(), |c| format!("{c:.2} ms")));
    for (name, thesis, cost) in rows {
        let (ms, ratio) = cost::cells(*cost, legacy);
        let _ = writeln!(t, "{}", row(name, thesis, &[ms, ratio]));
    }
    t
}

/// The thesis case of `sets` alone (`--thesis-only`), run in parallel; `only`: the sets were picked
/// by `--only`.
pub fn only_table(sets: &[(&str, SchemeOptions)], command: &str, only: bool) -> String {
    let started = Instant::now();
    let runs: Vec<_> = sets.par_iter().map(|&(_, s)| thesis(s)).collect();
    let seconds = started.elapsed().as_secs_f64();
    let mut t = String::new();
    let _ = writeln!(t, "# The thesis case of the scheme option sets\n");
    let _ = writeln!(t, "Generated by `cargo run --release --example validation_matrix{command}` ({seconds:.0} s on this machine's 2 cores); do not edit by hand. The thesis case (`cases/dam_break_2d.toml`, 2 s, 2000 steps) run to its end with each set of `SchemeOptions::option_sets()`{}, with the runaway guard on; a trip is recorded instead of figures. {}\n", if only { " named after `--only`" } else { "" }, preamble());
    let _ = writeln!(t, "| set | max speed | largest energy rise over 0.05 s | ghosts | pressure noise along the floor |\n|---|---|---|---|---|");
    for ((name, _), thesis) in sets.iter().zip(&runs) {
        let _ = writeln!(t, "{}", row(name, thesis, &[]));
    }
    t
}
