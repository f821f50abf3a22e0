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
    /// The model could not be loaded (its diagnostics) or derived.
    #[error(transparent)]
    Model(#[from] eom_model::DeriveError),
    /// The generated tokens did not parse as Rust (a bug in eom-codegen).
    #[error("generated code does not parse: {0}")]
    Syntax(String),
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        source: std::io::Error,
    },
}
