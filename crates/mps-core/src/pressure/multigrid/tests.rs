//! Tests of the multigrid hierarchy and its cycle.

use super::*;
use faer::dyn_stack::{MemStack, StackReq};
use faer::linalg::solvers::Solve;
use faer::matrix_free::LinOp;
use faer::{MatRef, Par, Side};

use crate::pressure::test_matrices::poisson;

/// The counting sort groups by key exactly as sorting by (key, index) does: aggregates in
/// ascending key order, members ascending, with negative keys and empty boxes in between; keys
/// too far apart for boxes (up to the whole `i64` range) are grouped the same way by sorting.
#[test]
fn aggregation_orders_aggregates_by_key_and_members_by_index() {
    let near = |i: i64| [(i * 7) % 5 - 2, (i * 13) % 9 - 6, (i * 3) % 2];
    aggregation_matches_sorting((0..200i64).map(near).collect());
    let far = |i: i64| match i % 4 {
        0 => [i64::MAX, 0, i % 3],
        1 => [i64::MIN, i % 5, 0],
        _ => near(i),
    };
    aggregation_matches_sorting((0..200i64).map(far).collect());
}

fn aggregation_matches_sorting(cell: Vec<[i64; 3]>) {
    let (mut level, mut boxes, mut keys) = (Aggregation::default(), Default::default(), Vec::new());
    assert_eq!(
        aggregate(&cell, &mut level, &mut boxes, &mut keys),
        keys.len()
    );
    let mut none = Vec::new();
    assert_eq!(aggregate(&[], &mut level.clone(), &mut boxes, &mut none), 0);
    assert!(none.is_empty());
    let mut order: Vec<usize> = (0..cell.len()).collect();
    order.sort_by_key(|&i| (cell[i], i));
    let mut expected_keys = order.iter().map(|&i| cell[i]).collect::<Vec<_>>();
    expected_keys.dedup();
    assert_eq!(keys, expected_keys);
    let members: Vec<usize> = level.members.iter().map(|&i| i as usize).collect();
    assert_eq!(members, order);
    for (a, key) in keys.iter().enumerate() {
        let range = level.member_ptr[a] as usize..level.member_ptr[a + 1] as usize;
        for &i in &level.members[range] {
            assert_eq!(cell[i as usize], *key);
            assert_eq!(level.aggregate[i as usize] as usize, a);
        }
    }
}

fn apply(mg: &MultigridCycle<'_>, x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut out = faer::Mat::<f64>::zeros(n, 1);
    let mut buffer = faer::dyn_stack::MemBuffer::new(StackReq::EMPTY);
    mg.apply(
        out.as_mut(),
        MatRef::from_column_major_slice(x, n, 1),
        Par::Seq,
        MemStack::new(&mut buffer),
    );
    (0..n).map(|i| out[(i, 0)]).collect()
}

/// The Poisson test matrix on a `side × side` grid and its hierarchy.
fn hierarchy(side: usize) -> (faer::sparse::SparseRowMat<u32, f64>, Multigrid) {
    let (a, cells) = poisson(side);
    let mut mg = Multigrid::default();
    mg.build(a.as_ref(), &cells).unwrap();
    (a, mg)
}

#[test]
fn multigrid_is_symmetric_positive_definite() {
    // 90 × 90 = 8100 unknowns: levels of 8100, 2025, 529 and 144 unknowns, so the W-cycle
    // visits two levels twice.
    let (a, mg) = hierarchy(90);
    assert_eq!(mg.depth, 4);
    let mg = mg.cycle_for(a.as_ref());
    let n = a.nrows();
    let basis = |k: usize| {
        (0..n)
            .map(|i| if i == k { 1.0 } else { 0.0 })
            .collect::<Vec<f64>>()
    };
    let columns: Vec<Vec<f64>> = (0..n).step_by(37).map(|k| apply(&mg, &basis(k))).collect();
    for (a_idx, ca) in (0..n).step_by(37).zip(&columns) {
        for (b_idx, cb) in (0..n).step_by(37).zip(&columns) {
            assert!(
                (ca[b_idx] - cb[a_idx]).abs() <= 1e-12 * ca[a_idx].abs().max(1e-300),
                "not symmetric"
            );
        }
    }
    for seed in 0..5u64 {
        let x: Vec<f64> = (0..n)
            .map(|i| (((i as u64 + 1) * (seed + 7)) % 13) as f64 - 6.0)
            .collect();
        let mx = apply(&mg, &x);
        assert!(
            x.iter().zip(&mx).map(|(a, b)| a * b).sum::<f64>() > 0.0,
            "xᵀ M⁻¹ x ≤ 0"
        );
    }
}

