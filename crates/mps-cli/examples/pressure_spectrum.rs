//! Where the fluctuation of a dam break's wall pressure lies in frequency: for every pressure
//! column of the probe CSV files a run writes (`<name>_pressure.csv`), the Lobovsky measures of
//! `mps_core::signal::SensorMeasures` (fluctuation and plateau over `T = t·sqrt(g/H) ∈ [3.5, 5.5]`,
//! in `ρgH`) and the shares of the fluctuation's variance in the bands below 30 Hz, 30–100 Hz,
//! 100–200 Hz and above 200 Hz (`mps_core::signal::band_shares` of the 1 ms bins minus their
//! 11-bin mean, the measure's own residuals).
//!
//! `cargo run --release --example pressure_spectrum -- [--height H] FILE.csv [FILE.csv …]`
//!
//! `H` is the column height \[m\] (default 0.3, Lobovsky et al.'s); ρ = 1000 kg/m³, g = 9.81 m/s².

use mps_core::signal::{band_shares, fluctuation_residuals, SensorMeasures, SENSOR_WINDOW};

const BANDS: [(f64, f64); 4] = [
    (0.0, 30.0),
    (30.0, 100.0),
    (100.0, 200.0),
    (200.0, f64::INFINITY),
];
const WIDTH: f64 = 1e-3;
const DENSITY: f64 = 1000.0;
const GRAVITY: f64 = 9.81;

/// The header and the rows of a probe CSV file (comment lines `#` skipped; NaN parses).
fn read_csv(path: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty());
    let header = lines.next().unwrap_or_else(|| panic!("{path}: no header"));
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| {
                    v.trim()
                        .parse()
                        .unwrap_or_else(|e| panic!("{path}: {v}: {e}"))
                })
                .collect()
        })
        .collect();
    (header.split(',').map(str::to_owned).collect(), rows)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (height, files) = match args.first().map(String::as_str) {
        Some("--height") => (args[1].parse().expect("--height H"), &args[2..]),
        _ => (0.3, &args[..]),
    };
    let scale = (GRAVITY / height).sqrt();
    let window = (SENSOR_WINDOW.0 / scale, SENSOR_WINDOW.1 / scale);
    println!("| file | probe | fluctuation / ρgH | plateau / ρgH | < 30 Hz | 30–100 Hz | 100–200 Hz | ≥ 200 Hz |");
    println!("|---|---|---|---|---|---|---|---|");
    for file in files {
        let (header, rows) = read_csv(file);
        let time = header
            .iter()
            .position(|h| h == "time_s")
            .expect("a time_s column");
        let times: Vec<f64> = rows.iter().map(|r| r[time]).collect();
        for (c, name) in header
            .iter()
            .enumerate()
            .filter(|(_, h)| h.ends_with("_Pa"))
        {
            let p: Vec<f64> = rows.iter().map(|r| r[c]).collect();
            let m = SensorMeasures::of(&times, &p, DENSITY, GRAVITY, height);
            let residuals = fluctuation_residuals(&times, &p, WIDTH, window);
            let shares = band_shares(&residuals, WIDTH, &BANDS);
            println!(
                "| {file} | {} | {:.3} | {:.3} | {} |",
                name.trim_end_matches("_Pa"),
                m.fluctuation,
                m.plateau,
                shares
                    .iter()
                    .map(|s| format!("{:.0} %", 100.0 * s))
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
        }
    }
}
