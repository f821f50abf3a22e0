//! eom-anim end to end: default shapes of the checked-in models, frames along simulated
//! trajectories, the SVG and GIF writers.

mod scenes;
mod writers;

use std::path::PathBuf;

use eom_anim::{Frames, Scene};
use eom_mech::System;
use eom_sim::{Constant, Dopri5, Solution};
use eom_tape::TapeModel;

pub fn model(name: &str) -> System {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models").join(format!("{name}.toml"));
    eom_model::load_file(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// `system` simulated from `x0` under constant inputs `u`, sampled `n` times over `t_end`.
pub fn simulate(system: &System, x0: &[f64], u: &[f64], t_end: f64, n: usize) -> Solution {
    let eq = eom_mech::lagrange(system).unwrap();
    let tape = TapeModel::new(&eq).unwrap();
    let times: Vec<f64> = (0..n).map(|k| t_end * k as f64 / (n - 1) as f64).collect();
    Dopri5::new()
        .with_rtol(1e-9)
        .with_atol(1e-12)
        .with_sample_times(times)
        .solve(&tape, &Constant(u.to_vec()), 0.0, t_end, x0)
        .unwrap()
}

/// The default scene of a model along a trajectory.
pub fn frames(name: &str, x0: &[f64], u: &[f64], t_end: f64, n: usize) -> Frames {
    let system = model(name);
    let solution = simulate(&system, x0, u, t_end, n);
    let values: Vec<f64> = system.parameters.iter().map(|p| p.value).collect();
    Scene::defaults(&system).unwrap().frames(&values, &solution).unwrap()
}
