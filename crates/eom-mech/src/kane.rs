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
//!
//! `M` is not read off `F_r*`: the coefficient of `u̇_s` in `F_r*` is a body's
//! `m ∂v/∂u_r·∂v/∂u_s + ∂ω/∂u_r·I ∂ω/∂u_s`, so each body's share of `M` is formed from its
//! partial velocities (the upper triangle only), and `F` from the accelerations at `u̇ = 0`.
//! The same share gives the body's kinetic energy, `½ uᵀ M_body u`, wherever its velocities
//! are linear in the speeds (no term free of them), so `K` is not multiplied out a second
//! time; where they are not, `K` is formed from the velocities. Every expression is
//! canonical, and the canonical form is unique, so these are the nodes that multiplying
//! out `F_r*` and `½ m v·v + ½ ω·I ω` gives. A spatial body's dot products are multiplied
//! out in the form that writes its velocities shorter (`eom_sym::TrigForm`: the polynomial
//! form where its rotations are about different axes) and then put in canonical form.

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
    // `K` is read off `M` below (`½ uᵀ M u`, body by body), not multiplied out again.
    let mut energies = s.energies_in(system, false)?;
    let generalized = s.generalized_forces(&energies.loads);
    let speeds = s.state.speeds.clone();
    let rates = s.state.speed_rates.clone();
    let coordinates = s.state.coordinates.clone();
    let n = speeds.len();
    let ex = s.ex();
    let u: Vec<Id> = speeds.iter().map(|&u| ex.sym(u)).collect();
    let u_dot: Vec<Id> = rates.iter().map(|&a| ex.sym(a)).collect();

    // Each body's share of `M` (upper triangle), and its centre's acceleration and its
    // angular acceleration (or Euler torque) at `u̇ = 0`, the part `F` keeps.
    let mut mass_matrix: Vec<Vec<Id>> = vec![Vec::new(); n];
    let mut bodies = Vec::with_capacity(system.bodies.len());
    let mut at_rest = Vec::with_capacity(system.bodies.len());
    let mut body_kinetic = vec![ex.zero(); system.bodies.len()];
    for (i, (body, terms)) in system.bodies.iter().zip(&energies.bodies).enumerate() {
        let partial = |ex: &mut eom_sym::Exprs, v: Id| -> Vec<Id> {
            speeds.iter().map(|&u| partial_of(ex, v, u)).collect()
        };
        let px = partial(ex, terms.velocity[0]);
        let py = partial(ex, terms.velocity[1]);
        let partial_velocities: Vec<[Id; 2]> =
            px.into_iter().zip(py).map(|(x, y)| [x, y]).collect();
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
        let mass = ex.canonical(body.mass);
        let inertia = body.inertia.map(|i| ex.canonical(i));
        let block = upper(n, |r, s| {
            let v = dot(ex, &partial_velocities[r], &partial_velocities[s]);
            let mut t = vec![ex.canonical_product(&[mass, v])];
            if let (Some(pw), Some(inertia)) = (&partial_angular_velocities, inertia) {
                t.push(ex.canonical_product(&[inertia, pw[r], pw[s]]));
            }
            ex.add(&t)
        });
        let mut moving = terms.velocity.to_vec();
        moving.extend(partial_angular_velocities.as_ref().and(terms.angular_velocity));
        body_kinetic[i] = if in_speeds(ex, &moving, &speeds) {
            quadratic_form(ex, &block, &u)
        } else {
            crate::energy::body_kinetic(
                ex,
                body,
                terms.velocity,
                terms.angular_velocity,
                Form::Canonical,
            )
        };
        add_block(ex, &mut mass_matrix, &block);
        at_rest.push((
            acceleration.map(|a| free_of(ex, a, &rates)),
            angular_acceleration.map(|a| free_of(ex, a, &rates)),
            mass,
            inertia,
        ));
        bodies.push(KaneBody {
            name: body.name.clone(),
            partial_velocities,
            partial_angular_velocities,
            acceleration,
            angular_acceleration,
        });
    }

    let mut solids = Vec::with_capacity(system.solids.len());
    let mut solids_at_rest = Vec::with_capacity(system.solids.len());
    let mut solid_kinetic = vec![ex.zero(); system.solids.len()];
    for (i, (solid, terms)) in system.solids.iter().zip(&energies.solids).enumerate() {
        let partial = |ex: &mut eom_sym::Exprs, v: &crate::Vec3| -> Vec<crate::Vec3> {
            speeds.iter().map(|&u| v.map(|c| partial_of(ex, c, u))).collect()
        };
        // The products are multiplied out in the form that writes their factors in fewer
        // terms (see `crate::space::dot_in`), the velocity's and the angular velocity's each:
        // the partial velocities, accelerations and Euler torques in it, each reported in
        // canonical form.
        let mut moving = terms.velocity.to_vec();
        moving.extend(terms.angular_velocity.iter().flatten());
        let in_form =
            |ex: &mut eom_sym::Exprs, form, v: &crate::Vec3| v.map(|c| ex.in_trig_form(form, c));
        let translation_form = ex.smaller_trig_form(&terms.velocity);
        let partial_velocities = partial(ex, &terms.velocity);
        let velocity_f = in_form(ex, translation_form, &terms.velocity);
        let acceleration_f = velocity_f.map(|c| {
            let a = ex.dt(c);
            ex.multiplied_out_in(translation_form, a)
        });
        let acceleration = acceleration_f.map(|a| ex.canonical_from(translation_form, a));
        let pv = if velocity_f == terms.velocity {
            partial_velocities.clone()
        } else {
            partial(ex, &velocity_f)
        };
        let mut rotation = None;
        let (partial_angular_velocities, angular_acceleration, inertia_torque) =
            match terms.angular_velocity {
                Some(w) => {
                    let form = ex.smaller_trig_form(&w);
                    let w_f = in_form(ex, form, &w);
                    let (alpha_f, torque_f) =
                        crate::space::euler_torque_in(ex, form, &solid.inertia, &w_f);
                    let alpha = alpha_f.map(|a| ex.canonical_from(form, a));
                    let torque = torque_f.map(|t| ex.canonical_from(form, t));
                    let inertia = solid.inertia.map(|row| {
                        row.map(|c| {
                            let c = ex.canonical(c);
                            ex.in_trig_form(form, c)
                        })
                    });
                    let at_rest = torque_f.map(|t| free_of(ex, t, &rates));
                    let pw = partial(ex, &w);
                    let pw_f = if w_f == w { pw.clone() } else { partial(ex, &w_f) };
                    rotation = Some((form, pw_f, inertia, at_rest));
                    (Some(pw), Some(alpha), Some(torque))
                }
                None => (None, None, None),
            };
        let mass = ex.canonical(solid.mass);
        let mass_f = ex.in_trig_form(translation_form, mass);
        // `I ∂ω/∂u_s`, body-frame components, per speed.
        let inertia_partials: Option<Vec<crate::Vec3>> =
            rotation.as_ref().map(|(form, pw, i, _)| {
                pw.iter().map(|w| i.map(|row| crate::space::dot_in(ex, *form, &row, w))).collect()
            });
        let block = upper(n, |r, s| {
            // `m ∂v/∂u_r·∂v/∂u_s`, `m` once on the dot product.
            let v = crate::space::dot_in(ex, translation_form, &pv[r], &pv[s]);
            let mv = ex.sum_of_products_in(translation_form, &[&[mass_f, v]]);
            let mut t = vec![ex.canonical_from(translation_form, mv)];
            if let (Some((form, pw, _, _)), Some(ipw)) = (&rotation, &inertia_partials) {
                // `∂ω/∂u_r · I ∂ω/∂u_s`.
                let w = crate::space::dot_in(ex, *form, &pw[r], &ipw[s]);
                t.push(ex.canonical_from(*form, w));
            }
            ex.add(&t)
        });
        solid_kinetic[i] = if in_speeds(ex, &moving, &speeds) {
            quadratic_form(ex, &block, &u)
        } else {
            let (v, w) = (&terms.velocity, terms.angular_velocity.as_ref());
            crate::energy::solid_kinetic(ex, solid, v, w, Form::Canonical)
        };
        add_block(ex, &mut mass_matrix, &block);
        solids_at_rest.push((
            (translation_form, acceleration_f.map(|a| free_of(ex, a, &rates))),
            (mass, mass_f),
            pv,
            rotation,
        ));
        solids.push(KaneSolid {
            name: solid.name.clone(),
            partial_velocities,
            partial_angular_velocities,
            acceleration,
            angular_acceleration,
            inertia_torque,
        });
    }
    for (b, k) in energies.bodies.iter_mut().zip(&body_kinetic) {
        b.kinetic_energy = *k;
    }
    for (b, k) in energies.solids.iter_mut().zip(&solid_kinetic) {
        b.kinetic_energy = *k;
    }
    let k_terms: Vec<Id> = body_kinetic.iter().chain(&solid_kinetic).copied().collect();
    energies.kinetic = ex.add(&k_terms);
    // `M` is symmetric: the lower triangle is the upper one's.
    let upper_rows = mass_matrix;
    let mut mass_matrix: Vec<Vec<Id>> = (0..n)
        .map(|r| {
            (0..n)
                .map(|c| if c >= r { upper_rows[r][c - r] } else { upper_rows[c][r - c] })
                .collect()
        })
        .collect();

    // The springs' potential (gravity is an active force below, not a potential).
    let springs: Vec<Id> = energies.loads.iter().filter_map(|l| l.potential).collect();
    let gravity = system.gravity.map(|g| ex.canonical(g));
    let mut active = Vec::with_capacity(n);
    let mut inertia = Vec::with_capacity(n);
    let mut forcing = Vec::with_capacity(n);
    let mut rows_from_loads = Vec::new();
    for r in 0..n {
        let mut f = vec![generalized[r]];
        for &part in &springs {
            let d = ex.diff(part, coordinates[r]);
            let d = ex.canonical(d);
            f.push(ex.neg(d));
        }
        // `−F_r*` at `u̇ = 0`: the bodies' terms that `M u̇` leaves.
        let mut star = Vec::new();
        for (k, (a, alpha, mass, body_inertia)) in bodies.iter().zip(&at_rest) {
            let centre = (*mass, &k.partial_velocities[r][..], &a[..]);
            translation(ex, centre, &gravity, &mut f, &mut star);
            if let (Some(pw), Some(alpha), Some(body_inertia)) =
                (&k.partial_angular_velocities, *alpha, *body_inertia)
                && !ex.is_zero(pw[r])
            {
                star.push(ex.canonical_product(&[body_inertia, alpha, pw[r]]));
            }
        }
        // A spatial body's terms, `m a·∂v/∂u_r + (I α + ω × I ω)·∂ω/∂u_r`, multiplied out
        // in its form.
        for (k, ((form, a), (mass, mass_f), pv, rotation)) in solids.iter().zip(&solids_at_rest) {
            weight(ex, *mass, &k.partial_velocities[r], &gravity, &mut f);
            let inertia = crate::space::dot_in(ex, *form, a, &pv[r]);
            let inertia = ex.sum_of_products_in(*form, &[&[*mass_f, inertia]]);
            star.push(ex.canonical_from(*form, inertia));
            if let Some((form, pw, _, torque)) = rotation {
                let t = crate::space::dot_in(ex, *form, torque, &pw[r]);
                star.push(ex.canonical_from(*form, t));
            }
        }
        let fr = ex.add(&f);
        let star_at_rest = ex.add(&star);
        // −F_r* = Σ_s M_rs u̇_s + (its part at u̇ = 0).
        let mut minus_star: Vec<Id> =
            (0..n).map(|s| ex.canonical_product(&[mass_matrix[r][s], u_dot[s]])).collect();
        minus_star.push(star_at_rest);
        let minus_star = ex.add(&minus_star);
        let fr_star = ex.neg(minus_star);
        // F_r + F_r* = 0 is M u̇ = F with F_r = (F_r + F_r*) at u̇ = 0 (a sum of canonical
        // sums, canonical as it is: `add` collects like terms).
        forcing.push(ex.sub(fr, star_at_rest));
        if free_of(ex, fr, &rates) != fr {
            // A load that holds an acceleration: the row is the residual's, as it stands.
            rows_from_loads.push((r, ex.sub(minus_star, fr)));
        }
        active.push(fr);
        inertia.push(fr_star);
    }
    for (r, residual) in rows_from_loads {
        let residual = s.ex().canonical(residual);
        let (row, f) = s.split(residual);
        mass_matrix[r] = row;
        forcing[r] = f;
    }
    let terms = KaneTerms { bodies, solids, active, inertia };
    s.finish(mass_matrix, forcing, generalized, energies, Derivation::Kane(Box::new(terms)))
}

