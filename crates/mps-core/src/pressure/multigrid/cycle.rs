//! One application of the W-cycle, and the preconditioner handed to CG.

use super::coarsening::{Aggregation, Rows};
use super::{Level, Multigrid, MIN_ROWS_PER_TASK, OMEGA, OVER_CORRECTION};
use crate::pressure::cholesky::WorkStack;
use crate::pressure::operator::square_operator;
use faer::dyn_stack::MemStack;
use faer::sparse::SparseRowMatRef;
use rayon::prelude::*;

/// Vectors of one cycle: one [`Scratch`] per level, and the coarsest solve's work space.
#[derive(Debug, Default)]
pub(super) struct CycleScratch {
    pub(super) levels: Vec<Scratch>,
    pub(super) stack: WorkStack,
}

/// Vectors of one level used by a cycle.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    pub(super) rhs: Vec<f64>,
    pub(super) x: Vec<f64>,
    pub(super) residual: Vec<f64>,
    /// The first visit's solution, while the second visit runs (W-cycle).
    pub(super) first: Vec<f64>,
}

impl Multigrid {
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
