//! The derivation by Lagrange's equations, step by step, in the paper's order.

use eom_mech::{Equations, LoadClass, LoadTerms};
use eom_sym::{Exprs, Id};

use crate::doc::Document;

/// LaTeX of an expression.
pub(crate) fn tex(ex: &Exprs, id: Id) -> String {
    ex.to_latex(id)
}

/// A column vector.
pub(crate) fn vector(ex: &Exprs, v: &[Id]) -> String {
    let rows: Vec<String> = v.iter().map(|&e| tex(ex, e)).collect();
    format!("\\begin{{bmatrix}} {} \\end{{bmatrix}}", rows.join(" \\\\ "))
}

/// A matrix.
pub(crate) fn matrix(ex: &Exprs, m: &[Vec<Id>]) -> String {
    let rows: Vec<String> =
        m.iter().map(|r| r.iter().map(|&e| tex(ex, e)).collect::<Vec<_>>().join(" & ")).collect();
    format!("\\begin{{bmatrix}} {} \\end{{bmatrix}}", rows.join(" \\\\ "))
}

/// A body's name as a subscript.
pub(crate) fn sub(name: &str) -> String {
    format!("_{{\\mathrm{{{}}}}}", name.replace('_', "\\_"))
}

pub(crate) fn lagrange_document(eq: &Equations) -> Document {
    let sys = &eq.system;
    let ex = &sys.exprs;
    let q: Vec<String> = sys.coordinates.iter().map(|c| ex.symbol_latex(c.symbol)).collect();
    let qd: Vec<String> = eq.state.speeds.iter().map(|&s| ex.symbol_latex(s)).collect();
    let mut d = head(eq, "Derivation by Lagrange's equations");

    d.heading("Kinetic energy");
    if sys.is_spatial() {
        d.para("$K = \\sum_b \\tfrac12 m_b\\, \\dot{\\boldsymbol{r}}_b^2 + \\tfrac12 \\boldsymbol{\\omega}_b \\cdot I_b\\, \\boldsymbol{\\omega}_b$, with $\\boldsymbol{\\omega}_b$ and the inertia tensor $I_b$ about the centre of mass in the body's frame (eq. 12 in space):".to_string());
    } else {
        d.para("$K = \\sum_b \\tfrac12 m_b\\, \\dot{\\boldsymbol{r}}_b^2 + \\tfrac12 \\Theta_b\\, \\omega_b^2$ (eq. 12):".to_string());
    }
    let mut lines: Vec<String> = eq
        .bodies
        .iter()
        .map(|b| (&b.name, b.kinetic_energy))
        .map(|(name, k)| format!("K{} &= {}", sub(name), tex(ex, k)))
        .collect();
    lines.push(format!("K &= {}", tex(ex, eq.kinetic_energy)));
    d.math(lines);

    d.heading("Potential energy");
    d.para("Gravity, $\\Pi_b = -m_b\\, \\boldsymbol{g} \\cdot \\boldsymbol{r}_b$, and springs (eq. 11):".to_string());
    let mut lines: Vec<String> = eq
        .bodies
        .iter()
        .map(|b| (&b.name, b.potential_energy))
        .filter(|&(_, p)| !ex.is_zero(p))
        .map(|(name, p)| format!("\\Pi{} &= {}", sub(name), tex(ex, p)))
        .collect();
    for l in &eq.loads {
        if let Some(p) = l.potential {
            lines.push(format!("\\Pi{} &= {}", sub(&l.name), tex(ex, p)));
        }
    }
    lines.push(format!("\\Pi &= {}", tex(ex, eq.potential_energy)));
    d.math(lines);

    d.heading("Generalized forces");
    if sys.is_spatial() {
        d.para("By virtual work, $Q_i = \\sum_k \\boldsymbol{F}_k \\cdot \\frac{\\partial \\boldsymbol{r}_k}{\\partial q_i} + \\sum_j \\boldsymbol{\\tau}_j \\cdot \\frac{\\partial \\boldsymbol{\\omega}_j}{\\partial \\dot q_i}$ (eq. 10 in space, each torque and angular velocity in its body's frame); reaction forces of ideal constraints do no virtual work.".to_string());
    } else {
        d.para("By virtual work, $Q_i = \\sum_k \\boldsymbol{F}_k^\\mathsf{T} \\frac{\\partial \\boldsymbol{r}_k}{\\partial q_i} + \\sum_j \\tau_j \\frac{\\partial \\theta_j}{\\partial q_i}$ (eq. 10); reaction forces of ideal constraints do no virtual work.".to_string());
    }
    for l in &eq.loads {
        load_section(&mut d, sys, l, &q, &qd);
    }
    if eq.loads.len() != 1 {
        let lines = q
            .iter()
            .zip(&eq.generalized_forces)
            .map(|(qi, &f)| format!("Q_{{{qi}}} &= {}", tex(ex, f)))
            .collect();
        d.para("In total:".to_string());
        d.math(lines);
    }

    d.heading("Lagrange's equations");
    if eq.form == eom_mech::Form::Working && sys.is_spatial() {
        d.para("$\\frac{d}{dt} \\frac{\\partial K}{\\partial \\dot q_i} - \\frac{\\partial K}{\\partial q_i} + \\frac{\\partial \\Pi}{\\partial q_i} = Q_i$ (eq. 9). These equations are too large for the canonical form, so their terms are not written out one by one: $M$ and $F$ follow from the bodies' partial velocities and partial angular velocities, $\\frac{d}{dt} \\frac{\\partial K}{\\partial \\dot q_i} - \\frac{\\partial K}{\\partial q_i} = \\sum_b m_b\\, \\ddot{\\boldsymbol{r}}_b \\cdot \\frac{\\partial \\dot{\\boldsymbol{r}}_b}{\\partial \\dot q_i} + \\left(I_b \\boldsymbol{\\alpha}_b + \\boldsymbol{\\omega}_b \\times I_b \\boldsymbol{\\omega}_b\\right) \\cdot \\frac{\\partial \\boldsymbol{\\omega}_b}{\\partial \\dot q_i}$ (Kane's equations with $u = \\dot q$), summed by composite inertias where a speed moves its bodies rigidly, kept as they are built (the working form).".to_string());
    } else if eq.form == eom_mech::Form::Working {
        d.para("$\\frac{d}{dt} \\frac{\\partial K}{\\partial \\dot q_i} - \\frac{\\partial K}{\\partial q_i} + \\frac{\\partial \\Pi}{\\partial q_i} = Q_i$ (eq. 9). These equations are too large for the canonical form, so their terms are not written out one by one: $M$ and $F$ follow from the bodies' velocities and accelerations, $\\frac{d}{dt} \\frac{\\partial K}{\\partial \\dot q_i} - \\frac{\\partial K}{\\partial q_i} = \\sum_b m_b\\, \\ddot{\\boldsymbol{r}}_b \\cdot \\frac{\\partial \\dot{\\boldsymbol{r}}_b}{\\partial \\dot q_i} + \\Theta_b\\, \\ddot\\theta_b \\frac{\\partial \\dot\\theta_b}{\\partial \\dot q_i}$, kept as they are built (the working form).".to_string());
    } else {
        d.para("$\\frac{d}{dt} \\frac{\\partial K}{\\partial \\dot q_i} - \\frac{\\partial K}{\\partial q_i} + \\frac{\\partial \\Pi}{\\partial q_i} = Q_i$ (eq. 9), term by term:".to_string());
    }
    for (i, t) in eq.lagrange_terms().unwrap_or_default().iter().enumerate() {
        d.para(format!("For ${}$:", q[i]));
        let mut lines = vec![
            format!("\\frac{{\\partial K}}{{\\partial {}}} &= {}", qd[i], tex(ex, t.dk_dqd)),
            format!(
                "\\frac{{d}}{{dt}} \\frac{{\\partial K}}{{\\partial {}}} &= {}",
                qd[i],
                tex(ex, t.ddt_dk_dqd)
            ),
            format!("\\frac{{\\partial K}}{{\\partial {}}} &= {}", q[i], tex(ex, t.dk_dq)),
            format!("\\frac{{\\partial \\Pi}}{{\\partial {}}} &= {}", q[i], tex(ex, t.dpi_dq)),
            format!("Q_{{{}}} &= {}", q[i], tex(ex, t.generalized_force)),
        ];
        if eq.system.speeds.is_empty() {
            lines.push(row_equation(eq, i));
        }
        d.math(lines);
    }

    equations_of_motion(&mut d, eq);
    d
}

