//! Running and checking cases.

use crate::progress::Progress;
use mps_core::case::geometry::FluidShape;
use mps_core::case::{short, Case};
use mps_core::io::{CaseOutput, RunRecord};
use mps_core::pressure::Solver;
use mps_core::run::{RunControl, StopReason};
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
    /// Run past the runaway guard.
    pub keep_going: bool,
    /// Remove a previous run's files from the output folder instead of refusing it.
    pub overwrite: bool,
    /// Continue the run in the output folder from its newest checkpoint.
    pub restart: bool,
    /// `KEY=VALUE` settings of case-file keys, applied before the case is validated.
    pub set: Vec<String>,
    /// Stop between two steps once set (the CLI's signal handlers set it).
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// What a run that ended without error reports.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// Why it ended.
    pub reason: StopReason,
    /// Wall-clock time of the run \[s\] (output included).
    pub wall_time: f64,
    /// Steps taken, those before a restart's checkpoint included.
    pub steps: u64,
    /// Steps taken by this run (after the checkpoint it continued from, if any).
    pub steps_this_run: u64,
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
    /// The series files (`.pvd`, `.h5part`), one per frame format.
    pub series: Vec<PathBuf>,
    /// Peak resident memory of the process \[bytes\], where the OS reports it.
    pub peak_memory: Option<u64>,
    /// Wall time per stage of the step.
    pub profile: StageProfile,
    /// Wall time spent writing frames \[s\].
    pub output_time: f64,
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let before = self.steps - self.steps_this_run;
        let continued = match (before, self.steps_this_run, self.reason) {
            (0, _, _) => String::new(),
            (_, 0, StopReason::Finished) => {
                format!(" (none in this run: its checkpoint at step {before} had already reached the end time)")
            }
            (_, now, _) => format!(" ({now} in this run, continued from step {before})"),
        };
        writeln!(
            f,
            "{}: t = {:.6} s after {} steps{continued} in {:.3} s wall",
            self.reason.name(),
            self.time,
            self.steps,
            self.wall_time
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
        let this_run = if before > 0 { " of this run" } else { "" };
        writeln!(f, "  stages{this_run}: {}", stages.join(", "))?;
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
            (self.series.iter())
                .map(|s| s.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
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

/// Runs `case_path` to its end time (or `max_steps`) with the core's run loop, writing frames every
/// `output.interval` steps plus the initial and final states, and checkpoints; with
/// `options.restart` it continues the run in the output folder from its newest checkpoint. A
/// failing step or a tripped runaway guard stops the run with an error naming the diagnostic
/// frame; frames already written and the `.pvd` listing them stay valid.
pub fn run(case_path: &Path, options: &RunOptions) -> anyhow::Result<RunSummary> {
    let start = Instant::now();
    let case = read_case(case_path, &options.set)?;
    let pool = mps_core::run::thread_pool(options.threads)?;
    let folder = options
        .output
        .clone()
        .unwrap_or_else(|| case.output_folder().to_path_buf());
    pool.install(|| {
        let (mut simulation, mut output) = if options.restart {
            let (output, checkpoint) = CaseOutput::resume(&case, &folder)?;
            (DynSimulation::resume(&case, &checkpoint)?, output)
        } else {
            let output = CaseOutput::create(&case, &folder, options.overwrite)?;
            (DynSimulation::from_case(&case), output)
        };
        with_simulation!(&mut simulation, sim => run_simulation(sim, &case, &folder, &mut output, options, start))
    })
}

fn run_simulation<const D: usize>(
    sim: &mut Simulation<D>,
    case: &Case,
    folder: &Path,
    output: &mut CaseOutput,
    options: &RunOptions,
    start: Instant,
) -> anyhow::Result<RunSummary> {
    let iterative = matches!(sim.parameters().solver, Solver::ConjugateGradient { .. });
    let mut progress = Progress::new(case.end_time(), iterative, options.progress);
    let control = RunControl {
        max_steps: options.max_steps,
        keep_going: options.keep_going,
        stop: options.stop.as_deref(),
        ..Default::default()
    };
    for warning in sim.warnings(case) {
        eprintln!("warning: {warning}");
    }
    let first_step = sim.step_count();
    let mut observers = output.observers::<D>();
    observers.push(&mut progress);
    let outcome = mps_core::run::run(sim, &mut observers, &control);
    let frames = &output.frames;
    let wall_time = start.elapsed().as_secs_f64();
    let record = match &outcome {
        Ok(reason) => RunRecord::of(
            case,
            sim,
            first_step,
            reason.name(),
            reason.describe(),
            wall_time,
        ),
        Err(error) => RunRecord::of(
            case,
            sim,
            first_step,
            "failed",
            &error.to_string(),
            wall_time,
        ),
    };
    record.write(folder, case.name())?;
    let reason = match outcome {
        Ok(reason) => reason,
        Err(error) => {
            let written = frames.writer();
            let diagnostic = frames
                .diagnostic()
                .map(|p| format!("; the failing state is in {}", p.display()))
                .unwrap_or_default();
            return Err(anyhow::anyhow!(
                "{error}\nthe run failed{diagnostic}; the {} frames before it are listed in {}",
                written.frames(),
                written.series_path().display()
            ));
        }
    };
    let writer = frames.writer();
    let statistics = sim.statistics();
    Ok(RunSummary {
        reason,
        wall_time: start.elapsed().as_secs_f64(),
        steps: statistics.steps,
        steps_this_run: sim.step_count() - first_step,
        time: sim.time(),
        iterative,
        mean_iterations: statistics.mean_iterations(),
        max_iterations: statistics.max_iterations,
        ghosts: statistics.ghosts,
        frames: writer.frames(),
        // Absolute and without `..` (the case's folder joined with a relative output folder).
        series: (case.output_formats().iter())
            .map(|&f| {
                let path = writer.series_path_of(f);
                std::fs::canonicalize(&path).unwrap_or(path)
            })
            .collect(),
        peak_memory: peak_memory(),
        profile: *sim.profile(),
        output_time: frames.seconds() + output.checkpoint_seconds(),
    })
}

/// The case at `case_path` with the `KEY=VALUE` settings applied.
fn read_case(case_path: &Path, set: &[String]) -> Result<Case, mps_core::CaseError> {
    let overrides = set
        .iter()
        .map(|s| mps_core::case::parse_override(s))
        .collect::<Result<Vec<_>, _>>()?;
    Case::from_path_with(case_path, &overrides)
}

/// Validates `case_path` (with the `KEY=VALUE` settings `set`) and describes the resolved case:
/// parameters and particle counts by kind.
pub fn check(case_path: &Path, set: &[String]) -> anyhow::Result<String> {
    let case = read_case(case_path, set)?;
    let simulation = DynSimulation::from_case(&case);
    Ok(with_simulation!(&simulation, sim => describe(&case, sim)))
}

/// `x` to three decimals, or to three significant digits in scientific notation when that would
/// show too few or too many digits.
fn three_decimals(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e4).contains(&x.abs()) {
        format!("{x:.2e}")
    } else {
        format!("{x:.3}")
    }
}

/// "every step" or "every N steps".
fn every(steps: u64) -> String {
    match steps {
        1 => "every step".to_owned(),
        n => format!("every {n} steps"),
    }
}

/// The names, comma-separated.
fn names<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names.collect::<Vec<_>>().join(", ")
}

