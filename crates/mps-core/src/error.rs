//! Errors: bad case input ([`CaseError`]) and failures during a run ([`RunError`]).
//!
//! Each message is complete on its own (it includes the underlying error, which is therefore not
//! also exposed as `source()`: a chain printer such as anyhow's `{:#}` would repeat it).

use crate::pressure::SolveError;
use crate::run::GuardTrip;
use std::path::PathBuf;

/// A case file that cannot be read, parsed or accepted.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("cannot read case file {path}: {cause}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        cause: std::io::Error,
    },
    /// The TOML is malformed or has an unknown key or a value of the wrong type.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the line, the key and what was expected).
        message: String,
    },
    /// A value is out of range or inconsistent with another.
    #[error("{key} = {value}: {reason}")]
    Invalid {
        /// Key path in the case file, e.g. `scheme.relaxation`.
        key: String,
        /// The offending value as written.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A key that this case needs is not given.
    #[error("{key} is missing: {reason}")]
    Missing {
        /// Key path in the case file, e.g. `probes.gauge[0].z`.
        key: String,
        /// Why the case needs it.
        reason: String,
    },
}

impl CaseError {
    /// A [`CaseError::Missing`] for `key`.
    pub fn missing(key: impl Into<String>, reason: impl Into<String>) -> Self {
        CaseError::Missing {
            key: key.into(),
            reason: reason.into(),
        }
    }

    /// An [`CaseError::Invalid`] for `key` with a displayable value.
    pub fn invalid(
        key: impl Into<String>,
        value: impl std::fmt::Debug,
        reason: impl Into<String>,
    ) -> Self {
        CaseError::Invalid {
            key: key.into(),
            value: format!("{value:?}"),
            reason: reason.into(),
        }
    }
}

/// A run that had to stop.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The pressure solve failed.
    #[error("step {step} (t = {time:.6} s): pressure solve failed: {cause}")]
    Solve {
        /// Step number (1-based) that failed.
        step: u64,
        /// Simulated time at the start of that step \[s\].
        time: f64,
        /// The solver's error.
        cause: SolveError,
    },
    /// A particle's state became NaN or infinite.
    #[error("step {step} (t = {time:.6} s): particle {particle} has a non-finite {quantity}")]
    NonFinite {
        /// Step number (1-based).
        step: u64,
        /// Simulated time at the start of that step \[s\].
        time: f64,
        /// Particle index (= persistent id).
        particle: usize,
        /// Which quantity.
        quantity: &'static str,
    },
    /// The runaway guard tripped (`crate::run::RunawayGuard`).
    #[error("step {step} (t = {time:.6} s): the run has blown up: {trip} (set `[guard]` limits or --keep-going to run past this)")]
    Runaway {
        /// Step number (1-based) after which the guard tripped.
        step: u64,
        /// Simulated time after that step \[s\].
        time: f64,
        /// What exceeded which limit.
        trip: GuardTrip,
    },
    /// A run failed, and then handling that failure failed too (for example writing the
    /// diagnostic frame).
    #[error("{first}; then: {then}")]
    Also {
        /// The run's own error.
        first: Box<RunError>,
        /// The error of its handling.
        then: Box<RunError>,
    },
    /// The output folder cannot be used.
    #[error("output folder {folder}: {reason}")]
    Folder {
        /// The folder.
        folder: PathBuf,
        /// Why.
        reason: String,
    },
    /// Writing output failed.
    #[error("cannot write {path}: {cause}")]
    Output {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        cause: std::io::Error,
    },
    /// A checkpoint cannot be read or used.
    #[error("checkpoint {path}: {reason}")]
    Checkpoint {
        /// The checkpoint file (or the folder searched for one).
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The case asks for output this build cannot write (HDF5 without the cargo feature `hdf5`).
    #[error("{0}")]
    Unsupported(CaseError),
    /// A restart with a case that differs from the checkpointed one in more than `time.end`.
    #[error("restart refused: {0}")]
    Incompatible(CaseError),
}