/// `∂e/∂u` of a canonical `e`, in canonical form. A velocity is linear in the speeds, so
/// its terms hold `u` as a factor of power one or not at all: the derivative is the sum of
/// the terms that hold it, with `u` taken out, which are canonical monomials as they stand
/// (distinct ones, as the terms were). Otherwise it is differentiated and put in form.
fn partial_of(ex: &mut eom_sym::Exprs, e: Id, u: eom_sym::Symbol) -> Id {
    use eom_sym::Node;
    let terms: Vec<Id> = match ex.node(e) {
        Node::Add(ts) => ts.to_vec(),
        _ => vec![e],
    };
    let mut out = Vec::with_capacity(terms.len());
    for t in terms {
        let factors: Vec<Id> = match ex.node(t) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![t],
        };
        let at = factors.iter().position(|&f| ex.as_sym(f) == Some(u));
        let rest: Vec<Id> = factors.iter().copied().filter(|&f| ex.as_sym(f) != Some(u)).collect();
        if rest.iter().any(|&f| mentions(ex, f, &[u])) {
            // `u` to another power, or inside a factor: the general way.
            let d = ex.diff(e, u);
            return ex.canonical(d);
        }
        if at.is_some() {
            out.push(ex.mul(&rest));
        }
    }
    ex.add(&out)
}

