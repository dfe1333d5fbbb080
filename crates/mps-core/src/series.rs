//! The CSV time series of a run, one file per kind, each with `#` lines stating what it holds and
//! its units, then a header row, then a row at the start and every `probes.interval` steps:
//!
//! - `<case>_pressure.csv`: the pressure probes ([`crate::probes::probe_readings`]) \[Pa\];
//! - `<case>_gauges.csv`: the wave gauges ([`crate::probes::gauge_readings`]) \[m\];
//! - `<case>_forces.csv`: the force probes ([`crate::forces::force_readings`]), a column per
//!   component \[N; N per metre of depth in 2D\];
//! - `<case>_diagnostics.csv`: the step's Δt, the flow measures of the first tank
//!   ([`crate::measures::FlowMeasures`]), ghosts, the CG iterations and residual, and the step's
//!   wall time (the one column that differs between two runs of the same case).
//!
//! Each row is flushed as it is written, so a killed run keeps every complete row; a continued
//! run cuts a file back to its length at the checkpoint ([`SeriesOutput::resume`]).

use crate::case::{Case, Tank};
use crate::error::RunError;
use crate::forces::{force_readings, units, ForceProbe};
use crate::measures::FlowMeasures;
use crate::probes::{gauge_readings, probe_readings, PressureProbe, WaveGauge};
use crate::run::{Observer, StopReason};
use crate::scheme::{Stage, StepReport};
use crate::simulation::Simulation;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What a series records.
#[derive(Clone, Debug, PartialEq)]
pub enum SeriesKind {
    /// Pressure probes.
    Pressure(Vec<PressureProbe>),
    /// Wave gauges.
    Gauges(Vec<WaveGauge>),
    /// Force probes, in a case of `dimension` dimensions.
    Forces {
        /// The probes.
        probes: Vec<ForceProbe>,
        /// The case's dimension (the components per probe).
        dimension: usize,
    },
    /// The run's diagnostics, measured against the first tank.
    Diagnostics(Option<Tank>),
}

impl SeriesKind {
    /// The series `case` asks for.
    pub fn of_case(case: &Case) -> Vec<SeriesKind> {
        let mut kinds = Vec::new();
        if !case.probes.is_empty() {
            kinds.push(SeriesKind::Pressure(case.probes.clone()));
        }
        if !case.gauges.is_empty() {
            kinds.push(SeriesKind::Gauges(case.gauges.clone()));
        }
        if !case.forces.is_empty() {
            kinds.push(SeriesKind::Forces {
                probes: case.forces.clone(),
                dimension: case.dimension(),
            });
        }
        if case.diagnostics {
            kinds.push(SeriesKind::Diagnostics(case.tanks.first().cloned()));
        }
        kinds
    }

