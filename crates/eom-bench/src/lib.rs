//! # eom-bench: how eom scales
//!
//! The n-link pendulum chains of [`eom_mech::chain`] on a cart or a rolling wheel, in
//! absolute link angles or in relative joint angles ([`Angles`]), measured stage by stage:
//! the model file (as `eom model chain` prints it) loaded into a `System`, the Lagrange
//! derivation to `Equations`, the generation of the Rust module, the operation count of
//! its `rhs` after common-subexpression elimination, the time of one `rhs` call through the
//! compiled tape and through compiled generated code (the chains in [`compiled::COMPILED`]),
//! and the peak memory of a process that does all of it for one `n`.
//!
//! `cargo xtask bench` prints the table, `cargo xtask bench-sympy` puts SymPy's
//! `LagrangesMethod` next to it, and `cargo bench -p eom-bench` runs the same stages under
//! criterion.
//!
//! ```
//! use eom_mech::chain::Base;
//!
//! // The 2-link chain on a rolling wheel, as `eom model chain --links 2 --base wheel`
//! // prints it.
//! let text = eom_bench::model_file(2, Base::Wheel)?;
//! assert!(text.contains("name = \"wheel_chain_2\""));
//! let eq = eom_bench::derive(2, Base::Wheel)?;
//! assert_eq!(eq.dof(), 3); // the wheel's x and the two links' angles
//! let (source, stats) = eom_codegen::generate_with_stats(&eq, &eom_bench::options(false))?;
//! assert!(source.contains("pub fn rhs") && stats.rhs_ops.total() > 0);
//! # Ok::<(), anyhow::Error>(())
//! ```

use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use eom_codegen::{Ops, Options};
use eom_mech::Equations;
pub use eom_mech::chain::Angles;
use eom_mech::chain::Base;
use eom_sim::Dynamics;

pub mod compiled;
pub mod spatial;

/// The chain sizes of the benchmark table.
pub const SIZES: [usize; 7] = [1, 2, 4, 8, 16, 32, 64];

/// The model file of the `links`-link chain on `base` in absolute angles, exactly as
/// `eom model chain` prints it.
pub fn model_file(links: usize, base: Base) -> Result<String> {
    model_file_in(links, base, Angles::Absolute)
}

/// The model file of the chain with its angles measured as `angles` says, exactly as
/// `eom model chain --angles absolute|relative` prints it.
pub fn model_file_in(links: usize, base: Base, angles: Angles) -> Result<String> {
    Ok(eom_model::chain_file_in(links, base, angles)?)
}

/// Loads the chain's model file (absolute angles) and derives it: the input of every later
/// stage.
pub fn derive(links: usize, base: Base) -> Result<Equations> {
    derive_in(links, base, Angles::Absolute)
}

/// [`fn@derive`] for the chain in the convention `angles`.
pub fn derive_in(links: usize, base: Base, angles: Angles) -> Result<Equations> {
    let text = model_file_in(links, base, angles)?;
    Ok(eom_model::derive_str(&text, "chain.toml", eom_mech::Method::Lagrange)?)
}

/// The code generator's options for the benchmark: with or without the Jacobians.
pub fn options(jacobians: bool) -> Options {
    Options { jacobians, ..Options::default() }
}

/// What one chain measured.
#[derive(Clone, Debug)]
pub struct Measurement {
    /// Number of links.
    pub links: usize,
    /// The base.
    pub base: Base,
    /// How the links' angles are measured (the coordinates of the model file).
    pub angles: Angles,
    /// Generalized coordinates (`links + 1`).
    pub dof: usize,
    /// Printing the model file (building the `System` in code included).
    pub print: Timing,
    /// Loading the model file into a `System` (parse, check, units).
    pub load: Timing,
    /// The derivation, `System` → `Equations` (`eom_mech::lagrange`, or `kane`).
    pub derive: Timing,
    /// The method of [`Measurement::derive`].
    pub method: eom_mech::Method,
    /// The form the derivation ended in: canonical where the equations are small (derived a
    /// second time, in canonical form), else the working form.
    pub form: eom_mech::Form,
    /// Generating the module without Jacobians.
    pub codegen: Timing,
    /// Generating the module with the Jacobians (`None` when not measured).
    pub codegen_jac: Option<Timing>,
    /// Operations in the generated `rhs` (the M, F block after CSE; the solve not counted).
    pub rhs_ops: Ops,
    /// Lines of the generated module (without Jacobians).
    pub lines: usize,
    /// Distinct DAG nodes of M and F together.
    pub mf_nodes: usize,
    /// Terms of M and F in canonical form, summed over the entries (upper triangle of M).
    pub mf_terms: usize,
    /// Nanoseconds per `rhs` call through the compiled tape (eom-tape, Cholesky solve).
    pub tape_rhs_ns: f64,
    /// Nanoseconds per `rhs` call of the compiled generated code, where it is compiled in.
    pub compiled_rhs_ns: Option<f64>,
    /// Peak resident memory of the process (`VmHWM`), KiB, when measured alone.
    pub peak_kib: Option<u64>,
}

