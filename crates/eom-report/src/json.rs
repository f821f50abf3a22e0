//! The equations as JSON, every expression a string in eom-sym's syntax.

use eom_mech::Equations;
use serde_json::{Map, Value, json};

/// The schema is documented in `models/README.md`.
pub fn json(eq: &Equations) -> Value {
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
    json!({
        "model": sys.name,
        "title": sys.title,
        "method": "lagrange",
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
    })
}
