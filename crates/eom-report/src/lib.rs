//! # eom-report: what a derivation says, for people and for programs
//!
//! [`text`] prints the equations one per line; [`markdown`] and [`latex`] write the
//! derivation step by step as a teacher would (parameters, positions, velocities, energies,
//! virtual work of each load, each term of Lagrange's equation, the result); [`json`]
//! gives the equations as expression strings for other tools. A Newton–Euler derivation
//! gets its own report (free bodies, reactions, their elimination), and the `*_both`
//! functions put the two derivations side by side with the verdict of comparing them.
#![warn(missing_docs)]

mod display;
mod doc;
mod json;
mod newton;
mod steps;
mod text;

pub use json::{json, json_both};

use eom_mech::{Agreement, Equations, Method};

fn document(eq: &Equations) -> doc::Document {
    let eq = &display::displayed(eq);
    match eq.method() {
        Method::Lagrange => steps::lagrange_document(eq),
        Method::Newton => newton::newton_document(eq),
    }
}

/// `M`, `F`, `B`, `K`, `Π`, `R` and `Q`, one equation per line; by Newton–Euler also the
/// reactions and what rolling needs of friction.
pub fn text(eq: &Equations) -> String {
    let eq = &display::displayed(eq);
    let mut out = text::text(eq);
    if eq.method() == Method::Newton {
        // After the title line: how the equations were derived.
        let at = out.find('\n').map_or(out.len(), |k| k + 1);
        out.insert_str(at, "# by Newton–Euler: free bodies, reactions eliminated\n");
        out.push_str(&newton::text_extra(eq));
    }
    out
}

/// The derivation as a Markdown document (math in `$…$`): Lagrange's equations step by
/// step, or Newton–Euler's free bodies, reactions and their elimination.
pub fn markdown(eq: &Equations) -> String {
    document(eq).to_markdown()
}

/// The derivation as a standalone LaTeX document.
pub fn latex(eq: &Equations) -> String {
    document(eq).to_latex()
}

/// The verdict of comparing Lagrange (`l`) and Newton–Euler (`n`), one line.
pub fn verdict(a: &Agreement) -> String {
    newton::verdict(a)
}

/// Both derivations and the verdict, as text.
pub fn text_both(l: &Equations, n: &Equations, a: &Agreement) -> String {
    let (l, n) = (&display::displayed(l), &display::displayed(n));
    format!("{}\n{}\n# {}\n", text(l), text(n), verdict(a))
}

/// Both derivations and the verdict, as one Markdown document.
pub fn markdown_both(l: &Equations, n: &Equations, a: &Agreement) -> String {
    let (l, n) = (&display::displayed(l), &display::displayed(n));
    newton::both_document(l, n, a).to_markdown()
}

/// Both derivations and the verdict, as one LaTeX document.
pub fn latex_both(l: &Equations, n: &Equations, a: &Agreement) -> String {
    let (l, n) = (&display::displayed(l), &display::displayed(n));
    newton::both_document(l, n, a).to_latex()
}
