//! Newton–Euler, the paper's section II.A: every body cut free, the reaction forces of
//! the joints and contacts as unknowns, `m r̈ = ΣF` and `Θ θ̈ = ΣM` per body (eq. 5, 6),
//! and the reactions eliminated (eq. 7, 8).
//!
//! Two things come out of the free-body equations:
//!
//! - **`M` and `F`**, by projecting the free-body equations on the coordinates: row `i` is
//!   `Σ_b (m r̈ − ΣF)·∂r_b/∂q_i + (Θ θ̈ − ΣM) ∂θ_b/∂q_i`. The reactions of ideal joints
//!   and contacts drop out of it (they do no virtual work; that they do is checked
//!   symbolically), what is left is Lagrange's equation (9) term for term, so `M` and `F`
//!   are the very nodes [`lagrange`](crate::lagrange) gives.
//! - **The reactions**, by elimination as in the paper: each reaction is solved from a
//!   free-body equation in which its coefficient is a number where there is one (else a
//!   parameter, else a symbolic pivot) and substituted into the others; the equations
//!   left are the paper's (7) and (8). Each reaction is then in terms of `q̈`, and for up
//!   to [`CRAMER_MAX`] coordinates `q̈ = M⁻¹F` is substituted by Cramer's rule, so it is
//!   an expression of `q`, `q̇` and `u`.

use std::collections::HashMap;

use eom_sym::{Exprs, Id, Node, Symbol, SymbolKind};

use crate::equations::{
    Axis, BodyForce, CRAMER_MAX, Derivation, FreeBody, FreeBodyEquation, FrictionCheck,
    NewtonTerms, PointCheck, Reaction, ReducedEquation, Substitution,
};
use crate::lagrange::{body_terms, input_matrix, load_terms};
use crate::system::{ContactKind, ReactionComponent};
use crate::{Body, Equations, LoadKind, MechError, Method, System};

/// What a kinematic problem is about, so that a caller (the model loader) can point at it.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Constraint {
    /// `system.joints[i]`.
    Joint(usize),
    /// `system.contacts[i]`.
    Contact(usize),
    /// `system.loads[i]` (a force whose point does not move with its body).
    Load(usize),
}

/// The velocity of the material point of `body` at `p`: `v + ω × (p − r)`, canonical.
fn material_velocity(ex: &mut Exprs, body: &Body, p: [Id; 2]) -> [Id; 2] {
    let vx = ex.dt(body.position[0]);
    let vy = ex.dt(body.position[1]);
    let v = match body.angle {
        None => [vx, vy],
        Some(a) => {
            let w = ex.dt(a);
            let dx = ex.sub(p[0], body.position[0]);
            let dy = ex.sub(p[1], body.position[1]);
            let wdy = ex.mul2(w, dy);
            let wdx = ex.mul2(w, dx);
            [ex.sub(vx, wdy), ex.add2(vy, wdx)]
        }
    };
    [ex.canonical(v[0]), ex.canonical(v[1])]
}

fn point_velocity(ex: &mut Exprs, p: [Id; 2]) -> [Id; 2] {
    let vx = ex.dt(p[0]);
    let vy = ex.dt(p[1]);
    [ex.canonical(vx), ex.canonical(vy)]
}

/// Whether `a = b` in value: by canonical form, or else numerically.
fn same(ex: &mut Exprs, a: Id, b: Id) -> bool {
    a == b || ex.equivalent(a, b).equal
}

fn vector_text(ex: &Exprs, v: [Id; 2]) -> String {
    format!("{}, {}", ex.to_text(v[0]), ex.to_text(v[1]))
}

/// The kinematic checks of joints, contacts and forces, with every problem found (empty:
/// the joints and contacts agree with the kinematics). Works on a copy of the store.
///
/// - a joint's point must move with both its bodies (`d/dt p = v + ω × (p − r)` for each,
///   zero for the ground), so that the two bodies meet there;
/// - a rolling contact's material point must be at rest, a sliding one's must not move
///   along the normal, and the contact point must stay at the ground's height;
/// - a force's point must move with the body it acts on.
pub fn check_constraints(system: &System) -> Vec<(Constraint, MechError)> {
    let mut ex = system.exprs.clone();
    constraint_checks(&mut ex, system).1
}

