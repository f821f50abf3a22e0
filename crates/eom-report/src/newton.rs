//! The derivation by Newton–Euler, step by step in the paper's order (section II.A): the
//! free bodies and their equations (5), (6), the reactions substituted, the equations left
//! (7), (8); then `M` and `F`, the reactions, and what rolling needs of friction.

use eom_mech::{
    Agreement, Axis, Contact, Equations, ForceOrigin, FreeBody, Joint, NewtonTerms, Reaction,
};
use eom_sym::{Exprs, Id, Node};

use crate::doc::{Block, Document};
use crate::steps::{matrix, sub, tex, vector};

/// A factor, parenthesized when it is a sum.
pub(crate) fn factor(ex: &Exprs, id: Id) -> String {
    match ex.node(id) {
        Node::Add(_) => format!("\\left({}\\right)", tex(ex, id)),
        _ => tex(ex, id),
    }
}

/// A reaction component as the force it is: `F_{x}` or `-F_{x}`.
pub(crate) fn signed(name: &str, negated: bool) -> String {
    let n = eom_sym::name_to_latex(name);
    if negated { format!("-{n}") } else { n }
}

fn list(items: &[String]) -> String {
    match items.len() {
        0 => String::new(),
        1 => items[0].clone(),
        n => format!("{} and {}", items[..n - 1].join(", "), items[n - 1]),
    }
}

/// How each body's acceleration components are written in the free-body equations:
/// `\ddot{x}` for a coordinate, `\ddot{\psi}` for a definition, `0` for none, else
/// `\ddot{x}_{rod}`; and whether that label needs its own line in the accelerations.
fn labels(eq: &Equations, fb: &FreeBody, body: usize) -> [(String, bool); 3] {
    let sys = &eq.system;
    let ex = &sys.exprs;
    let b = &sys.bodies[body];
    let label = |e: Option<Id>, acc: Option<Id>, generic: &str| -> (String, bool) {
        let (Some(e), Some(acc)) = (e, acc) else { return (String::new(), false) };
        if ex.is_zero(acc) {
            return ("0".to_string(), false);
        }
        if let Some(s) = ex.as_sym(e)
            && let Some(i) = sys.coordinates.iter().position(|c| c.symbol == s)
        {
            return (ex.symbol_latex(eq.state.speed_rates[i]), false);
        }
        if let Some(d) = sys.definitions.iter().find(|d| d.value == e) {
            return (format!("\\ddot{{{}}}", eom_sym::name_to_latex(&d.name)), true);
        }
        (format!("\\ddot{{{generic}}}{}", sub(&fb.body)), true)
    };
    [
        label(Some(b.position[0]), Some(fb.acceleration[0]), "x"),
        label(Some(b.position[1]), Some(fb.acceleration[1]), "y"),
        label(sys.angle(b), fb.angular_acceleration.map(|a| a[2]), "\\theta"),
    ]
}

/// The left-hand side of a free-body equation as the paper writes it: `m_w \ddot{x}`.
fn lhs_label(ex: &Exprs, fb: &FreeBody, axis: Axis, label: &str) -> String {
    let coefficient = match axis {
        Axis::Moment(_) => fb.inertia.map(|i| i[2][2]).filter(|&i| !ex.is_zero(i)),
        Axis::Force(_) => Some(fb.mass),
    };
    match coefficient {
        _ if label == "0" => "0".to_string(),
        None => "0".to_string(),
        Some(c) if ex.as_num(c).is_some_and(|r| r.is_one()) => label.to_string(),
        Some(c) => format!("{}\\, {label}", factor(ex, c)),
    }
}

/// Which of a planar body's labels (`x`, `y`, its angle) an equation's axis is.
fn axis_index(axis: Axis) -> usize {
    match axis {
        Axis::Force(a) => a.index(),
        Axis::Moment(_) => 2,
    }
}

