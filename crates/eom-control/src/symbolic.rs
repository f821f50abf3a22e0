//! Exact linearization of `M(q) u̇ = F(q, u, t)` at an operating point (feature
//! `symbolic`).
//!
//! The state is the equations' [`State`](eom_mech::State) `x = [q, u]` and
//! `ẋ = f(x, u) = [k(q, u), M⁻¹F]`, with the kinematic equations `q̇ = k(q, u)`; where the
//! speeds are the coordinates' rates, `k = u`:
//!
//! ```text
//! A = [ ∂k/∂q        ∂k/∂u       ]      B = [ 0         ]
//!     [ ∂u̇/∂q        ∂u̇/∂u       ]          [ M⁻¹ ∂F/∂u ]
//!
//! ∂u̇/∂s = M⁻¹ (∂F/∂s − (∂M/∂s) u̇)      (M depends on q only)
//! ```
//!
//! The derivatives `∂F/∂q`, `∂F/∂q̇`, `∂F/∂u` and `∂M/∂q` are exact (symbolic, then the
//! operating point substituted exactly); the solve with `M` is numeric ([`linearize`]),
//! or, for up to [`eom_mech::CRAMER_MAX`] coordinates at an equilibrium (where `q̈ = 0`
//! and the `∂M/∂q` term drops out), by the adjugate of `M` symbolically
//! ([`Jacobians::state_space`]): `A` and `B` as expressions of the parameters.

use std::collections::HashMap;

use eom_mech::{CRAMER_MAX, Equations};
use eom_sym::{Exprs, Id, Rational, Symbol};
use nalgebra::{DMatrix, SVD};

use crate::{ControlError, LinearSystem};

/// Where to linearize: exact values (numbers, or expressions of the parameters) of every
/// coordinate, speed and input, as expressions in the system's store.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OperatingPoint {
    /// `q₀`, in coordinate order.
    pub q: Vec<Id>,
    /// The speeds `u₀` (`q̇₀` where the speeds are the coordinates' rates).
    pub qd: Vec<Id>,
    /// `u₀`, in input order.
    pub u: Vec<Id>,
}

impl OperatingPoint {
    /// Everything zero: the upright equilibrium of a pendulum measured from the vertical.
    pub fn zero(eq: &Equations) -> OperatingPoint {
        let z = eq.system.exprs.zero();
        let (n, ns) = (eq.state.n_coordinates(), eq.state.n_speeds());
        OperatingPoint { q: vec![z; n], qd: vec![z; ns], u: vec![z; eq.system.inputs.len()] }
    }

    /// The point with these values, each as the exact decimal that prints as the `f64`
    /// (`0.1` is `1/10`); `None` for a non-finite value or wrong lengths.
    pub fn from_values(
        eq: &mut Equations,
        q: &[f64],
        qd: &[f64],
        u: &[f64],
    ) -> Option<OperatingPoint> {
        let state = &eq.state;
        if q.len() != state.n_coordinates()
            || qd.len() != state.n_speeds()
            || u.len() != eq.system.inputs.len()
        {
            return None;
        }
        let ex = &mut eq.system.exprs;
        let mut exact = |v: &[f64]| v.iter().map(|&v| exact_number(ex, v)).collect::<Option<_>>();
        Some(OperatingPoint { q: exact(q)?, qd: exact(qd)?, u: exact(u)? })
    }

    /// `x = 0, phi = 1/10, x_dot = 0, phi_dot = 0, T = 0`.
    pub fn describe(&self, eq: &Equations) -> String {
        let ex = &eq.system.exprs;
        let mut parts = Vec::new();
        for (name, &v) in eq.state.names(ex).iter().zip(self.q.iter().chain(&self.qd)) {
            parts.push(format!("{name} = {}", ex.to_text(v)));
        }
        for (c, &v) in eq.system.inputs.iter().zip(&self.u) {
            parts.push(format!("{} = {}", c.name, ex.to_text(v)));
        }
        parts.join(", ")
    }
}

