//! `eom-bench`: one chain measured in a process of its own, so that its peak memory is its
//! own. `cargo xtask bench` runs it once per size and prints the table.
//!
//! ```text
//! eom-bench one LINKS [cart|wheel] [--angles absolute|relative] [--budget SECONDS] [--jacobians]
//! eom-bench model LINKS [cart|wheel] [--angles absolute|relative]   # the model file
//! eom-bench one|model LINKS --spatial [--joint two-axis|spherical] [--method kane|lagrange]
//! eom-bench step RTOL                                                # seconds per solve
//! eom-bench file PATH [--method kane|lagrange] [--budget SECONDS]      # a model file
//! ```
//!
//! `file` times a model file (loading, deriving, generating without Jacobians) and prints
//! one JSON line: what `cargo xtask bench-sympy --robot` puts next to SymPy's.
//!
//! `one` prints one JSON line. `--angles` says how the chain's links are measured: each
//! from the upward vertical (`absolute`, the default) or from the link below it
//! (`relative`), as `eom model chain --angles` writes the model file.
//!
//! `step` is the paper's 2 s step response of wheel_rod (T = 1 N m from rest) by the
//! checked-in generated code and DOPRI5 at `rtol` (`atol = rtol/100`), the best of five
//! batches: what `cargo xtask bench-scipy` puts next to SciPy's `solve_ivp`.

use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use eom_mech::chain::{Angles, Base};

/// The allocator of the `eom` binary, so that the figures are the product's (ARCHITECTURE.md,
/// "mimalloc in the binaries").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("step") {
        let rtol: f64 = args.get(1).context("usage: eom-bench step RTOL")?.parse()?;
        println!("{:e}", eom_bench::step_response_seconds(rtol)?);
        return Ok(());
    }
    if args.first().map(String::as_str) == Some("file") {
        let path = args.get(1).context("usage: eom-bench file PATH [--method kane|lagrange]")?;
        let kane = !args.windows(2).any(|w| w[0] == "--method" && w[1] == "lagrange");
        let budget = match args.iter().position(|a| a == "--budget") {
            Some(k) => args.get(k + 1).context("--budget SECONDS")?.parse::<f64>()?,
            None => 1.0,
        };
        let method = if kane { eom_mech::Method::Kane } else { eom_mech::Method::Lagrange };
        println!("{}", eom_bench::measure_file(path, method, Duration::from_secs_f64(budget))?);
        return Ok(());
    }
    let links: usize = args
        .get(1)
        .context(
            "usage: eom-bench one|model LINKS [cart|wheel] [--angles absolute|relative] [--method lagrange|kane] [--budget S] [--jacobians]",
        )?
        .parse()
        .context("LINKS is a number")?;
    let base = match args.get(2).filter(|a| !a.starts_with("--")) {
        Some(b) => Base::from_name(b).with_context(|| format!("unknown base `{b}`"))?,
        None => Base::Cart,
    };
    let budget = match args.iter().position(|a| a == "--budget") {
        Some(k) => args.get(k + 1).context("--budget SECONDS")?.parse::<f64>()?,
        None => 1.0,
    };
    let angles = match args.iter().position(|a| a == "--angles") {
        Some(k) => {
            let name = args.get(k + 1).context("--angles absolute|relative")?;
            Angles::from_name(name)
                .with_context(|| format!("--angles is `absolute` or `relative`, not `{name}`"))?
        }
        None => Angles::Absolute,
    };
    let jacobians = args.iter().any(|a| a == "--jacobians");
    let method = match args.iter().position(|a| a == "--method") {
        Some(k) => match args.get(k + 1).map(String::as_str) {
            Some("lagrange") => eom_mech::Method::Lagrange,
            Some("kane") => eom_mech::Method::Kane,
            other => bail!("--method is `lagrange` or `kane`, not `{}`", other.unwrap_or("")),
        },
        None => eom_mech::Method::Lagrange,
    };
    if args.iter().any(|a| a == "--spatial") {
        let joint = match args.iter().position(|a| a == "--joint") {
            Some(k) => {
                let name = args.get(k + 1).context("--joint two-axis|spherical")?;
                eom_model::SpatialJoint::parse(name).with_context(|| {
                    format!("--joint is `two-axis` or `spherical`, not `{name}`")
                })?
            }
            None => eom_model::SpatialJoint::TwoAxis,
        };
        let method =
            if args.iter().any(|a| a == "--method") { method } else { eom_mech::Method::Kane };
        match args[0].as_str() {
            "one" => {
                let budget = Duration::from_secs_f64(budget);
                let m = eom_bench::spatial::measure(links, joint, budget, jacobians, method)?;
                println!("{m}");
            }
            "model" => print!("{}", eom_model::spatial_chain_file(links, joint)),
            other => bail!("unknown command `{other}`"),
        }
        return Ok(());
    }
    match args[0].as_str() {
        "one" => {
            let mut m = eom_bench::measure_by(
                links,
                base,
                angles,
                Duration::from_secs_f64(budget),
                jacobians,
                method,
            )?;
            m.peak_kib = eom_bench::peak_kib();
            println!("{}", eom_bench::to_json(&m));
        }
        "model" => print!("{}", eom_bench::model_file_in(links, base, angles)?),
        other => bail!("unknown command `{other}`"),
    }
    Ok(())
}
