//! Explicit Runge–Kutta steps from a tableau, the allocation-free `Rk4` stepper, and the
//! fixed-step driver.

use crate::dynamics::Dynamics;
use crate::error::SimError;
use crate::input::Input;
use crate::problem::{self, ClosedLoop, Held, Recorder, Rhs, all_finite};
use crate::solution::{Solution, Stats, StopReason};
use crate::tableau::Tableau;

/// Evaluates stages `first..s` of `tab`. `work` is `[k | stage]`: the stage derivatives
/// `k` (`s × n`, stage-major), then one state; stages before `first` must already be in
/// `k` (FSAL). On a non-finite stage state or derivative it returns the stage time, with the
/// stage state left in `stage`. After the last stage `stage` holds that stage's argument,
/// which for an FSAL tableau is the new solution.
pub(crate) fn stages<R: Rhs + ?Sized>(
    tab: &Tableau,
    rhs: &mut R,
    t: f64,
    x: &[f64],
    h: f64,
    work: &mut [f64],
    first: usize,
) -> Result<(), f64> {
    let n = x.len();
    let (k, stage) = work.split_at_mut(tab.stages() * n);
    let stage = &mut stage[..n];
    for i in first..tab.stages() {
        let ti = t + tab.c[i] * h;
        stage.copy_from_slice(x);
        let (done, rest) = k.split_at_mut(i * n);
        for (j, &a) in tab.a[i].iter().enumerate() {
            if a != 0.0 {
                let ha = h * a;
                for (s, kj) in stage.iter_mut().zip(&done[j * n..(j + 1) * n]) {
                    *s += ha * kj;
                }
            }
        }
        if !all_finite(stage) {
            return Err(ti);
        }
        let ki = &mut rest[..n];
        rhs.eval(ti, stage, ki);
        if !all_finite(ki) {
            return Err(ti);
        }
    }
    Ok(())
}

/// One explicit step of `tab` in place. `work` holds at least `(s + 1) n` values.
fn explicit_step<R: Rhs + ?Sized>(
    tab: &Tableau,
    rhs: &mut R,
    t: f64,
    x: &mut [f64],
    h: f64,
    work: &mut [f64],
) -> Result<(), SimError> {
    let n = x.len();
    let s = tab.stages();
    if work.len() < (s + 1) * n {
        return Err(SimError::Dimension {
            what: "the stepper's work buffer",
            expected: (s + 1) * n,
            found: work.len(),
        });
    }
    let work = &mut work[..(s + 1) * n];
    if let Err(ts) = stages(tab, rhs, t, x, h, work, 0) {
        return Err(SimError::NonFinite { t: ts, state: work[s * n..].to_vec() });
    }
    let (k, next) = work.split_at_mut(s * n);
    next.copy_from_slice(x);
    for (j, &b) in tab.b.iter().enumerate() {
        if b != 0.0 {
            let hb = h * b;
            for (y, kj) in next.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                *y += hb * kj;
            }
        }
    }
    if !all_finite(next) {
        return Err(SimError::NonFinite { t: t + h, state: next.to_vec() });
    }
    x.copy_from_slice(next);
    Ok(())
}

/// The classical RK4 step for real-time and embedded loops: it never allocates.
///
/// The work buffer is the caller's: anything that is `AsMut<[f64]>` with at least
/// `5 n` values (four stages and a trial state), such as `[f64; 5 * N]` on the stack, a
/// `&mut [f64]` into static memory, or a `Vec` made once by [`Rk4::new`]. The input is held
/// over the step (zero-order hold), as a sampled controller applies it. Only a failure
/// allocates (the state in the error).
///
/// ```
/// use eom_sim::{Dynamics, Rk4};
///
/// struct Decay;
/// impl Dynamics for Decay {
///     fn n_states(&self) -> usize { 1 }
///     fn n_inputs(&self) -> usize { 0 }
///     fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) { dx[0] = -x[0]; }
/// }
///
/// let mut rk = Rk4::with_buffer([0.0; 5]);
/// let mut x = [1.0];
/// let h = 0.01;
/// for i in 0..100 {
///     rk.step(&Decay, i as f64 * h, &mut x, &[], h)?;
/// }
/// assert!((x[0] - (-1.0f64).exp()).abs() < 1e-9);
/// # Ok::<(), eom_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Rk4<B = Vec<f64>> {
    work: B,
}

