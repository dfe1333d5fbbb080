//! Scheme-level tests: the pressure system, thread-count determinism, hydrostatics.

mod common;

use mps_core::case::{Case, SchemeOptions};
use mps_core::pressure::{Preconditioner, Solver, SolverWorkspace};
use mps_core::still_water::{StillWater, StillWaterFigures};
use mps_core::Simulation;

fn book_case() -> Case {
    common::shipped_case("dam_break_2d_book.toml")
}

#[test]
fn ppe_matrix_is_symmetric_with_positive_diagonal_and_cg_matches_cholesky() {
    // The book case (295 unknowns: multigrid is a direct solve there) and the thesis case
    // (about 1500 unknowns: three multigrid levels).
    ppe_check(&book_case(), 150);
    ppe_check(&common::shipped_case("dam_break_2d.toml"), 1000);
}

fn ppe_check(case: &Case, min_unknowns: usize) {
    let mut sim = Simulation::<2>::from_case(case);
    for _ in 0..30 {
        sim.step().unwrap();
    }
    let system = &sim.workspace().system;
    assert!(
        system.len() > min_unknowns,
        "{} unknowns at step 30",
        system.len()
    );
    let a = system.matrix().to_dense();
    let n = system.len();
    for i in 0..n {
        assert!(a[(i, i)] > 0.0, "diagonal {i} = {}", a[(i, i)]);
        for j in 0..n {
            assert_eq!(a[(i, j)], a[(j, i)], "A[{i},{j}] != A[{j},{i}]");
        }
    }
    let mut workspace = SolverWorkspace::default();
    let mut direct = Vec::new();
    Solver::Direct
        .solve(system, &mut workspace, &mut direct)
        .unwrap();
    assert!(direct.iter().any(|&d| d != 0.0));
    for preconditioner in [
        Preconditioner::None,
        Preconditioner::Jacobi,
        Preconditioner::IncompleteCholesky,
        Preconditioner::Multigrid,
    ] {
        let cg = Solver::ConjugateGradient {
            preconditioner,
            tolerance: 1e-10,
            max_iterations: 10_000,
            warm_start: false,
        };
        let mut iterative = Vec::new();
        let report = cg.solve(system, &mut workspace, &mut iterative).unwrap();
        let error = relative_difference(&iterative, &direct);
        eprintln!(
            "{n} unknowns, {preconditioner:?}: {} iterations, ‖p − p_direct‖/‖p_direct‖ = {error:e}",
            report.iterations
        );
        assert!(error <= 1e-6, "{preconditioner:?}");
        assert!(report.relative_residual <= 1e-10);
    }
}

/// `‖p − p_direct‖/‖p_direct‖`.
fn relative_difference(p: &[f64], direct: &[f64]) -> f64 {
    let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x * x).sum::<f64>().sqrt();
    norm(&mut p.iter().zip(direct).map(|(a, b)| a - b)) / norm(&mut direct.iter().copied())
}

/// The thesis geometry at l0 = 2.5 mm, Δt = 0.25 ms (23 552 particles, about 2.1·10⁴ pressure
/// unknowns: five multigrid levels).
fn fine_thesis_case() -> Case {
    common::with(
        &common::shipped_case("dam_break_2d.toml"),
        &[
            ("spacing", 0.0025.into()),
            ("time.step", common::fixed_step(2.5e-4)),
        ],
    )
}

/// On [`fine_thesis_case`], where the W-cycle visits three levels twice, multigrid-preconditioned CG
/// agrees with sparse Cholesky.
#[test]
fn multigrid_cg_matches_cholesky_with_five_levels() {
    let case = fine_thesis_case();
    let mut sim = Simulation::<2>::from_case(&case);
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let system = &sim.workspace().system;
    assert!(system.len() > 20_000, "{} unknowns", system.len());
    let mut workspace = SolverWorkspace::default();
    let (mut direct, mut iterative) = (Vec::new(), Vec::new());
    Solver::Direct
        .solve(system, &mut workspace, &mut direct)
        .unwrap();
    let cg = Solver::ConjugateGradient {
        preconditioner: Preconditioner::Multigrid,
        tolerance: 1e-10,
        max_iterations: 200,
        warm_start: false,
    };
    let report = cg.solve(system, &mut workspace, &mut iterative).unwrap();
    let error = relative_difference(&iterative, &direct);
    eprintln!(
        "{} unknowns, multigrid: {} iterations, ‖p − p_direct‖/‖p_direct‖ = {error:e}",
        system.len(),
        report.iterations
    );
    assert!(error <= 1e-6);
    assert!(report.relative_residual <= 1e-10);
}

