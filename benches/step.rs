//! Criterion benches: neighbour search, PPE assembly, CG per preconditioner, direct solve and the
//! whole step, on the book's dam break scaled to N particles, for each thread count.
//!
//! `cargo bench --bench step` runs 2D N ≈ 10⁴, 10⁵, 10⁶ and 3D N ≈ 10⁴, 10⁵ on 1 thread and on all
//! cores. Environment: `MPS_BENCH_THREADS=1,2,16` (thread counts), `MPS_BENCH_SIZES=2d:1e4,3d:1e4`
//! (a subset of sizes), `MPS_BENCH_SOLVERS=cg-multigrid,direct` (a subset of the solvers, which also
//! skips the others' untimed single solves).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use mps_core::case::Case;
use mps_core::free_surface::{classify, connect_to_surface, PressureRole};
use mps_core::pressure::{Preconditioner, PressureSystem, Solver, SolverWorkspace};
use mps_core::{with_simulation, DynSimulation, Simulation};
use std::path::Path;
use std::time::Duration;

/// The book's dam break (tank 1 × 0.6 [× 0.3], column 0.25 × 0.5 [× 0.3]) at the spacing that gives
/// about `n` particles in total.
fn dam_break(dimension: usize, n: f64) -> Case {
    // Particles per l0^-D: fluid 0.125 (2D) or 0.0375 (3D) m^D plus walls; measured ratios.
    let spacing = if dimension == 2 {
        (0.113 / n).sqrt()
    } else {
        (0.085 / n).cbrt()
    };
    let (tank, fluid) = if dimension == 2 {
        ("[1.0, 0.6]", "[0.25, 0.5]")
    } else {
        ("[1.0, 0.6, 0.3]", "[0.25, 0.5, 0.3]")
    };
    let zero = if dimension == 2 {
        "[0.0, 0.0]"
    } else {
        "[0.0, 0.0, 0.0]"
    };
    let text = format!(
        "dimension = {dimension}\nspacing = {spacing}\n[time]\nend = 10.0\nstep = {{ kind = \"adaptive\", max_dt = 0.001 }}\n\
         [[geometry.tank]]\nmin = {zero}\nmax = {tank}\n[[geometry.fluid]]\nmin = {zero}\nmax = {fluid}\n"
    );
    Case::from_toml(&text, "bench", Path::new(".")).expect("bench case")
}

fn thread_counts() -> Vec<usize> {
    match std::env::var("MPS_BENCH_THREADS") {
        Ok(list) => list
            .split(',')
            .map(|t| {
                t.trim()
                    .parse()
                    .expect("MPS_BENCH_THREADS: comma-separated integers")
            })
            .collect(),
        Err(_) => {
            let all = std::thread::available_parallelism().map_or(1, |n| n.get());
            if all > 1 {
                vec![1, all]
            } else {
                vec![1]
            }
        }
    }
}

fn sizes() -> Vec<(usize, f64)> {
    let all = vec![(2, 1e4), (2, 1e5), (2, 1e6), (3, 1e4), (3, 1e5)];
    match std::env::var("MPS_BENCH_SIZES") {
        Ok(list) => list
            .split(',')
            .map(|s| {
                let (d, n) = s
                    .trim()
                    .split_once("d:")
                    .expect("MPS_BENCH_SIZES entries look like 2d:1e5");
                (d.parse().expect("dimension"), n.parse().expect("size"))
            })
            .collect(),
        Err(_) => all,
    }
}

