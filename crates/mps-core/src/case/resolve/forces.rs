//! The `[[probes.force]]` tables resolved: each one's wetted face elements
//! ([`crate::forces`]), refused when it names no solid of the case or no face of it is wetted.

use super::super::geometry::{Side, Solids};
use super::probes::{column_name, tank_at};
use crate::case::file::ProbesFile;
use crate::error::CaseError;
use crate::forces::ForceProbe;

/// A tank wall's name in a case file and its side.
fn side(wall: &str, dimension: usize) -> Option<Side> {
    let (axis, upper) = match wall {
        "x_min" => (0, false),
        "x_max" => (0, true),
        "floor" => (1, false),
        "lid" => (1, true),
        "z_min" if dimension == 3 => (2, false),
        "z_max" if dimension == 3 => (2, true),
        _ => return None,
    };
    Some(Side { axis, upper })
}

/// The force probes of `[[probes.force]]`, in their order.
pub(super) fn forces(
    file: &ProbesFile,
    dimension: usize,
    spacing: f64,
    solids: &Solids,
) -> Result<Vec<ForceProbe>, CaseError> {
    let mut forces: Vec<ForceProbe> = Vec::new();
    for (k, f) in file.force.iter().enumerate() {
        let key = |name: &str| format!("probes.force[{k}].{name}");
        column_name(key("name"), &f.name)?;
        if forces.iter().any(|q| q.name == f.name) {
            return Err(CaseError::invalid(
                key("name"),
                &f.name,
                "is used by another force probe",
            ));
        }
        let (solid, elements) = match (&f.wall, f.obstacle) {
            (Some(wall), None) => {
                let (tank, index) = tank_at(solids.tanks, f.tank, key("tank"))?;
                let walls = if dimension == 3 {
                    "\"floor\", \"lid\", \"x_min\", \"x_max\", \"z_min\" or \"z_max\""
                } else {
                    "\"floor\", \"lid\", \"x_min\" or \"x_max\""
                };
                let side = side(wall, dimension).ok_or_else(|| {
                    CaseError::invalid(key("wall"), wall, format!("must be {walls}"))
                })?;
                if side
                    == (Side {
                        axis: 1,
                        upper: true,
                    })
                    && !tank.closed_top
                {
                    return Err(CaseError::invalid(
                        key("wall"),
                        wall,
                        format!("geometry.tank[{index}] has an open top, no lid"),
                    ));
                }
                let elements = match dimension {
                    2 => tank.face_elements::<2>(side, spacing, solids),
                    _ => tank.face_elements::<3>(side, spacing, solids),
                };
                (format!("geometry.tank[{index}] {wall}"), elements)
            }
            (None, Some(index)) => {
                let obstacle = solids.obstacles.get(index).ok_or_else(|| {
                    CaseError::invalid(
                        key("obstacle"),
                        index,
                        format!("there are {} obstacles", solids.obstacles.len()),
                    )
                })?;
                if let Some(tank) = f.tank {
                    return Err(CaseError::invalid(
                        key("tank"),
                        tank,
                        "applies to a tank's wall (`wall = ...`) only",
                    ));
                }
                let elements = match dimension {
                    2 => obstacle.face_elements::<2>(spacing, solids),
                    _ => obstacle.face_elements::<3>(spacing, solids),
                };
                (format!("geometry.obstacle[{index}]"), elements)
            }
            _ => {
                return Err(CaseError::invalid(
                    key("wall"),
                    &f.wall,
                    "give either `wall` (a tank's wall) or `obstacle`, not both or neither",
                ))
            }
        };
        if elements.is_empty() {
            return Err(CaseError::Invalid {
                key: format!("probes.force[{k}]"),
                value: solid,
                reason: "has no face where fluid can be: every face lies against a wall or \
                         another obstacle"
                    .into(),
            });
        }
        forces.push(ForceProbe {
            name: f.name.clone(),
            solid,
            elements,
            area: spacing.powi(dimension as i32 - 1),
        });
    }
    Ok(forces)
}