/// Bitwise state after `steps` steps on `threads` threads.
fn state_after(case: &Case, steps: usize, threads: usize) -> Vec<u64> {
    common::with_threads(threads, || {
        let mut sim = Simulation::<2>::from_case(case);
        for _ in 0..steps {
            sim.step().unwrap();
        }
        let p = &sim.particles();
        let mut bits = Vec::new();
        for i in 0..p.len() {
            bits.extend(
                p.position[i]
                    .iter()
                    .chain(p.velocity[i].iter())
                    .map(|x| x.to_bits()),
            );
            bits.push(p.pressure[i].to_bits());
            bits.push(p.number_density[i].to_bits());
        }
        bits
    })
}

/// Thread counts compared with one thread: two, an odd count and the device machine's 16 (more
/// threads than this machine's cores still split every loop as they would there).
const THREAD_COUNTS: [usize; 3] = [2, 5, 16];

/// Whether `case` gives the same bits after `steps` steps on one thread as on each of
/// [`THREAD_COUNTS`]; the first count that differs.
fn thread_count_that_differs(case: &Case, steps: usize) -> Option<usize> {
    let one = state_after(case, steps, 1);
    THREAD_COUNTS
        .into_iter()
        .find(|&threads| state_after(case, steps, threads) != one)
}

#[test]
fn results_are_bitwise_identical_for_any_thread_count() {
    for solver in common::every_solver() {
        let case = common::with_scheme(&book_case(), &mps_core::case::SchemeOptions::DEFAULT);
        let case = case.with_solver(&solver).unwrap();
        assert_eq!(
            thread_count_that_differs(&case, 60),
            None,
            "{solver:?} differs from one thread"
        );
    }
    for (name, scheme) in SchemeOptions::option_sets() {
        let case = common::with_scheme(&book_case(), &scheme);
        assert_eq!(
            thread_count_that_differs(&case, 60),
            None,
            "option set {name} differs from one thread"
        );
    }
}

/// The multigrid on a system large enough for its loops to split across threads (2·10⁴ unknowns,
/// more than one task of rows on the two finest levels) and deep enough for the W-cycle's second
/// visits: [`fine_thesis_case`], 10 steps.
#[test]
fn multigrid_results_are_bitwise_identical_for_any_thread_count_at_20k_unknowns() {
    assert_eq!(
        thread_count_that_differs(&fine_thesis_case(), 10),
        None,
        "multigrid differs from one thread"
    );
}

/// Runs a hydrostatic case in `D` dimensions, measuring from t = `settle` on as the validation
/// matrix does ([`StillWater`]: the bottom row's error and noise in % of ρgh), and prints the
/// figures.
fn hydrostatic<const D: usize>(case: Case, settle: f64) -> StillWaterFigures {
    let mut sim = Simulation::<D>::from_case(&case);
    let mut still = StillWater::of(&sim, settle).unwrap_or_else(|e| panic!("{e}"));
    while !sim.finished() {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        still.record(sim.time(), sim.particles().into());
    }
    assert!(
        sim.time() - settle >= 0.5 - 1e-9,
        "average over at least 0.5 s"
    );
    let f = still.figures().expect("samples after settling");
    eprintln!(
        "{D}D hydrostatic from {settle} s: bottom-row pressure {:+.2} % of ρgh (noise {:.2} %), max speed {:.4} m/s (limit {:.4}), surface drift {:+.2} l0 (highest particle), {:+.2} l0 (columns' mean)",
        f.bottom_error, f.bottom_noise, f.speed, f.speed_limit, f.top_drift, f.drift
    );
    f
}

