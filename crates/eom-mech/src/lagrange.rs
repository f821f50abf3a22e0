//! Lagrange's equations (9): energies of the bodies, virtual work of the loads, and the
//! mass matrix and forcing that follow.

use std::collections::HashMap;

use eom_sym::{Exprs, Id, Symbol};

use crate::equations::{Derivation, LagrangeTerms};
use crate::inertial::Row;
use crate::skeleton::Skeleton;
use crate::{Equations, Form, MechError, System};

/// The largest number of terms, multiplied out, that the mass matrix and forcing of the
/// working form may have for the derivation to go on to the canonical form (see
/// [`Form`]). The canonical pass costs about 15–35 µs per term of this estimate (a
/// release build, measured on chains of 2–8 links in both conventions), so the bound
/// keeps it near 10 ms on top of the working form's: the models of `models/` have at most
/// 25; a chain in relative angles passes it at 4 links (1238, a canonical pass of 18 ms
/// against 0.5 ms for the working form), one in absolute angles at 7 (its terms grow as
/// `n³`, relative angles' as `n⁵`). At 2000, the bound of before, a 4-link relative chain
/// took three times as long as an absolute one to derive and generate (issue 15).
/// `cargo run --release -p eom-bench --example canonical_cost` measures it.
pub const CANONICAL_MAX_TERMS: u64 = 500;

/// The bound of [`CANONICAL_MAX_TERMS`] for a spatial model, on the terms of `K` and `Π`
/// multiplied out. A spatial model's working `M` is built from composite inertias in
/// ground components (rotated inertia tensors), whose estimate says little about the
/// canonical size, so the energies are measured instead: the models of `models/` have at
/// most 229 (the three-joint arm, 5 ms in canonical form). A chain of rotations about
/// different axes has a canonical form exponential in its length (each product of sines
/// and cosines of `k` angles is a sum of up to `2^(k−1)` harmonics): a spatial chain of two
/// two-axis links (382) takes 0.1 s by Lagrange and 0.4 s by Kane in canonical form, one of
/// three links (6422) has 7 million terms in `M` and `F`. Such chains stay in the working
/// form.
pub const CANONICAL_MAX_TERMS_SPATIAL: u64 = 300;

/// A bound on the products of terms of the canonical route (see [`eom_sym::Budget`]), in
/// case the estimate above is far off.
pub const CANONICAL_BUDGET: u64 = 2_000_000;

/// Derives the equations of motion of `system` by Lagrange's equations (9). The
/// equations are first built in the working form, whose size does not depend on the
/// choice of coordinates; where their canonical form is small (at most
/// 500 terms multiplied out, `CANONICAL_MAX_TERMS`), the derivation is done again in canonical form, with
/// every term of eq. (9) recorded for the report.
pub fn lagrange(system: &System) -> Result<Equations, MechError> {
    lagrange_in(system, None)
}

/// [`lagrange`] in the form asked for (`None`: as [`lagrange`] chooses).
pub fn lagrange_in(system: &System, form: Option<Form>) -> Result<Equations, MechError> {
    match form {
        Some(Form::Working) => working(system),
        Some(Form::Canonical) => Ok(canonical(system, None)?.expect("no bound to go past")),
        None => match route(system, || Derivation::Lagrange(Vec::new()))? {
            Route::Working(w) => Ok(w),
            Route::Canonical(w) => match canonical(system, Some(CANONICAL_BUDGET))? {
                Some(c) => Ok(c),
                None => w.map_or_else(|| working(system), Ok),
            },
        },
    }
}

/// Which form a derivation ends in ([`route`]).
pub(crate) enum Route {
    /// Too large for the canonical form: these working equations are the result.
    Working(Equations),
    /// Small enough: derive again in canonical form; the working equations, where they
    /// were built to decide, are the result should the canonical pass go past its bound.
    Canonical(Option<Equations>),
}

/// Whether `system` is small enough for the canonical form. A planar model says so by its
/// working `M` and `F` multiplied out (at most [`CANONICAL_MAX_TERMS`]); a spatial one by
/// its working energies alone (at most [`CANONICAL_MAX_TERMS_SPATIAL`]), so that a small
/// spatial model is not first derived in the working form, and a large one's energies are
/// not computed twice. `derivation` records the working equations.
pub(crate) fn route(
    system: &System,
    derivation: impl Fn() -> Derivation,
) -> Result<Route, MechError> {
    let mut s = Skeleton::new(system, Form::Working)?;
    let energies = s.energies(system)?;
    if system.is_spatial() {
        let size = s.ex().expanded_size(&[energies.kinetic, energies.potential]);
        if size <= CANONICAL_MAX_TERMS_SPATIAL {
            return Ok(Route::Canonical(None));
        }
        return Ok(Route::Working(working_from(s, system, energies, derivation())?));
    }
    let w = working_from(s, system, energies, derivation())?;
    let mut roots: Vec<Id> = w.mass_matrix.iter().flatten().copied().collect();
    roots.extend(&w.forcing);
    if w.system.exprs.expanded_size(&roots) <= CANONICAL_MAX_TERMS {
        Ok(Route::Canonical(Some(w)))
    } else {
        Ok(Route::Working(w))
    }
}

