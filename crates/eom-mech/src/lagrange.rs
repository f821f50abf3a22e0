//! Lagrange's equations (9): energies of the bodies, virtual work of the loads, and the
//! mass matrix and forcing that follow.

use std::collections::HashMap;

use eom_sym::{Exprs, Id, Symbol};

use crate::equations::{BodyTerms, BodyTorque, Derivation, LagrangeTerms, LoadTerms, PointForce};
use crate::inertial::product;
use crate::{Equations, Load, LoadKind, MechError, Method, System};

/// Derives the equations of motion of `system` by Lagrange's equations (9).
pub fn lagrange(system: &System) -> Result<Equations, MechError> {
    if system.coordinates.is_empty() {
        return Err(MechError::NoCoordinates);
    }
    let mut sys = system.clone();
    let ex = &mut sys.exprs;
    let q: Vec<Symbol> = system.coordinates.iter().map(|c| c.symbol).collect();
    let qd: Vec<Symbol> = q.iter().map(|&s| ex.derivative(s, 1).expect("coordinate")).collect();
    let qdd: Vec<Symbol> = q.iter().map(|&s| ex.derivative(s, 2).expect("coordinate")).collect();
    let n = q.len();

    let bodies = body_terms(ex, &system.bodies, system.gravity);
    let mut loads = Vec::with_capacity(system.loads.len());
    for load in &system.loads {
        loads.push(load_terms(ex, system, load, &q, &qd)?);
    }

    let k_terms: Vec<Id> = bodies.iter().map(|b| b.kinetic_energy).collect();
    // Sums of canonical expressions are canonical as they are (`add` collects like terms).
    let k = ex.add(&k_terms);
    let mut pi_terms: Vec<Id> = bodies.iter().map(|b| b.potential_energy).collect();
    pi_terms.extend(loads.iter().filter_map(|l| l.potential));
    let pi = ex.add(&pi_terms);
    let r_terms: Vec<Id> = loads.iter().filter_map(|l| l.dissipation).collect();
    let dissipation = ex.add(&r_terms);

    // Generalized forces, eq. (10), summed over the loads.
    let mut generalized = Vec::with_capacity(n);
    for i in 0..n {
        let parts: Vec<Id> = loads.iter().map(|l| l.generalized[i]).collect();
        generalized.push(ex.add(&parts));
    }

    // Lagrange's equation (9) per coordinate; its residual is M q̈ − F.
    let (lagrange, rows) = if crate::inertial::applies(system) {
        crate::inertial::lagrange_terms(ex, system, &bodies, &pi_terms, &generalized, &q, &qd)
    } else {
        let (terms, residuals) = residual_route(ex, k, pi, &generalized, &q, &qd);
        let rows = residuals
            .into_iter()
            .map(|r| crate::inertial::Row { accelerated: r, parts: Vec::new() })
            .collect();
        (terms, rows)
    };
    let zero = ex.zero();
    let no_acceleration: HashMap<Id, Id> = qdd.iter().map(|&s| (ex.sym(s), zero)).collect();
    let mut free_of_qdd = HashMap::new();
    let mut mass_matrix = Vec::with_capacity(n);
    let mut forcing = Vec::with_capacity(n);
    for row in &rows {
        let split =
            crate::inertial::split_row(ex, row.accelerated, &row.parts, &qdd, &mut free_of_qdd);
        if let Some((m, f)) = split {
            mass_matrix.push(m);
            forcing.push(f);
            continue;
        }
        let mut all = vec![row.accelerated];
        all.extend(&row.parts);
        let residual = ex.add(&all);
        let m: Vec<Id> = qdd
            .iter()
            .map(|&a| {
                let m = ex.diff(residual, a);
                ex.canonical(m)
            })
            .collect();
        mass_matrix.push(m);
        let rest = ex.subs(residual, &no_acceleration);
        let f = ex.neg(rest);
        forcing.push(ex.canonical(f));
    }

    let input_matrix =
        input_matrix(ex, &forcing, &system.inputs.iter().map(|u| u.symbol).collect::<Vec<_>>());
    let equations = Equations {
        velocities: qd,
        accelerations: qdd,
        mass_matrix,
        forcing,
        input_matrix,
        kinetic_energy: k,
        potential_energy: pi,
        dissipation,
        generalized_forces: generalized,
        derivation: Derivation { bodies, loads, lagrange, newton: None },
        reactions: Vec::new(),
        method: Method::Lagrange,
        system: sys,
    };
    crate::check::check(&equations)?;
    Ok(equations)
}

