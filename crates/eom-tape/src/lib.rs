//! # eom-tape: run any model without compiling Rust
//!
//! [`TapeModel`] lowers the mass matrix, forcing and energies of an
//! [`eom_mech::Equations`] to one [`eom_sym::Tape`] whose inputs are the state, the inputs
//! and the parameters (so parameters can change without recompiling), and implements
//! [`eom_sim::Dynamics`] over the equations' [`State`](eom_mech::State) `x = [q, u]`:
//! `ẋ = [q̇(q, u), M⁻¹F]`, with `M u̇ = F` solved by a Cholesky factorization at every call
//! (no allocation per call). With velocity constraints the state holds the independent
//! speeds: each call solves the dependent ones and reduces `M`, `F` to them numerically
//! (`constrained`).
//!
//! ```
//! use eom_mech::chain::{Base, chain};
//! use eom_sim::{Dopri5, Dynamics, ZeroInput};
//! use eom_tape::TapeModel;
//!
//! // One uniform rod on a cart (`eom model chain --links 1`), built in code.
//! let eq = eom_mech::lagrange(&chain(1, Base::Cart)?)?;
//! let mut model = TapeModel::new(&eq)?;
//! assert_eq!((model.n_states(), model.n_inputs()), (4, 1));
//! model.set_parameter("l_1", 0.8)?; // no recompilation
//!
//! // Released 0.1 rad from the upward vertical, the rod falls.
//! let sol = Dopri5::new().solve(&model, &ZeroInput, 0.0, 1.0, &[0.0, 0.1, 0.0, 0.0])?;
//! assert!(sol.final_state()[1] > 0.1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod constrained;

use std::cell::RefCell;

use constrained::Reduction;
pub use constrained::multipliers_route;
use eom_mech::Equations;
use eom_sim::Dynamics;
use eom_sym::{Id, SymError, Symbol, Tape};

