//! `eom linearize MODEL`: the exact linearization `δẋ = A δx + B δu` of a model at an
//! equilibrium, numeric or symbolic, and its controllability.
//!
//! The operating point and its check are shared with `eom lqr` and the control study.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use eom_control::nalgebra::DMatrix;
use eom_control::symbolic::{self, Jacobians, Linearization, OperatingPoint};
use eom_control::{Complex, LinearSystem};
use eom_mech::Equations;
use eom_sym::{Exprs, Id, Rational};
use serde_json::json;

use crate::Failure;

/// Where to linearize, and with which parameters.
#[derive(Args, Debug, Clone, Default)]
pub struct PointArgs {
    /// The operating point: coordinates and velocities, NAME=VALUE separated by commas
    /// (`--at phi=0,x=0`; `phi_dot=0` or `dot(phi)=0` for a velocity). Coordinates not
    /// named are searched for an equilibrium from 0; velocities not named are 0.
    #[arg(long, value_name = "NAME=VALUE,...", value_delimiter = ',')]
    pub at: Vec<String>,
    /// An input's value at the operating point, NAME=VALUE; inputs not named are 0.
    #[arg(long = "input", value_name = "NAME=VALUE")]
    pub inputs: Vec<String>,
    /// Change a parameter, NAME=VALUE.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

#[derive(Args, Debug)]
pub struct LinearizeArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    #[command(flatten)]
    pub point: PointArgs,
    /// A and B as expressions of the parameters (exact), with M, ∂F/∂x and ∂F/∂u at the
    /// point.
    #[arg(long)]
    pub symbolic: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Write to this file instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Matrices for people.
    Text,
    /// `bmatrix` environments (a fragment to paste into a document).
    Latex,
    /// `{"state", "inputs", "A", "B", …}`.
    Json,
}

/// A model linearized at a verified equilibrium.
#[derive(Debug)]
pub struct Prepared {
    /// The equations, their store holding the Jacobians' expressions.
    pub eq: Equations,
    /// The exact derivatives at the point (`None` with constraints, whose `A` and `B` are
    /// central differences: `linearize_constrained`).
    pub jacobians: Option<Jacobians>,
    /// A, B and ẋ at the parameters' values.
    pub linearization: Linearization,
    /// `x = 0, phi = 0, …, T = 0`.
    pub described: String,
    /// The coordinates left out of the state, and why (a constrained model's: those its
    /// equations do not depend on, and a closed loop's dependent ones); empty otherwise.
    pub dropped: Vec<(String, &'static str)>,
    /// Whether the point is a steady motion: a dropped coordinate moves there.
    pub steady: bool,
    /// The model file.
    pub path: PathBuf,
}

impl Prepared {
    /// A, B and the names.
    pub fn system(&self) -> &LinearSystem {
        &self.linearization.system
    }
}

/// Splits `NAME=VALUE` into the name and the exact value (a decimal, `-0.5`, `1e-3`, or a
/// fraction `1/10`); anything else is a usage error.
fn exact_assignment(ex: &mut Exprs, text: &str, flag: &str) -> Result<(String, Id, f64), Failure> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| Failure::Usage(format!("{flag} `{text}`: expected NAME=VALUE")))?;
    let value = value.trim();
    let not_a_number = || Failure::Usage(format!("{flag} `{text}`: `{value}` is not a number"));
    let (negative, digits) = match value.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, value.strip_prefix('+').unwrap_or(value)),
    };
    let rational = |s: &str| Rational::parse_decimal(s.trim());
    let r = match digits.split_once('/') {
        Some((p, q)) => {
            let (p, q) =
                (rational(p).ok_or_else(not_a_number)?, rational(q).ok_or_else(not_a_number)?);
            if q.is_zero() {
                return Err(Failure::Usage(format!("{flag} `{text}`: division by zero")));
            }
            let (p, q) = (ex.num(p), ex.num(q));
            let inv = ex.powi(q, -1);
            ex.mul2(p, inv)
        }
        None => {
            let r = rational(digits).ok_or_else(not_a_number)?;
            ex.num(r)
        }
    };
    let r = if negative { ex.neg(r) } else { r };
    let v = ex.eval(r, &|_| None).map_err(|_| not_a_number())?;
    if !v.is_finite() {
        return Err(Failure::Usage(format!("{flag} `{text}`: the value must be finite")));
    }
    Ok((name.trim().to_string(), r, v))
}