/// `(N3)`: how the free-body equations are referred to.
pub(crate) fn tag(k: usize) -> String {
    format!("\\qquad (\\mathrm{{N}}{})", k + 1)
}

/// The blocks shared with the Lagrange report: parameters, coordinates, definitions, loads.
fn preamble(eq: &Equations) -> Vec<Block> {
    let lagrange = crate::steps::lagrange_document(eq);
    let end = lagrange
        .blocks
        .iter()
        .position(|b| matches!(b, Block::Heading(h) if h == "Positions"))
        .unwrap_or(lagrange.blocks.len());
    lagrange.blocks.into_iter().take(end).skip(1).collect()
}

pub(crate) fn newton_document(eq: &Equations) -> Document {
    let sys = &eq.system;
    let ex = &sys.exprs;
    let mut d = Document { title: format!("{} (`{}`)", sys.title, sys.name), blocks: Vec::new() };
    let q: Vec<String> =
        sys.coordinates.iter().map(|c| format!("${}$", ex.symbol_latex(c.symbol))).collect();
    let unknowns: Vec<String> =
        eq.reactions().iter().map(|r| format!("${}$", eom_sym::name_to_latex(&r.name))).collect();
    let (what, balance) = if sys.is_spatial() {
        (
            "reaction forces and moments",
            "$m\\, \\boldsymbol{a} = \\sum \\boldsymbol{F}$ and $\\boldsymbol{I}\\boldsymbol{\\alpha} + \\boldsymbol{\\omega} \\times \\boldsymbol{I}\\boldsymbol{\\omega} = \\sum \\boldsymbol{M}$",
        )
    } else {
        (
            "reaction forces",
            "$m\\, \\ddot{\\boldsymbol{r}} = \\sum \\boldsymbol{F}$ and $\\Theta\\, \\ddot\\theta = \\sum M$",
        )
    };
    d.para(format!(
        "Derivation by Newton–Euler (free bodies): every body is cut free and its joints and contacts are replaced by their {what} {}, unknowns of the free-body equations {balance} about the centre of mass; eliminating the reactions leaves the equations of motion. The generalized coordinates are {}; the state is {}.",
        list(&unknowns),
        list(&q),
        crate::steps::state_text(eq)
    ));
    d.blocks.extend(preamble(eq));
    newton_blocks(&mut d, eq);
    d
}

/// The Newton–Euler sections proper (after the shared preamble).
pub(crate) fn newton_blocks(d: &mut Document, eq: &Equations) {
    let Some(nt) = eq.newton_terms() else {
        d.para("(No Newton–Euler derivation recorded.)".to_string());
        return;
    };

    if eq.system.planar {
        planar_blocks(d, eq, nt);
    } else {
        crate::newton_space::blocks(d, eq, nt);
    }
    elimination_blocks(d, eq, nt);
}

/// The planar sections: joints and contacts, kinematic checks, accelerations, free bodies.
fn planar_blocks(d: &mut Document, eq: &Equations, nt: &NewtonTerms) {
    joints_and_contacts(d, eq);
    kinematic_checks(d, eq, nt);
    accelerations(d, eq, nt);
    free_body_equations(d, eq, nt);
}

/// "Joints and contacts": a paragraph for each, naming the reactions it transmits.
fn joints_and_contacts(d: &mut Document, eq: &Equations) {
    let sys = &eq.system;
    let ex = &sys.exprs;
    let reactions = eq.reactions();
    d.heading("Joints and contacts");
    let mut r = 0;
    for j in &sys.joints {
        d.para(joint(ex, j, &reactions[r], &reactions[r + 1]));
        r += j.reactions.len();
    }
    for c in &sys.contacts {
        let (line, used) = contact(ex, c, &reactions[r..]);
        r += used;
        d.para(line);
    }
}

