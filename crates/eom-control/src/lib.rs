//! # eom-control: linear control of eom models
//!
//! The step after the equations of motion: linearize a model at an equilibrium, check that
//! the linearization is controllable, design a linear-quadratic regulator, and measure the
//! closed loop's response.
//!
//! - [`LinearSystem`]: `δẋ = A δx + B δu` with the names of the states and inputs; from
//!   any [`eom_sim::Dynamics`] by [`LinearSystem::linearize`] (its Jacobian, or finite
//!   differences), or exactly from an `Equations` with the feature `symbolic` (on by
//!   default): [`symbolic::linearize`].
//! - [`controllability`]: the rank of `[B, AB, …, Aⁿ⁻¹B]` with an SVD-based tolerance, and
//!   the uncontrollable modes by the Popov–Belevitch–Hautus test when it is deficient.
//! - [`care`] and [`lqr`]: the continuous algebraic Riccati equation
//!   `AᵀP + PA − PBR⁻¹BᵀP + Q = 0` by the matrix sign function of the Hamiltonian (Newton's
//!   iteration with determinant scaling), refined by Newton–Kleinman steps when its
//!   residual is not small enough; the gain `K = R⁻¹BᵀP` and the closed-loop poles.
//! - [`response`]: settling time, overshoot and peaks of a sampled response.
//!
//! Numbers are `nalgebra` matrices; the crate needs no symbolic engine without `symbolic`,
//! so it serves generated code as well as models run through the tape.
//!
//! ```
//! use eom_control::{LinearSystem, lqr};
//! use nalgebra::{DMatrix, DVector, dmatrix};
//!
//! // The double integrator ẍ = u with Q = diag(1, 0), R = 1: K = [1, √2] in closed form.
//! let a = dmatrix![0.0, 1.0; 0.0, 0.0];
//! let b = dmatrix![0.0; 1.0];
//! let sys = LinearSystem::new(a, b, vec!["x".into(), "x_dot".into()], vec!["u".into()])?;
//! assert!(sys.controllability().is_controllable());
//! let design = lqr(&sys.a, &sys.b, &DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 0.0])), &dmatrix![1.0])?;
//! assert!((design.k[(0, 0)] - 1.0).abs() < 1e-12);
//! assert!((design.k[(0, 1)] - 2f64.sqrt()).abs() < 1e-12);
//! assert!(design.residual < 1e-9);
//! assert!(design.poles.iter().all(|p| p.re < 0.0));
//! # Ok::<(), eom_control::ControlError>(())
//! ```
#![warn(missing_docs)]

mod care;
mod ctrb;
mod error;
mod linear;
mod lyap;
pub mod response;
#[cfg(feature = "symbolic")]
pub mod symbolic;

pub use nalgebra;
pub use nalgebra::Complex;

pub use crate::care::{Care, Lqr, RESIDUAL_TOLERANCE, care, lqr, riccati_residual};
pub use crate::ctrb::{Controllability, controllability, controllability_matrix};
pub use crate::error::ControlError;
pub use crate::linear::{LinearSystem, eigenvalues};
pub use crate::lyap::lyapunov;
