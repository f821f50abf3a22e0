//! Shared harness of eom's end-to-end tests: where the models are, and loading them.

use std::path::{Path, PathBuf};

use eom_mech::Equations;

pub mod paper_eq15;

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ has a parent").to_path_buf()
}

/// `models/NAME.toml`.
pub fn model_path(name: &str) -> PathBuf {
    root().join("models").join(format!("{name}.toml"))
}

/// Loads `models/NAME.toml` and derives it by Lagrange's equations; panics with the
/// diagnostic on failure (these are the project's own models).
pub fn derive(name: &str) -> Equations {
    let system = eom_model::load_file(&model_path(name)).unwrap_or_else(|e| panic!("{e}"));
    eom_mech::lagrange(&system).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The path of a file relative to the repository root, with `/` separators, so that
/// diagnostics in snapshots are the same on every machine.
pub fn relative(path: &Path) -> String {
    let rel = path.strip_prefix(root()).unwrap_or(path);
    rel.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/")
}