fn constraint_checks(
    ex: &mut Exprs,
    system: &System,
) -> (Vec<PointCheck>, Vec<(Constraint, MechError)>) {
    let mut checks = Vec::new();
    let mut problems = Vec::new();
    let zero = ex.zero();
    for (k, joint) in system.joints.iter().enumerate() {
        let vp = point_velocity(ex, joint.point);
        let mut check = PointCheck {
            of: joint.name.clone(),
            kind: "joint",
            point: joint.point,
            point_velocity: vp,
            body_velocities: Vec::new(),
        };
        let mut off = Vec::new();
        for slot in &joint.bodies {
            let (label, vb) = match slot {
                None => ("the ground".to_string(), [zero, zero]),
                Some(name) => match system.body(name) {
                    Ok(b) => (format!("body `{name}`"), material_velocity(ex, b, joint.point)),
                    Err(e) => {
                        problems.push((Constraint::Joint(k), e));
                        continue;
                    }
                },
            };
            check.body_velocities.push((slot.clone().unwrap_or_else(|| "ground".into()), vb));
            if !(same(ex, vp[0], vb[0]) && same(ex, vp[1], vb[1])) {
                off.push((label, vector_text(ex, vb)));
            }
        }
        if !off.is_empty() {
            problems.push((
                Constraint::Joint(k),
                MechError::JointInconsistent {
                    joint: joint.name.clone(),
                    point: vector_text(ex, joint.point),
                    point_velocity: vector_text(ex, vp),
                    bodies: off,
                },
            ));
        }
        checks.push(check);
    }
    for (k, contact) in system.contacts.iter().enumerate() {
        let body = match system.body(&contact.body) {
            Ok(b) => b,
            Err(e) => {
                problems.push((Constraint::Contact(k), e));
                continue;
            }
        };
        let vp = point_velocity(ex, contact.point);
        let vb = material_velocity(ex, body, contact.point);
        let kind = match contact.kind {
            ContactKind::Rolling => "rolling contact",
            ContactKind::Sliding => "sliding contact",
        };
        checks.push(PointCheck {
            of: contact.name.clone(),
            kind,
            point: contact.point,
            point_velocity: vp,
            body_velocities: vec![(contact.body.clone(), vb)],
        });
        if !same(ex, vp[1], zero) {
            problems.push((
                Constraint::Contact(k),
                MechError::ContactLeavesGround {
                    contact: contact.name.clone(),
                    height: ex.to_text(contact.point[1]),
                },
            ));
            continue;
        }
        let (ok, what) = match contact.kind {
            ContactKind::Rolling => (
                same(ex, vb[0], zero) && same(ex, vb[1], zero),
                "rolling without slip needs the contact point at rest",
            ),
            ContactKind::Sliding => {
                (same(ex, vb[1], zero), "sliding on the ground needs no velocity along its normal")
            }
        };
        if !ok {
            problems.push((
                Constraint::Contact(k),
                MechError::ContactSlips {
                    contact: contact.name.clone(),
                    body: contact.body.clone(),
                    what: what.to_string(),
                    velocity: vector_text(ex, vb),
                },
            ));
        }
    }
    for (k, load) in system.loads.iter().enumerate() {
        let LoadKind::Force { point, on: Some(on), .. } = &load.kind else { continue };
        let body = match system.body(on) {
            Ok(b) => b,
            Err(e) => {
                problems.push((Constraint::Load(k), e));
                continue;
            }
        };
        let vp = point_velocity(ex, *point);
        let vb = material_velocity(ex, body, *point);
        checks.push(PointCheck {
            of: load.name.clone(),
            kind: "force",
            point: *point,
            point_velocity: vp,
            body_velocities: vec![(on.clone(), vb)],
        });
        if !(same(ex, vp[0], vb[0]) && same(ex, vp[1], vb[1])) {
            problems.push((
                Constraint::Load(k),
                MechError::ForceOffBody {
                    load: load.name.clone(),
                    body: on.clone(),
                    point_velocity: vector_text(ex, vp),
                    body_velocity: vector_text(ex, vb),
                },
            ));
        }
    }
    (checks, problems)
}

/// A reaction unknown while the equations are set up.
struct Unknown {
    component: &'static str,
    of: String,
    spec: ReactionComponent,
    symbol: Symbol,
    id: Id,
}

impl Unknown {
    /// The force component: the unknown, or minus it.
    fn force(&self, ex: &mut Exprs) -> Id {
        if self.spec.negated { ex.neg(self.id) } else { self.id }
    }
}

/// `(p − r) × F` for a force at `p` on a body whose centre of mass is at `r`.
fn moment(ex: &mut Exprs, r: [Id; 2], p: [Id; 2], f: [Id; 2]) -> Id {
    let dx = ex.sub(p[0], r[0]);
    let dy = ex.sub(p[1], r[1]);
    let a = ex.mul2(dx, f[1]);
    let b = ex.mul2(dy, f[0]);
    let m = ex.sub(a, b);
    ex.canonical(m)
}

/// Adds a force at a point (`None`: at the centre of mass) to a free body.
fn push_force(
    ex: &mut Exprs,
    fb: &mut FreeBody,
    body: &Body,
    source: &str,
    reaction: bool,
    force: [Id; 2],
    point: Option<[Id; 2]>,
) {
    let force = [ex.canonical(force[0]), ex.canonical(force[1])];
    let moment = match (point, body.angle) {
        (Some(p), Some(_)) => moment(ex, body.position, p, force),
        _ => ex.zero(),
    };
    fb.forces.push(BodyForce { source: source.to_string(), reaction, force, point, moment });
}

/// The bodies `(a, b)` (`None`: the ground) whose relative angular velocity `ω_a − ω_b`
/// is `rate`, by canonical form: a spring's or damper's torque between them.
fn relative_rotation(
    ex: &mut Exprs,
    bodies: &[Body],
    rate: Id,
) -> Option<(Option<usize>, Option<usize>)> {
    let rate = ex.canonical(rate);
    let zero = ex.zero();
    let omega: Vec<Option<Id>> = bodies
        .iter()
        .map(|b| {
            b.angle.map(|a| {
                let w = ex.dt(a);
                ex.canonical(w)
            })
        })
        .collect();
    let slots: Vec<Option<usize>> = std::iter::once(None)
        .chain((0..bodies.len()).filter(|&i| omega[i].is_some()).map(Some))
        .collect();
    for &a in &slots {
        for &b in &slots {
            if a == b {
                continue;
            }
            let wa = a.and_then(|i| omega[i]).unwrap_or(zero);
            let wb = b.and_then(|i| omega[i]).unwrap_or(zero);
            let d = ex.sub(wa, wb);
            let diff = ex.sub(d, rate);
            if ex.canonical(diff) == zero {
                return Some((a, b));
            }
        }
    }
    None
}