/// The upper triangle of an `n × n` matrix, `entry(r, s)` for `s ≥ r`: row `r` holds
/// columns `r..n`.
fn upper(n: usize, mut entry: impl FnMut(usize, usize) -> Id) -> Vec<Vec<Id>> {
    (0..n).map(|r| (r..n).map(|s| entry(r, s)).collect()).collect()
}

/// Adds a body's upper triangle of `M` to the sum of those before it.
fn add_block(ex: &mut eom_sym::Exprs, sum: &mut [Vec<Id>], block: &[Vec<Id>]) {
    for (row, b) in sum.iter_mut().zip(block) {
        if row.is_empty() {
            row.extend_from_slice(b);
        } else {
            for (m, &e) in row.iter_mut().zip(b) {
                *m = ex.add(&[*m, e]);
            }
        }
    }
}

/// `a·b` of canonical components, in canonical form.
fn dot(ex: &mut eom_sym::Exprs, a: &[Id], b: &[Id]) -> Id {
    let mut terms = Vec::with_capacity(a.len());
    for (&x, &y) in a.iter().zip(b) {
        if !ex.is_zero(x) && !ex.is_zero(y) {
            terms.push(ex.canonical_product(&[x, y]));
        }
    }
    ex.add(&terms)
}

/// `½ uᵀ B u` for the upper triangle `B` of a symmetric matrix: `½ Σ B_rr u_r² +
/// Σ_{r<s} B_rs u_r u_s`, in canonical form. It is a body's `K` where its velocity and
/// angular velocity are linear in the speeds (`v = Σ ∂v/∂u_r u_r`), since its share of `M`
/// is `m ∂v/∂u_r·∂v/∂u_s + ∂ω/∂u_r·I ∂ω/∂u_s`.
fn quadratic_form(ex: &mut eom_sym::Exprs, block: &[Vec<Id>], u: &[Id]) -> Id {
    let half = ex.num(eom_sym::Rational::frac(1, 2).expect("nonzero"));
    let mut terms = Vec::new();
    for (r, row) in block.iter().enumerate() {
        for (k, &b) in row.iter().enumerate() {
            let s = r + k;
            if ex.is_zero(b) {
                continue;
            }
            let t = if s == r {
                ex.canonical_product(&[half, b, u[r], u[r]])
            } else {
                ex.canonical_product(&[b, u[r], u[s]])
            };
            terms.push(t);
        }
    }
    ex.add(&terms)
}

