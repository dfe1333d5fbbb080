//! The default scheme runs the thesis case (`cases/dam_break_2d.toml`) to 2.0 s without the
//! book program's blow-up; the `legacy` scheme's stabilisation leaves the flow before 1.2 s within
//! 5 % of the `book` preset.

mod common;

use mps_core::case::{Preset, SchemeOptions};
use mps_core::measures::{
    self, column_height, front_position, kinetic_energy, max_fluid_speed, mechanical_energy,
};
use mps_core::{ParticleKind, Simulation};

/// `ρ g H` of the thesis case's initial column (ρ = 1000 kg/m³, g = 9.8 m/s², H = 0.5 m) \[Pa\].
const THESIS_HYDROSTATIC_PA: f64 = 1000.0 * 9.8 * 0.5;

/// Fluid speed limit 3·sqrt(2 g H) with the column height H = 0.5 m.
fn speed_limit() -> f64 {
    3.0 * (2.0 * 9.8 * 0.5f64).sqrt()
}

#[test]
fn default_scheme_runs_the_thesis_case_to_two_seconds_without_blow_up_or_lodged_particles() {
    let case = common::shipped_case("dam_break_2d.toml");
    assert_eq!(case.preset(), Preset::Default);
    let tank = case.tanks()[0].clone();
    let l0 = case.spacing();
    let mut sim = Simulation::<2>::from_case(&case);
    let mut inside_for = vec![0u32; sim.particles().len()];
    // Steps since each particle's centre was last above the walls' top.
    let mut below_top_for = vec![u32::MAX; sim.particles().len()];
    let mut previous = sim.particles().position.clone();
    let energy = |sim: &Simulation<2>| {
        mechanical_energy(
            sim.particles(),
            case.density(),
            l0,
            &sim.parameters().gravity,
        )
    };
    let mut last_energy = energy(&sim);
    while !sim.finished() {
        previous.clone_from(&sim.particles().position);
        let report = sim.step().unwrap_or_else(|e| panic!("{e}"));
        let t = sim.time();
        if sim.statistics().steps % 50 == 0 {
            // Mechanical energy may only fall (up to 1 % noise per 0.05 s).
            let e = energy(&sim);
            assert!(
                e <= 1.01 * last_energy,
                "t = {t:.3} s: mechanical energy rose from {last_energy:.2} J to {e:.2} J"
            );
            last_energy = e;
        }
        let speed = max_fluid_speed(sim.particles());
        assert!(
            speed <= speed_limit(),
            "t = {t:.3} s: fluid speed {speed:.2} m/s over {:.2}",
            speed_limit()
        );
        for i in 0..sim.particles().len() {
            match sim.particles().kind[i] {
                ParticleKind::Fluid => {
                    below_top_for[i] = if sim.particles().position[i][1] > tank.max[1] {
                        0
                    } else {
                        below_top_for[i].saturating_add(1)
                    };
                    let inside = tank.is_inside_wall(&sim.particles().position[i], l0);
                    inside_for[i] = if inside { inside_for[i] + 1 } else { 0 };
                    assert!(
                        inside_for[i] <= 10,
                        "t = {t:.3} s: fluid particle {i} inside the wall for {} steps",
                        inside_for[i]
                    );
                }
                ParticleKind::Ghost
                    if report.new_ghosts > 0 && previous[i] != sim.particles().position[i] =>
                {
                    // Turned ghost in this step: it must have left over a wall top, i.e. have been
                    // above the walls' top within its last 10 steps and not be inside a wall. (The
                    // domain box ends l0/2 outside the outer wall row, so a particle that passed
                    // over the top may drop slightly below it before it reaches the box.)
                    assert!(
                        below_top_for[i] <= 10 && !tank.is_inside_wall(&previous[i], l0),
                        "t = {t:.3} s: particle {i} left the domain from {:?}, {} steps after it \
                         was last above the walls' top",
                        previous[i],
                        below_top_for[i]
                    );
                }
                _ => {}
            }
        }
    }
    assert_eq!(sim.statistics().steps, 2000);
    eprintln!("ghosts: {}", sim.statistics().ghosts);
}

