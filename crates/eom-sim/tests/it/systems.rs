//! Test systems with known solutions, each a `Dynamics` written by hand.

use eom_sim::Dynamics;

/// `q̈ = −ω² q`, state `[q, q̇]`; from `[1, 0]` the solution is `[cos ωt, −ω sin ωt]`.
pub struct Oscillator {
    pub omega: f64,
}

impl Oscillator {
    pub fn exact(&self, t: f64) -> [f64; 2] {
        let w = self.omega;
        [(w * t).cos(), -w * (w * t).sin()]
    }
}

impl Dynamics for Oscillator {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
    }
    fn state_names(&self) -> Vec<String> {
        vec!["q".into(), "dot(q)".into()]
    }
}

/// `y' = −y + sin t`, `y(0) = 1`: `y = 1.5 e^{−t} + (sin t − cos t)/2`. Non-autonomous, so
/// it checks that stage times are right.
pub struct Forced;

impl Forced {
    pub fn exact(t: f64) -> f64 {
        1.5 * (-t).exp() + 0.5 * (t.sin() - t.cos())
    }
}

impl Dynamics for Forced {
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn rhs(&self, t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = -x[0] + t.sin();
    }
}

/// A pendulum `φ̈ = −(g/l) sin φ + u / (m l²)`, state `[φ, φ̇]`, one input (a torque).
pub struct Pendulum {
    pub g: f64,
    pub l: f64,
    pub m: f64,
}

impl Pendulum {
    pub fn energy(&self, x: &[f64]) -> f64 {
        let (m, l) = (self.m, self.l);
        0.5 * m * l * l * x[1] * x[1] + m * self.g * l * (1.0 - x[0].cos())
    }
}

impl Dynamics for Pendulum {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.g / self.l * x[0].sin() + u[0] / (self.m * self.l * self.l);
    }
    fn state_names(&self) -> Vec<String> {
        vec!["phi".into(), "dot(phi)".into()]
    }
    fn input_names(&self) -> Vec<String> {
        vec!["T".into()]
    }
}

/// `ẍ = u`, state `[x, ẋ]`, with its Jacobian.
pub struct DoubleIntegrator;

impl Dynamics for DoubleIntegrator {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = u[0];
    }
    fn jacobian(&self, _t: f64, _x: &[f64], _u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        a.copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
        b.copy_from_slice(&[0.0, 1.0]);
        true
    }
}

/// Free fall `ÿ = −g`, state `[y, ẏ]`.
pub struct FreeFall {
    pub g: f64,
}

impl Dynamics for FreeFall {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.g;
    }
}

/// `x' = x²`: from `x(0) = 1` the solution `1/(1 − t)` blows up at `t = 1`.
pub struct Blowup;

impl Dynamics for Blowup {
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = x[0] * x[0];
    }
}

/// `x' = −x` that returns NaN after `t_nan`, as a model with a domain error would.
pub struct NanAfter {
    pub t_nan: f64,
}

impl Dynamics for NanAfter {
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn rhs(&self, t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = if t > self.t_nan { f64::NAN } else { -x[0] };
    }
}

/// Least-squares slope of `log y` against `log x`.
pub fn log_log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}
