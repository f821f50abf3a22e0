//! Each body's kinematics and energies: position, velocity, angular velocity (eq. 1),
//! kinetic energy (eq. 12) and gravitational potential energy (eq. 11).

use eom_sym::{Exprs, Id};

use crate::equations::{BodyTerms, Form, SolidTerms};

/// Positions, velocities and energies of each body (eq. 1, 12, 11).
pub(crate) fn body_terms(
    ex: &mut Exprs,
    bodies: &[crate::Body],
    gravity: [Id; 2],
    form: Form,
) -> Vec<BodyTerms> {
    let half = ex.num(eom_sym::Rational::frac(1, 2).expect("nonzero"));
    bodies
        .iter()
        .map(|b| {
            let vx = ex.dt(b.position[0]);
            let vy = ex.dt(b.position[1]);
            let velocity = [form.of(ex, vx), form.of(ex, vy)];
            // ½ m v·v + ½ Θ ω², multiplied out as products of canonical factors (or kept as
            // products in the working form).
            let half_m = ex.mul2(half, b.mass);
            let half_m = form.of(ex, half_m);
            let mut k = vec![
                form.product(ex, &[half_m, velocity[0], velocity[0]]),
                form.product(ex, &[half_m, velocity[1], velocity[1]]),
            ];
            let angular_velocity = b.angle.map(|a| {
                let w = ex.dt(a);
                form.of(ex, w)
            });
            if let (Some(w), Some(inertia)) = (angular_velocity, b.inertia) {
                let half_i = ex.mul2(half, inertia);
                let half_i = form.of(ex, half_i);
                k.push(form.product(ex, &[half_i, w, w]));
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
                potential_energy: form.of(ex, pi),
            }
        })
        .collect()
}

/// Positions, velocities, angular velocities and energies of each spatial body:
/// `K = ½ m v·v + ½ ω·I ω` with `ω` in the body frame's components (where `I` is given),
/// `Π = −m g·r`.
pub(crate) fn solid_terms(
    ex: &mut Exprs,
    system: &crate::System,
    frames: &[crate::FrameTerms],
    form: Form,
) -> Vec<SolidTerms> {
    let half = ex.num(eom_sym::Rational::frac(1, 2).expect("nonzero"));
    let gravity = system.gravity;
    system
        .solids
        .iter()
        .map(|b| {
            let velocity = b.position.map(|p| {
                let v = ex.dt(p);
                form.of(ex, v)
            });
            let half_m = ex.mul2(half, b.mass);
            let half_m = form.of(ex, half_m);
            let mut k: Vec<Id> =
                velocity.iter().map(|&v| form.product(ex, &[half_m, v, v])).collect();
            let angular_velocity = b.frame.as_ref().map(|f| {
                let t = frames.iter().find(|t| &t.name == f).expect("a declared frame");
                t.angular_velocity.map(|w| form.of(ex, w))
            });
            if let Some(w) = angular_velocity {
                // ½ Σᵢⱼ Iᵢⱼ ωᵢ ωⱼ, the symmetric pairs once with a factor 2.
                for i in 0..3 {
                    for j in i..3 {
                        let inertia = b.inertia[i][j];
                        if ex.is_zero(inertia) || ex.is_zero(w[i]) || ex.is_zero(w[j]) {
                            continue;
                        }
                        let c = if i == j { half } else { ex.one() };
                        let ci = ex.mul2(c, inertia);
                        let ci = form.of(ex, ci);
                        k.push(form.product(ex, &[ci, w[i], w[j]]));
                    }
                }
            }
            let k = ex.add(&k);
            let gr: Vec<Id> = (0..3).map(|a| ex.mul2(gravity[a], b.position[a])).collect();
            let gr = ex.add(&gr);
            let pi = ex.mul2(b.mass, gr);
            let pi = ex.neg(pi);
            SolidTerms {
                name: b.name.clone(),
                position: b.position.map(|p| form.of(ex, p)),
                velocity,
                angular_velocity,
                kinetic_energy: k,
                potential_energy: form.of(ex, pi),
            }
        })
        .collect()
}