/// The determinant of a small matrix by cofactor expansion, canonical.
fn determinant(ex: &mut Exprs, m: &[Vec<Id>]) -> Id {
    let d = match m.len() {
        0 => ex.one(),
        1 => m[0][0],
        _ => {
            let mut terms = Vec::with_capacity(m.len());
            for j in 0..m.len() {
                let minor: Vec<Vec<Id>> = m[1..]
                    .iter()
                    .map(|row| {
                        row.iter().enumerate().filter(|&(k, _)| k != j).map(|(_, &e)| e).collect()
                    })
                    .collect();
                let sub = determinant(ex, &minor);
                let t = ex.mul2(m[0][j], sub);
                terms.push(if j % 2 == 1 { ex.neg(t) } else { t });
            }
            ex.add(&terms)
        }
    };
    ex.canonical(d)
}

/// Derives the equations of motion of `system` by Newton–Euler (the paper's section II.A).
///
/// Needs every constraint of the kinematics as a joint or contact (3 free-body equations
/// per body with an angle, 2 per point mass, equal to the coordinates plus the reaction
/// unknowns), every force load with its body (`on`), and springs and dampers only as
/// torques between two bodies' angles; a generalized force has no free-body form.
pub fn newton(system: &System) -> Result<Equations, MechError> {
    if system.coordinates.is_empty() {
        return Err(MechError::NoCoordinates);
    }
    let mut sys = system.clone();
    let ex = &mut sys.exprs;
    let (checks, problems) = constraint_checks(ex, system);
    if let Some((_, e)) = problems.into_iter().next() {
        return Err(e);
    }
    let q: Vec<Symbol> = system.coordinates.iter().map(|c| c.symbol).collect();
    let qd: Vec<Symbol> = q.iter().map(|&s| ex.derivative(s, 1).expect("coordinate")).collect();
    let qdd: Vec<Symbol> = q.iter().map(|&s| ex.derivative(s, 2).expect("coordinate")).collect();
    let n = q.len();
    for b in &system.bodies {
        for (what, e) in [("mass", Some(b.mass)), ("inertia", b.inertia)] {
            if let Some(e) = e
                && q.iter().any(|&s| ex.contains(e, s))
            {
                return Err(MechError::VariableMass { body: b.name.clone(), what: what.into() });
            }
        }
    }

    // The unknowns: one plain symbol per reaction component.
    let mut unknowns: Vec<Unknown> = Vec::new();
    for j in &system.joints {
        for (spec, component) in j.reactions.iter().zip(["x", "y"]) {
            unknowns.push(unknown(ex, spec, component, &j.name)?);
        }
    }
    for c in &system.contacts {
        let components: &[&'static str] = match c.kind {
            ContactKind::Rolling => &["tangential", "normal"],
            ContactKind::Sliding => &["normal"],
        };
        if c.reactions.len() != components.len() {
            return Err(MechError::ReactionArity {
                of: c.name.clone(),
                expected: components.len(),
                found: c.reactions.len(),
            });
        }
        for (spec, &component) in c.reactions.iter().zip(components) {
            unknowns.push(unknown(ex, spec, component, &c.name)?);
        }
    }

    // The count: one unknown per free-body equation.
    let rigid = system.bodies.iter().filter(|b| b.angle.is_some()).count();
    let points = system.bodies.len() - rigid;
    let equations = 3 * rigid + 2 * points;
    let k = unknowns.len();
    if equations != n + k {
        return Err(MechError::ReactionCount(count_message(equations, rigid, points, n, k)));
    }

    let bodies = body_terms(ex, &system.bodies, system.gravity);
    let mut loads = Vec::with_capacity(system.loads.len());
    for load in &system.loads {
        loads.push(load_terms(ex, system, load, &q, &qd)?);
    }

    // Every body cut free: gravity, the applied loads, the reactions.
    let mut free: Vec<FreeBody> = Vec::with_capacity(system.bodies.len());
    for b in &system.bodies {
        let acc = |ex: &mut Exprs, e: Id| {
            let v = ex.dt(e);
            let a = ex.dt(v);
            ex.canonical(a)
        };
        let acceleration = [acc(ex, b.position[0]), acc(ex, b.position[1])];
        let angular_acceleration = b.angle.map(|a| acc(ex, a));
        let mut fb = FreeBody {
            body: b.name.clone(),
            mass: b.mass,
            inertia: b.inertia,
            acceleration,
            angular_acceleration,
            forces: Vec::new(),
            torques: Vec::new(),
        };
        let g = [ex.mul2(b.mass, system.gravity[0]), ex.mul2(b.mass, system.gravity[1])];
        if !(ex.is_zero(g[0]) && ex.is_zero(g[1])) {
            push_force(ex, &mut fb, b, "gravity", false, g, None);
        }
        free.push(fb);
    }
    let body_index = |name: &str| system.bodies.iter().position(|b| b.name == name);
    let mut applied_torques: Vec<(usize, String, Id)> = Vec::new();
    for (load, terms) in system.loads.iter().zip(&loads) {
        match &load.kind {
            LoadKind::Force { force, point, on } => {
                let on = on
                    .as_ref()
                    .ok_or_else(|| MechError::ForceWithoutBody { load: load.name.clone() })?;
                let i =
                    body_index(on).ok_or_else(|| MechError::UnknownBody { name: on.clone() })?;
                push_force(
                    ex,
                    &mut free[i],
                    &system.bodies[i],
                    &load.name,
                    false,
                    *force,
                    Some(*point),
                );
            }
            LoadKind::Couple { on, .. } => {
                let i =
                    body_index(on).ok_or_else(|| MechError::UnknownBody { name: on.clone() })?;
                for pf in &terms.forces {
                    push_force(
                        ex,
                        &mut free[i],
                        &system.bodies[i],
                        &load.name,
                        false,
                        pf.force,
                        Some(pf.point),
                    );
                }
            }
            LoadKind::Torque { .. } => {
                for t in &terms.torques {
                    let i = body_index(&t.body)
                        .ok_or_else(|| MechError::UnknownBody { name: t.body.clone() })?;
                    applied_torques.push((i, load.name.clone(), t.torque));
                }
            }
            LoadKind::Spring { stiffness, extension } => {
                let rate = ex.dt(*extension);
                let Some((a, b)) = relative_rotation(ex, &system.bodies, rate) else {
                    return Err(MechError::NoFreeBodyForm {
                        load: load.name.clone(),
                        kind: "spring".into(),
                        why: "its extension is not the difference of two bodies' angles (a torsional spring between them)".into(),
                    });
                };
                let t = ex.mul2(*stiffness, *extension);
                let minus = ex.neg(t);
                applied_torques.extend(a.map(|i| (i, load.name.clone(), minus)));
                applied_torques.extend(b.map(|i| (i, load.name.clone(), t)));
            }
            LoadKind::Damper { coefficient, rate } => {
                let Some((a, b)) = relative_rotation(ex, &system.bodies, *rate) else {
                    return Err(MechError::NoFreeBodyForm {
                        load: load.name.clone(),
                        kind: "damper".into(),
                        why: "its rate is not the relative angular velocity of two bodies (a rotary damper between them)".into(),
                    });
                };
                let t = ex.mul2(*coefficient, *rate);
                let minus = ex.neg(t);
                applied_torques.extend(a.map(|i| (i, load.name.clone(), minus)));
                applied_torques.extend(b.map(|i| (i, load.name.clone(), t)));
            }
            LoadKind::Generalized { .. } => {
                return Err(MechError::NoFreeBodyForm {
                    load: load.name.clone(),
                    kind: "generalized force".into(),
                    why: "it is given per coordinate, not as forces and torques on bodies".into(),
                });
            }
        }
    }
    for (i, source, t) in applied_torques {
        if system.bodies[i].angle.is_none() {
            return Err(MechError::BodyWithoutAngle {
                body: system.bodies[i].name.clone(),
                load: source,
            });
        }
        let t = ex.canonical(t);
        free[i].torques.push((source, t));
    }
    let mut u = 0;
    for j in &system.joints {
        let f = [unknowns[u].force(ex), unknowns[u + 1].force(ex)];
        u += 2;
        let minus = [ex.neg(f[0]), ex.neg(f[1])];
        for (slot, force) in j.bodies.iter().zip([minus, f]) {
            if let Some(name) = slot {
                let i = body_index(name).expect("checked");
                push_force(
                    ex,
                    &mut free[i],
                    &system.bodies[i],
                    &j.name,
                    true,
                    force,
                    Some(j.point),
                );
            }
        }
    }
    for c in &system.contacts {
        let zero = ex.zero();
        let f = match c.kind {
            ContactKind::Rolling => {
                let f = [unknowns[u].force(ex), unknowns[u + 1].force(ex)];
                u += 2;
                f
            }
            ContactKind::Sliding => {
                let f = [zero, unknowns[u].force(ex)];
                u += 1;
                f
            }
        };
        let i = body_index(&c.body).expect("checked");
        push_force(ex, &mut free[i], &system.bodies[i], &c.name, true, f, Some(c.point));
    }

    // The free-body equations (5), (6): per body x, y, rotation.
    let mut fbe: Vec<FreeBodyEquation> = Vec::with_capacity(equations);
    for (i, fb) in free.iter().enumerate() {
        for axis in [Axis::X, Axis::Y] {
            let c = if axis == Axis::X { 0 } else { 1 };
            let lhs = ex.mul2(fb.mass, fb.acceleration[c]);
            let parts: Vec<Id> = fb.forces.iter().map(|f| f.force[c]).collect();
            let rhs = ex.add(&parts);
            fbe.push(FreeBodyEquation {
                body: i,
                axis,
                lhs: ex.canonical(lhs),
                rhs: ex.canonical(rhs),
            });
        }
        if let Some(alpha) = fb.angular_acceleration {
            let lhs = match fb.inertia {
                Some(th) => ex.mul2(th, alpha),
                None => ex.zero(),
            };
            let mut parts: Vec<Id> = fb.forces.iter().map(|f| f.moment).collect();
            parts.extend(fb.torques.iter().map(|t| t.1));
            let rhs = ex.add(&parts);
            fbe.push(FreeBodyEquation {
                body: i,
                axis: Axis::Rotation,
                lhs: ex.canonical(lhs),
                rhs: ex.canonical(rhs),
            });
        }
    }
    let residuals: Vec<Id> = fbe
        .iter()
        .map(|e| {
            let r = ex.sub(e.lhs, e.rhs);
            ex.canonical(r)
        })
        .collect();

    // M and F: the free-body equations projected on each coordinate (virtual work).
    let zero = ex.zero();
    let no_reaction: HashMap<Id, Id> = unknowns.iter().map(|u| (u.id, zero)).collect();
    let no_acceleration: HashMap<Id, Id> = qdd.iter().map(|&s| (ex.sym(s), zero)).collect();
    let mut mass_matrix = vec![vec![zero; n]; n];
    let mut forcing = Vec::with_capacity(n);
    let mut generalized = Vec::with_capacity(n);
    for i in 0..n {
        let mut parts = Vec::new();
        let mut applied = Vec::new();
        for (e, &res) in fbe.iter().zip(&residuals) {
            let b = &system.bodies[e.body];
            let coordinate = match e.axis {
                Axis::X => b.position[0],
                Axis::Y => b.position[1],
                Axis::Rotation => b.angle.expect("a rotation equation has an angle"),
            };
            let d = ex.diff(coordinate, q[i]);
            if ex.is_zero(d) {
                continue;
            }
            parts.push(ex.mul2(res, d));
            // Q: the applied forces and torques alone (no gravity, no reactions).
            let fb = &free[e.body];
            let mut loads_here: Vec<Id> = Vec::new();
            for f in fb.forces.iter().filter(|f| !f.reaction && f.source != "gravity") {
                loads_here.push(match e.axis {
                    Axis::X => f.force[0],
                    Axis::Y => f.force[1],
                    Axis::Rotation => f.moment,
                });
            }
            if e.axis == Axis::Rotation {
                loads_here.extend(fb.torques.iter().map(|t| t.1));
            }
            let sum = ex.add(&loads_here);
            applied.push(ex.mul2(sum, d));
        }
        let residual = ex.add(&parts);
        let residual = ex.canonical(residual);
        for u in &unknowns {
            let c = ex.diff(residual, u.symbol);
            let c = ex.canonical(c);
            if !same(ex, c, zero) {
                return Err(MechError::ReactionDoesWork {
                    reaction: u.spec.name.clone(),
                    of: u.of.clone(),
                    coordinate: system.coordinates[i].name.clone(),
                });
            }
        }
        let residual = ex.subs(residual, &no_reaction);
        let residual = ex.canonical(residual);
        for (j, &a) in qdd.iter().enumerate() {
            let m = ex.diff(residual, a);
            mass_matrix[i][j] = ex.canonical(m);
        }
        let rest = ex.subs(residual, &no_acceleration);
        let f = ex.neg(rest);
        forcing.push(ex.canonical(f));
        let qi = ex.add(&applied);
        generalized.push(ex.canonical(qi));
    }

    // The reactions, eliminated one by one as in the paper.
    let elimination = eliminate(ex, &fbe, &residuals, &unknowns)?;

    // Cramer's rule: q̈ = M⁻¹F, for the reactions as expressions of q, q̇, u.
    let cramer = if n <= CRAMER_MAX {
        let det = determinant(ex, &mass_matrix);
        let numerators: Vec<Id> = (0..n)
            .map(|j| {
                let mj: Vec<Vec<Id>> = (0..n)
                    .map(|r| {
                        (0..n)
                            .map(|c| if c == j { forcing[r] } else { mass_matrix[r][c] })
                            .collect()
                    })
                    .collect();
                determinant(ex, &mj)
            })
            .collect();
        Some((det, numerators))
    } else {
        None
    };
    let mut reactions = Vec::with_capacity(k);
    let mut numerators = Vec::with_capacity(k);
    for (u, &value) in unknowns.iter().zip(&elimination.values) {
        let (v, num) = match &cramer {
            None => (None, None),
            Some((det, nums)) => {
                // λ = Σ a_j q̈_j + a_0 = (Σ a_j N_j + a_0 D) / D
                let mut terms = Vec::with_capacity(n + 1);
                for (j, &s) in qdd.iter().enumerate() {
                    let a = ex.diff(value, s);
                    terms.push(ex.mul2(a, nums[j]));
                }
                let a0 = ex.subs(value, &no_acceleration);
                terms.push(ex.mul2(a0, *det));
                let num = ex.add(&terms);
                let num = ex.canonical(num);
                let inv = ex.powi(*det, -1);
                (Some(ex.mul2(num, inv)), Some(num))
            }
        };
        numerators.push(num);
        reactions.push(Reaction {
            name: u.spec.name.clone(),
            symbol: u.symbol,
            of: u.of.clone(),
            component: u.component,
            negated: u.spec.negated,
            in_accelerations: value,
            value: v,
            numerator: num,
        });
    }

    // What rolling needs of friction: |F_T| / F_N (det M > 0 cancels).
    let mut friction = Vec::new();
    let mut at = 0;
    for c in &system.joints {
        at += c.reactions.len();
    }
    for c in &system.contacts {
        let m = c.reactions.len();
        if c.kind == ContactKind::Rolling {
            let force = |ex: &mut Exprs, r: &Reaction, e: Id| if r.negated { ex.neg(e) } else { e };
            let (rt, rn) = (&reactions[at], &reactions[at + 1]);
            let (t, nrm, in_acc) = match (&numerators[at], &numerators[at + 1]) {
                (Some(nt), Some(nn)) => (force(ex, rt, *nt), force(ex, rn, *nn), false),
                _ => (force(ex, rt, rt.in_accelerations), force(ex, rn, rn.in_accelerations), true),
            };
            let t2 = ex.powi(t, 2);
            let abs = ex.sqrt(t2);
            let ratio = ex.div(abs, nrm);
            let tangential = match rt.value {
                Some(v) => force(ex, rt, v),
                None => t,
            };
            let normal = match rn.value {
                Some(v) => force(ex, rn, v),
                None => nrm,
            };
            friction.push(FrictionCheck {
                contact: c.name.clone(),
                tangential,
                normal,
                ratio,
                in_accelerations: in_acc,
            });
        }
        at += m;
    }

    // K, Π, R as for Lagrange, for the consumers of `Equations`.
    let k_terms: Vec<Id> = bodies.iter().map(|b| b.kinetic_energy).collect();
    let kinetic = ex.add(&k_terms);
    let kinetic = ex.canonical(kinetic);
    let mut pi_terms: Vec<Id> = bodies.iter().map(|b| b.potential_energy).collect();
    pi_terms.extend(loads.iter().filter_map(|l| l.potential));
    let potential = ex.add(&pi_terms);
    let potential = ex.canonical(potential);
    let r_terms: Vec<Id> = loads.iter().filter_map(|l| l.dissipation).collect();
    let dissipation = ex.add(&r_terms);
    let dissipation = ex.canonical(dissipation);

    let input_matrix =
        input_matrix(ex, &forcing, &system.inputs.iter().map(|u| u.symbol).collect::<Vec<_>>());
    let newton = NewtonTerms {
        free_bodies: free,
        equations: fbe,
        checks,
        substitutions: elimination.substitutions,
        reduced: elimination.reduced,
        determinant: cramer.map(|c| c.0),
        friction,
    };
    let equations = Equations {
        velocities: qd,
        accelerations: qdd,
        mass_matrix,
        forcing,
        input_matrix,
        kinetic_energy: kinetic,
        potential_energy: potential,
        dissipation,
        generalized_forces: generalized,
        reactions,
        derivation: Derivation { bodies, loads, lagrange: Vec::new(), newton: Some(newton) },
        method: Method::Newton,
        system: sys,
    };
    crate::check::check(&equations)?;
    Ok(equations)
}

