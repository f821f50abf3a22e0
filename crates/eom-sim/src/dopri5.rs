//! The adaptive Dormand–Prince 5(4) solver with PI step-size control, dense output and
//! events.

use crate::dynamics::Dynamics;
use crate::error::SimError;
use crate::event::{Event, EventHit, brent};
use crate::input::Input;
use crate::problem::{self, ClosedLoop, Recorder, Rhs, all_finite};
use crate::rk::stages;
use crate::solution::{Solution, Stats, StopReason};
use crate::tableau::Tableau;

/// Coefficients of the fourth-order continuous extension of DOPRI5 (Hairer, Nørsett &
/// Wanner, *Solving ODEs I*, §II.6, as in their code `dopri5`), weights of `k1, k3 … k7`.
const DENSE: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Where the solution is sampled.
#[derive(Debug, Clone, PartialEq)]
enum Samples {
    /// The start and the end of every accepted step.
    Steps,
    /// These times, by dense output.
    Times(Vec<f64>),
}

/// The adaptive Dormand–Prince 5(4) method: fifth-order steps (local extrapolation) with
/// the embedded fourth-order error estimate, FSAL (six evaluations a step), PI step-size
/// control, dense output, and events.
///
/// The error of a step is the RMS norm of `e_i / (atol + rtol · max(|x_i|, |x̂_i|))` and the
/// step is accepted when it is at most 1. The next step is
/// `h · clamp(safety · err^−(1/5 − 0.75 β) · err_prev^β, min_factor, max_factor)`
/// (Hairer & Wanner's stabilized control, after Gustafsson and Söderlind), never larger
/// than the step just rejected right after a rejection. A step with a non-finite stage is
/// rejected like a too-large one (the step shrinks by `min_factor`).
///
/// ```
/// use eom_sim::{Dopri5, Dynamics, ZeroInput};
///
/// struct Oscillator;
/// impl Dynamics for Oscillator {
///     fn n_states(&self) -> usize { 2 }
///     fn n_inputs(&self) -> usize { 0 }
///     fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
///         dx[0] = x[1];
///         dx[1] = -x[0];
///     }
/// }
///
/// let sol = Dopri5::new()
///     .with_rtol(1e-10)
///     .with_atol(1e-12)
///     .with_sample_times(vec![0.0, 1.0, 2.0])
///     .solve(&Oscillator, &ZeroInput, 0.0, 2.0, &[1.0, 0.0])?;
/// assert_eq!(sol.times(), &[0.0, 1.0, 2.0]);
/// assert!((sol.state(1)[0] - 1.0f64.cos()).abs() < 1e-9);
/// # Ok::<(), eom_sim::SimError>(())
/// ```
#[derive(Debug)]
pub struct Dopri5<'a> {
    rtol: f64,
    atol: f64,
    h0: Option<f64>,
    h_max: f64,
    max_steps: usize,
    safety: f64,
    min_factor: f64,
    max_factor: f64,
    beta: f64,
    samples: Samples,
    events: Vec<Event<'a>>,
}

impl Default for Dopri5<'_> {
    fn default() -> Self {
        Self::new()
    }
}