/// What the state of `eq` is, as the opening paragraph of a report says it.
pub(crate) fn state_text(eq: &Equations) -> &'static str {
    if eq.constraints.is_some() {
        "$[q, u_i]$, the coordinates and the independent speeds (see the velocity constraints)"
    } else if eq.system.speeds.is_empty() {
        "$[q, \\dot q]$"
    } else {
        "$[q, w]$, the coordinates and the declared speeds"
    }
}

/// The title, and what every derivation starts from: parameters, coordinates and inputs,
/// definitions, loads, positions and velocities; `how` names the method.
pub(crate) fn head(eq: &Equations, how: &str) -> Document {
    let sys = &eq.system;
    let ex = &sys.exprs;
    let q: Vec<String> = sys.coordinates.iter().map(|c| ex.symbol_latex(c.symbol)).collect();
    let mut d = Document { title: format!("{} (`{}`)", sys.title, sys.name), blocks: Vec::new() };

    let state = state_text(eq);
    d.para(format!(
        "{how}. The generalized coordinates are {}; the state is {state}.",
        list(&q.iter().map(|s| format!("${s}$")).collect::<Vec<_>>())
    ));

    d.heading("Parameters");
    d.table(
        vec!["Symbol".into(), "Value".into(), "Unit".into(), "Description".into()],
        sys.parameters
            .iter()
            .map(|p| {
                vec![
                    format!("${}$", ex.symbol_latex(p.quantity.symbol)),
                    format!("{}", p.value),
                    unit(&p.quantity.unit),
                    p.quantity.description.clone(),
                ]
            })
            .collect(),
    );

    d.heading("Coordinates and inputs");
    let mut rows: Vec<Vec<String>> = sys
        .coordinates
        .iter()
        .map(|c| {
            vec![
                format!("${}$", ex.symbol_latex(c.symbol)),
                "coordinate".into(),
                c.unit.clone(),
                c.description.clone(),
            ]
        })
        .collect();
    let speeds = sys.speeds.iter().map(|u| (u, "speed"));
    rows.extend(speeds.chain(sys.inputs.iter().map(|u| (u, "input"))).map(|(u, kind)| {
        vec![
            format!("${}$", ex.symbol_latex(u.symbol)),
            kind.into(),
            u.unit.clone(),
            u.description.clone(),
        ]
    }));
    d.table(vec!["Symbol".into(), "Kind".into(), "Unit".into(), "Description".into()], rows);

    if !sys.definitions.is_empty() {
        d.heading("Definitions and constraints");
        for def in &sys.definitions {
            let name = eom_sym::name_to_latex(&def.name);
            let what = if def.description.is_empty() {
                String::new()
            } else {
                format!(": {}", def.description)
            };
            d.para(format!("${name} = {}${what}.", tex(ex, def.value)));
        }
    }

    d.heading("Loads");
    for l in &eq.loads {
        d.para(assumption(sys, l));
    }

    let planar = sys.planar;
    if planar {
        d.heading("Positions");
        d.para("Centre-of-mass positions and angles of the bodies (eq. 1):".to_string());
    } else {
        crate::space::frames_section(&mut d, eq);
        d.heading("Positions");
        d.para("Centre-of-mass positions of the bodies, ground components:".to_string());
    }
    let zero = ex.zero();
    let angle = |b: &eom_mech::Body| sys.angle(b).filter(|_| planar).map(|a| [zero, zero, a]);
    let rows =
        eq.bodies.iter().zip(&sys.bodies).map(|(t, b)| (t.name.as_str(), t.position, angle(b)));
    d.math(per_body(ex, planar, rows, "\\boldsymbol{r}", "\\theta"));

    d.heading("Velocities");
    if !planar {
        d.para("Velocities of the centres of mass (ground components) and angular velocities (each body's frame's components):".to_string());
    }
    let omega = if planar { "\\omega" } else { "\\boldsymbol{\\omega}" };
    let rows = eq.bodies.iter().map(|b| (b.name.as_str(), b.velocity, b.angular_velocity));
    d.math(per_body(ex, planar, rows, "\\dot{\\boldsymbol{r}}", omega));
    d
}

