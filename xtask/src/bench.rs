//! `cargo xtask bench`: how eom scales on the n-link chains of `eom model chain`, one
//! process per size (`eom-bench one`, release build) so that each peak memory is its own,
//! printed as a Markdown table with the fitted growth exponent and the machine.
//!
//! ```text
//! cargo xtask bench [--base cart|wheel] [--sizes 1,2,4,8,16,32,64] [--budget SECONDS] [--jacobians]
//! ```
//!
//! Times are wall clock and CPU time of the measuring thread (on a shared machine other
//! processes take turns on the cores; the CPU time does not count their turns).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde_json::Value;

/// The sizes of the table.
pub const SIZES: [usize; 7] = [1, 2, 4, 8, 16, 32, 64];

/// Options shared by `bench` and `bench-sympy`.
#[derive(Debug, Clone)]
pub struct BenchArgs {
    /// `cart` or `wheel`.
    pub base: String,
    /// Chain sizes.
    pub sizes: Vec<usize>,
    /// Seconds each stage is repeated for (the fastest run counts).
    pub budget: f64,
    /// Also time code generation with the Jacobians.
    pub jacobians: bool,
}

impl BenchArgs {
    /// Parses `--base`, `--sizes`, `--budget` from `args`.
    pub fn parse(args: &[String]) -> Result<BenchArgs> {
        let value = |flag: &str| -> Option<&String> {
            args.iter().position(|a| a == flag).and_then(|k| args.get(k + 1))
        };
        let base = value("--base").cloned().unwrap_or_else(|| "cart".into());
        if base != "cart" && base != "wheel" {
            bail!("--base is `cart` or `wheel`, not `{base}`");
        }
        let sizes = match value("--sizes") {
            Some(list) => list
                .split(',')
                .map(|s| s.trim().parse::<usize>().with_context(|| format!("--sizes: `{s}`")))
                .collect::<Result<Vec<_>>>()?,
            None => SIZES.to_vec(),
        };
        if sizes.is_empty() || sizes.contains(&0) {
            bail!("--sizes lists chain lengths of at least 1, e.g. `--sizes 1,2,4`");
        }
        let budget = match value("--budget") {
            Some(b) => b.parse::<f64>().context("--budget SECONDS")?,
            None => 1.0,
        };
        Ok(BenchArgs { base, sizes, budget, jacobians: args.iter().any(|a| a == "--jacobians") })
    }
}

/// Builds `eom-bench` in release mode and returns its path.
pub fn build_bench(root: &Path) -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("building eom-bench (release)…");
    let status = Command::new(cargo)
        .args(["build", "--release", "--quiet", "-p", "eom-bench", "--bin", "eom-bench"])
        .current_dir(root)
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release -p eom-bench failed");
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    Ok(target.join("release").join("eom-bench"))
}

/// One size measured by `eom-bench one` in its own process.
pub fn measure(bin: &Path, links: usize, args: &BenchArgs) -> Result<Value> {
    let mut cmd = Command::new(bin);
    cmd.args(["one", &links.to_string(), &args.base, "--budget", &args.budget.to_string()]);
    if args.jacobians {
        cmd.arg("--jacobians");
    }
    let out = cmd.output().with_context(|| format!("running {}", bin.display()))?;
    if !out.status.success() {
        bail!("eom-bench one {links}: {}", String::from_utf8_lossy(&out.stderr).trim());
    }
    let line = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(line.trim())
        .with_context(|| format!("eom-bench one {links} printed `{line}`"))
}

/// A field of a measurement as a number.
pub fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or(f64::NAN)
}

/// Wall-clock and CPU seconds of a stage, `(wall, cpu)`.
pub fn timing(v: &Value, stage: &str) -> (f64, f64) {
    (num(&v[stage], "wall"), num(&v[stage], "cpu"))
}

/// Model file → `Equations` (loading and deriving), `(wall, cpu)`.
pub fn derive_time(v: &Value) -> (f64, f64) {
    let (lw, lc) = timing(v, "load");
    let (dw, dc) = timing(v, "lagrange");
    (lw + dw, lc + dc)
}

