//! The terms of Lagrange's equation (9) from the bodies' velocities and accelerations, and
//! `M`, `F` read off the residual: the route that scales to long chains.
//!
//! For a body at `r(q)` with angle `θ(q)` and constant mass and inertia,
//! `K = Σ ½ m v·v + ½ Θ ω²` with `v = J q̇`, `J = ∂r/∂q = ∂v/∂q̇`, so
//!
//! ```text
//! ∂K/∂q̇ᵢ = Σ m v·∂v/∂q̇ᵢ + Θ ω ∂ω/∂q̇ᵢ        ∂K/∂qᵢ = Σ m v·∂v/∂qᵢ + Θ ω ∂ω/∂qᵢ
//! d/dt ∂K/∂q̇ᵢ − ∂K/∂qᵢ = Σ m a·∂v/∂q̇ᵢ + Θ α ∂ω/∂q̇ᵢ   (a = v̇, α = ω̇)
//! ```
//!
//! Each sum runs over the few bodies that move with `qᵢ` and multiplies small
//! expressions, where differentiating `K` and then `∂K/∂q̇ᵢ` in time walks all of `K` for
//! every coordinate. The results are the same polynomials in canonical form, so the same
//! nodes as the textbook route of [`crate::lagrange`] (`residual_route` there), which
//! remains for systems this one does not cover: a mass or inertia that depends on the
//! coordinates, a position or angle that contains a velocity.
//!
//! The residual `d/dt ∂K/∂q̇ᵢ − ∂K/∂qᵢ + ∂Π/∂qᵢ − Qᵢ` is linear in `q̈`: `M_ij` is the sum
//! of its terms in `q̈_j` with that factor taken out, `−Fᵢ` the sum of the others, in one
//! pass over the terms instead of one derivative per `q̈_j`.

use std::collections::HashMap;

use eom_sym::{Exprs, Id, Node, Symbol, SymbolKind};

use crate::System;
use crate::equations::{BodyTerms, LagrangeTerms};

/// The residual of one row of eq. (9), `accelerated + Σ parts`: the part with the
/// accelerations (`d/dt ∂K/∂q̇ᵢ − ∂K/∂qᵢ`) and the others (`∂Π/∂qᵢ`, `−Qᵢ`).
pub(crate) struct Row {
    pub(crate) accelerated: Id,
    pub(crate) parts: Vec<Id>,
}

/// One velocity component of a body (its mass or inertia goes with its derivatives).
struct Component {
    /// `v_x`, `v_y` or `ω`, canonical.
    velocity: Id,
    /// Its time derivative, canonical.
    acceleration: Id,
}

/// Whether the route applies: masses and inertias free of coordinates and their
/// derivatives, positions and angles free of derivatives.
pub(crate) fn applies(system: &System) -> bool {
    let ex = &system.exprs;
    let moving = |e: Id| {
        ex.free_symbols(e).into_iter().any(|s| {
            matches!(ex.symbol_kind(s), SymbolKind::Coordinate | SymbolKind::Derivative { .. })
        })
    };
    let with_rates = |e: Id| {
        ex.free_symbols(e)
            .into_iter()
            .any(|s| matches!(ex.symbol_kind(s), SymbolKind::Derivative { .. }))
    };
    system.bodies.iter().all(|b| {
        !moving(b.mass)
            && !b.inertia.is_some_and(moving)
            && !b.position.iter().any(|&p| with_rates(p))
            && !b.angle.is_some_and(with_rates)
    })
}