/// A revolute joint's paragraph: the bodies it joins, where, and the force `[a, b]` it
/// transmits.
fn joint(ex: &Exprs, j: &Joint, a: &Reaction, b: &Reaction) -> String {
    let name = |s: &Option<String>| s.clone().unwrap_or_else(|| "ground".to_string());
    let f = format!(
        "\\begin{{bmatrix}} {} \\\\ {} \\end{{bmatrix}}",
        signed(&a.name, a.negated),
        signed(&b.name, b.negated)
    );
    let minus = format!(
        "\\begin{{bmatrix}} {} \\\\ {} \\end{{bmatrix}}",
        signed(&a.name, !a.negated),
        signed(&b.name, !b.negated)
    );
    let (first, second) = (name(&j.bodies[0]), name(&j.bodies[1]));
    let on_first = if j.bodies[0].is_some() {
        format!(" and ${minus}$ to the {first}")
    } else {
        " (the ground takes the opposite)".to_string()
    };
    let what =
        if j.description.is_empty() { String::new() } else { format!(" {}.", j.description) };
    format!(
        "`{}`: a revolute joint between the {first} and the {second} at ${}$. It transmits the force ${f}$ to the {second}{on_first}, and no torque.{what}",
        j.name,
        vector(ex, &j.point[..2]),
    )
}

/// A contact's paragraph, its reactions the first of `reactions`, and how many it has
/// (two rolling, one sliding).
fn contact(ex: &Exprs, c: &Contact, reactions: &[Reaction]) -> (String, usize) {
    let what =
        if c.description.is_empty() { String::new() } else { format!(" {}.", c.description) };
    match c.kind {
        eom_mech::ContactKind::Rolling => {
            let (t, n) = (&reactions[0], &reactions[1]);
            let line = format!(
                "`{}`: the {} rolls without slip on the flat ground, touching it at ${}$. The ground pushes it with the tangential force ${}$ (static friction, along $x$) and the normal force ${}$ (along $y$).{what}",
                c.name,
                c.body,
                vector(ex, &c.point[..2]),
                signed(&t.name, t.negated),
                signed(&n.name, n.negated)
            );
            (line, 2)
        }
        eom_mech::ContactKind::Sliding => {
            let n = &reactions[0];
            let line = format!(
                "`{}`: the {} slides without friction on the flat ground at ${}$. The ground pushes it with the normal force ${}$ (along $y$) alone.{what}",
                c.name,
                c.body,
                vector(ex, &c.point[..2]),
                signed(&n.name, n.negated)
            );
            (line, 1)
        }
    }
}

/// "Kinematic checks": at each joint and contact, the velocities of its point from the
/// bodies' rigid motions.
fn kinematic_checks(d: &mut Document, eq: &Equations, nt: &NewtonTerms) {
    let ex = &eq.system.exprs;
    d.heading("Kinematic checks");
    d.para("The joints and contacts agree with the kinematics: the velocity of each point from each body's rigid motion, $\\boldsymbol{v}_b(\\boldsymbol{p}) = \\dot{\\boldsymbol{r}}_b + \\omega_b \\times (\\boldsymbol{p} - \\boldsymbol{r}_b)$, is the velocity of the joint's point (the bodies meet there), zero at a rolling contact, without normal component at a sliding one. So the reactions do no virtual work.".to_string());
    let mut lines = Vec::new();
    for c in &nt.checks {
        let mut parts = Vec::new();
        if !c.kind.is_contact() {
            parts.push(format!(
                "\\dot{{\\boldsymbol{{p}}}}{} = {}",
                sub(&c.of),
                vector(ex, &c.point_velocity[..2])
            ));
        }
        for (b, v) in &c.body_velocities {
            parts.push(format!(
                "\\boldsymbol{{v}}{}(\\boldsymbol{{p}}{}) = {}",
                sub(b),
                sub(&c.of),
                vector(ex, &v[..2])
            ));
        }
        lines.push(format!(
            "&{} \\qquad \\text{{({} {})}}",
            parts.join(", \\quad "),
            c.kind.name(),
            c.of.replace('_', "\\_")
        ));
    }
    d.math(lines);
}