fn unknown(flag: &str, what: &str, name: &str, known: &[String]) -> Failure {
    Failure::Usage(format!(
        "{flag}: the model has no {what} `{name}` (it has {})",
        known.join(", ")
    ))
}

/// Loads and derives the model, applies `--set`, builds the operating point from `--at`
/// and `--input` (searching the coordinates not named for an equilibrium), linearizes
/// there, and checks that it is an equilibrium (exit 1 with what does not vanish if not).
pub fn prepare(path: &Path, args: &PointArgs) -> Result<Prepared, Failure> {
    let mut eq = crate::derive_model(path, eom_mech::Method::Lagrange)?;
    if eq.constraints.is_some() {
        return crate::linearize_constrained::prepare(path, args, eq);
    }
    let n = eq.dof();
    let nx = eq.state.len();
    let parameter_names: Vec<String> =
        eq.system.parameters.iter().map(|p| p.quantity.name.clone()).collect();
    for a in &args.set {
        let (name, _, value) = exact_assignment(&mut eq.system.exprs, a, "--set")?;
        let p = eq
            .system
            .parameters
            .iter_mut()
            .find(|p| p.quantity.name == name)
            .ok_or_else(|| unknown("--set", "parameter", &name, &parameter_names))?;
        p.value = value;
    }
    let input_names = symbolic::input_names(&eq);
    let zero = eq.system.exprs.zero();
    let mut u_exact = vec![zero; input_names.len()];
    let mut u = vec![0.0; input_names.len()];
    for a in &args.inputs {
        let (name, id, value) = exact_assignment(&mut eq.system.exprs, a, "--input")?;
        let k = input_names
            .iter()
            .position(|n| *n == name)
            .ok_or_else(|| unknown("--input", "input", &name, &input_names))?;
        (u_exact[k], u[k]) = (id, value);
    }
    let state_names = symbolic::state_names(&eq);
    let mut x_exact = vec![zero; nx];
    let mut x = vec![0.0; nx];
    let mut given = vec![false; nx];
    for a in args.at.iter().filter(|a| !a.trim().is_empty()) {
        let (name, id, value) = exact_assignment(&mut eq.system.exprs, a, "--at")?;
        let alias =
            name.strip_prefix("dot(").and_then(|r| r.strip_suffix(')')).map(|q| format!("{q}_dot"));
        let k = state_names
            .iter()
            .position(|s| *s == name || Some(s) == alias.as_ref())
            .ok_or_else(|| unknown("--at", "coordinate or velocity", &name, &state_names))?;
        if given[k] {
            return Err(Failure::Usage(format!("--at: `{}` is given twice", state_names[k])));
        }
        (x_exact[k], x[k], given[k]) = (id, value, true);
    }
    // Coordinates not given: the equilibrium nearest the start, by Gauss–Newton.
    let free: Vec<bool> = given[..n].iter().map(|g| !g).collect();
    let searched = free.iter().any(|&f| f);
    if searched {
        let q = symbolic::find_equilibrium(&mut eq, &x[..n], &free, &u)
            .map_err(|e| Failure::Run(format!("{}: {e}", path.display())))?;
        for k in (0..n).filter(|&k| free[k]) {
            // What the search leaves at rounding level is the exact 0 it stands for.
            let v = if q[k].abs() <= 1e-12 { 0.0 } else { q[k] };
            x[k] = v;
            x_exact[k] = symbolic::exact_number(&mut eq.system.exprs, v).ok_or_else(|| {
                Failure::Run(format!("{}: the equilibrium search diverged", path.display()))
            })?;
        }
    }
    let point = OperatingPoint { q: x_exact[..n].to_vec(), qd: x_exact[n..].to_vec(), u: u_exact };
    let described = point.describe(&eq);
    let jacobians = symbolic::jacobians(&mut eq, &point);
    let values = symbolic::parameter_values(&eq);
    let linearization = jacobians
        .evaluate(&eq, &values)
        .map_err(|e| Failure::Run(format!("{}: {e}", path.display())))?;
    if let Err(e) = linearization.check_equilibrium(&described) {
        let hint = if searched {
            let names: Vec<&str> =
                (0..n).filter(|&k| free[k]).map(|k| state_names[k].as_str()).collect();
            format!(" (searched {} for one, from 0)", names.join(", "))
        } else {
            String::new()
        };
        return Err(Failure::Run(format!(
            "{}: {e}{hint}\nhelp: a linearization for control needs an equilibrium, ẋ = 0; \
             leave a coordinate out of --at to search for one, or set an input with --input",
            path.display()
        )));
    }
    Ok(Prepared {
        dropped: Vec::new(),
        steady: false,
        eq,
        jacobians: Some(jacobians),
        linearization,
        described,
        path: path.to_path_buf(),
    })
}

