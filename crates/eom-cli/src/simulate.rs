//! `eom simulate MODEL`: integrate a model file through the compiled tape.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use eom_sim::{Dopri5, FixedStep, Solution};
use eom_tape::TapeModel;
use serde_json::json;

use crate::Failure;

#[derive(Args, Debug, Clone)]
pub struct SimulateArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    #[command(flatten)]
    pub settings: Settings,
    /// Output format of the trajectory.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Write the trajectory to this file instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Plot the coordinates to this file (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Simulate these models too, with the same settings, and overlay them in the plot.
    #[arg(long, value_name = "MODEL")]
    pub compare: Vec<PathBuf>,
    /// Add the joint and contact reactions (Newton–Euler) and the friction ratio
    /// `mu_<contact> = |F_T|/F_N` that rolling needs, as columns; with velocity or
    /// configuration constraints, the constraint force `F_<row>` along each row (a wheel's
    /// friction forces along its rolling direction and sideways).
    #[arg(long)]
    pub reactions: bool,
}

/// How to simulate: inputs, parameters, initial state, integrator.
#[derive(Args, Debug, Clone)]
pub struct Settings {
    /// An input, NAME=VALUE (a step from t = 0) or NAME=EXPR, an expression of the time
    /// `t` and the parameters (`T=0.1*sin(2*t)`); unset inputs are 0.
    #[arg(long = "input", value_name = "NAME=VALUE")]
    pub inputs: Vec<String>,
    /// Change a parameter, NAME=VALUE.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Initial value of a coordinate or velocity (`phi=0.1`, `phi_dot=0`); others are 0.
    #[arg(long = "initial", value_name = "NAME=VALUE")]
    pub initial: Vec<String>,
    /// End time in seconds.
    #[arg(long, default_value_t = 2.0)]
    pub t_end: f64,
    /// Number of evenly spaced samples, t = 0 and t_end included.
    #[arg(long, default_value_t = 201)]
    pub samples: usize,
    /// The integrator.
    #[arg(long, value_enum, default_value_t = Integrator::Dopri5)]
    pub integrator: Integrator,
    /// Relative tolerance (dopri5).
    #[arg(long, default_value_t = 1e-9)]
    pub rtol: f64,
    /// Absolute tolerance (dopri5).
    #[arg(long, default_value_t = 1e-12)]
    pub atol: f64,
    /// Step size (rk4); by default a tenth of the sample interval.
    #[arg(long)]
    pub dt: Option<f64>,
    /// An extra column, NAME=EXPR: an expression of `t`, the coordinates, their rates
    /// (`dot(x)` or `x_dot`), the inputs, the parameters, the model's definitions and its
    /// energies `K` and `Pi` (`E=K + Pi`).
    #[arg(long = "column", value_name = "NAME=EXPR")]
    pub columns: Vec<String>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Adaptive Dormand–Prince 5(4).
    Dopri5,
    /// Fixed-step classical Runge–Kutta.
    Rk4,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum Format {
    /// `t,<coordinates…>,<coordinate>_dot…`
    Csv,
    /// The same data with metadata.
    Json,
}

/// One simulated model.
#[derive(Debug)]
pub struct Run {
    /// The model's name.
    pub name: String,
    /// Coordinates as (name, unit).
    pub coordinates: Vec<(String, String)>,
    /// Parameter values used.
    pub parameters: Vec<(String, f64)>,
    /// The inputs used (constants or expressions of the time).
    pub inputs: crate::signal::Inputs,
    /// The trajectory.
    pub solution: Solution,
    /// The model it was computed with.
    pub model: TapeModel,
    /// Extra columns (name, value per sample): `--column`s, reactions.
    pub extra: Vec<(String, Vec<f64>)>,
}

/// Splits `NAME=VALUE`; a malformed one is a usage error.
pub(crate) fn assignment(text: &str, flag: &str) -> Result<(String, f64), Failure> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| Failure::Usage(format!("{flag} `{text}`: expected NAME=VALUE")))?;
    let value: f64 = value.trim().parse().map_err(|_| {
        Failure::Usage(format!("{flag} `{text}`: `{}` is not a number", value.trim()))
    })?;
    if !value.is_finite() {
        return Err(Failure::Usage(format!("{flag} `{text}`: the value must be finite")));
    }
    Ok((name.trim().to_string(), value))
}