/// The Lagrange terms and the residual of eq. (9) for every coordinate.
pub(crate) fn lagrange_terms(
    ex: &mut Exprs,
    system: &System,
    bodies: &[BodyTerms],
    potentials: &[Id],
    generalized: &[Id],
    q: &[Symbol],
    qd: &[Symbol],
) -> (Vec<LagrangeTerms>, Vec<Row>) {
    let n = q.len();
    let coordinate_of: HashMap<Symbol, usize> =
        q.iter().enumerate().map(|(i, &s)| (s, i)).collect();
    let velocity_of: HashMap<Symbol, usize> = qd.iter().enumerate().map(|(i, &s)| (s, i)).collect();

    // Per component: ∂v/∂q̇ᵢ and ∂v/∂qᵢ, indexed by coordinate, only where nonzero.
    let mut components: Vec<Component> = Vec::new();
    let mut by_velocity: Vec<Vec<(usize, Id)>> = vec![Vec::new(); n];
    let mut by_coordinate: Vec<Vec<(usize, Id)>> = vec![Vec::new(); n];
    let velocity_ids: HashMap<Id, usize> =
        qd.iter().enumerate().map(|(i, &s)| (ex.sym(s), i)).collect();
    let mut has_velocity: HashMap<Id, bool> = HashMap::new();
    for (body, terms) in system.bodies.iter().zip(bodies) {
        let mut parts = vec![(body.mass, terms.velocity[0]), (body.mass, terms.velocity[1])];
        if let (Some(w), Some(inertia)) = (terms.angular_velocity, body.inertia) {
            parts.push((inertia, w));
        }
        for (weight, velocity) in parts {
            if ex.is_zero(velocity) {
                continue;
            }
            let weight = ex.canonical(weight);
            let c = components.len();
            // ∂v/∂q̇: v is linear in the velocities, so these are its coefficients.
            let linear = coefficients(ex, velocity, &velocity_ids, &mut has_velocity);
            for s in ex.free_symbols(velocity) {
                let (list, i, d) = if let Some(&i) = velocity_of.get(&s) {
                    let d = match &linear {
                        Some(by) => by.get(&i).copied().unwrap_or_else(|| ex.zero()),
                        None => {
                            let d = ex.diff(velocity, s);
                            ex.canonical(d)
                        }
                    };
                    (&mut by_velocity, i, d)
                } else if let Some(&i) = coordinate_of.get(&s) {
                    let d = ex.diff(velocity, s);
                    (&mut by_coordinate, i, ex.canonical(d))
                } else {
                    continue;
                };
                if !ex.is_zero(d) {
                    // weight · ∂v/∂s, the part every product below shares.
                    let wd = product(ex, &[weight, d]);
                    list[i].push((c, wd));
                }
            }
            let a = ex.dt(velocity);
            let acceleration = ex.canonical(a);
            components.push(Component { velocity, acceleration });
        }
    }

    // ∂Π/∂qᵢ from the parts of Π (each body's, each spring's) that contain qᵢ.
    let mut dpi: Vec<Vec<Id>> = vec![Vec::new(); n];
    for &part in potentials {
        for s in ex.free_symbols(part) {
            if let Some(&i) = coordinate_of.get(&s) {
                let d = ex.diff(part, s);
                dpi[i].push(ex.canonical(d));
            }
        }
    }

    let mut lagrange = Vec::with_capacity(n);
    let mut residuals = Vec::with_capacity(n);
    for i in 0..n {
        let mut inertial = Vec::with_capacity(by_velocity[i].len());
        let mut momentum = Vec::with_capacity(by_velocity[i].len());
        for &(c, wj) in &by_velocity[i] {
            let c = &components[c];
            inertial.push(product(ex, &[wj, c.acceleration]));
            momentum.push(product(ex, &[wj, c.velocity]));
        }
        let mut dk_dq = Vec::with_capacity(by_coordinate[i].len());
        for &(c, wd) in &by_coordinate[i] {
            let c = &components[c];
            dk_dq.push(product(ex, &[wd, c.velocity]));
        }
        // Sums of canonical expressions and their rational multiples are canonical as
        // they are: `add` collects like terms.
        let inertial = ex.add(&inertial);
        let dk_dqd = ex.add(&momentum);
        let dk_dq = ex.add(&dk_dq);
        let ddt = ex.add2(inertial, dk_dq);
        let dpi_dq = ex.add(&dpi[i]);
        let minus_q = ex.neg(generalized[i]);
        residuals.push(Row { accelerated: inertial, parts: vec![dpi_dq, minus_q] });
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

/// The canonical form of a product of canonical expressions, multiplied out term by term
/// ([`Exprs::canonical_product`]).
pub(crate) fn product(ex: &mut Exprs, factors: &[Id]) -> Id {
    ex.canonical_product(factors)
}

/// The coefficients of a canonical `v` linear in the velocities, by velocity: the terms
/// with `q̇ᵢ` as a plain factor, that factor taken out (the canonical `∂v/∂q̇ᵢ`). `None`
/// when a term has a velocity in another way, or none.
fn coefficients(
    ex: &mut Exprs,
    v: Id,
    velocities: &HashMap<Id, usize>,
    memo: &mut HashMap<Id, bool>,
) -> Option<HashMap<usize, Id>> {
    let terms: Vec<Id> = match ex.node(v) {
        Node::Add(ts) => ts.to_vec(),
        _ => vec![v],
    };
    let mut by: Vec<(usize, Vec<Id>)> = Vec::new();
    for t in terms {
        let factors: Vec<Id> = match ex.node(t) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![t],
        };
        let mut found = None;
        for (k, &f) in factors.iter().enumerate() {
            if let Some(&i) = velocities.get(&f) {
                if found.is_some() {
                    return None;
                }
                found = Some((k, i));
            } else if !free(ex, f, velocities, memo) {
                return None;
            }
        }
        let (k, i) = found?;
        let others: Vec<Id> =
            factors.iter().enumerate().filter(|&(m, _)| m != k).map(|(_, &f)| f).collect();
        let rest = ex.mul_sorted(&others);
        match by.iter_mut().find(|(j, _)| *j == i) {
            Some((_, list)) => list.push(rest),
            None => by.push((i, vec![rest])),
        }
    }
    Some(by.into_iter().map(|(i, list)| (i, ex.add(&list))).collect())
}

/// `M_ij` (row `i`) and `Fᵢ` of a residual `r + Σ parts` whose canonical `r` holds the
/// accelerations (each term at most one, as a plain factor) and whose `parts` are free of
/// them: `M_ij` is the sum of the terms of `r` in `q̈_j` with that factor taken out, `Fᵢ`
/// minus the other terms and the parts. `None` when a term of `r` or a part does not have
/// that shape (the caller then differentiates).
pub(crate) fn split_row(
    ex: &mut Exprs,
    r: Id,
    parts: &[Id],
    qdd: &[Symbol],
    free_of_qdd: &mut HashMap<Id, bool>,
) -> Option<(Vec<Id>, Id)> {
    let acceleration: HashMap<Id, usize> =
        qdd.iter().enumerate().map(|(j, &s)| (ex.sym(s), j)).collect();
    if !parts.iter().all(|&p| free(ex, p, &acceleration, free_of_qdd)) {
        return None;
    }
    let terms: Vec<Id> = match ex.node(r) {
        Node::Add(ts) => ts.to_vec(),
        _ => vec![r],
    };
    let mut rows: Vec<Vec<Id>> = vec![Vec::new(); qdd.len()];
    let mut f: Vec<Id> = Vec::with_capacity(terms.len() + parts.len());
    for &p in parts {
        f.push(ex.neg(p));
    }
    for t in terms {
        let factors: &[Id] = match ex.node(t) {
            Node::Mul(fs) => fs,
            _ => std::slice::from_ref(&t),
        };
        let mut found: Option<(usize, usize)> = None;
        for (k, &x) in factors.iter().enumerate() {
            if let Some(&j) = acceleration.get(&x) {
                if found.is_some() {
                    return None;
                }
                found = Some((k, j));
            } else if !free(ex, x, &acceleration, free_of_qdd) {
                return None;
            }
        }
        match found {
            Some((k, j)) => {
                let others: Vec<Id> =
                    factors.iter().enumerate().filter(|&(m, _)| m != k).map(|(_, &x)| x).collect();
                rows[j].push(ex.mul_sorted(&others));
            }
            None => f.push(ex.neg(t)),
        }
    }
    // A canonical monomial without one of its factors, or negated, is canonical, and so is
    // a sum of them.
    let m: Vec<Id> = rows.iter().map(|terms| ex.add(terms)).collect();
    Some((m, ex.add(&f)))
}

/// Whether `e` contains no acceleration (memoized: factors repeat across terms).
fn free(
    ex: &Exprs,
    e: Id,
    acceleration: &HashMap<Id, usize>,
    memo: &mut HashMap<Id, bool>,
) -> bool {
    if let Some(&v) = memo.get(&e) {
        return v;
    }
    let v = match ex.node(e) {
        Node::Num(_) => true,
        Node::Sym(_) => !acceleration.contains_key(&e),
        Node::Add(xs) | Node::Mul(xs) => xs.iter().all(|&x| free(ex, x, acceleration, memo)),
        Node::Pow(b, x) => free(ex, *b, acceleration, memo) && free(ex, *x, acceleration, memo),
        Node::Call(_, a) => free(ex, *a, acceleration, memo),
    };
    memo.insert(e, v);
    v
}
