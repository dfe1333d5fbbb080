//! One point of the scaling study: the thesis dam break (`cases/dam_break_2d.toml`) at a given
//! spacing with Δt scaled with the spacing (fixed Courant number, Δt = 0.1 s/m · l0), run to
//! `start` seconds (a developed flow, not the first steps from rest), then `steps` steps timed.
//! Prints one line: spacing, N, ms per step, CG iterations per step, peak RSS, and on stderr the
//! milliseconds per step of each stage over the timed steps. Driven by
//! `benches/scaling.sh`, which runs each spacing in its own process so the peak memory is its own.
//!
//! `cargo run --release --example scaling -- SPACING [START_S] [STEPS] [THREADS] [KEY=VALUE]...`
//!
//! Each `KEY=VALUE` sets a case-file key as `mps run --set` does, e.g. `scheme.preset="legacy"`.

use mps_core::case::{parse_override, Case};
use mps_core::scheme::Stage;
use mps_core::Simulation;
use std::path::PathBuf;
use std::time::Instant;

fn peak_rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let spacing: f64 = args
        .get(1)
        .expect("usage: scaling SPACING [START_S] [STEPS] [THREADS] [KEY=VALUE]...")
        .parse()
        .expect("spacing");
    let start: f64 = args.get(2).map_or(0.1, |s| s.parse().expect("start time"));
    let steps: u64 = args.get(3).map_or(20, |s| s.parse().expect("steps"));
    let threads: usize = args.get(4).map_or(0, |s| s.parse().expect("threads"));
    // The source tree's case, or the working directory's where the binary was carried elsewhere
    // (`benches/device.sh`).
    let built_in = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../cases/dam_break_2d.toml");
    let path = if built_in.exists() {
        built_in
    } else {
        PathBuf::from("cases/dam_break_2d.toml")
    };
    let step = format!("time.step={{ kind = \"fixed\", dt = {:e} }}", 0.1 * spacing);
    let given = args.iter().skip(5).cloned();
    let overrides = [format!("spacing={spacing:e}"), step, "time.end=10.0".into()]
        .into_iter()
        .chain(given)
        .collect::<Vec<_>>();
    let overrides = overrides
        .iter()
        .map(|o| parse_override(o))
        .collect::<Result<Vec<_>, _>>()
        .and_then(|o| Case::from_path_with(&path, &o));
    let case = overrides.unwrap_or_else(|e| panic!("{e}"));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut sim = Simulation::<2>::from_case(&case);
        while sim.time() < start - 1e-12 {
            sim.step().unwrap_or_else(|e| panic!("{e}"));
        }
        let (before, profile_before) = (sim.statistics(), *sim.profile());
        let clock = Instant::now();
        for _ in 0..steps {
            sim.step().unwrap_or_else(|e| panic!("{e}"));
        }
        let seconds = clock.elapsed().as_secs_f64();
        let iterations =
            (sim.statistics().total_iterations - before.total_iterations) as f64 / steps as f64;
        let stages: Vec<String> = Stage::ALL
            .iter()
            .map(|&stage| {
                let ms = 1e3 * (sim.profile().seconds(stage) - profile_before.seconds(stage));
                format!("{} {:.2}", stage.name(), ms / steps as f64)
            })
            .collect();
        eprintln!(
            "spacing {spacing}: ms per step by stage: {}",
            stages.join(", ")
        );
        println!(
            "spacing {spacing} N {} ms_per_step {:.3} cg_per_step {:.1} peak_kib {} threads {}",
            sim.particles().len(),
            1e3 * seconds / steps as f64,
            iterations,
            peak_rss_kib(),
            rayon::current_num_threads()
        );
    });
}
