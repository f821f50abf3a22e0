//! Property tests over random chain models: a cart or a rolling wheel under 1 to 4 links of
//! random masses and lengths, each link a uniform rod or a body with an inertia of its own,
//! and random values of the base's parameters and of gravity.
//!
//! - Lagrange and Newton–Euler give the same `M` and `F`, by canonical form (a proof, not
//!   a sampling);
//! - without input the energy `K + Π` stays constant along a simulated trajectory;
//! - the generated code, compiled, computes the `rhs` and the energy the tape computes, at
//!   random parameter values and states;
//! - the chain in relative joint angles `q` is the chain in absolute angles `θ = J q` (`J`
//!   lower triangular, all ones): at random states `M_rel(q) = Jᵀ M_abs(J q) J`,
//!   `F_rel = Jᵀ F_abs` and the energies agree.

use eom_bench::compiled::{COMPILED, Compiled};
use eom_mech::Equations;
use eom_mech::chain::{Angles, Base, Link, chain_in, chain_with};
use eom_sim::{Constant, Dopri5, Dynamics};
use eom_sym::Method;
use proptest::prelude::*;

fn link() -> impl Strategy<Value = Link> {
    (0.05f64..5.0, 0.1f64..2.0, prop::option::of(0.001f64..1.0))
        .prop_map(|(mass, length, inertia)| Link { mass, length, inertia })
}

fn base() -> impl Strategy<Value = Base> {
    prop_oneof![Just(Base::Cart), Just(Base::Wheel)]
}

/// A value for the parameter `name` from `unit` in [0, 1): masses, inertias, lengths,
/// the wheel's radius and gravity in ranges a real chain might have.
fn value(name: &str, unit: f64) -> f64 {
    let (lo, hi) = match name {
        "g" => (1.0, 20.0),
        "r" => (0.05, 0.5),
        n if n.starts_with("Theta") => (0.001, 1.0),
        n if n.starts_with("m_") => (0.05, 5.0),
        n if n.starts_with("l_") => (0.1, 2.0),
        n => panic!("no range for the parameter `{n}`"),
    };
    lo + (hi - lo) * unit
}

/// A chain whose base parameters and gravity take values from `units` (the links keep
/// the values of their `Link`).
fn random_chain(base: Base, links: &[Link], units: &[f64]) -> eom_mech::System {
    random_chain_in(base, Angles::Absolute, links, units)
}

/// [`random_chain`] with its angles measured as `angles` says.
fn random_chain_in(base: Base, angles: Angles, links: &[Link], units: &[f64]) -> eom_mech::System {
    let mut sys = chain_in(base, angles, links).expect("a chain");
    for (p, &u) in sys.parameters.iter_mut().zip(units) {
        let name = p.quantity.name.as_str();
        let link_value = ["m_", "l_", "Theta_"]
            .iter()
            .any(|pre| name.strip_prefix(pre).is_some_and(|i| i.parse::<usize>().is_ok()));
        if !link_value {
            p.value = value(name, u);
        }
    }
    sys
}

/// `M`, `F`, `K` and `Π` of `eq` evaluated at the state `x` (coordinates, then speeds) and
/// the inputs `u`, with the model's parameter values.
fn evaluate(eq: &Equations, x: &[f64], u: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>, f64, f64) {
    let sys = &eq.system;
    let mut known: Vec<(eom_sym::Symbol, f64)> =
        eq.state.symbols().into_iter().zip(x.iter().copied()).collect();
    known.extend(eq.inputs().into_iter().zip(u.iter().copied()));
    known.extend(sys.parameters.iter().map(|p| (p.quantity.symbol, p.value)));
    let n = eq.dof();
    let mut roots: Vec<eom_sym::Id> = eq.mass_matrix.iter().flatten().copied().collect();
    roots.extend(&eq.forcing);
    roots.push(eq.kinetic_energy);
    roots.push(eq.potential_energy);
    let value = |s: eom_sym::Symbol| known.iter().find(|(k, _)| *k == s).map(|(_, v)| *v);
    let v = sys.exprs.eval_many(&roots, &value).expect("evaluates");
    let m = v[..n * n].chunks(n).map(<[f64]>::to_vec).collect();
    (m, v[n * n..n * n + n].to_vec(), v[n * n + n], v[n * n + n + 1])
}

