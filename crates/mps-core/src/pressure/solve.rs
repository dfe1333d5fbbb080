//! Solving the pressure Poisson equation: faer's preconditioned conjugate gradient over a
//! row-parallel matrix operator, or faer's sparse Cholesky factorisation.
//!
//! Tolerance: CG stops when `‖b − A p‖₂ < tolerance · ‖b‖₂` (a relative residual). It starts from
//! the previous step's pressure (warm start) or from zero. Every operation is sequential or a
//! row-wise gather, so the result does not depend on the thread count.

use super::cholesky::{SparseCholesky, WorkStack};
use super::incomplete_cholesky::IncompleteCholesky;
use super::multigrid::Multigrid;
use super::operator::{inverse_diagonal, Diagonal, RowParallel};
use crate::pressure::PressureSystem;
use faer::matrix_free::conjugate_gradient::{
    conjugate_gradient, conjugate_gradient_scratch, CgError, CgParams,
};
use faer::matrix_free::{InitialGuessStatus, Precond};
use faer::sparse::SparseRowMatRef;
use faer::{MatMut, MatRef, Par};

/// Preconditioner of the conjugate gradient.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preconditioner {
    /// No preconditioning.
    None,
    /// Diagonal (Jacobi) scaling.
    Jacobi,
    /// Incomplete Cholesky without fill, IC(0) (see [`IncompleteCholesky`]).
    IncompleteCholesky,
    /// Aggregation multigrid W-cycle (see [`Multigrid`]).
    Multigrid,
}

/// How the pressure equation is solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solver {
    /// Preconditioned conjugate gradient.
    ConjugateGradient {
        /// Preconditioner.
        preconditioner: Preconditioner,
        /// Relative residual `‖b − A p‖/‖b‖` at which to stop.
        tolerance: f64,
        /// Iteration limit; reaching it is an error.
        max_iterations: usize,
        /// Start from the previous step's pressure instead of zero.
        warm_start: bool,
    },
    /// Sparse Cholesky factorisation (exact to round-off).
    Direct,
}

/// What a solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveReport {
    /// CG iterations (0 for the direct solver).
    pub iterations: usize,
    /// Final relative residual `‖b − A p‖/‖b‖` reported by the solver (0 for the direct solver).
    pub relative_residual: f64,
}

/// Why a solve failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// CG hit its iteration limit.
    #[error("conjugate gradient did not reach the tolerance in {iterations} iterations (relative residual {residual:.3e})")]
    NotConverged {
        /// The iteration limit.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
    },
    /// The matrix or the preconditioner is not positive definite.
    #[error("the pressure matrix is not positive definite ({0})")]
    NotPositiveDefinite(String),
    /// Values are not finite.
    #[error("the pressure system contains non-finite values")]
    NonFinite,
}

/// Reusable buffers of the solvers.
#[derive(Debug, Default)]
pub struct SolverWorkspace {
    diagonal: Vec<f64>,
    incomplete_cholesky: IncompleteCholesky,
    multigrid: Multigrid,
    cholesky: SparseCholesky,
    stack: WorkStack,
}

fn run_cg(
    matrix: SparseRowMatRef<'_, u32, f64>,
    precond: impl Precond<f64>,
    rhs: &[f64],
    solution: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
    stack: &mut WorkStack,
) -> Result<SolveReport, SolveError> {
    let n = rhs.len();
    let operator = RowParallel(matrix);
    let req = conjugate_gradient_scratch(&precond, &operator, 1, Par::Seq);
    let params = CgParams {
        initial_guess: InitialGuessStatus::MaybeNonZero,
        abs_tolerance: 0.0,
        rel_tolerance: tolerance,
        max_iters: max_iterations,
        ..Default::default()
    };
    let b = MatRef::from_column_major_slice(rhs, n, 1);
    let x = MatMut::from_column_major_slice_mut(solution, n, 1);
    match conjugate_gradient(
        x,
        &precond,
        &operator,
        b,
        params,
        |_| {},
        Par::Seq,
        stack.get(req),
    ) {
        Ok(info) => Ok(SolveReport {
            iterations: info.iter_count,
            relative_residual: info.rel_residual,
        }),
        // faer's `NoConvergence` carries the residual of the initial guess, not of the last
        // iterate (faer 0.24); the last iterate is in `solution`, so measure its residual here.
        Err(CgError::NoConvergence { .. }) => Err(SolveError::NotConverged {
            iterations: max_iterations,
            residual: relative_residual(matrix, rhs, solution),
        }),
        Err(CgError::NonPositiveDefiniteOperator) => {
            Err(SolveError::NotPositiveDefinite("matrix".into()))
        }
        Err(CgError::NonPositiveDefinitePreconditioner) => {
            Err(SolveError::NotPositiveDefinite("preconditioner".into()))
        }
    }
}

/// `‖b − A x‖₂ / ‖b‖₂`.
fn relative_residual(matrix: SparseRowMatRef<'_, u32, f64>, rhs: &[f64], x: &[f64]) -> f64 {
    let mut ax = vec![0.0; rhs.len()];
    RowParallel(matrix).apply_column(&mut ax, x);
    let squared = |v: f64| v * v;
    let residual: f64 = rhs.iter().zip(&ax).map(|(b, y)| squared(b - y)).sum();
    (residual / rhs.iter().map(|&b| squared(b)).sum::<f64>()).sqrt()
}

