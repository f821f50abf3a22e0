//! `eom serve-worker`: one job of the page, in a child process of `eom serve` with limits on
//! its memory and processor time. It reads one JSON request on standard input and writes
//! one JSON answer on standard output: a derivation of a model text (diagnostics, or each
//! method's derivation as HTML and the verdict), or a simulation (the plot and the
//! animation as SVG). A model that makes the derivation blow up costs this process, never
//! the server.

use std::io::Read;

use clap::Args;
use eom_mech::{Equations, MechError, System};
use eom_sim::Dopri5;
use eom_tape::TapeModel;
use serde_json::{Value, json};

use super::html;
use crate::Failure;
use crate::simulate::Run;

#[derive(Args, Debug)]
pub struct WorkerArgs {
    /// Address-space limit of this process, MiB.
    #[arg(long, default_value_t = 1024)]
    pub memory_mb: u64,
    /// Processor-time limit of this process, seconds.
    #[arg(long, default_value_t = 20)]
    pub cpu_seconds: u64,
}

/// A derivation method: `System` to `Equations`.
pub type Derive = fn(&System) -> Result<Equations, MechError>;

/// The derivation methods (id, tab label, function), in the order of the page's tabs: a
/// new method is a new row. The first is the reference the others are compared with.
pub const METHODS: &[(&str, &str, Derive)] = &[
    ("lagrange", "Lagrange", eom_mech::lagrange),
    ("newton", "Newton–Euler", eom_mech::newton),
    ("kane", "Kane", eom_mech::kane),
];

/// Largest request the worker reads, bytes.
const MAX_REQUEST: u64 = 1 << 20;
/// Longest simulation, seconds.
pub const MAX_T_END: f64 = 30.0;
/// Frames (and plot samples) per simulated second.
const FPS: f64 = 25.0;

pub fn run(args: WorkerArgs) -> Result<(), Failure> {
    use rustix::process::{Resource, Rlimit, setrlimit};
    let limit = |resource, value: u64| {
        setrlimit(resource, Rlimit { current: Some(value), maximum: Some(value) })
            .map_err(|e| Failure::Other(anyhow::anyhow!("cannot limit the worker: {e}")))
    };
    limit(Resource::As, args.memory_mb.saturating_mul(1 << 20))?;
    limit(Resource::Cpu, args.cpu_seconds)?;
    let mut text = String::new();
    std::io::stdin()
        .take(MAX_REQUEST)
        .read_to_string(&mut text)
        .map_err(|e| Failure::Other(anyhow::anyhow!("cannot read the request: {e}")))?;
    let answer = match serde_json::from_str::<Value>(&text) {
        Err(e) => failure(format!("the request is not JSON: {e}")),
        Ok(request) => match request["job"].as_str() {
            Some("derive") => derive(&request),
            Some("simulate") => simulate(&request),
            _ => failure("the request names no job (derive or simulate)".into()),
        },
    };
    print!("{answer}");
    Ok(())
}

fn failure(error: String) -> Value {
    json!({ "ok": false, "error": error })
}

/// The model of a request, or the answer that says why there is none: every diagnostic
/// with its line and column and as the CLI renders it.
fn load(request: &Value) -> Result<System, Value> {
    let text = request["text"].as_str().ok_or_else(|| failure("no model text".into()))?;
    let name = request["name"].as_str().filter(|n| !n.is_empty()).unwrap_or("model.toml");
    eom_model::load_str(text, name).map_err(|e| {
        let diagnostics: Vec<Value> = e
            .diagnostics
            .iter()
            .map(|d| {
                let (line, column) = eom_model::line_col(text, d.span.start);
                let one = eom_model::ModelError {
                    path: e.path.clone(),
                    text: e.text.clone(),
                    diagnostics: vec![d.clone()],
                };
                json!({
                    "line": line,
                    "column": column,
                    "message": d.message,
                    "rendered": one.to_string(),
                })
            })
            .collect();
        json!({
            "ok": false,
            "error": format!("the model has {} problem{}", diagnostics.len(), if diagnostics.len() == 1 { "" } else { "s" }),
            "diagnostics": diagnostics,
        })
    })
}

