//! The `[probes]` table resolved: pressure-probe points and wave-gauge lines, each refused where
//! no particle can ever reach it (a coordinate in the wrong unit or of the wrong tank).

use super::super::geometry::{FluidBlock, Solids, Tank};
use super::{non_negative, vector};
use crate::case::file::ProbesFile;
use crate::case::short;
use crate::domain::HEADROOM;
use crate::error::CaseError;
use crate::probes::{PressureProbe, WaveGauge, PROBE_RADIUS};

/// Where particles can be: the box around the tanks (with their wall and dummy layers), obstacles,
/// fluid blocks and an explicit domain; without one its top raised as the default domain's
/// ([`crate::domain::Domain::around`]).
pub(super) struct Reach {
    lower: Vec<f64>,
    upper: Vec<f64>,
    spacing: f64,
}

impl Reach {
    pub(super) fn new(
        dimension: usize,
        spacing: f64,
        solids: &Solids,
        fluid: &[FluidBlock],
        domain: Option<&(Vec<f64>, Vec<f64>)>,
    ) -> Self {
        let boxes = solids
            .tanks
            .iter()
            .map(|t| t.outer_box(spacing))
            .chain(
                solids
                    .obstacles
                    .iter()
                    .map(|o| (o.min.clone(), o.max.clone())),
            )
            .chain(fluid.iter().map(|b| (b.min.clone(), b.max.clone())))
            .chain(domain.cloned());
        let mut reach = Reach {
            lower: vec![f64::INFINITY; dimension],
            upper: vec![f64::NEG_INFINITY; dimension],
            spacing,
        };
        for (min, max) in boxes {
            for d in 0..dimension {
                reach.lower[d] = reach.lower[d].min(min[d]);
                reach.upper[d] = reach.upper[d].max(max[d]);
            }
        }
        if domain.is_none() {
            reach.upper[1] += HEADROOM * (reach.upper[1] - reach.lower[1]);
        }
        reach
    }

    /// Refuses `point` (the value of `key`) when it lies farther than a probe's radius from the
    /// box particles can be in.
    fn check(&self, key: String, point: &[f64]) -> Result<(), CaseError> {
        let margin = PROBE_RADIUS * self.spacing;
        let beyond = (0..point.len())
            .any(|d| point[d] < self.lower[d] - margin || point[d] > self.upper[d] + margin);
        if !beyond {
            return Ok(());
        }
        let axes: Vec<String> = (0..point.len())
            .map(|d| span(d, self.lower[d], self.upper[d]))
            .collect();
        Err(CaseError::invalid(
            key,
            point,
            format!(
                "lies farther than a probe's radius ({PROBE_RADIUS} l0) from every particle the \
                 case can hold: its tanks (with their wall layers), obstacles, fluid and domain \
                 (by default reaching {HEADROOM} times their height above them) span {} m",
                axes.join(", ")
            ),
        ))
    }
}

/// `"x ∈ [lower, upper]"` for `axis` (for messages).
fn span(axis: usize, lower: f64, upper: f64) -> String {
    let name = ["x", "y", "z"][axis];
    format!("{name} ∈ [{}, {}]", short(lower), short(upper))
}

/// Refuses `value` (of `key`) outside `tank`'s inner box along `axis`.
fn inside_tank(
    key: String,
    value: f64,
    tank: &Tank,
    index: usize,
    axis: usize,
) -> Result<(), CaseError> {
    if (tank.min[axis]..=tank.max[axis]).contains(&value) {
        return Ok(());
    }
    Err(CaseError::invalid(
        key,
        value,
        format!(
            "lies outside geometry.tank[{index}]'s inner box, {} m",
            span(axis, tank.min[axis], tank.max[axis])
        ),
    ))
}

pub(super) fn column_name(key: String, name: &str) -> Result<(), CaseError> {
    if name.is_empty() || name.contains([',', '\n', '"']) {
        return Err(CaseError::invalid(
            key,
            name,
            "must be a non-empty CSV column name (no comma, quote or newline)",
        ));
    }
    Ok(())
}

/// The tank a probe or gauge names (`key`; default the first), with its index.
pub(super) fn tank_at(
    tanks: &[Tank],
    index: Option<usize>,
    key: String,
) -> Result<(&Tank, usize), CaseError> {
    let index = index.unwrap_or(0);
    tanks
        .get(index)
        .map(|t| (t, index))
        .ok_or_else(|| CaseError::invalid(key, index, format!("there are {} tanks", tanks.len())))
}