/// Declares a reaction's unknown as a plain symbol.
fn unknown(
    ex: &mut Exprs,
    spec: &ReactionComponent,
    component: &'static str,
    of: &str,
) -> Result<Unknown, MechError> {
    if ex.lookup(&spec.name).is_some() {
        return Err(MechError::Duplicate { name: spec.name.clone() });
    }
    let symbol = ex
        .declare(&spec.name, SymbolKind::Plain)
        .map_err(|_| MechError::Duplicate { name: spec.name.clone() })?;
    let id = ex.sym(symbol);
    Ok(Unknown { component, of: of.to_string(), spec: spec.clone(), symbol, id })
}

fn count_message(equations: usize, rigid: usize, points: usize, n: usize, k: usize) -> String {
    let what = format!(
        "Newton–Euler needs one unknown per free-body equation: {equations} equations (3 for each of {rigid} bodies with an angle, 2 for each of {points} point masses), but {n} coordinates and {k} reaction components make {}",
        n + k
    );
    if equations > n + k {
        let missing = equations - n - k;
        format!(
            "{what}: {missing} reaction component{} missing; every constraint the kinematics impose (a pivot, a wheel on the ground, a cart on its track) needs a [[joints]] or [[contacts]] entry",
            if missing == 1 { " is" } else { "s are" }
        )
    } else {
        format!(
            "{what}: {} reaction components too many; a joint or contact repeats a constraint, or one the kinematics do not impose",
            n + k - equations
        )
    }
}

