//! Case files: TOML ([`mod@file`]) → validated [`Case`] → [`crate::DynSimulation`].
//!
//! Every key, its unit and default: `docs/case-file.md`. Relative paths resolve against the case
//! file's folder.

pub mod file;
pub mod geometry;
mod overrides;
mod resolve;
mod scheme_options;
mod tables;

pub use file::{CaseFile, Field, FrameFormat, Preset};
pub use geometry::{FluidBlock, Obstacle, Tank};
pub use overrides::parse_override;
pub use resolve::{BYTES_PER_PARTICLE, MAX_RADIUS};
pub use scheme_options::SchemeOptions;

use crate::error::CaseError;
use crate::pressure::Solver;
use crate::time::TimeStepping;
use std::path::{Path, PathBuf};

/// A validated case, independent of the dimension until it becomes a [`crate::DynSimulation`] or
/// a [`crate::Simulation`].
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Name (the case file's stem).
    pub(crate) name: String,
    /// 2 or 3.
    pub(crate) dimension: usize,
    /// l0 \[m\].
    pub(crate) spacing: f64,
    /// ρ [kg/m³].
    pub(crate) density: f64,
    /// ν [m²/s].
    pub(crate) viscosity: f64,
    /// g [m/s²].
    pub(crate) gravity: Vec<f64>,
    /// Preset the scheme options came from.
    pub(crate) preset: Preset,
    /// Scheme options (radii as multiples of l0).
    pub(crate) scheme: SchemeOptions,
    /// Pressure solver.
    pub(crate) solver: Solver,
    /// Time-step control.
    pub(crate) time_step: TimeStepping,
    /// End time \[s\].
    pub(crate) end_time: f64,
    /// Tanks.
    pub(crate) tanks: Vec<Tank>,
    /// Obstacles inside the tanks.
    pub(crate) obstacles: Vec<Obstacle>,
    /// Fluid blocks.
    pub(crate) fluid: Vec<FluidBlock>,
    /// Explicit domain `(min, max)`, or `None` for the default around the particles.
    pub(crate) domain: Option<(Vec<f64>, Vec<f64>)>,
    /// Output folder.
    pub(crate) output_folder: PathBuf,
    /// Steps between frames.
    pub(crate) output_interval: u64,
    /// Fields written besides positions.
    pub(crate) output_fields: Vec<Field>,
    /// The file formats of the frames (each at most once).
    pub(crate) output_formats: Vec<FrameFormat>,
    /// Runaway-guard limits.
    pub(crate) guard: crate::run::GuardOptions,
    /// Pressure probes.
    pub(crate) probes: Vec<crate::probes::PressureProbe>,
    /// Wave gauges.
    pub(crate) gauges: Vec<crate::probes::WaveGauge>,
    /// Force probes.
    pub(crate) forces: Vec<crate::forces::ForceProbe>,
    /// Whether the diagnostics series is written.
    pub(crate) diagnostics: bool,
    /// Steps between rows of the probe, gauge and diagnostics series.
    pub(crate) probe_interval: u64,
    /// Steps between checkpoints (one is also written when a run stops).
    pub(crate) checkpoint_interval: u64,
    /// How many checkpoints are kept (the newest).
    pub(crate) checkpoint_keep: usize,
    /// The snapshots to draw, if any.
    pub(crate) snapshots: Option<crate::io::Snapshots>,
    /// The TOML text (for [`Case::replace`]).
    pub(crate) source: String,
    /// The folder relative paths resolve against.
    pub(crate) folder: PathBuf,
}

