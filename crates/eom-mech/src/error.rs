//! Errors of the mechanics layer.

/// An error found while checking or deriving a system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MechError {
    /// A name is declared twice.
    #[error("`{name}` is declared twice")]
    Duplicate {
        /// The name.
        name: String,
    },
    /// A load names a body that does not exist.
    #[error("no body named `{name}`")]
    UnknownBody {
        /// The name.
        name: String,
    },
    /// A generalized force names a coordinate that does not exist.
    #[error("no coordinate named `{name}`")]
    UnknownCoordinate {
        /// The name.
        name: String,
    },
    /// A torque or couple acts on a body that has no angle.
    #[error("body `{body}` has no angle, so load `{load}` cannot turn it")]
    BodyWithoutAngle {
        /// The body.
        body: String,
        /// The load.
        load: String,
    },
    /// The system has no coordinate.
    #[error("the system has no coordinates")]
    NoCoordinates,
    /// No body moves with this coordinate, so its row of the mass matrix is zero.
    #[error("no body depends on coordinate `{name}`: its row of the mass matrix is zero")]
    UnusedCoordinate {
        /// The coordinate.
        name: String,
    },
    /// The mass matrix is not symmetric (a bug in the derivation if it ever happens).
    #[error("the mass matrix is not symmetric: M[{i}][{j}] ≠ M[{j}][{i}]")]
    Asymmetric {
        /// Row.
        i: usize,
        /// Column.
        j: usize,
    },
    /// The mass matrix is not positive definite at the parameter values.
    #[error(
        "the mass matrix is not positive definite at the model's parameter values (at {at}); check masses and inertias"
    )]
    NotPositiveDefinite {
        /// The configuration, as `name = value` pairs.
        at: String,
    },
    /// An expression could not be evaluated (a missing value or a division by zero).
    #[error("{0}")]
    Eval(#[from] eom_sym::SymError),
}
