//! The error type of every fallible operation in this crate.

/// Why a simulation (or a setup step before it) failed.
///
/// Numerical trouble is reported as a value, never as a panic: each integration failure
/// carries the time and the state at which it happened, and its message prints both.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A state or a derivative was NaN or infinite. `t` and `state` are where it was
    /// seen: the argument of the right-hand side that returned a non-finite derivative,
    /// or the non-finite state itself.
    #[error("non-finite state or derivative at t = {t:?}: x = {state:?}")]
    NonFinite {
        /// Time of the failing evaluation.
        t: f64,
        /// State at that time.
        state: Vec<f64>,
    },
    /// The adaptive step size fell below what `t` can resolve: the solution is singular,
    /// or too stiff for an explicit method, near `t`.
    #[error("step size underflow at t = {t:?} (h = {h:e}): x = {state:?}")]
    StepSizeUnderflow {
        /// Time of the last accepted step.
        t: f64,
        /// The step size that was too small.
        h: f64,
        /// State at `t`.
        state: Vec<f64>,
    },
    /// The step budget (accepted and rejected steps) ran out before the end time.
    #[error("maximum number of steps reached at t = {t:?}: x = {state:?}")]
    MaxSteps {
        /// Time of the last accepted step.
        t: f64,
        /// State at `t`.
        state: Vec<f64>,
    },
    /// A vector or buffer had the wrong length.
    #[error("{what} has length {found}, expected {expected}")]
    Dimension {
        /// Which vector.
        what: &'static str,
        /// The length it should have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// An option or argument is out of its range (a negative tolerance, an end time before
    /// the start, unsorted sample times, …).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
}
