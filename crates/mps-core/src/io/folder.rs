//! An output folder owned by one run: an OS lock on `.mps.lock` for the run's lifetime (released by
//! the OS however the process ends, so a `kill -9` leaves no stale lock) and a manifest
//! `mps_run.json` naming the run. A folder that holds another run's files is refused unless the
//! run is asked to overwrite them, which first removes them, or to continue that run
//! ([`Claim::Restart`]).

use crate::error::RunError;
use std::path::{Path, PathBuf};

/// The manifest's file name.
pub const MANIFEST: &str = "mps_run.json";
const LOCK: &str = ".mps.lock";

/// A claimed output folder; the lock lasts as long as this value.
#[derive(Debug)]
pub struct OutputFolder {
    path: PathBuf,
    _lock: std::fs::File,
}

/// How a run takes its output folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Claim {
    /// A new run: a folder holding another run's files is refused.
    New,
    /// A new run that first removes the files of the run the folder holds.
    Overwrite,
    /// The continuation of the run of the same case the folder holds (its files stay).
    Restart,
}

/// The files of a run of `case` in `folder`: `<case>.pvd`, `<case>.h5part`, `<case>_*` and the
/// manifest.
fn run_files(folder: &Path, case: &str) -> std::io::Result<Vec<PathBuf>> {
    let prefix = format!("{case}_");
    let mut files = Vec::new();
    for entry in std::fs::read_dir(folder)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let series = name == format!("{case}.pvd") || name == format!("{case}.h5part");
        if name == MANIFEST || series || name.starts_with(&prefix) {
            files.push(entry.path());
        }
    }
    Ok(files)
}

/// The case a manifest names.
fn manifest_case(text: &str) -> Option<String> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    value.get("case")?.as_str().map(str::to_owned)
}

impl OutputFolder {
    /// Claims `folder` for a run of case `case`: refused while another run holds it; when it holds
    /// a previous run's files (its manifest, or `<case>.pvd`), refused for a [`Claim::New`] run,
    /// removed first for [`Claim::Overwrite`], kept for [`Claim::Restart`] (which needs a
    /// previous run of the same case).
    pub fn claim(folder: &Path, case: &str, claim: Claim) -> Result<Self, RunError> {
        let io = |cause| RunError::Output {
            path: folder.to_owned(),
            cause,
        };
        let refuse = |reason: String| RunError::Folder {
            folder: folder.to_owned(),
            reason,
        };
        if folder.exists() && !folder.is_dir() {
            return Err(refuse("it is a file, not a folder".into()));
        }
        std::fs::create_dir_all(folder).map_err(|e| refuse(format!("cannot create it: {e}")))?;
        let lock = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(folder.join(LOCK))
            .map_err(|e| refuse(format!("cannot write into it: {e}")))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(refuse(
                    "another run is writing into it (it holds the folder's lock)".into(),
                ))
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io(e)),
        }
        let manifest = folder.join(MANIFEST);
        let previous = match std::fs::read_to_string(&manifest) {
            Ok(text) => Some(manifest_case(&text).unwrap_or_else(|| case.to_owned())),
            Err(_)
                if ["pvd", "h5part"]
                    .iter()
                    .any(|e| folder.join(format!("{case}.{e}")).exists()) =>
            {
                Some(case.to_owned())
            }
            Err(_) => None,
        };
        match (claim, previous) {
            (Claim::Restart, Some(previous)) if previous != case => {
                return Err(refuse(format!(
                    "it holds the output of a run of case `{previous}`, not `{case}`"
                )))
            }
            (Claim::Restart, None) => {
                return Err(refuse(format!(
                    "it holds no run of case `{case}` to continue"
                )))
            }
            (Claim::New, Some(previous)) => {
                return Err(refuse(format!(
                    "it holds the output of a run of case `{previous}`; choose another folder \
                     (--output), pass --overwrite to remove that run's files first, or --restart \
                     to continue it"
                )))
            }
            (Claim::Overwrite, Some(previous)) => {
                for file in run_files(folder, &previous).map_err(io)? {
                    std::fs::remove_file(&file)
                        .map_err(|cause| RunError::Output { path: file, cause })?;
                }
            }
            (_, None) | (Claim::Restart, Some(_)) => {}
        }
        let started = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let text = serde_json::json!({
            "case": case,
            "pid": std::process::id(),
            "started_unix_s": started,
            "version": env!("CARGO_PKG_VERSION"),
        });
        std::fs::write(&manifest, format!("{text:#}\n")).map_err(io)?;
        Ok(OutputFolder {
            path: folder.to_owned(),
            _lock: lock,
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
