//! Kane's method: for each generalized speed `u_r` the partial velocities `∂v/∂u_r` and
//! partial angular velocities `∂ω/∂u_r` of every body, the generalized active force
//! `F_r = Σ F·∂v/∂u_r + Σ T ∂ω/∂u_r` (loads and gravity) and the generalized inertia
//! force `F_r* = −Σ (m a·∂v/∂u_r + Θ α ∂ω/∂u_r)`, and the equations `F_r + F_r* = 0`,
//! which are `M u̇ = F`.
//!
//! The speeds are the coordinates' rates (`u = q̇`). The loads' part of `F_r` is their
//! virtual work per speed, as in eq. (10): a force at a point times the point's partial
//! velocity, a torque times its body's partial angular velocity; springs enter by their
//! potential, `−∂Π/∂q_r`. Gravity is an active force `m g` at each centre of mass.

use eom_sym::Id;

use crate::equations::{Derivation, Form};
use crate::skeleton::Skeleton;
use crate::{Equations, MechError, System};

/// The steps of Kane's method, every expression canonical.
#[derive(Clone, Debug, Default)]
pub struct KaneTerms {
    /// Per body, in model order.
    pub bodies: Vec<KaneBody>,
    /// Per spatial body, in model order.
    pub solids: Vec<KaneSolid>,
    /// `F_r`, per speed.
    pub active: Vec<Id>,
    /// `F_r*`, per speed.
    pub inertia: Vec<Id>,
}

/// A body's terms in Kane's method.
#[derive(Clone, Debug)]
pub struct KaneBody {
    /// The body's name.
    pub name: String,
    /// `∂v/∂u_r` of its centre of mass, per speed.
    pub partial_velocities: Vec<[Id; 2]>,
    /// `∂ω/∂u_r`, per speed, if the body has an angle.
    pub partial_angular_velocities: Option<Vec<Id>>,
    /// The acceleration of its centre of mass.
    pub acceleration: [Id; 2],
    /// Its angular acceleration, if it has an angle.
    pub angular_acceleration: Option<Id>,
}

/// A spatial body's terms in Kane's method.
#[derive(Clone, Debug)]
pub struct KaneSolid {
    /// The body's name.
    pub name: String,
    /// `∂v/∂u_r` of its centre of mass, ground components, per speed.
    pub partial_velocities: Vec<crate::Vec3>,
    /// `∂ω/∂u_r`, body-frame components, per speed (`None` for a point mass).
    pub partial_angular_velocities: Option<Vec<crate::Vec3>>,
    /// The acceleration of its centre of mass, ground components.
    pub acceleration: crate::Vec3,
    /// `α = ω̇`, body-frame components (`None` for a point mass).
    pub angular_acceleration: Option<crate::Vec3>,
    /// Euler's `I α + ω × I ω`, body-frame components (`None` for a point mass).
    pub inertia_torque: Option<crate::Vec3>,
}

