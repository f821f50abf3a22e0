//! # eom-codegen: specialized Rust dynamics from equations of motion
//!
//! [`generate`] turns an [`eom_mech::Equations`] into the source of a Rust module: a
//! parameter struct, the model struct, `mass_matrix`, `forcing`, `input_matrix`,
//! `accelerations`, `rhs`, the energies and the exact Jacobians of `rhs`, generic over
//! `F: num_traits::Float`, `no_std` and allocation-free. Shared subexpressions of the DAG
//! become one `let` each; the linear solve `M q̈ = F` is written out for the model's size.
//!
//! ```
//! let system = eom_model::load_str(
//!     r#"
//! name = "pendulum"
//! gravity = ["0", "-g"]
//! [[parameters]]
//! name = "g"
//! value = 9.81
//! [[parameters]]
//! name = "l"
//! value = 1.0
//! [[parameters]]
//! name = "m"
//! value = 0.5
//! [[coordinates]]
//! name = "phi"
//! [[bodies]]
//! name = "bob"
//! mass = "m"
//! position = ["l*sin(phi)", "-l*cos(phi)"]
//! "#,
//!     "pendulum.toml",
//! )
//! .unwrap();
//! let eq = eom_mech::lagrange(&system).unwrap();
//! let source = eom_codegen::generate(&eq, &eom_codegen::Options::default()).unwrap();
//! assert!(source.contains("pub struct Pendulum<F>"));
//! assert!(source.contains("pub fn rhs(&self, x: &[F; NX], u: &[F; NU]) -> [F; NX]"));
//! ```
#![warn(missing_docs)]

pub mod checked_in;
mod constrained;
mod docs;
mod emit;
mod error;
mod format;
mod module;
mod names;
mod solve;

use std::path::Path;

pub use emit::Ops;
pub use error::CodegenError;
pub use module::Stats;
pub use names::camel_case;

/// What to generate.
#[derive(Clone, Debug)]
pub struct Options {
    /// Also generate `state_jacobian` and `input_jacobian`.
    pub jacobians: bool,
    /// Full path of the runtime's `Dynamics` trait to implement for `Model<f64>`
    /// (e.g. `::eom_sim::Dynamics`); `None` for none, so the code needs only `core` and
    /// `num-traits`.
    pub dynamics: Option<String>,
    /// Path through which the generated code names `num_traits` (default `::num_traits`).
    pub num_traits: String,
    /// A `cfg` predicate put on the `Dynamics` impl, e.g. `feature = "sim"`.
    pub dynamics_cfg: Option<String>,
    /// A header comment for files written to disk (e.g. the command that made them).
    pub header: Option<String>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            jacobians: true,
            dynamics: None,
            num_traits: "::num_traits".into(),
            dynamics_cfg: None,
            header: None,
        }
    }
}

impl Options {
    /// Implement the runtime's `Dynamics` trait, named by this full path.
    pub fn with_dynamics(mut self, path: &str) -> Self {
        self.dynamics = Some(path.to_string());
        self
    }
    /// Name `num_traits` through this path (e.g. `::eom::num_traits`).
    pub fn with_num_traits(mut self, path: &str) -> Self {
        self.num_traits = path.to_string();
        self
    }
    /// Put `#[cfg(predicate)]` on the `Dynamics` impl.
    pub fn with_dynamics_cfg(mut self, predicate: &str) -> Self {
        self.dynamics_cfg = Some(predicate.to_string());
        self
    }
    /// Start the file with this comment (one `//` line per line).
    pub fn with_header(mut self, header: &str) -> Self {
        self.header = Some(header.to_string());
        self
    }
}

/// The generated module as tokens (for the proc macro).
pub fn tokens(
    eq: &eom_mech::Equations,
    opts: &Options,
) -> Result<proc_macro2::TokenStream, CodegenError> {
    names::check(eq)?;
    let (source, _, _) = module::module(eq, opts);
    source.parse::<proc_macro2::TokenStream>().map_err(|e| CodegenError::Syntax(e.to_string()))
}

/// The generated module as formatted Rust source, byte-for-byte deterministic.
pub fn generate(eq: &eom_mech::Equations, opts: &Options) -> Result<String, CodegenError> {
    Ok(generate_with_stats(eq, opts)?.0)
}

/// The most matrix entries a generated module may write: its mass matrix and, unless
/// left out, its Jacobians (a 64-link chain has 12 600; 180 coordinates with Jacobians,
/// 316 without, reach it). The work and the formatter's memory grow with the entries: a
/// thousand coordinates took minutes and gigabytes.
pub const MAX_ENTRIES: usize = 100_000;