fn bench_simulation<const D: usize>(
    c: &mut Criterion,
    sim: &mut Simulation<D>,
    label: &str,
    threads: usize,
) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        for _ in 0..5 {
            sim.step().expect("warm-up step");
        }
    });
    let id = |name: &str| BenchmarkId::new(name, format!("{label}/threads={threads}"));
    let p = sim.parameters().clone();
    let particles = sim.particles().clone();
    let active: Vec<bool> = particles.kind.iter().map(|k| k.is_active()).collect();
    let mut group = c.benchmark_group("mps");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));

    let mut grid = mps_core::neighbours::CellGrid::<D>::new();
    let mut list = mps_core::neighbours::NeighbourList::default();
    // Searched once here as well: a filter that skips the neighbour bench must leave a list for the
    // benches below.
    pool.install(|| grid.search(&particles.position, &active, p.laplacian.radius, &mut list));
    group.bench_function(id("neighbours"), |b| {
        b.iter(|| {
            pool.install(|| {
                grid.search(&particles.position, &active, p.laplacian.radius, &mut list)
            })
        })
    });

    let mut role = vec![PressureRole::Excluded; particles.len()];
    let mut connected = vec![false; particles.len()];
    classify(
        &particles.kind,
        &particles.number_density,
        p.surface_threshold * p.reference.n0_density,
        &mut role,
    );
    connect_to_surface(
        &particles.position,
        &list,
        &role,
        p.laplacian.radius,
        &mut connected,
        &mut Vec::new(),
    );
    let source: Vec<f64> = particles
        .number_density
        .iter()
        .map(|n| 0.2e6 * (n - p.reference.n0_density) / p.reference.n0_density)
        .collect();
    let mut system = PressureSystem::default();
    let dt = 1e-4;
    let assemble = |system: &mut PressureSystem| {
        pool.install(|| {
            system.assemble(
                &p.pressure_coefficients(),
                dt,
                &particles.position,
                &list,
                &role,
                &connected,
                &source,
            )
        })
    };
    // Assembled once here as well, for a filter that skips the assembly bench.
    assemble(&mut system);
    group.bench_function(id("assembly"), |b| b.iter(|| assemble(&mut system)));

    // Every option's iteration count at every size; criterion timing where one solve takes < 2 s
    // (the others print their single timed solve).
    let mut workspace = SolverWorkspace::default();
    let mut solution = Vec::new();
    let cg = |preconditioner| Solver::ConjugateGradient {
        preconditioner,
        tolerance: 1e-8,
        max_iterations: 100_000,
        warm_start: false,
    };
    let solvers = [
        ("cg-jacobi", cg(Preconditioner::Jacobi)),
        ("cg-ic0", cg(Preconditioner::IncompleteCholesky)),
        ("cg-multigrid", cg(Preconditioner::Multigrid)),
        ("direct", Solver::Direct),
    ];
    let chosen = std::env::var("MPS_BENCH_SOLVERS").ok();
    let chosen = |name: &str| {
        chosen
            .as_ref()
            .is_none_or(|list| list.split(',').any(|s| s.trim() == name))
    };
    for (name, solver) in solvers {
        if !chosen(name) || solver == Solver::Direct && (D == 3 || system.len() > 300_000) {
            continue;
        }
        let clock = std::time::Instant::now();
        let iterations = pool
            .install(|| solver.solve(&system, &mut workspace, &mut solution))
            .expect("solve")
            .iterations;
        let seconds = clock.elapsed().as_secs_f64();
        eprintln!("{label}/threads={threads}: {} unknowns, {name}: {iterations} iterations at 1e-8, one solve {seconds:.3} s", system.len());
        if seconds < 2.0 {
            group.bench_function(id(name), |b| {
                b.iter(|| {
                    pool.install(|| {
                        solver
                            .solve(&system, &mut workspace, &mut solution)
                            .expect("solve")
                    })
                })
            });
        }
    }
    group.bench_function(id("step"), |b| {
        b.iter(|| pool.install(|| sim.step().expect("step")))
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    for (dimension, n) in sizes() {
        let case = dam_break(dimension, n);
        for threads in thread_counts() {
            let mut simulation = DynSimulation::from_case(&case);
            with_simulation!(&mut simulation, sim => {
                let label = format!("{dimension}d-N={}", sim.particles().len());
                bench_simulation(c, sim, &label, threads);
            });
        }
    }
}

criterion_group!(step, benches);
criterion_main!(step);