/// The Lagrange terms and residual of eq. (9) per coordinate as the textbook writes them:
/// `∂K/∂q̇ᵢ` of the canonical `K`, its time derivative, `∂K/∂qᵢ`, `∂Π/∂qᵢ`. The general
/// route, for systems that [`crate::inertial`] does not cover.
fn residual_route(
    ex: &mut Exprs,
    k: Id,
    pi: Id,
    generalized: &[Id],
    q: &[Symbol],
    qd: &[Symbol],
) -> (Vec<LagrangeTerms>, Vec<Id>) {
    let mut lagrange = Vec::with_capacity(q.len());
    let mut residuals = Vec::with_capacity(q.len());
    for i in 0..q.len() {
        let dk_dqd = ex.diff(k, qd[i]);
        let dk_dqd = ex.canonical(dk_dqd);
        let ddt = ex.dt(dk_dqd);
        let ddt = ex.canonical(ddt);
        let dk_dq = ex.diff(k, q[i]);
        let dk_dq = ex.canonical(dk_dq);
        let dpi_dq = ex.diff(pi, q[i]);
        let dpi_dq = ex.canonical(dpi_dq);
        let lhs = ex.sub(ddt, dk_dq);
        let lhs = ex.add2(lhs, dpi_dq);
        let residual = ex.sub(lhs, generalized[i]);
        residuals.push(ex.canonical(residual));
        lagrange.push(LagrangeTerms {
            dk_dqd,
            ddt_dk_dqd: ddt,
            dk_dq,
            dpi_dq,
            generalized_force: generalized[i],
        });
    }
    (lagrange, residuals)
}

/// Positions, velocities and energies of each body (eq. 1, 12, 11).
pub(crate) fn body_terms(
    ex: &mut Exprs,
    bodies: &[crate::Body],
    gravity: [Id; 2],
) -> Vec<BodyTerms> {
    let half = ex.num(eom_sym::Rational::frac(1, 2).expect("nonzero"));
    bodies
        .iter()
        .map(|b| {
            let vx = ex.dt(b.position[0]);
            let vy = ex.dt(b.position[1]);
            let velocity = [ex.canonical(vx), ex.canonical(vy)];
            // ½ m v·v + ½ Θ ω², multiplied out as products of canonical factors.
            let half_m = ex.mul2(half, b.mass);
            let half_m = ex.canonical(half_m);
            let mut k = vec![
                product(ex, &[half_m, velocity[0], velocity[0]]),
                product(ex, &[half_m, velocity[1], velocity[1]]),
            ];
            let angular_velocity = b.angle.map(|a| {
                let w = ex.dt(a);
                ex.canonical(w)
            });
            if let (Some(w), Some(inertia)) = (angular_velocity, b.inertia) {
                let half_i = ex.mul2(half, inertia);
                let half_i = ex.canonical(half_i);
                k.push(product(ex, &[half_i, w, w]));
            }
            let k = ex.add(&k);
            // Π = −m g·r
            let gx = ex.mul(&[gravity[0], b.position[0]]);
            let gy = ex.mul(&[gravity[1], b.position[1]]);
            let gr = ex.add2(gx, gy);
            let pi = ex.mul2(b.mass, gr);
            let pi = ex.neg(pi);
            BodyTerms {
                name: b.name.clone(),
                position: b.position,
                velocity,
                angle: b.angle,
                angular_velocity,
                kinetic_energy: k,
                potential_energy: ex.canonical(pi),
            }
        })
        .collect()
}

