//! `cargo xtask bench`: how eom scales on the n-link chains of `eom model chain`, one
//! process per size and convention (`eom-bench one`, release build) so that each peak
//! memory is its own, printed as Markdown tables with the fitted growth exponents and the
//! machine.
//!
//! ```text
//! cargo xtask bench [--base cart|wheel] [--angles absolute|relative|both]
//!                   [--sizes 1,2,4,8,16,32,64] [--budget SECONDS] [--jacobians]
//!                   [--method lagrange|kane]
//! ```
//!
//! `--method kane` derives by Kane's method (`eom_mech::kane`) instead of Lagrange's
//! equations; the derive columns then time it.
//!
//! `--angles both` (the default) measures the chain in absolute angles and in relative
//! joint angles at each size in turn, so that the load of a shared machine falls on both
//! alike, and prints them side by side with the ratio relative / absolute of derive +
//! codegen; `--angles absolute` or `relative` prints one convention's table.
//!
//! Times are wall clock and CPU time of the measuring thread (on a shared machine other
//! processes take turns on the cores; the CPU time does not count their turns).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde_json::Value;

/// The sizes of the table.
pub const SIZES: [usize; 7] = [1, 2, 4, 8, 16, 32, 64];

/// The conventions of angles measured, by their names on the command line.
pub const ANGLES: [&str; 2] = ["absolute", "relative"];

/// The joints of a spatial chain (`--spatial --joint`), in the order `both` runs them.
pub const JOINTS: [&str; 2] = ["two-axis", "spherical"];

/// The spatial chain sizes of `bench-sympy --spatial` without `--sizes`.
pub const SPATIAL_SIZES: [usize; 5] = [1, 2, 4, 8, 16];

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
    /// The conventions of angles measured: `absolute`, `relative`, or both in that order.
    pub angles: Vec<&'static str>,
    /// How eom derives: `lagrange` or `kane` (and SymPy, in `bench-sympy`).
    pub method: String,
    /// The spatial chain (`--spatial`): `base` is then `spatial` and `angles` lists the
    /// joints (`two-axis`, `spherical`).
    pub spatial: bool,
}

impl BenchArgs {
    /// `--angles both` (or no `--angles`).
    pub fn both(&self) -> bool {
        self.angles.len() > 1
    }