/// "Accelerations": those of the bodies' positions and angles that are not a coordinate's
/// own (eq. 1).
fn accelerations(d: &mut Document, eq: &Equations, nt: &NewtonTerms) {
    let ex = &eq.system.exprs;
    d.heading("Accelerations");
    d.para(
        "The second time derivatives of the positions and angles (eq. 1), in terms of $\\ddot q$:"
            .to_string(),
    );
    let mut lines = Vec::new();
    for (i, fb) in nt.free_bodies.iter().enumerate() {
        let l = labels(eq, fb, i);
        let values = [
            Some(fb.acceleration[0]),
            Some(fb.acceleration[1]),
            fb.angular_acceleration.map(|a| a[2]),
        ];
        for ((label, own), value) in l.iter().zip(values) {
            if *own && let Some(v) = value {
                lines.push(format!("{label} &= {}", tex(ex, v)));
            }
        }
    }
    if lines.is_empty() {
        d.para("(All are accelerations of the coordinates themselves.)".to_string());
    }
    d.math(lines);
}

/// "Free-body equations": per body what acts on it, its free-body diagram and its
/// equations (5), (6), numbered (N1), (N2), … in order.
fn free_body_equations(d: &mut Document, eq: &Equations, nt: &NewtonTerms) {
    let ex = &eq.system.exprs;
    d.heading("Free-body equations");
    d.para("Per body $m\\, \\ddot{\\boldsymbol{r}} = \\sum \\boldsymbol{F}$ (gravity, the applied loads, the reactions) and $\\Theta\\, \\ddot\\theta = \\sum M$, the moments $(\\boldsymbol{p} - \\boldsymbol{r}) \\times \\boldsymbol{F}$ of the forces about the centre of mass plus the torques (the paper's eq. 5, 6):".to_string());
    let mut k = 0;
    for (i, fb) in nt.free_bodies.iter().enumerate() {
        let sources = acting_on(fb);
        d.para(format!(
            "Body `{}`: {}.",
            fb.body,
            if sources.is_empty() { "no forces".to_string() } else { list(&sources) }
        ));
        d.math(free_body_diagram(ex, fb, eq.system.bodies[i].frame.is_some()));
        let l = labels(eq, fb, i);
        let mut lines = Vec::new();
        while k < nt.equations.len() && nt.equations[k].body == i {
            let e = &nt.equations[k];
            let label = &l[axis_index(e.axis)].0;
            lines.push(format!(
                "{} &= {}{}",
                lhs_label(ex, fb, e.axis, label),
                tex(ex, e.rhs),
                tag(k)
            ));
            k += 1;
        }
        d.math(lines);
    }
}

/// What acts on a free body, each once, in words: reactions, gravity, loads, torques.
fn acting_on(fb: &FreeBody) -> Vec<String> {
    let mut sources: Vec<String> = Vec::new();
    for f in &fb.forces {
        let s = match f.origin {
            ForceOrigin::Reaction => format!("the reaction of `{}`", f.source),
            ForceOrigin::Gravity => "gravity".to_string(),
            ForceOrigin::Load => format!("`{}`", f.source),
        };
        if !sources.contains(&s) {
            sources.push(s);
        }
    }
    sources.extend(fb.torques.iter().map(|t| format!("the torque of `{}`", t.source)));
    sources
}

