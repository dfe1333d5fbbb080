//! Lobovsky et al. (2014), H = 0.3 m, of each option set: the four wall sensors at H/l0 = 30 with
//! Δt = 1, 0.5 and 0.25 ms (and H/l0 = 60 at 0.5 ms with `--fine`), against the experiment's
//! event 5 measured by the same code. With `--lobovsky-only` the matrix writes these alone, for
//! every set in one run ([`only_table`]).

use super::{case, data, run, trip};
use mps_core::case::SchemeOptions;
use mps_core::probes::probe_pressure;
use mps_core::signal::SensorMeasures;
use mps_core::{Simulation, Vector};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::time::Instant;

const HEIGHT: f64 = 0.3;

/// One run's measures of sensors 1–4, or the guard's trip.
pub type Measures = Result<Vec<SensorMeasures>, String>;

/// The Lobovsky runs of one set.
pub struct Runs {
    /// H/l0 = 30 at the case's Δt, 1 ms.
    pub coarse: Measures,
    /// H/l0 = 30, Δt halved.
    pub half: Measures,
    quarter: Measures,
    fine: Option<Measures>,
}

/// Runs every Lobovsky case of `scheme`; `fine`: H/l0 = 60 too.
pub fn runs(scheme: SchemeOptions, fine: bool) -> Runs {
    Runs {
        coarse: measures("lobovsky_2d.toml", scheme, 1.0),
        half: measures("lobovsky_2d.toml", scheme, 2.0),
        quarter: measures("lobovsky_2d.toml", scheme, 4.0),
        fine: fine.then(|| measures("lobovsky_2d_fine.toml", scheme, 1.0)),
    }
}

/// Measures of the four sensors with the case's Δt divided by `divisor`, or the guard's trip.
fn measures(file: &str, scheme: SchemeOptions, divisor: f64) -> Measures {
    let end = ("time.end", (5.6 / (9.81 / HEIGHT).sqrt()).into());
    let mut c = case(file, scheme, std::slice::from_ref(&end));
    if divisor != 1.0 {
        if let mps_core::time::TimeStepping::Fixed { dt } = c.time_step() {
            let mut step = toml::Table::new();
            step.insert("kind".into(), "fixed".into());
            step.insert("dt".into(), (dt / divisor).into());
            c = case(file, scheme, &[end, ("time.step", step.into())]);
        }
    }
    let points: Vec<Vector<2>> = c
        .probes()
        .iter()
        .map(|p| Vector::<2>::new(p.point[0], p.point[1]))
        .collect();
    let mut sim = Simulation::<2>::from_case(&c);
    let mut times = vec![0.0];
    let mut series = vec![vec![0.0]; points.len()];
    let l0 = c.spacing();
    if let Some(trip) = run(&mut sim, |s| {
        times.push(s.time());
        for (k, p) in points.iter().enumerate() {
            series[k].push(probe_pressure(s.particles(), p, l0));
        }
    }) {
        return Err(trip);
    }
    Ok(series
        .iter()
        .map(|p| SensorMeasures::of(&times, p, c.density(), 9.81, HEIGHT))
        .collect())
}

/// The measures of the experiment's sensors 1–4 (event 5, nondimensional in the file:
/// `T = t·sqrt(g/H)`, `p/(ρgH)`), by the code that measures the runs.
pub fn experiment() -> Vec<SensorMeasures> {
    let rows = data("lobovsky_2014_H300_pressure_event5.csv");
    let (g, rho) = (9.81, 1000.0);
    let times: Vec<f64> = rows.iter().map(|r| r[0] / (g / HEIGHT).sqrt()).collect();
    // Columns: T, sensor 1, 2, 2L, 3, 4.
    [1, 2, 4, 5]
        .iter()
        .map(|&c| {
            let p: Vec<f64> = rows.iter().map(|r| r[c] * rho * g * HEIGHT).collect();
            SensorMeasures::of(&times, &p, rho, g, HEIGHT)
        })
        .collect()
}

/// The sensors' `f` joined by " / ".
fn joined(m: &[SensorMeasures], f: &dyn Fn(&SensorMeasures) -> String) -> String {
    m.iter().map(f).collect::<Vec<_>>().join(" / ")
}

fn impact(m: &SensorMeasures) -> String {
    m.impact.map_or("–".into(), |t| format!("{t:.3}"))
}

fn peak(m: &SensorMeasures) -> String {
    m.peak.map_or("–".into(), |(_, p)| format!("{p:.2}"))
}

