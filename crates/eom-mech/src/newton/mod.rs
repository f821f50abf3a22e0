//! Newton–Euler, the paper's section II.A: every body cut free, the reaction forces of
//! the joints and contacts as unknowns, `m r̈ = ΣF` and `Θ θ̈ = ΣM` per body (eq. 5, 6),
//! and the reactions eliminated (eq. 7, 8).
//!
//! Two things come out of the free-body equations:
//!
//! - **`M` and `F`**, by projecting the free-body equations on the coordinates
//!   ([`project`]): the reactions of ideal joints and contacts drop out (they do no
//!   virtual work; that they do is checked symbolically), and what is left is Lagrange's
//!   equation (9) term for term, so `M` and `F` are the very nodes
//!   [`lagrange`](crate::lagrange) gives.
//! - **The reactions**, by elimination as in the paper ([`eliminate`]), each then in terms
//!   of `q̈`, and for up to [`CRAMER_MAX`] coordinates in terms of `q`, `q̇` and `u` by
//!   Cramer's rule ([`reactions`]).
//!
//! [`newton`] is the pipeline, one named step per line.

mod eliminate;
mod free_body;
mod project;
mod reactions;
mod unknowns;

pub use crate::terms::newton::{
    Axis, BodyForce, ForceOrigin, FreeBody, FreeBodyEquation, FreeTorque, FrictionCheck,
    NewtonTerms, Reaction, ReactionAxis, ReducedEquation, Substitution,
};

use eom_sym::Id;

use crate::equations::Derivation;
use crate::skeleton::Skeleton;
use crate::{Equations, MechError, System};

/// Derives the equations of motion of `system` by Newton–Euler (the paper's section II.A).
///
/// Needs every constraint of the kinematics as a joint or contact (one unknown per
/// free-body equation: 3 per body with an angle and 2 per point mass in the plane, 6 and
/// 3 in space, equal to the coordinates plus the reaction unknowns), every force load
/// with its body (`on`), and springs and dampers only as torques between two planar
/// bodies' angles; a generalized force has no free-body form.
pub fn newton(system: &System) -> Result<Equations, MechError> {
    if system.has_constraints() {
        return Err(MechError::Constraint {
            of: None,
            what: "Newton–Euler does not yet take velocity or configuration constraints \
                   (wheels rolling on a plane, knife edges, closed loops): their constraint \
                   forces would be unknowns of the free bodies"
                .into(),
            hint: "derive by Lagrange's equations or Kane's method; `eom simulate` gives the \
                   motion"
                .into(),
        });
    }
    let mut s = Skeleton::new(system, crate::Form::Canonical)?;
    let outer = s.ex().set_budget(Some(CANONICAL_BUDGET));
    let result = derive(&mut s, system);
    let over = s.ex().over_budget();
    s.ex().restore_budget(outer);
    let result = if over { Err(too_large()) } else { result };
    let (record, projected, energies) = result.map_err(|e| locate(e, system))?;
    let project::Projected { mass_matrix, forcing, generalized } = projected;
    s.finish(mass_matrix, forcing, generalized, energies, Derivation::Newton(Box::new(record)))
}

/// Products of terms Newton–Euler's canonical forms may take (see [`eom_sym::Budget`]):
/// a chain of 16 links in absolute angles takes a third of it; one in relative angles
/// passes it at 9 links.
pub const CANONICAL_BUDGET: u64 = 600_000;

/// The largest number of coordinates for which reactions are given in terms of `q`, `q̇`
/// and `u` (Cramer's rule on `M q̈ = F`); above it they stay in terms of `q̈`.
pub const CRAMER_MAX: usize = 3;

/// Products of terms Cramer's rule may take for the reactions (within Newton–Euler's
/// canonical budget); past it they stay in terms of `q̈`, as above [`CRAMER_MAX`]
/// coordinates. The paper's models take 200, the heavy top 3 231; the three-joint arm
/// would take far more, and its reactions would fill pages.
pub const CRAMER_BUDGET: u64 = 20_000;

type Derived = (NewtonTerms, project::Projected, crate::skeleton::Energies);