/// The wave gauges of `[[probes.gauge]]`, each inside the inner box of the tank it measures from.
pub(super) fn gauges(
    file: &ProbesFile,
    dimension: usize,
    spacing: f64,
    tanks: &[Tank],
) -> Result<Vec<WaveGauge>, CaseError> {
    let mut gauges: Vec<WaveGauge> = Vec::new();
    for (k, g) in file.gauge.iter().enumerate() {
        let key = |name: &str| format!("probes.gauge[{k}].{name}");
        column_name(key("name"), &g.name)?;
        if gauges.iter().any(|q| q.name == g.name) {
            return Err(CaseError::invalid(
                key("name"),
                &g.name,
                "is used by another gauge",
            ));
        }
        if !g.x.is_finite() {
            return Err(CaseError::invalid(key("x"), g.x, "must be finite"));
        }
        let z = match (g.z, dimension) {
            (Some(z), 3) if z.is_finite() => Some(z),
            (Some(z), 3) => return Err(CaseError::invalid(key("z"), z, "must be finite")),
            (None, 3) => return Err(CaseError::missing(key("z"), "a 3D gauge needs its z")),
            (Some(z), _) => {
                return Err(CaseError::invalid(key("z"), z, "applies to 3D cases only"))
            }
            (None, _) => None,
        };
        let (tank, index) = tank_at(tanks, g.tank, key("tank"))?;
        inside_tank(key("x"), g.x, tank, index, 0)?;
        if let Some(z) = z {
            inside_tank(key("z"), z, tank, index, 2)?;
        }
        gauges.push(WaveGauge {
            name: g.name.clone(),
            x: g.x,
            z,
            floor: tank.inner_wall_rows(spacing)[1].0,
            reading: g.reading,
        });
    }
    Ok(gauges)
}

/// The pressure probes of `[[probes.pressure]]`: a wall probe on its wall's face below the wall's
/// top, a point probe within reach of the particles.
pub(super) fn probes(
    file: &ProbesFile,
    dimension: usize,
    spacing: f64,
    tanks: &[Tank],
    reach: &Reach,
) -> Result<Vec<PressureProbe>, CaseError> {
    let mut probes = Vec::new();
    for (k, p) in file.pressure.iter().enumerate() {
        let key = |name: &str| format!("probes.pressure[{k}].{name}");
        column_name(key("name"), &p.name)?;
        if probes.iter().any(|q: &PressureProbe| q.name == p.name) {
            return Err(CaseError::invalid(
                key("name"),
                &p.name,
                "is used by another probe",
            ));
        }
        let point = match (&p.point, &p.wall) {
            (Some(point), None) => {
                let point = vector(&key("point"), point.clone(), dimension)?;
                reach.check(key("point"), &point)?;
                point
            }
            (None, Some(wall)) => {
                let (tank, index) = tank_at(tanks, p.tank, key("tank"))?;
                let axis = match wall.as_str() {
                    "x_min" | "x_max" => 0,
                    "z_min" | "z_max" if dimension == 3 => 2,
                    _ => {
                        return Err(CaseError::invalid(
                            key("wall"),
                            wall,
                            "must be \"x_min\", \"x_max\" (or in 3D \"z_min\", \"z_max\")",
                        ))
                    }
                };
                let height = p.height.ok_or_else(|| {
                    CaseError::missing(
                        key("height"),
                        "a wall probe needs its height above the floor face",
                    )
                })?;
                let height = non_negative(&key("height"), height)?;
                let rows = tank.inner_wall_rows(spacing);
                let face = if wall.ends_with("min") {
                    rows[axis].0 + 0.5 * spacing
                } else {
                    rows[axis].1 - 0.5 * spacing
                };
                let mut point = vec![0.0; dimension];
                point[axis] = face;
                point[1] = rows[1].0 + 0.5 * spacing + height;
                if point[1] > tank.max[1] {
                    return Err(CaseError::invalid(
                        key("height"),
                        height,
                        format!(
                            "puts the probe at y = {} m, above the top of geometry.tank[{index}] at \
                             y = {} m (the height is in metres above the floor face)",
                            short(point[1]),
                            short(tank.max[1])
                        ),
                    ));
                }
                if dimension == 3 {
                    let other = 2 - axis;
                    point[other] = match p.across {
                        Some(a) if a.is_finite() => {
                            inside_tank(key("across"), a, tank, index, other)?;
                            a
                        }
                        Some(a) => {
                            return Err(CaseError::invalid(key("across"), a, "must be finite"))
                        }
                        None => 0.5 * (tank.min[other] + tank.max[other]),
                    };
                }
                point
            }
            _ => {
                return Err(CaseError::invalid(
                    key("point"),
                    &p.point,
                    "give either `point` or `wall` (with `height`), not both or neither",
                ))
            }
        };
        if p.wall.is_none() {
            let given = [
                ("height", p.height.map(|v| format!("{v:?}"))),
                ("across", p.across.map(|v| format!("{v:?}"))),
                ("tank", p.tank.map(|v| format!("{v:?}"))),
            ];
            if let Some((name, value)) = given.into_iter().find_map(|(name, v)| Some((name, v?))) {
                return Err(CaseError::Invalid {
                    key: key(name),
                    value,
                    reason: "applies to a wall probe (`wall = ...`) only".into(),
                });
            }
        }
        probes.push(PressureProbe {
            name: p.name.clone(),
            point,
        });
    }
    Ok(probes)
}
