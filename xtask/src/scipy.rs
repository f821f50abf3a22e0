//! `cargo xtask bench-scipy`: the 2 s step response of wheel_rod (T = 1 N m from rest) by
//! eom's generated code with its Dormand–Prince 5(4) (`eom-bench step`, release build), and
//! by SciPy's `solve_ivp` (RK45, the same method) on a SymPy-lambdified eq. (15)
//! (`xtask/scipy_step.py`), measured in the same run, with the ratio.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::bench::{build_bench, machine};

/// Seconds per solve by eom at `rtol`, from `eom-bench step`.
fn eom_seconds(bin: &Path, rtol: f64) -> Result<f64> {
    let out = Command::new(bin)
        .args(["step", &rtol.to_string()])
        .output()
        .with_context(|| format!("running {}", bin.display()))?;
    if !out.status.success() {
        bail!("eom-bench step {rtol}: {}", String::from_utf8_lossy(&out.stderr).trim());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    text.trim().parse().with_context(|| format!("eom-bench step printed `{text}`"))
}

pub fn run(root: &Path) -> Result<()> {
    let bin = build_bench(root)?;
    let header = machine();
    let script = root.join("xtask/scipy_step.py");
    let out = Command::new("python3")
        .arg(&script)
        .output()
        .context("running python3 (install Python 3, then `pip install scipy sympy numpy`)")?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let what = err.lines().last().unwrap_or("failed").trim();
        if out.status.code() == Some(3) {
            bail!(
                "SciPy, SymPy and NumPy are needed ({what}): install them with `pip install scipy sympy numpy`"
            );
        }
        bail!("xtask/scipy_step.py failed: {what}");
    }
    let text = String::from_utf8_lossy(&out.stdout);
    println!("`cargo xtask bench-scipy` — {header}.\n");
    println!(
        "| rtol | eom (generated, DOPRI5) | SciPy solve_ivp (RK45, lambdified) | SciPy / eom |"
    );
    println!("|---|---|---|---|");
    for line in text.lines() {
        let mut parts = line.split_whitespace();
        let (Some(rtol), Some(secs)) = (parts.next(), parts.next()) else { continue };
        let (rtol, scipy): (f64, f64) = (rtol.parse()?, secs.parse()?);
        let ours = eom_seconds(&bin, rtol)?;
        println!(
            "| {rtol:e} | {:.1} µs | {:.3} ms | {:.0}× |",
            ours * 1e6,
            scipy * 1e3,
            scipy / ours
        );
    }
    Ok(())
}