/// The terms of a canonical sum free of every symbol of `symbols`: the sum at those
/// symbols zero, for a sum at most linear in each of them.
fn free_of(ex: &mut eom_sym::Exprs, e: Id, symbols: &[eom_sym::Symbol]) -> Id {
    let terms: Vec<Id> = match ex.node(e) {
        eom_sym::Node::Add(ts) => ts.to_vec(),
        _ => vec![e],
    };
    let kept: Vec<Id> = terms.iter().copied().filter(|&t| !mentions(ex, t, symbols)).collect();
    if kept.len() == terms.len() { e } else { ex.add(&kept) }
}

/// Whether a monomial holds one of `symbols`: its factors and their arguments walked a few
/// levels deep (a canonical term is shallow), anything deeper searched whole.
fn mentions(ex: &eom_sym::Exprs, t: Id, symbols: &[eom_sym::Symbol]) -> bool {
    fn walk(ex: &eom_sym::Exprs, t: Id, symbols: &[eom_sym::Symbol], depth: u8) -> bool {
        use eom_sym::Node;
        if depth == 0 {
            return symbols.iter().any(|&s| ex.contains(t, s));
        }
        match ex.node(t) {
            Node::Num(_) => false,
            Node::Sym(s) => symbols.contains(s),
            Node::Pow(b, e) => walk(ex, *b, symbols, depth - 1) || walk(ex, *e, symbols, depth - 1),
            Node::Call(_, a) => walk(ex, *a, symbols, depth - 1),
            Node::Mul(fs) | Node::Add(fs) => fs.iter().any(|&f| walk(ex, f, symbols, depth - 1)),
        }
    }
    walk(ex, t, symbols, 6)
}

