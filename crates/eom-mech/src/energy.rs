//! Each body's kinematics and energies: position, velocity, angular velocity (eq. 1),
//! kinetic energy (eq. 12) and gravitational potential energy (eq. 11).

use eom_sym::{Exprs, Id};

use crate::equations::{BodyTerms, Form, SolidTerms};

/// Positions, velocities and energies of each body (eq. 1, 12, 11). Without `kinetic`,
/// each body's `K` is left zero for the caller to fill in (Kane's method reads it off the
/// mass matrix, see [`crate::kane`]).
pub(crate) fn body_terms(
    ex: &mut Exprs,
    bodies: &[crate::Body],
    gravity: [Id; 2],
    form: Form,
    kinetic: bool,
) -> Vec<BodyTerms> {
    let half = kinetic.then(|| half(ex));
    bodies
        .iter()
        .map(|b| {
            let vx = ex.dt(b.position[0]);
            let vy = ex.dt(b.position[1]);
            let velocity = [form.of(ex, vx), form.of(ex, vy)];
            // (The nodes are made in the order of the terms of K, which the generated
            // code's temporaries follow.)
            let translation = half.map(|half| body_translation(ex, half, b, velocity, form));
            let angular_velocity = b.angle.map(|a| {
                let w = ex.dt(a);
                form.of(ex, w)
            });
            let k = match (half, translation) {
                (Some(half), Some(mut k)) => {
                    body_rotation(ex, half, b, angular_velocity, form, &mut k);
                    ex.add(&k)
                }
                _ => ex.zero(),
            };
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

/// `½`.
fn half(ex: &mut Exprs) -> Id {
    ex.num(eom_sym::Rational::frac(1, 2).expect("nonzero"))
}

/// A body's `K = ½ m v·v + ½ Θ ω²` (eq. 12) from its velocity and angular velocity in
/// `form`: multiplied out as products of canonical factors, or kept as products in the
/// working form.
pub(crate) fn body_kinetic(
    ex: &mut Exprs,
    b: &crate::Body,
    velocity: [Id; 2],
    angular_velocity: Option<Id>,
    form: Form,
) -> Id {
    let half = half(ex);
    let mut k = body_translation(ex, half, b, velocity, form);
    body_rotation(ex, half, b, angular_velocity, form, &mut k);
    ex.add(&k)
}

/// The terms `½ m vₓ²`, `½ m v_y²` of a body's `K`.
fn body_translation(
    ex: &mut Exprs,
    half: Id,
    b: &crate::Body,
    velocity: [Id; 2],
    form: Form,
) -> Vec<Id> {
    let half_m = ex.mul2(half, b.mass);
    let half_m = form.of(ex, half_m);
    vec![
        form.product(ex, &[half_m, velocity[0], velocity[0]]),
        form.product(ex, &[half_m, velocity[1], velocity[1]]),
    ]
}

/// The term `½ Θ ω²` of a body's `K`, pushed onto `k` (if the body has an angle and a
/// moment of inertia).
fn body_rotation(
    ex: &mut Exprs,
    half: Id,
    b: &crate::Body,
    angular_velocity: Option<Id>,
    form: Form,
    k: &mut Vec<Id>,
) {
    if let (Some(w), Some(inertia)) = (angular_velocity, b.inertia) {
        let half_i = ex.mul2(half, inertia);
        let half_i = form.of(ex, half_i);
        k.push(form.product(ex, &[half_i, w, w]));
    }
}

/// Positions, velocities, angular velocities and energies of each spatial body:
/// `K = ½ m v·v + ½ ω·I ω` with `ω` in the body frame's components (where `I` is given),
/// `Π = −m g·r`. Without `kinetic`, each `K` is left zero, as in [`body_terms`].
pub(crate) fn solid_terms(
    ex: &mut Exprs,
    system: &crate::System,
    frames: &[crate::FrameTerms],
    form: Form,
    kinetic: bool,
) -> Vec<SolidTerms> {
    let half = kinetic.then(|| half(ex));
    let gravity = system.gravity;
    system
        .solids
        .iter()
        .map(|b| {
            let velocity = b.position.map(|p| {
                let p = form.of(ex, p);
                let v = ex.dt(p);
                form.of(ex, v)
            });
            // (In the order of the terms of K, as in `body_terms`.)
            let translation = half.map(|half| solid_translation(ex, half, b, &velocity, form));
            let angular_velocity = b.frame.as_ref().map(|f| {
                let t = frames.iter().find(|t| &t.name == f).expect("a declared frame");
                t.angular_velocity.map(|w| form.of(ex, w))
            });
            let k = match (half, translation) {
                (Some(half), Some(mut k)) => {
                    solid_rotation(ex, half, b, angular_velocity.as_ref(), form, &mut k);
                    ex.add(&k)
                }
                _ => ex.zero(),
            };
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

/// A spatial body's `K = ½ m v·v + ½ ω·I ω` from its velocity (ground components) and
/// angular velocity (body-frame components) in `form`.
pub(crate) fn solid_kinetic(
    ex: &mut Exprs,
    b: &crate::Solid,
    velocity: &crate::Vec3,
    angular_velocity: Option<&crate::Vec3>,
    form: Form,
) -> Id {
    let half = half(ex);
    let mut k = solid_translation(ex, half, b, velocity, form);
    solid_rotation(ex, half, b, angular_velocity, form, &mut k);
    ex.add(&k)
}

/// The terms `½ m vᵢ²` of a spatial body's `K`.
fn solid_translation(
    ex: &mut Exprs,
    half: Id,
    b: &crate::Solid,
    velocity: &crate::Vec3,
    form: Form,
) -> Vec<Id> {
    let half_m = ex.mul2(half, b.mass);
    let half_m = form.of(ex, half_m);
    velocity.iter().map(|&v| form.product(ex, &[half_m, v, v])).collect()
}

/// The terms `½ Σᵢⱼ Iᵢⱼ ωᵢ ωⱼ` of a spatial body's `K` (the symmetric pairs once with a
/// factor 2), pushed onto `k`.
fn solid_rotation(
    ex: &mut Exprs,
    half: Id,
    b: &crate::Solid,
    angular_velocity: Option<&crate::Vec3>,
    form: Form,
    k: &mut Vec<Id>,
) {
    let Some(w) = angular_velocity else { return };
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
