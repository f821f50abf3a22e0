//! Inputs `u(t, x)`: open-loop signals and state feedback.

use std::fmt;

use crate::error::SimError;

/// An input law `u = u(t, x)`, evaluated by the solvers at every stage of every step, so
/// a feedback law closes the loop in continuous time.
///
/// Object safe: solvers accept `&dyn Input`.
pub trait Input {
    /// Writes `u(t, x)` into `u` (of length `n_inputs` of the system).
    fn value(&self, t: f64, x: &[f64], u: &mut [f64]);

    /// The length of `u` this input writes, if it is fixed; solvers check it against the
    /// system before they start. `None` (the default) accepts any.
    fn n_inputs(&self) -> Option<usize> {
        None
    }

    /// The length of `x` this input reads, if it is fixed (a feedback gain's columns);
    /// checked like [`Input::n_inputs`].
    fn n_states(&self) -> Option<usize> {
        None
    }
}

macro_rules! forward_input {
    ($($ty:ty),*) => {$(
        impl<I: Input + ?Sized> Input for $ty {
            fn value(&self, t: f64, x: &[f64], u: &mut [f64]) {
                (**self).value(t, x, u)
            }
            fn n_inputs(&self) -> Option<usize> {
                (**self).n_inputs()
            }
            fn n_states(&self) -> Option<usize> {
                (**self).n_states()
            }
        }
    )*};
}

forward_input!(&I, Box<I>);

/// `u = 0`, of any length: the free system.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ZeroInput;

impl Input for ZeroInput {
    fn value(&self, _t: f64, _x: &[f64], u: &mut [f64]) {
        u.fill(0.0);
    }
}

/// A constant input, applied from the start time on: a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Constant(pub Vec<f64>);

impl Input for Constant {
    fn value(&self, _t: f64, _x: &[f64], u: &mut [f64]) {
        for (u, v) in u.iter_mut().zip(&self.0) {
            *u = *v;
        }
    }

    fn n_inputs(&self) -> Option<usize> {
        Some(self.0.len())
    }
}

/// A piecewise-constant function of time: `initial` before the first breakpoint, then each
/// breakpoint's value held until the next (right-continuous: at `t = t_k` the new value
/// holds).
///
/// The adaptive solver finds each jump by rejecting the step across it; to hit a jump
/// exactly, end one solve at the breakpoint and start the next there.
#[derive(Debug, Clone, PartialEq)]
pub struct Piecewise {
    initial: Vec<f64>,
    steps: Vec<(f64, Vec<f64>)>,
}

impl Piecewise {
    /// `initial` before the first breakpoint, then `steps`: `(t_k, value_k)` with strictly
    /// increasing finite `t_k` and every value as long as `initial`.
    pub fn new(initial: Vec<f64>, steps: Vec<(f64, Vec<f64>)>) -> Result<Self, SimError> {
        for (k, (t, value)) in steps.iter().enumerate() {
            if !t.is_finite() {
                return Err(SimError::InvalidArgument(format!(
                    "breakpoint {k} of a piecewise input is not finite ({t:?})"
                )));
            }
            if k > 0 && *t <= steps[k - 1].0 {
                return Err(SimError::InvalidArgument(format!(
                    "breakpoints of a piecewise input must increase strictly ({:?} then {t:?})",
                    steps[k - 1].0
                )));
            }
            crate::problem::check_len("a piecewise input's value", initial.len(), value.len())?;
        }
        Ok(Self { initial, steps })
    }

    /// The value held at time `t`.
    pub fn at(&self, t: f64) -> &[f64] {
        match self.steps.partition_point(|(tk, _)| *tk <= t) {
            0 => &self.initial,
            k => &self.steps[k - 1].1,
        }
    }
}

impl Input for Piecewise {
    fn value(&self, t: f64, _x: &[f64], u: &mut [f64]) {
        for (u, v) in u.iter_mut().zip(self.at(t)) {
            *u = *v;
        }
    }

    fn n_inputs(&self) -> Option<usize> {
        Some(self.initial.len())
    }
}

/// An input given by a closure `f(t, x, u)` that writes `u`: any signal of time, or a
/// nonlinear feedback law.
pub struct FnInput<F>(pub F);

impl<F: Fn(f64, &[f64], &mut [f64])> Input for FnInput<F> {
    fn value(&self, t: f64, x: &[f64], u: &mut [f64]) {
        (self.0)(t, x, u)
    }
}

impl<F> fmt::Debug for FnInput<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnInput").finish_non_exhaustive()
    }
}

/// Linear state feedback about a reference: `u = u_ref − K (x − x_ref)`, with `K` row-major
/// `m × n`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateFeedback {
    k: Vec<f64>,
    x_ref: Vec<f64>,
    u_ref: Vec<f64>,
}

impl StateFeedback {
    /// `u = −K x`, with `gain` the row-major `n_inputs × n_states` matrix `K`.
    pub fn new(gain: Vec<f64>, n_inputs: usize, n_states: usize) -> Result<Self, SimError> {
        if n_states == 0 {
            return Err(SimError::InvalidArgument(
                "a state feedback needs at least one state".to_owned(),
            ));
        }
        crate::problem::check_len("the feedback gain", n_inputs * n_states, gain.len())?;
        Ok(Self { k: gain, x_ref: vec![0.0; n_states], u_ref: vec![0.0; n_inputs] })
    }

    /// Regulates about `x_ref` with feed-forward `u_ref` (an equilibrium's input, say).
    pub fn with_reference(mut self, x_ref: Vec<f64>, u_ref: Vec<f64>) -> Result<Self, SimError> {
        crate::problem::check_len("x_ref", self.x_ref.len(), x_ref.len())?;
        crate::problem::check_len("u_ref", self.u_ref.len(), u_ref.len())?;
        self.x_ref = x_ref;
        self.u_ref = u_ref;
        Ok(self)
    }

    /// The gain `K`, row-major `m × n`.
    pub fn gain(&self) -> &[f64] {
        &self.k
    }
}

impl Input for StateFeedback {
    fn value(&self, _t: f64, x: &[f64], u: &mut [f64]) {
        let n = self.x_ref.len();
        for ((u, row), u_ref) in u.iter_mut().zip(self.k.chunks_exact(n)).zip(&self.u_ref) {
            let kx: f64 =
                row.iter().zip(x.iter().zip(&self.x_ref)).map(|(k, (x, r))| k * (x - r)).sum();
            *u = u_ref - kx;
        }
    }

    fn n_inputs(&self) -> Option<usize> {
        Some(self.u_ref.len())
    }

    fn n_states(&self) -> Option<usize> {
        Some(self.x_ref.len())
    }
}
