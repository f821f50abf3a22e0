//! Numerical trouble is an error value with the time and the state.

use eom_sim::{Dopri5, FixedStep, SimError, ZeroInput};

use crate::systems::{Blowup, NanAfter, Oscillator};

#[test]
fn nan_rhs_is_non_finite_at_its_time() {
    let err =
        Dopri5::new().solve(&NanAfter { t_nan: 0.5 }, &ZeroInput, 0.0, 1.0, &[1.0]).unwrap_err();
    match &err {
        SimError::NonFinite { t, state } => {
            assert!((t - 0.5).abs() < 1e-9, "t = {t}");
            assert_eq!(state.len(), 1);
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let message = err.to_string();
    assert!(message.contains("t = 0.5"), "{message}");
    assert!(message.contains("x = [0.60"), "{message}");
}

#[test]
fn nan_rhs_in_a_fixed_step_is_non_finite() {
    let err = FixedStep::rk4(0.01)
        .solve(&NanAfter { t_nan: 0.5 }, &ZeroInput, 0.0, 1.0, &[1.0])
        .unwrap_err();
    let SimError::NonFinite { t, state } = err else {
        panic!("expected NonFinite, got {err:?}");
    };
    assert!(t > 0.5 && t <= 0.51 + 1e-12, "t = {t}");
    assert!((state[0] - (-0.5f64).exp()).abs() < 1e-2, "{state:?}");
}

#[test]
fn non_finite_initial_state_is_reported_at_t0() {
    let err = Dopri5::new()
        .solve(&Oscillator { omega: 1.0 }, &ZeroInput, 2.0, 3.0, &[f64::NAN, 0.0])
        .unwrap_err();
    assert!(matches!(err, SimError::NonFinite { t: 2.0, .. }), "{err:?}");
}

#[test]
fn blowup_fails_before_the_singularity() {
    // x' = x² from 1 is 1/(1 − t): the solver must stop with an error, carrying t and a
    // large state, at the singularity. The numerical solution's own singularity is off by
    // about its global error, so "at" means within a few tolerances of t = 1.
    for rtol in [1e-3, 1e-6, 1e-10] {
        let err =
            Dopri5::new().with_rtol(rtol).solve(&Blowup, &ZeroInput, 0.0, 2.0, &[1.0]).unwrap_err();
        let (t, state) = match &err {
            SimError::NonFinite { t, state }
            | SimError::StepSizeUnderflow { t, state, .. }
            | SimError::MaxSteps { t, state } => (*t, state.clone()),
            other => panic!("unexpected {other:?}"),
        };
        eprintln!("rtol {rtol:e}: {err}");
        assert!(t > 0.999 && t < 1.0 + 10.0 * rtol, "t = {t}");
        assert!(state[0].is_nan() || state[0].abs() > 1e3, "{state:?}");
        assert!(err.to_string().contains("t = "));
    }
}

#[test]
fn blowup_in_a_fixed_step_is_an_error() {
    let err = FixedStep::rk4(0.01).solve(&Blowup, &ZeroInput, 0.0, 2.0, &[1.0]).unwrap_err();
    assert!(matches!(err, SimError::NonFinite { .. }), "{err:?}");
}

#[test]
fn step_budget_is_max_steps() {
    let err = Dopri5::new()
        .with_max_steps(20)
        .solve(&Oscillator { omega: 1.0 }, &ZeroInput, 0.0, 100.0, &[1.0, 0.0])
        .unwrap_err();
    let SimError::MaxSteps { t, state } = &err else {
        panic!("expected MaxSteps, got {err:?}");
    };
    assert!(*t > 0.0 && *t < 100.0);
    assert_eq!(state.len(), 2);
    assert!(err.to_string().starts_with("maximum number of steps reached at t = "));
}

#[test]
fn bad_arguments_are_errors() {
    let osc = Oscillator { omega: 1.0 };
    let x0 = [1.0, 0.0];
    let solve = |d: Dopri5<'_>, t0: f64, t1: f64, x0: &[f64]| d.solve(&osc, &ZeroInput, t0, t1, x0);
    assert!(matches!(
        solve(Dopri5::new(), 0.0, 1.0, &[1.0]),
        Err(SimError::Dimension { what: "x0", expected: 2, found: 1 })
    ));
    assert!(matches!(solve(Dopri5::new(), 1.0, 0.0, &x0), Err(SimError::InvalidArgument(_))));
    assert!(matches!(
        solve(Dopri5::new().with_rtol(-1.0), 0.0, 1.0, &x0),
        Err(SimError::InvalidArgument(_))
    ));
    assert!(matches!(
        solve(Dopri5::new().with_sample_times(vec![0.5, 0.2]), 0.0, 1.0, &x0),
        Err(SimError::InvalidArgument(_))
    ));
    assert!(matches!(
        solve(Dopri5::new().with_sample_times(vec![2.0]), 0.0, 1.0, &x0),
        Err(SimError::InvalidArgument(_))
    ));
    assert!(matches!(
        FixedStep::rk4(0.0).solve(&osc, &ZeroInput, 0.0, 1.0, &x0),
        Err(SimError::InvalidArgument(_))
    ));
}
