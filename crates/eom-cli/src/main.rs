//! `eom`: derive equations of motion from a model file, and the symbolic calculator.

use std::path::Path;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// mimalloc: the symbolic core builds and drops many small lists (ARCHITECTURE.md,
/// "mimalloc in the binaries"). `eom serve` starts its workers with no arena reserved ahead,
/// so that their address-space limit holds.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod animate;
mod codegen;
mod control_study;
mod derive;
mod linearize;
mod linearize_constrained;
mod lqr;
mod model_cmd;
mod output;
mod paper;
mod plot;
mod reactions;
mod serve;
mod signal;
mod simulate;
mod sym;

#[derive(Parser, Debug)]
#[command(
    name = "eom",
    version,
    about = "Equations of motion of planar and spatial mechanical systems, derived symbolically"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress bars.
    #[arg(long, global = true)]
    quiet: bool,
}

/// Set by `--quiet`.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// A progress bar on stderr for `len` steps; hidden with `--quiet` or when stderr is not a
/// terminal.
pub fn progress(len: u64, what: &str) -> indicatif::ProgressBar {
    if QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{msg:>12} [{bar:30}] {pos}/{len}") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Derive the equations of motion of a model file (Lagrange, Newton–Euler, Kane, or all).
    Derive(derive::DeriveArgs),
    /// Generate the Rust dynamics module of a model file.
    Codegen(codegen::CodegenArgs),
    /// Simulate a model file (through the compiled tape: no Rust build needed).
    Simulate(simulate::SimulateArgs),
    /// Animate a model file (and others beside it): animated SVG or GIF.
    Animate(animate::AnimateArgs),
    /// A local web page: edit a model, see its derivation, simulation and animation.
    Serve(serve::ServeArgs),
    /// One job of `eom serve`, in a child process with limits (not for direct use).
    #[command(hide = true)]
    ServeWorker(serve::worker::WorkerArgs),
    /// Linearize a model at an equilibrium: A and B, numeric or symbolic, controllability.
    Linearize(linearize::LinearizeArgs),
    /// Design an LQR u = −K x on a model's linearization: K, closed-loop poles, residual.
    Lqr(lqr::LqrArgs),
    /// LQR designed on each wheel–rod model, applied to each plant: what the wrong model costs.
    ControlStudy(control_study::ControlStudyArgs),
    /// Reproduce the paper: derive both torque models, simulate Fig. 4 and 5, compare.
    Paper(paper::PaperArgs),
    /// The symbolic calculator: differentiate, simplify, print expressions.
    #[command(subcommand)]
    Sym(sym::SymCommand),
    /// Generate model files: n-link pendulum chains, planar or spatial (`eom model chain`).
    #[command(subcommand)]
    Model(model_cmd::ModelCommand),
}

/// Why a command failed: usage errors exit 2 (like clap's own), the others 1.
#[derive(Debug)]
pub enum Failure {
    /// A flag's value is wrong (an unknown parameter in `--set`, …).
    Usage(String),
    /// Simulation failed (the message carries the time and state).
    Run(String),
    /// A model file with problems: the rendered diagnostics.
    Model(String),
    /// Anything else.
    Other(anyhow::Error),
}

impl std::fmt::Display for Failure {
    /// The message alone, as `main` prints it after `error: ` (a model's diagnostics as
    /// rendered).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Usage(text) | Failure::Run(text) | Failure::Model(text) => f.write_str(text),
            Failure::Other(e) => write!(f, "{e:#}"),
        }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Other(e)
    }
}

/// Loads a model file, turning its diagnostics into a failure.
pub fn load_model(path: &Path) -> Result<eom_mech::System, Failure> {
    eom_model::load_file(path).map_err(|e| Failure::Model(e.to_string()))
}

/// Loads a model file and derives it by `method`: diagnostics, or `path: why`.
pub fn derive_model(path: &Path, method: eom_mech::Method) -> Result<eom_mech::Equations, Failure> {
    eom_model::derive_file(path, method).map_err(|e| Failure::Model(e.to_string()))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    let result = match cli.command {
        Command::Derive(args) => derive::run(args),
        Command::Codegen(args) => codegen::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Animate(args) => animate::run(args),
        Command::Serve(args) => serve::run(args),
        Command::ServeWorker(args) => serve::worker::run(args),
        Command::Paper(args) => paper::run(args),
        Command::Linearize(args) => linearize::run(args),
        Command::Lqr(args) => lqr::run(args),
        Command::ControlStudy(args) => control_study::run(args),
        Command::Sym(cmd) => {
            sym::run(cmd).map_err(Failure::Other).and_then(|text| output::write_output(None, &text))
        }
        Command::Model(cmd) => model_cmd::run(cmd),
    };
    // Messages go to stderr without panicking if it is closed (`eprintln!` would, and
    // exit 101).
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(text)) => {
            output::eprint(&format!("error: {text}\n"));
            ExitCode::from(2)
        }
        Err(Failure::Run(text)) => {
            output::eprint(&format!("error: {text}\n"));
            ExitCode::from(1)
        }
        Err(Failure::Model(text)) => {
            output::eprint(&format!("{text}\n"));
            ExitCode::from(1)
        }
        Err(Failure::Other(e)) => {
            output::eprint(&format!("error: {e:#}\n"));
            ExitCode::from(1)
        }
    }
}
