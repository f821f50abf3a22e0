//! Property tests over random chain models: a cart or a rolling wheel under 1 to 4 links of
//! random masses and lengths, each link a uniform rod or a body with an inertia of its own,
//! and random values of the base's parameters and of gravity.
//!
//! - Lagrange and Newton–Euler give the same `M` and `F`, by canonical form (a proof, not
//!   a sampling);
//! - without input the energy `K + Π` stays constant along a simulated trajectory;
//! - the generated code, compiled, computes the `rhs` and the energy the tape computes, at
//!   random parameter values and states.

use eom_bench::compiled::{COMPILED, Compiled};
use eom_mech::chain::{Base, Link, chain_in, chain_with};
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
    let mut sys = chain_with(base, links).expect("a chain");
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
}