/// Why a tape model could not be built or evaluated.
#[derive(Debug, thiserror::Error)]
pub enum TapeError {
    /// The expressions need a symbol the tape does not provide.
    #[error("cannot compile the model: {0}")]
    Compile(#[from] SymError),
    /// No parameter of that name.
    #[error("no parameter `{name}` (the parameters are {known})")]
    UnknownParameter {
        /// The name given.
        name: String,
        /// The model's parameters.
        known: String,
    },
    /// The mass matrix is not positive definite at this state.
    #[error("the mass matrix is singular or not positive definite at t = {t}, state {state:?}")]
    SingularMassMatrix {
        /// Time.
        t: f64,
        /// State.
        state: Vec<f64>,
    },
}

/// A model evaluated through the compiled tape.
#[derive(Debug)]
pub struct TapeModel {
    tape: Tape,
    /// Number of coordinates.
    n: usize,
    /// Number of speeds (the size of `M`).
    ns: usize,
    /// Number of inputs.
    nu: usize,
    /// Whether the tape computes `q̇` (after `M`, `F`, `K`, `Π`), or `q̇ = u` is copied.
    kinematic: bool,
    names: Vec<String>,
    input_names: Vec<String>,
    parameter_names: Vec<String>,
    /// With velocity constraints: the split of the speeds, and the tape of `A` and `b`.
    constrained: Option<(Reduction, Tape)>,
    /// The names of the constraint rows kept (none without constraints).
    constraint_names: Vec<String>,
    /// With configuration constraints: the tape of `f(q)` and `∂f/∂q_d` (row-major), the
    /// constraints' names and the dependent coordinates.
    configuration: Option<Configuration>,
    /// Tape inputs: coordinates, all speeds, inputs, parameters.
    args: RefCell<Vec<f64>>,
    scratch: RefCell<Vec<f64>>,
    out: RefCell<Vec<f64>>,
    work: RefCell<Vec<f64>>,
    /// `A` and `b` of the constraints, and their tape's scratch.
    constraint_out: RefCell<(Vec<f64>, Vec<f64>)>,
    /// The reduction's work arrays.
    reduction: RefCell<constrained::Scratch>,
}

impl Clone for TapeModel {
    fn clone(&self) -> Self {
        TapeModel {
            tape: self.tape.clone(),
            n: self.n,
            ns: self.ns,
            nu: self.nu,
            kinematic: self.kinematic,
            constrained: self.constrained.clone(),
            configuration: self.configuration.clone(),
            constraint_names: self.constraint_names.clone(),
            names: self.names.clone(),
            input_names: self.input_names.clone(),
            parameter_names: self.parameter_names.clone(),
            args: RefCell::new(self.args.borrow().clone()),
            scratch: RefCell::new(self.scratch.borrow().clone()),
            out: RefCell::new(self.out.borrow().clone()),
            work: RefCell::new(self.work.borrow().clone()),
            constraint_out: RefCell::new(self.constraint_out.borrow().clone()),
            reduction: RefCell::new(self.reduction.borrow().clone()),
        }
    }
}

impl TapeModel {
    /// Compiles `eq` with its parameters at the model's values.
    pub fn new(eq: &Equations) -> Result<TapeModel, TapeError> {
        let sys = &eq.system;
        let state = &eq.state;
        let (n, ns) = (state.n_coordinates(), state.n_speeds());
        let nu = sys.inputs.len();
        let mut inputs: Vec<Symbol> = state.symbols();
        inputs.extend(eq.inputs());
        inputs.extend(sys.parameters.iter().map(|p| p.quantity.symbol));
        let mut outputs: Vec<Id> = eq.mass_matrix.iter().flatten().copied().collect();
        outputs.extend(eq.forcing.iter().copied());
        outputs.push(eq.kinetic_energy);
        outputs.push(eq.potential_energy);
        let kinematic = !state.identity_kinematics(&sys.exprs);
        if kinematic {
            outputs.extend(state.kinematic.iter().copied());
        }
        let constrained = match &eq.constraints {
            None => None,
            Some(c) => {
                outputs.extend(c.acceleration.iter().copied());
                let mut ab: Vec<Id> = c.matrix.iter().flatten().copied().collect();
                ab.extend(c.rhs.iter().copied());
                let tape = Tape::compile(&sys.exprs, &inputs, &ab)?;
                Some((Reduction::new(c, ns), tape))
            }
        };
        let configuration = match &eq.constraints {
            Some(c) if !c.configuration.is_empty() => {
                let mut ex = sys.exprs.clone();
                let mut out: Vec<Id> = c.configuration.iter().map(|f| f.1).collect();
                for &(_, f) in &c.configuration {
                    for &k in &c.dependent_coordinates {
                        out.push(ex.diff(f, state.coordinates[k]));
                    }
                }
                Some(Configuration {
                    tape: Tape::compile(&ex, &inputs, &out)?,
                    names: c.configuration.iter().map(|f| f.0.clone()).collect(),
                    dependent: c.dependent_coordinates.clone(),
                })
            }
            _ => None,
        };
        let tape = Tape::compile(&sys.exprs, &inputs, &outputs)?;
        let mut args = vec![0.0; state.len() + nu];
        args.extend(sys.parameters.iter().map(|p| p.value));
        let mut names = state.names(&sys.exprs);
        if let Some((r, _)) = &constrained {
            // The state holds the independent speeds only.
            let speeds = names.split_off(n);
            names.extend(r.independent.iter().map(|&k| speeds[k].clone()));
        }
        let ab_len = constrained.as_ref().map_or(0, |(_, t)| t.n_outputs());
        let ab_scratch = constrained.as_ref().map_or_else(Vec::new, |(_, t)| t.new_scratch());
        Ok(TapeModel {
            scratch: RefCell::new(tape.new_scratch()),
            out: RefCell::new(vec![0.0; outputs.len()]),
            work: RefCell::new(vec![0.0; ns * ns + ns]),
            constraint_out: RefCell::new((vec![0.0; ab_len], ab_scratch)),
            reduction: RefCell::new(
                constrained.as_ref().map_or_else(Default::default, |(r, _)| r.scratch()),
            ),
            tape,
            n,
            ns,
            nu,
            kinematic,
            constrained,
            configuration,
            constraint_names: eq
                .constraints
                .as_ref()
                .map_or_else(Vec::new, |c| c.rows.iter().map(|r| r.name.clone()).collect()),
            names,
            input_names: sys.inputs.iter().map(|u| u.name.clone()).collect(),
            parameter_names: sys.parameters.iter().map(|p| p.quantity.name.clone()).collect(),
            args: RefCell::new(args),
        })
    }

    /// Sets a parameter's value.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), TapeError> {
        let k = self.parameter_names.iter().position(|p| p == name).ok_or_else(|| {
            TapeError::UnknownParameter {
                name: name.to_string(),
                known: self.parameter_names.join(", "),
            }
        })?;
        let base = self.n + self.ns + self.nu;
        self.args.get_mut()[base + k] = value;
        Ok(())
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Number of generalized speeds (the size of `M`).
    pub fn n_speeds(&self) -> usize {
        self.ns
    }

