//! The validation matrix of the scheme option sets (`SchemeOptions::option_sets`): Lobovsky et al.
//! (2014) wall pressure at H/l0 = 30 (and 60 with `--fine`) and with Δt halved and quartered,
//! still water, Martin & Moyce (1952) front and column height, SPHERIC Test 2 (Kleefsman et al.
//! 2005: gauges H2 and H4, sensor P1) and the thesis case (robustness, energy, pressure noise along
//! the floor, cost).
//! Writes `docs/validation-matrix.md` (or the path after `--out`).
//!
//! `cargo run --release --example validation_matrix -- [--fine] [--out FILE] [--only NAME,...]`
//!
//! With `--cost-only` it runs only the cost per step of the sets ([`cost::table`]) and writes
//! `docs/validation-matrix-cost.md` (or `--out FILE`); with `--thesis-only` only their thesis case
//! ([`thesis::only_table`]), into `docs/validation-matrix-thesis.md`, and with `--lobovsky-only`
//! only their Lobovsky runs ([`lobovsky::only_table`]), into `docs/validation-matrix-lobovsky.md`
//! (or `--out FILE`).

use mps_core::case::{Case, SchemeOptions};
use mps_core::martin_moyce::{self, WIDTH as MM_A};
use mps_core::probes::{gauge_readings, probe_pressure};
use mps_core::signal::impact_time;
use mps_core::spheric::{self, END};
use mps_core::still_water::{StillWater, StillWaterFigures};
use mps_core::{Simulation, Vector};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

mod cost;
mod lobovsky;
mod targets;
mod thesis;

