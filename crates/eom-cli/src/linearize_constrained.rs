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

/// Parses `NAME=VALUE` (a finite number).
fn assignment(text: &str, flag: &str) -> Result<(String, f64), Failure> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| Failure::Usage(format!("{flag} `{text}`: expected NAME=VALUE")))?;
    let v: f64 = value.trim().parse().map_err(|_| {
        Failure::Usage(format!("{flag} `{text}`: `{}` is not a number", value.trim()))
    })?;
    if !v.is_finite() {
        return Err(Failure::Usage(format!("{flag} `{text}`: the value must be finite")));
    }
    Ok((name.trim().to_string(), v))
}

fn unknown(flag: &str, what: &str, name: &str, known: &[String]) -> Failure {
    Failure::Usage(format!(
        "{flag}: the model has no {what} `{name}` (it has {})",
        known.join(", ")
    ))
}

/// The rate's name of a state's name: `x_dot` of `x`, `x_ddot` of `x_dot`, `w_dot` of `w`.
fn rate_name(state: &str, coordinate: bool) -> String {
    match state.strip_suffix("_dot") {
        Some(q) if !coordinate => format!("{q}_ddot"),
        _ => format!("{state}_dot"),
    }
}

/// [`crate::linearize::prepare`] for a constrained model (`eq` derived, `--set` not yet
/// applied).
pub fn prepare(path: &Path, args: &PointArgs, mut eq: Equations) -> Result<Prepared, Failure> {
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
    let tape = TapeModel::new(&eq).map_err(|e| Failure::Other(e.into()))?;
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
    let system = LinearSystem::linearize(&tape, &x, &u)
        .map_err(|e| Failure::Run(format!("{shown}: {e}")))?;
    let mut rhs = vec![0.0; x.len()];
    tape.rhs(0.0, &x, &u, &mut rhs);
    let largest = system.a.iter().chain(system.b.iter()).fold(1.0_f64, |m, v| m.max(v.abs()));
    let linearization = Linearization {
        rate_names: state_names.iter().enumerate().map(|(k, s)| rate_name(s, k < n)).collect(),
        coordinates: n,
        rhs,
        tolerance: 1e-9 * largest,
        exact_equilibrium: false,
        system,
    };
    if let Err(e) = linearization.check_equilibrium(&described) {
        return Err(Failure::Run(format!(
            "{shown}: {e}\nhelp: a linearization for control needs an equilibrium, ẋ = 0; with \
             constraints, give every coordinate in --at (the closed loop's dependent ones are \
             solved from them)"
        )));
    }
    Ok(Prepared { eq, jacobians: None, linearization, described, path: path.to_path_buf() })
}
