//! Errors of the symbolic layer.

use std::ops::Range;

/// An error of the symbolic layer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SymError {
    /// A name was declared twice with different kinds.
    #[error("`{name}` is already declared as a symbol of another kind")]
    Redeclared {
        /// The name.
        name: String,
    },
    /// Evaluation met a symbol that has no value.
    #[error("no value for symbol `{name}`")]
    MissingSymbol {
        /// The symbol's name as printed (`dot(x)` for a derivative).
        name: String,
    },
    /// Evaluation divided by an exact zero or raised zero to a negative power.
    #[error("division by zero in `{expr}`")]
    DivisionByZero {
        /// The offending subexpression, printed.
        expr: String,
    },
    /// An expression string could not be parsed.
    #[error("{message}")]
    Parse {
        /// What went wrong and what was expected.
        message: String,
        /// Byte range in the parsed string.
        span: Range<usize>,
    },
    /// An expression used a name that is neither declared nor otherwise defined.
    #[error("unknown symbol `{name}`")]
    UnknownSymbol {
        /// The name as written.
        name: String,
        /// Byte range of the name in the parsed string.
        span: Range<usize>,
    },
}
