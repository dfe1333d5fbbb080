//! VTK XML UnstructuredGrid (`.vtu`) with one vertex cell per particle.
//!
//! Every array is Float64 in ASCII with Rust's shortest round-trip formatting, so values read back
//! bit for bit (`io::read::tests::written_frames_and_series_read_back_bitwise`). 2D points get z = 0.

use crate::case::Field;
use crate::particles::Particles;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

fn array(out: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>) {
    let _ = write!(out, "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">\n         ");
    for v in values {
        let _ = write!(out, " {v:e}");
    }
    out.push_str("\n        </DataArray>\n");
}

fn padded<const D: usize>(v: &crate::Vector<D>) -> [f64; 3] {
    std::array::from_fn(|d| if d < D { v[d] } else { 0.0 })
}

/// Writes `particles` to `path` (via a temporary file renamed into place, so a reader never sees
/// half a file).
pub fn write_vtu<const D: usize>(
    path: &Path,
    particles: &Particles<D>,
    fields: &[Field],
) -> std::io::Result<()> {
    let n = particles.len();
    let mut s = String::with_capacity(64 * n * (2 + fields.len()));
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n");
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    );
    s.push_str("      <PointData>\n");
    for &field in fields {
        let name = field.name();
        match field {
            Field::Velocity => array(&mut s, name, 3, particles.velocity.iter().flat_map(padded)),
            Field::Pressure => array(&mut s, name, 1, particles.pressure.iter().copied()),
            Field::NumberDensity => {
                array(&mut s, name, 1, particles.number_density.iter().copied())
            }
            Field::Kind => array(
                &mut s,
                name,
                1,
                particles.kind.iter().map(|k| f64::from(k.code())),
            ),
            Field::Surface => array(
                &mut s,
                name,
                1,
                particles.surface.iter().map(|&b| f64::from(u8::from(b))),
            ),
            Field::Id => array(&mut s, name, 1, (0..n).map(|i| i as f64)),
        }
    }
    s.push_str("      </PointData>\n      <Points>\n");
    array(
        &mut s,
        "position",
        3,
        particles.position.iter().flat_map(padded),
    );
    s.push_str("      </Points>\n      <Cells>\n");
    s.push_str(
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n         ",
    );
    for i in 0..n {
        let _ = write!(s, " {i}");
    }
    s.push_str("\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ");
    for i in 1..=n {
        let _ = write!(s, " {i}");
    }
    s.push_str("\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n         ");
    s.push_str(&" 1".repeat(n));
    s.push_str(
        "\n        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n",
    );
    let tmp = path.with_extension("vtu.tmp");
    std::fs::File::create(&tmp)?.write_all(s.as_bytes())?;
    std::fs::rename(tmp, path)
}
