//! Velocity constraints in the reports: the wheels' contacts, the rows `A(q) u = b(q)`, the
//! split into independent and dependent speeds, and the elimination of the constraint
//! forces (Kane's reduced equations, or Lagrange's with multipliers), step by step.

use eom_mech::{Constraints, Equations, RowOrigin};
use eom_sym::Exprs;
use serde_json::{Value, json};

use crate::doc::Document;
use crate::steps::{matrix, tex, vector};

/// The speeds' names as text: `x_dot` for a coordinate's rate, else the speed's name.
fn speed_names(eq: &Equations) -> Vec<String> {
    eq.state.names(&eq.system.exprs)[eq.dof()..].to_vec()
}

fn how_chosen(c: &Constraints) -> &'static str {
    if c.chosen {
        "chosen by eom: the first speeds in model order whose columns of A are independent"
    } else {
        "declared by the model"
    }
}

/// The lines of the text report.
pub(crate) fn text(eq: &Equations) -> String {
    let Some(c) = &eq.constraints else { return String::new() };
    let ex = &eq.system.exprs;
    let names = speed_names(eq);
    let mut out = String::new();
    if !c.configuration.is_empty() {
        out.push_str(
            "# configuration constraints f(q) = 0; their rates are velocity constraints below\n",
        );
        for (n, f) in &c.configuration {
            out.push_str(&format!("configuration[{n}]: {} = 0\n", ex.to_text(*f)));
        }
        let coords: Vec<&str> = c
            .dependent_coordinates
            .iter()
            .map(|&k| eq.system.coordinates[k].name.as_str())
            .collect();
        out.push_str(&format!("dependent_coordinates = [{}]\n", coords.join(", ")));
    }
    out.push_str(
        "# velocity constraints A(q) u = b(q); M and F above are over all the speeds, free\n",
    );
    for r in &c.rows {
        out.push_str(&format!("constraint[{}]: {} = 0\n", r.name, ex.to_text(r.expression)));
    }
    for r in &c.redundant {
        out.push_str(&format!(
            "# constraint[{}] is implied by the others (dropped): {} = 0\n",
            r.name,
            ex.to_text(r.expression)
        ));
    }
    let dep: Vec<&str> = c.dependent.iter().map(|&k| names[k].as_str()).collect();
    let ind: Vec<&str> = c.independent(names.len()).iter().map(|&k| names[k].as_str()).collect();
    out.push_str(&format!("# dependent speeds ({})\n", how_chosen(c)));
    out.push_str(&format!(
        "dependent = [{}]\nindependent = [{}]\n",
        dep.join(", "),
        ind.join(", ")
    ));
    for (r, row) in c.rows.iter().zip(&c.matrix) {
        for (k, &a) in row.iter().enumerate() {
            out.push_str(&format!("A[{}][{}] = {}\n", r.name, names[k], ex.to_text(a)));
        }
    }
    for (r, &b) in c.rows.iter().zip(&c.rhs) {
        out.push_str(&format!("b[{}] = {}\n", r.name, ex.to_text(b)));
    }
    for (r, &g) in c.rows.iter().zip(&c.acceleration) {
        out.push_str(&format!("g[{}] = {}\n", r.name, ex.to_text(g)));
    }
    out
}