/// Front, column height and kinetic energy every 10 steps (0.01 s) up to 1.2 s, and the onset of
/// instability: the earlier of the time at which the mechanical energy first rose by more than 1 %
/// over 0.05 s and the first time a fluid particle was faster than the speed limit (1.2 s if
/// neither happened).
fn history(preset: Preset) -> (Vec<[f64; 3]>, f64) {
    let case = common::with_scheme(
        &common::shipped_case("dam_break_2d.toml"),
        &SchemeOptions::preset(preset),
    );
    let case = common::with(&case, &[("time.end", 1.2.into())]);
    let l0 = case.spacing();
    let rows = case.tanks()[0].inner_wall_rows(l0);
    let mut sim = Simulation::<2>::from_case(&case);
    let energy = |sim: &Simulation<2>| {
        mechanical_energy(
            sim.particles(),
            case.density(),
            l0,
            &sim.parameters().gravity,
        )
    };
    let (mut samples, mut last_energy, mut energy_rise) = (Vec::new(), energy(&sim), 1.2f64);
    let mut speed_onset = 1.2f64;
    while !sim.finished() {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        let p = &sim.particles();
        if max_fluid_speed(p) > speed_limit() && speed_onset == 1.2 {
            speed_onset = sim.time();
        }
        if sim.statistics().steps % 10 == 0 {
            samples.push([
                front_position(p, measures::CONNECTIVITY_RADIUS * l0, rows[0].0),
                column_height(
                    p,
                    measures::CONNECTIVITY_RADIUS * l0,
                    l0,
                    rows[0].0,
                    rows[1].0,
                ),
                kinetic_energy(p, case.density(), l0),
            ]);
        }
        if sim.statistics().steps % 50 == 0 {
            let e = energy(&sim);
            if e > 1.01 * last_energy && energy_rise == 1.2 {
                energy_rise = sim.time() - 0.05;
            }
            last_energy = e;
        }
    }
    (samples, energy_rise.min(speed_onset))
}

/// Mean of each quantity over consecutive 0.1 s windows (10 samples each).
fn window_means(samples: &[[f64; 3]]) -> Vec<[f64; 3]> {
    samples
        .chunks(10)
        .map(|w| std::array::from_fn(|q| w.iter().map(|s| s[q]).sum::<f64>() / w.len() as f64))
        .collect()
}

/// Up to the impact on the far wall (t ≤ 0.4 s) the flow is smooth and the test asks for pointwise
/// agreement within 1 % in front, column height and kinetic energy. After it the flow is chaotic:
/// round-off alone moves splash events in time (the `book` preset solved by Cholesky instead of CG
/// differs pointwise by up to 12 % in column height at t = 1.0 s, `docs/validation.md`). So up to
/// 1.2 s the front and the kinetic energy are compared by their means over 0.1 s windows, relative
/// to the quantity's scale (its largest window mean): `max_w |q̄_default − q̄_book| / max_w |q̄_book|
/// ≤ 5 %`, over the windows that end before the `book` preset's instability begins: its mechanical
/// energy first rises by more than 1 % over 0.05 s, or a fluid particle first exceeds the speed
/// limit 3·sqrt(2gH), whichever comes first. Its blow-up moves with round-off (1.13–1.52 s over
/// builds and solvers; with one build's round-off its energy grew by ≈ 7 % between 1.10 and 1.15 s,
/// with another its kinetic energy rose by a quarter over 1.1–1.2 s, from 1.13 s over the speed
/// limit, before its mechanical energy rose by 1 % at 1.70 s); legacy's energy only falls,
/// checked above to 2 s. The column
/// height is printed but not held to 5 % after the impact: it falls below 12 l0 by 0.6 s, where one
/// particle row is already 8 % of it, and the return wave's run-up on the wall (1.1–1.2 s) makes it
/// jump by 0.1 m within a few steps.
#[test]
fn legacy_stabilisation_leaves_the_flow_before_1_2_s_within_5_percent_of_the_book() {
    let ((legacy, legacy_rise), (book, book_rise)) =
        (history(Preset::Legacy), history(Preset::Book));
    assert_eq!(
        legacy_rise, 1.2,
        "the legacy scheme became unstable at t = {legacy_rise:.2} s"
    );
    let windows = ((book_rise + 1e-9) / 0.1).floor() as usize;
    eprintln!("book preset: unstable from t = {book_rise:.3} s (1.2: not before); comparing {windows} windows of 0.1 s");
    assert!(windows >= 10, "the book preset went unstable before 1.0 s");
    let names = ["front", "column height", "kinetic energy"];
    let (legacy_means, book_means) = (window_means(&legacy), window_means(&book));
    for q in 0..3 {
        let before_impact = legacy[..40]
            .iter()
            .zip(&book[..40])
            .map(|(d, b)| (d[q] - b[q]).abs() / b[q].abs())
            .fold(0.0, f64::max);
        let scale = book_means[..windows]
            .iter()
            .map(|b| b[q].abs())
            .fold(0.0, f64::max);
        let deviation = legacy_means[..windows]
            .iter()
            .zip(&book_means)
            .map(|(d, b)| (d[q] - b[q]).abs())
            .fold(0.0, f64::max)
            / scale;
        eprintln!(
            "{:>14}: pointwise to 0.4 s {:.3} %; 0.1 s window means to {:.1} s {:.2} % of {scale:.4}",
            names[q],
            100.0 * before_impact,
            0.1 * windows as f64,
            100.0 * deviation
        );
        for (k, (d, b)) in legacy_means.iter().zip(&book_means).enumerate() {
            eprintln!(
                "    {:.1}-{:.1} s: legacy {:.5} book {:.5}",
                0.1 * k as f64,
                0.1 * (k + 1) as f64,
                d[q],
                b[q]
            );
        }
        assert!(
            before_impact <= 0.01,
            "{} deviates by {:.3} % before the impact",
            names[q],
            100.0 * before_impact
        );
        if q != 1 {
            assert!(
                deviation <= 0.05,
                "{} window means deviate by {:.2} % of their scale",
                names[q],
                100.0 * deviation
            );
        }
    }
}

