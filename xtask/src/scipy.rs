//! `cargo xtask bench-scipy`: the 2 s step response of wheel_rod (T = 1 N m from rest) by
//! eom's generated code with its Dormand–Prince 5(4), and by SciPy's `solve_ivp` (RK45, the
//! same method) on a SymPy-lambdified eq. (15), measured in the same run, with the ratio.

use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use eom_models::wheel_rod::WheelRod;
use eom_sim::{Constant, Dopri5};

/// Seconds per solve, the best of five batches.
fn eom_seconds(rtol: f64) -> Result<f64> {
    let model = WheelRod::default();
    let input = Constant(vec![1.0]);
    let solver = Dopri5::new().with_rtol(rtol).with_atol(rtol * 1e-2);
    let reps = 200;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(solver.solve(
                &model,
                &input,
                0.0,
                2.0,
                std::hint::black_box(&[0.0; 4]),
            )?);
        }
        best = best.min(start.elapsed().as_secs_f64() / reps as f64);
    }
    Ok(best)
}

pub fn run(root: &std::path::Path) -> Result<()> {
    let script = root.join("xtask/scipy_step.py");
    let out = Command::new("python3").arg(&script).output().context("running python3")?;
    if out.status.code() == Some(3) || !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        bail!(
            "SciPy is needed for this comparison ({}): install it with `pip install scipy sympy numpy`",
            err.trim()
        );
    }
    let text = String::from_utf8_lossy(&out.stdout);
    println!(
        "| rtol | eom (generated, DOPRI5) | SciPy solve_ivp (RK45, lambdified) | SciPy / eom |"
    );
    println!("|---|---|---|---|");
    for line in text.lines() {
        let mut parts = line.split_whitespace();
        let (Some(rtol), Some(secs)) = (parts.next(), parts.next()) else { continue };
        let (rtol, scipy): (f64, f64) = (rtol.parse()?, secs.parse()?);
        let ours = eom_seconds(rtol)?;
        println!(
            "| {rtol:e} | {:.1} µs | {:.3} ms | {:.0}× |",
            ours * 1e6,
            scipy * 1e3,
            scipy / ours
        );
    }
    Ok(())
}