/// The free-body diagram as lines: every force, where it acts and (on a rigid body) its
/// moment; the torques.
fn free_body_diagram(ex: &Exprs, fb: &FreeBody, rigid: bool) -> Vec<String> {
    let mut lines = Vec::new();
    for (n, f) in fb.forces.iter().enumerate() {
        let twins = fb.forces.iter().filter(|g| g.source == f.source).count();
        let label = if twins > 1 {
            let k = fb.forces[..n].iter().filter(|g| g.source == f.source).count() + 1;
            format!("{},{k}", f.source)
        } else {
            f.source.clone()
        };
        let mut line = format!("\\boldsymbol{{F}}{} &= {}", sub(&label), vector(ex, &f.force[..2]));
        if let Some(p) = f.point {
            line.push_str(&format!(" \\text{{ at }} {}", vector(ex, &p[..2])));
        }
        if rigid && f.point.is_some() {
            line.push_str(&format!(
                ", \\quad (\\boldsymbol{{p}} - \\boldsymbol{{r}}) \\times \\boldsymbol{{F}} = {}",
                tex(ex, f.moment[2])
            ));
        }
        lines.push(line);
    }
    for t in &fb.torques {
        lines.push(format!("\\tau{} &= {}", sub(&t.source), tex(ex, t.torque[2])));
    }
    lines
}

/// How a free-body equation's left-hand side is shown among the equations left.
fn shown_lhs(eq: &Equations, nt: &NewtonTerms, e: &eom_mech::FreeBodyEquation) -> String {
    let ex = &eq.system.exprs;
    if !eq.system.planar {
        return crate::newton_space::lhs_label(ex, nt, e);
    }
    let fb = &nt.free_bodies[e.body];
    let (label, own) = labels(eq, fb, e.body)[axis_index(e.axis)].clone();
    let shown = lhs_label(ex, fb, e.axis, &label);
    if own { format!("{shown} = {}", tex(ex, e.lhs)) } else { shown }
}

