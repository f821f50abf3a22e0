//! `cargo xtask bench-sympy`: eom and SymPy's `LagrangesMethod` on the same chains, in
//! the same run: for each size, eom's derivation (model file → `Equations`, in its own
//! process) and `xtask/sympy_chain.py` (the chain written identically in
//! `sympy.physics.mechanics`), each SymPy size given a time limit; then the operation
//! counts of eom's generated `rhs` and of SymPy's `cse()` of the same M and F.
//!
//! ```text
//! cargo xtask bench-sympy [--base cart|wheel] [--angles absolute|relative|both]
//!                         [--method lagrange|kane] [--sizes 1,2,4,8,16,32,64]
//!                         [--timeout SECONDS]
//! ```
//!
//! `--method kane` derives by Kane's method on both sides: `eom_mech::kane` against
//! `KanesMethod`, with the speeds the coordinates' rates.
//!
//! `--spatial [--joint two-axis|spherical|both]` compares the spatial chain of
//! `eom model chain --spatial` (rods hanging from a fixed pivot, joined by two-axis or
//! spherical joints) by Kane's method, eom's against `KanesMethod`; the sizes default to
//! 1, 2, 4, 8, 16.
//!
//! `--robot` compares the two-wheeled robot of `models/two_wheeled_robot.toml` (two wheels
//! rolling on a plane, three velocity constraints, dependent speeds) by Kane's method:
//! eom's model file → `Equations` → generated module against `xtask/sympy_robot.py`'s
//! `KanesMethod` with `u_dependent` and `velocity_constraints`, in the same run.
//!
//! `--angles both` (the default) runs the chain in absolute angles and in relative joint
//! angles (`q_i`, the absolute angles as the sums `q_1 + … + q_i`, on both sides) at each
//! size in turn and prints them side by side; a convention whose SymPy run timed out is
//! not run at larger sizes.
//!
//! Both times are the fastest of several runs: eom's of up to 1000 in its process (within
//! its budget; `eom_bench::DERIVE_RUNS`), SymPy's of three fresh processes where one takes
//! under 10 s (one otherwise).
//!
//! Needs `python3` with SymPy (`pip install sympy`); says so and fails without it.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use serde_json::Value;

use crate::bench::{BenchArgs, build_bench, derive_time, machine, measure, num, secs};

/// What SymPy did for one size.
enum Outcome {
    /// Derived in `derive_s`; `cse_ops` when the count finished too.
    Done { derive_s: f64, cse_ops: Option<u64> },
    /// No result within the time limit.
    TimedOut,
    /// The script failed.
    Failed(String),
}

/// Fails with what to install when `python3 -c "import sympy"` does not work.
fn check_sympy() -> Result<String> {
    let out =
        Command::new("python3").args(["-c", "import sympy; print(sympy.__version__)"]).output();
    match out {
        Ok(o) if o.status.success() => Ok(String::from_utf8_lossy(&o.stdout).trim().to_string()),
        Ok(o) => bail!(
            "SymPy is not installed for python3 ({}).\nInstall it with `pip install sympy` and run `cargo xtask bench-sympy` again.",
            String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("import failed").trim()
        ),
        Err(e) => bail!(
            "python3 is not available ({e}).\nInstall Python 3 and SymPy (`pip install sympy`) and run `cargo xtask bench-sympy` again."
        ),
    }
}

