//! A run's files: frames in VTU (one file per frame and a `.pvd` series rewritten after every
//! frame) and HDF5 (H5Part, one file per frame and a `.h5part` index); [`FrameOutput`] is the
//! frame rule of a run, [`CaseOutput`] everything a run writes, and [`read_series`] /
//! [`read_vtu`] read VTU frames back.

mod case_output;
mod chart;
mod folder;
mod frames;
#[cfg(feature = "hdf5")]
mod h5part;
mod pvd;
mod read;
mod snapshot;
mod summary;
mod vtu;

pub use case_output::CaseOutput;
pub use chart::{draw_chart, Chart, Curve};
pub use folder::{Claim, OutputFolder, MANIFEST};
pub use frames::{frame_count, FrameOutput, FrameWriter, HDF5_AVAILABLE};
#[cfg(feature = "hdf5")]
pub use h5part::{write_h5part_frame, write_h5part_index, TIME_ATTRIBUTE};
pub use pvd::Series;
pub use read::{read_series, read_vtu, FrameArray, ReadError};
pub use snapshot::{default_range, draw, snapshot_path, SnapshotColor, SnapshotOutput, Snapshots};
pub use summary::RunRecord;
pub use vtu::write_vtu;