impl Measurement {
    /// Model file → `Equations`: loading plus deriving.
    pub fn derive(&self) -> Timing {
        Timing { wall: self.load.wall + self.derive.wall, cpu: self.load.cpu + self.derive.cpu }
    }
}

/// Seconds of a stage: wall clock, and CPU time of this thread (the fairer measure on a
/// shared machine, where other processes take turns on the cores).
#[derive(Clone, Copy, Debug, Default)]
pub struct Timing {
    /// Wall-clock seconds.
    pub wall: f64,
    /// CPU seconds of the measuring thread (`NaN` where `/proc` does not say).
    pub cpu: f64,
}

/// CPU time of this thread so far, seconds, from `/proc/thread-self/schedstat`.
pub fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// The most runs of loading and of deriving that [`time`] makes (within its budget): at one
/// link about 0.15–0.4 s of runs, the window SymPy's three processes span in
/// `cargo xtask bench-sympy`, so that each side's fastest run is looked for over about as
/// long a stretch of a shared machine.
pub const DERIVE_RUNS: usize = 1000;

/// Runs `f` until `budget` is spent (at least once, at most `max` times) and returns its
/// seconds and the last result: wall clock of the fastest run, and CPU time per run
/// averaged over the runs (the kernel counts CPU time in scheduler ticks of a few
/// milliseconds, so one short run may count none).
pub fn time<T>(
    budget: Duration,
    max: usize,
    mut f: impl FnMut() -> Result<T>,
) -> Result<(Timing, T)> {
    let start = Instant::now();
    let cpu_start = thread_cpu();
    let mut wall = f64::INFINITY;
    let mut k = 0;
    loop {
        let t = Instant::now();
        let v = f()?;
        wall = wall.min(t.elapsed().as_secs_f64());
        k += 1;
        if k >= max || start.elapsed() >= budget {
            let cpu = (thread_cpu() - cpu_start) / k as f64;
            return Ok((Timing { wall, cpu }, v));
        }
    }
}

/// Measures every stage for one chain in the convention `angles`. `budget` bounds the
/// repetitions of each stage (the fastest run counts); `jacobians` also times generation
/// with the Jacobians.
pub fn measure(
    links: usize,
    base: Base,
    angles: Angles,
    budget: Duration,
    jacobians: bool,
) -> Result<Measurement> {
    measure_by(links, base, angles, budget, jacobians, eom_mech::Method::Lagrange)
}

/// [`measure`], derived by `method` (Lagrange's equations or Kane's method; Newton–Euler
/// is not timed here, its bound stops long chains).
pub fn measure_by(
    links: usize,
    base: Base,
    angles: Angles,
    budget: Duration,
    jacobians: bool,
    method: eom_mech::Method,
) -> Result<Measurement> {
    let (print, text) = time(budget, 100, || model_file_in(links, base, angles))?;
    let (load, sys) = time(budget, DERIVE_RUNS, || {
        eom_model::load_str(&text, "chain.toml").map_err(|e| anyhow::anyhow!("{e}"))
    })?;
    let (derive_timing, eq) = time(budget, DERIVE_RUNS, || derive_by(&sys, method))
        .with_context(|| format!("deriving the {links}-link chain in {} angles", angles.name()))?;
    let (codegen, (source, stats), codegen_jac) = generate_timed(&eq, budget, jacobians)?;
    let ex = &eq.system.exprs;
    let n = eq.dof();
    let mut mf: Vec<eom_sym::Id> = Vec::new();
    for i in 0..n {
        mf.extend(&eq.mass_matrix[i][i..]);
    }
    mf.extend(&eq.forcing);
    let mf_terms = mf
        .iter()
        .map(|&e| match ex.node(e) {
            eom_sym::Node::Add(ts) => ts.len(),
            _ => usize::from(!ex.is_zero(e)),
        })
        .sum();
    let tape = eom_tape::TapeModel::new(&eq)?;
    let tape_rhs_ns = time_rhs(&tape, links);
    let compiled_rhs_ns = compiled::rhs_ns(links, base, angles);
    Ok(Measurement {
        links,
        base,
        angles,
        dof: n,
        print,
        load,
        derive: derive_timing,
        method,
        form: eq.form,
        codegen,
        codegen_jac,
        rhs_ops: stats.rhs_ops,
        lines: source.lines().count(),
        mf_nodes: ex.dag_size(&mf),
        mf_terms,
        tape_rhs_ns,
        compiled_rhs_ns,
        peak_kib: None,
    })
}