/// A number for people: 6 significant digits, no trailing zeros, `0` for zero.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor();
    if (-4.0..6.0).contains(&mag) {
        let decimals = (5.0 - mag).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
        if s == "-0" { "0".into() } else { s.to_string() }
    } else {
        format!("{v:.5e}")
    }
}

/// `-1.5`, `0.3 ± 2i` style text of a pole (the pair's sign shown on the positive one).
pub fn pole_text(p: Complex<f64>) -> String {
    if p.im.abs() <= 1e-12 * p.re.abs().max(1.0) {
        num(p.re)
    } else {
        format!("{} {} {}i", num(p.re), if p.im < 0.0 { "−" } else { "+" }, num(p.im.abs()))
    }
}

/// A list of poles with each conjugate pair written once, `a ± bi`.
pub fn poles_text(poles: &[Complex<f64>]) -> String {
    let mut out = Vec::new();
    let mut k = 0;
    while k < poles.len() {
        let p = poles[k];
        let pair = k + 1 < poles.len()
            && p.im > 0.0
            && (poles[k + 1] - p.conj()).norm() <= 1e-9 * p.norm().max(1.0);
        if pair {
            out.push(format!("{} ± {}i", num(p.re), num(p.im)));
            k += 2;
        } else {
            out.push(pole_text(p));
            k += 1;
        }
    }
    out.join(", ")
}

/// Rows of numbers, right-aligned in columns.
pub fn matrix_text(m: &DMatrix<f64>, indent: &str) -> String {
    let cells: Vec<Vec<String>> =
        (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| num(m[(i, j)])).collect()).collect();
    let width = cells.iter().flatten().map(|c| c.chars().count()).max().unwrap_or(1);
    let mut out = String::new();
    for row in cells {
        let row: Vec<String> = row.iter().map(|c| format!("{c:>width$}")).collect();
        out.push_str(&format!("{indent}[ {} ]\n", row.join("  ")));
    }
    out
}

fn latex_matrix(rows: &[Vec<String>]) -> String {
    let body: Vec<String> = rows.iter().map(|r| r.join(" & ")).collect();
    format!("\\begin{{bmatrix}} {} \\end{{bmatrix}}", body.join(" \\\\ "))
}

fn numbers(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

/// `[[re, im], …]`.
pub fn poles_json(poles: &[Complex<f64>]) -> serde_json::Value {
    json!(poles.iter().map(|p| [p.re, p.im]).collect::<Vec<_>>())
}

fn json_text(v: &serde_json::Value) -> Result<String, Failure> {
    let mut s = serde_json::to_string_pretty(v).map_err(anyhow::Error::from)?;
    s.push('\n');
    Ok(s)
}

/// `∂F[x]/∂phi`-style labels and expressions of the nonzero entries of a matrix.
fn nonzero_entries(
    ex: &Exprs,
    m: &[Vec<Id>],
    rows: &[String],
    cols: &[String],
    label: &dyn Fn(&str, &str) -> String,
) -> Vec<String> {
    let mut out = Vec::new();
    for (i, row) in m.iter().enumerate() {
        for (j, &e) in row.iter().enumerate() {
            if !ex.is_zero(e) {
                out.push(format!("{} = {}", label(&rows[i], &cols[j]), ex.to_text(e)));
            }
        }
    }
    out
}

pub fn run(args: LinearizeArgs) -> Result<(), Failure> {
    let mut p = prepare(&args.model, &args.point)?;
    let text = if args.symbolic {
        symbolic_output(&mut p, args.format)?
    } else {
        numeric_output(&p, args.format)?
    };
    crate::output::write_output(args.output.as_deref(), &text)
}

fn numeric_output(p: &Prepared, format: Format) -> Result<String, Failure> {
    let sys = p.system();
    let ctrb = sys.controllability();
    let eigen = sys.eigenvalues();
    Ok(match format {
        Format::Json => {
            let mut v = json!({
                "model": p.eq.system.name,
                "at": p.described,
                "state": sys.state_names,
                "inputs": sys.input_names,
                "A": numbers(&sys.a),
                "B": numbers(&sys.b),
                "eigenvalues": poles_json(&eigen),
                "controllable": ctrb.is_controllable(),
                "controllability_rank": ctrb.rank,
            });
            if !p.dropped.is_empty() {
                let dropped: Vec<_> =
                    p.dropped.iter().map(|(n, why)| json!({ "name": n, "why": why })).collect();
                v["dropped"] = json!(dropped);
            }
            json_text(&v)?
        }
        Format::Text => {
            let mut s = header(p);
            s.push_str(&format!("\nA =\n{}", matrix_text(&sys.a, "  ")));
            s.push_str(&format!("B =\n{}", matrix_text(&sys.b, "  ")));
            s.push_str(&format!("\neigenvalues of A: {}\n{ctrb}\n", poles_text(&eigen)));
            s
        }
        Format::Latex => {
            let cell = |m: &DMatrix<f64>| -> Vec<Vec<String>> {
                (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| num(m[(i, j)])).collect()).collect()
            };
            let mut s = latex_header(p);
            s.push_str(&format!(
                "\\[\n  A = {}, \\qquad B = {}\n\\]\n",
                latex_matrix(&cell(&sys.a)),
                latex_matrix(&cell(&sys.b))
            ));
            s
        }
    })
}