/// Derives the equations of motion of `system` by Kane's method. Where the canonical form
/// would be large (as [`crate::lagrange`] decides), the equations are the working form's,
/// which are Kane's equations built without multiplying out, and no steps are recorded.
pub fn kane(system: &System) -> Result<Equations, MechError> {
    if !crate::inertial::constant_inertia(system) {
        return Err(MechError::NotForKane(
            "constant masses and inertias, and positions and angles that do not depend on \
             rates"
                .into(),
        ));
    }
    if let crate::lagrange::Route::Working(w) =
        crate::lagrange::route(system, || Derivation::Kane(Box::default()))?
    {
        return Ok(w);
    }
    let mut s = Skeleton::new(system, Form::Canonical)?;
    let energies = s.energies(system)?;
    let generalized = s.generalized_forces(&energies.loads);
    let speeds = s.state.speeds.clone();
    let coordinates = s.state.coordinates.clone();
    let n = speeds.len();
    let ex = s.ex();

    let mut bodies = Vec::with_capacity(system.bodies.len());
    for (body, terms) in system.bodies.iter().zip(&energies.bodies) {
        let partial = |ex: &mut eom_sym::Exprs, v: Id| -> Vec<Id> {
            speeds
                .iter()
                .map(|&u| {
                    let d = ex.diff(v, u);
                    ex.canonical(d)
                })
                .collect()
        };
        let px = partial(ex, terms.velocity[0]);
        let py = partial(ex, terms.velocity[1]);
        let partial_velocities = px.into_iter().zip(py).map(|(x, y)| [x, y]).collect();
        let acceleration = terms.velocity.map(|v| {
            let a = ex.dt(v);
            ex.canonical(a)
        });
        let (partial_angular_velocities, angular_acceleration) = match terms.angular_velocity {
            Some(w) if body.inertia.is_some() => {
                let a = ex.dt(w);
                (Some(partial(ex, w)), Some(ex.canonical(a)))
            }
            _ => (None, None),
        };
        bodies.push(KaneBody {
            name: body.name.clone(),
            partial_velocities,
            partial_angular_velocities,
            acceleration,
            angular_acceleration,
        });
    }

    let mut solids = Vec::with_capacity(system.solids.len());
    for (solid, terms) in system.solids.iter().zip(&energies.solids) {
        let partial = |ex: &mut eom_sym::Exprs, v: &crate::Vec3| -> Vec<crate::Vec3> {
            speeds
                .iter()
                .map(|&u| {
                    v.map(|c| {
                        let d = ex.diff(c, u);
                        ex.canonical(d)
                    })
                })
                .collect()
        };
        let canonical_dt = |ex: &mut eom_sym::Exprs, v: &crate::Vec3| {
            v.map(|c| {
                let a = ex.dt(c);
                ex.canonical(a)
            })
        };
        let partial_velocities = partial(ex, &terms.velocity);
        let acceleration = canonical_dt(ex, &terms.velocity);
        let (partial_angular_velocities, angular_acceleration, inertia_torque) =
            match terms.angular_velocity {
                Some(w) => {
                    let (alpha, torque) = crate::space::euler_torque(ex, &solid.inertia, &w);
                    (Some(partial(ex, &w)), Some(alpha), Some(torque))
                }
                None => (None, None, None),
            };
        solids.push(KaneSolid {
            name: solid.name.clone(),
            partial_velocities,
            partial_angular_velocities,
            acceleration,
            angular_acceleration,
            inertia_torque,
        });
    }
    let solid_masses: Vec<Id> = system.solids.iter().map(|b| ex.canonical(b.mass)).collect();

    // The springs' potential (gravity is an active force below, not a potential).
    let springs: Vec<Id> = energies.loads.iter().filter_map(|l| l.potential).collect();
    let gravity = system.gravity.map(|g| ex.canonical(g));
    let masses: Vec<Id> = system.bodies.iter().map(|b| ex.canonical(b.mass)).collect();
    let mut active = Vec::with_capacity(n);
    let mut inertia = Vec::with_capacity(n);
    let mut residuals = Vec::with_capacity(n);
    for r in 0..n {
        let mut f = vec![generalized[r]];
        for &part in &springs {
            let d = ex.diff(part, coordinates[r]);
            let d = ex.canonical(d);
            f.push(ex.neg(d));
        }
        let mut star = Vec::new();
        for ((body, k), &mass) in system.bodies.iter().zip(&bodies).zip(&masses) {
            let centre = (mass, &k.partial_velocities[r][..], &k.acceleration[..]);
            translation(ex, centre, &gravity, &mut f, &mut star);
            if let (Some(pw), Some(alpha), Some(inertia)) =
                (&k.partial_angular_velocities, k.angular_acceleration, body.inertia)
                && !ex.is_zero(pw[r])
            {
                let inertia = ex.canonical(inertia);
                star.push(ex.canonical_product(&[inertia, alpha, pw[r]]));
            }
        }
        for (k, &mass) in solids.iter().zip(&solid_masses) {
            let centre = (mass, &k.partial_velocities[r][..], &k.acceleration[..]);
            translation(ex, centre, &gravity, &mut f, &mut star);
            if let (Some(pw), Some(torque)) = (&k.partial_angular_velocities, k.inertia_torque) {
                for (&p, &t) in pw[r].iter().zip(&torque) {
                    if !ex.is_zero(p) && !ex.is_zero(t) {
                        star.push(ex.canonical_product(&[t, p]));
                    }
                }
            }
        }
        let fr = ex.add(&f);
        let minus_star = ex.add(&star);
        let fr_star = ex.neg(minus_star);
        // F_r + F_r* = 0, written as M u̇ − F.
        let residual = ex.sub(minus_star, fr);
        active.push(fr);
        inertia.push(fr_star);
        residuals.push(ex.canonical(residual));
    }
    let mut mass_matrix = Vec::with_capacity(n);
    let mut forcing = Vec::with_capacity(n);
    for residual in residuals {
        let (row, f) = s.split(residual);
        mass_matrix.push(row);
        forcing.push(f);
    }
    let terms = KaneTerms { bodies, solids, active, inertia };
    s.finish(mass_matrix, forcing, generalized, energies, Derivation::Kane(Box::new(terms)))
}

/// A centre of mass's part of `F_r` (gravity, `m g·∂v/∂u_r`) and of `−F_r*`
/// (`m a·∂v/∂u_r`), for one speed: `(m, ∂v/∂u_r, a)` component by component.
fn translation(
    ex: &mut eom_sym::Exprs,
    (mass, partial, acceleration): (Id, &[Id], &[Id]),
    gravity: &[Id],
    active: &mut Vec<Id>,
    star: &mut Vec<Id>,
) {
    for ((&pv, &g), &a) in partial.iter().zip(gravity).zip(acceleration) {
        if ex.is_zero(pv) {
            continue;
        }
        if !ex.is_zero(g) {
            active.push(ex.canonical_product(&[mass, g, pv]));
        }
        star.push(ex.canonical_product(&[mass, a, pv]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::{Angles, Base, Link, chain_in};
    use crate::compare::compare;

    #[test]
    fn kane_gives_lagrange_s_nodes_on_chains() {
        for (links, base, angles) in [
            (1, Base::Cart, Angles::Absolute),
            (2, Base::Wheel, Angles::Absolute),
            (3, Base::Cart, Angles::Relative),
            (2, Base::Wheel, Angles::Relative),
        ] {
            let system = chain_in(base, angles, &vec![Link::default(); links]).unwrap();
            let k = kane(&system).unwrap();
            let l = crate::lagrange(&system).unwrap();
            assert!(matches!(k.derivation, Derivation::Kane(ref t) if !t.active.is_empty()));
            let a = compare(&l, &k);
            assert!(a.equal, "{links} {base:?} {angles:?}: {:?}", a.differences);
            assert_eq!(a.method, eom_sym::Method::Canonical, "{links} {base:?} {angles:?}");
        }
    }

    #[test]
    fn a_long_chain_takes_the_working_form() {
        let system = chain_in(Base::Cart, Angles::Relative, &vec![Link::default(); 12]).unwrap();
        let k = kane(&system).unwrap();
        assert_eq!(k.form, Form::Working);
        let l = crate::lagrange(&system).unwrap();
        assert!(compare(&l, &k).equal);
    }
}
