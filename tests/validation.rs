//! Validation against Martin & Moyce (1952), n² = 2 (`tests/data/martin_moyce_1952_n2_front.csv`,
//! `…_height.csv`), with the default scheme, as `mps_core::martin_moyce` compares.
//!
//! Front rule: the largest x of a fluid particle with another fluid particle within 2.1 l0, measured
//! from the inner wall row (see `mps_core::measures`). The targets are a shifted front error
//! (+0.175, the experiment's release delay) ≤ 3 %, raw ≤ 10 %, not growing with a/l0, height
//! ≤ 5 %. The default meets them at a/l0 = 40, and its error falls as the spacing is refined; at
//! a/l0 = 10, where the shifted error is over 3 %, the guard is the figure measured
//! (`docs/validation.md` §4) plus 1 percentage point.

mod common;

use mps_core::case::SchemeOptions;
use mps_core::martin_moyce::{end_time, Curves, Errors, WIDTH as A};
use mps_core::Simulation;

/// Percentage points added to a measured figure to make its guard.
const MARGIN: f64 = 1.0;

/// The shipped case with `scheme` at `a/l0 = ratio`, run to [`end_time`]: the errors of its front
/// and column height.
fn errors(scheme: &SchemeOptions, ratio: f64) -> Errors {
    let case = common::with(
        &common::shipped_case("martin_moyce_2d.toml"),
        &[
            ("spacing", (A / ratio).into()),
            ("time.end", end_time(9.8).into()),
        ],
    );
    let case = common::with_scheme(&case, scheme);
    let mut curves = Curves::new(&case);
    let mut sim = Simulation::<2>::from_case(&case);
    while !sim.finished() {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        curves.record(sim.time(), sim.particles());
    }
    let data = |name: &str| -> Vec<(f64, f64)> {
        common::csv_rows(name)
            .iter()
            .map(|r| (r[0].parse().unwrap(), r[1].parse().unwrap()))
            .collect()
    };
    let e = curves.errors(
        &data("martin_moyce_1952_n2_front.csv"),
        &data("martin_moyce_1952_n2_height.csv"),
    );
    eprintln!(
        "Martin & Moyce n²=2, a/l0 = {ratio:.0}: front {:.2} % raw, {:.2} % with the +0.175 shift; height {:.2} %",
        e.raw, e.shifted, e.height
    );
    e
}

/// At a/l0 = 10 and 20: the height within 5 %, the raw front within 10 %, the shifted front within
/// 3 % at a/l0 = 20 and within the measured 3.59 % plus the margin at 10, and the shifted error at
/// 20 not larger than at 10.
#[test]
fn martin_moyce_with_the_default_at_a_over_l0_10_and_20() {
    let default = SchemeOptions::DEFAULT;
    let (coarse, fine) = (errors(&default, 10.0), errors(&default, 20.0));
    for (ratio, e) in [(10, &coarse), (20, &fine)] {
        assert!(
            e.height <= 5.0,
            "a/l0 = {ratio}: height error {:.2} %",
            e.height
        );
        assert!(
            e.raw <= 10.0,
            "a/l0 = {ratio}: raw front error {:.2} %",
            e.raw
        );
    }
    assert!(
        coarse.shifted <= 3.59 + MARGIN,
        "a/l0 = 10: shifted front error {:.2} %",
        coarse.shifted
    );
    assert!(
        fine.shifted <= 3.0,
        "a/l0 = 20: shifted front error {:.2} %",
        fine.shifted
    );
    assert!(
        fine.shifted <= coarse.shifted,
        "the shifted front error grows from {:.2} % at a/l0 = 10 to {:.2} % at 20",
        coarse.shifted,
        fine.shifted
    );
}

/// Slow (minutes): the finest resolution against the coarsest, run on demand with `--ignored`:
/// every Martin & Moyce target.
#[test]
#[ignore = "slow validation run: scripts/test.sh -- --ignored"]
fn martin_moyce_with_the_default_at_a_over_l0_40() {
    let default = SchemeOptions::DEFAULT;
    let (coarse, e) = (errors(&default, 10.0), errors(&default, 40.0));
    assert!(e.height <= 5.0, "height error {:.2} %", e.height);
    assert!(e.raw <= 10.0, "raw front error {:.2} %", e.raw);
    assert!(e.shifted <= 3.0, "shifted front error {:.2} %", e.shifted);
    assert!(
        e.shifted <= coarse.shifted,
        "the shifted front error grows from {:.2} % at a/l0 = 10 to {:.2} % at 40",
        coarse.shifted,
        e.shifted
    );
}
