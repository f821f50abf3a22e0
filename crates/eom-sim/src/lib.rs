//! # eom-sim: the runtime of eom
//!
//! Simulates systems `ẋ = f(t, x, u)` given by the [`Dynamics`] trait, which generated
//! code and the compiled expression tape both implement; this crate depends on no symbolic
//! engine. Inputs `u(t, x)` are [`Input`]s: [`Constant`], [`Piecewise`], [`FnInput`],
//! [`StateFeedback`]. Integrators:
//!
//! - [`Rk4`]: an allocation-free fixed-step stepper for real-time and embedded loops, over
//!   a work buffer the caller owns; [`FixedStep`] drives it (or any explicit [`Tableau`])
//!   over a time span.
//! - [`Dopri5`]: adaptive Dormand–Prince 5(4) with PI step-size control, dense output at
//!   requested times, and [`Event`]s located by root finding on the dense output.
//!
//! Results are [`Solution`]s (samples, inputs, [`Stats`], events); numerical trouble is a
//! [`SimError`] carrying the time and the state, never a panic.
//!
//! ```
//! use eom_sim::{Direction, Dopri5, Dynamics, Event, StopReason, ZeroInput};
//!
//! /// An inverted pendulum `φ̈ = (g/l) sin φ`, state `[φ, φ̇]`.
//! struct Inverted {
//!     g_over_l: f64,
//! }
//!
//! impl Dynamics for Inverted {
//!     fn n_states(&self) -> usize { 2 }
//!     fn n_inputs(&self) -> usize { 0 }
//!     fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
//!         dx[0] = x[1];
//!         dx[1] = self.g_over_l * x[0].sin();
//!     }
//!     fn state_names(&self) -> Vec<String> {
//!         vec!["phi".into(), "dot(phi)".into()]
//!     }
//! }
//!
//! // Released 0.01 rad from upright: when has the rod fallen (|φ| = π/2)?
//! let fallen = Event::new(|_t, x: &[f64]| x[0].abs() - std::f64::consts::FRAC_PI_2)
//!     .with_direction(Direction::Rising)
//!     .terminal();
//! let sol = Dopri5::new()
//!     .with_rtol(1e-10)
//!     .with_event(fallen)
//!     .solve(&Inverted { g_over_l: 9.81 / 0.5 }, &ZeroInput, 0.0, 10.0, &[0.01, 0.0])?;
//!
//! assert_eq!(sol.stop_reason(), StopReason::Event { event: 0 });
//! let phi = sol.column("phi").unwrap();
//! assert!((phi.last().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
//! assert!(sol.final_time() > 1.0 && sol.final_time() < 2.0);
//! # Ok::<(), eom_sim::SimError>(())
//! ```
#![warn(missing_docs)]

mod dopri5;
mod dynamics;
mod error;
mod event;
mod input;
mod problem;
mod rk;
mod solution;
mod tableau;

pub use crate::dopri5::Dopri5;
pub use crate::dynamics::{Dynamics, Linearization, linearize};
pub use crate::error::SimError;
pub use crate::event::{Direction, Event, EventHit};
pub use crate::input::{Constant, FnInput, Input, Piecewise, StateFeedback, ZeroInput};
pub use crate::rk::{FixedStep, Rk4};
pub use crate::solution::{Solution, Stats, StopReason};
pub use crate::tableau::Tableau;
