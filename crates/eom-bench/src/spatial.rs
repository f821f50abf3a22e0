//! The spatial chain (`eom model chain --spatial`) measured stage by stage, as
//! `eom-bench one LINKS --spatial [--joint two-axis|spherical]` prints it.

use std::time::Duration;

use anyhow::Result;
use eom_model::SpatialJoint;
use eom_sim::Dynamics;

use crate::{Timing, derive_by, generate_timed, ops_json, time, time_calls};

/// Loads, derives (Kane's method, or Lagrange's) and generates the `links`-link spatial
/// chain, each stage timed within `budget`, as one JSON object with the keys of
/// [`crate::to_json`] (`base` is `"spatial"`, and `joint` says which).
pub fn measure(
    links: usize,
    joint: SpatialJoint,
    budget: Duration,
    jacobians: bool,
    method: eom_mech::Method,
) -> Result<serde_json::Value> {
    let (print, text) = time(budget, 100, || Ok(eom_model::spatial_chain_file(links, joint)))?;
    let (load, sys) = time(budget, crate::DERIVE_RUNS, || {
        eom_model::load_str(&text, "chain.toml").map_err(|e| anyhow::anyhow!("{e}"))
    })?;
    let (derive, eq) = time(budget, crate::DERIVE_RUNS, || derive_by(&sys, method))?;
    let (codegen, (source, stats), codegen_jac) = generate_timed(&eq, budget, jacobians)?;
    let tape = eom_tape::TapeModel::new(&eq)?;
    let x: Vec<f64> = (0..tape.n_states()).map(|k| 0.05 + 0.01 * k as f64).collect();
    let mut dx = vec![0.0; tape.n_states()];
    let tape_rhs_ns = time_calls(|| {
        tape.rhs(0.0, std::hint::black_box(&x), &[], &mut dx);
        std::hint::black_box(&dx);
    });
    let t = |t: &Timing| serde_json::json!({"wall": t.wall, "cpu": t.cpu});
    Ok(serde_json::json!({
        "links": links,
        "base": "spatial",
        "joint": joint.name(),
        "dof": eq.dof(),
        "print": t(&print),
        "load": t(&load),
        "derive": t(&derive),
        "method": eq.method().name(),
        "form": match eq.form {
            eom_mech::Form::Canonical => "canonical",
            eom_mech::Form::Working => "working",
        },
        "codegen": t(&codegen),
        "codegen_jacobians": codegen_jac.as_ref().map(t),
        "rhs_ops": ops_json(&stats.rhs_ops),
        "lines": source.lines().count(),
        "tape_rhs_ns": tape_rhs_ns,
        "compiled_rhs_ns": null,
        "peak_kib": crate::peak_kib(),
    }))
}
