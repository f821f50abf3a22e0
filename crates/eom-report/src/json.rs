//! The equations as JSON, every expression a string in eom-sym's syntax.

use eom_mech::{Agreement, Equations};
use serde_json::{Map, Value, json};

/// The schema is documented in `docs/json.md`.
pub fn json(eq: &Equations) -> Value {
    let eq = &crate::display::displayed(eq);
    let sys = &eq.system;
    let ex = &sys.exprs;
    let s = |id| Value::String(ex.to_text(id));
    let matrix = |m: &Vec<Vec<eom_sym::Id>>| {
        Value::Array(m.iter().map(|r| Value::Array(r.iter().map(|&e| s(e)).collect())).collect())
    };
    let mut parameters = Map::new();
    for p in &sys.parameters {
        parameters
            .insert(p.quantity.name.clone(), json!({ "value": p.value, "unit": p.quantity.unit }));
    }
    let mut out = json!({
        "model": sys.name,
        "title": sys.title,
        "method": eq.method().name(),
        "coordinates": sys.coordinates.iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
        "inputs": sys.inputs.iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
        "parameters": parameters,
        "mass_matrix": matrix(&eq.mass_matrix),
        "forcing": eq.forcing.iter().map(|&f| s(f)).collect::<Vec<_>>(),
        "input_matrix": eq.input_matrix.as_ref().map_or(Value::Null, matrix),
        "kinetic_energy": s(eq.kinetic_energy),
        "potential_energy": s(eq.potential_energy),
        "dissipation": s(eq.dissipation),
        "generalized_forces": eq.generalized_forces.iter().map(|&q| s(q)).collect::<Vec<_>>(),
    });
    if !eq.state.identity_kinematics(ex) {
        // Declared speeds: the state is `[q, w]`, with `q̇ = W(q) w` its kinematic equations.
        let names = eq.state.names(ex);
        let n = eq.state.n_coordinates();
        out["speeds"] = json!(names[n..].to_vec());
        let mut kinematic = Map::new();
        for (c, &k) in sys.coordinates.iter().zip(&eq.state.kinematic) {
            kinematic.insert(format!("dot({})", c.name), s(k));
        }
        out["kinematic"] = Value::Object(kinematic);
    }
    if let Some(c) = crate::constraints::json(eq) {
        out["constraints"] = c;
    }
    if eq.form == eom_mech::Form::Working {
        // Equations too large for the canonical form say so (see `display`).
        out["form"] = Value::String("working".into());
    }
    if let Some(nt) = eq.newton_terms() {
        let mut reactions = Map::new();
        for r in eq.reactions() {
            reactions.insert(r.name.clone(), s(r.value.unwrap_or(r.in_accelerations)));
        }
        let mut friction = Map::new();
        for f in &nt.friction {
            friction.insert(f.contact.clone(), s(f.ratio));
        }
        // With declared speeds `w` the reactions are in them (and their rates).
        let speeds = !eq.system.speeds.is_empty();
        let vars = match (nt.determinant.is_some(), speeds) {
            (true, false) => "q, dot(q), u",
            (false, false) => "q, dot(q), ddot(q), u",
            (true, true) => "q, w, u",
            (false, true) => "q, w, dot(w), u",
        };
        out["reactions"] = Value::Object(reactions);
        out["reactions_of"] = Value::String(vars.to_string());
        out["friction"] = Value::Object(friction);
    }
    out
}

/// Both derivations: the Lagrange object with `"method": "both"`, the Newton–Euler
/// `reactions`, `reactions_of` and `friction`, and the verdict as `agreement`.
pub fn json_both(l: &Equations, n: &Equations, a: &Agreement) -> Value {
    let mut out = json(l);
    let newton = json(n);
    out["method"] = Value::String("both".to_string());
    for key in ["reactions", "reactions_of", "friction"] {
        out[key] = newton[key].clone();
    }
    out["agreement"] = agreement(a);
    out
}

/// A verdict as JSON: `equal`, the proof's `method`, its `points` and `error_log2`, and
/// the `differences`.
fn agreement(a: &Agreement) -> Value {
    let (method, points) = match a.method {
        eom_sym::Method::Canonical => ("canonical", Value::Null),
        eom_sym::Method::Randomized { draws, .. } => ("randomized", json!(draws)),
        eom_sym::Method::Numeric { points } => ("numeric", json!(points)),
    };
    let mut out = json!({
        "equal": a.equal,
        "method": method,
        "points": points,
        "differences": a.differences,
    });
    if let eom_sym::Method::Randomized { error_log2, .. } = a.method
        && error_log2 != i32::MIN
    {
        out["error_log2"] = json!(error_log2);
    }
    out
}

/// Every derivation that applies: `"method": "all"`, each derivation's object under
/// `derivations` (in order, the first Lagrange's), and under `agreement` each later one's
/// verdict against the first, with its `method` named as `with`; under `not_applicable`
/// each method that does not apply, and why.
pub fn json_all(all: &[Equations], verdicts: &[Agreement], skipped: &[crate::Skipped]) -> Value {
    let derivations: Vec<Value> = all.iter().map(json).collect();
    let agreements: Vec<Value> = all[1..]
        .iter()
        .zip(verdicts)
        .map(|(eq, a)| {
            let mut v = agreement(a);
            v["with"] = json!(eq.method().name());
            v
        })
        .collect();
    let skipped: serde_json::Map<String, Value> =
        skipped.iter().map(|(m, why)| (m.name().to_string(), json!(why))).collect();
    json!({
        "method": "all",
        "derivations": derivations,
        "agreement": agreements,
        "not_applicable": skipped,
    })
}
