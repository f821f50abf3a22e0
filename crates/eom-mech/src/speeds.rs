//! Declared generalized speeds. A model may give its own speeds `u` (a body's angular
//! velocity components in its own frame, say) with the kinematic equations `q̇ = W(q) u`.
//! Every method derives its equations with the coordinates' rates as speeds; they are then
//! written in the declared ones. With `q̇ = W u` and `q̈ = W u̇ + Ẇ u`, `M q̈ = F`
//! premultiplied by `Wᵀ` is
//!
//! ```text
//! (Wᵀ M W) u̇ = Wᵀ (F − M Ẇ u),
//! ```
//!
//! row `k` the virtual power of the speed `u_k` instead of `q̇ᵢ`: Kane's equations in those
//! speeds, whose partial velocities are `∂v/∂u_k = Σᵢ ∂v/∂q̇ᵢ Wᵢₖ`. `M = Wᵀ M W` is taken
//! as the Hessian of `K` in the speeds, `K` from the working velocities with `q̇ = W u`
//! substituted (which the canonical form then simplifies). The energies and the reactions
//! are written in `q` and `u` the same way, within a bound of their own
//! ([`SPEEDS_BUDGET`]).

use std::collections::HashMap;

use eom_sym::{Exprs, Id, Symbol, SymbolKind};

use crate::equations::{Derivation, Form};
use crate::{MechError, State, System};

/// Products of terms the change to declared speeds may take in canonical form.
pub const SPEEDS_BUDGET: u64 = 600_000;

/// Checks the kinematic equations `q̇ᵢ = rates[i]` of the declared speeds: one per
/// coordinate, as many speeds as coordinates, each free of velocities and inputs and
/// linear in the speeds, and `W = ∂rates/∂u` invertible at a seeded random configuration
/// with the parameters at their values.
pub(crate) fn check_kinematics(sys: &System, rates: &[Id]) -> Result<(), MechError> {
    let n = sys.coordinates.len();
    if sys.speeds.len() != n {
        return Err(MechError::Kinematics {
            message: format!(
                "declared speeds need one per coordinate: {n} coordinates, {} speeds",
                sys.speeds.len()
            ),
            coordinate: None,
        });
    }
    if rates.len() != n {
        return Err(MechError::Kinematics {
            message: format!(
                "declared speeds need one rate per coordinate: {n} coordinates, {} rates",
                rates.len()
            ),
            coordinate: None,
        });
    }
    let mut ex = sys.exprs.clone();
    let speeds: Vec<Symbol> = sys.speeds.iter().map(|s| s.symbol).collect();
    for (i, (c, &rate)) in sys.coordinates.iter().zip(rates).enumerate() {
        if let Some(why) = not_linear(&mut ex, rate, &speeds) {
            return Err(MechError::Kinematics {
                message: format!("the rate of `{}` {why}", c.name),
                coordinate: Some(i),
            });
        }
    }
    let w = matrix(&mut ex, rates, &speeds, Form::Working);
    let mut seed: u64 = 0x00c0_ffee;
    let mut values: HashMap<Symbol, f64> = HashMap::new();
    for p in &sys.parameters {
        values.insert(p.quantity.symbol, p.value);
    }
    for c in &sys.coordinates {
        values.insert(c.symbol, -1.5 + 3.0 * crate::check::next_unit(&mut seed));
    }
    let mut a = vec![vec![0.0; n]; n];
    for (i, row) in w.iter().enumerate() {
        for (j, &e) in row.iter().enumerate() {
            a[i][j] = ex.eval(e, &|s| values.get(&s).copied())?;
        }
    }
    if !invertible(&mut a) {
        return Err(MechError::Kinematics {
            message: "the rates do not determine the speeds: W = ∂q̇/∂u is singular at a \
                      random configuration, so some speed moves no coordinate or two speeds \
                      move them alike"
                .into(),
            coordinate: None,
        });
    }
    Ok(())
}

