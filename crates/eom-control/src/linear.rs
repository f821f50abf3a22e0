//! The linear system `δẋ = A δx + B δu`, with names.

use eom_sim::Dynamics;
use nalgebra::{Complex, DMatrix, Schur};

use crate::{ControlError, Controllability, Lqr};

/// `δẋ = A δx + B δu` about an operating point, with the names of the states and inputs
/// (for a mechanical model the state is `[q, q̇]`, named as in the simulation CSV:
/// `x, phi, x_dot, phi_dot`).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// `∂f/∂x`, `n × n`.
    pub a: DMatrix<f64>,
    /// `∂f/∂u`, `n × m`.
    pub b: DMatrix<f64>,
    /// The states' names, `n` of them.
    pub state_names: Vec<String>,
    /// The inputs' names, `m` of them.
    pub input_names: Vec<String>,
}

impl LinearSystem {
    /// Checks the shapes: `A` square `n × n`, `B` `n × m`, `n` state names and `m` input
    /// names, every entry finite.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        state_names: Vec<String>,
        input_names: Vec<String>,
    ) -> Result<LinearSystem, ControlError> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(ControlError::Dimension(format!(
                "A must be square, not {}×{}",
                n,
                a.ncols()
            )));
        }
        if b.nrows() != n {
            return Err(ControlError::Dimension(format!(
                "B must have as many rows as A ({n}), not {}",
                b.nrows()
            )));
        }
        if state_names.len() != n || input_names.len() != b.ncols() {
            return Err(ControlError::Dimension(format!(
                "{} state names and {} input names for a {n}×{n} A and a {n}×{} B",
                state_names.len(),
                input_names.len(),
                b.ncols()
            )));
        }
        if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
            return Err(ControlError::InvalidArgument(
                "A and B must have finite entries".to_owned(),
            ));
        }
        Ok(LinearSystem { a, b, state_names, input_names })
    }

    /// Linearizes a [`Dynamics`] about `(x, u)` at `t = 0` with [`eom_sim::linearize`]: the
    /// system's own Jacobian when it has one, central differences otherwise.
    pub fn linearize<D: Dynamics + ?Sized>(
        sys: &D,
        x: &[f64],
        u: &[f64],
    ) -> Result<LinearSystem, ControlError> {
        let lin = eom_sim::linearize(sys, 0.0, x, u)
            .map_err(|e| ControlError::Evaluation(e.to_string()))?;
        let (n, m) = (lin.n_states, lin.n_inputs);
        LinearSystem::new(
            DMatrix::from_row_slice(n, n, &lin.a),
            DMatrix::from_row_slice(n, m, &lin.b),
            sys.state_names(),
            sys.input_names(),
        )
    }

    /// Number of states `n`.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs `m`.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    /// The eigenvalues of `A` (the open-loop poles), slowest first.
    pub fn eigenvalues(&self) -> Vec<Complex<f64>> {
        eigenvalues(&self.a)
    }

    /// The controllability of `(A, B)`.
    pub fn controllability(&self) -> Controllability {
        crate::controllability(&self.a, &self.b)
    }

    /// The LQR design with weights `Q` (`n × n`) and `R` (`m × m`), see [`crate::lqr`].
    pub fn lqr(&self, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Lqr, ControlError> {
        crate::lqr(&self.a, &self.b, q, r)
    }

    /// `A − BK`: the closed loop under `u = −K x`.
    pub fn closed_loop(&self, k: &DMatrix<f64>) -> DMatrix<f64> {
        &self.a - &self.b * k
    }
}

/// The eigenvalues of a square matrix by its real Schur form, sorted slowest first (largest
/// real part first, then the positive imaginary part before the negative one). A matrix
/// with a non-finite entry, or one whose Schur iteration does not converge, gives NaNs.
pub fn eigenvalues(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = a.nrows();
    let nan = || vec![Complex::new(f64::NAN, f64::NAN); n];
    if n == 0 {
        return Vec::new();
    }
    if a.iter().any(|v| !v.is_finite()) {
        return nan();
    }
    let Some(schur) = Schur::try_new(a.clone(), f64::EPSILON, 10_000 * n.max(1)) else {
        return nan();
    };
    let mut ev: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|p, q| q.re.total_cmp(&p.re).then(q.im.total_cmp(&p.im)));
    ev
}
