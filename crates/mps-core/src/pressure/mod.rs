//! The pressure stage: Poisson equation assembly ([`assembly`]), its solution ([`solve`]), the
//! negative-pressure clamp, the book's minimum-pressure gradient ([`gradient`]) and the variational
//! gradient ([`variational`]), and the bulk viscosity the equation can carry ([`bulk_viscosity`]).

pub mod assembly;
pub mod bulk_viscosity;
pub mod cholesky;
pub mod gradient;
pub mod incomplete_cholesky;
pub mod multigrid;
pub mod operator;
pub mod solve;
pub mod source;
pub mod variational;

#[cfg(test)]
mod option_tests;

pub use assembly::{PressureCoefficients, PressureLaplacian, PressureSystem};
pub use bulk_viscosity::{add_bulk_viscosity, BulkViscosity};
pub use gradient::{
    cmps_pressure_acceleration, corrected_pressure_acceleration, minimum_pressure,
    pressure_acceleration,
};
pub use incomplete_cholesky::IncompleteCholesky;
pub use multigrid::Multigrid;
pub use solve::{Preconditioner, SolveError, SolveReport, Solver, SolverWorkspace};
pub use source::{SourceInputs, SourceTerm};
pub use variational::{
    local_k, variational_pressure_acceleration, PressureGradient, VariationalScale,
};

/// The book's clamp `p_i = max(p_i, 0)`.
pub fn clamp_negative(pressure: &mut [f64]) {
    for p in pressure {
        *p = p.max(0.0);
    }
}

/// Matrices shared by the solver tests.
#[cfg(test)]
pub(crate) mod test_matrices {
    use faer::sparse::{SparseRowMat, Triplet};

    /// A 5-point Laplacian on a `side × side` grid plus a small shift, its first row of nodes
    /// Dirichlet-heavy (an M-matrix like the pressure matrix), with each node's cell of 2 × 2 nodes.
    pub(crate) fn poisson(side: usize) -> (SparseRowMat<u32, f64>, Vec<[i64; 3]>) {
        let mut t = Vec::new();
        let mut cells = Vec::new();
        for i in 0..side {
            for j in 0..side {
                let k = (i * side + j) as u32;
                let mut diagonal = 1e-3 + if i == 0 { 1.0 } else { 0.0 };
                for (di, dj) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                    let (a, b) = (i as i64 + di, j as i64 + dj);
                    if a >= 0 && b >= 0 && (a as usize) < side && (b as usize) < side {
                        t.push(Triplet::new(
                            k,
                            (a as usize * side + b as usize) as u32,
                            -1.0,
                        ));
                        diagonal += 1.0;
                    }
                }
                t.push(Triplet::new(k, k, diagonal));
                cells.push([i as i64 / 2, j as i64 / 2, 0]);
            }
        }
        let n = side * side;
        (
            SparseRowMat::try_new_from_triplets(n, n, &t).expect("valid triplets"),
            cells,
        )
    }
}