pub(crate) fn unknown(flag: &str, what: &str, name: &str, known: &[String]) -> Failure {
    Failure::Usage(format!(
        "{flag}: the model has no {what} `{name}` (it has {})",
        known.join(", ")
    ))
}

/// Loads, derives and simulates one model file.
pub fn simulate_model(path: &Path, s: &Settings) -> Result<Run, Failure> {
    let eq = crate::derive_model(path, eom_mech::Method::Lagrange)?;
    let mut model = TapeModel::new(&eq).map_err(|e| Failure::Other(e.into()))?;
    let sys = &eq.system;
    let parameter_names: Vec<String> =
        sys.parameters.iter().map(|p| p.quantity.name.clone()).collect();
    let mut parameters: Vec<(String, f64)> =
        sys.parameters.iter().map(|p| (p.quantity.name.clone(), p.value)).collect();
    for a in &s.set {
        let (name, value) = assignment(a, "--set")?;
        let slot = parameters
            .iter_mut()
            .find(|p| p.0 == name)
            .ok_or_else(|| unknown("--set", "parameter", &name, &parameter_names))?;
        slot.1 = value;
        model.set_parameter(&name, value).map_err(|e| Failure::Usage(e.to_string()))?;
    }
    let values: Vec<f64> = parameters.iter().map(|p| p.1).collect();
    let inputs = crate::signal::Inputs::new(&eq, &s.inputs, &values)?;
    let columns = crate::signal::Columns::new(&eq, &s.columns)?;
    let state_names: Vec<String> = eom_sim::Dynamics::state_names(&model);
    let mut x0 = vec![0.0; state_names.len()];
    for a in &s.initial {
        let (name, value) = assignment(a, "--initial")?;
        // `dot(x)` is accepted for `x_dot`.
        let alias =
            name.strip_prefix("dot(").and_then(|r| r.strip_suffix(')')).map(|q| format!("{q}_dot"));
        let k = state_names
            .iter()
            .position(|n| *n == name || Some(n) == alias.as_ref())
            .ok_or_else(|| unknown("--initial", "coordinate or velocity", &name, &state_names))?;
        x0[k] = value;
    }
    // A closed loop: the dependent coordinates solved from the configuration constraints,
    // from the values given (a guess, picking the branch) and the others as given.
    model.complete_configuration(&mut x0).map_err(|e| {
        Failure::Usage(format!(
            "{}: the initial state does not close the configuration constraint `{}` \
             (residual {:.3e} where Newton's method for {} stopped): no solution is near the \
             values given; give other initial values of the coordinates (--initial), the \
             dependent ones as a guess",
            path.display(),
            e.constraint,
            e.residual,
            e.solved_for.join(", ")
        ))
    })?;
    if !model.constraints_solvable(&x0) {
        return Err(Failure::Usage(format!(
            "{}: the constraints cannot be solved for the dependent speeds at the initial \
             state x = {x0:?} (their columns of A are dependent there: a configuration where \
             the mechanism locks or a wheel lies flat); start elsewhere",
            path.display()
        )));
    }
    if !(s.t_end > 0.0 && s.t_end.is_finite()) {
        return Err(Failure::Usage(format!(
            "--t-end {}: must be a positive number of seconds",
            s.t_end
        )));
    }
    if s.samples < 2 {
        return Err(Failure::Usage("--samples: at least 2 (t = 0 and t_end)".into()));
    }
    let u = &inputs;
    let times: Vec<f64> =
        (0..s.samples).map(|k| s.t_end * k as f64 / (s.samples - 1) as f64).collect();
    let solution = match s.integrator {
        Integrator::Dopri5 => Dopri5::new()
            .with_rtol(s.rtol)
            .with_atol(s.atol)
            .with_sample_times(times)
            .solve(&model, u, 0.0, s.t_end, &x0),
        Integrator::Rk4 => {
            let (h, every) = rk4_steps(s)?;
            FixedStep::rk4(h).with_sample_every(every).solve(&model, u, 0.0, s.t_end, &x0)
        }
    }
    .map_err(|e| Failure::Run(format!("{}: {}", path.display(), why(&model, &inputs, e))))?;
    let extra = columns.values(&solution, &inputs, &values);
    Ok(Run {
        name: sys.name.clone(),
        coordinates: sys.coordinates.iter().map(|c| (c.name.clone(), c.unit.clone())).collect(),
        parameters,
        inputs,
        solution,
        model,
        extra,
    })
}