/// The exact rational that prints as `v` (shortest round-trip decimal): `0.1` is `1/10`.
/// `None` for NaN or infinity.
pub fn exact_number(ex: &mut Exprs, v: f64) -> Option<Id> {
    if !v.is_finite() {
        return None;
    }
    let text = format!("{:e}", v.abs());
    let r = Rational::parse_decimal(&text)?;
    let id = ex.num(r);
    Some(if v < 0.0 { ex.neg(id) } else { id })
}

/// The names of the states, as in the simulation CSV: the coordinates, then the speeds
/// (`<coordinate>_dot` for a coordinate's rate).
pub fn state_names(eq: &Equations) -> Vec<String> {
    eq.state.names(&eq.system.exprs)
}

/// The names of the inputs.
pub fn input_names(eq: &Equations) -> Vec<String> {
    eq.system.inputs.iter().map(|u| u.name.clone()).collect()
}

/// The parameters' values, by symbol, from the system (change
/// `eq.system.parameters[k].value` to linearize with other values).
pub fn parameter_values(eq: &Equations) -> impl Fn(Symbol) -> Option<f64> + use<> {
    let map: HashMap<Symbol, f64> =
        eq.system.parameters.iter().map(|p| (p.quantity.symbol, p.value)).collect();
    move |s| map.get(&s).copied()
}

/// The exact derivatives at an operating point, every expression canonical and free of
/// coordinates, velocities and inputs.
#[derive(Debug, Clone)]
pub struct Jacobians {
    /// The point.
    pub point: OperatingPoint,
    /// `M(q₀)`.
    pub mass_matrix: Vec<Vec<Id>>,
    /// `F(q₀, q̇₀, u₀)`.
    pub forcing: Vec<Id>,
    /// `∂Fᵢ/∂qⱼ`, `n × n`.
    pub df_dq: Vec<Vec<Id>>,
    /// `∂Fᵢ/∂q̇ⱼ`, `n × n`.
    pub df_dqd: Vec<Vec<Id>>,
    /// `∂Fᵢ/∂uⱼ`, `n × m`.
    pub df_du: Vec<Vec<Id>>,
    /// `∂Mᵢⱼ/∂q_k` as `dm_dq[k][i][j]`.
    pub dm_dq: Vec<Vec<Vec<Id>>>,
    /// The kinematic equations at the point, `q̇₀ = k(q₀, u₀)`, and their derivatives
    /// `∂k/∂q`, `∂k/∂u`; `None` where they are `q̇ = u`.
    pub kinematic: Option<Kinematic>,
}

/// The kinematic equations `q̇ = k(q, u)` at an operating point, where they are not `q̇ = u`.
#[derive(Debug, Clone)]
pub struct Kinematic {
    /// `q̇₀`.
    pub rates: Vec<Id>,
    /// `∂kᵢ/∂qⱼ`.
    pub dk_dq: Vec<Vec<Id>>,
    /// `∂kᵢ/∂uⱼ`.
    pub dk_du: Vec<Vec<Id>>,
}

/// `A` and `B` as expressions: `M⁻¹ = adj(M) / det M` at an equilibrium.
#[derive(Debug, Clone)]
pub struct SymbolicStateSpace {
    /// `A`, `2n × 2n`.
    pub a: Vec<Vec<Id>>,
    /// `B`, `2n × m`.
    pub b: Vec<Vec<Id>>,
    /// `det M(q₀)`, the common denominator of the lower blocks.
    pub determinant: Id,
}