/// [`short`] for each component, as `[a, b]`.
fn shorts(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|&x| short(x)).collect();
    format!("[{}]", parts.join(", "))
}

fn describe<const D: usize>(case: &Case, sim: &Simulation<D>) -> String {
    use std::fmt::Write;
    let p = sim.parameters();
    let s = sim.particles();
    let mut t = String::new();
    let _ = writeln!(t, "case {}: valid", case.name());
    let _ = writeln!(
        t,
        "  dimension {}, spacing {} m",
        case.dimension(),
        case.spacing()
    );
    let _ = writeln!(
        t,
        "  particles: {} fluid, {} wall, {} dummy wall ({} total)",
        s.count(ParticleKind::Fluid),
        s.count(ParticleKind::Wall),
        s.count(ParticleKind::DummyWall),
        s.len()
    );
    for (k, o) in case.obstacles().iter().enumerate() {
        let [wall, dummy] = o.counts::<D>(case.spacing());
        let _ = writeln!(
            t,
            "  obstacle {k}: {} to {} m, {wall} wall, {dummy} dummy wall",
            shorts(&o.min),
            shorts(&o.max)
        );
    }
    for (k, b) in case.fluid().iter().enumerate() {
        if b.shape == FluidShape::Box && b.velocity.is_none() {
            continue;
        }
        let mut line = format!(
            "  fluid {k}: {} in {} to {} m",
            b.shape.name(),
            shorts(&b.min),
            shorts(&b.max)
        );
        if let Some(v) = &b.velocity {
            let rows: Vec<String> = v.gradient.iter().map(|r| shorts(r)).collect();
            line += &format!(
                ", starting at u = {} m/s + [{}] 1/s · (x − centre)",
                shorts(&v.centre),
                rows.join(", ")
            );
        }
        let _ = writeln!(t, "{line}");
    }
    let _ = writeln!(
        t,
        "  memory estimate of a run: {:.1} MiB ({} bytes per particle)",
        s.len() as f64 * mps_core::case::BYTES_PER_PARTICLE[D - 2] / (1024.0 * 1024.0),
        mps_core::case::BYTES_PER_PARTICLE[D - 2]
    );
    let _ = writeln!(
        t,
        "  density {:?} kg/m³, kinematic viscosity {:?} m²/s, gravity {:?} m/s²",
        p.density,
        p.viscosity,
        p.gravity.as_slice()
    );
    let _ = writeln!(
        t,
        "  radii: number density {} m, gradient {} m, Laplacian {} m; collision distance {} m",
        short(p.number_density.radius),
        short(p.gradient.radius),
        short(p.laplacian.radius),
        short(p.collision.distance)
    );
    let r = p.reference;
    let _ = writeln!(
        t,
        "  n0: number density {:.10}, gradient {:.10}, Laplacian {:.10}; lambda {:.10e} m² ({:.10} l0²); variational K = {:.10}",
        r.n0_density,
        r.n0_gradient,
        r.n0_laplacian,
        r.lambda,
        r.lambda / (p.spacing * p.spacing),
        r.variational
    );
    let _ = writeln!(
        t,
        "  bulk viscosity time τ = {} s",
        short(p.bulk_viscosity_time)
    );
    let _ = writeln!(
        t,
        "  resolved tables (every key as a case file sets it; radii and distances in l0):"
    );
    for line in case.resolved_tables().lines() {
        let _ = writeln!(t, "    {line}");
    }
    let _ = match case.scheme().set_name() {
        Some(name) => writeln!(
            t,
            "  the scheme is the validation matrix's option set {name} (docs/validation.md §7)"
        ),
        None => writeln!(
            t,
            "  the scheme is none of the validation matrix's option sets (mps sets lists them)"
        ),
    };
    let speed = sim.free_fall_speed();
    if let Some(courant) = sim.time_step().courant_number(speed, p.spacing) {
        let _ = writeln!(
            t,
            "  Courant number u Δt/l0 = {} at the free-fall speed sqrt(2 g H₀ + U₀²) = {speed:.3} m/s",
            three_decimals(courant)
        );
    }
    if let Some(steps) = sim.time_step().fixed_step_count(case.end_time()) {
        let _ = writeln!(
            t,
            "  {steps} steps to time.end = {} s, {} frames",
            short(case.end_time()),
            mps_core::io::frame_count(steps, case.output_interval())
        );
    }
    for warning in sim.warnings(case) {
        let _ = writeln!(t, "  warning: {warning}");
    }
    let _ = writeln!(
        t,
        "  domain min {} max {} m",
        shorts(sim.domain().min.as_slice()),
        shorts(sim.domain().max.as_slice())
    );
    let _ = writeln!(
        t,
        "  output {} to {}, fields [{}]",
        every(case.output_interval()),
        case.output_folder().display(),
        names(case.output_fields().iter().map(|f| f.name()))
    );
    let _ = writeln!(
        t,
        "  formats [{}]",
        names(case.output_formats().iter().map(|f| f.name()))
    );
    if let Some(snapshots) = case.snapshots() {
        let (low, high) = snapshots
            .range
            .unwrap_or_else(|| mps_core::io::default_range(case, snapshots.color));
        let times: Vec<String> = snapshots.times.iter().map(|&x| short(x)).collect();
        let _ = writeln!(
            t,
            "  snapshots at {} s: {} from {} to {}, {}×{} px",
            times.join(", "),
            snapshots.color.label(),
            short(low),
            short(high),
            snapshots.size.0,
            snapshots.size.1
        );
    }
    if !case.probes().is_empty()
        || !case.gauges().is_empty()
        || !case.forces().is_empty()
        || case.diagnostics()
    {
        let _ = writeln!(
            t,
            "  probes {}: {} pressure, {} wave gauge, {} force, diagnostics {}",
            every(case.probe_interval()),
            case.probes().len(),
            case.gauges().len(),
            case.forces().len(),
            if case.diagnostics() { "on" } else { "off" }
        );
    }
    for p in case.probes() {
        let _ = writeln!(t, "    pressure {} at {} m", p.name, shorts(&p.point));
    }
    for g in case.gauges() {
        let z = g.z.map_or(String::new(), |z| format!(", z = {}", short(z)));
        let _ = writeln!(
            t,
            "    gauge {} at x = {}{z} m above the floor row at y = {} m, reading {}",
            g.name,
            short(g.x),
            short(g.floor),
            g.reading.name()
        );
    }
    for f in case.forces() {
        let (_, unit, area) = mps_core::forces::units(case.dimension());
        let _ = writeln!(
            t,
            "    force {} on {} [{unit}]: {} face elements, {} {area} wetted",
            f.name,
            f.solid,
            f.elements.len(),
            short(f.wetted_area())
        );
    }
    let _ = writeln!(
        t,
        "  checkpoints {} and when a run stops, the newest {} kept",
        every(case.checkpoint_interval()),
        case.checkpoint_keep()
    );
    let g = sim.guard();
    let _ = writeln!(
        t,
        "  guard: max speed {:.6} m/s, max ghosts {}, max n*/n0 {}",
        g.max_speed, g.max_ghosts, g.max_density_ratio
    );
    t
}
