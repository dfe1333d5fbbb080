//! ParaView output: one VTU file per frame and a `.pvd` series rewritten after every frame.

mod pvd;
mod vtu;

pub use pvd::Series;
pub use vtu::write_vtu;

use crate::case::Field;
use crate::error::RunError;
use crate::particles::Particles;
use std::path::{Path, PathBuf};

/// Writes frames `<folder>/<name>_<NNNNNN>.vtu` and keeps `<folder>/<name>.pvd` valid after each.
#[derive(Debug)]
pub struct FrameWriter {
    folder: PathBuf,
    name: String,
    fields: Vec<Field>,
    series: Series,
}

impl FrameWriter {
    /// Creates the folder (and parents) for a new series.
    pub fn create(folder: &Path, name: &str, fields: &[Field]) -> Result<Self, RunError> {
        std::fs::create_dir_all(folder).map_err(|cause| RunError::Output {
            path: folder.to_owned(),
            cause,
        })?;
        Ok(FrameWriter {
            folder: folder.to_owned(),
            name: name.to_owned(),
            fields: fields.to_vec(),
            series: Series::default(),
        })
    }

    /// Number of frames written.
    pub fn frames(&self) -> usize {
        self.series.len()
    }

    /// The `.pvd` path.
    pub fn series_path(&self) -> PathBuf {
        self.folder.join(format!("{}.pvd", self.name))
    }

    /// Writes one frame at `time` and rewrites the series file.
    pub fn write<const D: usize>(
        &mut self,
        particles: &Particles<D>,
        time: f64,
    ) -> Result<PathBuf, RunError> {
        let file = format!("{}_{:06}.vtu", self.name, self.series.len());
        let path = self.folder.join(&file);
        write_vtu(&path, particles, &self.fields).map_err(|cause| RunError::Output {
            path: path.clone(),
            cause,
        })?;
        self.series.push(time, file);
        let series = self.series_path();
        self.series
            .write(&series)
            .map_err(|cause| RunError::Output {
                path: series,
                cause,
            })?;
        Ok(path)
    }
}