/// The derivatives of `F` and `M` at `point`, exact.
pub fn jacobians(eq: &mut Equations, point: &OperatingPoint) -> Jacobians {
    let n = eq.dof();
    let coords = eq.coordinates();
    let inputs = eq.inputs();
    let vels = eq.state.speeds.clone();
    let identity = eq.state.identity_kinematics(&eq.system.exprs);
    let kinematic_syms = eq.state.kinematic.clone();
    let ex = &mut eq.system.exprs;
    let mut map: HashMap<Id, Id> = HashMap::new();
    for (s, &v) in coords.iter().zip(&point.q).chain(vels.iter().zip(&point.qd)) {
        map.insert(ex.sym(*s), v);
    }
    for (s, &v) in inputs.iter().zip(&point.u) {
        map.insert(ex.sym(*s), v);
    }
    let at = |ex: &mut Exprs, e: Id| {
        let e = ex.subs(e, &map);
        ex.canonical(e)
    };
    let forcing_syms = eq.forcing.clone();
    let mass = eq.mass_matrix.clone();
    let d = |ex: &mut Exprs, e: Id, s: Symbol| {
        let de = ex.diff(e, s);
        at(ex, de)
    };
    let df_dq =
        forcing_syms.iter().map(|&f| coords.iter().map(|&s| d(ex, f, s)).collect()).collect();
    let df_dqd =
        forcing_syms.iter().map(|&f| vels.iter().map(|&s| d(ex, f, s)).collect()).collect();
    let df_du =
        forcing_syms.iter().map(|&f| inputs.iter().map(|&s| d(ex, f, s)).collect()).collect();
    let dm_dq = coords
        .iter()
        .map(|&s| mass.iter().map(|row| row.iter().map(|&m| d(ex, m, s)).collect()).collect())
        .collect();
    let mass_matrix =
        mass.iter().map(|row| row.iter().map(|&m| at(ex, m)).collect::<Vec<_>>()).collect();
    let forcing = forcing_syms.iter().map(|&f| at(ex, f)).collect();
    let kinematic = (!identity).then(|| Kinematic {
        rates: kinematic_syms.iter().map(|&k| at(ex, k)).collect(),
        dk_dq: kinematic_syms
            .iter()
            .map(|&k| coords.iter().map(|&s| d(ex, k, s)).collect())
            .collect(),
        dk_du: kinematic_syms
            .iter()
            .map(|&k| vels.iter().map(|&s| d(ex, k, s)).collect())
            .collect(),
    });
    debug_assert_eq!(point.q.len(), n);
    Jacobians { point: point.clone(), mass_matrix, forcing, df_dq, df_dqd, df_du, dm_dq, kinematic }
}

fn eval_matrix(
    ex: &Exprs,
    rows: &[Vec<Id>],
    ncols: usize,
    values: &dyn Fn(Symbol) -> Option<f64>,
) -> Result<DMatrix<f64>, ControlError> {
    let ids: Vec<Id> = rows.iter().flatten().copied().collect();
    let v = ex.eval_many(&ids, values).map_err(|e| ControlError::Evaluation(e.to_string()))?;
    Ok(DMatrix::from_row_slice(rows.len(), ncols, &v))
}

impl Jacobians {
    /// Whether the point is an equilibrium exactly: `q̇₀ = 0` and `F(q₀, u₀) = 0`,
    /// canonically zero for every value of the parameters.
    pub fn is_exact_equilibrium(&self, ex: &Exprs) -> bool {
        self.rates().iter().chain(&self.forcing).all(|&e| ex.is_zero(e))
    }

    /// `q̇₀`: the speeds, where they are the coordinates' rates.
    fn rates(&self) -> &[Id] {
        self.kinematic.as_ref().map_or(&self.point.qd, |k| &k.rates)
    }

