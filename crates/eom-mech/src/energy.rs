//! Each body's kinematics and energies: position, velocity, angular velocity (eq. 1),
//! kinetic energy (eq. 12) and gravitational potential energy (eq. 11).

use eom_sym::{Exprs, Id};

use crate::equations::{BodyTerms, Form};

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