/// The longest generated source (before formatting) that is formatted and returned: a
/// 64-link chain in absolute angles with its Jacobians is just below it (8.7 MB formatted).
pub const MAX_SOURCE_BYTES: usize = 8_000_000;

/// [`generate`], with statistics of what was generated.
pub fn generate_with_stats(
    eq: &eom_mech::Equations,
    opts: &Options,
) -> Result<(String, Stats), CodegenError> {
    names::check(eq)?;
    let speeds = eq.state.n_speeds();
    let states = eq.state.n_coordinates() + speeds + eq.system.inputs.len();
    let jacobians = if opts.jacobians { speeds.saturating_mul(states) } else { 0 };
    let entries = speeds.saturating_mul(speeds).saturating_add(jacobians);
    if entries > MAX_ENTRIES {
        return Err(CodegenError::TooLarge {
            model: eq.system.name.clone(),
            entries,
            jacobians: opts.jacobians,
            limit: MAX_ENTRIES,
        });
    }
    let (source, stats, cuts) = module::module(eq, opts);
    // The formatter holds some sixty times the source in memory.
    if source.len() > MAX_SOURCE_BYTES {
        let e = CodegenError::TooLong {
            model: eq.system.name.clone(),
            bytes: source.len(),
            jacobians: opts.jacobians,
            limit: MAX_SOURCE_BYTES,
        };
        // At the expression of the file that weighs most, where one does (a product of
        // thirty cosines in every position), else naming the model (a long chain).
        let located = eom_mech::largest_canonical(&eq.system, eom_mech::LOCATE_BUDGET)
            .and_then(|at| eom_model::at_expression(&eq.system, &e.to_string(), &at));
        return Err(match located {
            Some(m) => CodegenError::Model(eom_model::DeriveError::Model(m)),
            None => e,
        });
    }
    let formatted = format::format(&source, &cuts)?;
    let mut text = String::new();
    if let Some(h) = &opts.header {
        for line in h.lines() {
            text.push_str(&format!("// {line}\n"));
        }
        text.push('\n');
    }
    text.push_str(&formatted);
    Ok((text, stats))
}

/// Loads a model from its text (`path` names it in diagnostics), derives it, and returns
/// the generated module as tokens.
pub fn generate_str(
    source: &str,
    path: &str,
    opts: &Options,
) -> Result<proc_macro2::TokenStream, CodegenError> {
    let eq = eom_model::derive_str(source, path, eom_mech::Method::Lagrange)?;
    tokens(&eq, opts)
}

/// Loads a model file, derives it, and generates its module.
pub fn generate_file(path: &Path, opts: &Options) -> Result<String, CodegenError> {
    let eq = eom_model::derive_file(path, eom_mech::Method::Lagrange)?;
    generate(&eq, opts)
}

/// The directories in which a relative model path is looked for from a crate: the crate's
/// own (where its `Cargo.toml` is), then each directory above it up to the workspace root
/// (where cargo writes `Cargo.lock` before building), nearest first. Both `build.rs`
/// ([`build_model`] through `eom::build`) and the `model!` macro search these.
pub fn model_dirs(manifest_dir: &Path) -> Vec<&Path> {
    let mut dirs = Vec::new();
    for dir in manifest_dir.ancestors() {
        dirs.push(dir);
        if dir.join("Cargo.lock").is_file() {
            break;
        }
    }
    dirs
}

/// For `build.rs`: generates the module of `model` into `$OUT_DIR/<name>.rs` and tells
/// cargo to rerun when the model changes. Include it with `eom::include_model!("<name>")`
/// or `include!(concat!(env!("OUT_DIR"), "/<name>.rs"))`.
pub fn build_model(
    model: impl AsRef<Path>,
    opts: &Options,
) -> Result<std::path::PathBuf, CodegenError> {
    let model = model.as_ref();
    println!("cargo:rerun-if-changed={}", model.display());
    let out_dir = std::env::var_os("OUT_DIR").ok_or_else(|| CodegenError::Io {
        path: "OUT_DIR".into(),
        source: std::io::Error::other("OUT_DIR is not set: call build_model from build.rs"),
    })?;
    let source = generate_file(model, opts)?;
    let stem = model.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let path = Path::new(&out_dir).join(format!("{stem}.rs"));
    std::fs::write(&path, source)
        .map_err(|e| CodegenError::Io { path: path.display().to_string(), source: e })?;
    Ok(path)
}