/// A model file loaded, derived by `method` and generated (without Jacobians), each stage
/// the fastest of its runs within `budget`, as JSON seconds (`load`, `derive`, `codegen`,
/// each `{"wall", "cpu"}`) with the generated `rhs`'s operations.
pub fn measure_file(
    path: &str,
    method: eom_mech::Method,
    budget: Duration,
) -> Result<serde_json::Value> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {path}"))?;
    let (load, sys) = time(budget, DERIVE_RUNS, || {
        eom_model::load_str(&text, path).map_err(|e| anyhow::anyhow!("{e}"))
    })?;
    let (derive, eq) = time(budget, DERIVE_RUNS, || derive_by(&sys, method))?;
    let (codegen, (_, stats), _) = generate_timed(&eq, budget, false)?;
    let t = |t: Timing| serde_json::json!({ "wall": t.wall, "cpu": t.cpu });
    Ok(serde_json::json!({
        "model": sys.name,
        "method": method.name(),
        "load": t(load),
        "derive": t(derive),
        "codegen": t(codegen),
        "rhs_ops": ops_json(&stats.rhs_ops),
    }))
}

/// `system` derived by `method`.
pub fn derive_by(system: &eom_mech::System, method: eom_mech::Method) -> Result<Equations> {
    Ok(match method {
        eom_mech::Method::Kane => eom_mech::kane(system)?,
        eom_mech::Method::Newton => eom_mech::newton(system)?,
        eom_mech::Method::Lagrange => eom_mech::lagrange(system)?,
    })
}

/// Code generation timed within `budget`: without the Jacobians (and the module and its
/// statistics), and with them where `jacobians` asks.
pub fn generate_timed(
    eq: &Equations,
    budget: Duration,
    jacobians: bool,
) -> Result<(Timing, (String, eom_codegen::Stats), Option<Timing>)> {
    let (codegen, out) =
        time(budget, 100, || Ok(eom_codegen::generate_with_stats(eq, &options(false))?))?;
    let with = if jacobians {
        Some(time(budget, 100, || Ok(eom_codegen::generate(eq, &options(true))?))?.0)
    } else {
        None
    };
    Ok((codegen, out, with))
}

/// The operations of a generated `rhs` as JSON.
pub fn ops_json(o: &Ops) -> serde_json::Value {
    serde_json::json!({"adds": o.adds, "muls": o.muls, "divs": o.divs, "calls": o.calls, "total": o.total()})
}

/// The state at which `rhs` is timed: every link tilted a little, all moving.
pub fn sample_state(links: usize) -> Vec<f64> {
    let n = links + 1;
    (0..2 * n).map(|k| 0.05 + 0.01 * k as f64).collect()
}

/// Nanoseconds per `rhs` call of a `Dynamics` (the median of batches of calls).
pub fn time_rhs(model: &dyn Dynamics, links: usize) -> f64 {
    let x = sample_state(links);
    let u = vec![0.1; model.n_inputs()];
    let mut dx = vec![0.0; model.n_states()];
    time_calls(|| {
        model.rhs(0.0, std::hint::black_box(&x), &u, &mut dx);
        std::hint::black_box(&dx);
    })
}

/// Nanoseconds per call of `f`: the median of 15 batches sized to take about 10 ms each.
pub fn time_calls(mut f: impl FnMut()) -> f64 {
    let t = Instant::now();
    f();
    let once = t.elapsed().as_secs_f64().max(1e-9);
    let batch = ((0.01 / once) as usize).clamp(1, 1_000_000);
    let mut samples: Vec<f64> = (0..15)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / batch as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// The peak resident memory of this process so far (`VmHWM` in `/proc/self/status`), KiB;
/// `None` where there is no `/proc`.
pub fn peak_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// One measurement as a JSON object (what `eom-bench one` prints, one line): seconds as
/// `{"wall": …, "cpu": …}`.
pub fn to_json(m: &Measurement) -> serde_json::Value {
    let o = m.rhs_ops;
    let t = |t: &Timing| serde_json::json!({"wall": t.wall, "cpu": t.cpu});
    serde_json::json!({
        "links": m.links,
        "base": m.base.name(),
        "angles": m.angles.name(),
        "dof": m.dof,
        "print": t(&m.print),
        "load": t(&m.load),
        "derive": t(&m.derive),
        "method": m.method.name(),
        "form": match m.form {
            eom_mech::Form::Canonical => "canonical",
            eom_mech::Form::Working => "working",
        },
        "codegen": t(&m.codegen),
        "codegen_jacobians": m.codegen_jac.as_ref().map(t),
        "rhs_ops": ops_json(&o),
        "lines": m.lines,
        "mf_nodes": m.mf_nodes,
        "mf_terms": m.mf_terms,
        "tape_rhs_ns": m.tape_rhs_ns,
        "compiled_rhs_ns": m.compiled_rhs_ns,
        "peak_kib": m.peak_kib,
    })
}

/// Seconds per solve of the paper's 2 s step response of wheel_rod (T = 1 N m from rest)
/// by the checked-in generated code (`eom_models::wheel_rod`) and DOPRI5 at `rtol`
/// (`atol = rtol/100`): the best of five batches of 200 solves.
pub fn step_response_seconds(rtol: f64) -> Result<f64> {
    let model = eom_models::wheel_rod::WheelRod::default();
    let input = eom_sim::Constant(vec![1.0]);
    let solver = eom_sim::Dopri5::new().with_rtol(rtol).with_atol(rtol * 1e-2);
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
