//! # eom-report: what a derivation says, for people and for programs
//!
//! [`text`] prints the equations one per line; [`markdown`] and [`latex`] write the
//! derivation step by step as a teacher would (parameters, positions, velocities, energies,
//! virtual work of each load, each term of Lagrange's equation, the result); [`json`]
//! gives the equations as expression strings for other tools. A Newton–Euler derivation
//! gets its own report (free bodies, reactions, their elimination), and the `*_both`
//! functions put the two derivations side by side with the verdict of comparing them.
//!
//! ```
//! let text = r#"
//! name = "pendulum"
//! gravity = ["0", "-g"]
//!
//! [[parameters]]
//! name = "m"
//! value = 1.0
//! unit = "kg"
//!
//! [[parameters]]
//! name = "l"
//! value = 0.5
//! unit = "m"
//!
//! [[parameters]]
//! name = "g"
//! value = 9.81
//! unit = "m/s^2"
//!
//! [[coordinates]]
//! name = "phi"
//! unit = "rad"
//!
//! [[bodies]]
//! name = "bob"
//! mass = "m"
//! position = ["l*sin(phi)", "-l*cos(phi)"]
//! "#;
//! let eq = eom_model::derive_str(text, "pendulum.toml", eom_mech::Method::Lagrange)?;
//!
//! assert!(eom_report::text(&eq).contains("M[phi][phi] = l^2*m\n"));
//! assert!(eom_report::markdown(&eq).starts_with("# "));
//! assert!(eom_report::latex(&eq).starts_with("\\documentclass"));
//! let json = eom_report::json(&eq);
//! assert_eq!(json["mass_matrix"][0][0], "l^2*m");
//! assert_eq!(json["forcing"][0], "-g*l*m*sin(phi)");
//! # Ok::<(), eom_model::DeriveError>(())
//! ```
#![warn(missing_docs)]

mod constraints;
mod display;
mod doc;
mod json;
mod kane;
mod newton;
mod newton_space;
mod space;
mod steps;
mod text;

pub use json::{json, json_all, json_both};

use eom_mech::{Agreement, Equations, Method};

fn document(eq: &Equations) -> doc::Document {
    let eq = &display::displayed(eq);
    match eq.method() {
        Method::Lagrange => steps::lagrange_document(eq),
        Method::Newton => newton::newton_document(eq),
        Method::Kane => kane::kane_document(eq),
    }
}

/// `M`, `F`, `B`, `K`, `Π`, `R` and `Q`, one equation per line; by Newton–Euler also the
/// reactions and what rolling needs of friction.
pub fn text(eq: &Equations) -> String {
    let eq = &display::displayed(eq);
    let mut out = text::text(eq);
    // After the title line: how the equations were derived.
    let at = out.find('\n').map_or(out.len(), |k| k + 1);
    match eq.method() {
        Method::Newton => {
            out.insert_str(at, "# by Newton–Euler: free bodies, reactions eliminated\n");
            out.push_str(&newton::text_extra(eq));
        }
        Method::Kane if eq.system.speeds.is_empty() => {
            out.insert_str(at, "# by Kane's method: F_r + F_r* = 0, u = dot(q)\n")
        }
        Method::Kane => {
            out.insert_str(at, "# by Kane's method: F_r + F_r* = 0 in the declared speeds\n")
        }
        Method::Lagrange => {}
    }
    out.push_str(&constraints::text(eq));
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

/// The verdict of comparing a derivation by method `x` with one by method `y`, one line.
pub fn verdict_of(a: &Agreement, x: Method, y: Method) -> String {
    newton::verdict_between(a, x, y)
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

/// A method that does not apply to a model, and why.
pub type Skipped = (Method, String);

/// Every derivation that applies (Lagrange's first), how each later one compares with
/// it, and the methods that do not apply and why, as text.
pub fn text_all(all: &[Equations], verdicts: &[Agreement], skipped: &[Skipped]) -> String {
    let mut out: Vec<String> = all.iter().map(text).collect();
    for (eq, a) in all[1..].iter().zip(verdicts) {
        out.push(format!("# {}", newton::verdict_between(a, all[0].method(), eq.method())));
    }
    for (m, why) in skipped {
        out.push(format!("# {} does not apply: {why}", newton::method_title(*m)));
    }
    format!("{}\n", out.join("\n"))
}

/// Every derivation that applies, as one Markdown document.
pub fn markdown_all(all: &[Equations], verdicts: &[Agreement], skipped: &[Skipped]) -> String {
    let shown: Vec<Equations> = all.iter().map(|eq| display::displayed(eq).into_owned()).collect();
    kane::all_document(&shown, verdicts, skipped).to_markdown()
}

/// Every derivation that applies, as one LaTeX document.
pub fn latex_all(all: &[Equations], verdicts: &[Agreement], skipped: &[Skipped]) -> String {
    let shown: Vec<Equations> = all.iter().map(|eq| display::displayed(eq).into_owned()).collect();
    kane::all_document(&shown, verdicts, skipped).to_latex()
}
