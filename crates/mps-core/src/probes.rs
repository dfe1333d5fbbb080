//! Probes: the pressure a sensor at a point reads and the depth a wave gauge reads (their CSV
//! time series: [`crate::series`]).
//!
//! A probe at point `x` reads `Σ_j w_j p_j / Σ_j w_j` over fluid and wall particles (not dummies,
//! which carry no pressure) within `r_e = 2.1 l0` of `x`, with the bounded weight `w = r_e/r − 1`
//! for `r ≥ 0.5 l0` and `r_e/(0.5 l0) − 1` below (the book's weight without its singularity); NaN
//! when no such particle is within `r_e`. A wall sensor sits on the wall face, half a spacing in
//! front of the centres of the inner wall row, at its height above the floor face (`wall =` in a
//! case file's `[[probes.pressure]]`, `docs/case-file.md`).

mod cells;

use crate::measures::{bulk_fluid, CONNECTIVITY_RADIUS};
use crate::particles::{ParticleKind, Particles, Vector};
use crate::weight::WeightFunction;
use cells::PressureCells;
use rayon::prelude::*;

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

/// The probe reading at `point` (see the module doc), looking at every particle.
pub fn probe_pressure<const D: usize>(
    particles: &Particles<D>,
    point: &Vector<D>,
    spacing: f64,
) -> f64 {
    let all = (0..particles.len()).filter(|&i| particles.kind[i].has_pressure());
    weighted_average(particles, point, spacing, all)
}

/// `Σ w p / Σ w` over those of `candidates` (fluid and wall particles, in ascending order) within
/// the probe's radius of `point`; NaN when none is.
fn weighted_average<const D: usize>(
    particles: &Particles<D>,
    point: &Vector<D>,
    spacing: f64,
    candidates: impl Iterator<Item = usize>,
) -> f64 {
    let radius = PROBE_RADIUS * spacing;
    let weight = WeightFunction::Bounded {
        min_distance: PROBE_MIN_DISTANCE * spacing,
    };
    let (mut weighted, mut total) = (0.0, 0.0);
    for i in candidates {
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

/// The probe reading ([`probe_pressure`]) at each of `points` \[Pa\]: the points in parallel, each
/// from the particles in the cells around it (the particles binned once), summed in their order,
/// so the same to the bit as [`probe_pressure`] and for any thread count.
pub fn pressures_at<const D: usize>(
    particles: &Particles<D>,
    points: &[Vector<D>],
    spacing: f64,
) -> Vec<f64> {
    match PressureCells::new(particles, PROBE_RADIUS * spacing) {
        Some(cells) => points
            .par_iter()
            .map(|point| {
                let near = cells.around(point).into_iter().map(|i| i as usize);
                weighted_average(particles, point, spacing, near)
            })
            .collect(),
        None => points
            .par_iter()
            .map(|point| probe_pressure(particles, point, spacing))
            .collect(),
    }
}

/// What each of `probes` reads now \[Pa\], in their order: a row of the pressure series
/// ([`crate::series`]).
pub fn probe_readings<const D: usize>(
    particles: &Particles<D>,
    probes: &[PressureProbe],
    spacing: f64,
) -> Vec<f64> {
    let points: Vec<Vector<D>> = probes
        .iter()
        .map(|p| Vector::<D>::from_fn(|d, _| p.point[d]))
        .collect();
    pressures_at(particles, &points, spacing)
}

/// What a wave gauge reads (`reading` of a case file's `[[probes.gauge]]`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GaugeReading {
    /// The top of the water at the line: [`gauge_height`].
    #[default]
    Surface,
    /// The length of the line that is wet, as a wire (resistance or capacitance) wave gauge
    /// reads it: [`gauge_wetted_length`].
    WettedLength,
}

impl GaugeReading {
    /// Its name in a case file's `reading`.
    pub fn name(self) -> &'static str {
        match self {
            GaugeReading::Surface => "surface",
            GaugeReading::WettedLength => "wetted_length",
        }
    }
}

