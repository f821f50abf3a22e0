//! `eom derive MODEL`: the equations of motion of a model file.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::{Failure, load_model};

#[derive(Args, Debug)]
pub struct DeriveArgs {
    /// The model file (TOML), e.g. models/wheel_rod.toml.
    model: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Write to this file instead of standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum Format {
    /// M, F, K, Π, Q, one equation per line.
    Text,
    /// The derivation step by step, math in $…$.
    Markdown,
    /// The derivation step by step, a standalone LaTeX document.
    Latex,
    /// The equations as expression strings.
    Json,
}

pub fn run(args: DeriveArgs) -> Result<(), Failure> {
    let system = load_model(&args.model)?;
    let eq = eom_mech::lagrange(&system)
        .map_err(|e| Failure::Model(format!("{}: {e}", args.model.display())))?;
    let out = match args.format {
        Format::Text => eom_report::text(&eq),
        Format::Markdown => eom_report::markdown(&eq),
        Format::Latex => eom_report::latex(&eq),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&eom_report::json(&eq))
                .map_err(anyhow::Error::from)?;
            s.push('\n');
            s
        }
    };
    crate::write_output(args.output.as_deref(), &out)
}