    /// The file's suffix: `pressure`, `gauges`, `forces`, `diagnostics`.
    pub fn suffix(&self) -> &'static str {
        match self {
            SeriesKind::Pressure(_) => "pressure",
            SeriesKind::Gauges(_) => "gauges",
            SeriesKind::Forces { .. } => "forces",
            SeriesKind::Diagnostics(_) => "diagnostics",
        }
    }

    fn header(&self) -> String {
        let mut h = String::new();
        let columns: Vec<String> = match self {
            SeriesKind::Pressure(probes) => {
                h.push_str("# pressure probes [Pa]: Σ w p / Σ w over fluid and wall particles within 2.1 l0 (bounded weight); NaN: none in range\n");
                for p in probes {
                    h.push_str(&format!("# {} at {:?} m\n", p.name, p.point));
                }
                probes.iter().map(|p| format!("{}_Pa", p.name)).collect()
            }
            SeriesKind::Gauges(gauges) => {
                h.push_str("# wave gauges [m]: surface = the highest fluid particle of the bulk (a body of water touching a wall) within l0 of the line, plus l0/2, above the floor face (NaN: dry); wetted_length = the fluid volume per unit area at the line, each particle's spread by the linear weight over l0 along each horizontal axis (0: dry)\n");
                for g in gauges {
                    let z = g.z.map(|z| format!(", z = {z} m")).unwrap_or_default();
                    h.push_str(&format!(
                        "# {} at x = {} m{z}, reading {}\n",
                        g.name,
                        g.x,
                        g.reading.name()
                    ));
                }
                gauges.iter().map(|g| format!("{}_m", g.name)).collect()
            }
            SeriesKind::Forces { probes, dimension } => {
                let (unit, per, area) = units(*dimension);
                h.push_str(&format!(
                    "# force probes [{per}]: the force of the pressure on a solid, F = -A Σ p n over its wetted face elements (A = l0^(D-1), n the normal into the fluid, p the pressure probe at the element's centre; an element with no particle in range adds nothing)\n"
                ));
                for p in probes {
                    h.push_str(&format!(
                        "# {} on {}: {} face elements, {} {area} wetted\n",
                        p.name,
                        p.solid,
                        p.elements.len(),
                        p.wetted_area()
                    ));
                }
                probes
                    .iter()
                    .flat_map(|p| {
                        ["x", "y", "z"][..*dimension]
                            .iter()
                            .map(move |axis| format!("{}_F{axis}_{unit}", p.name))
                    })
                    .collect()
            }
            SeriesKind::Diagnostics(_) => {
                h.push_str("# diagnostics: front and column height [m] from the first tank's lower-x wall face and floor; energies [J] (per metre of depth in 2D); density error |n* - n0|/n0 over inner fluid; floor pressure noise [Pa]: the particle-to-particle noise of the two fluid rows above the floor (each particle's pressure less the linear fit of its bottom-row neighbours' within 2.1 l0, root mean square); the shares of the fluid flagged free surface, and at p = 0, though fluid surrounds them (a fluid particle within 2.1 l0 in every open quadrant or octant); CG of the step (0 at the start); step wall time [s]\n");
                [
                    "dt_s",
                    "front_m",
                    "column_height_m",
                    "kinetic_energy_J",
                    "mechanical_energy_J",
                    "max_speed_m_s",
                    "density_error_mean",
                    "density_error_max",
                    "floor_pressure_noise_Pa",
                    "enclosed_surface_fraction",
                    "enclosed_zero_pressure_fraction",
                    "ghosts",
                    "cg_iterations",
                    "cg_residual",
                    "step_wall_s",
                ]
                .map(String::from)
                .to_vec()
            }
        };
        h.push_str("time_s,step");
        for c in columns {
            h.push(',');
            h.push_str(&c);
        }
        h.push('\n');
        h
    }
}

/// One series file of a run, as an [`Observer`].
#[derive(Debug)]
pub struct SeriesOutput {
    kind: SeriesKind,
    interval: u64,
    spacing: f64,
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    bytes: u64,
    resumed: bool,
    stage_seconds: f64,
}

fn stage_seconds<const D: usize>(sim: &Simulation<D>) -> f64 {
    Stage::ALL.iter().map(|&s| sim.profile().seconds(s)).sum()
}

impl SeriesOutput {
    /// The file name of series `kind` of case `name`.
    pub fn file_name(name: &str, kind: &SeriesKind) -> String {
        format!("{name}_{}.csv", kind.suffix())
    }

    /// Creates the file in `folder` (replacing one of the same name) and writes its header.
    pub fn create(folder: &Path, case: &Case, kind: SeriesKind) -> Result<Self, RunError> {
        let path = folder.join(Self::file_name(&case.name, &kind));
        let io = |cause| RunError::Output {
            path: path.clone(),
            cause,
        };
        let mut file = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
        let header = kind.header();
        file.write_all(header.as_bytes()).map_err(io)?;
        file.flush().map_err(io)?;
        Ok(SeriesOutput::open(
            case,
            kind,
            path,
            file,
            header.len() as u64,
            false,
        ))
    }

