//! `eom linearize` and `eom lqr` of a model with velocity or configuration constraints: the
//! state is `[q, u_i]`, the coordinates and the independent speeds, and `ẋ` goes through
//! the numeric solves of the constrained motion (the dependent speeds, the reduced
//! equations), where the symbolic Jacobians of `linearize` do not reach. `A` and `B` are the
//! central differences of the tape's `ẋ`; a closed loop's dependent coordinates are solved
//! from the values given, and the point must be an equilibrium as for any model.

use std::path::Path;

use eom_control::LinearSystem;
use eom_control::symbolic::Linearization;
use eom_mech::Equations;
use eom_sim::Dynamics;
use eom_tape::TapeModel;

use crate::Failure;
use crate::linearize::{PointArgs, Prepared};
use crate::simulate::{assignment, unknown};

/// The rate's name of a state's name: `x_dot` of `x`, `x_ddot` of `x_dot`, `w_dot` of `w`.
fn rate_name(state: &str, coordinate: bool) -> String {
    match state.strip_suffix("_dot") {
        Some(q) if !coordinate => format!("{q}_ddot"),
        _ => format!("{state}_dot"),
    }
}

/// The operating point of `args` for the constrained `eq` (`--set` applied to it): the
/// tape, the state with a closed loop's dependent coordinates solved, and the inputs.
fn point(
    path: &Path,
    args: &PointArgs,
    eq: &mut Equations,
) -> Result<(TapeModel, Vec<f64>, Vec<f64>), Failure> {
    let shown = path.display();
    let parameter_names: Vec<String> =
        eq.system.parameters.iter().map(|p| p.quantity.name.clone()).collect();
    for a in &args.set {
        let (name, value) = assignment(a, "--set")?;
        let p = eq
            .system
            .parameters
            .iter_mut()
            .find(|p| p.quantity.name == name)
            .ok_or_else(|| unknown("--set", "parameter", &name, &parameter_names))?;
        p.value = value;
    }
    let tape = TapeModel::new(eq).map_err(|e| Failure::Other(e.into()))?;
    let input_names = tape.input_names();
    let mut u = vec![0.0; input_names.len()];
    for a in &args.inputs {
        let (name, value) = assignment(a, "--input")?;
        let k = input_names
            .iter()
            .position(|n| *n == name)
            .ok_or_else(|| unknown("--input", "input", &name, &input_names))?;
        u[k] = value;
    }
    let state_names = tape.state_names();
    let mut x = vec![0.0; state_names.len()];
    for a in args.at.iter().filter(|a| !a.trim().is_empty()) {
        let (name, value) = assignment(a, "--at")?;
        let alias =
            name.strip_prefix("dot(").and_then(|r| r.strip_suffix(')')).map(|q| format!("{q}_dot"));
        let k =
            state_names.iter().position(|s| *s == name || Some(s) == alias.as_ref()).ok_or_else(
                || unknown("--at", "coordinate or independent speed", &name, &state_names),
            )?;
        x[k] = value;
    }
    tape.complete_configuration(&mut x).map_err(|e| {
        Failure::Usage(format!(
            "{shown}: the point does not close the configuration constraint `{}` (residual \
             {:.3e} where Newton's method for {} stopped): no solution is near the values given",
            e.constraint,
            e.residual,
            e.solved_for.join(", ")
        ))
    })?;
    if !tape.constraints_solvable(&x) {
        return Err(Failure::Run(format!(
            "{shown}: the constraints cannot be solved for the dependent speeds at the point \
             (a configuration where the mechanism locks or a wheel lies flat)"
        )));
    }
    Ok((tape, x, u))
}

