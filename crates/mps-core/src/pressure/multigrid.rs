//! Aggregation multigrid as a CG preconditioner.
//!
//! Levels are built by geometric aggregation on cells: level 1 groups the unknowns of each cell of
//! side 2 l0 (about 4 particles in 2D, 8 in 3D), every further level groups the cells of the level
//! below in blocks of 2^D. Prolongation `P` is piecewise constant, restriction is `Pᵀ`, coarse
//! operators are Galerkin products `A_c = Pᵀ A P` (entry sums over aggregates); every level's matrix,
//! the finest included, is held in single precision ([`Multigrid`]). One application is a
//! W-cycle from a zero guess: one damped-Jacobi sweep (ω = 0.9; from a zero guess it needs no
//! product), restriction of the residual, two visits of the level below (the second solves for the
//! residual the first left, `x_c += B_c (r_c − A_c x_c)`; the coarsest level gets one, its solve being
//! exact), prolongation of the coarse correction scaled by 1.7, one more sweep; the coarsest level
//! (≤ 400 unknowns) is solved by sparse Cholesky. Same smoother before and after the correction,
//! exact coarsest solve, so the cycle is a symmetric operator; it is positive definite because two
//! visits turn a coarse cycle with `eig(B_c A_c) = μ ∈ (0, 2)` into one with `2μ − μ² ∈ (0, 1]`,
//! which the over-correction 1.7 < 2 keeps in range one level up
//! (`multigrid_is_symmetric_positive_definite`). So every coarse level but the coarsest gets the
//! second visit: a second visit of a V-cycle built with this over-correction is not safe, its μ can
//! exceed 2 (measured: CG breaks down on the dam break). Piecewise-constant aggregation with a
//! V-cycle needs more iterations the more levels there are (17, 22, 28 at 10⁴, 10⁵, 10⁶ unknowns in
//! 2D); the W-cycle's coarse levels cost little in 2D (a quarter of the unknowns per level, visited
//! twice as often) and keep the count low (`docs/performance.md`). Every loop is a row-wise gather or sequential, so results do not
//! depend on the thread count.
//!
//! # References
//! Notay, Y. (2010), An aggregation-based algebraic multigrid method, *Electron. Trans. Numer. Anal.*
//! 37, 123–146 (aggregation, over-correction of the coarse correction).

use super::cholesky::{SparseCholesky, WorkStack};
use super::operator::{sparse_dot, square_operator};
use crate::rows::{counting_sort, RowChunks};
use faer::dyn_stack::MemStack;
use faer::sparse::SparseRowMatRef;
use rayon::prelude::*;
use std::sync::Mutex;

/// Damped-Jacobi weight. The PPE matrix and its Galerkin products are weakly diagonally dominant, so
/// the eigenvalues of `D⁻¹A` lie in (0, 2] and any ω < 1 keeps the sweep contractive in the energy
/// norm (which the cycle's definiteness needs); ω = 1 fails on a five-point Poisson matrix.
const OMEGA: f64 = 0.9;
// One Jacobi sweep before and one after each coarse correction (the one before, from x = 0, needs
// no product), so the fine level costs two matrix products per cycle. Measured on the dam-break
// benches (relative tolerance 1e-8, from zero) against two sweeps each side at ω = 2/3 and
// correction 1.5: 2D 1.1·10⁵ unknowns 22 → 22 iterations and 0.62 → 0.32 s, 2D 1.1·10⁶ 28 → 28 and
// 10.3 → 7.5 s, 3D 6.7·10⁴ 14 → 17 and 0.84 → 0.53 s.
/// Scale of the coarse-grid correction. Piecewise-constant aggregation under-estimates smooth
/// errors; over-correcting by a fixed factor in (1, 2) keeps the cycle symmetric and contractive
/// (Notay 2010); with one sweep 1.7 needed fewer iterations than 1.5 (1.1·10⁶ unknowns: 27 against
/// 29 at ω = 1).
const OVER_CORRECTION: f64 = 1.7;
/// Largest level solved directly.
const COARSEST: usize = 400;
/// Rows per rayon task.
const MIN_ROWS_PER_TASK: usize = 4096;

/// A compressed-row matrix owned by a coarse level, its values in single precision (see
/// [`Multigrid`]: products read 8 instead of 12 bytes per nonzero).
#[derive(Clone, Debug, Default)]
struct Csr {
    row_ptr: Vec<u32>,
    col_idx: Vec<u32>,
    values: Vec<f32>,
}

impl Csr {
    fn rows(&self) -> Rows<'_> {
        Rows {
            row_ptr: &self.row_ptr,
            col_idx: &self.col_idx,
            values: &self.values,
        }
    }
}

