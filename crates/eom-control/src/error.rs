//! Why a linearization or a design failed.

/// Why a linearization, a controllability test or a design failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// Matrices of the wrong shape.
    #[error("{0}")]
    Dimension(String),
    /// A weight that LQR cannot take (Q not symmetric positive semidefinite, R not
    /// symmetric positive definite), or a matrix with a non-finite entry.
    #[error("{0}")]
    InvalidArgument(String),
    /// The Riccati equation has no stabilizing solution: the Hamiltonian has eigenvalues
    /// on the imaginary axis, or the closed loop is not stable.
    #[error("the Riccati equation has no stabilizing solution: {0}")]
    NoStabilizingSolution(String),
    /// The solution found does not satisfy the Riccati equation closely enough.
    #[error(
        "the Riccati solution is not accurate: relative residual {residual:.3e} (at most {tolerance:.0e})"
    )]
    Inaccurate {
        /// `‖AᵀP + PA − PBR⁻¹BᵀP + Q‖ / ‖Q‖`.
        residual: f64,
        /// The largest accepted.
        tolerance: f64,
    },
    /// The operating point is not an equilibrium: `ẋ ≠ 0` there.
    #[error("{point} is not an equilibrium: {detail}")]
    NotEquilibrium {
        /// The point, `x = 0, phi = 0.3, …`.
        point: String,
        /// What does not vanish: `phi_dot' = 4.21`.
        detail: String,
    },
    /// An expression could not be evaluated at the operating point.
    #[error("cannot evaluate the linearization: {0}")]
    Evaluation(String),
}
