//! Resolved options written back as case-file tables, so that a case changed from code keeps its
//! TOML text (which restarts, output headers and [`super::Case::replace`] use) in step with its
//! values.

use super::file::{PreconditionerFile, Preset};
use super::SchemeOptions;
use crate::pressure::{Preconditioner, Solver};
use toml::{Table, Value};

/// A value of one of the scheme's serialisable option types as TOML.
fn value(option: &impl serde::Serialize) -> Value {
    Value::try_from(option).expect("scheme options serialise to TOML")
}

fn pair(entries: [(&str, Value); 3]) -> Value {
    Value::Table(
        entries
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v))
            .collect(),
    )
}

/// The `[scheme]` table that resolves to `options` (every key set, `preset` as given).
pub(super) fn scheme_table(options: &SchemeOptions, preset: Preset) -> Value {
    let mut table = Table::new();
    table.insert("preset".into(), value(&preset));
    table.insert("weight".into(), value(&options.weight));
    table.insert(
        "radius".into(),
        pair([
            ("number_density", options.radius_number_density.into()),
            ("gradient", options.radius_gradient.into()),
            ("laplacian", options.radius_laplacian.into()),
        ]),
    );
    let mut collision = Table::new();
    collision.insert("distance".into(), options.collision_distance.into());
    collision.insert("restitution".into(), options.restitution.into());
    table.insert("collision".into(), Value::Table(collision));
    table.insert("surface_threshold".into(), options.surface_threshold.into());
    table.insert(
        "surface_detection".into(),
        value(&options.surface_detection),
    );
    table.insert("shifting".into(), value(&options.shifting));
    table.insert("compressibility".into(), options.compressibility.into());
    table.insert("source".into(), value(&options.source));
    table.insert("wall_reflection".into(), options.wall_reflection.into());
    table.insert(
        "pressure_gradient".into(),
        value(&options.pressure_gradient),
    );
    table.insert("laplacian".into(), value(&options.laplacian));
    table.insert(
        "surface_condition".into(),
        value(&options.surface_condition),
    );
    table.insert(
        "artificial_viscosity".into(),
        value(&options.artificial_viscosity),
    );
    table.insert("bulk_viscosity".into(), value(&options.bulk_viscosity));
    Value::Table(table)
}

/// The `[solver]` table that resolves to `solver`.
pub(super) fn solver_table(solver: &Solver) -> Value {
    let mut table = Table::new();
    match *solver {
        Solver::Direct => {
            table.insert("kind".into(), "direct".into());
        }
        Solver::ConjugateGradient {
            preconditioner,
            tolerance,
            max_iterations,
            warm_start,
        } => {
            let name = match preconditioner {
                Preconditioner::None => PreconditionerFile::None,
                Preconditioner::Jacobi => PreconditionerFile::Jacobi,
                Preconditioner::IncompleteCholesky => PreconditionerFile::Ic0,
                Preconditioner::Multigrid => PreconditionerFile::Multigrid,
            }
            .name();
            table.insert("kind".into(), "cg".into());
            table.insert("preconditioner".into(), name.into());
            table.insert("tolerance".into(), tolerance.into());
            let iterations = i64::try_from(max_iterations).unwrap_or(i64::MAX);
            table.insert("max_iterations".into(), iterations.into());
            table.insert("warm_start".into(), warm_start.into());
        }
    }
    Value::Table(table)
}

#[cfg(test)]
mod tests {
    use super::super::Case;
    use super::*;
    use std::path::Path;

    fn case() -> Case {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/dam_break_2d.toml");
        Case::from_path(&path).unwrap()
    }

    #[test]
    fn every_option_set_and_solver_survives_its_case_text() {
        let base = case();
        for (name, options) in SchemeOptions::option_sets() {
            let changed = base.with_scheme(&options).unwrap();
            assert_eq!(changed.scheme(), options, "option set {name}");
            // The text carries the change: a case read back from it has the same options.
            let reread = Case::from_toml(changed.source(), "c", Path::new(".")).unwrap();
            assert_eq!(reread.scheme(), options, "option set {name} read back");
        }
        for (name, solver) in Solver::variants() {
            let changed = base.with_solver(&solver).unwrap();
            assert_eq!(changed.solver(), solver, "solver {name}");
            assert_eq!(
                changed.scheme(),
                base.scheme(),
                "solver {name} keeps the scheme"
            );
        }
    }
}