fn derive(request: &Value) -> Value {
    let system = match load(request) {
        Ok(s) => s,
        Err(answer) => return answer,
    };
    let mut methods = Vec::new();
    let mut reference: Option<(&str, Equations)> = None;
    let mut verdicts = Vec::new();
    for &(id, label, method) in METHODS {
        match method(&system) {
            Ok(eq) => {
                let page = html::markdown(&eom_report::markdown(&eq));
                methods.push(json!({ "id": id, "label": label, "html": page }));
                match &reference {
                    None => reference = Some((label, eq)),
                    Some((first, r)) => {
                        let agreement = eom_mech::compare(r, &eq);
                        verdicts.push(json!({
                            "methods": [first, label],
                            "equal": agreement.equal,
                            "text": eom_report::verdict_of(&agreement, r.method(), eq.method()),
                        }));
                    }
                }
            }
            Err(e) => methods.push(json!({ "id": id, "label": label, "error": e.to_string() })),
        }
    }
    if reference.is_none() {
        let why = methods.iter().filter_map(|m| m["error"].as_str()).collect::<Vec<_>>().join("; ");
        return failure(format!("the model cannot be derived: {why}"));
    }
    let quantities = |q: &[eom_mech::Quantity]| -> Vec<Value> {
        q.iter()
            .map(|q| json!({ "name": q.name, "unit": q.unit, "description": q.description }))
            .collect()
    };
    json!({
        "ok": true,
        "name": system.name,
        "title": system.title,
        "parameters": system.parameters.iter().map(|p| json!({
            "name": p.quantity.name,
            "value": p.value,
            "unit": p.quantity.unit,
            "description": p.quantity.description,
        })).collect::<Vec<_>>(),
        "coordinates": quantities(&system.coordinates),
        "inputs": quantities(&system.inputs),
        "methods": methods,
        "verdicts": verdicts,
    })
}

/// `{name: value}` of a request, checked against the names the model has.
fn values(request: &Value, key: &str, known: &[String]) -> Result<Vec<(String, f64)>, Value> {
    let mut out = Vec::new();
    let Some(map) = request[key].as_object() else {
        return Ok(out);
    };
    for (name, v) in map {
        let v = v.as_f64().filter(|v| v.is_finite()).ok_or_else(|| {
            failure(format!("{key}: the value of `{name}` is not a finite number"))
        })?;
        if !known.contains(name) {
            return Err(failure(format!(
                "{key}: the model has no `{name}` (it has {})",
                known.join(", ")
            )));
        }
        out.push((name.clone(), v));
    }
    Ok(out)
}

/// What the animation pane shows for a spatial model.
const NOT_DRAWN: &str = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"80\" viewBox=\"0 0 640 80\"><text x=\"16\" y=\"44\" font-family=\"sans-serif\" font-size=\"15\">A spatial model: the plot shows its motion; animations draw planar models.</text></svg>";

fn simulate(request: &Value) -> Value {
    match try_simulate(request) {
        Ok(v) | Err(v) => v,
    }
}

fn try_simulate(request: &Value) -> Result<Value, Value> {
    let t_end = request["t_end"].as_f64().unwrap_or(2.0);
    if !(t_end > 0.0 && t_end <= MAX_T_END) {
        return Err(failure(format!("the simulated time {t_end} s is outside (0, {MAX_T_END}] s")));
    }
    let (main, frames) = simulate_one(request, request, true, t_end)?;
    let mut runs = vec![main];
    let mut panels = vec![frames];
    // Another model beside it, with the same values where it has the same names: the
    // paper's two torque models under the same torque.
    if request["compare"].is_object() {
        let (run, frames) =
            simulate_one(&request["compare"], request, false, t_end).map_err(|e| {
                failure(format!("the compared model: {}", e["error"].as_str().unwrap_or("failed")))
            })?;
        runs.push(run);
        panels.push(frames);
    }
    let options = eom_anim::svg::Options { width: 640, ..Default::default() };
    let animation = match panels.into_iter().collect::<Option<Vec<_>>>() {
        Some(panels) => {
            eom_anim::svg::animated(&panels, &options).map_err(|e| failure(e.to_string()))?
        }
        None => NOT_DRAWN.to_string(),
    };
    let main = &runs[0];
    let title = format!("{} ({})", main.name, main.inputs.describe());
    let refs: Vec<&Run> = runs.iter().collect();
    let plot = crate::plot::time_histories_svg(&title, &refs).map_err(failure)?;
    let last: serde_json::Map<String, Value> = main
        .solution
        .state_names()
        .iter()
        .zip(main.solution.final_state())
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect();
    let models: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
    Ok(json!({ "ok": true, "models": models, "plot": plot, "animation": animation, "final": last }))
}