/// One aligned line per body for a vector of its centre (`vector_symbol`) and, where it
/// has one, of its rotation (`angular_symbol`), each subscripted with the body's name: in
/// a planar model `[x, y]` and the rotation's scalar about `z`, in space both 3-vectors.
pub(crate) fn per_body<'a>(
    ex: &Exprs,
    planar: bool,
    rows: impl Iterator<Item = (&'a str, [Id; 3], Option<[Id; 3]>)>,
    vector_symbol: &str,
    angular_symbol: &str,
) -> Vec<String> {
    let mut lines = Vec::new();
    for (name, v, w) in rows {
        let v = if planar { &v[..2] } else { &v[..] };
        lines.push(format!("{vector_symbol}{} &= {}", sub(name), vector(ex, v)));
        if let Some(w) = w {
            let w = if planar { tex(ex, w[2]) } else { vector(ex, &w) };
            lines.push(format!("{angular_symbol}{} &= {w}", sub(name)));
        }
    }
    lines
}

/// The result: `M`, `F`, `B` and `R`.
pub(crate) fn equations_of_motion(d: &mut Document, eq: &Equations) {
    let sys = &eq.system;
    let ex = &sys.exprs;
    if !sys.speeds.is_empty() {
        speeds_section(d, eq);
    }
    d.heading("Equations of motion");
    let qdd: Vec<String> = eq.state.speed_rates.iter().map(|&s| ex.symbol_latex(s)).collect();
    if sys.speeds.is_empty() {
        d.para(format!(
            "$M(q)\\, \\ddot q = F(q, \\dot q, u)$ with $\\ddot q = [{}]$:",
            qdd.join(", ")
        ));
    } else {
        d.para(format!(
            "$M(q)\\, \\dot w = F(q, w, u)$ in the declared speeds, $\\dot w = [{}]$: $M = \\partial^2 K / \\partial w\\, \\partial w$, the Hessian of the kinetic energy in the speeds, and $F = W^\\mathsf{{T}} (F_{{\\dot q}} - M_{{\\dot q}}\\, \\dot W w)$ from the equations in $\\dot q = W w$ (row $k$ the virtual power of the speed $w_k$, Kane's equations in those speeds):",
            qdd.join(", ")
        ));
    }
    let mut lines = vec![
        format!("M &= {}", matrix(ex, &eq.mass_matrix)),
        format!("F &= {}", vector(ex, &eq.forcing)),
    ];
    if let Some(b) = &eq.input_matrix
        && !sys.inputs.is_empty()
    {
        lines.push(format!("B = \\frac{{\\partial F}}{{\\partial u}} &= {}", matrix(ex, b)));
    }
    if !ex.is_zero(eq.dissipation) {
        lines.push(format!("R &= {}", tex(ex, eq.dissipation)));
    }
    d.math(lines);
    crate::constraints::section(d, eq);
}