    /// `A`, `B` and `ẋ` at the point with the parameters' `values`: the derivatives
    /// evaluated, then `∂q̈/∂s = M⁻¹(∂F/∂s − (∂M/∂s) q̈₀)` by an LU solve with `M(q₀)`.
    pub fn evaluate(
        &self,
        eq: &Equations,
        values: &dyn Fn(Symbol) -> Option<f64>,
    ) -> Result<Linearization, ControlError> {
        let ex = &eq.system.exprs;
        let ns = self.mass_matrix.len();
        let n = self.point.q.len();
        let m = eq.system.inputs.len();
        let mass = eval_matrix(ex, &self.mass_matrix, ns, values)?;
        let f = eval_matrix(ex, std::slice::from_ref(&self.forcing), ns, values)?.transpose();
        let df_dq = eval_matrix(ex, &self.df_dq, n, values)?;
        let df_dqd = eval_matrix(ex, &self.df_dqd, ns, values)?;
        let df_du = eval_matrix(ex, &self.df_du, m, values)?;
        let qd = eval_matrix(ex, std::slice::from_ref(&self.rates().to_vec()), n, values)?;
        let lu = mass.clone().lu();
        let singular = || {
            ControlError::Evaluation("the mass matrix is singular at the operating point".into())
        };
        let qdd = lu.solve(&f).ok_or_else(singular)?;
        // ∂F/∂q − (∂M/∂q_k) q̈₀ in column k.
        let mut stiff = df_dq.clone();
        for (k, dm) in self.dm_dq.iter().enumerate() {
            let dm = eval_matrix(ex, dm, ns, values)?;
            let col = &dm * &qdd;
            for i in 0..ns {
                stiff[(i, k)] -= col[i];
            }
        }
        let lower_q = lu.solve(&stiff).ok_or_else(singular)?;
        let lower_qd = lu.solve(&df_dqd).ok_or_else(singular)?;
        let lower_u = lu.solve(&df_du).ok_or_else(singular)?;
        let mut a = DMatrix::zeros(n + ns, n + ns);
        match &self.kinematic {
            None => a.view_mut((0, n), (n, ns)).fill_with_identity(),
            Some(k) => {
                a.view_mut((0, 0), (n, n)).copy_from(&eval_matrix(ex, &k.dk_dq, n, values)?);
                a.view_mut((0, n), (n, ns)).copy_from(&eval_matrix(ex, &k.dk_du, ns, values)?);
            }
        }
        a.view_mut((n, 0), (ns, n)).copy_from(&lower_q);
        a.view_mut((n, n), (ns, ns)).copy_from(&lower_qd);
        let mut b = DMatrix::zeros(n + ns, m);
        b.view_mut((n, 0), (ns, m)).copy_from(&lower_u);
        let mut rhs: Vec<f64> = qd.iter().copied().collect();
        rhs.extend(qdd.iter().copied());
        if rhs.iter().chain(a.iter()).chain(b.iter()).any(|v| !v.is_finite()) {
            return Err(ControlError::Evaluation(
                "a derivative is not finite at the operating point".into(),
            ));
        }
        let scale = a.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        let system = LinearSystem::new(a, b, state_names(eq), input_names(eq))?;
        Ok(Linearization {
            system,
            rate_names: eq.state.rate_names(ex),
            coordinates: n,
            rhs,
            tolerance: 1e-9 * scale,
            exact_equilibrium: self.is_exact_equilibrium(ex),
        })
    }

    /// `A` and `B` as expressions of the parameters, for up to [`CRAMER_MAX`] coordinates
    /// whose rates are the speeds, at an exact equilibrium (`None` otherwise):
    /// `M⁻¹ = adj(M)/det M` applied to `∂F/∂q`, `∂F/∂q̇` and `∂F/∂u`, each entry a
    /// canonical numerator over `det M`.
    pub fn state_space(&self, ex: &mut Exprs) -> Option<SymbolicStateSpace> {
        let n = self.mass_matrix.len();
        if n == 0 || n > CRAMER_MAX || self.kinematic.is_some() || !self.is_exact_equilibrium(ex) {
            return None;
        }
        let det = determinant(ex, &self.mass_matrix);
        if ex.is_zero(det) {
            return None;
        }
        let adj = adjugate(ex, &self.mass_matrix);
        let inv_det = ex.powi(det, -1);
        let (zero, one) = (ex.zero(), ex.one());
        let solve = |ex: &mut Exprs, rhs: &[Vec<Id>], i: usize, j: usize| {
            let terms: Vec<Id> = (0..n).map(|k| ex.mul2(adj[i][k], rhs[k][j])).collect();
            let num = ex.add(&terms);
            let num = ex.canonical(num);
            if ex.is_zero(num) { zero } else { ex.mul2(num, inv_det) }
        };
        let m = self.df_du.first().map_or(0, Vec::len);
        let mut a = vec![vec![zero; 2 * n]; 2 * n];
        let mut b = vec![vec![zero; m]; 2 * n];
        for i in 0..n {
            a[i][n + i] = one;
            for j in 0..n {
                a[n + i][j] = solve(ex, &self.df_dq, i, j);
                a[n + i][n + j] = solve(ex, &self.df_dqd, i, j);
            }
            for (j, slot) in b[n + i].iter_mut().enumerate() {
                *slot = solve(ex, &self.df_du, i, j);
            }
        }
        Some(SymbolicStateSpace { a, b, determinant: det })
    }
}