/// The canonical route; `Ok(None)` when it went past `budget`.
fn canonical(system: &System, budget: Option<u64>) -> Result<Option<Equations>, MechError> {
    let mut s = Skeleton::new(system, Form::Canonical)?;
    let outer = s.ex().set_budget(budget);
    let result = canonical_equations(&mut s, system);
    let over = s.ex().over_budget() || matches!(result, Ok(None));
    s.ex().restore_budget(outer);
    if over {
        return Ok(None);
    }
    let (mass_matrix, forcing, generalized, energies, lagrange) =
        result?.expect("within the bound");
    s.finish(mass_matrix, forcing, generalized, energies, Derivation::Lagrange(lagrange)).map(Some)
}

/// The working-form route: `M` and `F` from the bodies' velocities as built.
fn working(system: &System) -> Result<Equations, MechError> {
    working_with(system, Derivation::Lagrange(Vec::new()))
}

/// The working-form route, recorded as `derivation` (which has no steps: the working
/// form's equations are Lagrange's and Kane's alike).
pub(crate) fn working_with(
    system: &System,
    derivation: Derivation,
) -> Result<Equations, MechError> {
    let mut s = Skeleton::new(system, Form::Working)?;
    let energies = s.energies(system)?;
    working_from(s, system, energies, derivation)
}

/// The working-form route from the energies and virtual work already computed in `s`.
fn working_from(
    mut s: Skeleton,
    system: &System,
    energies: crate::skeleton::Energies,
    derivation: Derivation,
) -> Result<Equations, MechError> {
    let generalized = s.generalized_forces(&energies.loads);
    let state = s.state.clone();
    let (mass_matrix, forcing) =
        crate::inertial::working_equations(s.ex(), system, &energies, &generalized, &state);
    s.finish(mass_matrix, forcing, generalized, energies, derivation)
}

type Canonical = (Vec<Vec<Id>>, Vec<Id>, Vec<Id>, crate::skeleton::Energies, Vec<LagrangeTerms>);

/// `M`, `F`, `Q`, the energies and the terms of eq. (9), canonical; `None` as soon as the
/// work goes past the bound in force.
fn canonical_equations(s: &mut Skeleton, system: &System) -> Result<Option<Canonical>, MechError> {
    let energies = s.energies(system)?;
    if s.ex().over_budget() {
        return Ok(None);
    }
    // Generalized forces, eq. (10), summed over the loads.
    let generalized = s.generalized_forces(&energies.loads);

    // Lagrange's equation (9) per coordinate; its residual is M q̈ − F.
    let (q, qd) = (s.state.coordinates.clone(), s.state.speeds.clone());
    let (lagrange, rows) = if crate::inertial::applies(system) {
        let ex = s.ex();
        crate::inertial::lagrange_terms(
            ex,
            system,
            &energies.bodies,
            &energies.potential_parts,
            &generalized,
            &q,
            &qd,
        )
    } else {
        let (k, pi) = (energies.kinetic, energies.potential);
        let (terms, residuals) = residual_route(s.ex(), k, pi, &generalized, &q, &qd);
        let rows =
            residuals.into_iter().map(|r| Row { accelerated: r, parts: Vec::new() }).collect();
        (terms, rows)
    };
    if s.ex().over_budget() {
        return Ok(None);
    }
    let qdd = s.state.speed_rates.clone();
    let mut free_of_qdd = HashMap::new();
    let mut mass_matrix = Vec::with_capacity(rows.len());
    let mut forcing = Vec::with_capacity(rows.len());
    for row in &rows {
        let ex = s.ex();
        let split =
            crate::inertial::split_row(ex, row.accelerated, &row.parts, &qdd, &mut free_of_qdd);
        let (m, f) = match split {
            Some(mf) => mf,
            None => {
                let mut all = vec![row.accelerated];
                all.extend(&row.parts);
                let residual = ex.add(&all);
                s.split(residual)
            }
        };
        mass_matrix.push(m);
        forcing.push(f);
    }
    Ok(Some((mass_matrix, forcing, generalized, energies, lagrange)))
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

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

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
                &eq.state.speeds,
            );
            for (i, (old, new)) in terms.iter().zip(eq.lagrange_terms().unwrap()).enumerate() {
                assert_eq!(old.dk_dqd, new.dk_dqd, "{links} {base:?} dK/dqd {i}");
                assert_eq!(old.ddt_dk_dqd, new.ddt_dk_dqd, "{links} {base:?} ddt {i}");
                assert_eq!(old.dk_dq, new.dk_dq, "{links} {base:?} dK/dq {i}");
                assert_eq!(old.dpi_dq, new.dpi_dq, "{links} {base:?} dPi/dq {i}");
            }
            let zero = ex.zero();
            let none: HashMap<Id, Id> =
                eq.state.speed_rates.iter().map(|&s| (ex.sym(s), zero)).collect();
            for (i, &r) in residuals.iter().enumerate() {
                for (j, &a) in eq.state.speed_rates.iter().enumerate() {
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
