//! Kane's method against Lagrange: the same M and F on every model, by canonical form,
//! the same generalized active forces as eq. (10) plus gravity, and its report.

use eom_mech::{Equations, compare};
use eom_sym::Method;

fn kane_path(path: &std::path::Path) -> Equations {
    let system = eom_model::load_file(path).unwrap_or_else(|e| panic!("{e}"));
    eom_mech::kane(&system).unwrap_or_else(|e| panic!("{}: {e}", eom_tests::relative(path)))
}

/// Kane's `F_r + F_r* = 0` gives the very M and F of Lagrange's equations, node for node,
/// on every model in `models/`.
#[test]
fn kane_equals_lagrange_for_every_model() {
    let mut models: Vec<_> = std::fs::read_dir(eom_tests::root().join("models"))
        .expect("models/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    models.sort();
    assert!(models.len() >= 7, "{models:?}");
    for path in &models {
        let path = path.as_path();
        let k = kane_path(path);
        let system = eom_model::load_file(path).unwrap_or_else(|e| panic!("{e}"));
        let l = eom_mech::lagrange(&system).unwrap_or_else(|e| panic!("{e}"));
        let name = eom_tests::relative(path);
        let a = compare(&l, &k);
        assert!(a.equal, "{name}: {a:?}");
        assert_eq!(a.method, Method::Canonical, "{name}");
        let (el, ek) = (&l.system.exprs, &k.system.exprs);
        for i in 0..l.dof() {
            assert_eq!(el.to_text(l.forcing[i]), ek.to_text(k.forcing[i]), "{name} F[{i}]");
            for j in 0..l.dof() {
                let (x, y) = (l.mass_matrix[i][j], k.mass_matrix[i][j]);
                assert_eq!(el.to_text(x), ek.to_text(y), "{name} M[{i}][{j}]");
            }
        }
        let terms = k.kane_terms().expect("Kane's terms");
        assert_eq!(terms.active.len(), k.dof(), "{name}");
        if !system.speeds.is_empty() {
            // The steps are recorded with u = q̇; the equations are in the declared speeds
            // (`Wᵀ` of them, checked against Euler's equations in `speeds.rs`).
            continue;
        }
        // F_r + F_r* = 0 is M u̇ − F: F_r* at u̇ = 0 plus F_r is F.
        let mut ex = k.system.exprs.clone();
        let zero = ex.zero();
        let rest: std::collections::HashMap<_, _> =
            k.state.speed_rates.iter().map(|&s| (ex.sym(s), zero)).collect();
        for r in 0..k.dof() {
            let star = ex.subs(terms.inertia[r], &rest);
            let sum = ex.add2(terms.active[r], star);
            let sum = ex.canonical(sum);
            assert_eq!(sum, k.forcing[r], "{name}: F_{r} + F_{r}*|u̇=0 is F_{r}");
        }
    }
}

/// The paper's b = 0 and b = 1 models by Kane: the torque's generalized active force is
/// on the wheel alone (`-T/r` in x, nothing in φ) or, with the stator on the rod, also
/// `-T` on φ (eq. 14 and the literature's model).
#[test]
fn the_motor_s_reaction_is_a_generalized_active_force_on_the_rod() {
    for (name, f_phi) in
        [("wheel_rod", "g*l*m_r*sin(phi)"), ("wheel_rod_motor", "-T + g*l*m_r*sin(phi)")]
    {
        let k = kane_path(&eom_tests::model_path(name));
        let ex = &k.system.exprs;
        let t = k.kane_terms().unwrap();
        assert_eq!(ex.to_text(t.active[0]), "-T/r", "{name}");
        assert_eq!(ex.to_text(t.active[1]), f_phi, "{name}");
    }
}

/// Kane's report of every model, step by step.
#[test]
fn kane_markdown_of_every_model() {
    insta::glob!("../../models", "*.toml", |path| {
        insta::assert_snapshot!(eom_report::markdown(&kane_path(path)));
    });
}