/// The determinant by cofactor expansion (small matrices), canonical.
fn determinant(ex: &mut Exprs, m: &[Vec<Id>]) -> Id {
    let d = match m.len() {
        0 => ex.one(),
        1 => m[0][0],
        _ => {
            let mut terms = Vec::with_capacity(m.len());
            for j in 0..m.len() {
                let sub = determinant(ex, &minor(m, 0, j));
                let t = ex.mul2(m[0][j], sub);
                terms.push(if j % 2 == 1 { ex.neg(t) } else { t });
            }
            ex.add(&terms)
        }
    };
    ex.canonical(d)
}

/// `m` without row `r` and column `c`.
fn minor(m: &[Vec<Id>], r: usize, c: usize) -> Vec<Vec<Id>> {
    m.iter()
        .enumerate()
        .filter(|&(i, _)| i != r)
        .map(|(_, row)| row.iter().enumerate().filter(|&(k, _)| k != c).map(|(_, &e)| e).collect())
        .collect()
}

/// The adjugate: `adj(M)ᵢⱼ = (−1)^(i+j) det(minor(M, j, i))`, so `M adj(M) = det(M) I`.
fn adjugate(ex: &mut Exprs, m: &[Vec<Id>]) -> Vec<Vec<Id>> {
    let n = m.len();
    if n == 1 {
        return vec![vec![ex.one()]];
    }
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let d = determinant(ex, &minor(m, j, i));
                    if (i + j) % 2 == 1 { ex.neg(d) } else { d }
                })
                .collect()
        })
        .collect()
}

/// A linearization evaluated at the parameters' values.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// `A`, `B` and the names.
    pub system: LinearSystem,
    /// The names of `ẋ`'s entries (`x_dot`, …, `x_ddot`, …), for messages.
    pub rate_names: Vec<String>,
    /// How many of them are the coordinates' rates (the first ones).
    pub coordinates: usize,
    /// `ẋ = [q̇₀, q̈₀]` at the point (zero at an equilibrium).
    pub rhs: Vec<f64>,
    /// `|ẋᵢ|` up to this counts as zero: `10⁻⁹ · max(1, max |Aᵢⱼ|)`.
    pub tolerance: f64,
    /// Whether `ẋ = 0` holds exactly (symbolically).
    pub exact_equilibrium: bool,
}

impl Linearization {
    /// Whether the point is an equilibrium: `ẋ = 0` exactly, or within the tolerance.
    pub fn is_equilibrium(&self) -> bool {
        self.exact_equilibrium || self.rhs.iter().all(|v| v.abs() <= self.tolerance)
    }

    /// `Ok` at an equilibrium; otherwise [`ControlError::NotEquilibrium`] naming what does
    /// not vanish (`point` describes the operating point in the message).
    pub fn check_equilibrium(&self, point: &str) -> Result<(), ControlError> {
        if self.is_equilibrium() {
            return Ok(());
        }
        let (names, n) = (&self.rate_names, self.coordinates);
        let off = |range: std::ops::Range<usize>| -> Vec<String> {
            range
                .filter(|&i| self.rhs[i].abs() > self.tolerance)
                .map(|i| format!("{} = {:.6}", names[i], self.rhs[i]))
                .collect()
        };
        let vel = off(0..n);
        let acc = off(n..names.len());
        let mut detail = Vec::new();
        if !vel.is_empty() {
            detail.push(format!("the velocities do not vanish ({})", vel.join(", ")));
        }
        if !acc.is_empty() {
            detail.push(format!(
                "at rest there the accelerations M⁻¹F do not vanish ({})",
                acc.join(", ")
            ));
        }
        Err(ControlError::NotEquilibrium { point: point.to_owned(), detail: detail.join("; ") })
    }
}

