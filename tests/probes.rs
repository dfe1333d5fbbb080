//! Probes, gauges and diagnostics in still water, through the CSV series a run writes: pressure
//! probes at 0.25 H and 0.75 H depth and in a bottom corner read ρ g h, a wave gauge reads the
//! depth, and the diagnostics series has a row per step; with the case's options and with the
//! empty-space surface condition and the normalised variational gradient.

mod common;

use mps_core::case::{Case, SchemeOptions};
use mps_core::io::CaseOutput;
use mps_core::run::RunControl;
use mps_core::{with_simulation, DynSimulation};
use std::path::Path;

/// The rows of a CSV series (`#` lines skipped) as a header and rows of numbers.
fn series(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Runs the still-water case `name` (with the option set `scheme` instead of its own options, and
/// the particle spacing `spacing` instead of its own, when given) with probes at the centre line at depths 0.25 H and 0.75 H, a probe in the bottom corner
/// of the x_min wall, a gauge at the centre and the diagnostics, to `end`; checks the probes'
/// means over t ≥ `settled` against ρ g (H − y), H the initial depth (the weight of the water
/// above), within the fractions `probe_tolerance` (at 0.25 H depth, 0.75 H depth, the corner),
/// and the gauge against H within
/// `gauge_tolerance` l0.
fn still_water(
    name: &str,
    scheme: Option<&str>,
    spacing: Option<f64>,
    (settled, end): (f64, f64),
    probe_tolerance: [f64; 3],
    gauge_tolerance: f64,
) {
    let text = std::fs::read_to_string(common::root().join("cases").join(name)).unwrap();
    let mut overrides = vec![("time.end", toml::Value::Float(end))];
    if let Some(spacing) = spacing {
        overrides.push(("spacing", toml::Value::Float(spacing)));
    }
    let case = Case::from_toml(&text, "still", Path::new("."))
        .unwrap()
        .replace(&overrides)
        .unwrap();
    let (l0, d) = (case.spacing(), case.dimension());
    let depth = 0.2; // the fluid block's height, from the floor face
    let floor_face = 0.5 * l0;
    let centre = |y: f64| match d {
        2 => format!("[0.1, {y}]"),
        _ => format!("[0.1, {y}, 0.1]"),
    };
    let z = if d == 3 { "z = 0.1\n" } else { "" };
    let probes = format!(
        "\n[probes]\ninterval = 10\ndiagnostics = true\n\
         [[probes.pressure]]\nname = \"quarter\"\npoint = {}\n\
         [[probes.pressure]]\nname = \"three_quarters\"\npoint = {}\n\
         [[probes.pressure]]\nname = \"corner\"\nwall = \"x_min\"\nheight = 0.0\n\
         [[probes.gauge]]\nname = \"centre\"\nx = 0.1\n{z}\
         [[probes.gauge]]\nname = \"wetted\"\nx = 0.1\n{z}reading = \"wetted_length\"\n\
         [[probes.force]]\nname = \"floor\"\nwall = \"floor\"\n\
         [[probes.force]]\nname = \"left\"\nwall = \"x_min\"\n\
         [[probes.force]]\nname = \"right\"\nwall = \"x_max\"\n\
         [[probes.force]]\nname = \"lid\"\nwall = \"lid\"\n",
        centre(floor_face + 0.75 * depth),
        centre(floor_face + 0.25 * depth)
    );
    let mut case = Case::from_toml(&(text + &probes), "still", Path::new("."))
        .unwrap()
        .replace(&overrides)
        .unwrap();
    if let Some(scheme) = scheme {
        case = case
            .with_scheme(&SchemeOptions::option_set(scheme).unwrap())
            .unwrap();
    }
    let label = format!("{d}D {}", scheme.unwrap_or("case options"));
    let folder = std::env::temp_dir().join(format!(
        "mps_probes_{d}d_{}_{}",
        scheme.unwrap_or("case"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&folder);
    let mut output = CaseOutput::create(&case, &folder, false).unwrap();
    let mut sim = DynSimulation::from_case(&case);
    with_simulation!(&mut sim, s => {
        mps_core::run::run(s, &mut output.observers(), &RunControl::default()).unwrap()
    });
    drop(output);
    let (header, rows) = series(&folder.join("still_pressure.csv"));
    assert_eq!(
        header,
        [
            "time_s",
            "step",
            "quarter_Pa",
            "three_quarters_Pa",
            "corner_Pa"
        ]
    );
    let (gauge_header, gauges) = series(&folder.join("still_gauges.csv"));
    assert_eq!(gauge_header, ["time_s", "step", "centre_m", "wetted_m"]);
    // The comment lines say where each gauge stands, z in 3D only.
    let text = std::fs::read_to_string(folder.join("still_gauges.csv")).unwrap();
    let place = if d == 3 {
        "x = 0.1 m, z = 0.1 m"
    } else {
        "x = 0.1 m"
    };
    assert!(
        text.contains(&format!("\n# centre at {place}, reading surface\n"))
            && text.contains(&format!("\n# wetted at {place}, reading wetted_length\n")),
        "{text:.600}"
    );
    let mean = |rows: &[Vec<f64>], column: usize| {
        let late: Vec<f64> = rows
            .iter()
            .filter(|r| r[0] >= settled)
            .map(|r| r[column])
            .collect();
        assert!(late.len() > 10, "rows after {settled} s");
        late.iter().sum::<f64>() / late.len() as f64
    };
    let (surface, wetted) = (mean(&gauges, 2), mean(&gauges, 3));
    for (reading, value) in [("surface", surface), ("wetted length", wetted)] {
        assert!(
            (value - depth).abs() < gauge_tolerance * l0,
            "{label} gauge ({reading}) {value} m against the depth {depth} m"
        );
    }
    let rho_g = case.density() * 9.8;
    let heights = [0.75 * depth, 0.25 * depth, 0.0];
    for ((column, height), tolerance) in (2..).zip(heights).zip(probe_tolerance) {
        let expected = rho_g * (depth - height);
        let read = mean(&rows, column);
        println!(
            "{label} {}: {read:.1} Pa against ρ g (H − y) = {expected:.1} Pa ({:+.2} %)",
            header[column],
            100.0 * (read / expected - 1.0)
        );
        assert!(
            (read - expected).abs() < tolerance * expected,
            "{label} {}: {read} Pa against ρ g (H − y) = {expected} Pa",
            header[column]
        );
    }
    println!(
        "{label} gauge: surface {surface:.5} m, wetted length {wetted:.5} m against the initial \
         depth {depth} m"
    );
    still_water_forces(&label, &folder, d, depth, rho_g, &mean);
    let (diagnostics, steps) = series(&folder.join("still_diagnostics.csv"));
    assert_eq!(diagnostics[2], "dt_s");
    assert_eq!(diagnostics.last().unwrap(), "step_wall_s");
    assert!(
        steps.iter().all(|r| r.iter().all(|v| v.is_finite())),
        "NaN in diagnostics"
    );
    let cg = diagnostics
        .iter()
        .position(|c| c == "cg_iterations")
        .unwrap();
    assert!(
        steps.len() > 10 && steps.last().unwrap()[cg] > 0.0,
        "CG iterations recorded"
    );
    // Still water's pressure along the floor scatters little from particle to particle.
    let noise = diagnostics
        .iter()
        .position(|c| c == "floor_pressure_noise_Pa")
        .unwrap();
    let rho_g_h = 1000.0 * 9.8 * depth;
    let largest = steps.iter().map(|r| r[noise]).fold(0.0, f64::max);
    println!(
        "{label} floor pressure noise: at most {:.2} % of ρgH",
        100.0 * largest / rho_g_h
    );
    assert!(
        steps.iter().all(|r| r[noise] < 0.05 * rho_g_h),
        "floor pressure noise over 5 % of ρgH"
    );
    // The start's pressure is 0 everywhere, the surrounded fluid's too. With the case's options
    // (the default's) no surrounded particle is at p = 0 after the first step; the β test also
    // flags the row under the surface, which the top row surrounds, and those carry pressure
    // (the empty-space condition).
    let column = |name: &str| diagnostics.iter().position(|c| c == name).unwrap();
    let (flagged, zero) = (
        column("enclosed_surface_fraction"),
        column("enclosed_zero_pressure_fraction"),
    );
    assert!(steps[0][zero] > 0.2, "the start's zero pressure counted");
    let most = |k: usize| 100.0 * steps[1..].iter().map(|r| r[k]).fold(0.0, f64::max);
    println!(
        "{label} surrounded fluid after the start: at most {:.1} % flagged free surface, {:.1} % at p = 0",
        most(flagged),
        most(zero)
    );
    if scheme.is_none() {
        assert_eq!(
            most(zero),
            0.0,
            "{label}: a hole in the pressure of still water"
        );
    }
    std::fs::remove_dir_all(folder).unwrap();
}

/// The force probes of [`still_water`]'s run in `folder` against still water `depth` deep in its
/// tank 0.2 m wide (and deep, in 3D): the floor carries the water's weight `ρ g H A` down, each
/// side wall `ρ g H²/2` per metre of its width outwards, within 3 %, every other component and the
/// dry lid nothing (`mean`: a column's mean once settled).
fn still_water_forces(
    label: &str,
    folder: &Path,
    d: usize,
    depth: f64,
    rho_g: f64,
    mean: &dyn Fn(&[Vec<f64>], usize) -> f64,
) {
    let (header, rows) = series(&folder.join("still_forces.csv"));
    let unit = if d == 2 { "N_per_m" } else { "N" };
    let width: f64 = 0.2;
    let across = width.powi(d as i32 - 2);
    let weight = rho_g * depth * width * across;
    let side = 0.5 * rho_g * depth * depth * across;
    let expected = [
        ("floor", 1, -weight),
        ("left", 0, -side),
        ("right", 0, side),
        ("lid", 1, 0.0),
    ];
    for (name, axis, want) in expected {
        for component in 0..d {
            let column_name = format!("{name}_F{}_{unit}", ["x", "y", "z"][component]);
            let column = header
                .iter()
                .position(|c| *c == column_name)
                .unwrap_or_else(|| panic!("{column_name} in {header:?}"));
            let read = mean(&rows, column);
            if component == axis {
                println!(
                    "{label} {column_name}: {read:.2} against {want:.2} ({:+.2} %)",
                    if want == 0.0 {
                        0.0
                    } else {
                        100.0 * (read / want - 1.0)
                    }
                );
                let tolerance = if want == 0.0 {
                    1e-9 * weight
                } else {
                    0.03 * want.abs()
                };
                assert!(
                    (read - want).abs() <= tolerance,
                    "{label} {column_name}: {read} against {want}"
                );
            } else {
                assert!(read.abs() < 1e-9 * weight, "{label} {column_name}: {read}");
            }
        }
    }
}

// The target is 5 % of ρ g (H − y). With the case's options (the default's) the probes meet it,
// reading up to 3.3 % (2D) and 4.9 % (3D) off it (docs/validation.md §8). The gauge reads the
// initial depth within the still-water drift target, 0.2 l0.

#[test]
fn probes_and_a_gauge_read_still_water_2d() {
    still_water(
        "hydrostatic_2d.toml",
        None,
        None,
        (2.0, 2.5),
        [0.05; 3],
        0.2,
    );
}

#[test]
fn probes_and_a_gauge_read_still_water_3d() {
    still_water(
        "hydrostatic_3d.toml",
        None,
        None,
        (3.5, 4.0),
        [0.05; 3],
        0.2,
    );
}

/// With the empty-space surface condition and the normalised variational gradient
/// (`empty_space_normalised`) the 2D probes read ρ g (H − y) within the target 5 % and the
/// surface does not sink: the gauge reads the initial depth within 0.2 l0 (the still-water drift
/// target).
#[test]
fn probes_and_a_gauge_read_still_water_with_the_normalised_gradient_2d() {
    still_water(
        "hydrostatic_2d.toml",
        Some("empty_space_normalised"),
        None,
        (2.0, 2.5),
        [0.05; 3],
        0.2,
    );
}

/// In 3D the same at H/l0 = 12 (l0 = H/12 instead of the case's H/8): at H/8 the probe at 0.25 H
/// depth, 2 l0 under the surface, reads 8 % low (docs/validation.md §8).
#[test]
fn probes_and_a_gauge_read_still_water_with_the_normalised_gradient_3d() {
    still_water(
        "hydrostatic_3d.toml",
        Some("empty_space_normalised"),
        Some(0.2 / 12.0),
        (3.5, 4.0),
        [0.05; 3],
        0.2,
    );
}