/// A wave gauge: a vertical line at `x` (and `z` in 3D) \[m\] above a floor row.
#[derive(Clone, Debug, PartialEq)]
pub struct WaveGauge {
    /// Column name in the CSV file.
    pub name: String,
    /// The line's x \[m\].
    pub x: f64,
    /// The line's z \[m\] (3D).
    pub z: Option<f64>,
    /// The centre height of the floor's inner wall row \[m\] (its face is half a spacing above).
    pub floor: f64,
    /// What it reads.
    pub reading: GaugeReading,
}

/// The water depth a gauge reads \[m\]: the highest fluid particle within l0 of the gauge line
/// (horizontally) that is in the `bulk` of the water ([`bulk_fluid`] with the front rule's
/// connectivity radius, 2.1 l0: a body of water touching a wall, so that sheets and droplets in
/// flight do not count), plus l0/2, above the floor face; NaN when no such particle is there
/// (dry).
pub fn gauge_height<const D: usize>(
    particles: &Particles<D>,
    bulk: &[bool],
    gauge: &WaveGauge,
    spacing: f64,
) -> f64 {
    let near = |i: usize| {
        let p = &particles.position[i];
        (p[0] - gauge.x).abs() < spacing
            && gauge.z.is_none_or(|z| D < 3 || (p[2] - z).abs() < spacing)
    };
    let top = (0..particles.len())
        .filter(|&i| bulk[i] && near(i))
        .map(|i| particles.position[i][1])
        .fold(f64::NEG_INFINITY, f64::max);
    if top == f64::NEG_INFINITY {
        f64::NAN
    } else {
        top + 0.5 * spacing - (gauge.floor + 0.5 * spacing)
    }
}

/// The wetted length of the gauge line \[m\]: the fluid volume per unit horizontal area at the
/// line, every fluid particle above the floor face carrying its volume `l0^D` spread by the
/// linear weight `max(0, 1 − |Δ|/l0)/l0` along each horizontal axis,
///
/// `L = l0 Σ_i max(0, 1 − |x_i − x|/l0) · max(0, 1 − |z_i − z|/l0)` (no z factor in 2D).
///
/// On a lattice the weights of each row sum to one wherever the line lies, so a column of `N`
/// rows reads `N l0`, its depth; water detached from the column below (a sheet thrown over the
/// line, a droplet) adds its thickness, not its height, as it does to a wire gauge's reading.
/// A dry gauge reads 0.
pub fn gauge_wetted_length<const D: usize>(
    particles: &Particles<D>,
    gauge: &WaveGauge,
    spacing: f64,
) -> f64 {
    let hat = |d: f64| (1.0 - d.abs() / spacing).max(0.0);
    let face = gauge.floor + 0.5 * spacing;
    let weight = |i: usize| {
        let p = &particles.position[i];
        let across = match gauge.z {
            Some(z) if D == 3 => hat(p[2] - z),
            _ => 1.0,
        };
        hat(p[0] - gauge.x) * across
    };
    let sum: f64 = (0..particles.len())
        .filter(|&i| particles.kind[i] == ParticleKind::Fluid && particles.position[i][1] > face)
        .map(weight)
        .sum();
    spacing * sum
}