    /// Number of speeds in the state, the size of [`TapeModel::accelerations`]: the
    /// independent ones where velocity constraints make others dependent.
    pub fn n_independent(&self) -> usize {
        self.ns - self.constrained.as_ref().map_or(0, |(r, _)| r.rows())
    }

    /// `K + Π` at the state `x`.
    pub fn energy(&self, x: &[f64]) -> f64 {
        let u = vec![0.0; self.nu];
        if !self.evaluate(x, &u) {
            return f64::NAN;
        }
        let out = self.out.borrow();
        let k = self.ns * self.ns + self.ns;
        out[k] + out[k + 1]
    }

    /// All the speeds at the state `x` (with constraints, the dependent ones solved from
    /// them; NaN where they cannot be).
    pub fn speeds(&self, x: &[f64]) -> Vec<f64> {
        let u = vec![0.0; self.nu];
        if !self.evaluate(x, &u) {
            return vec![f64::NAN; self.ns];
        }
        self.args.borrow()[self.n..self.n + self.ns].to_vec()
    }

    /// Evaluates the tape at (x, u) into `self.out`, the dependent speeds solved first;
    /// false where they cannot be (`A_d` singular).
    fn evaluate(&self, x: &[f64], u: &[f64]) -> bool {
        let mut args = self.args.borrow_mut();
        let (n, ns) = (self.n, self.ns);
        args[..n].copy_from_slice(&x[..n]);
        let at = n + ns;
        args[at..at + self.nu].copy_from_slice(u);
        let mut solved = true;
        match &self.constrained {
            None => args[n..at].copy_from_slice(&x[n..at]),
            Some((r, tape)) => {
                for (j, &k) in r.independent.iter().enumerate() {
                    args[n + k] = x[n + j];
                }
                for &k in &r.dependent {
                    args[n + k] = 0.0;
                }
                let mut c = self.constraint_out.borrow_mut();
                let (ab, scratch) = &mut *c;
                tape.eval(&args, scratch, ab);
                let (a, b) = ab.split_at(r.rows() * ns);
                let w = &mut self.reduction.borrow_mut();
                solved = r.dependent_speeds(a, b, &mut args[n..at], w);
            }
        }
        self.tape.eval(&args, &mut self.scratch.borrow_mut(), &mut self.out.borrow_mut());
        solved
    }

    /// `M̃` and `F̃` at the evaluated state into `work` (`M` and `F` themselves without
    /// constraints); the size of `M̃`, or `None` where the constraints cannot be solved.
    fn reduced(&self, work: &mut [f64]) -> Option<usize> {
        let out = self.out.borrow();
        let ns = self.ns;
        let Some((r, _)) = &self.constrained else {
            work[..ns * ns + ns].copy_from_slice(&out[..ns * ns + ns]);
            return Some(ns);
        };
        let (m, ni) = (r.rows(), ns - r.rows());
        let g_at = ns * ns + ns + 2 + if self.kinematic { self.n } else { 0 };
        let g = &out[g_at..g_at + m];
        let c = self.constraint_out.borrow();
        let a = &c.0[..m * ns];
        let (mt, rest) = work.split_at_mut(ni * ni);
        let mf = out[..ns * ns + ns].split_at(ns * ns);
        let w = &mut self.reduction.borrow_mut();
        r.reduce(mf, (a, g), (mt, &mut rest[..ni]), w).then_some(ni)
    }

    /// `u̇` (the rates of the speeds of the state; `q̈` where the speeds are `q̇`) at
    /// (x, u) into `qdd`; false when `M` (with constraints, `M̃ = Tᵀ M T`) is not positive
    /// definite there, or the dependent speeds cannot be solved.
    pub fn accelerations(&self, x: &[f64], u: &[f64], qdd: &mut [f64]) -> bool {
        if !self.evaluate(x, u) {
            return false;
        }
        let mut work = self.work.borrow_mut();
        let Some(n) = self.reduced(&mut work) else { return false };
        let (m, f) = work.split_at_mut(n * n);
        if !cholesky_solve(m, &mut f[..n], n) {
            return false;
        }
        qdd.copy_from_slice(&f[..n]);
        true
    }