impl Case {
    /// Reads and validates a case file.
    pub fn from_path(path: &Path) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|cause| CaseError::Read {
            path: path.to_owned(),
            cause,
        })?;
        let folder = path.parent().unwrap_or(Path::new("."));
        Case::from_toml(&text, &case_name(path), folder).map_err(|e| named_file(e, path))
    }

    /// Parses and validates TOML text; `folder` anchors relative paths.
    pub fn from_toml(text: &str, name: &str, folder: &Path) -> Result<Case, CaseError> {
        let file: CaseFile = toml::from_str(text).map_err(|e| CaseError::Parse {
            path: PathBuf::from(name),
            message: e.to_string(),
        })?;
        let mut case = resolve::resolve(file, name, folder)?;
        let table: toml::Table = toml::from_str(text).map_err(|e| CaseError::Parse {
            path: PathBuf::from(name),
            message: e.to_string(),
        })?;
        if let Some((key, value, reason)) =
            tables::stray_option_key(&table, &case.scheme, case.preset)
        {
            return Err(CaseError::Invalid {
                key,
                value: shown(&value),
                reason,
            });
        }
        case.source = text.to_owned();
        case.folder = folder.to_owned();
        Ok(case)
    }

    /// Name (the case file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// 2 or 3.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// l0 \[m\].
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// ρ [kg/m³].
    pub fn density(&self) -> f64 {
        self.density
    }

    /// ν [m²/s].
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }

    /// g [m/s²].
    pub fn gravity(&self) -> &[f64] {
        &self.gravity
    }

    /// Preset the scheme options came from.
    pub fn preset(&self) -> Preset {
        self.preset
    }

    /// Scheme options (radii as multiples of l0).
    pub fn scheme(&self) -> SchemeOptions {
        self.scheme
    }

    /// Pressure solver.
    pub fn solver(&self) -> Solver {
        self.solver
    }

    /// Time-step control.
    pub fn time_step(&self) -> TimeStepping {
        self.time_step
    }

    /// End time \[s\].
    pub fn end_time(&self) -> f64 {
        self.end_time
    }

    /// The resolved `[scheme]`, `[solver]` and `[time]` tables, each by its name, every key set
    /// (radii and distances in l0, as a case file gives them): in place of the case's own tables
    /// they resolve to the same options.
    pub fn resolved(&self) -> [(&'static str, toml::Table); 3] {
        [
            ("scheme", tables::scheme_table(&self.scheme, self.preset)),
            ("solver", tables::solver_table(&self.solver)),
            ("time", tables::time_table(self.time_step, self.end_time)),
        ]
    }

    /// [`Case::resolved`] as case-file TOML (`mps check` prints it).
    pub fn resolved_tables(&self) -> String {
        tables::text(&self.resolved())
    }

    /// Tanks.
    pub fn tanks(&self) -> &[Tank] {
        &self.tanks
    }

    /// Obstacles inside the tanks.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The tanks and obstacles together, as particle generation and wall reflection take them.
    pub fn solids(&self) -> geometry::Solids<'_> {
        geometry::Solids {
            tanks: &self.tanks,
            obstacles: &self.obstacles,
        }
    }

    /// Fluid blocks.
    pub fn fluid(&self) -> &[FluidBlock] {
        &self.fluid
    }

    /// Explicit domain `(min, max)`, or `None` for the default around the particles.
    pub fn domain(&self) -> Option<(&[f64], &[f64])> {
        self.domain
            .as_ref()
            .map(|(min, max)| (min.as_slice(), max.as_slice()))
    }

    /// Output folder.
    pub fn output_folder(&self) -> &Path {
        &self.output_folder
    }

    /// Steps between frames.
    pub fn output_interval(&self) -> u64 {
        self.output_interval
    }

    /// Fields written besides positions.
    pub fn output_fields(&self) -> &[Field] {
        &self.output_fields
    }

    /// The file formats of the frames (each at most once).
    pub fn output_formats(&self) -> &[FrameFormat] {
        &self.output_formats
    }

    /// Runaway-guard limits.
    pub fn guard(&self) -> crate::run::GuardOptions {
        self.guard
    }

    /// Pressure probes.
    pub fn probes(&self) -> &[crate::probes::PressureProbe] {
        &self.probes
    }

    /// Wave gauges.
    pub fn gauges(&self) -> &[crate::probes::WaveGauge] {
        &self.gauges
    }

    /// Force probes.
    pub fn forces(&self) -> &[crate::forces::ForceProbe] {
        &self.forces
    }

    /// Whether the diagnostics series is written.
    pub fn diagnostics(&self) -> bool {
        self.diagnostics
    }

    /// Steps between rows of the probe, gauge and diagnostics series.
    pub fn probe_interval(&self) -> u64 {
        self.probe_interval
    }

    /// Steps between checkpoints (one is also written when a run stops).
    pub fn checkpoint_interval(&self) -> u64 {
        self.checkpoint_interval
    }

    /// How many checkpoints are kept (the newest).
    pub fn checkpoint_keep(&self) -> usize {
        self.checkpoint_keep
    }

    /// The snapshots to draw, if any.
    pub fn snapshots(&self) -> Option<&crate::io::Snapshots> {
        self.snapshots.as_ref()
    }

    /// What the case sets up that is rarely meant, one message each: the
    /// [geometry's](Case::geometry_warnings), then the [snapshots'](Case::snapshot_warnings). The
    /// time step's warning is [`crate::Simulation::courant_warning`].
    pub fn warnings(&self) -> Vec<String> {
        let mut warnings = self.geometry_warnings();
        warnings.extend(self.snapshot_warnings());
        warnings
    }

    /// Fluid outside every tank's inner box (no wall holds it: it falls out of the domain) and an
    /// obstacle with none of its points in one, one message each; none for a case without tanks.
    pub fn geometry_warnings(&self) -> Vec<String> {
        let solids = geometry::Solids {
            tanks: &self.tanks,
            obstacles: &self.obstacles,
        };
        let outside = if self.dimension == 2 {
            geometry::outside_tanks::<2>(self.spacing, &solids, &self.fluid)
        } else {
            geometry::outside_tanks::<3>(self.spacing, &solids, &self.fluid)
        };
        let message = |o: geometry::OutsideTanks| {
            if o.key.starts_with("geometry.fluid") {
                format!(
                    "{}: {} of its {} particles lie in no tank (outside every tank's inner box, \
                     which an open top leaves unbounded upward): no wall holds them, so they fall \
                     out of the domain and become ghosts",
                    o.key, o.outside, o.points
                )
            } else {
                format!(
                    "{}: none of its {} lattice points lies in a tank's inner box, so no tank's \
                     fluid reaches it",
                    o.key, o.points
                )
            }
        };
        outside.into_iter().map(message).collect()
    }

    /// Each snapshot listed after `time.end`, which a run to its end time does not draw.
    pub fn snapshot_warnings(&self) -> Vec<String> {
        let times = self.snapshots.iter().flat_map(|s| &s.times);
        times
            .filter(|&&t| t > self.end_time)
            .map(|&t| {
                format!(
                    "output.snapshots.times: {} s is after time.end = {} s, so the run draws no snapshot for it",
                    short(t),
                    short(self.end_time)
                )
            })
            .collect()
    }

    /// The TOML text the case was read from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The folder the case's relative paths resolve against (the case file's folder).
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    /// A new case: this one's TOML text with each dotted key (`"scheme.compressibility"`,
    /// `"time.end"`) set to its value, validated as a case file is. A key that names no case-file
    /// entry, or a value the entry does not accept, is an error naming the key.
    pub fn replace<K: AsRef<str>>(
        &self,
        overrides: &[(K, toml::Value)],
    ) -> Result<Case, CaseError> {
        overrides::with_overrides(&self.source, &self.name, &self.folder, overrides)
    }

    /// A new case: this one with the scheme options `scheme`, written into its text as a complete
    /// `[scheme]` table (the preset kept as its label) and validated as a case file is.
    pub fn with_scheme(&self, scheme: &SchemeOptions) -> Result<Case, CaseError> {
        let table = tables::scheme_table(scheme, self.preset);
        self.replace(&[("scheme", toml::Value::Table(table))])
    }

    /// A new case: this one with the pressure solver `solver`, written into its text as a
    /// complete `[solver]` table and validated as a case file is.
    pub fn with_solver(&self, solver: &Solver) -> Result<Case, CaseError> {
        let table = tables::solver_table(solver);
        self.replace(&[("solver", toml::Value::Table(table))])
    }

    /// [`Case::from_path`] with each dotted key set to its value first, as [`Case::replace`] does
    /// (the command line's `--set`): a file whose own values are refused can be corrected so.
    pub fn from_path_with<K: AsRef<str>>(
        path: &Path,
        overrides: &[(K, toml::Value)],
    ) -> Result<Case, CaseError> {
        if overrides.is_empty() {
            return Case::from_path(path);
        }
        let text = std::fs::read_to_string(path).map_err(|cause| CaseError::Read {
            path: path.to_owned(),
            cause,
        })?;
        let folder = path.parent().unwrap_or(Path::new("."));
        overrides::with_overrides(&text, &case_name(path), folder, overrides)
            .map_err(|e| named_file(e, path))
    }
}