/// The bottom-row pressure within 5 % of ρgh.
fn assert_hydrostatic_pressure(result: &StillWaterFigures) {
    assert!(
        result.bottom_error.abs() <= 5.0,
        "bottom-row pressure off by {:.2} %",
        result.bottom_error
    );
}

/// The still-water target for the bottom-row mean: within 1 % of ρgh (in %).
const BOTTOM_ROW_TARGET: f64 = 1.0;

/// The guard on the coarse 3D tank's (H/l0 = 8) bottom-row mean, which misses the target:
/// measured +1.22 % from 3 s and +1.36 % over 1–10 s, guarded at 1.5 %.
const COARSE_3D_GUARD: f64 = 1.5;

/// The default scheme (variational gradient, number-density radius 3.1 l0, weakly compressible
/// pressure equation, empty-space surface condition, artificial viscosity, bulk viscosity; the
/// shipped `cases/hydrostatic_2d.toml` and `_3d.toml` state them explicitly) holds still water to
/// the still-water targets: after settling, the bottom-row pressure within `error_limit` % of ρgh
/// ([`BOTTOM_ROW_TARGET`], or [`COARSE_3D_GUARD`] for the coarse 3D tank), its noise (std over
/// time) at most 2 % of ρgh, the fluid slower than 0.05·sqrt(g·H) and the highest fluid particle
/// within 0.2 l0 of its start (docs/validation.md §5).
fn assert_still_water(result: StillWaterFigures, error_limit: f64) {
    assert!(
        result.bottom_error.abs() <= error_limit,
        "bottom-row pressure off by {:.2} %",
        result.bottom_error
    );
    assert!(
        result.bottom_noise <= 2.0,
        "bottom-row noise {:.2} % of ρgh",
        result.bottom_noise
    );
    assert!(
        result.speed < result.speed_limit,
        "max speed {} m/s after settling (limit {})",
        result.speed,
        result.speed_limit
    );
    assert!(
        result.top_drift.abs() < 0.2,
        "surface drift {} l0",
        result.top_drift
    );
}

/// A shipped hydrostatic case, checked to carry the default scheme's options.
fn default_hydrostatic(name: &str) -> Case {
    let case = common::shipped_case(name);
    assert_eq!(
        case.scheme(),
        SchemeOptions::DEFAULT,
        "{name} states the default's options"
    );
    case
}

#[test]
fn default_scheme_still_water_settles_to_rho_g_h_2d() {
    assert_still_water(
        hydrostatic::<2>(default_hydrostatic("hydrostatic_2d.toml"), 2.0),
        BOTTOM_ROW_TARGET,
    );
}

#[test]
fn default_scheme_still_water_settles_to_rho_g_h_3d() {
    assert_still_water(
        hydrostatic::<3>(default_hydrostatic("hydrostatic_3d.toml"), 3.0),
        COARSE_3D_GUARD,
    );
}

/// A shipped hydrostatic case with the default's options, run for the targets' 10 s.
fn ten_seconds(name: &str) -> Case {
    common::with(&default_hydrostatic(name), &[("time.end", 10.0.into())])
}

/// The still-water targets over the full 10 s, measured from t = 1 s as the validation matrix
/// measures them (docs/validation.md §5): the CI tests above measure after the start from the
/// lattice has settled, over shorter runs.
#[test]
#[ignore = "10 s of still water (about 2 minutes): run with --ignored"]
fn default_scheme_still_water_holds_for_ten_seconds_2d() {
    assert_still_water(
        hydrostatic::<2>(ten_seconds("hydrostatic_2d.toml"), 1.0),
        BOTTOM_ROW_TARGET,
    );
}

/// The same in 3D: every target but the bottom-row mean (measured +1.36 % from 1 s, guarded at
/// 1.5 %; docs/validation.md §5).
#[test]
#[ignore = "10 s of still water in 3D (about 2 minutes): run with --ignored"]
fn default_scheme_still_water_holds_for_ten_seconds_3d() {
    assert_still_water(
        hydrostatic::<3>(ten_seconds("hydrostatic_3d.toml"), 1.0),
        COARSE_3D_GUARD,
    );
}

