//! The scorecard of the validation matrix: each option set against the accuracy targets of the
//! new default (`docs/validation.md` §7), pass or fail per target group.

use super::Row;
use mps_core::signal::SensorMeasures;
use mps_core::still_water::StillWaterFigures;
use std::fmt::Write as _;

/// One target: its short name and whether it is met (`None`: not measured, the run tripped).
type Check = (&'static str, Option<bool>);

/// The targets of one group.
struct Group {
    name: &'static str,
    checks: Vec<Check>,
}

fn all(measures: &[SensorMeasures], f: impl Fn(usize, &SensorMeasures) -> bool) -> bool {
    measures.iter().enumerate().all(|(k, m)| f(k, m))
}

/// Lobovsky at one Δt: fluctuation ≤ 0.1, plateau within 15 % of the experiment's, impact
/// within 0.1 of it, at every sensor.
fn lobovsky(
    name: &'static str,
    run: &Result<Vec<SensorMeasures>, String>,
    experiment: &[SensorMeasures],
) -> Group {
    let m = run.as_ref().ok();
    let check = |f: &dyn Fn(usize, &SensorMeasures) -> bool| m.map(|m| all(m, f));
    Group {
        name,
        checks: vec![
            ("fluctuation ≤ 0.1", check(&|_, s| s.fluctuation <= 0.1)),
            (
                "plateau ±15 %",
                check(&|k, s| (s.plateau / experiment[k].plateau - 1.0).abs() <= 0.15),
            ),
            (
                "impact ±0.1",
                check(&|k, s| match (s.impact, experiment[k].impact) {
                    (Some(a), Some(b)) => (a - b).abs() <= 0.1,
                    _ => false,
                }),
            ),
        ],
    }
}

fn groups(
    r: &Row,
    experiment: &[SensorMeasures],
    p1_impact: f64,
    legacy_cost: Option<f64>,
) -> Vec<Group> {
    let still = r.still.as_ref().ok();
    let s = |f: &dyn Fn(&StillWaterFigures) -> bool| still.map(f);
    let halving = match (&r.lobovsky.coarse, &r.lobovsky.half) {
        (Ok(a), Ok(b)) => {
            let change = |f: &dyn Fn(&SensorMeasures) -> f64, limit: f64| {
                Some(
                    a.iter()
                        .zip(b)
                        .all(|(x, y)| (f(y) / f(x) - 1.0).abs() < limit),
                )
            };
            vec![
                ("fluctuation change < 20 %", change(&|m| m.fluctuation, 0.2)),
                ("plateau change < 5 %", change(&|m| m.plateau, 0.05)),
            ]
        }
        _ => vec![
            ("fluctuation change < 20 %", None),
            ("plateau change < 5 %", None),
        ],
    };
    let mm: Vec<_> = r.mm.iter().filter_map(|(_, m)| m.as_ref().ok()).collect();
    let mm_ok = mm.len() == r.mm.len();
    let finest = mm.last().filter(|_| mm_ok);
    let first = mm.first().filter(|_| mm_ok);
    let spheric = r.spheric.first().and_then(|(_, m)| m.as_ref().ok());
    let thesis = r.thesis.as_ref().ok();
    vec![
        Group {
            name: "still water",
            checks: vec![
                ("speed < 0.05 √(gH)", s(&|s| s.speed < s.speed_limit)),
                ("bottom mean ±1 %", s(&|s| s.bottom_error.abs() <= 1.0)),
                ("noise ≤ 2 %", s(&|s| s.bottom_noise <= 2.0)),
                ("drift < 0.2 l0", s(&|s| s.drift.abs() < 0.2)),
            ],
        },
        lobovsky("Lobovsky 1 ms", &r.lobovsky.coarse, experiment),
        lobovsky("Lobovsky 0.5 ms", &r.lobovsky.half, experiment),
        Group {
            name: "Δt halved",
            checks: halving,
        },
        Group {
            name: "Martin & Moyce",
            checks: vec![
                ("shifted ≤ 3 % (finest)", finest.map(|m| m[1] <= 3.0)),
                ("raw ≤ 10 % (finest)", finest.map(|m| m[0] <= 10.0)),
                (
                    "not growing with a/l0",
                    first.zip(finest).map(|(a, b)| b[1] <= a[1]),
                ),
                (
                    "height ≤ 5 %",
                    mm_ok.then(|| mm.iter().all(|m| m[2] <= 5.0)),
                ),
            ],
        },
        Group {
            name: "SPHERIC",
            checks: vec![
                ("H2 ≤ 10 %", spheric.map(|m| m[0] <= 10.0)),
                ("H4 ≤ 10 %", spheric.map(|m| m[1] <= 10.0)),
                (
                    "P1 impact ±0.05 s",
                    spheric.map(|m| (m[2] - p1_impact).abs() <= 0.05),
                ),
            ],
        },
        Group {
            name: "thesis case",
            checks: vec![
                (
                    "robust to 2 s",
                    Some(thesis.is_some_and(|t| t.speed <= 9.39)),
                ),
                (
                    "cost ≤ 1.5 × legacy",
                    r.cost.zip(legacy_cost).map(|(t, c)| t <= 1.5 * c),
                ),
            ],
        },
    ]
}

/// The scorecard: per set, the targets met in each group and the total, then what it misses.
/// `experiment`: the Lobovsky sensors' measures; `p1_impact`: SPHERIC P1's impact time [s].
pub fn scorecard(
    rows: &[Row],
    experiment: &[SensorMeasures],
    p1_impact: f64,
    legacy_cost: Option<f64>,
) -> String {
    let mut t = String::new();
    let Some(first) = rows.first() else {
        return t;
    };
    let example = groups(first, experiment, p1_impact, legacy_cost);
    let names: Vec<&str> = example.iter().map(|g| g.name).collect();
    let _ = writeln!(
        t,
        "| set | {} | total | missed |\n|---|{}---|---|",
        names.join(" | "),
        "---|".repeat(names.len())
    );
    for r in rows {
        let groups = groups(r, experiment, p1_impact, legacy_cost);
        let (mut met, mut total, mut missed) = (0, 0, Vec::new());
        let cells: Vec<String> = groups
            .iter()
            .map(|g| {
                let passed = g.checks.iter().filter(|c| c.1 == Some(true)).count();
                met += passed;
                total += g.checks.len();
                for (name, ok) in &g.checks {
                    if *ok != Some(true) {
                        missed.push(format!("{}: {name}", g.name));
                    }
                }
                format!("{passed}/{}", g.checks.len())
            })
            .collect();
        let _ = writeln!(
            t,
            "| {} | {} | {met}/{total} | {} |",
            r.name,
            cells.join(" | "),
            missed.join("; ")
        );
    }
    t
}