/// The virtual work of one load, as generalized forces (eq. 10).
pub(crate) fn load_terms(
    ex: &mut Exprs,
    system: &System,
    load: &Load,
    q: &[Symbol],
    qd: &[Symbol],
) -> Result<LoadTerms, MechError> {
    let zero = ex.zero();
    let mut terms = LoadTerms {
        name: load.name.clone(),
        description: load.description.clone(),
        kind: "",
        forces: Vec::new(),
        torques: Vec::new(),
        potential: None,
        dissipation: None,
        generalized: vec![zero; q.len()],
    };
    let angle_of = |body: &str| -> Result<Id, MechError> {
        system.body(body)?.angle.ok_or_else(|| MechError::BodyWithoutAngle {
            body: body.to_string(),
            load: load.name.clone(),
        })
    };
    match &load.kind {
        LoadKind::Force { force, point, .. } => {
            terms.kind = "force";
            terms.forces.push(PointForce { force: *force, point: *point });
        }
        LoadKind::Torque { on, torque, reaction } => {
            terms.kind = if reaction.is_some() { "motor" } else { "torque" };
            terms.torques.push(BodyTorque {
                body: on.clone(),
                torque: *torque,
                angle: angle_of(on)?,
            });
            if let Some(stator) = reaction {
                let minus = ex.neg(*torque);
                terms.torques.push(BodyTorque {
                    body: stator.clone(),
                    torque: minus,
                    angle: angle_of(stator)?,
                });
            }
        }
        LoadKind::Couple { on, torque, radius } => {
            // eq. (13): F₁ = T/(2ρ) [−sin ψ, cos ψ] at c + ρ[cos ψ, sin ψ], F₂ = −F₁ at c − ρ[cos ψ, sin ψ].
            terms.kind = "couple";
            let body = system.body(on)?;
            let psi = angle_of(on)?;
            let (s, c) = (ex.sin(psi), ex.cos(psi));
            let two = ex.int(2);
            let two_r = ex.mul2(two, *radius);
            let f = ex.div(*torque, two_r);
            let fx = ex.mul2(f, s);
            let fx = ex.neg(fx);
            let fy = ex.mul2(f, c);
            let (rc, rs) = (ex.mul2(*radius, c), ex.mul2(*radius, s));
            let p1 = [ex.add2(body.position[0], rc), ex.add2(body.position[1], rs)];
            let p2 = [ex.sub(body.position[0], rc), ex.sub(body.position[1], rs)];
            let f2 = [ex.neg(fx), ex.neg(fy)];
            terms.forces.push(PointForce { force: [fx, fy], point: p1 });
            terms.forces.push(PointForce { force: f2, point: p2 });
        }
        LoadKind::Spring { stiffness, extension } => {
            terms.kind = "spring";
            let half = ex.num(eom_sym::Rational::frac(1, 2).expect("nonzero"));
            let e2 = ex.powi(*extension, 2);
            let v = ex.mul(&[half, *stiffness, e2]);
            terms.potential = Some(ex.canonical(v));
        }
        LoadKind::Damper { coefficient, rate } => {
            terms.kind = "damper";
            let half = ex.num(eom_sym::Rational::frac(1, 2).expect("nonzero"));
            let v2 = ex.powi(*rate, 2);
            let r = ex.mul(&[half, *coefficient, v2]);
            let r = ex.canonical(r);
            terms.dissipation = Some(r);
            for (i, &v) in qd.iter().enumerate() {
                let d = ex.diff(r, v);
                let d = ex.neg(d);
                terms.generalized[i] = ex.canonical(d);
            }
        }
        LoadKind::Generalized { coordinate, value } => {
            terms.kind = "generalized force";
            let i = system
                .coordinates
                .iter()
                .position(|c| &c.name == coordinate)
                .ok_or_else(|| MechError::UnknownCoordinate { name: coordinate.clone() })?;
            terms.generalized[i] = *value;
        }
    }
    // eq. (10): Qᵢ = Σₖ Fₖ·∂rₖ/∂qᵢ, plus Σ τ ∂θ/∂qᵢ for torques.
    for (i, &qi) in q.iter().enumerate() {
        let mut parts = vec![terms.generalized[i]];
        for pf in &terms.forces {
            for axis in 0..2 {
                let d = ex.diff(pf.point[axis], qi);
                parts.push(ex.mul2(pf.force[axis], d));
            }
        }
        for bt in &terms.torques {
            let d = ex.diff(bt.angle, qi);
            parts.push(ex.mul2(bt.torque, d));
        }
        let total = ex.add(&parts);
        terms.generalized[i] = ex.canonical(total);
    }
    Ok(terms)
}

/// `∂F/∂u` when `F` is affine in `u`.
pub(crate) fn input_matrix(
    ex: &mut Exprs,
    forcing: &[Id],
    inputs: &[Symbol],
) -> Option<Vec<Vec<Id>>> {
    let mut b = Vec::with_capacity(forcing.len());
    for &f in forcing {
        let mut row = Vec::with_capacity(inputs.len());
        for &u in inputs {
            let d = ex.diff(f, u);
            let d = ex.canonical(d);
            if inputs.iter().any(|&w| ex.contains(d, w)) {
                return None;
            }
            row.push(d);
        }
        b.push(row);
    }
    Some(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::{Base, chain};

    /// The route through the bodies' accelerations gives the same canonical nodes as the
    /// textbook route, term by term, and `M`, `F` read off the residual are its
    /// derivatives.
    #[test]
    fn both_routes_give_the_same_nodes() {
        for (links, base) in [(1, Base::Cart), (3, Base::Cart), (2, Base::Wheel), (4, Base::Wheel)]
        {
            let system = chain(links, base).unwrap();
            assert!(crate::inertial::applies(&system));
            let eq = lagrange(&system).unwrap();
            let mut sys = eq.system.clone();
            let ex = &mut sys.exprs;
            let q = eq.coordinates();
            let (terms, residuals) = residual_route(
                ex,
                eq.kinetic_energy,
                eq.potential_energy,
                &eq.generalized_forces,
                &q,
                &eq.velocities,
            );
            for (i, (old, new)) in terms.iter().zip(&eq.derivation.lagrange).enumerate() {
                assert_eq!(old.dk_dqd, new.dk_dqd, "{links} {base:?} dK/dqd {i}");
                assert_eq!(old.ddt_dk_dqd, new.ddt_dk_dqd, "{links} {base:?} ddt {i}");
                assert_eq!(old.dk_dq, new.dk_dq, "{links} {base:?} dK/dq {i}");
                assert_eq!(old.dpi_dq, new.dpi_dq, "{links} {base:?} dPi/dq {i}");
            }
            let zero = ex.zero();
            let none: HashMap<Id, Id> =
                eq.accelerations.iter().map(|&s| (ex.sym(s), zero)).collect();
            for (i, &r) in residuals.iter().enumerate() {
                for (j, &a) in eq.accelerations.iter().enumerate() {
                    let m = ex.diff(r, a);
                    assert_eq!(ex.canonical(m), eq.mass_matrix[i][j], "M[{i}][{j}]");
                }
                let rest = ex.subs(r, &none);
                let f = ex.neg(rest);
                assert_eq!(ex.canonical(f), eq.forcing[i], "F[{i}]");
            }
        }
    }
}