/// The declared speeds and their kinematic equations `q̇ = W(q) w`.
pub(crate) fn speeds_section(d: &mut Document, eq: &Equations) {
    let sys = &eq.system;
    let ex = &sys.exprs;
    d.heading("Generalized speeds");
    let w: Vec<String> = sys
        .speeds
        .iter()
        .map(|s| {
            let what = if s.description.is_empty() {
                String::new()
            } else {
                format!(" ({})", s.description)
            };
            format!("${}${what}", ex.symbol_latex(s.symbol))
        })
        .collect();
    d.para(format!(
        "The model declares its own speeds {}, with the kinematic equations $\\dot q = W(q)\\, w$; the steps above are in $\\dot q$, and the equations of motion below in the speeds:",
        w.join(", ")
    ));
    let lines = sys
        .coordinates
        .iter()
        .zip(&eq.state.kinematic)
        .map(|(c, &k)| {
            let qd = format!("\\dot{{{}}}", ex.symbol_latex(c.symbol));
            format!("{qd} &= {}", tex(ex, k))
        })
        .collect();
    d.math(lines);
}

/// Row `i` of `M u̇ = F` as one aligned line, the zero entries of `M` left out.
pub(crate) fn row_equation(eq: &Equations, i: usize) -> String {
    let ex = &eq.system.exprs;
    let row: Vec<String> = (0..eq.dof())
        .filter(|&j| !ex.is_zero(eq.mass_matrix[i][j]))
        .map(|j| {
            format!(
                "\\left({}\\right) {}",
                tex(ex, eq.mass_matrix[i][j]),
                ex.symbol_latex(eq.state.speed_rates[j])
            )
        })
        .collect();
    format!("{} &= {}", row.join(" + "), tex(ex, eq.forcing[i]))
}

