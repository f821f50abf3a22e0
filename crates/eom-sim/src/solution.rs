//! The result of a simulation.

use std::fmt::Write as _;

use crate::event::EventHit;

/// Work counters of one solve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps taken (and, for adaptive methods, accepted).
    pub accepted_steps: usize,
    /// Steps rejected by the error control (or because a stage was not finite).
    pub rejected_steps: usize,
    /// Evaluations of the right-hand side.
    pub rhs_evals: usize,
    /// Evaluations of event functions.
    pub event_evals: usize,
}

/// Why a solve that succeeded ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// It reached the end time.
    Finished,
    /// A terminal event fired; `event` is its index in the order events were added.
    Event {
        /// Index of the event.
        event: usize,
    },
}

/// A simulated trajectory: sample times, the state and the input at each, statistics, and
/// the events that fired.
///
/// States are stored row per sample; [`Solution::state`] is one row and
/// [`Solution::state_column`] one component over time.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub(crate) times: Vec<f64>,
    pub(crate) states: Vec<f64>,
    pub(crate) inputs: Vec<f64>,
    pub(crate) n_states: usize,
    pub(crate) n_inputs: usize,
    pub(crate) state_names: Vec<String>,
    pub(crate) input_names: Vec<String>,
    pub(crate) stats: Stats,
    pub(crate) events: Vec<EventHit>,
    pub(crate) stop: StopReason,
}

impl Solution {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no samples (never the case for a solution a solver returned).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Sample times, increasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The state at sample `k`.
    ///
    /// # Panics
    /// If `k >= self.len()`.
    pub fn state(&self, k: usize) -> &[f64] {
        &self.states[k * self.n_states..(k + 1) * self.n_states]
    }

    /// The input at sample `k`, evaluated at that sample's time and state.
    ///
    /// # Panics
    /// If `k >= self.len()`.
    pub fn input(&self, k: usize) -> &[f64] {
        &self.inputs[k * self.n_inputs..(k + 1) * self.n_inputs]
    }

    /// The states, one row per sample.
    pub fn states(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        (0..self.len()).map(|k| self.state(k))
    }

    /// The inputs, one row per sample.
    pub fn inputs(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        (0..self.len()).map(|k| self.input(k))
    }

    /// State component `i` over time.
    ///
    /// # Panics
    /// If `i >= self.n_states()`.
    pub fn state_column(&self, i: usize) -> Vec<f64> {
        assert!(i < self.n_states, "state index {i} out of range");
        self.states().map(|x| x[i]).collect()
    }

    /// Input component `j` over time.
    ///
    /// # Panics
    /// If `j >= self.n_inputs()`.
    pub fn input_column(&self, j: usize) -> Vec<f64> {
        assert!(j < self.n_inputs, "input index {j} out of range");
        self.inputs().map(|u| u[j]).collect()
    }

    /// A state or input over time, by the name the system gave it.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        if let Some(i) = self.state_names.iter().position(|s| s == name) {
            Some(self.state_column(i))
        } else {
            let j = self.input_names.iter().position(|s| s == name)?;
            Some(self.input_column(j))
        }
    }

    /// The last sample's time.
    pub fn final_time(&self) -> f64 {
        self.times[self.len() - 1]
    }

    /// The last sample's state.
    pub fn final_state(&self) -> &[f64] {
        self.state(self.len() - 1)
    }

    /// Names of the states.
    pub fn state_names(&self) -> &[String] {
        &self.state_names
    }

    /// Names of the inputs.
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Events that fired, in time order (a terminal event is the last).
    pub fn events(&self) -> &[EventHit] {
        &self.events
    }

    /// Why the solve ended.
    pub fn stop_reason(&self) -> StopReason {
        self.stop
    }

    /// The samples as CSV: a header `t,<states>,<inputs>` and one line per sample, numbers
    /// in Rust's shortest round-trip form.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("t");
        for name in self.state_names.iter().chain(&self.input_names) {
            out.push(',');
            out.push_str(name);
        }
        out.push('\n');
        for k in 0..self.len() {
            let _ = write!(out, "{:?}", self.times[k]);
            for v in self.state(k).iter().chain(self.input(k)) {
                let _ = write!(out, ",{v:?}");
            }
            out.push('\n');
        }
        out
    }
}