/// SPHERIC Test 2's spacing for every set, and the finer one for [`FINE_SPHERIC`] only [m].
const SPHERIC_L0: (f64, f64) = (0.04, 0.03);
/// The sets SPHERIC Test 2 also runs at the finer spacing.
const FINE_SPHERIC: [&str; 2] = ["default", "legacy"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A shipped case with `scheme` and each dotted key set to its value.
fn case(name: &str, scheme: SchemeOptions, overrides: &[(&str, toml::Value)]) -> Case {
    Case::from_path_with(&root().join("cases").join(name), overrides)
        .and_then(|case| case.with_scheme(&scheme))
        .expect("shipped case")
}

fn data(name: &str) -> Vec<Vec<f64>> {
    std::fs::read_to_string(root().join("tests/data").join(name))
        .expect("test data")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect()
}

/// Steps `sim` to its end, calling `each` after every step; the guard's message if it trips.
fn run<const D: usize>(
    sim: &mut Simulation<D>,
    mut each: impl FnMut(&Simulation<D>),
) -> Option<String> {
    while !sim.finished() {
        if let Err(e) = sim.step().and_then(|_| sim.check_guard()) {
            return Some(e.to_string());
        }
        each(sim);
    }
    None
}

/// Still water (`cases/hydrostatic_2d.toml` with the scheme), `end` seconds, measured from 1 s on
/// ([`StillWater`]).
fn still(scheme: SchemeOptions, end: f64) -> Result<StillWaterFigures, String> {
    let c = case("hydrostatic_2d.toml", scheme, &[("time.end", end.into())]);
    let mut sim = Simulation::<2>::from_case(&c);
    let mut still = StillWater::of(&sim, 1.0).map_err(|e| e.to_string())?;
    if let Some(trip) = run(&mut sim, |s| still.record(s.time(), s.particles().into())) {
        return Err(trip);
    }
    still
        .figures()
        .ok_or_else(|| "no sample from 1 s on".to_owned())
}

/// Martin & Moyce at `a/l0`: front error raw and shifted (+0.175) over T ∈ [0.4, 3], height error
/// over τ ∈ [0.4, 2.6] (%).
fn martin_moyce(scheme: SchemeOptions, ratio: f64) -> Result<[f64; 3], String> {
    let end = martin_moyce::end_time(9.8);
    let c = case(
        "martin_moyce_2d.toml",
        scheme,
        &[("spacing", (MM_A / ratio).into()), ("time.end", end.into())],
    );
    let mut curves = martin_moyce::Curves::new(&c);
    let mut sim = Simulation::<2>::from_case(&c);
    if let Some(trip) = run(&mut sim, |s| curves.record(s.time(), s.particles())) {
        return Err(trip);
    }
    let pairs = |rows: Vec<Vec<f64>>| rows.iter().map(|r| (r[0], r[1])).collect::<Vec<_>>();
    let fronts = pairs(data("martin_moyce_1952_n2_front.csv"));
    let heights = pairs(data("martin_moyce_1952_n2_height.csv"));
    let e = curves.errors(&fronts, &heights);
    Ok([e.raw, e.shifted, e.height])
}

/// SPHERIC Test 2 (`cases/spheric_test2_3d.toml` at `spacing`) to 1.5 s: the mean of
/// `|h − h_exp|` over t ∈ [0, 1.5] s divided by the experiment's maximum, for gauges H2 and H4
/// (a dry gauge counts as 0, as the experiment reads), P1's impact time (first p > 1 kPa, s) and
/// peak (kPa), and the run's wall time (s).
fn spheric(scheme: SchemeOptions, spacing: f64) -> Result<[f64; 5], String> {
    let c = case(
        "spheric_test2_3d.toml",
        scheme,
        &[("time.end", END.into()), ("spacing", spacing.into())],
    );
    let clock = Instant::now();
    let l0 = c.spacing();
    // P1 on the box's reservoir face, 0.021 m above the floor face, across = 0.471 m: the case
    // places it for l0 = 0.04 m; the face is the box's last lattice row (k·l0 ≤ 0.8245 m) plus
    // half a spacing, the floor face half a spacing above the floor's inner row at 0.
    let face = (0.8245 / l0).floor() * l0 + 0.5 * l0;
    let p1 = Vector::<3>::new(face, 0.5 * l0 + 0.021, 0.471);
    let gauges: Vec<_> = ["H2", "H4"]
        .iter()
        .map(|n| {
            c.gauges()
                .iter()
                .find(|g| g.name == *n)
                .expect("gauge")
                .clone()
        })
        .collect();
    let mut sim = Simulation::<3>::from_case(&c);
    let (mut times, mut pressure, mut heights) = (Vec::new(), Vec::new(), [Vec::new(), Vec::new()]);
    if let Some(trip) = run(&mut sim, |s| {
        times.push(s.time());
        pressure.push(probe_pressure(s.particles(), &p1, l0));
        for (k, h) in gauge_readings(s.particles(), &gauges, l0)
            .into_iter()
            .enumerate()
        {
            heights[k].push(h);
        }
    }) {
        return Err(trip);
    }
    let experiment = data("spheric_test2_kleefsman2005.csv");
    // Columns: time, P1…P8, H1…H4.
    let error = |k: usize, column: usize| {
        let reference: Vec<(f64, f64)> = experiment.iter().map(|r| (r[0], r[column])).collect();
        spheric::gauge_error(&times, &heights[k], &reference, END)
    };
    let impact = impact_time(&times, &pressure, spheric::IMPACT_PRESSURE).unwrap_or(f64::NAN);
    let peak = pressure.iter().copied().fold(f64::NAN, f64::max) / 1e3;
    let seconds = clock.elapsed().as_secs_f64();
    Ok([error(0, 10), error(1, 12), impact, peak, seconds])
}

struct Row {
    name: &'static str,
    lobovsky: lobovsky::Runs,
    still: Result<StillWaterFigures, String>,
    mm: Vec<(f64, Result<[f64; 3], String>)>,
    spheric: Vec<(f64, Result<[f64; 5], String>)>,
    thesis: Result<thesis::Thesis, String>,
    /// Median wall time per step on the thesis case [ms] ([`cost`]); `None` if it tripped.
    cost: Option<f64>,
}

/// The parts the matrix can write alone: each one's flag, and its name in its default file,
/// `docs/validation-matrix-<name>.md`.
const PARTS: [(&str, &str); 3] = [
    ("--cost-only", "cost"),
    ("--thesis-only", "thesis"),
    ("--lobovsky-only", "lobovsky"),
];

fn trip(e: &str) -> String {
    let e = e.split(" (set `[guard]`").next().unwrap_or(e);
    format!("stopped: {}", e.replace("the run has blown up: ", ""))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let fine = args.iter().any(|a| a == "--fine");
    let part = PARTS
        .iter()
        .find(|(flag, _)| args.iter().any(|a| a == flag))
        .map(|&(_, part)| part);
    let out = args
        .iter()
        .position(|a| a == "--out")
        .map(|k| PathBuf::from(&args[k + 1]))
        .unwrap_or_else(|| {
            root().join(part.map_or("docs/validation-matrix.md".into(), |p| {
                format!("docs/validation-matrix-{p}.md")
            }))
        });
    let only: Option<Vec<String>> = args
        .iter()
        .position(|a| a == "--only")
        .map(|k| args[k + 1].split(',').map(str::to_owned).collect());
    let sets: Vec<_> = SchemeOptions::option_sets()
        .into_iter()
        .filter(|(n, _)| only.as_ref().is_none_or(|o| o.iter().any(|x| x == n)))
        .collect();
    let command = match args.get(1..).filter(|a| !a.is_empty()) {
        Some(a) => format!(" -- {}", a.join(" ")),
        None => String::new(),
    };
    let picked = only.is_some();
    match part {
        Some("cost") => return write(&out, &cost::table(&sets, &command, picked)),
        Some("thesis") => return write(&out, &thesis::only_table(&sets, &command, picked)),
        Some("lobovsky") => {
            return write(&out, &lobovsky::only_table(&sets, fine, &command, picked));
        }
        _ => {}
    }
    let started = Instant::now();
    let rows: Vec<Row> = sets
        .par_iter()
        .map(|&(name, scheme)| {
            eprintln!("{name} …");
            let ratios: &[f64] = if fine {
                &[10.0, 20.0, 40.0]
            } else {
                &[10.0, 20.0]
            };
            Row {
                name,
                lobovsky: lobovsky::runs(scheme, fine),
                still: still(scheme, 10.0),
                mm: ratios
                    .iter()
                    .map(|&r| (r, martin_moyce(scheme, r)))
                    .collect(),
                spheric: std::iter::once(SPHERIC_L0.0)
                    .chain(FINE_SPHERIC.contains(&name).then_some(SPHERIC_L0.1))
                    .map(|l0| (l0, spheric(scheme, l0)))
                    .collect(),
                thesis: thesis::thesis(scheme),
                cost: None,
            }
        })
        .collect();
    let (costs, legacy_cost) = cost::per_step_medians(&sets);
    let rows: Vec<Row> = (rows.into_iter().zip(costs))
        .map(|(r, cost)| Row { cost, ..r })
        .collect();
    let experiment = data("spheric_test2_kleefsman2005.csv");
    let (t_exp, p1_exp): (Vec<f64>, Vec<f64>) = experiment.iter().map(|r| (r[0], r[1])).unzip();
    let p1_impact = impact_time(&t_exp, &p1_exp, spheric::IMPACT_PRESSURE).unwrap_or(f64::NAN);
    let p1_peak = (experiment.iter())
        .filter(|r| r[0] <= END)
        .map(|r| r[1])
        .fold(f64::NEG_INFINITY, f64::max);
    let lobovsky_experiment = lobovsky::experiment();
    let mut t = String::new();
    let _ = writeln!(t, "# Validation matrix of the scheme option sets\n");
    let _ = writeln!(t, "Generated by `cargo run --release --example validation_matrix{}` ({:.0} s on this machine's 2 cores); do not edit by hand. The option sets are {} (`docs/method.md`); every run uses the runaway guard, and a trip is recorded instead of figures. Measures: `mps_core::signal` and `docs/validation.md`.\n", command, started.elapsed().as_secs_f64(), if only.is_some() { "those of `SchemeOptions::option_sets()` named after `--only`" } else { "`SchemeOptions::option_sets()`" });
    let _ = writeln!(t, "## Targets met\n\nEach set against the targets of the new default (`docs/validation.md` §7): still water (max speed, bottom-row mean, noise, drift), Lobovsky at each Δt (fluctuation, plateau and impact, every sensor), Δt halved (every sensor's fluctuation and plateau change), Martin & Moyce (shifted and raw front error at the finest a/l0 run, the shifted error not larger there than at the coarsest, height at every a/l0), SPHERIC Test 2 at 0.04 m (H2, H4, P1 impact) and the thesis case (robust to 2 s, cost per step). A tripped run fails its targets.\n");
    t.push_str(&targets::scorecard(
        &rows,
        &lobovsky_experiment,
        p1_impact,
        legacy_cost,
    ));
    let lobovsky_rows: Vec<_> = (rows.iter()).map(|r| (r.name, &r.lobovsky)).collect();
    t.push_str(&lobovsky::section(&lobovsky_rows, &lobovsky_experiment));
    let _ = writeln!(t, "\n## Still water (`cases/hydrostatic_2d.toml`, 10 s, 20 × 20 particles)\n\nTargets: max speed after 1 s < 0.05·sqrt(gH), bottom-row time-mean within 1 % of ρgh, noise (std over time of the bottom-row mean) ≤ 2 % (of ρgh, h the head over the bottom row's centres), surface drift (the mean of the columns' highest fluid centres) < 0.2 l0. Spatial noise: the std over inner fluid particles of p − ρg(H − y), averaged over t ≥ 1 s, % of ρgh (`mps_core::still_water`).\n\n| set | max speed after 1 s (limit) | bottom-row mean | noise | spatial noise | surface drift | mean n*/n⁰ − 1 (inner) |\n|---|---|---|---|---|---|---|");
    for r in &rows {
        match &r.still {
            Ok(s) => {
                let _ = writeln!(
                    t,
                    "| {} | {:.4} ({:.4}) m/s | {:+.2} % | {:.2} % | {:.2} % | {:+.2} l0 | {:+.2} % |",
                    r.name, s.speed, s.speed_limit, s.bottom_error, s.bottom_noise, s.spatial_noise, s.drift, s.density_error
                );
            }
            Err(e) => {
                let _ = writeln!(t, "| {} | {} | | | | | |", r.name, trip(e));
            }
        }
    }
    let _ = writeln!(t, "\n## Martin & Moyce (1952), n² = 2\n\nMean relative error of the front Z(T) over T ∈ [0.4, 3.0], raw and with the simulated time shifted by +0.175 (the experiment's release delay), and of the column height H(τ) over τ ∈ [0.4, 2.6]. Targets: shifted ≤ 3 % and raw ≤ 10 % at a/l0 = 40, not growing from 10 to 40; height ≤ 5 %.\n\n| set | a/l0 | front raw | front shifted | height |\n|---|---|---|---|---|");
    for r in &rows {
        for (ratio, m) in &r.mm {
            match m {
                Ok([raw, shifted, height]) => {
                    let _ = writeln!(
                        t,
                        "| {} | {ratio:.0} | {raw:.2} % | {shifted:.2} % | {height:.2} % |",
                        r.name
                    );
                }
                Err(e) => {
                    let _ = writeln!(t, "| {} | {ratio:.0} | {} | | |", r.name, trip(e));
                }
            }
        }
    }
    let _ = writeln!(t, "\n## SPHERIC Test 2 (`cases/spheric_test2_3d.toml`, 1.5 s)\n\nKleefsman et al. (2005), every set at l0 = 0.04 m (44 451 particles), `default` and `legacy` also at 0.03 m: gauge error = mean \\|h − h_exp\\| over t ∈ [0, 1.5] s / the experiment's largest h there (a dry gauge counts as 0); P1 impact = first p > 1 kPa. Experiment: P1 impact {p1_impact:.3} s, peak {:.2} kPa. Targets: H2 and H4 within 10 %, P1 impact within 0.05 s. Wall time: the run's, on a pool it shares with the other sets' runs.\n\n| set | l0 | H2 | H4 | P1 impact [s] | P1 peak [kPa] | wall time |\n|---|---|---|---|---|---|---|", p1_peak / 1e3);
    for r in &rows {
        for (l0, m) in &r.spheric {
            match m {
                Ok([h2, h4, impact, peak, seconds]) => {
                    let _ = writeln!(
                        t,
                        "| {} | {l0} m | {h2:.1} % | {h4:.1} % | {impact:.3} | {peak:.2} | {seconds:.0} s |",
                        r.name
                    );
                }
                Err(e) => {
                    let _ = writeln!(t, "| {} | {l0} m | {} | | | | |", r.name, trip(e));
                }
            }
        }
    }
    let thesis_rows: Vec<_> = (rows.iter()).map(|r| (r.name, &r.thesis, r.cost)).collect();
    t.push_str(&thesis::section(&thesis_rows, legacy_cost));
    write(&out, &t);
}

/// Writes the generated file `t` to `out` and echoes it.
fn write(out: &Path, t: &str) {
    std::fs::write(out, t).unwrap_or_else(|e| panic!("cannot write {}: {e}", out.display()));
    print!("{t}");
    eprintln!("written {}", out.display());
}
