//! `eom simulate --reactions`: the joint and contact reactions along a trajectory, and the
//! friction ratio |F_T|/F_N that rolling needs, so a user sees when a given friction
//! coefficient would let the wheel slip.

use std::path::Path;

use eom_mech::ReactionAxis;
use eom_sim::Solution;
use eom_sym::{Symbol, Tape};
use eom_tape::TapeModel;

use crate::Failure;

/// With velocity or configuration constraints: the multipliers `λ` of
/// `M u̇ = F + Aᵀ λ` at every sample (Lagrange's equations with multipliers), one column
/// `F_<row>` per row kept. A wheel's rows are the contact point's velocity along unit
/// directions, so their multipliers are the friction forces of the ground on the wheel
/// along its rolling direction and sideways, in N, and where the model leaves a wheel's
/// centre free its `<wheel>_height` row's is the normal force, with the friction ratio
/// `mu_<wheel>` that rolling needs; a declared row's is the generalized force it exerts per
/// unit of the row.
pub fn constraint_forces(run: &crate::simulate::Run) -> Vec<(String, Vec<f64>)> {
    let model = &run.model;
    let names = model.constraint_names();
    let mut cols: Vec<(String, Vec<f64>)> =
        names.iter().map(|r| (format!("F_{r}"), Vec::new())).collect();
    // A wheel whose height is a constraint of its own has its normal force too: the
    // friction ratio that rolling needs, `|F_t| / F_n`.
    let row = |name: &str| names.iter().position(|r| r == name);
    let wheels: Vec<(String, [usize; 3])> = names
        .iter()
        .filter_map(|r| r.strip_suffix("_height"))
        .filter_map(|w| {
            let found = [
                row(&format!("{w}_rolling"))?,
                row(&format!("{w}_sideways"))?,
                row(&format!("{w}_height"))?,
            ];
            Some((w.to_string(), found))
        })
        .collect();
    let forces = cols.len();
    cols.extend(wheels.iter().map(|(w, _)| (format!("mu_{w}"), Vec::new())));
    let mut u = vec![0.0; run.inputs.names.len()];
    for (k, &t) in run.solution.times().iter().enumerate() {
        let x = run.solution.state(k);
        eom_sim::Input::value(&run.inputs, t, x, &mut u);
        let lambda = model.multipliers(x, &u).map_or_else(|| vec![f64::NAN; forces], |m| m.1);
        for (c, v) in cols.iter_mut().zip(&lambda) {
            c.1.push(*v);
        }
        for (j, (_, [f, s, n])) in wheels.iter().enumerate() {
            cols[forces + j].1.push(lambda[*f].hypot(lambda[*s]) / lambda[*n]);
        }
    }
    cols
}

/// The reactions of a model (from Newton–Euler), compiled to a tape over
/// `[q, q̇, q̈, u, parameters]` (the state, the speeds' rates, the inputs, the parameters).
#[derive(Debug)]
pub struct Reactions {
    tape: Tape,
    names: Vec<String>,
    /// (contact, index of tangential, index of normal) per rolling contact.
    friction: Vec<(String, usize, usize)>,
    parameters: Vec<f64>,
    /// Coordinates and speeds.
    n: usize,
    ns: usize,
}

impl Reactions {
    /// Derives `path` by Newton–Euler; `parameters` are the values in use (after `--set`).
    pub fn new(path: &Path, parameters: &[(String, f64)]) -> Result<Reactions, Failure> {
        let eq = eom_model::derive_file(path, eom_mech::Method::Newton).map_err(|e| match e {
            eom_model::DeriveError::Model(e) => Failure::Model(e.to_string()),
            eom_model::DeriveError::Mech { path, source } => Failure::Model(format!(
                "{path}: --reactions needs the Newton–Euler derivation: {source}"
            )),
        })?;
        let sys = &eq.system;
        let mut inputs: Vec<Symbol> = eq.state.symbols();
        inputs.extend(eq.state.speed_rates.iter().copied());
        inputs.extend(eq.inputs());
        inputs.extend(sys.parameters.iter().map(|p| p.quantity.symbol));
        let outputs: Vec<_> = eq.reactions().iter().map(|r| r.in_accelerations).collect();
        let tape =
            Tape::compile(&sys.exprs, &inputs, &outputs).map_err(|e| Failure::Other(e.into()))?;
        let names: Vec<String> = eq.reactions().iter().map(|r| r.name.clone()).collect();
        let mut friction = Vec::new();
        for (i, r) in eq.reactions().iter().enumerate() {
            if r.component == ReactionAxis::Tangential
                && let Some(j) = eq
                    .reactions()
                    .iter()
                    .position(|s| s.of == r.of && s.component == ReactionAxis::Normal)
            {
                friction.push((r.of.clone(), i, j));
            }
        }
        let values = sys
            .parameters
            .iter()
            .map(|p| {
                parameters.iter().find(|(n, _)| *n == p.quantity.name).map_or(p.value, |x| x.1)
            })
            .collect();
        let (n, ns) = (eq.state.n_coordinates(), eq.state.n_speeds());
        Ok(Reactions { tape, names, friction, parameters: values, n, ns })
    }

    /// Columns (name, values at each sample): every reaction, then `mu_<contact>`, with
    /// the inputs at each sample's time.
    pub fn columns(
        &self,
        sol: &Solution,
        model: &TapeModel,
        inputs: &crate::signal::Inputs,
    ) -> Vec<(String, Vec<f64>)> {
        let (n, ns) = (self.n, self.ns);
        let mut cols: Vec<(String, Vec<f64>)> =
            self.names.iter().map(|r| (r.clone(), Vec::new())).collect();
        cols.extend(self.friction.iter().map(|(c, _, _)| (format!("mu_{c}"), Vec::new())));
        let nu = inputs.names.len();
        let mut u = vec![0.0; nu];
        let mut args = vec![0.0; n + 2 * ns + nu];
        args.extend_from_slice(&self.parameters);
        let mut scratch = self.tape.new_scratch();
        let mut out = vec![0.0; self.names.len()];
        let mut qdd = vec![0.0; ns];
        for (k, &t) in sol.times().iter().enumerate() {
            let x = sol.state(k);
            inputs.at(t, &mut u);
            args[n + 2 * ns..n + 2 * ns + nu].copy_from_slice(&u);
            if !model.accelerations(x, &u, &mut qdd) {
                qdd.fill(f64::NAN);
            }
            args[..n + ns].copy_from_slice(x);
            args[n + ns..n + 2 * ns].copy_from_slice(&qdd);
            self.tape.eval(&args, &mut scratch, &mut out);
            for (c, &v) in cols.iter_mut().zip(&out) {
                c.1.push(v);
            }
            for (f, (_, t, nrm)) in self.friction.iter().enumerate() {
                cols[self.names.len() + f].1.push(out[*t].abs() / out[*nrm]);
            }
        }
        cols
    }
}
