//! `eom sym …`: the symbolic core on the command line.

use anyhow::{Context, Result, bail};
use clap::{Subcommand, ValueEnum};
use eom_sym::{Exprs, Id, SymbolKind};

#[derive(Subcommand, Debug)]
pub enum SymCommand {
    /// Partial derivative of EXPR with respect to VAR.
    Diff {
        /// The expression, e.g. "x^3*sin(x)".
        expr: String,
        /// The variable.
        var: String,
        #[command(flatten)]
        opts: SymOpts,
    },
    /// Total time derivative (needs --coordinates for the symbols that move).
    Dt {
        /// The expression.
        expr: String,
        #[command(flatten)]
        opts: SymOpts,
    },
    /// The canonical form (expanded, angle sums expanded, sin² = 1 − cos²).
    Canonical {
        /// The expression.
        expr: String,
        #[command(flatten)]
        opts: SymOpts,
    },
    /// Whether two expressions are equal in value, and how that was decided.
    Equivalent {
        /// First expression.
        a: String,
        /// Second expression.
        b: String,
        #[command(flatten)]
        opts: SymOpts,
    },
    /// Evaluate with values given as NAME=VALUE.
    Eval {
        /// The expression.
        expr: String,
        /// Values, e.g. x=1.5.
        values: Vec<String>,
        #[command(flatten)]
        opts: SymOpts,
    },
}

#[derive(clap::Args, Debug)]
pub struct SymOpts {
    /// Comma-separated names that are coordinates (so dot() and dt apply to them).
    #[arg(long, value_delimiter = ',')]
    coordinates: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Print the canonical form of the result.
    #[arg(long)]
    canonical: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum Format {
    Text,
    Latex,
}

/// Runs a calculator command; returns the text to print (one line).
pub fn run(cmd: SymCommand) -> Result<String> {
    let text = match cmd {
        SymCommand::Diff { expr, var, opts } => {
            let mut ex = store(&opts)?;
            let e = parse(&mut ex, &expr)?;
            let Some(v) = ex.lookup(&var) else {
                // A variable that does not occur: the derivative is zero.
                return Ok("0\n".into());
            };
            let d = ex.diff(e, v);
            show(&mut ex, d, &opts)?
        }
        SymCommand::Dt { expr, opts } => {
            let mut ex = store(&opts)?;
            let e = parse(&mut ex, &expr)?;
            let d = ex.dt(e);
            show(&mut ex, d, &opts)?
        }
        SymCommand::Canonical { expr, opts } => {
            let mut ex = store(&opts)?;
            let e = parse(&mut ex, &expr)?;
            let c = ex.canonical(e);
            show(&mut ex, c, &opts)?
        }
        SymCommand::Equivalent { a, b, opts } => {
            let mut ex = store(&opts)?;
            let a = parse(&mut ex, &a)?;
            let b = parse(&mut ex, &b)?;
            let v = ex.equivalent(a, b);
            let how = match v.method {
                eom_sym::Method::Canonical => "by canonical form".to_string(),
                eom_sym::Method::Randomized { draws, error_log2: i32::MIN } => format!(
                    "exactly, at a random point of the integers modulo 2^61 − 1 ({draws} drawn; certain)"
                ),
                eom_sym::Method::Randomized { draws, error_log2 } => format!(
                    "exactly, at {draws} random points of the integers modulo 2^61 − 1 (a randomized proof: wrong with probability at most 2^{error_log2})"
                ),
                eom_sym::Method::Numeric { points } => {
                    format!("numerically, at {points} seeded random points (not a proof)")
                }
            };
            format!("{} {how}\n", if v.equal { "equal" } else { "not equal" })
        }
        SymCommand::Eval { expr, values, opts } => {
            let mut ex = store(&opts)?;
            let e = parse(&mut ex, &expr)?;
            let mut given = Vec::new();
            for v in &values {
                let (name, value) =
                    v.split_once('=').with_context(|| format!("`{v}` is not NAME=VALUE"))?;
                let value: f64 =
                    value.trim().parse().with_context(|| format!("`{value}` is not a number"))?;
                let Some(s) = ex.lookup(name.trim()) else {
                    bail!("`{}` does not occur in the expression", name.trim());
                };
                given.push((s, value));
            }
            let value = ex.eval(e, &|s| given.iter().find(|g| g.0 == s).map(|g| g.1))?;
            format!("{value}\n")
        }
    };
    Ok(text)
}

fn store(opts: &SymOpts) -> Result<Exprs> {
    let mut ex = Exprs::new();
    for c in &opts.coordinates {
        ex.declare(c, SymbolKind::Coordinate)?;
    }
    Ok(ex)
}

fn parse(ex: &mut Exprs, text: &str) -> Result<Id> {
    ex.parse_declaring(text).map_err(|e| match &e {
        eom_sym::SymError::Parse { span, .. } | eom_sym::SymError::UnknownSymbol { span, .. } => {
            anyhow::anyhow!(
                "{e}\n  {text}\n  {}{}",
                " ".repeat(span.start),
                "^".repeat(span.len().max(1))
            )
        }
        _ => e.into(),
    })
}

/// The most nodes a result may have written out as a tree to be printed (a few megabytes
/// of text); larger ones are shared subexpressions that text would repeat exponentially.
const MAX_PRINTED_NODES: u64 = 1_000_000;

/// The result as a line of text or LaTeX.
fn show(ex: &mut Exprs, e: Id, opts: &SymOpts) -> Result<String> {
    let e = if opts.canonical { ex.canonical(e) } else { e };
    let tree = ex.tree_size(e);
    if tree > MAX_PRINTED_NODES {
        bail!(
            "the result is too large to print: {tree} nodes written out ({} distinct), above the limit of {MAX_PRINTED_NODES}",
            ex.dag_size(&[e])
        );
    }
    Ok(match opts.format {
        Format::Text => format!("{}\n", ex.to_text(e)),
        Format::Latex => format!("{}\n", ex.to_latex(e)),
    })
}