proptest! {
    // A fixed seed: the same chains on every run (`PROPTEST_RNG_SEED` explores others).
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1),
        ),
        ..ProptestConfig::default()
    })]

    /// Newton–Euler from free bodies (the pins and the contact cut, reactions eliminated)
    /// gives Lagrange's `M` and `F`, entry by entry, by canonical form.
    #[test]
    fn lagrange_equals_newton(base in base(), links in prop::collection::vec(link(), 1..=4)) {
        let sys = chain_with(base, &links).unwrap();
        let l = eom_mech::lagrange(&sys).unwrap();
        let n = eom_mech::newton(&sys).unwrap_or_else(|e| panic!("{e}"));
        let a = eom_mech::compare(&l, &n);
        prop_assert!(a.equal, "{:?}", a.differences);
        prop_assert_eq!(a.method, Method::Canonical);
        prop_assert_eq!(n.reactions().len(), 2 * links.len() + if base == Base::Cart { 1 } else { 2 });
    }

    /// Kane's `F_r + F_r* = 0` gives Lagrange's `M` and `F` on random chains in either
    /// convention: by canonical form where both derive canonically, else by the exact
    /// randomized test (the working forms of the two methods are built alike).
    #[test]
    fn lagrange_equals_kane(
        base in base(),
        relative in any::<bool>(),
        links in prop::collection::vec(link(), 1..=4),
        units in prop::collection::vec(0.0f64..1.0, 4),
    ) {
        let angles = if relative { Angles::Relative } else { Angles::Absolute };
        let sys = random_chain_in(base, angles, &links, &units);
        let l = eom_mech::lagrange(&sys).unwrap();
        let k = eom_mech::kane(&sys).unwrap_or_else(|e| panic!("{e}"));
        prop_assert_eq!(l.form, k.form);
        let a = eom_mech::compare(&l, &k);
        prop_assert!(a.equal, "{:?}", a.differences);
        if l.form == eom_mech::Form::Canonical {
            prop_assert_eq!(a.method, Method::Canonical);
        }
    }

    /// Without input and without dissipation, `K + Π` is constant along a trajectory of
    /// 1 s from a random state (DOPRI5 at rtol 1e-10 through the tape).
    #[test]
    fn energy_is_conserved_without_input(
        base in base(),
        links in prop::collection::vec(link(), 1..=3),
        units in prop::collection::vec(0.0f64..1.0, 4),
        angles in prop::collection::vec(-3.0f64..3.0, 4),
        rates in prop::collection::vec(-2.0f64..2.0, 5),
    ) {
        let sys = random_chain(base, &links, &units);
        let eq = eom_mech::lagrange(&sys).unwrap();
        let tape = eom_tape::TapeModel::new(&eq).unwrap();
        let n = eq.dof();
        let mut x0 = vec![0.0; 2 * n];
        x0[0] = angles[0];
        x0[1..n].copy_from_slice(&angles[1..n]);
        x0[n..].copy_from_slice(&rates[..n]);
        let solver = Dopri5::new().with_rtol(1e-10).with_atol(1e-12).with_max_steps(200_000);
        let sol = solver.solve(&tape, &Constant(vec![0.0]), 0.0, 1.0, &x0).unwrap();
        let e0 = tape.energy(&x0);
        // The size of the energies exchanged: the largest |K + Π| along the way.
        let scale = 1.0 + e0.abs() + sol.states().map(|x| tape.energy(x).abs()).fold(0.0, f64::max);
        for (t, x) in sol.times().iter().zip(sol.states()) {
            let drift = (tape.energy(x) - e0).abs();
            prop_assert!(drift <= 1e-7 * scale, "t = {t}: drift {drift:e} of {e0}");
        }
    }

    /// Every compiled chain's generated `rhs` and energy equal the tape's at random values
    /// of all its parameters and at random states and inputs.
    #[test]
    fn generated_code_computes_what_the_tape_computes(
        which in 0usize..64,
        units in prop::collection::vec(0.0f64..1.0, 32),
        state in prop::collection::vec(-3.0f64..3.0, 18),
        input in -5.0f64..5.0,
    ) {
        let small: Vec<&Compiled> = COMPILED.iter().filter(|c| c.links <= 8).collect();
        let c = small[which % small.len()];
        let p: Vec<f64> = c.parameters.iter().zip(&units).map(|(n, &u)| value(n, u)).collect();
        let link = Link { inertia: c.own_inertias.then_some(0.0), ..Link::default() };
        let eq = eom_mech::lagrange(&chain_in(c.base, c.angles, &vec![link; c.links]).unwrap()).unwrap();
        let mut tape = eom_tape::TapeModel::new(&eq).unwrap();
        for (name, &v) in c.parameters.iter().zip(&p) {
            tape.set_parameter(name, v).unwrap();
        }
        let nx = 2 * eq.dof();
        let x = &state[..nx];
        let u = [input];
        let mut expected = vec![0.0; nx];
        tape.rhs(0.0, x, &u, &mut expected);
        let got = (c.rhs)(&p, x, &u).expect("the lengths fit");
        for (i, (a, b)) in got.iter().zip(&expected).enumerate() {
            prop_assert!((a - b).abs() <= 1e-8 * (1.0 + b.abs()), "{} x'[{i}]: {a} vs {b}", c.links);
        }
        let (e, f) = ((c.energy)(&p, x).unwrap(), tape.energy(x));
        prop_assert!((e - f).abs() <= 1e-10 * (1.0 + f.abs()), "energy {e} vs {f}");
    }

    /// The chain in relative angles `q_i` and the chain in absolute angles
    /// `theta_i = q_1 + … + q_i` of the same random links, base and gravity are one system:
    /// with `J` the Jacobian of `(x, theta)` by `(x, q)` (1 for `x`, below it the
    /// lower-triangular matrix of ones), `M_rel = Jᵀ M_abs J`, `F_rel = Jᵀ F_abs` and the
    /// energies are equal, at random states, rates and inputs (numerically; the relative
    /// chain's `M` and `F` are in the working form, not canonical).
    #[test]
    fn relative_angles_are_a_change_of_coordinates(
        base in base(),
        links in prop::collection::vec(link(), 1..=4),
        units in prop::collection::vec(0.0f64..1.0, 4),
        angles in prop::collection::vec(-3.0f64..3.0, 5),
        rates in prop::collection::vec(-2.0f64..2.0, 5),
        input in -5.0f64..5.0,
    ) {
        let rel = eom_mech::lagrange(&random_chain_in(base, Angles::Relative, &links, &units)).unwrap();
        let abs = eom_mech::lagrange(&random_chain_in(base, Angles::Absolute, &links, &units)).unwrap();
        let n = rel.dof();
        prop_assert_eq!(n, abs.dof());
        // J[k][i] = ∂(x, theta)_k / ∂(x, q)_i.
        let j = |k: usize, i: usize| -> f64 {
            if k == i || (i >= 1 && k > i) { 1.0 } else { 0.0 }
        };
        let x_rel: Vec<f64> = angles[..n].iter().chain(&rates[..n]).copied().collect();
        let mut x_abs = vec![0.0; 2 * n];
        for k in 0..n {
            for i in 0..n {
                x_abs[k] += j(k, i) * x_rel[i];
                x_abs[n + k] += j(k, i) * x_rel[n + i];
            }
        }
        let u = [input];
        let (m_rel, f_rel, k_rel, p_rel) = evaluate(&rel, &x_rel, &u);
        let (m_abs, f_abs, k_abs, p_abs) = evaluate(&abs, &x_abs, &u);
        let scale_m = 1.0 + m_abs.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        let scale_f = 1.0 + f_abs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for (a, (m_row, f)) in m_rel.iter().zip(&f_rel).enumerate() {
            for (b, &got) in m_row.iter().enumerate() {
                // (Jᵀ M_abs J)[a][b]
                let want: f64 = m_abs
                    .iter()
                    .enumerate()
                    .flat_map(|(k, row)| row.iter().enumerate().map(move |(l, m)| (k, l, m)))
                    .map(|(k, l, m)| j(k, a) * m * j(l, b))
                    .sum();
                prop_assert!((got - want).abs() <= 1e-9 * scale_m, "M[{a}][{b}]: {got} vs {want}");
            }
            let want: f64 = f_abs.iter().enumerate().map(|(k, f)| j(k, a) * f).sum();
            prop_assert!((f - want).abs() <= 1e-9 * scale_f, "F[{a}]: {f} vs {want}");
        }
        prop_assert!((k_rel - k_abs).abs() <= 1e-9 * (1.0 + k_abs.abs()), "K: {k_rel} vs {k_abs}");
        prop_assert!((p_rel - p_abs).abs() <= 1e-9 * (1.0 + p_abs.abs()), "Π: {p_rel} vs {p_abs}");
    }
}