struct Elimination {
    /// Per unknown, its value in terms of q̈.
    values: Vec<Id>,
    substitutions: Vec<Substitution>,
    reduced: Vec<ReducedEquation>,
}

/// How good a pivot is: a number, a parameter expression, anything else.
fn pivot_class(ex: &Exprs, c: Id) -> u8 {
    if ex.as_num(c).is_some() {
        0
    } else if ex.free_symbols(c).iter().all(|&s| ex.symbol_kind(s) == SymbolKind::Parameter) {
        1
    } else {
        2
    }
}

/// Gauss–Jordan on the free-body equations for the reactions: at each step the
/// (reaction, equation) pair with the best pivot (a number first) and the fewest other
/// reactions left in the equation, so that what is directly available is substituted first.
fn eliminate(
    ex: &mut Exprs,
    fbe: &[FreeBodyEquation],
    residuals: &[Id],
    unknowns: &[Unknown],
) -> Result<Elimination, MechError> {
    let k = unknowns.len();
    let mut rows: Vec<Option<Id>> = residuals.iter().map(|&r| Some(r)).collect();
    let mut values: Vec<Option<Id>> = vec![None; k];
    let mut depth: Vec<usize> = vec![0; k];
    let mut substitutions = Vec::with_capacity(k);
    let zero = ex.zero();
    for _ in 0..k {
        let mut best: Option<((u8, usize, usize, usize), Id)> = None;
        for (r, row) in rows.iter().enumerate() {
            let Some(row) = *row else { continue };
            let present: Vec<usize> = (0..k)
                .filter(|&j| values[j].is_none() && ex.contains(row, unknowns[j].symbol))
                .collect();
            for &j in &present {
                let c = ex.diff(row, unknowns[j].symbol);
                let c = ex.canonical(c);
                if c == zero {
                    continue;
                }
                let key = (pivot_class(ex, c), present.len() - 1, j, r);
                if best.as_ref().is_none_or(|(b, _)| key < *b) {
                    best = Some((key, c));
                }
            }
        }
        let Some(((_, _, j, r), pivot)) = best else {
            let j = (0..k).find(|&j| values[j].is_none()).expect("a reaction is left");
            return Err(MechError::ReactionUndetermined {
                reaction: unknowns[j].spec.name.clone(),
            });
        };
        let row = rows[r].take().expect("unused row");
        let solve = |ex: &mut Exprs, row: Id, c: Id| {
            let rest = ex.subs(row, &HashMap::from([(unknowns[j].id, zero)]));
            let inv = ex.powi(c, -1);
            let m1 = ex.int(-1);
            let v = ex.mul(&[m1, rest, inv]);
            ex.canonical(v)
        };
        let value = solve(ex, row, pivot);
        // As written: from the original equation, the other reactions kept.
        let c0 = ex.diff(residuals[r], unknowns[j].symbol);
        let c0 = ex.canonical(c0);
        let as_written = solve(ex, residuals[r], c0);
        depth[j] = 1
            + (0..k)
                .filter(|&i| {
                    i != j && values[i].is_some() && ex.contains(residuals[r], unknowns[i].symbol)
                })
                .map(|i| depth[i])
                .max()
                .unwrap_or(0);
        let map = HashMap::from([(unknowns[j].id, value)]);
        for slot in rows.iter_mut().chain(values.iter_mut()) {
            if let Some(e) = *slot {
                let s = ex.subs(e, &map);
                *slot = Some(ex.canonical(s));
            }
        }
        values[j] = Some(value);
        substitutions.push(Substitution { reaction: j, equation: r, pivot, as_written });
    }
    let values: Vec<Id> = values.into_iter().map(|v| v.expect("solved")).collect();
    let all: HashMap<Id, Id> = unknowns.iter().zip(&values).map(|(u, &v)| (u.id, v)).collect();
    let mut reduced: Vec<(usize, ReducedEquation)> = Vec::new();
    for (r, row) in rows.iter().enumerate() {
        if row.is_none() {
            continue;
        }
        let rhs = ex.subs(fbe[r].rhs, &all);
        let rhs = ex.canonical(rhs);
        let d = (0..k)
            .filter(|&i| ex.contains(residuals[r], unknowns[i].symbol))
            .map(|i| depth[i])
            .max()
            .unwrap_or(0);
        reduced.push((d, ReducedEquation { equation: r, rhs }));
    }
    reduced.sort_by_key(|(d, e)| (*d, e.equation));
    Ok(Elimination { values, substitutions, reduced: reduced.into_iter().map(|p| p.1).collect() })
}

