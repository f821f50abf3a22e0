//! # eom-report: what a derivation says, for people and for programs
//!
//! [`text`] prints the equations one per line; [`markdown`] and [`latex`] write the
//! derivation step by step as a teacher would (parameters, positions, velocities, energies,
//! virtual work of each load, each term of Lagrange's equation, the result); [`json`]
//! gives the equations as expression strings for other tools.
#![warn(missing_docs)]

mod doc;
mod json;
mod steps;
mod text;

pub use json::json;
pub use text::text;

use eom_mech::Equations;

/// The derivation as a Markdown document (math in `$…$`).
pub fn markdown(eq: &Equations) -> String {
    steps::lagrange_document(eq).to_markdown()
}

/// The derivation as a standalone LaTeX document.
pub fn latex(eq: &Equations) -> String {
    steps::lagrange_document(eq).to_latex()
}
