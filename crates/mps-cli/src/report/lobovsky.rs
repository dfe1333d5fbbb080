//! Wall pressure of Lobovsky et al. (2014), H = 0.3 m, at sensors 1–4 (`cases/lobovsky_2d.toml`,
//! H/l0 = 30, and `lobovsky_2d_fine.toml`, H/l0 = 60), against the experiment's event 5
//! (`tests/data/lobovsky_2014_H300_pressure_event5.csv`), measured by the same code
//! (`mps_core::signal::SensorMeasures`).

use super::lobovsky_references::{self, Sensors};
use super::{cell, column, image, read_csv, run_case, ReportOptions, Section};
use mps_core::io::{draw_chart, Chart, Curve};
use mps_core::signal::{SensorMeasures, SENSOR_WINDOW};

const HEIGHT: f64 = 0.3;
/// Sensor names and their columns in the experiment's CSV (T, 1, 2, 2L, 3, 4).
const SENSORS: [(&str, usize); 4] = [
    ("sensor1", 1),
    ("sensor2", 2),
    ("sensor3", 4),
    ("sensor4", 5),
];

fn row(label: &str, measures: &[SensorMeasures]) -> String {
    let join = |f: &dyn Fn(&SensorMeasures) -> String| {
        measures.iter().map(f).collect::<Vec<_>>().join(" / ")
    };
    format!(
        "| {label} | {} | {} | {} | {} |\n",
        join(&|m| cell(m.fluctuation, 4)),
        join(&|m| cell(m.plateau, 3)),
        join(&|m| cell(m.impact.unwrap_or(f64::NAN), 3)),
        join(&|m| cell(m.peak.map_or(f64::NAN, |(_, p)| p), 2)),
    )
}