/// Whether a load is shown as in space: a force or torque of a spatial model.
fn in_space(sys: &eom_mech::System, l: &LoadTerms) -> bool {
    let empty = l.forces.is_empty() && l.torques.is_empty();
    !sys.planar && !empty
}

/// The physical assumption a load encodes, in words.
fn assumption(sys: &eom_mech::System, l: &LoadTerms) -> String {
    let ex = &sys.exprs;
    if in_space(sys, l) {
        return crate::space::assumption(ex, l);
    }
    match l.class {
        LoadClass::Torque => {
            let t = &l.torques[0];
            format!(
                "`{}`: the torque ${}$ acts on the {} alone; no other body takes a reaction torque.",
                l.name,
                tex(ex, t.torque[2]),
                t.body
            )
        }
        LoadClass::Motor => {
            let (a, b) = (&l.torques[0], &l.torques[1]);
            format!(
                "`{}`: a motor between the {} and the {}: its torque ${}$ drives the {}, and its reaction ${}$ acts on the {}, which holds the stator.",
                l.name,
                a.body,
                b.body,
                tex(ex, a.torque[2]),
                a.body,
                tex(ex, b.torque[2]),
                b.body
            )
        }
        LoadClass::Couple => format!(
            "`{}`: a force couple on the rim of a body (eq. 13), which is a torque on that body alone.",
            l.name
        ),
        LoadClass::Force => format!("`{}`: a force applied at a point.", l.name),
        LoadClass::Spring => format!("`{}`: a spring, which adds potential energy.", l.name),
        LoadClass::Damper => {
            format!("`{}`: a viscous damper, through a Rayleigh dissipation function.", l.name)
        }
        LoadClass::Generalized => format!("`{}`: a generalized force given directly.", l.name),
    }
}