pub(crate) fn too_large() -> MechError {
    MechError::TooLarge {
        method: "Newton–Euler".into(),
        what: "its free-body equations and the elimination of their reactions".into(),
        budget: CANONICAL_BUDGET,
        hint: "derive it by Lagrange's equations, which keep large equations in the working \
               form"
            .into(),
        at: None,
    }
}

/// A bound that was reached, with the expression of the model file that weighs most in
/// it (the one whose canonical form alone is the largest).
fn locate(e: MechError, system: &System) -> MechError {
    match e {
        MechError::TooLarge { method, what, budget, hint, at: None } => {
            let at = crate::largest_canonical(system, crate::LOCATE_BUDGET);
            MechError::TooLarge { method, what, budget, hint, at }
        }
        e => e,
    }
}

/// Past the bound, the steps stop at the next of these checks.
fn within(s: &mut Skeleton) -> Result<(), MechError> {
    if s.ex().over_budget() { Err(too_large()) } else { Ok(()) }
}

/// The steps of [`newton`], within the bound it sets.
fn derive(s: &mut Skeleton, system: &System) -> Result<Derived, MechError> {
    let (checks, problems) =
        crate::kinematics::point_checks(s.ex(), system, crate::Form::Canonical);
    if let Some((_, e)) = problems.into_iter().next() {
        return Err(e);
    }
    unknowns::constant_masses(&s.sys.exprs, system, &s.state)?;
    let unknowns = unknowns::declare(s.ex(), system)?;
    unknowns::count(system, unknowns.len())?;
    let energies = s.energies(system)?;
    within(s)?;

    let mut record = NewtonTerms { checks, ..NewtonTerms::default() };
    let free_bodies = free_body::cut_free(s.ex(), system, &energies, &unknowns)?;
    record.equations = free_body::balance(s.ex(), &free_bodies);
    let partials = s.partials(&energies.bodies);
    let terms =
        free_body::projection(s.ex(), (&energies, &partials), &free_bodies, &record.equations);
    record.free_bodies = free_bodies;
    within(s)?;
    let ex = s.ex();
    let residuals: Vec<Id> = record
        .equations
        .iter()
        .map(|e| {
            let r = ex.sub(e.lhs, e.rhs);
            ex.canonical(r)
        })
        .collect();
    let projected = project::project(s, system, &terms, &residuals, &unknowns)?;
    within(s)?;

    let ex = s.ex();
    let elimination = eliminate::eliminate(ex, &record.equations, &residuals, &unknowns)?;
    let qdd = s.state.speed_rates.clone();
    let ex = s.ex();
    // Cramer's rule within a bound of its own: past it, the reactions stay in terms of q̈.
    let left = ex.budget().map_or(CRAMER_BUDGET, |b| b.limit.saturating_sub(b.used));
    let outer = ex.set_budget(Some(left.min(CRAMER_BUDGET)));
    let mut cramer = reactions::cramer(ex, &projected.mass_matrix, &projected.forcing);
    let mut reactions =
        reactions::solved(ex, &unknowns, &elimination.values, cramer.as_ref(), &qdd);
    let over = ex.over_budget();
    if over {
        // The attempt is dropped; its work, bounded by its own limit, is not charged on
        // (a charge past that limit could spend the outer bound after the fact).
        ex.set_budget(None);
    }
    ex.restore_budget(outer);
    if over && cramer.is_some() {
        cramer = None;
        reactions = reactions::solved(ex, &unknowns, &elimination.values, None, &qdd);
    }
    record.friction = reactions::friction(ex, system, &reactions);
    record.substitutions = elimination.substitutions;
    record.reduced = elimination.reduced;
    record.reactions = reactions;
    record.determinant = cramer.map(|c| c.determinant);
    Ok((record, projected, energies))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ContactKind;
    use crate::compare::compare;
    use crate::kinematics::{Constraint, check_constraints};
    use crate::{Contact, Joint, Load, LoadKind, PlanarBody, lagrange};
    use eom_sym::{Rational, Symbol};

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
        sys.add_planar_body(PlanarBody {
            name: "rod".into(),
            mass: m,
            inertia: Some(i),
            position: [x, y],
            angle: Some(th),
            description: String::new(),
        })
        .unwrap();
        let point = if pivot_at_end { [zero, zero, zero] } else { [x, y, zero] };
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