/// How two derivations of the same system compare: `M` and `F` entry by entry.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Agreement {
    /// Whether every entry of `M` and `F` is equal.
    pub equal: bool,
    /// How that was decided: by canonical form (a proof) if every entry was, else
    /// numerically (with the fewest points any entry agreed at).
    pub method: eom_sym::Method,
    /// The entries that differ, e.g. `M[x][phi]`.
    pub differences: Vec<String>,
}

/// Compares the mass matrices and forcings of two derivations of one system (e.g.
/// Lagrange and Newton–Euler) with [`Exprs::equivalent`]: each store is separate, so the
/// second's expressions are rebuilt in a copy of the first's.
pub fn compare(a: &Equations, b: &Equations) -> Agreement {
    let mut ex = a.system.exprs.clone();
    let src = &b.system.exprs;
    let mut roots: Vec<Id> = b.mass_matrix.iter().flatten().copied().collect();
    roots.extend(&b.forcing);
    let memo = import(&mut ex, src, &roots);
    let names: Vec<&str> = a.system.coordinates.iter().map(|c| c.name.as_str()).collect();
    let mut pairs: Vec<(String, Id, Id)> = Vec::new();
    let n = a.dof().min(b.dof());
    for i in 0..n {
        for j in 0..n {
            pairs.push((
                format!("M[{}][{}]", names[i], names[j]),
                a.mass_matrix[i][j],
                memo[&b.mass_matrix[i][j]],
            ));
        }
    }
    for i in 0..n {
        pairs.push((format!("F[{}]", names[i]), a.forcing[i], memo[&b.forcing[i]]));
    }
    let mut differences = Vec::new();
    let mut canonical = true;
    let mut points = usize::MAX;
    for (what, x, y) in pairs {
        let v = ex.equivalent(x, y);
        if !v.equal {
            differences.push(what);
        }
        if let eom_sym::Method::Numeric { points: p } = v.method {
            canonical = false;
            points = points.min(p);
        }
    }
    if a.dof() != b.dof() {
        differences.push("the number of coordinates".to_string());
    }
    Agreement {
        equal: differences.is_empty(),
        method: if canonical {
            eom_sym::Method::Canonical
        } else {
            eom_sym::Method::Numeric { points }
        },
        differences,
    }
}

