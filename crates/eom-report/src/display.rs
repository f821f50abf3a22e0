//! What a report shows of equations in the working form (see [`eom_mech::Form`]): each
//! expression in canonical form where that is small, as built where its text is small,
//! and otherwise a note of its size in its place, so that a report of a 64-link chain is a
//! readable file and not gigabytes of text.

use std::borrow::Cow;
use std::collections::HashMap;

use eom_mech::{Equations, Form};
use eom_sym::{Exprs, Id, SymbolKind};

/// An expression is shown in canonical form when multiplied out it has at most this many
/// terms.
const CANONICAL_TERMS: u64 = 2_000;

/// Products of terms that canonical form may take (see [`eom_sym::Budget`]), for one
/// expression and for all of a report's together (thirty point masses moving with the
/// product of thirty cosines: each entry's form is within its bound, and there are a
/// thousand entries).
const CANONICAL_BUDGET: u64 = 50_000;
const REPORT_BUDGET: u64 = 500_000;

/// An expression whose text would have more nodes than this is shown by its size.
const TEXT_NODES: u64 = 2_000;

/// `eq` as reports show it: itself in canonical form; in the working form a copy whose
/// expressions are what [`shown`] makes of them.
pub(crate) fn displayed(eq: &Equations) -> Cow<'_, Equations> {
    if eq.form == Form::Canonical {
        return Cow::Borrowed(eq);
    }
    let mut d = eq.clone();
    let mut memo: HashMap<Id, Id> = HashMap::new();
    let ex = &mut d.system.exprs;
    let mut left = REPORT_BUDGET;
    let mut show = |e: &mut Id| *e = shown(ex, *e, &mut memo, &mut left);
    for row in &mut d.mass_matrix {
        row.iter_mut().for_each(&mut show);
    }
    d.forcing.iter_mut().for_each(&mut show);
    if let Some(b) = &mut d.input_matrix {
        for row in b {
            row.iter_mut().for_each(&mut show);
        }
    }
    show(&mut d.kinetic_energy);
    show(&mut d.potential_energy);
    show(&mut d.dissipation);
    d.generalized_forces.iter_mut().for_each(&mut show);
    for b in &mut d.bodies {
        b.position.iter_mut().chain(&mut b.velocity).for_each(&mut show);
        b.angular_velocity.iter_mut().flatten().for_each(&mut show);
        show(&mut b.kinetic_energy);
        show(&mut b.potential_energy);
    }
    for l in &mut d.loads {
        for f in &mut l.forces {
            f.force.iter_mut().chain(&mut f.point).for_each(&mut show);
        }
        for t in &mut l.torques {
            t.torque.iter_mut().for_each(&mut show);
        }
        l.potential.iter_mut().chain(&mut l.dissipation).for_each(&mut show);
        l.generalized.iter_mut().for_each(&mut show);
    }
    if let Some(c) = &mut d.constraints {
        for r in c.rows.iter_mut().chain(&mut c.redundant) {
            show(&mut r.expression);
        }
        c.matrix
            .iter_mut()
            .flatten()
            .chain(&mut c.rhs)
            .chain(&mut c.acceleration)
            .for_each(&mut show);
        for w in &mut c.wheels {
            w.axle.iter_mut().chain(&mut w.to_contact).chain(&mut w.height).for_each(&mut show);
            show(&mut w.scale);
        }
    }
    Cow::Owned(d)
}

/// `e` in canonical form if it is small multiplied out and its text is small, else as it
/// is if its text is small, else a stand-in symbol that names its size.
fn shown(ex: &mut Exprs, e: Id, memo: &mut HashMap<Id, Id>, left: &mut u64) -> Id {
    if let Some(&s) = memo.get(&e) {
        return s;
    }
    let mut s = e;
    if *left > 0 && ex.expanded_size(&[e]) <= CANONICAL_TERMS {
        let outer = ex.set_budget(Some(CANONICAL_BUDGET.min(*left)));
        let c = ex.canonical(e);
        // A canonical form too long to print gives way to the form as built, which may
        // be short (a product of sums multiplied out).
        if !ex.over_budget() && ex.tree_size_at_most(c, TEXT_NODES) {
            s = c;
        }
        *left = left.saturating_sub(ex.budget().map_or(0, |b| b.used));
        ex.restore_budget(outer);
    }
    if !ex.tree_size_at_most(s, TEXT_NODES) {
        let name = format!("⟨an expression of {} shared nodes, not printed⟩", ex.dag_size(&[e]));
        let symbol = ex.declare(&name, SymbolKind::Plain).expect("a name no model can declare");
        s = ex.sym(symbol);
    }
    memo.insert(e, s);
    s
}