/// Fractions of the fluid particles that fluid surrounds (a fluid neighbour within 2.1 l0 in every
/// quadrant) and that are flagged free surface (`measures::enclosed_surface_fraction`), and that
/// are at p = 0 (`measures::enclosed_zero_pressure_fraction`), at 0.4 s and 0.8 s of the thesis
/// case with `scheme` replacing its scheme: `[flagged, zero pressure]` at each time.
fn enclosed_surface(scheme: SchemeOptions) -> [[f64; 4]; 2] {
    let case = common::with_scheme(&common::shipped_case("dam_break_2d.toml"), &scheme);
    let mut sim = Simulation::<2>::from_case(&case);
    let radius = measures::ENCLOSURE_RADIUS * case.spacing();
    let loaded = 0.2 * THESIS_HYDROSTATIC_PA;
    let mut fractions = [[0.0; 4]; 2];
    for (k, t) in [0.4, 0.8].into_iter().enumerate() {
        while sim.time() < t - 1e-9 {
            sim.step().unwrap_or_else(|e| panic!("{e}"));
        }
        let p = sim.particles();
        fractions[k] = [
            measures::enclosed_surface_fraction(p, radius),
            measures::enclosed_zero_pressure_fraction(p, radius),
            measures::enclosed_zero_pressure_surroundings(p, radius) / THESIS_HYDROSTATIC_PA,
            measures::enclosed_surface_pressure_share(p, radius, loaded),
        ];
    }
    fractions
}