/// The rows of a level's matrix: on the finest level the pressure system's structure with
/// [`Multigrid`]'s single-precision copy of its values, below it the level's own [`Csr`].
#[derive(Clone, Copy, Debug)]
struct Rows<'a> {
    row_ptr: &'a [u32],
    col_idx: &'a [u32],
    values: &'a [f32],
}

impl<'a> Rows<'a> {
    /// `matrix`'s structure with `values` (its values rounded to f32).
    fn of(matrix: SparseRowMatRef<'a, u32, f64>, values: &'a [f32]) -> Self {
        Rows {
            row_ptr: matrix.symbolic().row_ptr(),
            col_idx: matrix.symbolic().col_idx(),
            values,
        }
    }

    fn nrows(&self) -> usize {
        self.row_ptr.len().saturating_sub(1)
    }

    /// Row `i` times `x`.
    fn dot(&self, i: usize, x: &[f64]) -> f64 {
        let range = self.row_ptr[i] as usize..self.row_ptr[i + 1] as usize;
        sparse_dot(&self.col_idx[range.clone()], &self.values[range], x)
    }

    fn row(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + 'a {
        let range = self.row_ptr[i] as usize..self.row_ptr[i + 1] as usize;
        self.col_idx[range.clone()]
            .iter()
            .zip(&self.values[range])
            .map(|(&j, &v)| (j as usize, f64::from(v)))
    }
}

/// One level: its matrix (empty on the finest level, which uses the pressure system's structure),
/// inverse diagonal, cell keys and the aggregation onto the next level.
#[derive(Clone, Debug, Default)]
struct Level {
    matrix: Csr,
    inverse_diagonal: Vec<f64>,
    /// Cell key of each unknown of this level (integer coordinates).
    cell: Vec<[i64; 3]>,
    aggregation: Aggregation,
}

/// The grouping of a level's unknowns into the next level's (empty on the coarsest level).
#[derive(Clone, Debug, Default)]
struct Aggregation {
    /// Coarse index of each unknown of this level.
    aggregate: Vec<u32>,
    /// Members of each coarse unknown, compressed (`member_ptr`, `members`), ascending.
    member_ptr: Vec<u32>,
    members: Vec<u32>,
}

/// Vectors of one cycle: one [`Scratch`] per level, and the coarsest solve's work space.
#[derive(Debug, Default)]
struct CycleScratch {
    levels: Vec<Scratch>,
    stack: WorkStack,
}

/// Vectors of one level used by a cycle.
#[derive(Clone, Debug, Default)]
struct Scratch {
    rhs: Vec<f64>,
    x: Vec<f64>,
    residual: Vec<f64>,
    /// The first visit's solution, while the second visit runs (W-cycle).
    first: Vec<f64>,
}

/// The multigrid hierarchy, rebuilt from each step's matrix.
///
/// Every level's matrix is stored in single precision (the finest as a copy of the pressure
/// system's values rounded to f32, the coarse ones as their Galerkin sums, taken in f64, rounded to
/// f32); products and sums are in f64. The cycle is then exactly the W-cycle of these rounded
/// matrices: still a fixed symmetric positive definite operator (each rounded matrix is symmetric,
/// and the relative rounding, 6·10⁻⁸, is far below the diagonal dominance that `α/Δt²` adds), so CG
/// converges as before, to the double-precision system, while the sparse products, which are bound
/// by memory bandwidth, read 8 instead of 12 bytes per nonzero. A hierarchy of a single level is
/// the exact double-precision Cholesky factor of the system.
///
/// Every buffer is kept from one build to the next (levels, matrices, aggregations, the coarsest
/// factor's values, the cycle's vectors), so a build allocates only when the problem grows and in
/// the coarsest level's symbolic analysis ([`SparseCholesky`]).
#[derive(Debug, Default)]
pub struct Multigrid {
    /// The levels in use are `levels[..depth]`; those below keep their buffers for later builds.
    levels: Vec<Level>,
    depth: usize,
    /// The finest matrix's values rounded to f32.
    fine_values: Vec<f32>,
    coarsest: SparseCholesky,
    scratch: Mutex<CycleScratch>,
    rows: RowChunks<(u32, f64)>,
    /// Buffers of [`aggregate`]: each unknown's box and the boxes' starts.
    boxes: (Vec<usize>, Vec<u32>),
}