    /// What the conventions are: `angles`, or `joints` of a spatial chain.
    pub fn convention(&self) -> &'static str {
        if self.spatial { "joints" } else { "angles" }
    }

    /// What `--angles` was, as the command line says it.
    pub fn angles_name(&self) -> &'static str {
        if self.both() { "both" } else { self.angles[0] }
    }

    /// Parses `--base`, `--angles`, `--sizes`, `--budget`, `--jacobians`, `--method` from
    /// `args`.
    pub fn parse(args: &[String]) -> Result<BenchArgs> {
        let value = |flag: &str| -> Option<&String> {
            args.iter().position(|a| a == flag).and_then(|k| args.get(k + 1))
        };
        let spatial = args.iter().any(|a| a == "--spatial");
        if spatial {
            if value("--base").is_some() || value("--angles").is_some() {
                bail!(
                    "--spatial chains hang from a fixed pivot: they take --joint, not --base or --angles"
                );
            }
            let angles = match value("--joint").map(String::as_str) {
                None | Some("both") => JOINTS.to_vec(),
                Some("two-axis") => vec![JOINTS[0]],
                Some("spherical") => vec![JOINTS[1]],
                Some(other) => {
                    bail!("--joint is `two-axis`, `spherical` or `both`, not `{other}`")
                }
            };
            let method = value("--method").cloned().unwrap_or_else(|| "kane".into());
            if method != "kane" {
                bail!(
                    "a spatial chain is compared by Kane's method (`--method kane`), not `{method}`"
                );
            }
            // The flags the chains share (sizes, budget, Jacobians), read as a planar chain's.
            let mut shared: Vec<String> = Vec::new();
            let mut rest = args.iter();
            while let Some(a) = rest.next() {
                match a.as_str() {
                    "--spatial" => {}
                    "--joint" => {
                        rest.next();
                    }
                    _ => shared.push(a.clone()),
                }
            }
            let mut parsed = BenchArgs::parse(&shared)?;
            if value("--sizes").is_none() {
                parsed.sizes = SPATIAL_SIZES.to_vec();
            }
            return Ok(BenchArgs { base: "spatial".into(), angles, method, spatial, ..parsed });
        }
        if value("--joint").is_some() {
            bail!("--joint is for --spatial chains");
        }
        let base = value("--base").cloned().unwrap_or_else(|| "cart".into());
        if base != "cart" && base != "wheel" {
            bail!("--base is `cart` or `wheel`, not `{base}`");
        }
        let angles = match value("--angles").map(String::as_str) {
            None | Some("both") => ANGLES.to_vec(),
            Some("absolute") => vec![ANGLES[0]],
            Some("relative") => vec![ANGLES[1]],
            Some(other) => bail!("--angles is `absolute`, `relative` or `both`, not `{other}`"),
        };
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
        let method = value("--method").cloned().unwrap_or_else(|| "lagrange".into());
        if method != "lagrange" && method != "kane" {
            bail!("--method is `lagrange` or `kane`, not `{method}`");
        }
        Ok(BenchArgs {
            method,
            base,
            sizes,
            budget,
            jacobians: args.iter().any(|a| a == "--jacobians"),
            angles,
            spatial: false,
        })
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

/// One size in one convention of angles measured by `eom-bench one` in its own process.
pub fn measure(bin: &Path, links: usize, angles: &str, args: &BenchArgs) -> Result<Value> {
    let mut cmd = Command::new(bin);
    if args.spatial {
        cmd.args(["one", &links.to_string(), "--spatial", "--joint", angles]);
    } else {
        cmd.args(["one", &links.to_string(), &args.base, "--angles", angles]);
    }
    cmd.args(["--budget", &args.budget.to_string(), "--method", &args.method]);
    if args.jacobians {
        cmd.arg("--jacobians");
    }
    let out = cmd.output().with_context(|| format!("running {}", bin.display()))?;
    if !out.status.success() {
        bail!(
            "eom-bench one {links} --angles {angles}: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let line = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(line.trim())
        .with_context(|| format!("eom-bench one {links} --angles {angles} printed `{line}`"))
}

/// Every size in every convention of `args`, measured in turn: at each size the
/// conventions one after the other (so that a slow spell of a shared machine falls on
/// both), `rows[size][convention]`.
pub fn measure_all(bin: &Path, args: &BenchArgs) -> Result<Vec<Vec<Value>>> {
    let mut rows = Vec::new();
    for &n in &args.sizes {
        let mut row = Vec::new();
        for angles in &args.angles {
            eprintln!("n = {n}, {angles} angles…");
            row.push(measure(bin, n, angles, args)?);
        }
        rows.push(row);
    }
    Ok(rows)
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
    let (dw, dc) = timing(v, "derive");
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

/// Model file → `Equations` → module (without the Jacobians), `(wall, cpu)`.
pub fn derive_codegen_time(v: &Value) -> (f64, f64) {
    let derive = derive_time(v);
    let codegen = timing(v, "codegen");
    (derive.0 + codegen.0, derive.1 + codegen.1)
}

/// Peak memory as text.
fn megabytes(v: &Value) -> String {
    format!("{:.0} MB", num(v, "peak_kib") / 1024.0)
}

/// `cargo xtask bench`.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    if args.iter().any(|a| a == "--spatial") {
        bail!(
            "`cargo xtask bench` measures the planar chains; the spatial chain is measured side by side with SymPy by `cargo xtask bench-sympy --spatial`"
        );
    }
    let args = BenchArgs::parse(args)?;
    let bin = build_bench(root)?;
    let header = machine();
    let rows = measure_all(&bin, &args)?;
    println!(
        "`cargo xtask bench --base {} --angles {}{}` — {header}; times are wall clock / CPU, the fastest of repeated runs within {} s per stage, each size and convention in its own process.\n",
        args.base,
        args.angles_name(),
        if args.jacobians { " --jacobians" } else { "" },
        args.budget
    );
    if args.both() {
        side_by_side(&args, &rows);
    } else {
        one_convention(&args, rows.iter().map(|r| &r[0]));
    }
    println!("\n{}", forms(&args, &rows));
    Ok(())
}

/// The fitted exponents of one convention's rows (over n ≥ 8), as a sentence's middle:
/// `derive + codegen p = … (CPU; wall clock …), derive p = …, codegen p = …`.
fn exponents<'a>(rows: impl Iterator<Item = &'a Value>) -> String {
    let (mut fit, mut fit_wall, mut fit_derive, mut fit_codegen) = (vec![], vec![], vec![], vec![]);
    for v in rows {
        let n = num(v, "links");
        if n >= 8.0 {
            let total = derive_codegen_time(v);
            fit.push((n, total.1));
            fit_wall.push((n, total.0));
            fit_derive.push((n, derive_time(v).1));
            fit_codegen.push((n, timing(v, "codegen").1));
        }
    }
    let show = |p: Option<f64>| p.map_or("—".into(), |p| format!("{p:.2}"));
    format!(
        "derive + codegen p = {} (CPU; wall clock {}), derive p = {}, codegen p = {}",
        show(exponent(&fit)),
        show(exponent(&fit_wall)),
        show(exponent(&fit_derive)),
        show(exponent(&fit_codegen))
    )
}

/// One convention's table, as it has always been printed.
fn one_convention<'a>(args: &BenchArgs, rows: impl Iterator<Item = &'a Value> + Clone) {
    let jac = if args.jacobians { " codegen with Jacobians |" } else { "" };
    println!(
        "| links | dof | derive (file → Equations) | codegen |{jac} derive + codegen | rhs ops after CSE | rhs, tape | rhs, compiled | peak memory |"
    );
    println!(
        "|---:|---:|---:|---:|{}---:|---:|---:|---:|---:|",
        if args.jacobians { "---:|" } else { "" }
    );
    for v in rows.clone() {
        let jac = if args.jacobians {
            format!(" {} |", both(timing(v, "codegen_jacobians")))
        } else {
            String::new()
        };
        println!(
            "| {} | {} | {} | {} |{jac} {} | {} | {} | {} | {} |",
            num(v, "links"),
            num(v, "dof"),
            both(derive_time(v)),
            both(timing(v, "codegen")),
            both(derive_codegen_time(v)),
            v["rhs_ops"]["total"],
            nanos(v["tape_rhs_ns"].as_f64()),
            nanos(v["compiled_rhs_ns"].as_f64()),
            megabytes(v),
        );
    }
    println!(
        "\nFitted growth exponent over n ≥ 8 (time ∝ nᵖ, least squares in log–log): {}.",
        exponents(rows)
    );
}

