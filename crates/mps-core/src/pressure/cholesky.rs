//! faer's sparse Cholesky factorisation `A = L Lᵀ` with its buffers kept from one factorisation to
//! the next: the direct solver's and the multigrid's coarsest level.
//!
//! The symbolic analysis (fill-reducing ordering, elimination tree) is redone for every matrix,
//! because the pattern changes from step to step (on the thesis case the multigrid's coarsest
//! pattern repeats in one step of six); it allocates inside faer. Everything else (the column-major
//! copy faer factors, the factor's values, the work spaces of the factorisation and the solves) is
//! reused. The calls are the ones `SparseRowMatRef::sp_cholesky(Side::Lower)` and
//! `Llt::solve_in_place` make, on the same column-major copy, so the factor and the solutions are
//! the same to the bit.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Side};

/// A faer work space, grown when a request exceeds it and otherwise reused.
#[derive(Default)]
pub struct WorkStack(Option<(StackReq, MemBuffer)>);

impl std::fmt::Debug for WorkStack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let bytes = self.0.as_ref().map_or(0, |(req, _)| req.size_bytes());
        f.debug_struct("WorkStack").field("bytes", &bytes).finish()
    }
}

impl WorkStack {
    /// A stack of at least `req`. A stack that must grow is allocated a quarter larger than
    /// `req`, so that a system whose size creeps up from step to step does not reallocate at
    /// every new maximum.
    pub fn get(&mut self, req: StackReq) -> &mut MemStack {
        let grow = match &self.0 {
            Some((have, _)) => {
                have.size_bytes() < req.size_bytes() || have.align_bytes() < req.align_bytes()
            }
            None => true,
        };
        if grow {
            let size = req.size_bytes();
            let req = StackReq::new_aligned::<u8>(size + size / 4, req.align_bytes());
            self.0 = Some((req, MemBuffer::new(req)));
        }
        MemStack::new(&mut self.0.as_mut().expect("allocated above").1)
    }
}

/// The factor of the last matrix given to [`SparseCholesky::factor`].
#[derive(Debug, Default)]
pub struct SparseCholesky {
    symbolic: Option<SymbolicCholesky<u32>>,
    values: Vec<f64>,
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    entries: Vec<f64>,
    next: Vec<u32>,
    stack: WorkStack,
}

impl SparseCholesky {
    /// Factors the symmetric matrix with rows `row_ptr`/`col_idx` (columns in any order within a
    /// row) and entry `k` equal to `value(k)`; only its lower triangle is read.
    pub fn factor(
        &mut self,
        row_ptr: &[u32],
        col_idx: &[u32],
        value: impl Fn(usize) -> f64,
    ) -> Result<(), String> {
        let n = row_ptr.len() - 1;
        // Column-major copy by a counting transpose: visiting the rows in order leaves every
        // column's row indices ascending.
        self.col_ptr.clear();
        self.col_ptr.resize(n + 1, 0);
        for &j in col_idx {
            self.col_ptr[j as usize + 1] += 1;
        }
        for j in 0..n {
            self.col_ptr[j + 1] += self.col_ptr[j];
        }
        self.next.clear();
        self.next.extend_from_slice(&self.col_ptr[..n]);
        self.row_idx.resize(col_idx.len(), 0);
        self.entries.resize(col_idx.len(), 0.0);
        for (i, row) in row_ptr.windows(2).enumerate() {
            let range = row[0] as usize..row[1] as usize;
            for (k, &j) in range.clone().zip(&col_idx[range]) {
                let at = &mut self.next[j as usize];
                self.row_idx[*at as usize] = i as u32;
                self.entries[*at as usize] = value(k);
                *at += 1;
            }
        }
        let matrix = SparseColMatRef::new(
            SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx),
            &self.entries,
        );
        self.symbolic = None;
        let symbolic = factorize_symbolic_cholesky(
            matrix.symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .map_err(|e| format!("{e:?}"))?;
        self.values.clear();
        self.values.resize(symbolic.len_val(), 0.0);
        let par = faer::get_global_parallelism();
        let req = symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default());
        symbolic
            .factorize_numeric_llt(
                &mut self.values,
                matrix,
                Side::Lower,
                Default::default(),
                par,
                self.stack.get(req),
                Default::default(),
            )
            .map_err(|e| format!("{e:?}"))?;
        self.symbolic = Some(symbolic);
        Ok(())
    }

    /// The work space [`SparseCholesky::solve_in_place`] needs.
    pub fn solve_scratch(&self) -> StackReq {
        self.symbolic.as_ref().map_or(StackReq::EMPTY, |s| {
            s.solve_in_place_scratch::<f64>(1, faer::get_global_parallelism())
        })
    }

    /// `x = A⁻¹ x` for the last factored matrix.
    ///
    /// # Panics
    /// Without a successful [`SparseCholesky::factor`], or when `x` has the wrong length.
    pub fn solve_in_place(&self, x: &mut [f64], stack: &mut MemStack) {
        let symbolic = self.symbolic.as_ref().expect("factored");
        let n = x.len();
        LltRef::new(symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(x, n, 1),
            faer::get_global_parallelism(),
            stack,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pressure::test_matrices::poisson;
    use faer::linalg::solvers::Solve;

    /// Bitwise the factor and solution of faer's own `sp_cholesky` and `solve_in_place`, twice on
    /// the same buffers (the second matrix smaller and with other values; its factor is written
    /// into the first one's allocations).
    #[test]
    fn reused_factor_equals_faers_sp_cholesky_bitwise() {
        let mut cholesky = SparseCholesky::default();
        let mut stack = WorkStack::default();
        let buffers = |c: &SparseCholesky| {
            [
                (c.values.as_ptr().cast::<u8>(), c.values.capacity()),
                (c.entries.as_ptr().cast(), c.entries.capacity()),
                (c.row_idx.as_ptr().cast(), c.row_idx.capacity()),
            ]
        };
        let mut first = None;
        for side in [12, 7] {
            let (a, _) = poisson(side);
            let a = a.as_ref();
            let (row_ptr, col_idx) = (a.symbolic().row_ptr(), a.symbolic().col_idx());
            let values = a.val();
            cholesky
                .factor(row_ptr, col_idx, |k| values[k] * (1.0 + side as f64 * 1e-3))
                .unwrap();
            let scaled: Vec<f64> = values
                .iter()
                .map(|v| v * (1.0 + side as f64 * 1e-3))
                .collect();
            let reference = faer::sparse::SparseRowMatRef::new(a.symbolic(), &scaled)
                .sp_cholesky(Side::Lower)
                .unwrap();
            let n = a.nrows();
            let b: Vec<f64> = (0..n).map(|i| ((i * 5) % 9) as f64 - 4.0).collect();
            let mut x = b.clone();
            cholesky.solve_in_place(&mut x, stack.get(cholesky.solve_scratch()));
            let mut expected = faer::Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
            reference.solve_in_place(expected.as_mut());
            for i in 0..n {
                assert_eq!(x[i].to_bits(), expected[(i, 0)].to_bits(), "row {i}");
            }
            assert_eq!(*first.get_or_insert(buffers(&cholesky)), buffers(&cholesky));
        }
    }

    #[test]
    fn indefinite_matrix_is_an_error() {
        let (a, _) = poisson(4);
        let a = a.as_ref();
        let values = a.val();
        let mut cholesky = SparseCholesky::default();
        let result = cholesky.factor(a.symbolic().row_ptr(), a.symbolic().col_idx(), |k| {
            -values[k]
        });
        assert!(result.is_err());
    }
}