/// Simulates the model of `model` (its `text` and `name`) with the values of `values`:
/// every name must exist when `strict`, otherwise the ones the model lacks are left out.
fn simulate_one(
    model: &Value,
    values: &Value,
    strict: bool,
    t_end: f64,
) -> Result<(Run, Option<eom_anim::Frames>), Value> {
    let system = load(model)?;
    let eq = eom_mech::lagrange(&system).map_err(|e| failure(e.to_string()))?;
    let mut tape = TapeModel::new(&eq).map_err(|e| failure(e.to_string()))?;
    let sys = &eq.system;
    let given = |key: &str, known: &[String]| -> Result<Vec<(String, f64)>, Value> {
        if strict {
            return self::values(values, key, known);
        }
        let mut only = values.clone();
        if let Some(map) = only[key].as_object_mut() {
            map.retain(|name, _| known.contains(name));
        }
        self::values(&only, key, known)
    };
    let parameter_names: Vec<String> =
        sys.parameters.iter().map(|p| p.quantity.name.clone()).collect();
    let mut parameters: Vec<(String, f64)> =
        sys.parameters.iter().map(|p| (p.quantity.name.clone(), p.value)).collect();
    for (name, v) in given("parameters", &parameter_names)? {
        tape.set_parameter(&name, v).map_err(|e| failure(e.to_string()))?;
        if let Some(slot) = parameters.iter_mut().find(|p| p.0 == name) {
            slot.1 = v;
        }
    }
    let input_names: Vec<String> = sys.inputs.iter().map(|u| u.name.clone()).collect();
    let assignments: Vec<String> =
        given("inputs", &input_names)?.iter().map(|(n, v)| format!("{n}={v:?}")).collect();
    let numbers: Vec<f64> = parameters.iter().map(|p| p.1).collect();
    let inputs = crate::signal::Inputs::new(&eq, &assignments, &numbers)
        .map_err(|e| failure(e.to_string()))?;
    let state_names = eom_sim::Dynamics::state_names(&tape);
    let mut x0 = vec![0.0; state_names.len()];
    for (name, v) in given("initial", &state_names)? {
        if let Some(k) = state_names.iter().position(|n| *n == name) {
            x0[k] = v;
        }
    }
    // A closed loop: the dependent coordinates solved from the values given.
    tape.complete_configuration(&mut x0).map_err(|e| {
        failure(format!(
            "the initial state does not close the configuration constraint `{}` (residual \
             {:.3e}): no solution is near the values given for {}",
            e.constraint,
            e.residual,
            e.solved_for.join(", ")
        ))
    })?;
    let n = (t_end * FPS).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|k| t_end * k as f64 / (n - 1) as f64).collect();
    let solution = Dopri5::new()
        .with_rtol(1e-9)
        .with_atol(1e-12)
        .with_sample_times(times)
        .solve(&tape, &inputs, 0.0, t_end, &x0)
        .map_err(|e| failure(format!("the simulation failed: {e}")))?;
    // A spatial model is simulated and plotted; the animations draw planar models.
    let frames = if system.is_spatial() {
        None
    } else {
        let scene = eom_anim::Scene::of(&system).map_err(|e| failure(e.to_string()))?;
        Some(scene.frames(&numbers, &solution).map_err(|e| failure(e.to_string()))?)
    };
    let run = Run {
        name: sys.name.clone(),
        coordinates: sys.coordinates.iter().map(|c| (c.name.clone(), c.unit.clone())).collect(),
        parameters,
        inputs,
        solution,
        model: tape,
        extra: Vec::new(),
    };
    Ok((run, frames))
}
