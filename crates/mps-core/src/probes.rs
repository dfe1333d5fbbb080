//! Pressure probes: the pressure a sensor at a point reads, and their CSV time series.
//!
//! A probe at point `x` reads `Σ_j w_j p_j / Σ_j w_j` over fluid and wall particles (not dummies,
//! which carry no pressure) within `r_e = 2.1 l0` of `x`, with the bounded weight `w = r_e/r − 1`
//! for `r ≥ 0.5 l0` and `r_e/(0.5 l0) − 1` below (the book's weight without its singularity); NaN
//! when no such particle is within `r_e`. A wall sensor sits on the wall face, half a spacing in
//! front of the centres of the inner wall row, at its height above the floor face (`wall =` in a
//! case file's `[[probes.pressure]]`, `docs/case-file.md`).

use crate::error::RunError;
use crate::particles::{Particles, Vector};
use crate::run::{Observer, StopReason};
use crate::scheme::StepReport;
use crate::simulation::Simulation;
use crate::weight::WeightFunction;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The probe's effective radius in l0.
pub const PROBE_RADIUS: f64 = 2.1;
/// Below this distance (in l0) the probe's weight is constant.
pub const PROBE_MIN_DISTANCE: f64 = 0.5;

/// A named pressure probe at a point \[m\].
#[derive(Clone, Debug, PartialEq)]
pub struct PressureProbe {
    /// Column name in the CSV file.
    pub name: String,
    /// Where it reads \[m\] (one component per dimension).
    pub point: Vec<f64>,
}

/// The probe reading at `point` (see the module doc).
pub fn probe_pressure<const D: usize>(
    particles: &Particles<D>,
    point: &Vector<D>,
    spacing: f64,
) -> f64 {
    let radius = PROBE_RADIUS * spacing;
    let weight = WeightFunction::Bounded {
        min_distance: PROBE_MIN_DISTANCE * spacing,
    };
    let (mut weighted, mut total) = (0.0, 0.0);
    for i in 0..particles.len() {
        if !particles.kind[i].has_pressure() {
            continue;
        }
        let r = (particles.position[i] - point).norm();
        if r < radius {
            let w = weight.eval(r, radius);
            weighted += w * particles.pressure[i];
            total += w;
        }
    }
    if total > 0.0 {
        weighted / total
    } else {
        f64::NAN
    }
}

/// Writes `<folder>/<case>_pressure.csv`: a header naming every probe with its point and unit,
/// then `time, step` and one column per probe, every `interval` steps and at the start. Each row is
/// flushed as it is written, so a killed run keeps every complete row.
#[derive(Debug)]
pub struct ProbeOutput {
    probes: Vec<PressureProbe>,
    interval: u64,
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    spacing: f64,
    bytes: u64,
    resumed: bool,
}

impl ProbeOutput {
    /// Creates the CSV file (replacing one of the same name) and writes its header.
    pub fn create(
        folder: &Path,
        name: &str,
        probes: &[PressureProbe],
        interval: u64,
        spacing: f64,
    ) -> Result<Self, RunError> {
        let path = folder.join(format!("{name}_pressure.csv"));
        let io = |cause| RunError::Output {
            path: path.clone(),
            cause,
        };
        std::fs::create_dir_all(folder).map_err(io)?;
        let mut file = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
        let mut header = String::from("# pressure probes [Pa]: Σ w p / Σ w over fluid and wall particles within 2.1 l0 (bounded weight); NaN: none in range\n");
        for p in probes {
            header.push_str(&format!("# {} at {:?} m\n", p.name, p.point));
        }
        header.push_str("time_s,step");
        for p in probes {
            header.push_str(&format!(",{}_Pa", p.name));
        }
        header.push('\n');
        file.write_all(header.as_bytes()).map_err(io)?;
        file.flush().map_err(io)?;
        Ok(ProbeOutput {
            probes: probes.to_vec(),
            interval: interval.max(1),
            path,
            file,
            spacing,
            bytes: header.len() as u64,
            resumed: false,
        })
    }

