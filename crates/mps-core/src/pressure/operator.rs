//! Matrix-free operators for faer's CG: the row-parallel matrix product and the diagonal
//! (Jacobi) preconditioner.

use faer::sparse::SparseRowMatRef;
use faer::{MatMut, MatRef};
use rayon::prelude::*;

/// Rows per rayon task: below this a product runs on one thread (rayon's overhead would dominate).
pub(crate) const MIN_ROWS_PER_TASK: usize = 4096;

/// Implements faer's `LinOp` and `Precond` for a square operator type from two methods:
/// `fn dimension(&self) -> usize` and `fn apply_column(&self, out: &mut [f64], x: &[f64])`
/// (one right-hand side; every operator here is symmetric, so `conj_apply = apply`).
macro_rules! square_operator {
    ($type:ty) => {
        impl faer::matrix_free::LinOp<f64> for $type {
            fn apply_scratch(
                &self,
                _rhs_ncols: usize,
                _par: faer::Par,
            ) -> faer::dyn_stack::StackReq {
                faer::dyn_stack::StackReq::EMPTY
            }
            fn nrows(&self) -> usize {
                self.dimension()
            }
            fn ncols(&self) -> usize {
                self.dimension()
            }
            fn apply(
                &self,
                out: faer::MatMut<'_, f64>,
                rhs: faer::MatRef<'_, f64>,
                _par: faer::Par,
                _stack: &mut faer::dyn_stack::MemStack,
            ) {
                assert_eq!(rhs.ncols(), 1, "one right-hand side");
                self.apply_column(
                    $crate::pressure::operator::column_mut(out),
                    $crate::pressure::operator::column(rhs),
                );
            }
            fn conj_apply(
                &self,
                out: faer::MatMut<'_, f64>,
                rhs: faer::MatRef<'_, f64>,
                par: faer::Par,
                stack: &mut faer::dyn_stack::MemStack,
            ) {
                self.apply(out, rhs, par, stack);
            }
        }

        impl faer::matrix_free::Precond<f64> for $type {}
    };
}
pub(crate) use square_operator;

pub(crate) fn column(m: MatRef<'_, f64>) -> &[f64] {
    m.col(0)
        .try_as_col_major()
        .expect("contiguous column")
        .as_slice()
}

pub(crate) fn column_mut(m: MatMut<'_, f64>) -> &mut [f64] {
    m.col_mut(0)
        .try_as_col_major_mut()
        .expect("contiguous column")
        .as_slice_mut()
}

/// `Σ_k values[k] · x[columns[k]]` in f64 (values stored as f64, or as f32 by the multigrid levels),
/// summed in four interleaved partial sums (independent chains the processor can overlap) combined
/// in a fixed order: the same value for any thread count.
#[inline]
pub(crate) fn sparse_dot<V: Copy + Into<f64>>(columns: &[u32], values: &[V], x: &[f64]) -> f64 {
    let mut partial = [0.0f64; 4];
    let (columns4, values4) = (columns.chunks_exact(4), values.chunks_exact(4));
    let mut tail = 0.0;
    for (&j, &v) in columns4.remainder().iter().zip(values4.remainder()) {
        tail += v.into() * x[j as usize];
    }
    for (c, v) in columns4.zip(values4) {
        for k in 0..4 {
            partial[k] += v[k].into() * x[c[k] as usize];
        }
    }
    (partial[0] + partial[1]) + (partial[2] + partial[3]) + tail
}

/// `out[i] = 1 / a_ii` for the compressed rows `row_ptr`/`col_idx`/`values` (every row holds its
/// diagonal entry), in parallel.
pub(crate) fn inverse_diagonal<V: Copy + Into<f64> + Sync>(
    row_ptr: &[u32],
    col_idx: &[u32],
    values: &[V],
    out: &mut Vec<f64>,
) {
    out.clear();
    out.par_extend(
        (0..row_ptr.len().saturating_sub(1))
            .into_par_iter()
            .with_min_len(MIN_ROWS_PER_TASK)
            .map(|i| {
                let range = row_ptr[i] as usize..row_ptr[i + 1] as usize;
                let k = col_idx[range.clone()]
                    .iter()
                    .position(|&j| j as usize == i)
                    .expect("diagonal entry");
                1.0 / values[range.start + k].into()
            }),
    );
}

/// The matrix as a faer operator whose product runs row-parallel on rayon (faer's own sparse
/// product is sequential). Each output row is one sparse dot product (four interleaved partial sums
/// combined in a fixed order), so the result does not depend on the thread count.
#[derive(Debug)]
pub struct RowParallel<'a>(pub SparseRowMatRef<'a, u32, f64>);

impl RowParallel<'_> {
    fn dimension(&self) -> usize {
        self.0.nrows()
    }

    /// `out = A x`.
    pub(crate) fn apply_column(&self, out: &mut [f64], x: &[f64]) {
        let (row_ptr, col_idx, values) = (
            self.0.symbolic().row_ptr(),
            self.0.symbolic().col_idx(),
            self.0.val(),
        );
        out.par_iter_mut()
            .with_min_len(MIN_ROWS_PER_TASK)
            .enumerate()
            .for_each(|(i, y)| {
                let range = row_ptr[i] as usize..row_ptr[i + 1] as usize;
                *y = sparse_dot(&col_idx[range.clone()], &values[range], x);
            });
    }
}

square_operator!(RowParallel<'_>);

/// The preconditioner `M⁻¹ = diag(d)`: Jacobi with `d_i = 1/a_ii`, or the identity with `d = 1`.
#[derive(Debug)]
pub struct Diagonal<'a>(pub &'a [f64]);

impl Diagonal<'_> {
    fn dimension(&self) -> usize {
        self.0.len()
    }

    fn apply_column(&self, out: &mut [f64], x: &[f64]) {
        out.par_iter_mut()
            .with_min_len(MIN_ROWS_PER_TASK)
            .zip(self.0)
            .zip(x)
            .for_each(|((y, d), x)| *y = d * x);
    }
}

square_operator!(Diagonal<'_>);