pub(crate) fn load_section(
    d: &mut Document,
    sys: &eom_mech::System,
    l: &LoadTerms,
    q: &[String],
    qd: &[String],
) {
    let ex = &sys.exprs;
    if in_space(sys, l) {
        d.para(assumption(sys, l));
        d.math(crate::space::load_lines(ex, l, q, qd));
        return;
    }
    let qlines = |prefix: &dyn Fn(usize) -> String| -> Vec<String> {
        (0..q.len())
            .map(|i| format!("Q_{{{}}} &= {} = {}", q[i], prefix(i), tex(ex, l.generalized[i])))
            .collect()
    };
    match l.class {
        LoadClass::Torque | LoadClass::Motor => {
            d.para(assumption(sys, l));
            let lines = qlines(&|i| {
                l.torques
                    .iter()
                    .map(|t| {
                        format!(
                            "\\left({}\\right) \\frac{{\\partial \\theta{}}}{{\\partial {}}}",
                            tex(ex, t.torque[2]),
                            sub(&t.body),
                            q[i]
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(" + ")
            });
            d.math(lines);
        }
        LoadClass::Couple | LoadClass::Force => {
            d.para(format!("{} Its forces and their points of application:", assumption(sys, l)));
            let mut lines = Vec::new();
            for (k, f) in l.forces.iter().enumerate() {
                let n = k + 1;
                lines.push(format!(
                    "\\boldsymbol{{F}}_{{{n}}} &= {}, \\quad \\boldsymbol{{r}}_{{{n}}} = {}",
                    vector(ex, &f.force[..2]),
                    vector(ex, &f.point[..2])
                ));
            }
            lines.extend(qlines(&|i| {
                (1..=l.forces.len())
                    .map(|n| format!("\\boldsymbol{{F}}_{{{n}}}^\\mathsf{{T}} \\frac{{\\partial \\boldsymbol{{r}}_{{{n}}}}}{{\\partial {}}}", q[i]))
                    .collect::<Vec<_>>()
                    .join(" + ")
            }));
            d.math(lines);
            if l.class == LoadClass::Couple {
                d.para("The couple's forces cancel, but their virtual work does not: it is the torque times the virtual rotation (eq. 14).".to_string());
            }
        }
        LoadClass::Spring => {
            d.para(assumption(sys, l));
            if let Some(p) = l.potential {
                d.math(vec![format!("\\Pi{} &= {}", sub(&l.name), tex(ex, p))]);
            }
        }
        LoadClass::Damper => {
            d.para(format!(
                "{} It contributes $Q_i = -\\partial R / \\partial \\dot q_i$:",
                assumption(sys, l)
            ));
            let mut lines = Vec::new();
            if let Some(r) = l.dissipation {
                lines.push(format!("R{} &= {}", sub(&l.name), tex(ex, r)));
            }
            lines.extend(qlines(&|i| format!("-\\frac{{\\partial R}}{{\\partial {}}}", qd[i])));
            d.math(lines);
        }
        LoadClass::Generalized => {
            d.para(assumption(sys, l));
            let lines = (0..q.len())
                .filter(|&i| !ex.is_zero(l.generalized[i]))
                .map(|i| format!("Q_{{{}}} &= {}", q[i], tex(ex, l.generalized[i])))
                .collect();
            d.math(lines);
        }
    }
}

/// A unit string as upright math: `kg m^2` → `$\mathrm{kg\,m^{2}}$`.
fn unit(u: &str) -> String {
    if u.trim().is_empty() {
        return String::new();
    }
    let mut out = String::new();
    let mut chars = u.trim().chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '^' => {
                out.push_str("^{");
                while let Some(&d) = chars.peek() {
                    if d.is_ascii_digit() || d == '-' {
                        out.push(d);
                        chars.next();
                    } else {
                        break;
                    }
                }
                out.push('}');
            }
            ' ' | '*' | '·' => {
                while chars.peek() == Some(&' ') {
                    chars.next();
                }
                out.push_str("\\,");
            }
            c if c.is_ascii_alphanumeric() || c == '/' => out.push(c),
            _ => {}
        }
    }
    format!("$\\mathrm{{{out}}}$")
}

fn list(items: &[String]) -> String {
    match items.len() {
        0 => String::new(),
        1 => items[0].clone(),
        n => format!("{} and {}", items[..n - 1].join(", "), items[n - 1]),
    }
}