/// [`crate::linearize::prepare`] for a constrained model (`eq` derived, `--set` not yet
/// applied).
pub fn prepare(path: &Path, args: &PointArgs, mut eq: Equations) -> Result<Prepared, Failure> {
    let shown = path.display();
    let (tape, x, u) = point(path, args, &mut eq)?;
    let (state_names, input_names) = (tape.state_names(), tape.input_names());

    let n = tape.dof();
    let described = state_names
        .iter()
        .zip(&x)
        .map(|(s, v)| format!("{s} = {}", crate::linearize::num(*v)))
        .chain(
            input_names.iter().zip(&u).map(|(s, v)| format!("{s} = {}", crate::linearize::num(*v))),
        )
        .collect::<Vec<_>>()
        .join(", ");
    // The state kept: a closed loop's dependent coordinates follow from the others on the
    // loop (each evaluation solves them again), and the coordinates the equations do not
    // depend on (a position on the plane, a heading, a wheel's angle) are left out, so
    // that a steady motion along them is a point of the states that remain.
    let dependent = tape.dependent_coordinates().to_vec();
    let mut dropped: Vec<(String, &'static str)> = dependent
        .iter()
        .map(|&k| {
            (state_names[k].clone(), "a closed loop's dependent coordinate, solved from the others")
        })
        .collect();
    let mut kept: Vec<usize> = (0..x.len()).filter(|k| !dependent.contains(k)).collect();
    let linearize = |kept: &[usize]| {
        let reduced =
            Reduced { tape: &tape, x0: x.clone(), kept: kept.to_vec(), names: &state_names };
        let xr: Vec<f64> = kept.iter().map(|&k| x[k]).collect();
        LinearSystem::linearize(&reduced, &xr, &u)
            .map_err(|e| Failure::Run(format!("{shown}: {e}")))
    };
    let a = linearize(&kept)?.a;
    let largest = a.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    // The largest set of coordinates that no rate outside it depends on: start from all
    // of them, and put back each one a rate outside the set depends on, until none is.
    let mut out: Vec<bool> = kept.iter().map(|&k| k < n).collect();
    loop {
        let back = (0..kept.len()).find(|&j| {
            out[j] && (0..kept.len()).any(|i| !out[i] && a[(i, j)].abs() > 1e-7 * largest)
        });
        match back {
            Some(j) => out[j] = false,
            None => break,
        }
    }
    let ignorable: Vec<usize> = (0..kept.len()).filter(|&j| out[j]).map(|j| kept[j]).collect();
    dropped.extend(
        ignorable.iter().map(|&k| (state_names[k].clone(), "the equations do not depend on it")),
    );
    kept.retain(|k| !ignorable.contains(k));
    let system = linearize(&kept)?;
    let mut rhs = vec![0.0; x.len()];
    tape.rhs(0.0, &x, &u, &mut rhs);
    let largest = system.a.iter().chain(system.b.iter()).fold(1.0_f64, |m, v| m.max(v.abs()));
    let coordinates = kept.iter().filter(|&&k| k < n).count();
    let linearization = Linearization {
        rate_names: kept.iter().map(|&k| rate_name(&state_names[k], k < n)).collect(),
        coordinates,
        rhs: kept.iter().map(|&k| rhs[k]).collect(),
        tolerance: 1e-9 * largest,
        exact_equilibrium: false,
        system,
    };
    if let Err(e) = linearization.check_equilibrium(&described) {
        return Err(Failure::Run(format!(
            "{shown}: {e}\nhelp: a linearization for control needs an equilibrium or a steady \
             motion, ẋ = 0 for the states that remain once the coordinates the equations do \
             not depend on are left out; with constraints, give every coordinate in --at (the \
             closed loop's dependent ones are solved from them)"
        )));
    }
    let steady = ignorable.iter().any(|&k| rhs[k].abs() > linearization.tolerance);
    Ok(Prepared {
        eq,
        jacobians: None,
        linearization,
        described,
        dropped,
        steady,
        path: path.to_path_buf(),
    })
}

/// The rates of the kept states as a function of the kept states, the others as at `x0`
/// and a closed loop's dependent coordinates solved again at every evaluation: a system of
/// its own, linearized as any (central differences, `eom_sim::linearize`).
struct Reduced<'a> {
    tape: &'a TapeModel,
    x0: Vec<f64>,
    kept: Vec<usize>,
    names: &'a [String],
}

impl Dynamics for Reduced<'_> {
    fn n_states(&self) -> usize {
        self.kept.len()
    }
    fn n_inputs(&self) -> usize {
        self.tape.n_inputs()
    }
    fn rhs(&self, t: f64, xr: &[f64], u: &[f64], dx: &mut [f64]) {
        let mut x = self.x0.clone();
        for (&k, &v) in self.kept.iter().zip(xr) {
            x[k] = v;
        }
        if self.tape.complete_configuration(&mut x).is_err() {
            dx.fill(f64::NAN);
            return;
        }
        let mut full = vec![0.0; x.len()];
        self.tape.rhs(t, &x, u, &mut full);
        for (d, &k) in dx.iter_mut().zip(&self.kept) {
            *d = full[k];
        }
    }
    fn state_names(&self) -> Vec<String> {
        self.kept.iter().map(|&k| self.names[k].clone()).collect()
    }
    fn input_names(&self) -> Vec<String> {
        self.tape.input_names()
    }
}