/// Linearizes `eq` at `point` with the parameters' values in the system: [`jacobians`],
/// then [`Jacobians::evaluate`].
pub fn linearize(
    eq: &mut Equations,
    point: &OperatingPoint,
) -> Result<(Jacobians, Linearization), ControlError> {
    let jac = jacobians(eq, point);
    let values = parameter_values(eq);
    let lin = jac.evaluate(eq, &values)?;
    Ok((jac, lin))
}

/// Searches the coordinates marked `free` for an equilibrium `F(q, 0, u) = 0` by
/// Gauss–Newton from `q_start` (steps of at most 1 per coordinate, least squares by SVD so
/// that a coordinate `F` does not depend on, like a wheel's position, stays where it is).
/// Returns the point reached; whether it is an equilibrium is for [`Linearization`] to say.
pub fn find_equilibrium(
    eq: &mut Equations,
    q_start: &[f64],
    free: &[bool],
    u: &[f64],
) -> Result<Vec<f64>, ControlError> {
    let n = eq.dof();
    if q_start.len() != n || free.len() != n || u.len() != eq.system.inputs.len() {
        return Err(ControlError::Dimension(format!(
            "find_equilibrium: {n} coordinates and {} inputs",
            eq.system.inputs.len()
        )));
    }
    let idx: Vec<usize> = (0..n).filter(|&k| free[k]).collect();
    let mut q = q_start.to_vec();
    if idx.is_empty() {
        return Ok(q);
    }
    let coords = eq.coordinates();
    let inputs = eq.inputs();
    let vels = eq.state.speeds.clone();
    let forcing = eq.forcing.clone();
    let ex = &mut eq.system.exprs;
    let jac: Vec<Id> = forcing
        .iter()
        .flat_map(|&f| idx.iter().map(|&k| (f, coords[k])).collect::<Vec<_>>())
        .map(|(f, s)| ex.diff(f, s))
        .collect();
    let mut roots = forcing.clone();
    roots.extend(&jac);
    let params = parameter_values(eq);
    let ex = &eq.system.exprs;
    for _ in 0..50 {
        let value = |s: Symbol| {
            if let Some(k) = coords.iter().position(|&c| c == s) {
                Some(q[k])
            } else if vels.contains(&s) {
                Some(0.0)
            } else if let Some(k) = inputs.iter().position(|&c| c == s) {
                Some(u[k])
            } else {
                params(s)
            }
        };
        let v =
            ex.eval_many(&roots, &value).map_err(|e| ControlError::Evaluation(e.to_string()))?;
        let f = DMatrix::from_column_slice(n, 1, &v[..n]);
        let j = DMatrix::from_row_slice(n, idx.len(), &v[n..]);
        if f.iter().chain(j.iter()).any(|x| !x.is_finite()) {
            break;
        }
        let Some(svd) = SVD::try_new(j, true, true, f64::EPSILON, 10_000) else { break };
        let largest = svd.singular_values.iter().copied().fold(0.0, f64::max);
        let Ok(step) = svd.solve(&-f, 1e-12 * largest.max(f64::MIN_POSITIVE)) else { break };
        let size = step.amax();
        let scale = if size > 1.0 { 1.0 / size } else { 1.0 };
        for (s, &k) in step.iter().zip(&idx) {
            q[k] += scale * s;
        }
        if size <= 1e-15 * (1.0 + q.iter().fold(0.0f64, |m, v| m.max(v.abs()))) {
            break;
        }
    }
    Ok(q)
}
