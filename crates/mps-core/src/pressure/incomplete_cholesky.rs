//! Incomplete Cholesky factorisation without fill, IC(0), as a faer preconditioner.
//!
//! `A ≈ M = L D Lᵀ` with `L` unit lower triangular on the pattern of `A`'s lower triangle, computed
//! row by row (the IKJ variant of incomplete LU restricted to `A`'s pattern; for a symmetric `A` its
//! upper factor is `D Lᵀ`, so only `L` and `D` are kept). `M⁻¹` is applied by a forward solve with
//! `L`, a diagonal scaling and a backward solve with `Lᵀ`: symmetric by construction, and positive
//! definite when every pivot is positive, which holds for the pressure matrix (an M-matrix: positive
//! diagonal, non-positive off-diagonal, diagonally dominant). Checked by
//! `incomplete_cholesky_is_symmetric_positive_definite`.

use super::operator::square_operator;
use faer::sparse::SparseRowMatRef;

/// IC(0) factors, reusable from step to step.
#[derive(Clone, Debug, Default)]
pub struct IncompleteCholesky {
    row_ptr: Vec<u32>,
    col_idx: Vec<u32>,
    /// Working copy of the matrix values, overwritten by the factorisation.
    values: Vec<f64>,
    /// Position of each row's diagonal in `values`.
    diagonal_at: Vec<u32>,
    /// `1 / D_ii`.
    inverse_pivot: Vec<f64>,
    /// Scratch: position in the current row of each column, or `u32::MAX`.
    position: Vec<u32>,
}

/// A pivot that is not positive: the matrix is not suitable for IC(0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonPositivePivot {
    /// Row of the pivot.
    pub row: usize,
}

impl IncompleteCholesky {
    /// Factorises `a` (symmetric, sorted columns, diagonal present in every row).
    pub fn factor(&mut self, a: SparseRowMatRef<'_, u32, f64>) -> Result<(), NonPositivePivot> {
        let n = a.nrows();
        self.row_ptr.clear();
        self.row_ptr.extend_from_slice(a.symbolic().row_ptr());
        self.col_idx.clear();
        self.col_idx.extend_from_slice(a.symbolic().col_idx());
        self.values.clear();
        self.values.extend_from_slice(a.val());
        self.diagonal_at.clear();
        self.inverse_pivot.clear();
        self.position.clear();
        self.position.resize(n, u32::MAX);
        let (row_ptr, col_idx) = (&self.row_ptr, &self.col_idx);
        let (values, position) = (&mut self.values, &mut self.position);
        let (diagonal_at, inverse_pivot) = (&mut self.diagonal_at, &mut self.inverse_pivot);
        for i in 0..n {
            let (start, end) = (row_ptr[i] as usize, row_ptr[i + 1] as usize);
            let columns = &col_idx[start..end];
            for (p, &c) in (start..end).zip(columns) {
                position[c as usize] = p as u32;
            }
            let diagonal = start + columns.partition_point(|&c| (c as usize) < i);
            debug_assert_eq!(columns[diagonal - start] as usize, i, "diagonal entry");
            for p in start..diagonal {
                let k = col_idx[p] as usize;
                // a_ik /= a_kk, then a_ij -= a_ik a_kj for j > k in both patterns.
                let multiplier = values[p] * inverse_pivot[k];
                values[p] = multiplier;
                for q in diagonal_at[k] as usize + 1..row_ptr[k + 1] as usize {
                    let target = position[col_idx[q] as usize];
                    if target != u32::MAX {
                        values[target as usize] -= multiplier * values[q];
                    }
                }
            }
            let pivot = values[diagonal];
            if !(pivot > 0.0 && pivot.is_finite()) {
                return Err(NonPositivePivot { row: i });
            }
            diagonal_at.push(diagonal as u32);
            inverse_pivot.push(1.0 / pivot);
            for &c in columns {
                position[c as usize] = u32::MAX;
            }
        }
        Ok(())
    }

    /// `x = M⁻¹ r` in place.
    fn solve_in_place(&self, x: &mut [f64]) {
        let n = self.inverse_pivot.len();
        let lower = |i: usize| {
            let range = self.row_ptr[i] as usize..self.diagonal_at[i] as usize;
            self.col_idx[range.clone()].iter().zip(&self.values[range])
        };
        for i in 0..n {
            let s: f64 = lower(i).map(|(&j, &l)| l * x[j as usize]).sum();
            x[i] -= s;
        }
        for (xi, d) in x.iter_mut().zip(&self.inverse_pivot) {
            *xi *= d;
        }
        for i in (0..n).rev() {
            let xi = x[i];
            for (&j, &l) in lower(i) {
                x[j as usize] -= l * xi;
            }
        }
    }
}

impl IncompleteCholesky {
    fn dimension(&self) -> usize {
        self.inverse_pivot.len()
    }

    fn apply_column(&self, out: &mut [f64], x: &[f64]) {
        out.copy_from_slice(x);
        self.solve_in_place(out);
    }
}

square_operator!(IncompleteCholesky);

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseRowMat, Triplet};

    #[test]
    fn incomplete_cholesky_is_symmetric_positive_definite() {
        let (a, _) = crate::pressure::test_matrices::poisson(7);
        let n = a.nrows();
        let mut ic = IncompleteCholesky::default();
        ic.factor(a.as_ref()).unwrap();
        // Dense M⁻¹ column by column.
        let mut m = vec![vec![0.0; n]; n];
        for (c, column) in m.iter_mut().enumerate() {
            column[c] = 1.0;
            ic.solve_in_place(column);
        }
        for (i, row) in m.iter().enumerate() {
            for (j, &value) in row.iter().enumerate() {
                assert!(
                    (value - m[j][i]).abs() <= 1e-14 * row[i].abs(),
                    "M⁻¹ not symmetric at {i},{j}"
                );
            }
        }
        let dense = faer::Mat::<f64>::from_fn(n, n, |i, j| m[j][i]);
        assert!(
            dense.llt(faer::Side::Lower).is_ok(),
            "M⁻¹ is not positive definite"
        );
    }

    #[test]
    fn incomplete_cholesky_is_exact_for_a_tridiagonal_matrix() {
        // No fill is dropped for a tridiagonal matrix, so M = A.
        let n = 6;
        let mut t = Vec::new();
        for i in 0..n as u32 {
            t.push(Triplet::new(i, i, 2.5));
            if i > 0 {
                t.push(Triplet::new(i, i - 1, -1.0));
                t.push(Triplet::new(i - 1, i, -1.0));
            }
        }
        let a = SparseRowMat::<u32, f64>::try_new_from_triplets(n, n, &t).unwrap();
        let mut ic = IncompleteCholesky::default();
        ic.factor(a.as_ref()).unwrap();
        let b: Vec<f64> = (0..n).map(|i| i as f64 - 2.0).collect();
        let mut x = b.clone();
        ic.solve_in_place(&mut x);
        let dense = a.to_dense();
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| dense[(i, j)] * x[j]).sum();
            assert!((ax - b[i]).abs() < 1e-12);
        }
    }
}
