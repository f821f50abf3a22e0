//! The one way from a model file (or its text) to [`Equations`]: load, then derive by the
//! chosen method, with the failures of either step as one typed error.

use std::path::Path;

use eom_mech::{Equations, MechError, Method, System};

use crate::{Diagnostic, ModelError};

/// Why a model file did not give equations of motion.
#[derive(Debug, thiserror::Error)]
pub enum DeriveError {
    /// The model file has problems (every diagnostic, rendered with its place).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The model loads, but the method cannot derive it.
    #[error("{path}: {source}")]
    Mech {
        /// The model file, as given.
        path: String,
        /// Why the derivation failed.
        source: Box<MechError>,
    },
}

/// Derives a loaded system by `method`; `path` names the model in the error.
pub fn derive(system: &System, method: Method, path: &str) -> Result<Equations, DeriveError> {
    let derived = match method {
        Method::Lagrange => eom_mech::lagrange(system),
        Method::Newton => eom_mech::newton(system),
        Method::Kane => eom_mech::kane(system),
    };
    derived.map_err(|e| located(system, path, e))
}

/// A derivation's error, as a diagnostic at the expression it names when the system was
/// loaded from a file and the error names one.
fn located(system: &System, path: &str, e: MechError) -> DeriveError {
    if let MechError::TooLarge { at: Some(at), .. } = &e
        && let Some(mut located) = at_expression(system, &e.to_string(), at)
    {
        located.path = path.to_string();
        return DeriveError::Model(located);
    }
    DeriveError::Mech { path: path.to_string(), source: Box::new(e) }
}

/// `message` as a diagnostic at the expression `at` of a system loaded from a file (its
/// [`eom_mech::Source`]), with why that expression: it weighs most in canonical form.
/// `None` for a system built in code.
pub fn at_expression(system: &System, message: &str, at: &eom_mech::Largest) -> Option<ModelError> {
    let source = system.source.as_ref()?;
    let why = if at.exceeds {
        format!(
            "its canonical form alone passed the bound of the search for it ({} products of \
             terms before it stopped)",
            at.work
        )
    } else {
        format!(
            "its canonical form alone takes {} products of terms, the most of any expression \
             of the model, and what failed is built on it",
            at.work
        )
    };
    let diagnostic = Diagnostic::new(message, at.span.clone())
        .help(format!("this expression weighs most: {why}"));
    Some(ModelError {
        path: source.path.clone(),
        text: source.text.to_string(),
        diagnostics: vec![diagnostic],
    })
}

/// Loads a model file and derives it by `method`.
pub fn derive_file(path: &Path, method: Method) -> Result<Equations, DeriveError> {
    let system = crate::load_file(path)?;
    derive(&system, method, &path.display().to_string())
}

/// Loads a model from its text (`path` names it in diagnostics) and derives it by `method`.
pub fn derive_str(source: &str, path: &str, method: Method) -> Result<Equations, DeriveError> {
    let system = crate::load_str(source, path)?;
    derive(&system, method, path)
}