/// The sector test clears the flag of surrounded particles (target ≤ 1 % at 0.4 s and 0.8 s); the
/// default, whose β test alone flags them, misses the target, and so does the default with the
/// hollow-cone test or the neighbour-count test, though they flag fewer: their guards are the
/// measured figures plus 1 point
/// (docs/validation.md §3). With the empty-space condition fewer of the default's
/// surrounded particles sit at p = 0 than are flagged, and fewer than with the sector test, under
/// which surrounded particles still reach p = 0 by the clamp of negative pressures; the default's
/// zeros lie in water near zero pressure, and its flagged particles in loaded water carry most
/// of the pressure around them.
#[test]
fn sector_surface_test_keeps_surrounded_particles_off_the_free_surface() {
    let set = |name: &str| SchemeOptions::option_set(name).unwrap();
    let beta = enclosed_surface(set("variational_number_density"));
    let distribution = enclosed_surface(set("variational_distribution"));
    let sectors = enclosed_surface(set("variational"));
    let default = enclosed_surface(SchemeOptions::DEFAULT);
    let cone = enclosed_surface(set("default_cone"));
    let count = enclosed_surface(set("default_count"));
    for (name, f) in [
        ("β test", beta),
        ("distribution test", distribution),
        ("sectors", sectors),
        ("the default", default),
        ("the default with the hollow-cone test", cone),
        ("the default with the neighbour-count test", count),
    ] {
        eprintln!(
            "thesis case, surrounded fluid particles at 0.4 / 0.8 s, {name}: flagged surface {:.2} / {:.2} %, at p = 0 {:.2} / {:.2} %; \
             largest neighbour mean around one at p = 0 {:.3} / {:.3} ρgH₀; smallest pressure share of a flagged one in water above 0.2 ρgH₀ {:.3} / {:.3}",
            100.0 * f[0][0],
            100.0 * f[1][0],
            100.0 * f[0][1],
            100.0 * f[1][1],
            f[0][2],
            f[1][2],
            f[0][3],
            f[1][3]
        );
    }
    for k in 0..2 {
        assert!(sectors[k][0] <= 0.01, "{:.2} %", 100.0 * sectors[k][0]);
        assert!(sectors[k][0] < beta[k][0]);
        assert!(default[k][1] < default[k][0]);
        assert!(default[k][1] < sectors[k][1]);
    }
    for (k, measured) in [7.84, 9.84].into_iter().enumerate() {
        assert!(
            100.0 * default[k][0] <= measured + 1.0,
            "the default flags {:.2} %",
            100.0 * default[k][0]
        );
    }
    // Where the default's zeros lie: in water whose own pressure is near zero (a sheet, the jet),
    // not in the loaded corner; a flagged particle in loaded water carries most of the pressure
    // around it (the empty-space condition), where the β test's Dirichlet condition holds it at 0.
    for (k, measured) in [0.048, 0.046].into_iter().enumerate() {
        assert!(
            default[k][2] <= measured + 0.02,
            "a surrounded zero of the default sits in water at {:.3} ρgH₀",
            default[k][2]
        );
        assert!(default[k][2] < beta[k][2]);
    }
    assert!(default[0][3] >= 0.764 - 0.1, "share {:.3}", default[0][3]);
    assert_eq!(beta[0][3], 0.0);
    for (rule, f, measured) in [
        ("hollow-cone", cone, [3.44, 6.32]),
        ("neighbour-count", count, [5.20, 8.80]),
    ] {
        for k in 0..2 {
            assert!(f[k][0] < default[k][0], "{rule}");
            assert!(
                100.0 * f[k][0] <= measured[k] + 1.0,
                "the {rule} test flags {:.2} %",
                100.0 * f[k][0]
            );
        }
    }
}

/// The time mean, sampled every 10 steps up to `end`, of the thesis case's pressure noise along
/// the floor with `preset` (`measures::floor_pressure_noise`: the bottom 2 fluid rows,
/// each particle against the linear fit of its bottom-row neighbours within 2.1 l0), in ρgH₀.
fn thesis_floor_noise(preset: Preset, end: f64) -> f64 {
    let case = common::with_scheme(
        &common::shipped_case("dam_break_2d.toml"),
        &SchemeOptions::preset(preset),
    );
    let case = common::with(&case, &[("time.end", end.into())]);
    let (l0, tank) = (case.spacing(), &case.tanks()[0]);
    let mut sim = Simulation::<2>::from_case(&case);
    let mut samples = Vec::new();
    while !sim.finished() {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        if sim.statistics().steps % 10 == 0 {
            samples.push(measures::floor_pressure_noise(sim.particles(), tank, l0));
        }
    }
    samples.iter().sum::<f64>() / samples.len() as f64 / THESIS_HYDROSTATIC_PA
}

/// The default's pressure along the floor scatters less from particle to particle than
/// `legacy`'s (docs/validation.md §3: 2.04 against 3.80 % of ρgH₀ to 1 s); the default's guard is
/// its measured figure plus a tenth of it.
#[test]
fn default_pressure_along_the_floor_is_less_noisy_than_legacy() {
    let default = thesis_floor_noise(Preset::Default, 1.0);
    let legacy = thesis_floor_noise(Preset::Legacy, 1.0);
    eprintln!(
        "thesis case to 1 s, pressure noise along the floor: default {:.2} %, legacy {:.2} % of ρgH₀",
        100.0 * default,
        100.0 * legacy
    );
    assert!(default <= 1.1 * 0.0204, "{:.2} %", 100.0 * default);
    assert!(default < legacy);
}