/// Which sizes of each convention `eom_mech::lagrange` took on to the canonical form (it
/// does where the working form's M and F multiply out to at most 500 terms, deriving a
/// second time), as a sentence.
fn forms(args: &BenchArgs, rows: &[Vec<Value>]) -> String {
    let parts: Vec<String> = args
        .angles
        .iter()
        .enumerate()
        .map(|(c, angles)| {
            let canonical: Vec<String> = rows
                .iter()
                .filter(|row| row[c]["form"] == "canonical")
                .map(|row| num(&row[c], "links").to_string())
                .collect();
            let sizes =
                if canonical.is_empty() { "none".to_string() } else { canonical.join(", ") };
            format!("{angles} angles n = {sizes}")
        })
        .collect();
    format!(
        "Derived a second time in canonical form (where the working form's M and F multiply out to at most 500 terms; the other sizes stay in the working form): {}.",
        parts.join("; ")
    )
}

/// `a / b` of wall clock and of CPU time, as text: `1.23 / 1.19`.
fn ratio(a: (f64, f64), b: (f64, f64)) -> String {
    format!("{:.2} / {:.2}", a.0 / b.0, a.1 / b.1)
}

/// Both conventions side by side: the symbolic stages with the ratio relative / absolute,
/// then evaluation and memory, then the exponents and the issue's targets.
fn side_by_side(args: &BenchArgs, rows: &[Vec<Value>]) {
    let jac = if args.jacobians {
        " codegen with Jacobians, absolute | codegen with Jacobians, relative |"
    } else {
        ""
    };
    println!(
        "| links | dof | derive, absolute | derive, relative | codegen, absolute | codegen, relative |{jac} derive + codegen, absolute | derive + codegen, relative | relative / absolute (derive + codegen) | rhs ops after CSE, absolute | rhs ops after CSE, relative |"
    );
    println!(
        "|---:|---:|---:|---:|---:|---:|{}---:|---:|---:|---:|---:|",
        if args.jacobians { "---:|---:|" } else { "" }
    );
    for row in rows {
        let (a, r) = (&row[0], &row[1]);
        let jac = if args.jacobians {
            format!(
                " {} | {} |",
                both(timing(a, "codegen_jacobians")),
                both(timing(r, "codegen_jacobians"))
            )
        } else {
            String::new()
        };
        println!(
            "| {} | {} | {} | {} | {} | {} |{jac} {} | {} | {} | {} | {} |",
            num(a, "links"),
            num(a, "dof"),
            both(derive_time(a)),
            both(derive_time(r)),
            both(timing(a, "codegen")),
            both(timing(r, "codegen")),
            both(derive_codegen_time(a)),
            both(derive_codegen_time(r)),
            ratio(derive_codegen_time(r), derive_codegen_time(a)),
            a["rhs_ops"]["total"],
            r["rhs_ops"]["total"],
        );
    }
    println!();
    println!(
        "| links | rhs, tape, absolute | rhs, tape, relative | rhs, compiled, absolute | rhs, compiled, relative | peak memory, absolute | peak memory, relative |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for row in rows {
        let (a, r) = (&row[0], &row[1]);
        println!(
            "| {} | {} | {} | {} | {} | {} | {} |",
            num(a, "links"),
            nanos(a["tape_rhs_ns"].as_f64()),
            nanos(r["tape_rhs_ns"].as_f64()),
            nanos(a["compiled_rhs_ns"].as_f64()),
            nanos(r["compiled_rhs_ns"].as_f64()),
            megabytes(a),
            megabytes(r),
        );
    }
    println!(
        "\nFitted growth exponents over n ≥ 8 (time ∝ nᵖ, least squares in log–log): absolute angles {}; relative angles {}.",
        exponents(rows.iter().map(|r| &r[0])),
        exponents(rows.iter().map(|r| &r[1]))
    );
    println!("\n{}", targets(rows));
}

