//! SPHERIC Test 2 (`cases/spheric_test2_3d.toml`, Kleefsman et al. 2005): pressure at P1 and P3
//! on the box face and the water heights H2 and H4, against the experiment
//! (`tests/data/spheric_test2_kleefsman2005.csv`), for the default scheme and `legacy`. Full
//! report only: a 3D run of 44 451 particles takes minutes.

use super::{cell, column, image, read_csv, run_case, ReportOptions, Section};
use mps_core::io::{draw_chart, Chart, Curve};
use mps_core::signal::impact_time;
use mps_core::spheric::{gauge_deviation, gauge_error, END as SCORED, IMPACT_PRESSURE};
use std::fmt::Write as _;

/// Simulated time [s].
const END: f64 = 3.0;
/// The window of the pressure means [s].
const WINDOW: (f64, f64) = (1.0, END);
/// The presets run.
const PRESETS: [&str; 2] = ["default", "legacy"];
/// The gauge readings compared, with the suffix of their gauges' names in the case file.
const READINGS: [(&str, &str); 2] = [("surface", ""), ("wetted length", "_wetted")];

/// First time `p` exceeds [`IMPACT_PRESSURE`], the peak, and the mean over [`WINDOW`].
fn pressure_measures(t: &[f64], p: &[f64]) -> [f64; 3] {
    let impact = impact_time(t, p, IMPACT_PRESSURE).unwrap_or(f64::NAN);
    let in_run = (t.iter().zip(p)).filter(|(t, _)| **t <= END);
    let peak = in_run.map(|(_, p)| *p).fold(f64::NAN, f64::max);
    let window: Vec<f64> = (t.iter().zip(p))
        .filter(|(t, _)| (WINDOW.0..=WINDOW.1).contains(*t))
        .map(|(_, p)| *p)
        .collect();
    [
        impact,
        peak,
        window.iter().sum::<f64>() / window.len() as f64,
    ]
}

/// One run's series: the pressure and gauge CSV files.
struct Run {
    preset: &'static str,
    pressure: (Vec<String>, Vec<Vec<f64>>),
    gauges: (Vec<String>, Vec<Vec<f64>>),
}