/// The Lobovsky section: every run's measures, then the change of sensor 1's over the halvings
/// of Δt.
pub fn section(rows: &[(&str, &Runs)], experiment: &[SensorMeasures]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "\n## Lobovsky et al. (2014), H = 0.3 m: wall sensors 1–4\n"
    );
    let _ = writeln!(t, "Fluctuation (1 ms bins minus their 11-bin centred mean, std over T ∈ [3.5, 5.5], / ρgH), plateau (mean over T ∈ [3.5, 5.5], / ρgH), impact T (first p > 0.2 ρgH), first peak (the largest p/ρgH within 0.2 in T after the impact; reported, not a target: one event's peak scatters widely between repetitions). Experiment (event 5, the same code on its CSV): fluctuation {}, plateau {}, impact {}, first peak {}. Targets: fluctuation ≤ 0.1, plateau within 15 %, impact within 0.1; with Δt halved the fluctuation changes by < 20 % and the plateau by < 5 %.\n", joined(experiment, &|m| format!("{:.4}", m.fluctuation)), joined(experiment, &|m| format!("{:.3}", m.plateau)), joined(experiment, &impact), joined(experiment, &peak));
    let _ = writeln!(
        t,
        "| set | H/l0 | Δt | fluctuation | plateau | impact T | first peak |\n|---|---|---|---|---|---|---|"
    );
    for (name, r) in rows {
        let mut runs = vec![
            ("30", "1 ms", &r.coarse),
            ("30", "0.5 ms", &r.half),
            ("30", "0.25 ms", &r.quarter),
        ];
        if let Some(f) = &r.fine {
            runs.push(("60", "0.5 ms", f));
        }
        for (res, dt, m) in runs {
            let cells = match m {
                Ok(m) => format!(
                    "{} | {} | {} | {}",
                    joined(m, &|s| format!("{:.3}", s.fluctuation)),
                    joined(m, &|s| format!("{:.3}", s.plateau)),
                    joined(m, &impact),
                    joined(m, &peak)
                ),
                Err(e) => format!("{} | | |", trip(e)),
            };
            let _ = writeln!(t, "| {name} | {res} | {dt} | {cells} |");
        }
    }
    let _ = writeln!(t, "\nΔt halved, change of sensor 1's fluctuation and plateau from 1 to 0.5 ms (the target), and from 0.5 to 0.25 ms (whether the figures converge in Δt):\n\n| set | fluctuation, 1 → 0.5 ms | plateau, 1 → 0.5 ms | fluctuation, 0.5 → 0.25 ms | plateau, 0.5 → 0.25 ms |\n|---|---|---|---|---|");
    let change = |a: &Measures, b: &Measures, f: fn(&SensorMeasures) -> f64| match (a, b) {
        (Ok(a), Ok(b)) => format!("{:+.1} %", 100.0 * (f(&b[0]) - f(&a[0])) / f(&a[0])),
        _ => "–".into(),
    };
    for (name, r) in rows {
        let _ = writeln!(
            t,
            "| {name} | {} | {} | {} | {} |",
            change(&r.coarse, &r.half, |m| m.fluctuation),
            change(&r.coarse, &r.half, |m| m.plateau),
            change(&r.half, &r.quarter, |m| m.fluctuation),
            change(&r.half, &r.quarter, |m| m.plateau)
        );
    }
    t
}

/// The Lobovsky runs of `sets` alone (`--lobovsky-only`), run in parallel; `fine`: H/l0 = 60 too;
/// `only`: the sets were picked by `--only`.
pub fn only_table(sets: &[(&str, SchemeOptions)], fine: bool, command: &str, only: bool) -> String {
    let started = Instant::now();
    let runs: Vec<Runs> = sets.par_iter().map(|&(_, s)| runs(s, fine)).collect();
    let seconds = started.elapsed().as_secs_f64();
    let mut t = String::new();
    let _ = writeln!(t, "# Lobovsky et al. (2014) of the scheme option sets\n");
    let _ = writeln!(t, "Generated by `cargo run --release --example validation_matrix{command}` ({seconds:.0} s on this machine's 2 cores); do not edit by hand. `cases/lobovsky_2d.toml` run to T = 5.6 with each set of `SchemeOptions::option_sets()`{}, with the runaway guard on; a trip is recorded instead of figures. The targets are scored in the other matrix files (`docs/validation.md` §7).", if only { " named after `--only`" } else { "" });
    let rows: Vec<_> = sets.iter().map(|(n, _)| *n).zip(&runs).collect();
    t.push_str(&section(&rows, &experiment()));
    t
}
