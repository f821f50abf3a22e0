//! `eom lqr MODEL --q … --r …`: a linear-quadratic regulator `u = −K x` designed on the
//! exact linearization at an equilibrium.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use eom_control::nalgebra::{DMatrix, DVector};
use eom_control::{Lqr, RESIDUAL_TOLERANCE};
use serde_json::json;

use crate::Failure;
use crate::linearize::{PointArgs, Prepared, matrix_text, num, poles_json, poles_text, prepare};

#[derive(Args, Debug)]
pub struct LqrArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    #[command(flatten)]
    pub point: PointArgs,
    /// The diagonal of Q, one weight per state in state order (`x, phi, x_dot, phi_dot`),
    /// comma-separated; all 1 by default.
    #[arg(long, value_name = "W,...", value_delimiter = ',', allow_negative_numbers = true)]
    pub q: Vec<f64>,
    /// The diagonal of R, one weight per input, comma-separated; all 1 by default.
    #[arg(long, value_name = "W,...", value_delimiter = ',', allow_negative_numbers = true)]
    pub r: Vec<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write to this file instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// K, the poles and the residual for people.
    Text,
    /// `{"K", "poles", "residual", …}`.
    Json,
}

/// `Q = diag(q)` and `R = diag(r)` from the flags, checked against the model: one weight
/// per state (per input), `q ≥ 0`, `r > 0`, all finite; usage errors otherwise.
pub fn weights(
    p: &Prepared,
    q: &[f64],
    r: &[f64],
) -> Result<(DMatrix<f64>, DMatrix<f64>), Failure> {
    let sys = p.system();
    let (n, m) = (sys.n_states(), sys.n_inputs());
    if m == 0 {
        return Err(Failure::Run(format!(
            "{}: the model has no inputs: there is nothing to feed back",
            p.path.display()
        )));
    }
    let q = if q.is_empty() { vec![1.0; n] } else { q.to_vec() };
    let r = if r.is_empty() { vec![1.0; m] } else { r.to_vec() };
    if q.len() != n {
        return Err(Failure::Usage(format!(
            "--q: {} weights for {n} states; give one per state, in order: {}",
            q.len(),
            sys.state_names.join(", ")
        )));
    }
    if r.len() != m {
        return Err(Failure::Usage(format!(
            "--r: {} weights for {m} inputs; give one per input, in order: {}",
            r.len(),
            sys.input_names.join(", ")
        )));
    }
    if let Some(w) = q.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        return Err(Failure::Usage(format!("--q: the weights must be finite and ≥ 0, not {w}")));
    }
    if let Some(w) = r.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
        return Err(Failure::Usage(format!("--r: the weights must be finite and > 0, not {w}")));
    }
    Ok((
        DMatrix::from_diagonal(&DVector::from_vec(q)),
        DMatrix::from_diagonal(&DVector::from_vec(r)),
    ))
}

/// The LQR design at the prepared point, with a clear failure when the linearization is
/// not controllable and the design fails for it. A design that succeeds although the
/// system is not controllable (only stabilizable) warns on stderr.
pub fn design(p: &Prepared, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Lqr, Failure> {
    let sys = p.system();
    let ctrb = sys.controllability();
    match sys.lqr(q, r) {
        Ok(d) => {
            if !ctrb.is_controllable() {
                crate::output::eprint(&format!(
                    "warning: {}: {ctrb}; the design stabilizes it anyway\n",
                    p.path.display()
                ));
            }
            Ok(d)
        }
        Err(e) if !ctrb.is_controllable() => Err(Failure::Run(format!(
            "{} at {}: {ctrb}, so no feedback can place every pole: {e}",
            p.path.display(),
            p.described
        ))),
        Err(e) => Err(Failure::Run(format!("{} at {}: {e}", p.path.display(), p.described))),
    }
}

fn diag_text(m: &DMatrix<f64>) -> String {
    let d: Vec<String> = (0..m.nrows()).map(|i| num(m[(i, i)])).collect();
    format!("diag({})", d.join(", "))
}

pub fn run(args: LqrArgs) -> Result<(), Failure> {
    let p = prepare(&args.model, &args.point)?;
    let (q, r) = weights(&p, &args.q, &args.r)?;
    let d = design(&p, &q, &r)?;
    let sys = p.system();
    let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
    };
    let text = match args.format {
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&json!({
                "model": p.eq.system.name,
                "at": p.described,
                "state": sys.state_names,
                "inputs": sys.input_names,
                "Q": rows(&q),
                "R": rows(&r),
                "K": rows(&d.k),
                "poles": poles_json(&d.poles),
                "residual": d.residual,
                "P": rows(&d.p),
            }))
            .map_err(anyhow::Error::from)?;
            s.push('\n');
            s
        }
        Format::Text => {
            let mut s = format!(
                "LQR for {} at {}\nQ = {}, R = {}; u = −K x with x = [{}], u = [{}]\n\nK =\n{}",
                p.eq.system.name,
                p.described,
                diag_text(&q),
                diag_text(&r),
                sys.state_names.join(", "),
                sys.input_names.join(", "),
                matrix_text(&d.k, "  ")
            );
            for (i, name) in sys.input_names.iter().enumerate() {
                let terms: Vec<String> = sys
                    .state_names
                    .iter()
                    .enumerate()
                    .map(|(j, x)| format!("{}*{x}", num(d.k[(i, j)])))
                    .collect();
                s.push_str(&format!("  {name} = −({})\n", terms.join(" + ").replace("+ -", "− ")));
            }
            s.push_str(&format!(
                "\nclosed-loop poles (eigenvalues of A − BK): {}\nopen-loop poles (eigenvalues of A): {}\n\
                 CARE residual ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖/‖Q‖ = {:.2e} (below {RESIDUAL_TOLERANCE:.0e}; \
                 matrix sign function in {} Newton steps, {} Newton–Kleinman refinements)\n",
                poles_text(&d.poles),
                poles_text(&sys.eigenvalues()),
                d.residual,
                d.sign_iterations,
                d.newton_steps
            ));
            s
        }
    };
    crate::output::write_output(args.output.as_deref(), &text)
}
