//! Running and checking cases.

use crate::progress::Progress;
use anyhow::Context;
use mps_core::case::Case;
use mps_core::io::FrameWriter;
use mps_core::pressure::Solver;
use mps_core::scheme::{Stage, StageProfile};
use mps_core::{with_simulation, DynSimulation, ParticleKind, Simulation};
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of a run besides the case file.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Output folder overriding the case's.
    pub output: Option<PathBuf>,
    /// Stop after this many steps.
    pub max_steps: Option<u64>,
    /// Show progress on stderr.
    pub progress: bool,
}

/// What a finished run reports.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// Wall-clock time of the run \[s\] (output included).
    pub wall_time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached \[s\].
    pub time: f64,
    /// Whether the pressure equation was solved by CG (`false`: the direct solver, no iterations).
    pub iterative: bool,
    /// Mean CG iterations per step.
    pub mean_iterations: f64,
    /// Largest CG iteration count.
    pub max_iterations: usize,
    /// Fluid particles that left the domain.
    pub ghosts: usize,
    /// Frames written.
    pub frames: usize,
    /// The `.pvd` series.
    pub series: PathBuf,
    /// Peak resident memory of the process \[bytes\], where the OS reports it.
    pub peak_memory: Option<u64>,
    /// Wall time per stage of the step.
    pub profile: StageProfile,
    /// Wall time spent writing frames \[s\].
    pub output_time: f64,
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "finished: t = {:.6} s after {} steps in {:.3} s wall",
            self.time, self.steps, self.wall_time
        )?;
        if self.iterative {
            writeln!(
                f,
                "  CG iterations per step: mean {:.2}, max {}",
                self.mean_iterations, self.max_iterations
            )?;
        } else {
            writeln!(f, "  pressure solve: sparse Cholesky (direct)")?;
        }
        writeln!(
            f,
            "  ghosts (fluid particles that left the domain): {}",
            self.ghosts
        )?;
        let parts: Vec<(&str, f64)> = Stage::ALL
            .iter()
            .map(|&s| (s.name(), self.profile.seconds(s)))
            .chain([("output", self.output_time)])
            .collect();
        let total = parts
            .iter()
            .map(|p| p.1)
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let stages: Vec<String> = parts
            .iter()
            .map(|&(name, seconds)| {
                format!("{name} {seconds:.3} s ({:.0} %)", 100.0 * seconds / total)
            })
            .collect();
        writeln!(f, "  stages: {}", stages.join(", "))?;
        if let Some(bytes) = self.peak_memory {
            writeln!(
                f,
                "  peak memory: {:.1} MiB",
                bytes as f64 / (1024.0 * 1024.0)
            )?;
        }
        write!(
            f,
            "  output: {} frames, series {}",
            self.frames,
            self.series.display()
        )
    }
}

/// Peak resident set size from `/proc/self/status` (Linux), in bytes.
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Runs `case_path` to its end time (or `max_steps`), writing frames every `output.interval` steps
/// plus the initial and final states. A failing step stops the run with an error; frames already
/// written and the `.pvd` listing them stay valid.
pub fn run(case_path: &Path, options: &RunOptions) -> anyhow::Result<RunSummary> {
    let case = Case::from_path(case_path)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    pool.install(|| {
        let mut simulation = DynSimulation::from_case(&case);
        with_simulation!(&mut simulation, sim => run_simulation(sim, &case, options))
    })
}

