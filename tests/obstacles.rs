//! Obstacles (`[[geometry.obstacle]]`): their particles, their refusal under fluid, and the wall
//! reflection that keeps fluid out of them in a dam break, and the force probe on one held in
//! still water.

mod common;

use mps_core::case::Case;
use mps_core::{ParticleKind, Simulation, Vector};

/// Fluid centres inside the obstacle's faces (half a spacing outside its outer rows) after each
/// step of `case` up to `end`: the largest count seen.
fn most_inside(case: &Case) -> usize {
    let l0 = case.spacing();
    let rows = case.obstacles()[0].outer_rows(l0);
    let mut sim = Simulation::<2>::from_case(case);
    let mut most = 0;
    while !sim.finished() {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        let s = sim.particles();
        let inside = (0..s.len())
            .filter(|&i| s.kind[i] == ParticleKind::Fluid)
            .filter(|&i| {
                let x: Vector<2> = s.position[i];
                (0..2).all(|d| x[d] > rows[d].0 - 0.5 * l0 && x[d] < rows[d].1 + 0.5 * l0)
            })
            .count();
        most = most.max(inside);
    }
    most
}

#[test]
fn the_surge_over_an_obstacle_leaves_no_fluid_inside_it() {
    let base = common::shipped_case("dam_break_obstacle_2d.toml");
    let case = common::with(&base, &[("time.end", 0.8.into())]);
    let s = Simulation::<2>::from_case(&case);
    let bare = Simulation::<2>::from_case(&common::shipped_case("dam_break_2d.toml"));
    let count = |s: &Simulation<2>, k| s.particles().count(k);
    // 8 × 8 points: 48 wall around a 4 × 4 dummy core; the fluid is the thesis case's.
    assert_eq!(case.obstacles()[0].counts::<2>(0.01), [48, 16]);
    let kinds = [
        ParticleKind::Fluid,
        ParticleKind::Wall,
        ParticleKind::DummyWall,
    ];
    let bare = kinds.map(|k| count(&bare, k));
    assert_eq!(
        kinds.map(|k| count(&s, k)),
        [bare[0], bare[1] + 48, bare[2] + 16]
    );
    let with_reflection = most_inside(&case);
    let without = most_inside(&common::with(
        &case,
        &[("scheme.wall_reflection", false.into())],
    ));
    println!("fluid centres inside the obstacle: {with_reflection} with wall reflection, {without} without");
    assert_eq!(with_reflection, 0);
}

#[test]
fn check_counts_obstacles_in_2d_and_3d() {
    let case = common::root().join("cases/dam_break_obstacle_2d.toml");
    let text = mps_cli::check(&case, &[]).unwrap();
    assert!(
        text.contains("obstacle 0: [0.6, 0] to [0.68, 0.08] m, 48 wall, 16 dummy wall"),
        "{text}"
    );
    // Its force probes: the block's two sides and top (its base is on the floor), the far wall
    // up to its top.
    for line in [
        "force block on geometry.obstacle[0] [N per metre of depth]: 24 face elements, 0.24 m wetted",
        "force far_wall on geometry.tank[0] x_max [N per metre of depth]: 60 face elements, 0.6 m wetted",
    ] {
        assert!(text.contains(line), "{line} in {text}");
    }
    let case = common::root().join("cases/spheric_test2_3d.toml");
    let text = mps_cli::check(&case, &[]).unwrap();
    assert!(text.contains("obstacle 0:"), "{text}");
    // The box's four sides and top, 0.16 × 0.16 × 0.4 m between its faces, in l0² = 0.0016 m².
    assert!(
        text.contains("force box on geometry.obstacle[0] [N]: 152 face elements, 0.2432 m² wetted"),
        "{text}"
    );
}

/// A block held in still water (`cases/hydrostatic_2d.toml`, water 0.2 m deep around a block of
/// 0.08 × 0.06 m between its faces, its top 0.075 m under the surface): the force probe on it reads
/// its buoyancy ρ g V upwards and nothing sideways, and the floor still carries ρ g H per metre of
/// its width, the water's weight and the block's buoyancy together, once the water has settled
/// (means over t ∈ [2, 2.5] s, within 3 %).
#[test]
fn a_block_held_in_still_water_reads_its_buoyancy() {
    let text = std::fs::read_to_string(common::root().join("cases/hydrostatic_2d.toml")).unwrap();
    let geometry = "\n[[geometry.obstacle]]\nmin = [0.06, 0.06]\nmax = [0.14, 0.12]\n\
        [[geometry.fluid]]\nmin = [0.0, 0.06]\nmax = [0.06, 0.12]\n\
        [[geometry.fluid]]\nmin = [0.14, 0.06]\nmax = [0.2, 0.12]\n\
        [[geometry.fluid]]\nmin = [0.0, 0.12]\nmax = [0.2, 0.2]\n\
        [[probes.force]]\nname = \"block\"\nobstacle = 0\n\
        [[probes.force]]\nname = \"floor\"\nwall = \"floor\"\n";
    let text = text.replace("max = [0.2, 0.2]\n", "max = [0.2, 0.06]\n") + geometry;
    let case = Case::from_toml(&text, "block", std::path::Path::new("."))
        .unwrap()
        .replace(&[("time.end", 2.5.into())])
        .unwrap();
    assert_eq!(case.forces()[0].elements.len(), 2 * 6 + 2 * 8);
    let mut sim = Simulation::<2>::from_case(&case);
    let (mut sum, mut rows) = ([0.0; 4], 0);
    while !sim.finished() {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        if sim.time() >= 2.0 && sim.step_count().is_multiple_of(10) {
            let f = mps_core::forces::force_readings(sim.particles(), case.forces(), 0.01);
            for (s, v) in sum.iter_mut().zip(f) {
                *s += v;
            }
            rows += 1;
        }
    }
    let [block_x, block_y, floor_x, floor_y] = sum.map(|s| s / f64::from(rows));
    let rho_g = case.density() * 9.8;
    let buoyancy = rho_g * 0.08 * 0.06;
    let floor = rho_g * 0.2 * 0.2;
    println!(
        "block: ({block_x:.3}, {block_y:.3}) N/m against (0, {buoyancy:.3}) ({:+.2} %); floor \
         {floor_y:.2} N/m against {:.2} ({:+.2} %)",
        100.0 * (block_y / buoyancy - 1.0),
        -floor,
        100.0 * (-floor_y / floor - 1.0)
    );
    assert!((block_y - buoyancy).abs() < 0.03 * buoyancy, "{block_y}");
    assert!(block_x.abs() < 0.03 * buoyancy, "{block_x}");
    assert!(
        (floor_y + floor).abs() < 0.03 * floor && floor_x == 0.0,
        "{floor_y}"
    );
}