    /// With velocity constraints, the rates of all the speeds and the multipliers `λ` of
    /// `M u̇ = F + Aᵀ λ` at (x, u), by Lagrange's equations with multipliers
    /// ([`multipliers_route`]); `None` without constraints or where they cannot be solved.
    pub fn multipliers(&self, x: &[f64], u: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let (r, _) = self.constrained.as_ref()?;
        if !self.evaluate(x, u) {
            return None;
        }
        let (ns, m) = (self.ns, r.rows());
        let out = self.out.borrow();
        let g_at = ns * ns + ns + 2 + if self.kinematic { self.n } else { 0 };
        let c = self.constraint_out.borrow();
        let (mut udot, mut lambda) = (vec![0.0; ns], vec![0.0; m]);
        let (mass, forcing) = out[..ns * ns + ns].split_at(ns * ns);
        multipliers_route(
            mass,
            forcing,
            &c.0[..m * ns],
            &out[g_at..g_at + m],
            &mut udot,
            &mut lambda,
        )
        .then_some((udot, lambda))
    }

    /// Where `M` (with constraints, `M̃`) is not positive definite at `(x, u)`: the speed
    /// of the first pivot of its Cholesky factorization that is not positive (`M`
    /// restricted to the speeds up to it is singular: with these values nothing of mass
    /// moves that speed apart from the speeds before it), and whether `M` is finite there.
    /// `None` where `M` is positive definite (or the constraints cannot be solved).
    pub fn singular_mass_matrix(&self, x: &[f64], u: &[f64]) -> Option<Singular> {
        if !self.evaluate(x, u) {
            return None;
        }
        let mut work = self.work.borrow_mut();
        let n = self.reduced(&mut work)?;
        let mut m = work[..n * n].to_vec();
        let finite = m.iter().all(|v| v.is_finite());
        let speed = cholesky(&mut m, n)?;
        Some(Singular { speed: self.names[self.n + speed].clone(), finite })
    }

    /// The coordinates a closed loop's configuration constraints are solved for, as indices
    /// into the coordinates (none without them).
    pub fn dependent_coordinates(&self) -> &[usize] {
        self.configuration.as_ref().map_or(&[], |c| &c.dependent)
    }

    /// The names of the constraint rows, in the order of [`TapeModel::multipliers`]'s `λ`
    /// (none without constraints).
    pub fn constraint_names(&self) -> &[String] {
        &self.constraint_names
    }

    /// The residuals `f(q)` of the configuration constraints at the state `x`, by name
    /// (none without them).
    pub fn configuration_residuals(&self, x: &[f64]) -> Vec<(String, f64)> {
        let Some(c) = &self.configuration else { return Vec::new() };
        let out = self.configuration_at(c, x);
        c.names.iter().cloned().zip(out).collect()
    }

    /// `f(q)` and `∂f/∂q_d` at `x`.
    fn configuration_at(&self, c: &Configuration, x: &[f64]) -> Vec<f64> {
        let mut args = self.args.borrow().clone();
        args[..self.n].copy_from_slice(&x[..self.n]);
        c.tape.eval_alloc(&args)
    }

    /// Solves the configuration constraints for the dependent coordinates of `x` from the
    /// values `x` holds, the other coordinates as given, by Newton's method damped where its
    /// step would not lower the residual or its matrix is singular (Levenberg–Marquardt: a
    /// guess where two links line up still converges); the number of iterations, or where
    /// no solution is near (the residual not below `1e-12` relative within 100 steps).
    pub fn complete_configuration(&self, x: &mut [f64]) -> Result<usize, NotClosed> {
        let Some(c) = &self.configuration else { return Ok(0) };
        let m = c.names.len();
        let scale = 1.0 + x[..self.n].iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        let norm = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>();
        let mut damping = 0.0_f64;
        for iteration in 0..100 {
            let out = self.configuration_at(c, x);
            let (f, jac) = out.split_at(m);
            let worst = f.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
            if worst <= 1e-12 * scale {
                return Ok(iteration);
            }
            // (JᵀJ + λ diag) δ = −Jᵀ f; λ = 0 is Newton's step.
            let mut jtj = vec![0.0; m * m];
            let mut jtf = vec![0.0; m];
            for i in 0..m {
                for j in 0..m {
                    jtj[i * m + j] = (0..m).map(|r| jac[r * m + i] * jac[r * m + j]).sum();
                }
                jtf[i] = -(0..m).map(|r| jac[r * m + i] * f[r]).sum::<f64>();
            }
            let largest = (0..m).fold(0.0_f64, |s, i| s.max(jtj[i * m + i])).max(1e-300);
            let before = norm(f);
            let mut accepted = false;
            for _ in 0..30 {
                let mut a = jtj.clone();
                for i in 0..m {
                    a[i * m + i] += damping * largest;
                }
                let mut step = jtf.clone();
                if constrained::lu_solve(&mut a, &mut step, m, 1) {
                    let mut trial = x.to_vec();
                    for (j, &k) in c.dependent.iter().enumerate() {
                        trial[k] += step[j].clamp(-1.0, 1.0);
                    }
                    let after = self.configuration_at(c, &trial);
                    if norm(&after[..m]) < before {
                        x.copy_from_slice(&trial);
                        damping = if damping < 1e-12 { 0.0 } else { damping / 10.0 };
                        accepted = true;
                        break;
                    }
                }
                damping = if damping == 0.0 { 1e-6 } else { damping * 10.0 };
            }
            if !accepted {
                break;
            }
        }
        let out = self.configuration_at(c, x);
        let (k, residual) = out[..m]
            .iter()
            .enumerate()
            .fold((0, 0.0_f64), |best, (k, v)| if v.abs() > best.1.abs() { (k, *v) } else { best });
        Err(NotClosed {
            constraint: c.names[k].clone(),
            residual,
            solved_for: c.dependent.iter().map(|&k| self.names[k].clone()).collect(),
        })
    }