/// The step of `--integrator rk4` and the steps per sample interval: `--dt` (by default a
/// tenth of the interval), shortened so that a whole number of steps fills each interval.
fn rk4_steps(s: &Settings) -> Result<(f64, usize), Failure> {
    let interval = s.t_end / (s.samples - 1) as f64;
    let dt = s.dt.unwrap_or(interval / 10.0);
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Failure::Usage(format!("--dt {dt}: must be a positive step size")));
    }
    let every = (interval / dt).ceil().max(1.0) as usize;
    Ok((interval / every as f64, every))
}

/// The trajectory as CSV: `t,<coordinates…>,<coordinate>_dot…`.
pub fn csv(run: &Run) -> String {
    let sol = &run.solution;
    let mut out = String::from("t");
    for n in sol.state_names().iter().chain(run.extra.iter().map(|c| &c.0)) {
        out.push(',');
        out.push_str(n);
    }
    out.push('\n');
    for (k, &t) in sol.times().iter().enumerate() {
        out.push_str(&format!("{t}"));
        for v in sol.state(k).iter().chain(run.extra.iter().map(|c| &c.1[k])) {
            out.push_str(&format!(",{v}"));
        }
        out.push('\n');
    }
    out
}

/// The trajectory with metadata, as JSON.
pub fn json(run: &Run, s: &Settings) -> serde_json::Value {
    let sol = &run.solution;
    let stats = sol.stats();
    let integrator = match s.integrator {
        Integrator::Dopri5 => json!({"name": "dopri5", "rtol": s.rtol, "atol": s.atol}),
        // The step taken (the run checked it).
        Integrator::Rk4 => json!({"name": "rk4", "dt": rk4_steps(s).ok().map(|(h, _)| h)}),
    };
    let mut integrator = integrator;
    integrator["statistics"] = json!({
        "accepted_steps": stats.accepted_steps,
        "rejected_steps": stats.rejected_steps,
        "rhs_evaluations": stats.rhs_evals,
    });
    let mut columns = vec!["t".to_string()];
    columns.extend(sol.state_names().iter().cloned());
    columns.extend(run.extra.iter().map(|c| c.0.clone()));
    let data: Vec<Vec<f64>> = sol
        .times()
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            std::iter::once(t)
                .chain(sol.state(k).iter().copied())
                .chain(run.extra.iter().map(|c| c.1[k]))
                .collect()
        })
        .collect();
    let params: serde_json::Map<String, serde_json::Value> =
        run.parameters.iter().map(|(n, v)| (n.clone(), json!(v))).collect();
    let inputs = run.inputs.json();
    json!({
        "model": run.name,
        "parameters": params,
        "inputs": inputs,
        "integrator": integrator,
        "columns": columns,
        "data": data,
    })
}

