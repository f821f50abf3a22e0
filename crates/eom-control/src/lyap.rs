//! The Lyapunov equation `AᵀX + XA = C`, by its Kronecker form.

use nalgebra::DMatrix;

/// The largest `n` solved: the Kronecker form is `n² × n²`.
pub const LYAPUNOV_MAX: usize = 40;

/// Solves `AᵀX + XA = C` for `X` (`A`, `C` square `n × n`) through the `n² × n²` linear
/// system `(I ⊗ Aᵀ + Aᵀ ⊗ I) vec X = vec C` and an LU factorization with partial pivoting.
/// `None` when the equation is singular (eigenvalues `λᵢ + λⱼ = 0`), the shapes do not
/// match, or `n` exceeds 40.
pub fn lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    if a.ncols() != n || c.nrows() != n || c.ncols() != n || n > LYAPUNOV_MAX {
        return None;
    }
    let at = a.transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    let big = eye.kronecker(&at) + at.kronecker(&eye);
    let rhs = DMatrix::from_column_slice(n * n, 1, c.as_slice());
    let x = big.lu().solve(&rhs)?;
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(DMatrix::from_column_slice(n, n, x.as_slice()))
}
