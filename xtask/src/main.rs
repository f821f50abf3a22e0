//! `cargo xtask …`: the project's automation, in Rust.
//!
//! - `cargo xtask codegen` writes the generated module of every model in `models/` into
//!   the checked-in crate `crates/eom-models`.
//! - `cargo xtask codegen --check` fails when a checked-in file is stale (the same check
//!   runs in `cargo test`, see `crates/eom-models/tests/fresh.rs`).
//! - `cargo xtask bench` prints how eom scales on n-link chains, in absolute and in relative
//!   angles side by side (`bench.rs`).
//! - `cargo xtask bench-sympy` puts SymPy's `LagrangesMethod` next to it (`sympy.rs`).
//! - `cargo xtask bench-scipy` times the paper's step response by eom and by SciPy's
//!   `solve_ivp` side by side (`scipy.rs`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

mod bench;
mod scipy;
mod sympy;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("codegen") => codegen(args.iter().any(|a| a == "--check")),
        Some("bench") => bench::run(&root(), &args[1..]),
        Some("bench-sympy") => sympy::run(&root(), &args[1..]),
        Some("bench-scipy") => scipy::run(&root()),
        _ => {
            eprintln!("usage: cargo xtask codegen [--check]");
            eprintln!(
                "       cargo xtask bench [--base cart|wheel] [--angles absolute|relative|both] [--sizes 1,2,4] [--budget S] [--jacobians]"
            );
            eprintln!(
                "       cargo xtask bench-sympy [--base cart|wheel] [--angles absolute|relative|both] [--sizes 1,2,4] [--timeout S]"
            );
            eprintln!(
                "       cargo xtask bench-sympy --spatial [--joint two-axis|spherical|both] [--sizes 1,2,4] [--timeout S]"
            );
            eprintln!("       cargo xtask bench-scipy");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask/ has a parent").to_path_buf()
}

fn codegen(check: bool) -> Result<()> {
    let root = root();
    let files =
        eom_codegen::checked_in::files_with_stats(&root).context("generating the models")?;
    let mut stale = Vec::new();
    println!("| model | lines | rhs: adds | muls | divs | calls | total |");
    println!("|---|---|---|---|---|---|---|");
    for (path, text, stats) in &files {
        if let Some(s) = stats {
            let o = s.rhs_ops;
            let name = path.file_stem().unwrap_or_default().to_string_lossy();
            println!(
                "| {name} | {} | {} | {} | {} | {} | {} |",
                text.lines().count(),
                o.adds,
                o.muls,
                o.divs,
                o.calls,
                o.total()
            );
        }
    }
    for (path, text, _) in &files {
        let old = std::fs::read_to_string(path).unwrap_or_default();
        if old != *text {
            if check {
                stale.push(path.strip_prefix(&root).unwrap_or(path).display().to_string());
            } else {
                std::fs::write(path, text)
                    .with_context(|| format!("writing {}", path.display()))?;
                println!("wrote {}", path.strip_prefix(&root).unwrap_or(path).display());
            }
        }
    }
    if !stale.is_empty() {
        bail!("stale generated files (run `cargo xtask codegen`): {}", stale.join(", "));
    }
    if check {
        println!("{} generated files are up to date", files.len());
    }
    Ok(())
}