/// Runs the SymPy script for one size: the derivation within `limit`, then the `cse()`
/// count within `limit` more. The child is killed (by its id) when it overruns.
fn sympy(
    script: &Path,
    links: usize,
    base: &str,
    angles: &str,
    method: &str,
    limit: Duration,
) -> Result<Outcome> {
    let mut child = Command::new("python3")
        .arg(script)
        .args([links.to_string(), base.to_string(), angles.to_string(), method.to_string()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .context("starting python3")?;
    let stdout = child.stdout.take().context("the script's stdout")?;
    let (tx, rx) = mpsc::channel::<String>();
    let reader = std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let next = |deadline: Instant| -> Option<Value> {
        let left = deadline.saturating_duration_since(Instant::now());
        let line = rx.recv_timeout(left).ok()?;
        serde_json::from_str(&line).ok()
    };
    let outcome = match next(Instant::now() + limit) {
        None => {
            let _ = child.kill();
            let status = child.wait()?;
            if status.success() || status.code().is_none() {
                Outcome::TimedOut
            } else {
                let mut err = String::new();
                if let Some(mut e) = child.stderr.take() {
                    let _ = std::io::Read::read_to_string(&mut e, &mut err);
                }
                Outcome::Failed(err.lines().last().unwrap_or("failed").to_string())
            }
        }
        Some(first) => {
            let derive_s = num(&first, "derive_s");
            let cse_ops = next(Instant::now() + limit).and_then(|v| v["cse_ops"].as_u64());
            let _ = child.kill();
            let _ = child.wait();
            Outcome::Done { derive_s, cse_ops }
        }
    };
    let _ = reader.join();
    Ok(outcome)
}

/// SymPy runs that finish within this are repeated (see [`fastest_sympy`]).
const REPEAT_BELOW_S: f64 = 10.0;

/// How many SymPy processes a size that finishes quickly gets.
const SYMPY_RUNS: usize = 3;

/// A SymPy run ([`sympy`]), repeated in fresh processes where it finishes within
/// [`REPEAT_BELOW_S`] ([`SYMPY_RUNS`] in all) and the fastest derivation kept: eom's time
/// is the fastest of its runs too, and one short Python run on a shared machine varies by
/// half (60 to 130 ms for the one-link spatial chain in one day).
fn fastest_sympy(run: impl Fn() -> Result<Outcome>) -> Result<Outcome> {
    let first = run()?;
    let Outcome::Done { derive_s, cse_ops } = first else { return Ok(first) };
    let mut best = derive_s;
    if best < REPEAT_BELOW_S {
        for _ in 1..SYMPY_RUNS {
            if let Outcome::Done { derive_s, .. } = run()? {
                best = best.min(derive_s);
            }
        }
    }
    Ok(Outcome::Done { derive_s: best, cse_ops })
}

/// One size in one convention, as table cells: eom's derive time, SymPy's, their ratio,
/// eom's rhs operations, SymPy's count after `cse()`, and their ratio.
struct Cells {
    eom: String,
    sympy: String,
    ratio: String,
    eom_ops: String,
    sympy_ops: String,
    op_ratio: String,
}

fn cells(n: usize, ours: &Value, theirs: &Outcome, gave_up: Option<usize>, limit: f64) -> Cells {
    // Wall clock on both sides: SymPy's time is its process's wall clock too.
    let derive = derive_time(ours).0;
    let ops = ours["rhs_ops"]["total"].as_u64().unwrap_or(0);
    let none = || "—".to_string();
    let (sympy, ratio, sympy_ops, op_ratio) = match theirs {
        Outcome::Done { derive_s, cse_ops } => (
            secs(*derive_s),
            format!("{:.0}×", derive_s / derive),
            cse_ops.map_or_else(none, |c| c.to_string()),
            cse_ops.map_or_else(none, |c| format!("{:.2}", ops as f64 / c as f64)),
        ),
        Outcome::TimedOut => match gave_up {
            Some(first) if first < n => {
                (format!("not run (n = {first} timed out)"), none(), none(), none())
            }
            _ => (format!("> {limit} s"), none(), none(), none()),
        },
        Outcome::Failed(e) => (format!("failed: {e}"), none(), none(), none()),
    };
    Cells { eom: secs(derive), sympy, ratio, eom_ops: ops.to_string(), sympy_ops, op_ratio }
}

/// `cargo xtask bench-sympy --robot`: eom's load + derive + codegen of the two-wheeled
/// robot, the fastest of its runs, against SymPy's derivation, the fastest of three
/// processes, with the ratio.
fn robot(root: &Path, version: &str) -> Result<()> {
    let bin = build_bench(root)?;
    let model = root.join("models/two_wheeled_robot.toml");
    let out = Command::new(&bin)
        .args(["file", &model.to_string_lossy(), "--method", "kane", "--budget", "2"])
        .output()
        .context("running eom-bench file")?;
    if !out.status.success() {
        bail!("eom-bench file: {}", String::from_utf8_lossy(&out.stderr).trim());
    }
    let ours: Value = serde_json::from_slice(&out.stdout)?;
    let stage = |k: &str| num(&ours[k], "wall");
    let (load, derive, codegen) = (stage("load"), stage("derive"), stage("codegen"));
    let script = root.join("xtask/sympy_robot.py");
    let mut best = f64::INFINITY;
    let mut cse_ops = None;
    for _ in 0..SYMPY_RUNS {
        let o = Command::new("python3").arg(&script).output().context("running python3")?;
        if !o.status.success() {
            bail!("xtask/sympy_robot.py failed: {}", String::from_utf8_lossy(&o.stderr).trim());
        }
        for line in String::from_utf8_lossy(&o.stdout).lines() {
            let v: Value = serde_json::from_str(line)?;
            if let Some(d) = v["derive_s"].as_f64() {
                best = best.min(d);
            }
            if let Some(c) = v["cse_ops"].as_u64() {
                cse_ops = Some(c);
            }
        }
    }
    println!("{}", machine());
    println!("SymPy {version}; eom: the fastest of its runs in one process, SymPy: of three\n");
    println!(
        "| two-wheeled robot | eom load + derive | eom codegen | eom total | SymPy KanesMethod | ratio (derive) | ratio (total) |"
    );
    println!("|---|---|---|---|---|---|---|");
    println!(
        "| 6 coordinates, 3 velocity constraints | {} | {} | {} | {} | {:.0}× | {:.0}× |",
        secs(load + derive),
        secs(codegen),
        secs(load + derive + codegen),
        secs(best),
        best / (load + derive),
        best / (load + derive + codegen)
    );
    println!(
        "\nrhs operations: eom {} (M, F, A, g; the solves not counted), SymPy cse() of its 6×6 M and F {}",
        ours["rhs_ops"]["total"],
        cse_ops.map_or("—".to_string(), |c| c.to_string())
    );
    Ok(())
}

/// `cargo xtask bench-sympy`.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    let version = check_sympy()?;
    if args.iter().any(|a| a == "--robot") {
        return robot(root, &version);
    }
    let bench = BenchArgs::parse(args)?;
    let limit = match args.iter().position(|a| a == "--timeout") {
        Some(k) => args.get(k + 1).context("--timeout SECONDS")?.parse::<f64>()?,
        None => 120.0,
    };
    let limit = Duration::from_secs_f64(limit);
    let script = root.join("xtask/sympy_chain.py");
    let bin = build_bench(root)?;
    let header = machine();
    // rows[size] = (n, [(eom, SymPy) per convention]); gave_up[convention] = the first size
    // at which SymPy timed out.
    let mut rows: Vec<(usize, Vec<(Value, Outcome)>)> = Vec::new();
    let mut gave_up: Vec<Option<usize>> = vec![None; bench.angles.len()];
    for &n in &bench.sizes {
        let mut row = Vec::new();
        for angles in &bench.angles {
            eprintln!("n = {n}, {angles} {}: eom…", bench.convention());
            row.push(measure(&bin, n, angles, &bench)?);
        }
        let mut outcomes = Vec::new();
        for (c, angles) in bench.angles.iter().enumerate() {
            let theirs = match gave_up[c] {
                Some(_) => Outcome::TimedOut,
                None => {
                    let (what, limit_s) = (bench.convention(), limit.as_secs_f64());
                    eprintln!("n = {n}, {angles} {what}: SymPy (limit {limit_s} s)…");
                    let (base, method) = (&bench.base, &bench.method);
                    fastest_sympy(|| sympy(&script, n, base, angles, method, limit))?
                }
            };
            if matches!(theirs, Outcome::TimedOut) && gave_up[c].is_none() {
                gave_up[c] = Some(n);
            }
            outcomes.push(theirs);
        }
        rows.push((n, row.into_iter().zip(outcomes).collect()));
    }
    let command = if bench.spatial {
        format!("--spatial --joint {}", if bench.both() { "both" } else { bench.angles[0] })
    } else {
        format!("--base {} --angles {}", bench.base, bench.angles_name())
    };
    println!(
        "`cargo xtask bench-sympy {command} --method {}` — {header}; SymPy {version}, limit {} s per size; the fastest of {SYMPY_RUNS} SymPy processes where one takes under {REPEAT_BELOW_S} s, and of eom's runs in one process.\n",
        bench.method,
        limit.as_secs_f64()
    );
    // Both sides by the same method: eom's `lagrange` against `LagrangesMethod`, its
    // `kane` against `KanesMethod`.
    let theirs = if bench.method == "kane" { "KanesMethod" } else { "LagrangesMethod" };
    let ours = if bench.method == "kane" { "derive by Kane" } else { "derive" };
    let limit = limit.as_secs_f64();
    let table: Vec<(usize, Vec<Cells>)> = rows
        .iter()
        .map(|(n, per)| {
            let cells = per
                .iter()
                .zip(&gave_up)
                .map(|((ours, theirs), gave_up)| cells(*n, ours, theirs, *gave_up, limit))
                .collect();
            (*n, cells)
        })
        .collect();
    if !bench.both() {
        println!(
            "| links | eom: {ours} (file → Equations) | SymPy: {theirs} | SymPy / eom | eom: rhs ops after CSE | SymPy: count_ops after cse() | eom / SymPy |"
        );
        println!("|---:|---:|---:|---:|---:|---:|---:|");
        for (n, cells) in &table {
            let c = &cells[0];
            println!(
                "| {n} | {} | {} | {} | {} | {} | {} |",
                c.eom, c.sympy, c.ratio, c.eom_ops, c.sympy_ops, c.op_ratio
            );
        }
        return Ok(());
    }
    let (a, r) = (bench.angles[0], bench.angles[1]);
    println!(
        "| links | eom: {ours}, {a} | eom: {ours}, {r} | SymPy: {theirs}, {a} | SymPy: {theirs}, {r} | SymPy / eom, {a} | SymPy / eom, {r} |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for (n, c) in &table {
        println!(
            "| {n} | {} | {} | {} | {} | {} | {} |",
            c[0].eom, c[1].eom, c[0].sympy, c[1].sympy, c[0].ratio, c[1].ratio
        );
    }
    println!();
    println!(
        "| links | eom: rhs ops after CSE, {a} | eom: rhs ops after CSE, {r} | SymPy: count_ops after cse(), {a} | SymPy: count_ops after cse(), {r} | eom / SymPy, {a} | eom / SymPy, {r} |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for (n, c) in &table {
        println!(
            "| {n} | {} | {} | {} | {} | {} | {} |",
            c[0].eom_ops,
            c[1].eom_ops,
            c[0].sympy_ops,
            c[1].sympy_ops,
            c[0].op_ratio,
            c[1].op_ratio
        );
    }
    Ok(())
}