    /// Continues the CSV file of a checkpointed run: it is cut back to its first `bytes` bytes
    /// (its length at the checkpoint) and rows are appended; no row for the starting state.
    pub fn resume(
        folder: &Path,
        name: &str,
        probes: &[PressureProbe],
        interval: u64,
        spacing: f64,
        bytes: u64,
    ) -> Result<Self, RunError> {
        let path = folder.join(format!("{name}_pressure.csv"));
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
                    "the probe file has {length} bytes, fewer than the {bytes} it had at the checkpoint"
                ),
            });
        }
        file.set_len(bytes).map_err(io)?;
        Ok(ProbeOutput {
            probes: probes.to_vec(),
            interval: interval.max(1),
            path,
            file: std::io::BufWriter::new(file),
            spacing,
            bytes,
            resumed: true,
        })
    }

    /// Bytes written to the CSV file (all flushed).
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The CSV path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn row<const D: usize>(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        let mut line = format!("{:e},{}", sim.time(), sim.step_count());
        for p in &self.probes {
            let point = Vector::<D>::from_fn(|d, _| p.point[d]);
            line.push_str(&format!(
                ",{:e}",
                probe_pressure(sim.particles(), &point, self.spacing)
            ));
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

impl<const D: usize> Observer<D> for ProbeOutput {
    fn start(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        if self.resumed {
            return Ok(());
        }
        self.row(sim)
    }

    fn after_step(&mut self, sim: &Simulation<D>, _report: &StepReport) -> Result<(), RunError> {
        if sim.step_count() % self.interval == 0 {
            self.row(sim)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleKind;

    fn row_2d(kinds: &[ParticleKind], pressure: &[f64]) -> Particles<2> {
        let position = (0..kinds.len())
            .map(|k| Vector::<2>::new(0.1 * k as f64, 0.0))
            .collect();
        let mut s = Particles::new(position, kinds.to_vec());
        s.pressure.copy_from_slice(pressure);
        s
    }

    #[test]
    fn probe_is_the_bounded_weight_average_over_fluid_and_wall() {
        use ParticleKind::*;
        let s = row_2d(
            &[Fluid, Wall, DummyWall, Fluid],
            &[100.0, 200.0, 1e9, 400.0],
        );
        let l0 = 0.1;
        // At x = 0.1: r = 0.1 (fluid 0), 0 (wall 1, weight held at 0.5 l0), 0.1 (dummy: ignored),
        // 0.2 (fluid 3).
        let p = probe_pressure(&s, &Vector::<2>::new(0.1, 0.0), l0);
        let re = 0.21;
        let (w0, w1, w3) = (re / 0.1 - 1.0, re / 0.05 - 1.0, re / 0.2 - 1.0);
        let want = (w0 * 100.0 + w1 * 200.0 + w3 * 400.0) / (w0 + w1 + w3);
        assert!((p - want).abs() < 1e-12 * want, "{p} against {want}");
        // Uniform pressure reads exactly; nothing in range reads NaN.
        let uniform = row_2d(&[Fluid, Wall], &[5.0, 5.0]);
        assert_eq!(
            probe_pressure(&uniform, &Vector::<2>::new(0.05, 0.01), l0),
            5.0
        );
        assert!(probe_pressure(&uniform, &Vector::<2>::new(5.0, 0.0), l0).is_nan());
    }

    #[test]
    fn probe_reads_a_linear_field_at_its_point_on_a_symmetric_lattice_3d() {
        let l0 = 0.1;
        let mut position = Vec::new();
        for i in -4..=4 {
            for j in -4..=4 {
                for k in -4..=4 {
                    position.push(Vector::<3>::new(i as f64, j as f64, k as f64) * l0);
                }
            }
        }
        let n = position.len();
        let mut s = Particles::new(position, vec![ParticleKind::Fluid; n]);
        for i in 0..n {
            s.pressure[i] = 1000.0 + 50.0 * s.position[i][1] / l0;
        }
        let p = probe_pressure(&s, &Vector::<3>::zeros(), l0);
        assert!((p - 1000.0).abs() < 1e-9, "{p}");
    }
}