pub(super) fn section(options: &ReportOptions) -> anyhow::Result<Section> {
    let runs: &[(&str, f64)] = if options.short {
        &[("lobovsky_2d.toml", 30.0)]
    } else {
        &[("lobovsky_2d.toml", 30.0), ("lobovsky_2d_fine.toml", 60.0)]
    };
    let experiment = read_csv(&options.data("lobovsky_2014_H300_pressure_event5.csv"))?;
    let big_t_exp: Vec<f64> = experiment.1.iter().map(|r| r[0]).collect();
    let mut curves: Vec<Vec<Curve>> = vec![Vec::new(); SENSORS.len()];
    // The experiment through the same measures: times in s and pressures in Pa at ρ = 1000,
    // g = 9.81.
    let (density, g) = (1000.0, 9.81);
    let scale = (g / HEIGHT).sqrt();
    let times: Vec<f64> = big_t_exp.iter().map(|t| t / scale).collect();
    let measured: Vec<SensorMeasures> = SENSORS
        .iter()
        .map(|&(_, k)| {
            let p: Vec<f64> = (experiment.1.iter())
                .map(|r| r[k] * density * g * HEIGHT)
                .collect();
            SensorMeasures::of(&times, &p, density, g, HEIGHT)
        })
        .collect();
    let mut table = String::from(
        "| run | fluctuation / ρgH | plateau / ρgH | impact T | first peak / ρgH |\n\
         |---|---|---|---|---|\n",
    );
    table.push_str(&row("experiment", &measured));
    // The experiment's curves (T, p/ρgH), then each run's: the table of other work and the plots.
    let experiment_curves = SENSORS.map(|(_, k)| {
        experiment
            .1
            .iter()
            .map(|r| (r[0], r[k]))
            .collect::<Vec<_>>()
    });
    let mut sampled: Vec<(String, &str, Sensors)> = vec![(
        "Lobovsky et al. (2014), event 5".into(),
        "experiment, H = 0.3 m",
        experiment_curves.clone().map(Some),
    )];
    let mut figures = Vec::new();
    for &(file, ratio) in runs {
        let case = options.case(
            file,
            &[("output.interval", toml::Value::Integer(1_000_000))],
        )?;
        let folder = options.run_folder(&format!("lobovsky_h{ratio:.0}"));
        run_case(&case, &folder)?;
        let csv = read_csv(&folder.join(format!("{}_pressure.csv", case.name())))?;
        let t = column(&csv, "time_s")?;
        let (rho, g) = (case.density(), super::gravity(&case));
        let mut measures = Vec::new();
        let mut run_curves: Sensors = Default::default();
        for (k, &(name, _)) in SENSORS.iter().enumerate() {
            let p = column(&csv, &format!("{name}_Pa"))?;
            let m = SensorMeasures::of(&t, &p, rho, g, HEIGHT);
            figures.push((
                format!("Lobovsky H/l0 = {ratio:.0} {name}: fluctuation"),
                m.fluctuation,
            ));
            figures.push((
                format!("Lobovsky H/l0 = {ratio:.0} {name}: plateau"),
                m.plateau,
            ));
            figures.push((
                format!("Lobovsky H/l0 = {ratio:.0} {name}: impact T"),
                m.impact.unwrap_or(f64::NAN),
            ));
            measures.push(m);
            let points: Vec<(f64, f64)> = (t.iter().zip(&p))
                .map(|(t, p)| (t * (g / HEIGHT).sqrt(), p / (rho * g * HEIGHT)))
                .collect();
            run_curves[k] = Some(points.clone());
            curves[k].push(Curve {
                label: format!("mps, H/l0 = {ratio:.0}"),
                points,
                markers: false,
            });
        }
        sampled.push((
            format!("mps, H/l0 = {ratio:.0}"),
            "this code's default",
            run_curves,
        ));
        table.push_str(&row(
            &format!("mps, H/l0 = {ratio:.0}, Δt = {} ms", case_dt(&case)),
            &measures,
        ));
    }
    let (references, reference_figures) = lobovsky_references::table(options, sampled)?;
    figures.extend(reference_figures);
    let mut plots = Vec::new();
    let mut images = String::new();
    for (((name, _), mut curves), points) in SENSORS.iter().zip(curves).zip(experiment_curves) {
        curves.push(Curve {
            label: format!("experiment, event 5 ({name})"),
            points,
            markers: false,
        });
        let plot = options.plot(&format!("lobovsky_{name}"));
        draw_chart(
            &plot,
            &Chart {
                title: format!("Lobovsky et al. (2014), H = 0.3 m: {name} (clipped at 2 ρgH)"),
                x_label: "T = t·sqrt(g/H)".into(),
                y_label: "p/(ρgH)".into(),
                curves,
                x_range: Some((2.0, 5.8)),
                y_range: Some((-0.2, 2.0)),
            },
            (720, 450),
        )
        .map_err(anyhow::Error::msg)?;
        images.push_str(&image(&format!("Lobovsky {name}"), &plot));
        plots.push(plot);
    }
    let markdown = format!(
        "Sensors 1 / 2 / 3 / 4 on the impact wall's face, 3, 15, 30 and 80 mm above the floor face, \
         from the pressure series. Fluctuation: 1 ms bins minus their centred 11-bin mean, std \
         over T ∈ [{}, {}]; plateau: the mean over the same window; impact: the first T with \
         p > 0.2 ρgH; first peak: the largest value within 0.2 in T after the impact, reported, \
         not a target (one event's peak scatters widely between repetitions) \
         (`mps_core::signal`, the same code on the experiment's CSV).\n\n{table}\n\
         The same heights in other work on this dam break in 2D proportions (column 2H × H, tank \
         5.366 H; H = 0.6 m, sensors at y/H = 0.01, 0.05, 0.10, 0.267 as Lobovsky's), digitized \
         curves in `tests/data/` averaged over time (`mps_core::signal::time_mean`), and when \
         sensor 4's plateau builds up:\n\n{references}\n{images}",
        SENSOR_WINDOW.0, SENSOR_WINDOW.1
    );
    Ok(Section {
        name: "lobovsky",
        markdown,
        plots,
        figures,
    })
}

/// The fixed time step of a case in ms (as text; "adaptive" when it has none).
fn case_dt(case: &mps_core::case::Case) -> String {
    match case.time_step() {
        mps_core::time::TimeStepping::Fixed { dt } => format!("{}", dt * 1e3),
        _ => "adaptive".into(),
    }
}