/// `error` with a parse error naming the file `path` rather than the case.
fn named_file(error: CaseError, path: &Path) -> CaseError {
    match error {
        CaseError::Parse { message, .. } => CaseError::Parse {
            path: path.to_owned(),
            message,
        },
        other => other,
    }
}

/// The case name of a file: its stem.
fn case_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into())
}

/// `x` to 12 decimals with trailing zeros dropped: lengths derived from `l0` print as the user
/// would write them (`0.031`, not `0.031000000000000003`).
pub fn short(x: f64) -> String {
    let text = format!("{x:.12}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" => "0".to_owned(),
        t => t.to_owned(),
    }
}

/// `value` as TOML for a message, its floats in their shortest form (`1e300`, not 301 digits),
/// a table's `kind` first (the tag that names an option).
pub(crate) fn shown(value: &toml::Value) -> String {
    let join = |items: Vec<String>| items.join(", ");
    match value {
        toml::Value::Float(x) => format!("{x:?}"),
        toml::Value::Array(items) => format!("[{}]", join(items.iter().map(shown).collect())),
        toml::Value::Table(table) if table.is_empty() => "{}".to_owned(),
        toml::Value::Table(table) => {
            let entries = key_first(table, "kind").map(|(k, v)| format!("{k} = {}", shown(v)));
            format!("{{ {} }}", join(entries.collect()))
        }
        other => other.to_string(),
    }
}

/// The entries of `table`, the one named `first` (if any) first, then in key order.
pub(crate) fn key_first<'a>(
    table: &'a toml::Table,
    first: &'a str,
) -> impl Iterator<Item = (&'a String, &'a toml::Value)> {
    let (head, rest): (Vec<_>, Vec<_>) = table.iter().partition(|(k, _)| *k == first);
    head.into_iter().chain(rest)
}