pub fn run(args: SimulateArgs) -> Result<(), Failure> {
    if let Some(o) = &args.output {
        column_not_file(o)?;
    }
    for p in [&args.plot].into_iter().flatten() {
        crate::plot::check_extension(p)?;
    }
    let bar = crate::progress(1 + args.compare.len() as u64, "simulating");
    let mut main = simulate_model(&args.model, &args.settings)?;
    if args.reactions && main.model.constraint_names().is_empty() {
        let reactions = crate::reactions::Reactions::new(&args.model, &main.parameters)?;
        let columns = reactions.columns(&main.solution, &main.model, &main.inputs);
        main.extra.extend(columns);
    } else if args.reactions {
        main.extra.extend(crate::reactions::constraint_forces(&main));
    }
    bar.inc(1);
    let mut others = Vec::new();
    for m in &args.compare {
        others.push(simulate_model(m, &args.settings)?);
        bar.inc(1);
    }
    bar.finish_and_clear();
    let text = match args.format {
        Format::Csv => csv(&main),
        Format::Json => {
            let mut v = json(&main, &args.settings);
            if !others.is_empty() {
                v["compare"] = serde_json::Value::Array(
                    others.iter().map(|o| json(o, &args.settings)).collect(),
                );
            }
            let mut s = serde_json::to_string_pretty(&v).map_err(anyhow::Error::from)?;
            s.push('\n');
            s
        }
    };
    if let Some(plot) = &args.plot {
        let runs: Vec<&Run> = std::iter::once(&main).chain(&others).collect();
        let title = format!("{} ({})", main.name, main.inputs.describe());
        crate::plot::time_histories(plot, &title, &runs)?;
    }
    crate::output::write_output(args.output.as_deref(), &text)?;
    if let Some((name, drift)) = configuration_drift(&main) {
        crate::output::eprint(&format!(
            "note: the configuration constraints hold to {drift:.1e} along the run (the \
             largest residual, of `{name}`, at any sample)\n"
        ));
    }
    Ok(())
}

/// The largest residual of the configuration constraints at the samples of a run, and
/// whose (`None` without them).
fn configuration_drift(run: &Run) -> Option<(String, f64)> {
    let mut worst: Option<(String, f64)> = None;
    for x in run.solution.states() {
        for (name, r) in run.model.configuration_residuals(x) {
            if worst.as_ref().is_none_or(|w| r.abs() > w.1) {
                worst = Some((name, r.abs()));
            }
        }
    }
    worst
}

/// `-o E=K+Pi` names a file, though it reads as a column: a usage error that says which
/// flag adds a column (`./E=K+Pi` writes such a file).
fn column_not_file(path: &Path) -> Result<(), Failure> {
    let text = path.to_string_lossy();
    let Some((name, _)) = text.split_once('=') else { return Ok(()) };
    let identifier = name.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_alphanumeric() || c == '_');
    if identifier {
        return Err(Failure::Usage(format!(
            "-o/--output `{text}` names the file to write the trajectory to; to add a column \
             `{name}`, give `--column '{text}'` (to write to a file of that name, `-o ./{text}`)"
        )));
    }
    Ok(())
}

/// A failed integration in words: where a state or derivative is not finite because `M`
/// is singular or not finite there, that, with the speed whose pivot fails.
fn why(model: &TapeModel, inputs: &crate::signal::Inputs, e: eom_sim::SimError) -> String {
    let eom_sim::SimError::NonFinite { t, state } = &e else { return e.to_string() };
    if state.len() != eom_sim::Dynamics::n_states(model) || !state.iter().all(|v| v.is_finite()) {
        return e.to_string();
    }
    if !model.constraints_solvable(state) {
        return format!(
            "the constraints cannot be solved for the dependent speeds at t = {t:?}: x = \
             {state:?} (their columns of A are dependent there: a configuration where the \
             mechanism locks or a wheel lies flat)"
        );
    }
    let mut u = vec![0.0; eom_sim::Dynamics::n_inputs(model)];
    eom_sim::Input::value(inputs, *t, state, &mut u);
    match model.singular_mass_matrix(state, &u) {
        Some(s) if !s.finite => format!(
            "the mass matrix is not finite at t = {t:?}: x = {state:?} (a parameter value or \
             the state makes an entry of M infinite or NaN)"
        ),
        Some(s) => format!(
            "the mass matrix is singular at t = {t:?}: x = {state:?} (its pivot for `{}` is \
             not positive: with these parameter values no mass or inertia moves that speed \
             apart from the speeds before it; a mass or moment of inertia of zero, or a \
             configuration where the coordinates lock)",
            s.speed
        ),
        None => e.to_string(),
    }
}