impl<'a> Dopri5<'a> {
    /// Defaults: `rtol = 1e-6`, `atol = 1e-9`, automatic initial step, no step limit,
    /// 100 000 steps, safety 0.9, factors in `[0.2, 10]`, `β = 0.04`, a sample per step.
    pub fn new() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            beta: 0.04,
            samples: Samples::Steps,
            events: Vec::new(),
        }
    }

    /// Relative tolerance.
    pub fn with_rtol(mut self, rtol: f64) -> Self {
        self.rtol = rtol;
        self
    }

    /// Absolute tolerance (the same for every component).
    pub fn with_atol(mut self, atol: f64) -> Self {
        self.atol = atol;
        self
    }

    /// The first step to try, instead of Hairer's estimate (which costs one evaluation).
    pub fn with_h0(mut self, h0: f64) -> Self {
        self.h0 = Some(h0);
        self
    }

    /// The largest step allowed.
    pub fn with_h_max(mut self, h_max: f64) -> Self {
        self.h_max = h_max;
        self
    }

    /// The step budget, accepted and rejected steps together; past it the solve fails
    /// with [`SimError::MaxSteps`].
    pub fn with_max_steps(mut self, max_steps: usize) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// The safety factor of the step-size control, in `(0, 1]`.
    pub fn with_safety(mut self, safety: f64) -> Self {
        self.safety = safety;
        self
    }

    /// The bounds of the ratio of one step to the previous: `0 < min ≤ 1 ≤ max`.
    pub fn with_factor_limits(mut self, min_factor: f64, max_factor: f64) -> Self {
        self.min_factor = min_factor;
        self.max_factor = max_factor;
        self
    }

    /// The PI controller's `β` (0 gives the classical I controller; at most 0.1).
    pub fn with_beta(mut self, beta: f64) -> Self {
        self.beta = beta;
        self
    }

    /// Samples the solution at these times (increasing, within the time span) by dense
    /// output, instead of at every step.
    pub fn with_sample_times(mut self, times: Vec<f64>) -> Self {
        self.samples = Samples::Times(times);
        self
    }

    /// Samples the solution at the start and at the end of every accepted step (the default).
    pub fn with_step_samples(mut self) -> Self {
        self.samples = Samples::Steps;
        self
    }

    /// Adds an event; events are numbered in the order they are added.
    pub fn with_event(mut self, event: Event<'a>) -> Self {
        self.events.push(event);
        self
    }

    fn check_options(&self, t0: f64, t_end: f64) -> Result<(), SimError> {
        let bad = |what: String| Err(SimError::InvalidArgument(what));
        if !(self.rtol >= 0.0 && self.atol >= 0.0 && self.rtol.is_finite() && self.atol.is_finite())
            || self.rtol + self.atol == 0.0
        {
            return bad(format!(
                "tolerances must be finite, non-negative and not both zero (rtol = {:?}, atol = {:?})",
                self.rtol, self.atol
            ));
        }
        if let Some(h0) = self.h0
            && !(h0 > 0.0 && h0.is_finite())
        {
            return bad(format!("h0 must be positive and finite, not {h0:?}"));
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad(format!("h_max must be positive, not {:?}", self.h_max));
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad(format!("the safety factor must be in (0, 1], not {:?}", self.safety));
        }
        if !(self.min_factor > 0.0 && self.min_factor <= 1.0 && self.max_factor >= 1.0) {
            return bad(format!(
                "step factor limits must satisfy 0 < min <= 1 <= max (min = {:?}, max = {:?})",
                self.min_factor, self.max_factor
            ));
        }
        if !(0.0..=0.1).contains(&self.beta) {
            return bad(format!("beta must be in [0, 0.1], not {:?}", self.beta));
        }
        if let Samples::Times(times) = &self.samples {
            for (k, &tk) in times.iter().enumerate() {
                if !(t0..=t_end).contains(&tk) {
                    return bad(format!(
                        "sample time {tk:?} is outside the time span [{t0:?}, {t_end:?}]"
                    ));
                }
                if k > 0 && tk < times[k - 1] {
                    return bad(format!(
                        "sample times must not decrease ({:?} then {tk:?})",
                        times[k - 1]
                    ));
                }
            }
        }
        Ok(())
    }

    /// Integrates `ẋ = f(t, x, u(t, x))` from `x(t0) = x0` to `t_end`, or to the first
    /// terminal event.
    ///
    /// With a terminal event the samples are those before the event, then the event's
    /// time and state as the last sample.
    pub fn solve<D, I>(
        &self,
        sys: &D,
        input: &I,
        t0: f64,
        t_end: f64,
        x0: &[f64],
    ) -> Result<Solution, SimError>
    where
        D: Dynamics + ?Sized,
        I: Input + ?Sized,
    {
        let (n, m) = problem::check(sys, input, t0, t_end, x0)?;
        self.check_options(t0, t_end)?;
        let tab = &Tableau::DOPRI5;
        let s = tab.stages();

        let mut rhs = ClosedLoop::new(sys, input, m);
        let mut stats = Stats::default();
        let mut rec = Recorder::new(input, m);
        let mut hits = Vec::new();

        // work = [k1 … k7 | stage]; after a step, stage is the new solution (FSAL) and k7
        // its derivative.
        let mut work = vec![0.0; (s + 1) * n];
        let mut dense = Dense::new(n);
        let mut x = x0.to_vec();
        let mut t = t0;

        rhs.eval(t, &x, &mut work[..n]);
        if !all_finite(&work[..n]) {
            return Err(SimError::NonFinite { t, state: x });
        }

        let sample_times: &[f64] = match &self.samples {
            Samples::Steps => {
                rec.push(t, &x);
                &[]
            }
            Samples::Times(times) => times,
        };
        let mut next_sample = sample_times.partition_point(|&tk| tk <= t0);
        for _ in 0..next_sample {
            rec.push(t, &x);
        }

        let mut g_prev: Vec<f64> = self.events.iter().map(|e| e.eval(t, &x)).collect();
        stats.event_evals += self.events.len();

        if t_end == t0 {
            return Ok(finish(rec, sys, stats, rhs.evals, hits, StopReason::Finished));
        }

        let mut h = match self.h0 {
            Some(h0) => h0,
            None => self.initial_step(&mut rhs, t, &x, &mut work),
        };
        h = h.min(self.h_max).min(t_end - t0);

        let expo = 0.2 - 0.75 * self.beta;
        let mut err_prev: f64 = 1e-4;
        let mut rejected_last = false;
        // The last non-finite stage, reported if the step size then underflows.
        let mut non_finite: Option<(f64, Vec<f64>)> = None;
        let mut attempts = 0;
        let mut g_new = vec![0.0; self.events.len()];

        loop {
            if attempts >= self.max_steps {
                return Err(SimError::MaxSteps { t, state: x });
            }
            if h <= 10.0 * f64::EPSILON * t.abs() || h < f64::MIN_POSITIVE {
                return Err(match non_finite {
                    Some((t, state)) => SimError::NonFinite { t, state },
                    None => SimError::StepSizeUnderflow { t, h, state: x },
                });
            }
            attempts += 1;
            let last = t + 1.01 * h >= t_end;
            if last {
                h = t_end - t;
            }

            if let Err(ts) = stages(tab, &mut rhs, t, &x, h, &mut work, 1) {
                non_finite = Some((ts, work[s * n..].to_vec()));
                stats.rejected_steps += 1;
                rejected_last = true;
                h *= self.min_factor;
                continue;
            }
            let err = error_norm(tab, &work, &x, h, self.rtol, self.atol);
            if !err.is_finite() {
                non_finite = Some((t + h, work[s * n..].to_vec()));
                stats.rejected_steps += 1;
                rejected_last = true;
                h *= self.min_factor;
                continue;
            }
            non_finite = None;
            let fac = err.powf(expo);
            if err > 1.0 {
                stats.rejected_steps += 1;
                rejected_last = true;
                h /= (fac / self.safety).min(1.0 / self.min_factor);
                continue;
            }

            // Accepted.
            stats.accepted_steps += 1;
            let t_new = if last { t_end } else { t + h };
            let x_new = &work[s * n..];
            dense.valid = false;

            // Events, in time order; the first terminal one ends the solve.
            let mut found: Vec<(f64, usize)> = Vec::new();
            for (i, ev) in self.events.iter().enumerate() {
                g_new[i] = ev.eval(t_new, x_new);
                stats.event_evals += 1;
                if ev.direction().crosses(g_prev[i], g_new[i]) {
                    let root = if g_new[i] == 0.0 {
                        t_new
                    } else {
                        dense.prepare(&work, &x, h);
                        let mut evals = 0;
                        let root = brent(
                            |tau| {
                                evals += 1;
                                dense.eval((tau - t) / h, tau, ev)
                            },
                            t,
                            t_new,
                            g_prev[i],
                            g_new[i],
                            1e-12,
                        );
                        stats.event_evals += evals;
                        root
                    };
                    found.push((root, i));
                }
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let stop = found.iter().position(|&(_, i)| self.events[i].is_terminal());
            if let Some(p) = stop {
                found.truncate(p + 1);
            }
            for &(te, i) in &found {
                let state = if te == t_new {
                    x_new.to_vec()
                } else {
                    dense.prepare(&work, &x, h);
                    dense.at((te - t) / h).to_vec()
                };
                hits.push(EventHit { event: i, t: te, state });
            }
            let t_stop = stop.map(|p| found[p].0);

            // Samples in (t, t_new], or before a terminal event.
            while next_sample < sample_times.len() {
                let tau = sample_times[next_sample];
                let due = match t_stop {
                    Some(ts) => tau < ts,
                    None => tau <= t_new,
                };
                if !due {
                    break;
                }
                if tau == t_new {
                    rec.push(tau, x_new);
                } else {
                    dense.prepare(&work, &x, h);
                    rec.push(tau, dense.at((tau - t) / h));
                }
                next_sample += 1;
            }

            if let Some(p) = stop {
                let hit = hits.last().expect("the terminal event was just recorded");
                rec.push(hit.t, &hit.state);
                let event = found[p].1;
                return Ok(finish(rec, sys, stats, rhs.evals, hits, StopReason::Event { event }));
            }
            if matches!(self.samples, Samples::Steps) {
                rec.push(t_new, x_new);
            }

            // Advance: FSAL, the last stage's derivative is the next first.
            x.copy_from_slice(x_new);
            work.copy_within((s - 1) * n..s * n, 0);
            std::mem::swap(&mut g_prev, &mut g_new);
            t = t_new;
            if last {
                return Ok(finish(rec, sys, stats, rhs.evals, hits, StopReason::Finished));
            }

            let fac = (fac / err_prev.powf(self.beta) / self.safety)
                .clamp(1.0 / self.max_factor, 1.0 / self.min_factor);
            let mut h_new = (h / fac).min(self.h_max);
            if rejected_last {
                h_new = h_new.min(h);
            }
            err_prev = err.max(1e-4);
            rejected_last = false;
            h = h_new;
        }
    }

    /// Hairer's initial step: a first guess from `|x| / |f|`, refined by an estimate of the
    /// second derivative so that the first step's error is about the tolerance. One
    /// evaluation; `work` holds `f(t, x)` in its first row and is scratch after it.
    fn initial_step<R: Rhs>(&self, rhs: &mut R, t: f64, x: &[f64], work: &mut [f64]) -> f64 {
        let n = x.len();
        let (f0, rest) = work.split_at_mut(n);
        let (x1, rest) = rest.split_at_mut(n);
        let f1 = &mut rest[..n];
        let scale = |i: usize| self.atol + self.rtol * x[i].abs();
        let rms = |v: &dyn Fn(usize) -> f64| {
            ((0..n).map(|i| v(i).powi(2)).sum::<f64>() / n as f64).sqrt()
        };
        let d0 = rms(&|i| x[i] / scale(i));
        let d1 = rms(&|i| f0[i] / scale(i));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(self.h_max);
        for i in 0..n {
            x1[i] = x[i] + h0 * f0[i];
        }
        rhs.eval(t + h0, x1, f1);
        let d2 = rms(&|i| (f1[i] - f0[i]) / scale(i)) / h0;
        if !d2.is_finite() {
            return h0;
        }
        let h1 =
            if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
        (100.0 * h0).min(h1)
    }
}