fn run_simulation<const D: usize>(
    sim: &mut Simulation<D>,
    case: &Case,
    options: &RunOptions,
) -> anyhow::Result<RunSummary> {
    let start = Instant::now();
    let folder = options
        .output
        .clone()
        .unwrap_or_else(|| case.output_folder.clone());
    let mut writer = FrameWriter::create(&folder, &case.name, &case.output_fields)?;
    let mut output_time = 0.0;
    let mut write = |writer: &mut FrameWriter, sim: &Simulation<D>| {
        let clock = Instant::now();
        let written = writer.write(&sim.particles, sim.time);
        output_time += clock.elapsed().as_secs_f64();
        written
    };
    write(&mut writer, sim)?;
    let iterative = matches!(sim.parameters.solver, Solver::ConjugateGradient { .. });
    let mut progress = Progress::new(case.end_time, iterative, options.progress);
    let max_steps = options.max_steps.unwrap_or(u64::MAX);
    let mut last_frame_step = 0;
    while !sim.finished() && sim.statistics.steps < max_steps {
        let report = sim.step().inspect_err(|_| progress.finish())?;
        let step = sim.statistics.steps;
        progress.update(sim.time, step, report.solve.iterations);
        if step % case.output_interval == 0 {
            write(&mut writer, sim)?;
            last_frame_step = step;
        }
    }
    if last_frame_step != sim.statistics.steps {
        write(&mut writer, sim)?;
    }
    progress.finish();
    Ok(RunSummary {
        wall_time: start.elapsed().as_secs_f64(),
        steps: sim.statistics.steps,
        time: sim.time,
        iterative,
        mean_iterations: sim.statistics.mean_iterations(),
        max_iterations: sim.statistics.max_iterations,
        ghosts: sim.statistics.ghosts,
        frames: writer.frames(),
        // Absolute and without `..` (the case's folder joined with a relative output folder).
        series: std::fs::canonicalize(writer.series_path())
            .unwrap_or_else(|_| writer.series_path()),
        peak_memory: peak_memory(),
        profile: sim.profile,
        output_time,
    })
}

/// Validates `case_path` and describes the resolved case: parameters and particle counts by kind.
pub fn check(case_path: &Path) -> anyhow::Result<String> {
    let case = Case::from_path(case_path)?;
    let simulation = DynSimulation::from_case(&case);
    Ok(with_simulation!(&simulation, sim => describe(&case, sim)))
}

/// `x` to 12 decimals with trailing zeros dropped: lengths derived from `l0` print as the user
/// would write them (`0.031`, not `0.031000000000000003`).
fn short(x: f64) -> String {
    let text = format!("{x:.12}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" => "0".to_owned(),
        t => t.to_owned(),
    }
}

/// [`short`] for each component, as `[a, b]`.
fn shorts(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|&x| short(x)).collect();
    format!("[{}]", parts.join(", "))
}

fn describe<const D: usize>(case: &Case, sim: &Simulation<D>) -> String {
    use std::fmt::Write;
    let p = &sim.parameters;
    let s = &sim.particles;
    let mut t = String::new();
    let _ = writeln!(t, "case {}: valid", case.name);
    let _ = writeln!(
        t,
        "  dimension {}, spacing {} m, preset {:?}",
        case.dimension, case.spacing, case.preset
    );
    let _ = writeln!(
        t,
        "  particles: {} fluid, {} wall, {} dummy wall ({} total)",
        s.count(ParticleKind::Fluid),
        s.count(ParticleKind::Wall),
        s.count(ParticleKind::DummyWall),
        s.len()
    );
    let _ = writeln!(
        t,
        "  density {} kg/m³, kinematic viscosity {} m²/s, gravity {:?} m/s²",
        p.density,
        p.viscosity,
        p.gravity.as_slice()
    );
    let _ = writeln!(t, "  weight {:?}", p.number_density.weight);
    let _ = writeln!(
        t,
        "  radii: number density {} m, gradient {} m, Laplacian {} m",
        short(p.number_density.radius),
        short(p.gradient.radius),
        short(p.laplacian.radius)
    );
    let r = p.reference;
    let _ = writeln!(
        t,
        "  n0: number density {:.10}, gradient {:.10}, Laplacian {:.10}; lambda {:.10e} m² ({:.10} l0²)",
        r.n0_density,
        r.n0_gradient,
        r.n0_laplacian,
        r.lambda,
        r.lambda / (p.spacing * p.spacing)
    );
    let _ = writeln!(
        t,
        "  collision: distance {} m, restitution {}",
        p.collision.distance, p.collision.restitution
    );
    let _ = writeln!(
        t,
        "  surface threshold {}, compressibility {:e} 1/Pa, source {:?}",
        p.surface_threshold, p.compressibility, p.source
    );
    let _ = writeln!(
        t,
        "  pressure gradient {:?} (variational K = {:.10})",
        p.pressure_gradient, r.variational
    );
    let _ = writeln!(t, "  solver {:?}", p.solver);
    let _ = writeln!(t, "  time step {:?}, end {} s", sim.time_step, sim.end_time);
    let _ = writeln!(
        t,
        "  domain min {} max {} m",
        shorts(sim.domain.min.as_slice()),
        shorts(sim.domain.max.as_slice())
    );
    let _ = writeln!(
        t,
        "  output: every {} steps to {}, fields {:?}",
        case.output_interval,
        case.output_folder.display(),
        case.output_fields
    );
    t
}