/// The section of the Markdown and LaTeX documents.
pub(crate) fn section(d: &mut Document, eq: &Equations) {
    let Some(c) = &eq.constraints else { return };
    let ex = &eq.system.exprs;
    let names = speed_names(eq);
    d.heading(if c.configuration.is_empty() {
        "Velocity constraints"
    } else {
        "Configuration and velocity constraints"
    });
    for w in &c.wheels {
        let wheel = eq.system.wheels.iter().find(|x| x.name == w.name).expect("a wheel");
        let general = ex.to_text(w.scale).contains("sqrt");
        let how = if general {
            "No frame of the model has that direction as an axis, so $n = d / s$ with $d = a\\,(a \\cdot z) - z$ and $s = |a \\times z|$, and each row is multiplied by $s^2$ so that none divides."
        } else {
            "A frame of the model has that direction as an axis, so the rows are written in it."
        };
        let height = match w.height {
            None => "The centre is placed from the contact, so the contact's height holds at every configuration.".to_string(),
            Some(h) => format!(
                "The model does not place the centre from the contact, so eom holds the contact's height by the configuration constraint `{}_height`, $c_z + r\\, n_z = {} = 0$, below.",
                w.name,
                tex(ex, h)
            ),
        };
        d.para(format!(
            "The wheel `{}` rolls without slip on the ground plane: body `{}`, axle ${}$ of its frame, radius ${}$. With the axle $a$ in ground components, the contact point is $P = c + r\\, n$, $n$ the unit downward direction in the wheel's plane, perpendicular to $a$; $s = |a \\times z| = -n_z$. {height} The material point at $P$ does not slide, $v_P = v_c + r\\, \\omega \\times n = 0$, along the rolling direction $n \\times a$ and sideways, $z \\times (n \\times a)$ (rows `{}_rolling` and `{}_sideways`). {how}",
            w.name,
            wheel.body,
            wheel.axle.name(),
            tex(ex, wheel.radius),
            w.name,
            w.name
        ));
        d.math(vec![
            format!("a &= {}", vector(ex, &w.axle)),
            format!("s &= {}", tex(ex, w.scale)),
            format!("P - c = r\\, n &= {}", vector(ex, &w.to_contact)),
        ]);
    }
    if !c.configuration.is_empty() {
        let coords: Vec<String> = c
            .dependent_coordinates
            .iter()
            .map(|&k| format!("${}$", ex.symbol_latex(eq.system.coordinates[k].symbol)))
            .collect();
        d.para(format!(
            "The configuration constraints $f(q) = 0$ (a closed loop): their rates along the motion, $\\dot f = \\sum_j \\partial f / \\partial q_j\\, \\dot q_j = 0$, are velocity constraints below, rows of the same names. Where a motion starts, they are solved for {} by Newton's method from the values given, and along a run their residual is the drift reported:",
            coords.join(", ")
        ));
        d.math(
            c.configuration
                .iter()
                .map(|(n, f)| format!("\\text{{{}}}: 0 &= {}", latex_name(n), tex(ex, *f)))
                .collect(),
        );
    }
    d.para("The constraints, each row $= 0$:".to_string());
    d.math(
        c.rows
            .iter()
            .map(|r| format!("\\text{{{}}}: 0 &= {}", latex_name(&r.name), tex(ex, r.expression)))
            .collect(),
    );
    if !c.redundant.is_empty() {
        let dropped: Vec<String> = c.redundant.iter().map(|r| format!("`{}`", r.name)).collect();
        let one = c.redundant.len() == 1;
        d.para(format!(
            "The {} {} {} implied by the others (the rank of $A$ is {}) and {} dropped; the constraint {} along {} not determined by the motion.",
            if one { "row" } else { "rows" },
            dropped.join(", "),
            if one { "is" } else { "are" },
            c.rows.len(),
            if one { "is" } else { "are" },
            if one { "force" } else { "forces" },
            if one { "it is" } else { "them are" },
        ));
    }
    let dep: Vec<String> = c.dependent.iter().map(|&k| speed_tex(ex, eq, k)).collect();
    let ind: Vec<String> =
        c.independent(names.len()).iter().map(|&k| speed_tex(ex, eq, k)).collect();
    d.para(format!(
        "Dependent speeds $u_d = [{}]$ ({}); independent speeds $u_i = [{}]$, which the state holds. In $A u = b$, $A = [A_i\\; A_d]$ by these columns, and the rows differentiated along the motion give $A \\dot u = g$:",
        dep.join(", "),
        how_chosen(c),
        ind.join(", ")
    ));
    let mut lines = vec![format!("A &= {}", matrix(ex, &c.matrix))];
    if c.rhs.iter().any(|&b| !ex.is_zero(b)) {
        lines.push(format!("b &= {}", vector(ex, &c.rhs)));
    }
    lines.push(format!("g &= {}", vector(ex, &c.acceleration)));
    d.math(lines);
    d.para("The constraint forces do no work on the motions the constraints allow. With $C = -A_d^{-1} A_i$ and $\\beta = A_d^{-1} g$, $\\dot u_d = C \\dot u_i + \\beta$, and Kane's equations in the independent speeds are $\\tilde F_r + \\tilde F_r^* = 0$, $T = [1;\\, C]$ (Lagrange's equations with multipliers, $M \\dot u = F + A^\\mathsf{T} \\lambda$ and $A \\dot u = g$, give the same motion; $\\lambda$ are the constraint forces along the rows). $A_d$ is not inverted symbolically: the tape and the generated code solve these small systems numerically, with pivoting, at every state:".to_string());
    d.math(vec![
        "T^\\mathsf{T} M\\, T\\, \\dot u_i &= T^\\mathsf{T} \\left(F - M \\begin{bmatrix} 0 \\\\ \\beta \\end{bmatrix}\\right)".to_string(),
    ]);
}

fn latex_name(name: &str) -> String {
    name.replace('_', "\\_")
}

fn speed_tex(ex: &Exprs, eq: &Equations, k: usize) -> String {
    ex.symbol_latex(eq.state.speeds[k])
}

/// The `constraints` object of the JSON.
pub(crate) fn json(eq: &Equations) -> Option<Value> {
    let c = eq.constraints.as_ref()?;
    let ex = &eq.system.exprs;
    let names = speed_names(eq);
    let row = |r: &eom_mech::ConstraintRow| {
        let origin = match &r.origin {
            RowOrigin::Declared => json!({ "declared": true }),
            RowOrigin::Configuration => json!({ "configuration": true }),
            RowOrigin::Wheel { wheel, axis } => {
                let axis = ["rolling", "sideways"][*axis];
                json!({ "wheel": wheel, "axis": axis })
            }
        };
        json!({ "name": r.name, "expression": ex.to_text(r.expression), "origin": origin })
    };
    let s = |e: &eom_sym::Id| Value::String(ex.to_text(*e));
    Some(json!({
        "rows": c.rows.iter().map(row).collect::<Vec<_>>(),
        "redundant": c.redundant.iter().map(row).collect::<Vec<_>>(),
        "dependent": c.dependent.iter().map(|&k| names[k].clone()).collect::<Vec<_>>(),
        "independent": c.independent(names.len()).iter().map(|&k| names[k].clone()).collect::<Vec<_>>(),
        "chosen": c.chosen,
        "matrix": c.matrix.iter().map(|r| r.iter().map(s).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "rhs": c.rhs.iter().map(s).collect::<Vec<_>>(),
        "acceleration": c.acceleration.iter().map(s).collect::<Vec<_>>(),
        "configuration": c.configuration.iter().map(|(n, f)| json!({ "name": n, "expression": ex.to_text(*f) })).collect::<Vec<_>>(),
        "dependent_coordinates": c.dependent_coordinates.iter().map(|&k| eq.system.coordinates[k].name.clone()).collect::<Vec<_>>(),
    }))
}