fn finish<D: Dynamics + ?Sized, I: Input + ?Sized>(
    rec: Recorder<'_, I>,
    sys: &D,
    mut stats: Stats,
    rhs_evals: usize,
    hits: Vec<EventHit>,
    stop: StopReason,
) -> Solution {
    stats.rhs_evals = rhs_evals;
    rec.finish(sys, stats, hits, stop)
}

/// RMS norm of the embedded error estimate `h Σ e_j k_j`, scaled by the tolerances.
fn error_norm(tab: &Tableau, work: &[f64], x: &[f64], h: f64, rtol: f64, atol: f64) -> f64 {
    let n = x.len();
    let x_new = &work[tab.stages() * n..];
    let mut sum = 0.0;
    for i in 0..n {
        let mut e = 0.0;
        for (j, &ej) in tab.e.iter().enumerate() {
            if ej != 0.0 {
                e += ej * work[j * n + i];
            }
        }
        let sc = atol + rtol * x[i].abs().max(x_new[i].abs());
        sum += (h * e / sc).powi(2);
    }
    (sum / n as f64).sqrt()
}

/// The dense output of the last step: `x(t + θh) = r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5)))`.
struct Dense {
    n: usize,
    r: Vec<f64>,
    out: Vec<f64>,
    valid: bool,
}