/// The targets of issue 15, checked on the rows: relative chains within 2× of absolute
/// chains in derive + codegen at every size, and 64 relative links in under 2 s.
fn targets(rows: &[Vec<Value>]) -> String {
    let ratios: Vec<(f64, f64, f64)> = rows
        .iter()
        .map(|row| {
            let (a, r) = (derive_codegen_time(&row[0]), derive_codegen_time(&row[1]));
            (num(&row[0], "links"), r.0 / a.0, r.1 / a.1)
        })
        .collect();
    let worst = |pick: fn(&(f64, f64, f64)) -> f64| {
        ratios.iter().copied().max_by(|x, y| pick(x).total_cmp(&pick(y)))
    };
    let mut out = String::new();
    if let (Some(w), Some(c)) = (worst(|t| t.1), worst(|t| t.2)) {
        let over: Vec<String> = ratios
            .iter()
            .filter(|t| t.1 > 2.0 || t.2 > 2.0)
            .map(|t| format!("n = {} ({:.2} / {:.2})", t.0, t.1, t.2))
            .collect();
        out.push_str(&format!(
            "Relative / absolute, derive + codegen: at most {:.2} in wall clock (n = {}), {:.2} in CPU time (n = {}); within 2× at every n: {}.",
            w.1,
            w.0,
            c.2,
            c.0,
            if over.is_empty() { "yes".to_string() } else { format!("no, at {}", over.join(", ")) }
        ));
    }
    if let Some(row) = rows.iter().find(|row| num(&row[1], "links") == 64.0) {
        let t = derive_codegen_time(&row[1]);
        out.push_str(&format!(
            " 64 relative links derived and generated in {} wall clock, {} CPU: under 2 s: {}.",
            secs(t.0),
            secs(t.1),
            if t.0 < 2.0 { "yes" } else { "no" }
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn angles_default_to_both_in_order() {
        let a = BenchArgs::parse(&args(&["--sizes", "1,2"])).unwrap();
        assert_eq!(a.angles, ["absolute", "relative"]);
        assert_eq!(a.angles_name(), "both");
        let a = BenchArgs::parse(&args(&["--angles", "relative"])).unwrap();
        assert_eq!(a.angles, ["relative"]);
        assert!(!a.both());
        assert_eq!(
            BenchArgs::parse(&args(&["--angles", "absolute"])).unwrap().angles,
            ["absolute"]
        );
        let e = BenchArgs::parse(&args(&["--angles", "joint"])).unwrap_err().to_string();
        assert!(e.contains("`absolute`, `relative` or `both`"), "{e}");
    }

    #[test]
    fn spatial_chains_take_joints_and_kane() {
        let a = BenchArgs::parse(&args(&["--spatial"])).unwrap();
        assert!(a.spatial);
        assert_eq!(
            (a.base.as_str(), a.angles.clone(), a.method.as_str()),
            ("spatial", JOINTS.to_vec(), "kane")
        );
        assert_eq!(a.sizes, SPATIAL_SIZES);
        let a = BenchArgs::parse(&args(&["--spatial", "--joint", "spherical", "--sizes", "1,3"]))
            .unwrap();
        assert_eq!((a.angles.clone(), a.sizes.clone()), (vec!["spherical"], vec![1, 3]));
        for bad in [
            &["--spatial", "--base", "cart"][..],
            &["--spatial", "--method", "lagrange"],
            &["--joint", "spherical"],
        ] {
            assert!(BenchArgs::parse(&args(bad)).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn the_method_defaults_to_lagrange() {
        assert_eq!(BenchArgs::parse(&args(&[])).unwrap().method, "lagrange");
        assert_eq!(BenchArgs::parse(&args(&["--method", "kane"])).unwrap().method, "kane");
        let e = BenchArgs::parse(&args(&["--method", "newton"])).unwrap_err().to_string();
        assert!(e.contains("`lagrange` or `kane`"), "{e}");
    }

    fn row(links: f64, derive: f64, codegen: f64) -> Value {
        let t = |s: f64| serde_json::json!({"wall": s, "cpu": s});
        serde_json::json!({
            "links": links,
            "load": t(0.0),
            "derive": t(derive),
            "codegen": t(codegen),
        })
    }

    #[test]
    fn the_targets_are_read_off_the_rows() {
        let rows = vec![
            vec![row(8.0, 0.004, 0.01), row(8.0, 0.006, 0.01)],
            vec![row(64.0, 0.5, 0.5), row(64.0, 1.2, 0.9)],
        ];
        let t = targets(&rows);
        assert!(t.contains("at most 2.10 in wall clock (n = 64)"), "{t}");
        assert!(t.contains("within 2× at every n: no, at n = 64 (2.10 / 2.10)"), "{t}");
        assert!(t.contains("64 relative links derived and generated in 2.10 s"), "{t}");
        assert!(t.contains("under 2 s: no"), "{t}");
        let rows = vec![vec![row(64.0, 1.0, 0.5), row(64.0, 1.0, 0.7)]];
        let t = targets(&rows);
        assert!(t.contains("within 2× at every n: yes"), "{t}");
        assert!(t.contains("under 2 s: yes"), "{t}");
    }

    #[test]
    fn the_sizes_in_canonical_form_are_listed_per_convention() {
        let mut rows = vec![
            vec![row(4.0, 0.0, 0.0), row(4.0, 0.0, 0.0)],
            vec![row(8.0, 0.0, 0.0), row(8.0, 0.0, 0.0)],
        ];
        rows[0][0]["form"] = "canonical".into();
        rows[0][1]["form"] = "canonical".into();
        rows[1][0]["form"] = "canonical".into();
        rows[1][1]["form"] = "working".into();
        let a = BenchArgs::parse(&[]).unwrap();
        let f = forms(&a, &rows);
        assert!(f.contains("absolute angles n = 4, 8; relative angles n = 4."), "{f}");
    }

    #[test]
    fn exponent_of_a_power_law() {
        let pts: Vec<(f64, f64)> =
            [8.0, 16.0, 32.0].iter().map(|&n: &f64| (n, 3.0 * n.powi(2))).collect();
        assert!((exponent(&pts).unwrap() - 2.0).abs() < 1e-12);
    }
}
