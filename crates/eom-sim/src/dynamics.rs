//! The `Dynamics` trait: what generated code and the expression tape both implement.

use crate::error::SimError;
use crate::problem::all_finite;

/// A first-order system `ẋ = f(t, x, u)` with `n_states` states and `n_inputs` inputs.
///
/// For a mechanical model `M(q) q̈ = F(q, q̇, u)` the state is `[q, q̇]`. The trait is
/// object safe: solvers accept `&dyn Dynamics` as well as concrete types.
pub trait Dynamics {
    /// Number of states `n` (the length of `x` and `dx`).
    fn n_states(&self) -> usize;

    /// Number of inputs `m` (the length of `u`).
    fn n_inputs(&self) -> usize;

    /// Writes `f(t, x, u)` into `dx`. Solvers always pass slices of the lengths above.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]);

    /// Writes the Jacobians `A = ∂f/∂x` (row-major `n × n`) and `B = ∂f/∂u` (row-major
    /// `n × m`) and returns `true`, or returns `false` without writing when the system does
    /// not provide them (the default); [`linearize`] then uses finite differences.
    fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        let _ = (t, x, u, a, b);
        false
    }

    /// Names of the states, in order; `x0, x1, …` by default.
    fn state_names(&self) -> Vec<String> {
        (0..self.n_states()).map(|i| format!("x{i}")).collect()
    }

    /// Names of the inputs, in order; `u0, u1, …` by default.
    fn input_names(&self) -> Vec<String> {
        (0..self.n_inputs()).map(|i| format!("u{i}")).collect()
    }
}

macro_rules! forward_dynamics {
    ($($ty:ty),*) => {$(
        impl<D: Dynamics + ?Sized> Dynamics for $ty {
            fn n_states(&self) -> usize {
                (**self).n_states()
            }
            fn n_inputs(&self) -> usize {
                (**self).n_inputs()
            }
            fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
                (**self).rhs(t, x, u, dx)
            }
            fn jacobian(&self, t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
                (**self).jacobian(t, x, u, a, b)
            }
            fn state_names(&self) -> Vec<String> {
                (**self).state_names()
            }
            fn input_names(&self) -> Vec<String> {
                (**self).input_names()
            }
        }
    )*};
}

forward_dynamics!(&D, Box<D>);

/// The linear system `δẋ = A δx + B δu` about an operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// `∂f/∂x`, row-major `n × n`.
    pub a: Vec<f64>,
    /// `∂f/∂u`, row-major `n × m`.
    pub b: Vec<f64>,
    /// Number of states `n`.
    pub n_states: usize,
    /// Number of inputs `m`.
    pub n_inputs: usize,
    /// Whether `A` and `B` came from [`Dynamics::jacobian`] rather than finite differences.
    pub analytic: bool,
}

impl Linearization {
    /// `A[i][j]`.
    pub fn a(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n_states + j]
    }

    /// `B[i][j]`.
    pub fn b(&self, i: usize, j: usize) -> f64 {
        self.b[i * self.n_inputs + j]
    }
}

/// Linearizes `sys` about `(t, x, u)`: the system's own [`Dynamics::jacobian`] when it has
/// one, otherwise central differences with step `∛ε · max(1, |·|)` (about 8 correct digits).
pub fn linearize<D: Dynamics + ?Sized>(
    sys: &D,
    t: f64,
    x: &[f64],
    u: &[f64],
) -> Result<Linearization, SimError> {
    let (n, m) = (sys.n_states(), sys.n_inputs());
    crate::problem::check_len("x", n, x.len())?;
    crate::problem::check_len("u", m, u.len())?;
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n * m];
    let analytic = sys.jacobian(t, x, u, &mut a, &mut b);
    if !analytic {
        let mut xp = x.to_vec();
        let mut up = u.to_vec();
        let mut fp = vec![0.0; n];
        let mut fm = vec![0.0; n];
        for j in 0..n {
            let d = f64::EPSILON.cbrt() * x[j].abs().max(1.0);
            xp[j] = x[j] + d;
            sys.rhs(t, &xp, u, &mut fp);
            xp[j] = x[j] - d;
            sys.rhs(t, &xp, u, &mut fm);
            xp[j] = x[j];
            for i in 0..n {
                a[i * n + j] = (fp[i] - fm[i]) / (2.0 * d);
            }
        }
        for j in 0..m {
            let d = f64::EPSILON.cbrt() * u[j].abs().max(1.0);
            up[j] = u[j] + d;
            sys.rhs(t, x, &up, &mut fp);
            up[j] = u[j] - d;
            sys.rhs(t, x, &up, &mut fm);
            up[j] = u[j];
            for i in 0..n {
                b[i * m + j] = (fp[i] - fm[i]) / (2.0 * d);
            }
        }
    }
    if !all_finite(&a) || !all_finite(&b) {
        return Err(SimError::NonFinite { t, state: x.to_vec() });
    }
    Ok(Linearization { a, b, n_states: n, n_inputs: m, analytic })
}