fn header(p: &Prepared) -> String {
    let sys = p.system();
    let kind = if p.steady {
        "a steady motion to rounding; A and B by central differences of the constrained motion"
    } else if p.jacobians.is_none() {
        "an equilibrium to rounding; A and B by central differences of the constrained motion"
    } else if p.linearization.exact_equilibrium {
        "an equilibrium, exactly"
    } else {
        "an equilibrium to rounding"
    };
    let mut out = format!(
        "{} linearized at {} ({kind})\nstate x = [{}], input u = [{}]; δẋ = A δx + B δu\n",
        p.eq.system.name,
        p.described,
        sys.state_names.join(", "),
        sys.input_names.join(", ")
    );
    for (name, why) in &p.dropped {
        out.push_str(&format!("dropped {name}: {why}\n"));
    }
    out
}

fn latex_header(p: &Prepared) -> String {
    let ex = &p.eq.system.exprs;
    let mut names: Vec<String> = p.eq.coordinates().iter().map(|&s| ex.symbol_latex(s)).collect();
    let speeds: Vec<usize> = match &p.eq.constraints {
        Some(c) => c.independent(p.eq.state.n_speeds()),
        None => (0..p.eq.state.n_speeds()).collect(),
    };
    names.extend(speeds.iter().map(|&k| ex.symbol_latex(p.eq.state.speeds[k])));
    let inputs: Vec<String> = p.eq.inputs().iter().map(|&s| ex.symbol_latex(s)).collect();
    format!(
        "% {} linearized at {}\n\\[\n  x = {}^\\mathsf{{T}}, \\qquad u = {}^\\mathsf{{T}}, \\qquad \\delta\\dot x = A\\,\\delta x + B\\,\\delta u\n\\]\n",
        p.eq.system.name,
        p.described,
        latex_matrix(&[names]),
        latex_matrix(&[inputs])
    )
}

