//! What every solver shares: argument checks, the closed-loop right-hand side, and the
//! recorder that turns samples into a `Solution`.

use crate::dynamics::Dynamics;
use crate::error::SimError;
use crate::event::EventHit;
use crate::input::Input;
use crate::solution::{Solution, Stats, StopReason};

pub(crate) fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

pub(crate) fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), SimError> {
    if expected == found { Ok(()) } else { Err(SimError::Dimension { what, expected, found }) }
}

/// Checks an initial-value problem and returns `(n_states, n_inputs)`.
pub(crate) fn check<D, I>(
    sys: &D,
    input: &I,
    t0: f64,
    t_end: f64,
    x0: &[f64],
) -> Result<(usize, usize), SimError>
where
    D: Dynamics + ?Sized,
    I: Input + ?Sized,
{
    let (n, m) = (sys.n_states(), sys.n_inputs());
    if n == 0 {
        return Err(SimError::InvalidArgument("the system has no states".to_owned()));
    }
    check_len("x0", n, x0.len())?;
    if let Some(k) = input.n_inputs() {
        check_len("the input's value", m, k)?;
    }
    if let Some(k) = input.n_states() {
        check_len("the input's state", n, k)?;
    }
    if !t0.is_finite() || !t_end.is_finite() {
        return Err(SimError::InvalidArgument(format!(
            "the time span [{t0:?}, {t_end:?}] is not finite"
        )));
    }
    if t_end < t0 {
        return Err(SimError::InvalidArgument(format!(
            "the end time {t_end:?} is before the start time {t0:?} (only forward integration is supported)"
        )));
    }
    if !all_finite(x0) {
        return Err(SimError::NonFinite { t: t0, state: x0.to_vec() });
    }
    Ok((n, m))
}

/// A right-hand side `ẋ = f(t, x)` as the steppers see it, counting its evaluations.
pub(crate) trait Rhs {
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
}

/// `f(t, x, u(t, x))`: a system closed by an input, evaluated at every stage.
pub(crate) struct ClosedLoop<'a, D: ?Sized, I: ?Sized> {
    sys: &'a D,
    input: &'a I,
    u: Vec<f64>,
    pub(crate) evals: usize,
}

impl<'a, D: Dynamics + ?Sized, I: Input + ?Sized> ClosedLoop<'a, D, I> {
    pub(crate) fn new(sys: &'a D, input: &'a I, n_inputs: usize) -> Self {
        Self { sys, input, u: vec![0.0; n_inputs], evals: 0 }
    }
}

impl<D: Dynamics + ?Sized, I: Input + ?Sized> Rhs for ClosedLoop<'_, D, I> {
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.evals += 1;
        self.input.value(t, x, &mut self.u);
        self.sys.rhs(t, x, &self.u, dx);
    }
}

/// `f(t, x, u)` with `u` held over the step, as a sampled controller applies it.
pub(crate) struct Held<'a, D: ?Sized> {
    pub(crate) sys: &'a D,
    pub(crate) u: &'a [f64],
}

impl<D: Dynamics + ?Sized> Rhs for Held<'_, D> {
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.sys.rhs(t, x, self.u, dx);
    }
}

/// Collects samples (time, state, and the input at that time and state).
pub(crate) struct Recorder<'a, I: ?Sized> {
    input: &'a I,
    u: Vec<f64>,
    times: Vec<f64>,
    states: Vec<f64>,
    inputs: Vec<f64>,
}

impl<'a, I: Input + ?Sized> Recorder<'a, I> {
    pub(crate) fn new(input: &'a I, n_inputs: usize) -> Self {
        Self {
            input,
            u: vec![0.0; n_inputs],
            times: Vec::new(),
            states: Vec::new(),
            inputs: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, t: f64, x: &[f64]) {
        self.input.value(t, x, &mut self.u);
        self.times.push(t);
        self.states.extend_from_slice(x);
        self.inputs.extend_from_slice(&self.u);
    }

    pub(crate) fn finish<D: Dynamics + ?Sized>(
        self,
        sys: &D,
        stats: Stats,
        events: Vec<EventHit>,
        stop: StopReason,
    ) -> Solution {
        let n_states = sys.n_states();
        Solution {
            n_inputs: self.u.len(),
            n_states,
            times: self.times,
            states: self.states,
            inputs: self.inputs,
            state_names: sys.state_names(),
            input_names: sys.input_names(),
            stats,
            events,
            stop,
        }
    }
}