/// Rebuilds the expressions `roots` of `src` in `dst`, symbols matched by name and kind.
fn import(dst: &mut Exprs, src: &Exprs, roots: &[Id]) -> HashMap<Id, Id> {
    let mut memo: HashMap<Id, Id> = HashMap::new();
    for id in src.reachable(roots) {
        let new = match src.node(id).clone() {
            Node::Num(r) => dst.num(r),
            Node::Sym(s) => {
                let sym = match src.symbol_kind(s) {
                    SymbolKind::Derivative { of, order } => {
                        let base = import_symbol(dst, src, of);
                        dst.derivative(base, order).unwrap_or(base)
                    }
                    _ => import_symbol(dst, src, s),
                };
                dst.sym(sym)
            }
            Node::Add(ts) => {
                let ts: Vec<Id> = ts.iter().map(|t| memo[t]).collect();
                dst.add(&ts)
            }
            Node::Mul(fs) => {
                let fs: Vec<Id> = fs.iter().map(|f| memo[f]).collect();
                dst.mul(&fs)
            }
            Node::Pow(b, e) => dst.pow(memo[&b], memo[&e]),
            Node::Call(f, a) => dst.call(f, memo[&a]),
        };
        memo.insert(id, new);
    }
    memo
}

fn import_symbol(dst: &mut Exprs, src: &Exprs, s: Symbol) -> Symbol {
    let name = src.symbol_name(s);
    match dst.lookup(name) {
        Some(t) => t,
        None => {
            let kind = src.symbol_kind(s);
            // A name of another kind is taken: a fresh plain symbol keeps them apart.
            dst.declare(name, kind).unwrap_or_else(|_| {
                dst.declare(&format!("{name}'"), SymbolKind::Plain).expect("a fresh name")
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Contact, Joint, Load, lagrange};
    use eom_sym::Rational;

    fn rat(p: i64, q: i64) -> Rational {
        Rational::frac(p, q).expect("nonzero")
    }

    /// A pendulum: a rod on a fixed pivot.
    fn pendulum(pivot_at_end: bool) -> System {
        let mut sys = System::new("pendulum", "Pendulum");
        let m = sys.add_parameter("m", 1.0, "kg", "").unwrap();
        let l = sys.add_parameter("l", 1.0, "m", "").unwrap();
        let g = sys.add_parameter("g", 9.81, "m/s^2", "").unwrap();
        let th = sys.add_coordinate("theta", "rad", "").unwrap();
        let ex = &mut sys.exprs;
        let (s, c) = (ex.sin(th), ex.cos(th));
        let half = ex.num(rat(1, 2));
        let x = ex.mul(&[half, l, s]);
        let y = ex.mul(&[half, l, c]);
        let y = ex.neg(y);
        let twelfth = ex.num(rat(1, 12));
        let i = ex.mul(&[m, l, l, twelfth]);
        let down = ex.neg(g);
        let zero = ex.zero();
        sys.set_gravity([zero, down]);
        sys.add_body(Body {
            name: "rod".into(),
            mass: m,
            inertia: Some(i),
            position: [x, y],
            angle: Some(th),
            description: String::new(),
        })
        .unwrap();
        let point = if pivot_at_end { [zero, zero] } else { [x, y] };
        sys.add_joint(Joint::revolute("pivot", None, Some("rod"), point)).unwrap();
        sys
    }

    #[test]
    fn pendulum_agrees_with_lagrange_and_holds_its_weight() {
        let sys = pendulum(true);
        let a = lagrange(&sys).unwrap();
        let b = newton(&sys).unwrap();
        assert_eq!(
            a.system.exprs.to_text(a.mass_matrix[0][0]),
            b.system.exprs.to_text(b.mass_matrix[0][0])
        );
        let agreement = compare(&a, &b);
        assert!(agreement.equal && agreement.method == eom_sym::Method::Canonical, "{agreement:?}");
        // Hanging at rest: the pivot carries the weight.
        let fy = b.reaction("F_pivot_y").unwrap().value.unwrap();
        let ex = &b.system.exprs;
        let at = |s: Symbol| match ex.symbol_name(s) {
            "theta" => Some(0.0),
            _ => Some(sys.parameter_value(s).unwrap_or(0.0)),
        };
        assert!((ex.eval(fy, &at).unwrap() - 9.81).abs() < 1e-12);
    }

    #[test]
    fn a_pivot_off_the_rod_is_refused() {
        // A pivot at the centre of mass (which moves) contradicts a rod swinging about 0.
        let sys = pendulum(false);
        let e = newton(&sys).unwrap_err();
        assert!(
            matches!(&e, MechError::JointInconsistent { joint, .. } if joint == "pivot"),
            "{e}"
        );
    }

    #[test]
    fn missing_reactions_are_counted() {
        let mut sys = pendulum(true);
        sys.joints.clear();
        let e = newton(&sys).unwrap_err();
        assert!(e.to_string().contains("2 reaction components are missing"), "{e}");
    }

    #[test]
    fn generalized_forces_have_no_free_body() {
        let mut sys = pendulum(true);
        let one = sys.exprs.one();
        sys.add_load(Load {
            name: "push".into(),
            description: String::new(),
            kind: LoadKind::Generalized { coordinate: "theta".into(), value: one },
        });
        assert!(matches!(newton(&sys), Err(MechError::NoFreeBodyForm { .. })));
        assert!(lagrange(&sys).is_ok());
    }

    #[test]
    fn a_sliding_contact_that_sinks_is_refused() {
        let mut sys = pendulum(true);
        let p = sys.bodies[0].position;
        sys.add_contact(Contact::new("floor", ContactKind::Sliding, "rod", p)).unwrap();
        let problems = check_constraints(&sys);
        assert_eq!(problems.len(), 1);
        assert!(matches!(
            problems[0],
            (Constraint::Contact(0), MechError::ContactLeavesGround { .. })
        ));
    }
}