/// What each of `gauges` reads now ([`GaugeReading`]); the bulk the surface reading needs is
/// found once, and only when a gauge needs it.
pub fn gauge_readings<const D: usize>(
    particles: &Particles<D>,
    gauges: &[WaveGauge],
    spacing: f64,
) -> Vec<f64> {
    let surface = gauges.iter().any(|g| g.reading == GaugeReading::Surface);
    let bulk = if surface {
        bulk_fluid(particles, CONNECTIVITY_RADIUS * spacing)
    } else {
        Vec::new()
    };
    gauges
        .iter()
        .map(|g| match g.reading {
            GaugeReading::Surface => gauge_height(particles, &bulk, g, spacing),
            GaugeReading::WettedLength => gauge_wetted_length(particles, g, spacing),
        })
        .collect()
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
        // Many points at once, and named probes, read each point as it alone does.
        let points = [Vector::<2>::new(5.0, 0.0), Vector::<2>::new(0.1, 0.0)];
        let at = pressures_at(&s, &points, l0);
        assert!(at[0].is_nan() && at[1] == p);
        let probe = PressureProbe {
            name: "a".into(),
            point: vec![0.1, 0.0],
        };
        assert_eq!(probe_readings(&s, &[probe.clone(), probe], l0), [p, p]);
    }

    /// Scattered particles of every kind and points inside, at the edge of and beyond them: the
    /// binned readings are those of the scan over every particle, to the bit, also when one
    /// particle thrown far away makes the cells too many and every particle is scanned.
    #[test]
    fn readings_from_the_cells_are_those_of_the_scan_over_every_particle_2d_and_3d() {
        fn check<const D: usize>(thrown: bool) {
            let l0 = 0.1;
            let mut seed = 0x9e37_79b9_7f4a_7c15u64;
            let mut uniform = move || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64
            };
            let kinds = [
                ParticleKind::Fluid,
                ParticleKind::Wall,
                ParticleKind::DummyWall,
                ParticleKind::Ghost,
            ];
            let n = 400;
            let position: Vec<Vector<D>> = (0..n)
                .map(|_| Vector::<D>::from_fn(|_, _| 1.5 * uniform()))
                .collect();
            let kind = (0..n).map(|i| kinds[i % 7 % 4]).collect();
            let mut s = Particles::new(position, kind);
            for i in 0..n {
                s.pressure[i] = 1000.0 * uniform() - 100.0;
            }
            if thrown {
                s.position[0] = Vector::<D>::from_element(1e6);
            }
            s.position[5] = Vector::<D>::from_element(f64::NAN);
            let points: Vec<Vector<D>> = (0..300)
                .map(|_| Vector::<D>::from_fn(|_, _| 2.2 * uniform() - 0.35))
                .collect();
            let binned = pressures_at(&s, &points, l0);
            let mut read = 0;
            for (point, &value) in points.iter().zip(&binned) {
                let scanned = probe_pressure(&s, point, l0);
                assert_eq!(
                    value.to_bits(),
                    scanned.to_bits(),
                    "{point:?}: {value} against {scanned}"
                );
                read += usize::from(value.is_finite());
            }
            assert!(
                read > 50 && read < 300,
                "{D}D: {read} of 300 points in range"
            );
            assert_eq!(PressureCells::new(&s, PROBE_RADIUS * l0).is_none(), thrown);
        }
        for thrown in [false, true] {
            check::<2>(thrown);
            check::<3>(thrown);
        }
    }

    #[test]
    fn a_gauge_reads_the_highest_fluid_of_the_bulk_near_its_line_above_the_floor_face() {
        use ParticleKind::*;
        let l0 = 0.1;
        let at = |x: f64, y: f64| Vector::<2>::new(x, y);
        // A floor row of walls at y = 0; on it a column at x = 0.5 from y = 0.1 to 0.4 and fluid
        // at x = 0.9; above the column a lone particle and a sheet of three in the air.
        let mut position: Vec<_> = (0..=10).map(|k| at(0.1 * k as f64, 0.0)).collect();
        let walls = position.len();
        position.extend((1..=4).map(|k| at(0.5, 0.1 * k as f64)));
        position.extend([at(0.9, 0.1), at(0.9, 0.2), at(0.58, 0.8)]);
        position.extend([at(0.4, 1.5), at(0.5, 1.5), at(0.6, 1.5)]);
        let mut kind = vec![Wall; walls];
        kind.resize(position.len(), Fluid);
        let s = Particles::new(position.clone(), kind.clone());
        let bulk = bulk_fluid(&s, CONNECTIVITY_RADIUS * l0);
        let gauge = |x: f64| gauge_at(x, None, GaugeReading::Surface);
        // The top of the column (0.4) plus l0/2, above the floor face at 0.05: neither the lone
        // particle at x = 0.58 (within l0 of the line) nor the sheet at 1.5, whose particles
        // have fluid neighbours but are not in a body on a wall, counts.
        let h = gauge_height(&s, &bulk, &gauge(0.5), l0);
        assert!((h - 0.4).abs() < 1e-12, "{h}");
        assert!(gauge_height(&s, &bulk, &gauge(0.2), l0).is_nan());
        // Landed on a wall (an obstacle's top at y = 1.4 under it), the sheet is bulk and read.
        position.extend([at(0.4, 1.4), at(0.5, 1.4), at(0.6, 1.4)]);
        kind.resize(position.len(), Wall);
        let landed = Particles::new(position, kind);
        let bulk = bulk_fluid(&landed, CONNECTIVITY_RADIUS * l0);
        let h = gauge_height(&landed, &bulk, &gauge(0.5), l0);
        assert!((h - 1.5).abs() < 1e-12, "{h}");
    }

    fn gauge_at(x: f64, z: Option<f64>, reading: GaugeReading) -> WaveGauge {
        WaveGauge {
            name: "g".into(),
            x,
            z,
            floor: 0.0,
            reading,
        }
    }

    #[test]
    fn a_wetted_length_gauge_reads_a_columns_depth_wherever_its_line_lies_and_a_sheets_thickness() {
        use ParticleKind::*;
        let l0 = 0.1;
        // Fluid on the lattice x = 0.2 … 0.8, four rows y = 0.1 … 0.4 above the floor face at
        // 0.05; a detached row at y = 1.0 over x = 0.3 … 0.7; a wall particle in the column.
        let mut position = Vec::new();
        for i in 2..=8 {
            for k in 1..=4 {
                position.push(Vector::<2>::new(0.1 * i as f64, 0.1 * k as f64));
            }
        }
        let column = position.len();
        for i in 3..=7 {
            position.push(Vector::<2>::new(0.1 * i as f64, 1.0));
        }
        let mut kinds = vec![Fluid; position.len()];
        position.push(Vector::<2>::new(0.5, 0.6));
        kinds.push(Wall);
        let s = Particles::new(position.clone(), kinds.clone());
        let below = Particles::new(position[..column].to_vec(), kinds[..column].to_vec());
        for x in [0.5, 0.53, 0.55, 0.61] {
            let g = gauge_at(x, None, GaugeReading::WettedLength);
            let depth = gauge_wetted_length(&below, &g, l0);
            assert!((depth - 0.4).abs() < 1e-12, "x = {x}: {depth}");
            // The sheet adds its thickness l0 (the surface reading jumps to its top instead).
            let wet = gauge_wetted_length(&s, &g, l0);
            assert!((wet - 0.5).abs() < 1e-12, "x = {x}: {wet}");
        }
        let dry = gauge_at(2.0, None, GaugeReading::WettedLength);
        assert_eq!(gauge_wetted_length(&s, &dry, l0), 0.0);
        // One call reads both kinds: the surface reading is the column's top (the sheet, in the
        // air, is not in the bulk; the column touches the wall particle), the wetted length adds
        // the sheet's thickness.
        let both = gauge_readings(
            &s,
            &[
                gauge_at(0.5, None, GaugeReading::Surface),
                gauge_at(0.5, None, GaugeReading::WettedLength),
            ],
            l0,
        );
        assert!((both[0] - 0.4).abs() < 1e-12, "{both:?}");
        assert!((both[1] - 0.5).abs() < 1e-12, "{both:?}");
    }

    #[test]
    fn a_wetted_length_gauge_reads_a_columns_depth_3d() {
        let l0 = 0.1;
        let mut position = Vec::new();
        for i in 2..=8 {
            for k in 2..=8 {
                for j in 1..=3 {
                    position.push(Vector::<3>::new(
                        0.1 * i as f64,
                        0.1 * j as f64,
                        0.1 * k as f64,
                    ));
                }
            }
        }
        let n = position.len();
        let s = Particles::new(position, vec![ParticleKind::Fluid; n]);
        for (x, z) in [(0.5, 0.5), (0.52, 0.47), (0.55, 0.61)] {
            let g = gauge_at(x, Some(z), GaugeReading::WettedLength);
            let depth = gauge_wetted_length(&s, &g, l0);
            assert!((depth - 0.3).abs() < 1e-12, "({x}, {z}): {depth}");
        }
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