    /// Whether the dependent speeds can be solved at the state `x` (always, without
    /// constraints).
    pub fn constraints_solvable(&self, x: &[f64]) -> bool {
        let u = vec![0.0; self.nu];
        self.evaluate(x, &u)
    }
}

/// The configuration constraints on the tape.
#[derive(Clone, Debug)]
struct Configuration {
    tape: Tape,
    names: Vec<String>,
    dependent: Vec<usize>,
}

/// Why a starting configuration cannot be completed: see
/// [`TapeModel::complete_configuration`].
#[derive(Clone, Debug, PartialEq)]
pub struct NotClosed {
    /// The constraint with the largest residual where Newton's method stopped.
    pub constraint: String,
    /// That residual.
    pub residual: f64,
    /// The dependent coordinates, by name.
    pub solved_for: Vec<String>,
}

/// Why `M` is singular at a state: see [`TapeModel::singular_mass_matrix`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Singular {
    /// The name of the speed whose pivot is not positive (`x_dot`, `phi_dot`, …).
    pub speed: String,
    /// Whether every entry of `M` is a finite number there (if not, a parameter or the
    /// state made one infinite or NaN).
    pub finite: bool,
}

/// Solves `M y = b` in place (M row-major, overwritten by its Cholesky factor); false when
/// `M` is not positive definite.
fn cholesky_solve(m: &mut [f64], b: &mut [f64], n: usize) -> bool {
    if cholesky(m, n).is_some() {
        return false;
    }
    substitute(m, b, n);
    true
}

/// Factors `M = L Lᵀ` in place (the lower triangle of row-major `m`); the first pivot that
/// is not positive (or NaN), if any: where `M` stops being positive definite.
fn cholesky(m: &mut [f64], n: usize) -> Option<usize> {
    for j in 0..n {
        let mut d = m[j * n + j];
        for k in 0..j {
            d -= m[j * n + k] * m[j * n + k];
        }
        if d.is_nan() || d <= 0.0 {
            return Some(j);
        }
        let d = d.sqrt();
        m[j * n + j] = d;
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                s -= m[i * n + k] * m[j * n + k];
            }
            m[i * n + j] = s / d;
        }
    }
    None
}

/// Forward and back substitution with the factor [`cholesky`] left in `m`.
fn substitute(m: &[f64], b: &mut [f64], n: usize) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= m[i * n + k] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= m[k * n + i] * b[k];
        }
        b[i] = s / m[i * n + i];
    }
}

impl Dynamics for TapeModel {
    fn n_states(&self) -> usize {
        self.n + self.n_independent()
    }
    fn n_inputs(&self) -> usize {
        self.nu
    }
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let (n, ns) = (self.n, self.ns);
        if !self.accelerations(x, u, &mut dx[n..]) {
            // A singular mass matrix (or constraints that cannot be solved): the integrator
            // reports the non-finite derivative with the time and state.
            dx[n..].fill(f64::NAN);
        }
        if self.kinematic {
            // q̇ = W(q) u + w, after M, F, K and Π on the tape.
            let at = ns * ns + ns + 2;
            dx[..n].copy_from_slice(&self.out.borrow()[at..at + n]);
        } else {
            // q̇ = u, all the speeds (the dependent ones solved).
            dx[..n].copy_from_slice(&self.args.borrow()[n..n + ns]);
        }
    }
    fn state_names(&self) -> Vec<String> {
        self.names.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.input_names.clone()
    }
}