    /// Continues the file of a checkpointed run: cut back to its first `bytes` bytes (its length
    /// at the checkpoint), rows appended; no row for the starting state.
    pub fn resume(
        folder: &Path,
        case: &Case,
        kind: SeriesKind,
        bytes: u64,
    ) -> Result<Self, RunError> {
        let path = folder.join(Self::file_name(&case.name, &kind));
        let io = |cause| RunError::Output {
            path: path.clone(),
            cause,
        };
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(io)?;
        let length = file.metadata().map_err(io)?.len();
        if length < bytes {
            return Err(RunError::Checkpoint {
                path: path.clone(),
                reason: format!(
                    "the file has {length} bytes, fewer than the {bytes} it had at the checkpoint"
                ),
            });
        }
        file.set_len(bytes).map_err(io)?;
        let file = std::io::BufWriter::new(file);
        Ok(SeriesOutput::open(case, kind, path, file, bytes, true))
    }

    fn open(
        case: &Case,
        kind: SeriesKind,
        path: PathBuf,
        file: std::io::BufWriter<std::fs::File>,
        bytes: u64,
        resumed: bool,
    ) -> Self {
        SeriesOutput {
            interval: case.probe_interval.max(1),
            spacing: case.spacing,
            kind,
            path,
            file,
            bytes,
            resumed,
            stage_seconds: 0.0,
        }
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file's name.
    pub fn name(&self) -> String {
        self.path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    /// Bytes written to the file (all flushed).
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    fn values<const D: usize>(
        &self,
        sim: &Simulation<D>,
        report: Option<&StepReport>,
        wall: f64,
    ) -> Vec<f64> {
        let s = sim.particles();
        match &self.kind {
            SeriesKind::Pressure(probes) => probe_readings(s, probes, self.spacing),
            SeriesKind::Gauges(gauges) => gauge_readings(s, gauges, self.spacing),
            SeriesKind::Forces { probes, .. } => force_readings(s, probes, self.spacing),
            SeriesKind::Diagnostics(tank) => {
                let m = FlowMeasures::of(sim, tank.as_ref());
                let r = report.copied().unwrap_or_default();
                vec![
                    r.dt,
                    m.front,
                    m.column_height,
                    m.kinetic_energy,
                    m.mechanical_energy,
                    m.max_speed,
                    m.density_error.mean,
                    m.density_error.max,
                    m.floor_pressure_noise,
                    m.enclosed_surface,
                    m.enclosed_zero_pressure,
                    sim.statistics().ghosts as f64,
                    r.solve.iterations as f64,
                    r.solve.relative_residual,
                    wall,
                ]
            }
        }
    }

    fn row<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        report: Option<&StepReport>,
        wall: f64,
    ) -> Result<(), RunError> {
        let mut line = format!("{:e},{}", sim.time(), sim.step_count());
        for v in self.values(sim, report, wall) {
            line.push_str(&format!(",{v:e}"));
        }
        line.push('\n');
        let path = &self.path;
        let io = |cause| RunError::Output {
            path: path.clone(),
            cause,
        };
        self.file.write_all(line.as_bytes()).map_err(io)?;
        self.file.flush().map_err(io)?;
        self.bytes += line.len() as u64;
        Ok(())
    }
}

impl<const D: usize> Observer<D> for SeriesOutput {
    fn start(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        self.stage_seconds = stage_seconds(sim);
        if self.resumed {
            return Ok(());
        }
        self.row(sim, None, 0.0)
    }

    fn after_step(&mut self, sim: &Simulation<D>, report: &StepReport) -> Result<(), RunError> {
        let total = stage_seconds(sim);
        let wall = total - self.stage_seconds;
        self.stage_seconds = total;
        if sim.step_count().is_multiple_of(self.interval) {
            self.row(sim, Some(report), wall)?;
        }
        Ok(())
    }

    fn finish(&mut self, _sim: &Simulation<D>, _reason: StopReason) -> Result<(), RunError> {
        self.file.flush().map_err(|cause| RunError::Output {
            path: self.path.clone(),
            cause,
        })
    }
}