impl Rk4<Vec<f64>> {
    /// A stepper for `n_states` states with a work buffer allocated once here.
    pub fn new(n_states: usize) -> Self {
        Self { work: vec![0.0; Self::work_len(n_states)] }
    }

    /// The length of work buffer an `n_states`-state system needs: `5 n`.
    pub const fn work_len(n_states: usize) -> usize {
        5 * n_states
    }
}

impl<B: AsMut<[f64]>> Rk4<B> {
    /// A stepper over the caller's work buffer (at least `5 n` long).
    pub fn with_buffer(work: B) -> Self {
        Self { work }
    }

    /// Advances `x` from `t` to `t + h` with `u` held. On failure `x` is unchanged.
    ///
    /// Errors: [`SimError::Dimension`] if the buffer is shorter than `5 x.len()`;
    /// [`SimError::NonFinite`] if a stage or the result is not finite.
    pub fn step<D: Dynamics + ?Sized>(
        &mut self,
        sys: &D,
        t: f64,
        x: &mut [f64],
        u: &[f64],
        h: f64,
    ) -> Result<(), SimError> {
        let mut rhs = Held { sys, u };
        explicit_step(&Tableau::RK4, &mut rhs, t, x, h, self.work.as_mut())
    }

    /// Gives the work buffer back.
    pub fn into_buffer(self) -> B {
        self.work
    }
}

/// A fixed-step driver: integrates over `[t0, t_end]` with step `h` (the last step
/// shortened to land on `t_end`) and samples every `k`-th step, the first and last points
/// always included. RK4 by default; any explicit [`Tableau`] can be used, the embedded
/// error estimate of a pair is then ignored.
///
/// The input is evaluated at every stage, so a feedback law acts in continuous time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedStep {
    tableau: &'static Tableau,
    h: f64,
    sample_every: usize,
}

impl FixedStep {
    /// RK4 with step `h`.
    pub fn rk4(h: f64) -> Self {
        Self::new(&Tableau::RK4, h)
    }

    /// The method `tableau` with step `h`.
    pub fn new(tableau: &'static Tableau, h: f64) -> Self {
        Self { tableau, h, sample_every: 1 }
    }

    /// Records a sample every `k` steps (default 1).
    pub fn with_sample_every(mut self, k: usize) -> Self {
        self.sample_every = k;
        self
    }

    /// The step size.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Integrates `ẋ = f(t, x, u(t, x))` from `x(t0) = x0` to `t_end`.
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
        if !(self.h > 0.0 && self.h.is_finite()) {
            return Err(SimError::InvalidArgument(format!(
                "the step size must be positive and finite, not {:?}",
                self.h
            )));
        }
        if self.sample_every == 0 {
            return Err(SimError::InvalidArgument("sample_every must be at least 1".to_owned()));
        }
        let steps = step_count(t_end - t0, self.h);
        let mut rhs = ClosedLoop::new(sys, input, m);
        let mut work = vec![0.0; (self.tableau.stages() + 1) * n];
        let mut x = x0.to_vec();
        let mut rec = Recorder::new(input, m);
        rec.push(t0, &x);
        for i in 0..steps {
            let t = t0 + i as f64 * self.h;
            let t_next = if i + 1 == steps { t_end } else { t0 + (i + 1) as f64 * self.h };
            explicit_step(self.tableau, &mut rhs, t, &mut x, t_next - t, &mut work)?;
            if (i + 1) % self.sample_every == 0 || i + 1 == steps {
                rec.push(t_next, &x);
            }
        }
        let stats = Stats {
            accepted_steps: steps,
            rejected_steps: 0,
            rhs_evals: rhs.evals,
            event_evals: 0,
        };
        Ok(rec.finish(sys, stats, Vec::new(), StopReason::Finished))
    }
}

/// Steps of size `h` to cover `span`, the last possibly shorter; a span within rounding of
/// a whole number of steps takes that number, not one more sliver.
fn step_count(span: f64, h: f64) -> usize {
    let r = span / h;
    let whole = r.round();
    let steps = if (r - whole).abs() <= 1e-9 * whole.max(1.0) { whole } else { r.ceil() };
    steps as usize
}