pub(super) fn section(options: &ReportOptions) -> anyhow::Result<Section> {
    let experiment = read_csv(&options.data("spheric_test2_kleefsman2005.csv"))?;
    let t_exp = column(&experiment, "time_s")?;
    let mut runs = Vec::new();
    let mut spacing = 0.0;
    for preset in PRESETS {
        let case = options.case(
            "spheric_test2_3d.toml",
            &[
                ("time.end", toml::Value::Float(END)),
                ("output.interval", toml::Value::Integer(1_000_000)),
                ("scheme.preset", toml::Value::String(preset.into())),
            ],
        )?;
        spacing = case.spacing();
        let folder = options.run_folder(&format!("spheric_test2_{preset}"));
        run_case(&case, &folder)?;
        runs.push(Run {
            preset,
            pressure: read_csv(&folder.join(format!("{}_pressure.csv", case.name())))?,
            gauges: read_csv(&folder.join(format!("{}_gauges.csv", case.name())))?,
        });
    }
    let mut figures = Vec::new();
    let mut table = format!(
        "| sensor | impact t (p > 1 kPa) [s] | peak [kPa] | mean over t ∈ [{}, {}] s [kPa] |\n|---|---|---|---|\n",
        WINDOW.0, WINDOW.1
    );
    let (mut plots, mut images) = (Vec::new(), String::new());
    let curve = |label: &str, t: &[f64], v: &[f64], scale: f64| Curve {
        label: label.into(),
        points: (t.iter().zip(v))
            .filter(|(t, v)| **t <= END && v.is_finite())
            .map(|(t, v)| (*t, v * scale))
            .collect(),
        markers: false,
    };
    for name in ["P1", "P3"] {
        let p_exp = column(&experiment, &format!("{name}_Pa"))?;
        let theirs = pressure_measures(&t_exp, &p_exp);
        let mut rows = vec![("experiment".to_owned(), theirs)];
        let mut curves = Vec::new();
        for run in &runs {
            let t = column(&run.pressure, "time_s")?;
            let p = column(&run.pressure, &format!("{name}_Pa"))?;
            let ours = pressure_measures(&t, &p);
            for (label, k) in [("impact t", 0), ("peak [Pa]", 1), ("mean [Pa]", 2)] {
                figures.push((format!("SPHERIC {} {name} {label}", run.preset), ours[k]));
            }
            rows.push((format!("mps, {}", run.preset), ours));
            curves.push(curve(&format!("mps, {}", run.preset), &t, &p, 1e-3));
        }
        curves.push(curve(
            "experiment (Kleefsman et al. 2005)",
            &t_exp,
            &p_exp,
            1e-3,
        ));
        for (who, m) in rows {
            let _ = writeln!(
                table,
                "| {name}, {who} | {} | {} | {} |",
                cell(m[0], 3),
                cell(m[1] / 1e3, 2),
                cell(m[2] / 1e3, 2)
            );
        }
        let plot = options.plot(&format!("spheric_{}", name.to_lowercase()));
        draw_chart(
            &plot,
            &Chart {
                title: format!("SPHERIC Test 2, {name} (l0 = {spacing} m)"),
                x_label: "t [s]".into(),
                y_label: "p [kPa]".into(),
                curves,
                x_range: Some((0.0, END)),
                y_range: Some((-1.0, 15.0)),
            },
            (720, 450),
        )
        .map_err(anyhow::Error::msg)?;
        images.push_str(&image(&format!("SPHERIC {name}"), &plot));
        plots.push(plot);
    }
    let _ = writeln!(
        table,
        "\n| gauge | mean \\|h − h_exp\\| over t ∈ [0, {END}] s [m] | over t ∈ [0, {SCORED}] s, ÷ the experiment's largest h there |\n|---|---|---|"
    );
    for name in ["H2", "H4"] {
        let h_exp = column(&experiment, &format!("{name}_m"))?;
        let reference: Vec<(f64, f64)> = t_exp.iter().copied().zip(h_exp.iter().copied()).collect();
        let mut curves = Vec::new();
        for run in &runs {
            let tg = column(&run.gauges, "time_s")?;
            for (reading, suffix) in READINGS {
                // A dry surface gauge reads NaN; the experiment reads 0 there.
                let h: Vec<f64> = (column(&run.gauges, &format!("{name}{suffix}_m"))?.iter())
                    .map(|h| if h.is_nan() { 0.0 } else { *h })
                    .collect();
                // The samples up to `end`, measured as the validation matrix measures them.
                let until = |end: f64| tg.partition_point(|&t| t <= end);
                let (all, scored) = (until(END), until(SCORED));
                let error = gauge_deviation(&tg[..all], &h[..all], &reference);
                let scored = gauge_error(&tg[..scored], &h[..scored], &reference, SCORED);
                let _ = writeln!(
                    table,
                    "| {name}, {}, {reading} | {} | {} % |",
                    run.preset,
                    cell(error, 4),
                    cell(scored, 1)
                );
                figures.push((
                    format!("SPHERIC {} {name} ({reading}) mean |error| [m]", run.preset),
                    error,
                ));
                figures.push((
                    format!(
                        "SPHERIC {} {name} ({reading}) error to {SCORED} s [%]",
                        run.preset
                    ),
                    scored,
                ));
                curves.push(curve(
                    &format!("mps, {} ({reading})", run.preset),
                    &tg,
                    &h,
                    1.0,
                ));
            }
        }
        curves.push(curve("experiment", &t_exp, &h_exp, 1.0));
        let plot = options.plot(&format!("spheric_{}", name.to_lowercase()));
        draw_chart(
            &plot,
            &Chart {
                title: format!("SPHERIC Test 2, gauge {name} (l0 = {spacing} m)"),
                x_label: "t [s]".into(),
                y_label: "h [m]".into(),
                curves,
                x_range: Some((0.0, END)),
                y_range: Some((0.0, 0.6)),
            },
            (720, 450),
        )
        .map_err(anyhow::Error::msg)?;
        images.push_str(&image(&format!("SPHERIC {name}"), &plot));
        plots.push(plot);
    }
    let markdown = format!(
        "`cases/spheric_test2_3d.toml` with the default scheme and with `legacy`, l0 = {spacing} m, \
         Δt = 1 ms, {END} s. P1 and P3 on the box face facing the reservoir, 0.021 and 0.101 m \
         above the floor; H2 at x = 0.992 m and H4 at 2.638 m (in the reservoir), each read as \
         the surface (the highest fluid particle of the bulk, the water touching a wall) and as the \
         wetted length of its line \
         (`docs/case-file.md`). The experiment's pressures carry an offset of about ±100 Pa \
         before the impact; its dry gauges read 0, our dry surface gauges NaN (counted as 0). No \
         time shift. A gauge's deviation is the mean of |h − h_exp| over the run's samples (every \
         `probes.interval` steps), h_exp the experiment's first reading at or after the sample \
         (`mps_core::spheric`, the validation matrix's measure).\n\n{table}\n{images}"
    );
    Ok(Section {
        name: "spheric",
        markdown,
        plots,
        figures,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measures_find_the_impact_the_peak_and_the_window_mean() {
        let t: Vec<f64> = (0..=300).map(|k| k as f64 * 0.01).collect();
        let p: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 0.5 {
                    0.0
                } else if t < 0.6 {
                    5000.0
                } else {
                    2000.0
                }
            })
            .collect();
        let [impact, peak, mean] = pressure_measures(&t, &p);
        assert!((impact - 0.5).abs() < 1e-12 && peak == 5000.0 && mean == 2000.0);
    }
}