/// Why `rate` is not a linear function of the speeds with coefficients in `q` alone, if
/// it is not.
fn not_linear(ex: &mut Exprs, rate: Id, speeds: &[Symbol]) -> Option<String> {
    for s in ex.free_symbols(rate) {
        let what = match ex.symbol_kind(s) {
            SymbolKind::Derivative { .. } => "a velocity or acceleration",
            SymbolKind::Input => "an input",
            _ => continue,
        };
        let name = ex.symbol_text(s);
        return Some(format!(
            "must be in terms of the coordinates and speeds, not {what} (`{name}`)"
        ));
    }
    let zero = ex.zero();
    let at_rest: HashMap<Id, Id> = speeds.iter().map(|&u| (ex.sym(u), zero)).collect();
    let rest = ex.subs(rate, &at_rest);
    if !ex.equivalent(rest, zero).equal {
        return Some("must be linear in the speeds, and does not vanish when they do".into());
    }
    for &u in speeds {
        let d = ex.diff(rate, u);
        for &v in speeds {
            let dd = ex.diff(d, v);
            if !ex.equivalent(dd, zero).equal {
                return Some(format!(
                    "must be linear in the speeds, and is not in `{}`",
                    ex.symbol_name(u)
                ));
            }
        }
    }
    None
}

/// `∂rates/∂u`, by rows, in `form`.
fn matrix(ex: &mut Exprs, rates: &[Id], speeds: &[Symbol], form: Form) -> Vec<Vec<Id>> {
    rates
        .iter()
        .map(|&r| {
            speeds
                .iter()
                .map(|&u| {
                    let d = ex.diff(r, u);
                    form.of(ex, d)
                })
                .collect()
        })
        .collect()
}

/// Whether the square matrix `a` is invertible, by Gaussian elimination with partial
/// pivoting (relative to its largest entry).
fn invertible(a: &mut [Vec<f64>]) -> bool {
    let n = a.len();
    if !a.iter().flatten().all(|x| x.is_finite()) {
        return false;
    }
    let scale = a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale <= 0.0 {
        return false;
    }
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs())).expect("rows");
        if a[p][k].abs() <= 1e-12 * scale {
            return false;
        }
        a.swap(k, p);
        let (top, rest) = a.split_at_mut(k + 1);
        let pivot = &top[k];
        for row in rest {
            let f = row[k] / pivot[k];
            for (x, &y) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * y;
            }
        }
    }
    true
}

/// The change from the coordinates' rates to the declared speeds.
pub(crate) struct InSpeeds {
    /// The state with the declared speeds.
    pub(crate) state: State,
    /// `W`, by rows: coordinate `i`, speed `k`.
    w: Vec<Vec<Id>>,
    /// `q̇ᵢ ↦ (W u)ᵢ`.
    rates: HashMap<Id, Id>,
    /// `q̇ᵢ ↦ (W u)ᵢ` and `q̈ᵢ ↦ (W u̇ + Ẇ u)ᵢ`.
    accelerations: HashMap<Id, Id>,
    /// `Ẇ u`.
    bias: Vec<Id>,
    form: Form,
}

impl InSpeeds {
    /// The change to the declared `speeds` with kinematic equations `q̇ = kinematic` from
    /// `old`, the state with `u = q̇`.
    pub(crate) fn new(
        ex: &mut Exprs,
        (speeds, kinematic): (Vec<Symbol>, Vec<Id>),
        old: &State,
        form: Form,
    ) -> InSpeeds {
        let speed_rates: Vec<Symbol> =
            speeds.iter().map(|&u| ex.derivative(u, 1).expect("a speed has a rate")).collect();
        let w = matrix(ex, &kinematic, &speeds, form);
        let rates: HashMap<Id, Id> =
            old.speeds.iter().zip(&kinematic).map(|(&qd, &k)| (ex.sym(qd), k)).collect();
        // Ẇ u = Σⱼ ∂(W u)/∂qⱼ q̇ⱼ with q̇ = W u.
        let bias: Vec<Id> = kinematic
            .iter()
            .map(|&k| {
                let parts: Vec<Id> = old
                    .coordinates
                    .iter()
                    .zip(&kinematic)
                    .map(|(&q, &kq)| {
                        let d = ex.diff(k, q);
                        ex.mul2(d, kq)
                    })
                    .collect();
                let b = ex.add(&parts);
                form.of(ex, b)
            })
            .collect();
        let mut accelerations = rates.clone();
        for (i, &qdd) in old.speed_rates.iter().enumerate() {
            let mut parts: Vec<Id> = speed_rates
                .iter()
                .enumerate()
                .map(|(k, &ud)| {
                    let ud = ex.sym(ud);
                    ex.mul2(w[i][k], ud)
                })
                .collect();
            parts.push(bias[i]);
            let a = ex.add(&parts);
            accelerations.insert(ex.sym(qdd), a);
        }
        let state = State { coordinates: old.coordinates.clone(), speeds, speed_rates, kinematic };
        InSpeeds { state, w, rates, accelerations, bias, form }
    }