/// A second build, of a same-sized system and of a smaller one, writes into the first build's
/// buffers: the same allocations, with the capacities the larger system needed (a fresh buffer
/// of the smaller system would be smaller, even where the allocator hands back the address).
#[test]
fn rebuilding_reuses_every_level_buffer() {
    fn buffers(mg: &Multigrid) -> Vec<(*const u8, usize)> {
        fn of<T>(v: &Vec<T>) -> (*const u8, usize) {
            (v.as_ptr().cast(), v.capacity())
        }
        let mut out = vec![of(&mg.fine_values)];
        for level in &mg.levels[..mg.depth] {
            out.push(of(&level.matrix.values));
            out.push(of(&level.matrix.col_idx));
            out.push(of(&level.matrix.row_ptr));
            out.push(of(&level.inverse_diagonal));
            out.push(of(&level.cell));
            out.push(of(&level.aggregation.members));
            out.push(of(&level.aggregation.aggregate));
        }
        out
    }
    let (a, mut mg) = hierarchy(90);
    let first = buffers(&mg);
    mg.build(a.as_ref(), &poisson(90).1).unwrap();
    assert_eq!(buffers(&mg), first);
    // 2500, 625 and 157 unknowns: one level fewer, every buffer a quarter of the size or less.
    let (smaller, cells) = poisson(50);
    mg.build(smaller.as_ref(), &cells).unwrap();
    let again = buffers(&mg);
    assert_eq!(mg.depth, 3);
    assert_eq!(again, first[..again.len()]);
}

#[test]
fn single_level_hierarchy_is_the_double_precision_direct_solve() {
    // 15 × 15 = 225 unknowns ≤ COARSEST: one level, factored from the f64 matrix (its diagonal,
    // 4.001 etc., is not exact in f32, so a factor of the rounded copy would differ by ~1e-7).
    let (a, mg) = hierarchy(15);
    assert_eq!(mg.depth, 1);
    let n = a.nrows();
    let b: Vec<f64> = (0..n).map(|i| ((i * 7) % 11) as f64 - 5.0).collect();
    let x = apply(&mg.cycle_for(a.as_ref()), &b);
    let mut direct = faer::Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
    a.as_ref()
        .sp_cholesky(Side::Lower)
        .unwrap()
        .solve_in_place(direct.as_mut());
    for i in 0..n {
        assert!(
            (x[i] - direct[(i, 0)]).abs() <= 1e-13 * direct[(i, 0)].abs().max(1.0),
            "row {i}: {} vs {}",
            x[i],
            direct[(i, 0)]
        );
    }
}

#[test]
fn multigrid_preconditioned_cg_converges_fast_on_a_poisson_problem() {
    use faer::matrix_free::conjugate_gradient::{
        conjugate_gradient, conjugate_gradient_scratch, CgParams,
    };
    let (a, mg) = hierarchy(120);
    let mg = mg.cycle_for(a.as_ref());
    let n = a.nrows();
    let b = faer::Mat::<f64>::from_fn(n, 1, |i, _| ((i * 7) % 11) as f64 - 5.0);
    let mut x = faer::Mat::<f64>::zeros(n, 1);
    let op = super::super::operator::RowParallel(a.as_ref());
    let mut buffer =
        faer::dyn_stack::MemBuffer::new(conjugate_gradient_scratch(&mg, &op, 1, Par::Seq));
    let params = CgParams {
        rel_tolerance: 1e-8,
        max_iters: 200,
        ..Default::default()
    };
    let info = conjugate_gradient(
        x.as_mut(),
        &mg,
        &op,
        b.as_ref(),
        params,
        |_| {},
        Par::Seq,
        MemStack::new(&mut buffer),
    )
    .unwrap();
    eprintln!(
        "multigrid CG on a 120 × 120 Poisson problem: {} iterations",
        info.iter_count
    );
    assert!(info.iter_count <= 40, "{} iterations", info.iter_count);
}
