//! Wall-pressure measures of runs of `cases/lobovsky_2d*.toml` against Lobovsky et al. (2014):
//! fluctuation, plateau, impact time and first peak per sensor (`mps_core::signal`), the
//! experiment's from `tests/data/lobovsky_2014_H300_pressure_event5.csv` by the same code.
//!
//! `cargo run --release --example lobovsky_report -- LABEL=output/lobovsky_2d/lobovsky_2d_pressure.csv ...`

use mps_core::signal::SensorMeasures;
use std::path::Path;

const HEIGHT: f64 = 0.3;
const GRAVITY: f64 = 9.81;
const DENSITY: f64 = 1000.0;

/// Columns of a CSV after its `#` lines: the header names and the rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header = lines
        .next()
        .expect("a header row")
        .split(',')
        .map(|s| s.trim().to_owned())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

fn column(rows: &[Vec<f64>], k: usize) -> Vec<f64> {
    rows.iter().map(|r| r[k]).collect()
}

fn print(label: &str, sensor: &str, m: &SensorMeasures) {
    let peak = m
        .peak
        .map_or("–".to_owned(), |(t, p)| format!("{p:.3} at T = {t:.3}"));
    let impact = m.impact.map_or("–".to_owned(), |t| format!("{t:.3}"));
    println!(
        "| {label} | {sensor} | {:.4} | {:.3} | {impact} | {peak} |",
        m.fluctuation, m.plateau
    );
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let (_, experiment) = read_csv(&root.join("tests/data/lobovsky_2014_H300_pressure_event5.csv"));
    let scale = (GRAVITY / HEIGHT).sqrt();
    let times: Vec<f64> = column(&experiment, 0).iter().map(|t| t / scale).collect();
    let rho_g_h = DENSITY * GRAVITY * HEIGHT;
    println!("| run | sensor | fluctuation / ρgH | plateau / ρgH | impact T | first peak / ρgH |");
    println!("|---|---|---|---|---|---|");
    // Experiment columns: T, sensor 1, 2, 2L, 3, 4.
    for (sensor, k) in [
        ("sensor1", 1),
        ("sensor2", 2),
        ("sensor3", 4),
        ("sensor4", 5),
    ] {
        let p: Vec<f64> = column(&experiment, k).iter().map(|v| v * rho_g_h).collect();
        print(
            "experiment",
            sensor,
            &SensorMeasures::of(&times, &p, DENSITY, GRAVITY, HEIGHT),
        );
    }
    for argument in std::env::args().skip(1) {
        let (label, path) = argument.split_once('=').unwrap_or(("run", &argument));
        let (header, rows) = read_csv(Path::new(path));
        let t = column(&rows, 0);
        for (k, name) in header.iter().enumerate().skip(2) {
            let m = SensorMeasures::of(&t, &column(&rows, k), DENSITY, GRAVITY, HEIGHT);
            print(label, name.trim_end_matches("_Pa"), &m);
        }
    }
}