/// Whether canonical velocities are linear in the speeds, with no term free of them (as
/// where positions do not depend on time of their own).
fn in_speeds(ex: &mut eom_sym::Exprs, velocities: &[Id], speeds: &[eom_sym::Symbol]) -> bool {
    velocities.iter().all(|&v| {
        let rest = free_of(ex, v, speeds);
        ex.is_zero(rest)
    })
}

/// A centre of mass's part of `F_r` (gravity, `m g·∂v/∂u_r`) and of `−F_r*`
/// (`m a·∂v/∂u_r`), for one speed, from `(m, ∂v/∂u_r, a)`: the dot products first, then
/// `m` once on each (on the collected sum, not on every term of `a`).
fn translation(
    ex: &mut eom_sym::Exprs,
    (mass, partial, acceleration): (Id, &[Id], &[Id]),
    gravity: &[Id],
    active: &mut Vec<Id>,
    star: &mut Vec<Id>,
) {
    weight(ex, mass, partial, gravity, active);
    let inertia = dot(ex, acceleration, partial);
    if !ex.is_zero(inertia) {
        star.push(ex.canonical_product(&[mass, inertia]));
    }
}

/// A centre of mass's part of `F_r` from gravity, `m g·∂v/∂u_r`, for one speed: the dot
/// product first, then `m` once on it.
fn weight(ex: &mut eom_sym::Exprs, mass: Id, partial: &[Id], gravity: &[Id], active: &mut Vec<Id>) {
    let weight = dot(ex, gravity, partial);
    if !ex.is_zero(weight) {
        active.push(ex.canonical_product(&[mass, weight]));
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