thread_local! {
    /// The sparse accumulator of [`galerkin`], one per thread: the entry index of each
    /// coarse column in the row being summed, `u32::MAX` when absent (kept across builds, so its
    /// memory is the largest coarse level per thread).
    static SLOTS: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl Multigrid {
    /// Builds the hierarchy for `matrix`, whose unknown `i` lies in `cell[i]` (cells of side 2 l0).
    /// The finest level is `matrix` itself: pass the same matrix to [`Multigrid::cycle_for`].
    pub fn build(
        &mut self,
        matrix: SparseRowMatRef<'_, u32, f64>,
        cell: &[[i64; 3]],
    ) -> Result<(), String> {
        assert_eq!(matrix.nrows(), cell.len());
        self.fine_values.clear();
        self.fine_values
            .extend(matrix.val().iter().map(|&v| v as f32));
        if self.levels.is_empty() {
            self.levels.push(Level::default());
        }
        self.levels[0].cell.clear();
        self.levels[0].cell.extend_from_slice(cell);
        let mut k = 0;
        loop {
            if self.levels.len() == k + 1 {
                self.levels.push(Level::default());
            }
            let (upper, lower) = self.levels.split_at_mut(k + 1);
            let (level, next) = (&mut upper[k], &mut lower[0]);
            let rows = if k == 0 {
                Rows::of(matrix, &self.fine_values)
            } else {
                level.matrix.rows()
            };
            let n = rows.nrows();
            level.inverse_diagonal.clear();
            level.inverse_diagonal.extend((0..n).map(|i| {
                1.0 / rows
                    .row(i)
                    .find(|&(j, _)| j == i)
                    .map_or(f64::NAN, |(_, v)| v)
            }));
            let coarse = if n <= COARSEST {
                0
            } else {
                aggregate(
                    &level.cell,
                    &mut level.aggregation,
                    &mut self.boxes,
                    &mut next.cell,
                )
            };
            if coarse == 0 || coarse == n {
                // Small enough, or aggregation no longer coarsens (isolated unknowns): solve here,
                // the finest level itself in double precision.
                level.aggregation.aggregate.clear();
                let fine_values = matrix.val();
                let name = if k == 0 {
                    "single level"
                } else {
                    "coarsest level"
                };
                let value = |e: usize| {
                    if k == 0 {
                        fine_values[e]
                    } else {
                        f64::from(rows.values[e])
                    }
                };
                let factored = self.coarsest.factor(rows.row_ptr, rows.col_idx, value);
                self.depth = k + 1;
                factored.map_err(|e| format!("{name}: {e}"))?;
                break;
            }
            galerkin(
                &mut self.rows,
                &level.aggregation,
                rows,
                coarse,
                &mut next.matrix,
            );
            for key in &mut next.cell {
                *key = std::array::from_fn(|d| key[d].div_euclid(2));
            }
            k += 1;
        }
        let scratch = self.scratch.get_mut().expect("scratch lock");
        scratch.levels.resize_with(self.depth, Scratch::default);
        for (s, level) in scratch.levels.iter_mut().zip(&self.levels) {
            let n = level.inverse_diagonal.len();
            s.rhs.resize(n, 0.0);
            s.x.resize(n, 0.0);
            s.residual.resize(n, 0.0);
            s.first.resize(n, 0.0);
        }
        // Grown here, so that the cycles do not allocate.
        scratch.stack.get(self.coarsest.solve_scratch());
        Ok(())
    }

    /// The W-cycle as a preconditioner for `fine`, the matrix the hierarchy was built from.
    pub fn cycle_for<'a>(&'a self, fine: SparseRowMatRef<'a, u32, f64>) -> MultigridCycle<'a> {
        MultigridCycle {
            fine,
            hierarchy: self,
        }
    }

    /// The rows of level `k`.
    fn rows<'a>(&'a self, k: usize, fine: SparseRowMatRef<'a, u32, f64>) -> Rows<'a> {
        if k == 0 && self.depth > 1 {
            Rows::of(fine, &self.fine_values)
        } else {
            self.levels[k].matrix.rows()
        }
    }

    /// One cycle: `scratch[0].x ≈ A⁻¹ scratch[0].rhs`.
    fn cycle(&self, fine_matrix: SparseRowMatRef<'_, u32, f64>, scratch: &mut CycleScratch) {
        let stack = scratch.stack.get(self.coarsest.solve_scratch());
        self.cycle_level(0, fine_matrix, &mut scratch.levels, stack);
    }

    /// The cycle from level `k` down: `scratch[k].x ≈ A_k⁻¹ scratch[k].rhs`.
    fn cycle_level(
        &self,
        k: usize,
        fine_matrix: SparseRowMatRef<'_, u32, f64>,
        scratch: &mut [Scratch],
        stack: &mut MemStack,
    ) {
        let last = self.depth - 1;
        if k == last {
            let s = &mut scratch[last];
            s.x.copy_from_slice(&s.rhs);
            self.coarsest.solve_in_place(&mut s.x, stack);
            return;
        }
        let (level, rows) = (&self.levels[k], self.rows(k, fine_matrix));
        {
            let (fine, coarse) = scratch.split_at_mut(k + 1);
            let s = &mut fine[k];
            // First sweep from x = 0: x = ω D⁻¹ rhs, no product needed.
            let (x, rhs) = (&mut s.x, &s.rhs);
            x.par_iter_mut()
                .with_min_len(MIN_ROWS_PER_TASK)
                .zip(rhs)
                .zip(&level.inverse_diagonal)
                .for_each(|((x, b), d)| *x = OMEGA * d * b);
            residual(rows, s);
            restrict(&level.aggregation, &s.residual, &mut coarse[0].rhs);
        }
        self.cycle_level(k + 1, fine_matrix, scratch, stack);
        if k + 1 < last {
            // W-cycle: a second visit of the level below, x_c += B_c (rhs_c − A_c x_c).
            let c = &mut scratch[k + 1];
            residual(self.rows(k + 1, fine_matrix), c);
            std::mem::swap(&mut c.first, &mut c.x);
            std::mem::swap(&mut c.rhs, &mut c.residual);
            self.cycle_level(k + 1, fine_matrix, scratch, stack);
            let c = &mut scratch[k + 1];
            c.x.par_iter_mut()
                .with_min_len(MIN_ROWS_PER_TASK)
                .zip(&c.first)
                .for_each(|(x, f)| *x += f);
        }
        let (fine, coarse) = scratch.split_at_mut(k + 1);
        let (s, correction) = (&mut fine[k], &coarse[0].x);
        s.x.par_iter_mut()
            .with_min_len(MIN_ROWS_PER_TASK)
            .zip(&level.aggregation.aggregate)
            .for_each(|(x, &c)| *x += OVER_CORRECTION * correction[c as usize]);
        smooth(level, rows, s);
    }
}

/// `out = Pᵀ A P` for the aggregation `level` onto `coarse` unknowns, `fine` being `A`. Each coarse row sums its
/// members' rows into a sparse accumulator; its entries stay in order of first appearance
/// (unsorted: the products do not need sorted columns), so every sum is taken in the same order
/// for any thread count.
fn galerkin(
    chunks: &mut RowChunks<(u32, f64)>,
    level: &Aggregation,
    fine: Rows<'_>,
    coarse: usize,
    out: &mut Csr,
) {
    chunks.build(coarse, |row, entries| {
        SLOTS.with_borrow_mut(|slots| {
            // Every slot is empty between rows; only the length may differ from the last use.
            if slots.len() < coarse {
                slots.resize(coarse, u32::MAX);
            }
            let start = entries.len();
            let members =
                &level.members[level.member_ptr[row] as usize..level.member_ptr[row + 1] as usize];
            for &i in members {
                for (j, v) in fine.row(i as usize) {
                    let c = level.aggregate[j];
                    match slots[c as usize] {
                        u32::MAX => {
                            slots[c as usize] = entries.len() as u32;
                            entries.push((c, v));
                        }
                        k => entries[k as usize].1 += v,
                    }
                }
            }
            // Leave every slot empty again for the next row.
            for &(c, _) in &entries[start..] {
                slots[c as usize] = u32::MAX;
            }
        });
    });
    out.col_idx.clear();
    out.values.clear();
    let (col_idx, values) = (&mut out.col_idx, &mut out.values);
    chunks.concat(&mut out.row_ptr, |chunk| {
        col_idx.extend(chunk.iter().map(|e| e.0));
        values.extend(chunk.iter().map(|e| e.1 as f32));
    });
}

/// `coarse = Pᵀ residual` (sums over each aggregate's members).
fn restrict(level: &Aggregation, residual: &[f64], coarse: &mut [f64]) {
    coarse
        .par_iter_mut()
        .with_min_len(MIN_ROWS_PER_TASK)
        .enumerate()
        .for_each(|(c, b)| {
            let members =
                &level.members[level.member_ptr[c] as usize..level.member_ptr[c + 1] as usize];
            *b = members.iter().map(|&i| residual[i as usize]).sum();
        });
}

/// `residual = rhs − A x`.
fn residual(matrix: Rows<'_>, s: &mut Scratch) {
    let (x, rhs) = (&s.x, &s.rhs);
    s.residual
        .par_iter_mut()
        .with_min_len(MIN_ROWS_PER_TASK)
        .enumerate()
        .for_each(|(i, r)| {
            *r = rhs[i] - matrix.dot(i, x);
        });
}

/// One damped-Jacobi sweep `x += ω D⁻¹ (rhs − A x)`.
fn smooth(level: &Level, matrix: Rows<'_>, s: &mut Scratch) {
    residual(matrix, s);
    s.x.par_iter_mut()
        .with_min_len(MIN_ROWS_PER_TASK)
        .zip(&s.residual)
        .zip(&level.inverse_diagonal)
        .for_each(|((x, r), d)| *x += OMEGA * d * r);
}

/// Groups the unknowns of cell keys `cell` by key (aggregates numbered in ascending key order,
/// members ascending) into `out`, writes each aggregate's key to `keys` and returns the number of
/// aggregates. A counting sort over the boxes of the keys' bounding box (at most a few times the
/// number of unknowns: a level's cells hold about 2^D unknowns each, and the unknowns fill a good
/// part of their bounding box); every occupied box is an aggregate. `boxes` are reused buffers.
fn aggregate(
    cell: &[[i64; 3]],
    out: &mut Aggregation,
    boxes: &mut (Vec<usize>, Vec<u32>),
    keys: &mut Vec<[i64; 3]>,
) -> usize {
    let n = cell.len();
    out.member_ptr.clear();
    keys.clear();
    if n == 0 {
        out.aggregate.clear();
        out.members.clear();
        out.member_ptr.push(0);
        return 0;
    }
    let (mut lo, mut hi) = ([i64::MAX; 3], [i64::MIN; 3]);
    for key in cell {
        for d in 0..3 {
            lo[d] = lo[d].min(key[d]);
            hi[d] = hi[d].max(key[d]);
        }
    }
    let extent: [usize; 3] = std::array::from_fn(|d| (hi[d] - lo[d]) as usize + 1);
    // Row-major with the first axis most significant: ascending box is ascending key.
    let linear = |key: &[i64; 3]| {
        ((key[0] - lo[0]) as usize * extent[1] + (key[1] - lo[1]) as usize) * extent[2]
            + (key[2] - lo[2]) as usize
    };
    let (box_of, box_start) = boxes;
    box_of.clear();
    box_of.extend(cell.iter().map(linear));
    counting_sort(box_of, extent.iter().product(), box_start, &mut out.members);
    // Every occupied box is an aggregate.
    for first in box_start.windows(2).filter(|w| w[1] > w[0]).map(|w| w[0]) {
        out.member_ptr.push(first);
        keys.push(cell[out.members[first as usize] as usize]);
    }
    out.member_ptr.push(n as u32);
    out.aggregate.clear();
    out.aggregate.resize(n, 0);
    for (a, range) in out.member_ptr.windows(2).enumerate() {
        for &i in &out.members[range[0] as usize..range[1] as usize] {
            out.aggregate[i as usize] = a as u32;
        }
    }
    keys.len()
}

/// A [`Multigrid`] hierarchy together with the finest matrix it was built from: the preconditioner
/// handed to CG.
#[derive(Debug)]
pub struct MultigridCycle<'a> {
    fine: SparseRowMatRef<'a, u32, f64>,
    hierarchy: &'a Multigrid,
}

