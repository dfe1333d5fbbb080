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

mod coarsening;
mod cycle;
#[cfg(test)]
mod tests;

use self::coarsening::{aggregate, galerkin, Aggregation, Csr, Rows};
pub use self::cycle::MultigridCycle;
use self::cycle::{CycleScratch, Scratch};
use super::cholesky::SparseCholesky;
use super::operator::{inverse_diagonal, MIN_ROWS_PER_TASK};
use crate::rows::RowChunks;
use faer::sparse::SparseRowMatRef;
use rayon::prelude::*;
use std::sync::Mutex;

/// Damped-Jacobi weight. The PPE matrix and its Galerkin products are weakly diagonally dominant, so
/// the eigenvalues of `D⁻¹A` lie in (0, 2] and any ω < 1 keeps the sweep contractive in the energy
/// norm (which the cycle's definiteness needs); ω = 1 fails on a five-point Poisson matrix.
const OMEGA: f64 = 0.9;
// One Jacobi sweep before and one after each coarse correction (the one before, from x = 0, needs
// no product), so the fine level costs two matrix products per cycle: faster on the dam-break
// benches than two sweeps each side at ω = 2/3 (`docs/performance.md`).
/// Scale of the coarse-grid correction. Piecewise-constant aggregation under-estimates smooth
/// errors; over-correcting by a fixed factor in (1, 2) keeps the cycle symmetric and contractive
/// (Notay 2010); with one sweep 1.7 needed fewer iterations than 1.5 (1.1·10⁶ unknowns: 27 against
/// 29 at ω = 1).
const OVER_CORRECTION: f64 = 1.7;
/// Largest level solved directly.
const COARSEST: usize = 400;

/// One level: its matrix (empty on the finest level, which uses the pressure system's structure),
/// inverse diagonal, cell keys and the aggregation onto the next level.
#[derive(Clone, Debug, Default)]
struct Level {
    matrix: Csr,
    inverse_diagonal: Vec<f64>,
    /// Cell key of each unknown of this level (integer coordinates; empty on the finest level,
    /// whose keys are the ones [`Multigrid::build`] is given).
    cell: Vec<[i64; 3]>,
    aggregation: Aggregation,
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
        self.fine_values.par_extend(
            matrix
                .val()
                .par_iter()
                .with_min_len(MIN_ROWS_PER_TASK)
                .map(|&v| v as f32),
        );
        if self.levels.is_empty() {
            self.levels.push(Level::default());
        }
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
            inverse_diagonal(
                rows.row_ptr,
                rows.col_idx,
                rows.values,
                &mut level.inverse_diagonal,
            );
            let coarse = if n <= COARSEST {
                0
            } else {
                let keys = if k == 0 { cell } else { &level.cell };
                aggregate(
                    keys,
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
}