/// The 3D tank at twice the resolution (l0 = 0.0125 m, H/l0 = 16, Δt = 1 ms), over the same
/// 10 s from t = 1 s: every still-water target, the bottom-row mean within the 1 % the coarse
/// tank misses (measured −0.37 %; docs/validation.md §5).
#[test]
#[ignore = "10 s of still water in 3D at l0 = 0.0125 m (about 12 minutes): run with --ignored"]
fn default_scheme_still_water_holds_for_ten_seconds_3d_at_twice_the_resolution() {
    let case = common::with(
        &ten_seconds("hydrostatic_3d.toml"),
        &[("spacing", 0.0125.into()), ("time.step.dt", 0.001.into())],
    );
    assert_still_water(hydrostatic::<3>(case, 1.0), BOTTOM_ROW_TARGET);
}

/// The empty-space surface condition keeps a resting column's surface where it started: after
/// 2.5 s the highest fluid particle of the 2D tank is within 0.2 l0 of its start (the still-water
/// drift target), where the book's Dirichlet condition with the same options otherwise
/// (`variational_number_density`) lets it sink by more than 0.3 l0 (measured 0.41 l0;
/// docs/validation.md §5).
#[test]
fn empty_space_condition_holds_the_still_water_surface_2d() {
    let set = |name: &str| SchemeOptions::option_set(name).unwrap();
    let drift = |scheme: SchemeOptions| {
        let case = common::with_scheme(&common::shipped_case("hydrostatic_2d.toml"), &scheme);
        let case = common::with(&case, &[("time.end", 2.5.into())]);
        hydrostatic::<2>(case, 2.0).top_drift
    };
    let empty = drift(set("empty_space"));
    let dirichlet = drift(set("variational_number_density"));
    eprintln!(
        "surface drift after 2.5 s: empty space {empty:+.2} l0, Dirichlet {dirichlet:+.2} l0"
    );
    assert!(empty.abs() < 0.2, "empty space: drift {empty} l0");
    assert!(dirichlet < -0.3, "Dirichlet: drift {dirichlet} l0");
}

/// A shipped hydrostatic case with the `legacy` scheme instead of its own options, over `end`
/// seconds.
fn legacy_scheme(name: &str, end: f64) -> Case {
    let case = common::with_scheme(&common::shipped_case(name), &SchemeOptions::LEGACY);
    common::with(&case, &[("time.end", end.into())])
}

#[test]
fn legacy_scheme_hydrostatic_pressure_matches_rho_g_h_2d() {
    assert_hydrostatic_pressure(&hydrostatic::<2>(
        legacy_scheme("hydrostatic_2d.toml", 1.5),
        0.5,
    ));
}

#[test]
fn legacy_scheme_hydrostatic_pressure_matches_rho_g_h_3d() {
    assert_hydrostatic_pressure(&hydrostatic::<3>(
        legacy_scheme("hydrostatic_3d.toml", 1.0),
        0.4,
    ));
}

/// Known failure, kept visible: in still water the `legacy` (and the book's) scheme's particle
/// motion grows exponentially through the whole tank from t ≈ 0.2 s while the fluid's centroid
/// rises (energy is injected; max speed ≈ 0.4 m/s in 2D and 3D against the limit 0.05·sqrt(g·H)
/// ≈ 0.07 m/s): the minimum-pressure gradient's background repulsion makes the square lattice's
/// alternate-row shear mode unstable, and the disordered state it reaches keeps moving at about
/// sqrt(2 g l0). The shipped cases' options hold it (tests above); see docs/validation.md §5.
#[test]
#[ignore = "known failure of the legacy scheme in still water: run with --ignored"]
fn legacy_scheme_still_water_stays_still_2d() {
    let result = hydrostatic::<2>(legacy_scheme("hydrostatic_2d.toml", 1.5), 0.5);
    assert!(
        result.speed < result.speed_limit,
        "max speed {} m/s",
        result.speed
    );
}

#[test]
#[ignore = "known failure of the legacy scheme in still water: run with --ignored"]
fn legacy_scheme_still_water_stays_still_3d() {
    let result = hydrostatic::<3>(legacy_scheme("hydrostatic_3d.toml", 1.0), 0.4);
    assert!(
        result.speed < result.speed_limit,
        "max speed {} m/s",
        result.speed
    );
}