fn symbolic_output(p: &mut Prepared, format: Format) -> Result<String, Failure> {
    let n = p.eq.dof();
    let Some(jac) = p.jacobians.take() else {
        return Err(Failure::Usage(format!(
            "{}: --symbolic: with velocity or configuration constraints A and B go through \
             numeric solves and are not written out symbolically; leave out --symbolic for \
             their values",
            p.path.display()
        )));
    };
    let state_space = jac.state_space(&mut p.eq.system.exprs);
    let ex = &p.eq.system.exprs;
    let jac = &jac;
    let inputs = symbolic::input_names(&p.eq);
    let states = symbolic::state_names(&p.eq);
    let (coords, vels) = (states[..n].to_vec(), states[n..].to_vec());
    let text_of = |m: &[Vec<Id>]| -> Vec<Vec<String>> {
        m.iter().map(|r| r.iter().map(|&e| ex.to_text(e)).collect()).collect()
    };
    let latex_of = |m: &[Vec<Id>]| -> Vec<Vec<String>> {
        m.iter().map(|r| r.iter().map(|&e| ex.to_latex(e)).collect()).collect()
    };
    let why = if state_space.is_some() {
        ""
    } else if n > eom_mech::CRAMER_MAX {
        "A and B are not written out symbolically for more than 3 coordinates (M is never \
         inverted symbolically there); they are M⁻¹ applied to the blocks above"
    } else {
        "A and B are not written out symbolically: the point is an equilibrium only to \
         rounding, not exactly"
    };
    Ok(match format {
        Format::Json => {
            let (a, b, det) = match &state_space {
                Some(ss) => (
                    json!(text_of(&ss.a)),
                    json!(text_of(&ss.b)),
                    json!(ex.to_text(ss.determinant)),
                ),
                None => (json!(null), json!(null), json!(null)),
            };
            json_text(&json!({
                "model": p.eq.system.name,
                "at": p.described,
                "symbolic": true,
                "state": states,
                "inputs": inputs,
                "A": a,
                "B": b,
                "det_M": det,
                "M": text_of(&jac.mass_matrix),
                "dF_dq": text_of(&jac.df_dq),
                "dF_dq_dot": text_of(&jac.df_dqd),
                "dF_du": text_of(&jac.df_du),
            }))?
        }
        Format::Text => {
            let mut s = header(p);
            s.push_str(
                "exact, in the parameters: A = [0, I; M⁻¹ ∂F/∂q, M⁻¹ ∂F/∂q̇], B = [0; M⁻¹ ∂F/∂u]\n\
                 (∂q̈/∂q = M⁻¹(∂F/∂q − (∂M/∂q) q̈), and q̈ = 0 at an equilibrium)\n\n",
            );
            let lines = |title: &str, v: Vec<String>| -> String {
                let body = if v.is_empty() {
                    "  (all 0)\n".to_string()
                } else {
                    v.iter().map(|l| format!("  {l}\n")).collect()
                };
                format!("{title}\n{body}")
            };
            let ident = |r: &str, c: &str| format!("M[{r}][{c}]");
            let all_m: Vec<String> = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| {
                    format!(
                        "{} = {}",
                        ident(&coords[i], &coords[j]),
                        ex.to_text(jac.mass_matrix[i][j])
                    )
                })
                .collect();
            s.push_str(&lines("M at the point:", all_m));
            let d = |r: &str, c: &str| format!("∂F[{r}]/∂{c}");
            s.push_str(&lines("∂F/∂q:", nonzero_entries(ex, &jac.df_dq, &coords, &coords, &d)));
            s.push_str(&lines("∂F/∂q̇:", nonzero_entries(ex, &jac.df_dqd, &coords, &vels, &d)));
            s.push_str(&lines("∂F/∂u:", nonzero_entries(ex, &jac.df_du, &coords, &inputs, &d)));
            match &state_space {
                Some(ss) => {
                    s.push_str(&format!("\ndet M = {}\n", ex.to_text(ss.determinant)));
                    let e = |r: &str, c: &str| format!("A[{r}][{c}]");
                    s.push_str(&lines(
                        "A (every other entry 0):",
                        nonzero_entries(ex, &ss.a, &states, &states, &e),
                    ));
                    let e = |r: &str, c: &str| format!("B[{r}][{c}]");
                    if inputs.is_empty() {
                        s.push_str("B: none (the model has no inputs)\n");
                    } else {
                        s.push_str(&lines(
                            "B (every other entry 0):",
                            nonzero_entries(ex, &ss.b, &states, &inputs, &e),
                        ));
                    }
                }
                None => s.push_str(&format!("\n{why}\n")),
            }
            s
        }
        Format::Latex => {
            let mut s = latex_header(p);
            s.push_str("% A = [0, I; M^{-1} dF/dq, M^{-1} dF/dqdot], B = [0; M^{-1} dF/du] at an equilibrium\n");
            s.push_str(&format!(
                "\\[\n  M = {}, \\quad \\frac{{\\partial F}}{{\\partial q}} = {}, \\quad \\frac{{\\partial F}}{{\\partial \\dot q}} = {}, \\quad \\frac{{\\partial F}}{{\\partial u}} = {}\n\\]\n",
                latex_matrix(&latex_of(&jac.mass_matrix)),
                latex_matrix(&latex_of(&jac.df_dq)),
                latex_matrix(&latex_of(&jac.df_dqd)),
                latex_matrix(&latex_of(&jac.df_du)),
            ));
            match &state_space {
                Some(ss) => s.push_str(&format!(
                    "\\[\n  \\det M = {}\n\\]\n\\[\n  A = {}\n\\]\n\\[\n  B = {}\n\\]\n",
                    ex.to_latex(ss.determinant),
                    latex_matrix(&latex_of(&ss.a)),
                    latex_matrix(&latex_of(&ss.b)),
                )),
                None => s.push_str(&format!("% {why}\n")),
            }
            s
        }
    })
}