/// The sections every model shares: the elimination, the equations left, the equations
/// of motion, the reactions.
fn elimination_blocks(d: &mut Document, eq: &Equations, nt: &NewtonTerms) {
    let sys = &eq.system;
    let ex = &sys.exprs;
    d.heading("Eliminating the reactions");
    d.para("Each reaction is solved from a free-body equation in which its coefficient is a number (where there is one) and substituted into the others, in $\\ddot q$ with eq. (1) differentiated twice:".to_string());
    let mut lines = Vec::new();
    for s in &nt.substitutions {
        let r = &eq.reactions()[s.reaction];
        let name = eom_sym::name_to_latex(&r.name);
        let pivot = if ex.as_num(s.pivot).is_some() {
            "}".to_string()
        } else {
            format!(", dividing by }} {} \\text{{, which must not vanish}}", tex(ex, s.pivot))
        };
        let mut line = format!("{name} &= {}", tex(ex, s.as_written));
        if s.as_written != r.in_accelerations {
            line.push_str(&format!(" \\\\ &= {}", tex(ex, r.in_accelerations)));
        }
        line.push_str(&format!(" \\qquad \\text{{from (N{}){pivot}", s.equation + 1));
        lines.push(line);
    }
    d.math(lines);

    d.heading("The equations left");
    d.para("The free-body equations not used for a reaction, every reaction substituted (the paper's eq. 7, 8), simplest first:".to_string());
    let mut lines = Vec::new();
    for r in &nt.reduced {
        let lhs = shown_lhs(eq, nt, &nt.equations[r.equation]);
        lines.push(format!("{lhs} &= {}{}", tex(ex, r.rhs), tag(r.equation)));
    }
    d.math(lines);

    if !sys.speeds.is_empty() {
        crate::steps::speeds_section(d, eq);
    }
    d.heading("Equations of motion");
    let qdd: Vec<String> = eq.state.speed_rates.iter().map(|&s| ex.symbol_latex(s)).collect();
    let projection = if sys.is_spatial() {
        "$\\sum_b (m_b \\boldsymbol{a}_b - \\sum \\boldsymbol{F}) \\cdot \\frac{\\partial \\boldsymbol{v}_b}{\\partial \\dot q_i} + (\\boldsymbol{I}_b\\boldsymbol{\\alpha}_b + \\boldsymbol{\\omega}_b \\times \\boldsymbol{I}_b\\boldsymbol{\\omega}_b - \\sum \\boldsymbol{M}) \\cdot \\frac{\\partial \\boldsymbol{\\omega}_b}{\\partial \\dot q_i} = 0$"
    } else {
        "$\\sum_b (m_b \\ddot{\\boldsymbol{r}}_b - \\sum \\boldsymbol{F}) \\cdot \\frac{\\partial \\boldsymbol{r}_b}{\\partial q_i} + (\\Theta_b \\ddot\\theta_b - \\sum M) \\frac{\\partial \\theta_b}{\\partial q_i} = 0$"
    };
    if sys.speeds.is_empty() {
        d.para(format!(
            "The free-body equations projected on each coordinate, {projection}: the reactions drop out (they do no virtual work), and row $i$ is Lagrange's equation (9) for $q_i$. $M(q)\\, \\ddot q = F(q, \\dot q, u)$ with $\\ddot q = [{}]$:",
            qdd.join(", ")
        ));
    } else {
        d.para(format!(
            "The free-body equations projected on each coordinate, {projection}: the reactions drop out (they do no virtual work), and row $i$ is Lagrange's equation (9) for $q_i$. Combined by $W^\\mathsf{{T}}$, the rows for the declared speeds (below) are $M(q)\\, \\dot w = F(q, w, u)$ with $\\dot w = [{}]$, $M = \\partial^2 K / \\partial w\\, \\partial w$:",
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
    d.math(lines);

    reactions_section(d, eq, nt);
}

fn reactions_section(d: &mut Document, eq: &Equations, nt: &NewtonTerms) {
    let ex = &eq.system.exprs;
    d.heading("Reactions");
    let mut lines = Vec::new();
    match nt.determinant {
        Some(det) => {
            let speeds = if eq.system.speeds.is_empty() {
                "$\\dot q$"
            } else {
                "the declared speeds $w$ (with $\\dot q = W w$; $M$ here is the mass matrix in $\\dot q$)"
            };
            d.para(format!("With $\\ddot q = M^{{-1}} F$ by Cramer's rule, each reaction as a function of $q$, {speeds} and $u$, over the determinant $D = \\det M > 0$:"));
            lines.push(format!("D &= {}", tex(ex, det)));
            for r in eq.reactions() {
                if let Some(v) = r.numerator {
                    lines.push(format!(
                        "D\\, {} &= {}",
                        eom_sym::name_to_latex(&r.name),
                        tex(ex, v)
                    ));
                }
            }
        }
        None => {
            let why = if eq.state.n_coordinates() > eom_mech::CRAMER_MAX {
                format!("With more than {} coordinates", eom_mech::CRAMER_MAX)
            } else {
                "Multiplied out, Cramer's rule would pass its bound here, so".to_string()
            };
            d.para(format!(
                "{why} $M$ is not inverted symbolically: each reaction in terms of $\\ddot q$, to be evaluated with the $\\ddot q$ of a simulation:"
            ));
            for r in eq.reactions() {
                lines.push(format!(
                    "{} &= {}",
                    eom_sym::name_to_latex(&r.name),
                    tex(ex, r.in_accelerations)
                ));
            }
        }
    }
    d.math(lines);
    if nt.friction.is_empty() {
        return;
    }
    d.heading("Rolling check");
    for f in &nt.friction {
        let contact = eq.system.contacts.iter().find(|c| c.name == f.contact);
        let body = contact.map_or("body", |c| c.body.as_str());
        let (t, n) = match eq.reactions().iter().position(|r| r.of == f.contact) {
            Some(i) => (
                signed(&eq.reactions()[i].name, eq.reactions()[i].negated),
                signed(&eq.reactions()[i + 1].name, eq.reactions()[i + 1].negated),
            ),
            None => ("F_T".to_string(), "F_N".to_string()),
        };
        let vars = if f.in_accelerations {
            "$q$, $\\dot q$, $\\ddot q$ and $u$"
        } else {
            "$q$, $\\dot q$ and $u$"
        };
        d.para(format!(
            "`{}`: the {body} rolls without slip as long as the ground pushes it, ${n} > 0$, and static friction suffices, $\\mu \\ge |{t}| / {n}$: the friction coefficient rolling needs, a function of {vars} (with $\\det M > 0$ cancelled):",
            f.contact
        ));
        d.math(vec![format!("\\frac{{|{t}|}}{{{n}}} &= {}", tex(ex, f.ratio))]);
    }
}

/// The verdict of comparing Lagrange and Newton–Euler, in words.
/// The verdict of comparing the derivations of methods `a` and `b`, one sentence.
pub(crate) fn verdict_between(a: &Agreement, x: eom_mech::Method, y: eom_mech::Method) -> String {
    let (x, y) = (method_title(x), method_title(y));
    let how = match a.method {
        eom_sym::Method::Canonical => "by canonical form, entry by entry (a proof)".to_string(),
        eom_sym::Method::Randomized { draws, error_log2 } => format!(
            "by canonical form where it is small enough, else exactly, by evaluation over the integers modulo 2^61 − 1 at {draws} or more independent random points (a randomized proof{})",
            if error_log2 == i32::MIN {
                String::new()
            } else {
                format!(": the chance that an entry called equal is not is at most 2^{error_log2}")
            }
        ),
        eom_sym::Method::Numeric { points } => format!(
            "numerically, at {points} random points for the entries whose canonical forms differ (evidence, not a proof)"
        ),
    };
    if a.equal {
        format!("{x} and {y} agree: M and F are equal, {how}.")
    } else {
        format!("{x} and {y} differ in {}, decided {how}.", a.differences.join(", "))
    }
}

/// A method's name in a sentence.
pub(crate) fn method_title(m: eom_mech::Method) -> &'static str {
    match m {
        eom_mech::Method::Lagrange => "Lagrange",
        eom_mech::Method::Newton => "Newton–Euler",
        eom_mech::Method::Kane => "Kane's method",
    }
}

/// The verdict of comparing Lagrange and Newton–Euler, one sentence.
pub(crate) fn verdict(a: &Agreement) -> String {
    verdict_between(a, eom_mech::Method::Lagrange, eom_mech::Method::Newton)
}

/// Both derivations in one document, and the verdict.
pub(crate) fn both_document(l: &Equations, n: &Equations, a: &Agreement) -> Document {
    let mut d = crate::steps::lagrange_document(l);
    d.heading("Newton–Euler");
    d.para("The same system by Newton–Euler: the free bodies, the reactions of the joints and contacts, their elimination.".to_string());
    newton_blocks(&mut d, n);
    d.heading("Comparison");
    d.para(verdict(a));
    d
}

/// The reactions and the rolling check as text lines, for [`crate::text`].
pub(crate) fn text_extra(eq: &Equations) -> String {
    let ex = &eq.system.exprs;
    let mut out = String::new();
    let Some(nt) = eq.newton_terms() else { return out };
    if nt.determinant.is_some() && !eq.system.speeds.is_empty() {
        out.push_str("# reactions, in terms of q, the declared speeds w, u\n");
    } else if nt.determinant.is_some() {
        out.push_str("# reactions, in terms of q, dot(q), u\n");
    } else if eq.state.n_coordinates() > eom_mech::CRAMER_MAX {
        out.push_str(&format!(
            "# reactions, in terms of ddot(q) (more than {} coordinates)\n",
            eom_mech::CRAMER_MAX
        ));
    } else {
        out.push_str(
            "# reactions, in terms of ddot(q) (Cramer's rule too large to multiply out)\n",
        );
    }
    for r in eq.reactions() {
        out.push_str(&format!(
            "{} = {}\n",
            r.name,
            ex.to_text(r.value.unwrap_or(r.in_accelerations))
        ));
    }
    for f in &nt.friction {
        out.push_str(&format!("# rolling needs mu >= |F_T|/F_N at contact {}\n", f.contact));
        out.push_str(&format!("mu[{}] = {}\n", f.contact, ex.to_text(f.ratio)));
    }
    out
}