impl MultigridCycle<'_> {
    fn dimension(&self) -> usize {
        self.fine.nrows()
    }

    fn apply_column(&self, out: &mut [f64], x: &[f64]) {
        let mut scratch = self.hierarchy.scratch.lock().expect("scratch lock");
        scratch.levels[0].rhs.copy_from_slice(x);
        self.hierarchy.cycle(self.fine, &mut scratch);
        out.copy_from_slice(&scratch.levels[0].x);
    }
}

square_operator!(MultigridCycle<'_>);

#[cfg(test)]
mod tests {
    use super::*;
    use faer::dyn_stack::{MemStack, StackReq};
    use faer::linalg::solvers::Solve;
    use faer::matrix_free::LinOp;
    use faer::{MatRef, Par, Side};

    use crate::pressure::test_matrices::poisson;

    /// The counting sort groups by key exactly as sorting by (key, index) does: aggregates in
    /// ascending key order, members ascending, with negative keys and empty boxes in between.
    #[test]
    fn aggregation_orders_aggregates_by_key_and_members_by_index() {
        let cell: Vec<[i64; 3]> = (0..200i64)
            .map(|i| [(i * 7) % 5 - 2, (i * 13) % 9 - 6, (i * 3) % 2])
            .collect();
        let (mut level, mut boxes, mut keys) =
            (Aggregation::default(), Default::default(), Vec::new());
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
}