impl Dense {
    fn new(n: usize) -> Self {
        Self { n, r: vec![0.0; 5 * n], out: vec![0.0; n], valid: false }
    }

    /// Computes the coefficients of the step from `x` with stages in `work` (once per step).
    fn prepare(&mut self, work: &[f64], x: &[f64], h: f64) {
        if self.valid {
            return;
        }
        let n = self.n;
        let k = |j: usize, i: usize| work[j * n + i];
        let x_new = &work[7 * n..];
        for i in 0..n {
            let diff = x_new[i] - x[i];
            let bspl = h * k(0, i) - diff;
            self.r[i] = x[i];
            self.r[n + i] = diff;
            self.r[2 * n + i] = bspl;
            self.r[3 * n + i] = diff - h * k(6, i) - bspl;
            self.r[4 * n + i] = h * (0..7).map(|j| DENSE[j] * k(j, i)).sum::<f64>();
        }
        self.valid = true;
    }

    /// The state at `θ` in `[0, 1]` of the prepared step.
    fn at(&mut self, theta: f64) -> &[f64] {
        let n = self.n;
        let th1 = 1.0 - theta;
        for i in 0..n {
            let r = |c: usize| self.r[c * n + i];
            self.out[i] = r(0) + theta * (r(1) + th1 * (r(2) + theta * (r(3) + th1 * r(4))));
        }
        &self.out
    }

    /// An event function on the dense output.
    fn eval(&mut self, theta: f64, t: f64, ev: &Event<'_>) -> f64 {
        let x = self.at(theta);
        ev.eval(t, x)
    }
}
