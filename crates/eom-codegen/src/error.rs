//! Errors of code generation.

/// Why code could not be generated.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// A name from the model cannot be a Rust identifier here.
    #[error("{what} `{name}` cannot be used in generated Rust code: {reason}")]
    BadName {
        /// What the name belongs to ("parameter", "coordinate", …).
        what: &'static str,
        /// The name.
        name: String,
        /// Why not.
        reason: String,
    },
    /// The module would write more matrix entries than code generation does.
    #[error(
        "the generated code of `{model}` would write {entries} matrix entries (its mass \
         matrix{}), more than the {limit} that code generation writes{}",
        if *jacobians { " and Jacobians" } else { "" },
        if *jacobians { "; generate without the Jacobians (`eom codegen --no-jacobians`, `Options::jacobians = false`)" } else { "; derive and simulate it with `eom derive`, `eom simulate` (the tape), which have no such bound" }
    )]
    TooLarge {
        /// The model's name.
        model: String,
        /// Entries of the mass matrix and the Jacobians.
        entries: usize,
        /// Whether the Jacobians were asked for.
        jacobians: bool,
        /// The bound.
        limit: usize,
    },
    /// The generated source would be longer than code generation formats.
    #[error(
        "the generated code of `{model}` would be {bytes} bytes long, more than the {limit} \
         that code generation formats{}",
        if *jacobians { "; its Jacobians are most of it: generate without them (`eom codegen --no-jacobians`, `Options::jacobians = false`)" } else { "" }
    )]
    TooLong {
        /// The model's name.
        model: String,
        /// The length of the unformatted source.
        bytes: usize,
        /// Whether the Jacobians were asked for.
        jacobians: bool,
        /// The bound.
        limit: usize,
    },
    /// The model could not be loaded (its diagnostics) or derived.
    #[error(transparent)]
    Model(#[from] eom_model::DeriveError),
    /// The generated tokens did not parse as Rust (a bug in eom-codegen).
    #[error("generated code does not parse: {0}")]
    Syntax(String),
    /// The equations have something code generation does not write yet.
    #[error("{0}")]
    Unsupported(String),
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        source: std::io::Error,
    },
}