    /// An expression of `q` and `q̇` in terms of `q` and `u`.
    pub(crate) fn of(&self, ex: &mut Exprs, e: Id) -> Id {
        let s = ex.subs(e, &self.rates);
        self.form.of(ex, s)
    }

    /// An expression of `q`, `q̇` and `q̈` in terms of `q`, `u` and `u̇`.
    fn of_accelerations(&self, ex: &mut Exprs, e: Id) -> Id {
        let s = ex.subs(e, &self.accelerations);
        self.form.of(ex, s)
    }

    /// `Wᵀ v`.
    pub(crate) fn rows(&self, ex: &mut Exprs, v: &[Id]) -> Vec<Id> {
        (0..self.state.speeds.len())
            .map(|k| {
                let parts: Vec<Id> =
                    v.iter().zip(&self.w).map(|(&x, row)| ex.mul2(row[k], x)).collect();
                let r = ex.add(&parts);
                self.form.of(ex, r)
            })
            .collect()
    }

    /// `∂²K/∂u∂u`, the mass matrix in the speeds of a kinetic energy `K` in `q` and `u`.
    pub(crate) fn hessian(&self, ex: &mut Exprs, kinetic: Id) -> Vec<Vec<Id>> {
        let speeds = self.state.speeds.clone();
        speeds
            .iter()
            .map(|&a| {
                let d = ex.diff(kinetic, a);
                speeds
                    .iter()
                    .map(|&b| {
                        let dd = ex.diff(d, b);
                        self.form.of(ex, dd)
                    })
                    .collect()
            })
            .collect()
    }

    /// `Wᵀ (F − M Ẇ u)` from `M` and `F` in the coordinates' rates.
    pub(crate) fn forcing(
        &self,
        ex: &mut Exprs,
        mass_matrix: &[Vec<Id>],
        forcing: &[Id],
    ) -> Vec<Id> {
        let rhs: Vec<Id> = mass_matrix
            .iter()
            .zip(forcing)
            .map(|(row, &f)| {
                let f = self.of(ex, f);
                let parts: Vec<Id> = row
                    .iter()
                    .zip(&self.bias)
                    .map(|(&m, &b)| {
                        let m = self.of(ex, m);
                        ex.mul2(m, b)
                    })
                    .collect();
                let mb = ex.add(&parts);
                ex.sub(f, mb)
            })
            .collect();
        self.rows(ex, &rhs)
    }

    /// A derivation's reactions (and what rolling needs of friction) in `q`, `u` and `u̇`.
    pub(crate) fn derivation(&self, ex: &mut Exprs, derivation: &mut Derivation) {
        let Derivation::Newton(record) = derivation else { return };
        for r in &mut record.reactions {
            r.in_accelerations = self.of_accelerations(ex, r.in_accelerations);
            r.value = r.value.map(|v| self.of(ex, v));
            r.numerator = r.numerator.map(|v| self.of(ex, v));
        }
        for f in &mut record.friction {
            f.tangential = self.of_accelerations(ex, f.tangential);
            f.normal = self.of_accelerations(ex, f.normal);
            f.ratio = self.of_accelerations(ex, f.ratio);
        }
    }
}