/// `wall / cpu` as text.
fn both(t: (f64, f64)) -> String {
    format!("{} / {}", secs(t.0), secs(t.1))
}

/// Seconds as text with a sensible unit.
pub fn secs(s: f64) -> String {
    if !s.is_finite() {
        "—".into()
    } else if s < 1e-3 {
        format!("{:.0} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.1} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

/// Nanoseconds as text.
fn nanos(ns: Option<f64>) -> String {
    match ns {
        None => "—".into(),
        Some(ns) if ns < 1e3 => format!("{ns:.0} ns"),
        Some(ns) if ns < 1e6 => format!("{:.1} µs", ns / 1e3),
        Some(ns) => format!("{:.2} ms", ns / 1e6),
    }
}

/// The least-squares slope of `ln y` against `ln x`: `p` in `y ≈ c xᵖ`.
pub fn exponent(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let k = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The machine, the date and the load, for the header of a results table.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let nproc = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "?".into());
    format!("{nproc} × {cpu}, load average {load} at the start, {}", today())
}

/// Today's date (UTC), `YYYY-MM-DD`.
fn today() -> String {
    let days = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400) as i64;
    // Days since 1970-01-01 to a civil date (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// `cargo xtask bench`.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    let args = BenchArgs::parse(args)?;
    let bin = build_bench(root)?;
    let header = machine();
    let mut rows = Vec::new();
    for &n in &args.sizes {
        eprintln!("n = {n}…");
        rows.push(measure(&bin, n, &args)?);
    }
    println!(
        "`cargo xtask bench --base {}{}` — {header}; times are wall clock / CPU, the fastest of repeated runs within {} s per stage, each size in its own process.\n",
        args.base,
        if args.jacobians { " --jacobians" } else { "" },
        args.budget
    );
    let jac = if args.jacobians { " codegen with Jacobians |" } else { "" };
    println!(
        "| links | dof | derive (file → Equations) | codegen |{jac} derive + codegen | rhs ops after CSE | rhs, tape | rhs, compiled | peak memory |"
    );
    println!(
        "|---:|---:|---:|---:|{}---:|---:|---:|---:|---:|",
        if args.jacobians { "---:|" } else { "" }
    );
    let (mut fit, mut fit_wall, mut fit_derive, mut fit_codegen) = (vec![], vec![], vec![], vec![]);
    for v in &rows {
        let n = num(v, "links");
        let derive = derive_time(v);
        let codegen = timing(v, "codegen");
        let total = (derive.0 + codegen.0, derive.1 + codegen.1);
        if n >= 8.0 {
            fit.push((n, total.1));
            fit_wall.push((n, total.0));
            fit_derive.push((n, derive.1));
            fit_codegen.push((n, codegen.1));
        }
        let jac = if args.jacobians {
            format!(" {} |", both(timing(v, "codegen_jacobians")))
        } else {
            String::new()
        };
        println!(
            "| {} | {} | {} | {} |{jac} {} | {} | {} | {} | {:.0} MB |",
            n,
            num(v, "dof"),
            both(derive),
            both(codegen),
            both(total),
            v["rhs_ops"]["total"],
            nanos(v["tape_rhs_ns"].as_f64()),
            nanos(v["compiled_rhs_ns"].as_f64()),
            num(v, "peak_kib") / 1024.0,
        );
    }
    let show = |p: Option<f64>| p.map_or("—".into(), |p| format!("{p:.2}"));
    println!(
        "\nFitted growth exponent over n ≥ 8 (time ∝ nᵖ, least squares in log–log): derive + codegen p = {} (CPU; wall clock {}), derive p = {}, codegen p = {}.",
        show(exponent(&fit)),
        show(exponent(&fit_wall)),
        show(exponent(&fit_derive)),
        show(exponent(&fit_codegen))
    );
    Ok(())
}