impl Solver {
    /// One of each solver option, named: CG with each preconditioner (tolerance 1e-8, warm
    /// start) and the direct solver. The list the determinism and restart tests enumerate.
    pub fn variants() -> Vec<(&'static str, Solver)> {
        let cg = |preconditioner| Solver::ConjugateGradient {
            preconditioner,
            tolerance: 1e-8,
            max_iterations: 10_000,
            warm_start: true,
        };
        vec![
            ("cg", cg(Preconditioner::None)),
            ("cg_jacobi", cg(Preconditioner::Jacobi)),
            ("cg_ic0", cg(Preconditioner::IncompleteCholesky)),
            ("cg_multigrid", cg(Preconditioner::Multigrid)),
            ("direct", Solver::Direct),
        ]
    }

    /// Whether `solve` uses the incoming `solution` as its initial guess.
    pub fn warm_starts(&self) -> bool {
        matches!(
            self,
            Solver::ConjugateGradient {
                warm_start: true,
                ..
            }
        )
    }

    /// Solves `system` into `solution` (one value per unknown). With [`Solver::warm_starts`] the
    /// incoming `solution` (resized to the unknowns, new entries 0) is the initial guess; otherwise
    /// CG starts from 0.
    pub fn solve(
        &self,
        system: &PressureSystem,
        workspace: &mut SolverWorkspace,
        solution: &mut Vec<f64>,
    ) -> Result<SolveReport, SolveError> {
        let n = system.len();
        if !self.warm_starts() {
            solution.clear();
        }
        solution.resize(n, 0.0);
        if n == 0 {
            return Ok(SolveReport::default());
        }
        if system.rhs.iter().any(|b| !b.is_finite()) {
            return Err(SolveError::NonFinite);
        }
        let matrix = system.matrix();
        let SolverWorkspace {
            diagonal,
            incomplete_cholesky,
            multigrid,
            cholesky,
            stack,
        } = workspace;
        match *self {
            Solver::Direct => {
                let values = matrix.val();
                cholesky
                    .factor(
                        matrix.symbolic().row_ptr(),
                        matrix.symbolic().col_idx(),
                        |k| values[k],
                    )
                    .map_err(|e| SolveError::NotPositiveDefinite(format!("Cholesky: {e}")))?;
                solution.copy_from_slice(&system.rhs);
                cholesky.solve_in_place(solution, stack.get(cholesky.solve_scratch()));
                Ok(SolveReport::default())
            }
            Solver::ConjugateGradient {
                preconditioner,
                tolerance,
                max_iterations,
                ..
            } => match preconditioner {
                Preconditioner::None | Preconditioner::Jacobi => {
                    if preconditioner == Preconditioner::Jacobi {
                        inverse_diagonal(
                            matrix.symbolic().row_ptr(),
                            matrix.symbolic().col_idx(),
                            matrix.val(),
                            diagonal,
                        );
                    } else {
                        diagonal.clear();
                        diagonal.resize(n, 1.0);
                    }
                    run_cg(
                        matrix,
                        Diagonal(diagonal),
                        &system.rhs,
                        solution,
                        tolerance,
                        max_iterations,
                        stack,
                    )
                }
                Preconditioner::IncompleteCholesky => {
                    incomplete_cholesky.factor(matrix).map_err(|e| {
                        SolveError::NotPositiveDefinite(format!("IC(0) pivot at row {}", e.row))
                    })?;
                    run_cg(
                        matrix,
                        &*incomplete_cholesky,
                        &system.rhs,
                        solution,
                        tolerance,
                        max_iterations,
                        stack,
                    )
                }
                Preconditioner::Multigrid => {
                    multigrid
                        .build(matrix, &system.cell)
                        .map_err(SolveError::NotPositiveDefinite)?;
                    run_cg(
                        matrix,
                        multigrid.cycle_for(matrix),
                        &system.rhs,
                        solution,
                        tolerance,
                        max_iterations,
                        stack,
                    )
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pressure::test_matrices::poisson;

    /// An unconverged CG reports the residual of its last iterate (faer's own error reports the
    /// initial guess's, 1 from zero).
    #[test]
    fn unconverged_cg_reports_the_residual_it_reached() {
        let (a, _) = poisson(30);
        let a = a.as_ref();
        let n = a.nrows();
        let b: Vec<f64> = (0..n).map(|i| ((i * 7) % 11) as f64 - 5.0).collect();
        let ones = vec![1.0; n];
        let mut x = vec![0.0; n];
        let error = run_cg(
            a,
            Diagonal(&ones),
            &b,
            &mut x,
            1e-12,
            5,
            &mut WorkStack::default(),
        )
        .unwrap_err();
        let SolveError::NotConverged {
            iterations,
            residual,
        } = error
        else {
            panic!("{error:?}");
        };
        assert_eq!(iterations, 5);
        let ax = a * faer::Mat::<f64>::from_fn(n, 1, |i, _| x[i]);
        let reached = ((0..n).map(|i| (b[i] - ax[(i, 0)]).powi(2)).sum::<f64>()
            / b.iter().map(|v| v * v).sum::<f64>())
        .sqrt();
        assert!(
            reached < 0.9,
            "five iterations reduce the residual: {reached}"
        );
        assert!(
            (residual - reached).abs() <= 1e-12 * reached,
            "{residual} vs {reached}"
        );
    }
}
