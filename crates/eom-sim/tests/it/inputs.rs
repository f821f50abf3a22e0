//! Inputs: constants, piecewise signals, closures and state feedback.

use eom_sim::{Constant, Dopri5, FixedStep, FnInput, Input, Piecewise, SimError, StateFeedback};

use crate::systems::{DoubleIntegrator, Pendulum};

#[test]
fn state_feedback_stabilizes_a_double_integrator() {
    // u = −K x with K = [1, √2]: poles of s² + √2 s + 1, damping 1/√2.
    let k = StateFeedback::new(vec![1.0, 2f64.sqrt()], 1, 2).unwrap();
    let sol =
        Dopri5::new().with_rtol(1e-9).solve(&DoubleIntegrator, &k, 0.0, 20.0, &[1.0, 0.0]).unwrap();
    let x = sol.final_state();
    assert!(x[0].hypot(x[1]) < 1e-5, "{x:?}");
    // The recorded input is the law at each sample.
    for (x, u) in sol.states().zip(sol.inputs()) {
        assert!((u[0] + x[0] + 2f64.sqrt() * x[1]).abs() < 1e-12);
    }
}

#[test]
fn state_feedback_regulates_to_its_reference() {
    let k = StateFeedback::new(vec![4.0, 4.0], 1, 2)
        .unwrap()
        .with_reference(vec![2.0, 0.0], vec![0.0])
        .unwrap();
    let mut u = [0.0];
    k.value(0.0, &[1.0, 0.5], &mut u);
    // u = −K (x − x_ref) = −(4 · (1 − 2) + 4 · 0.5).
    assert_eq!(u, [2.0]);
    let sol = FixedStep::rk4(0.01).solve(&DoubleIntegrator, &k, 0.0, 15.0, &[0.0, 0.0]).unwrap();
    assert!((sol.final_state()[0] - 2.0).abs() < 1e-6);
    assert!(matches!(StateFeedback::new(vec![1.0], 1, 2), Err(SimError::Dimension { .. })));
}

#[test]
fn piecewise_input_holds_values() {
    // Push with 1 for a second, then coast: x = t²/2, then 1/2 + (t − 1).
    let push = Piecewise::new(vec![1.0], vec![(1.0, vec![0.0])]).unwrap();
    assert_eq!(push.at(0.999), &[1.0]);
    assert_eq!(push.at(1.0), &[0.0]);
    let sol = Dopri5::new()
        .with_rtol(1e-10)
        .with_atol(1e-12)
        .solve(&DoubleIntegrator, &push, 0.0, 3.0, &[0.0, 0.0])
        .unwrap();
    let x = sol.final_state();
    assert!((x[0] - 2.5).abs() < 1e-7, "{x:?}");
    assert!((x[1] - 1.0).abs() < 1e-7, "{x:?}");
    assert!(sol.stats().rejected_steps > 0, "the jump should cost a rejection");
    assert!(Piecewise::new(vec![0.0], vec![(1.0, vec![1.0]), (1.0, vec![2.0])]).is_err());
    assert!(Piecewise::new(vec![0.0], vec![(1.0, vec![1.0, 2.0])]).is_err());
}

#[test]
fn constant_and_closure_inputs() {
    let p = Pendulum { g: 9.81, l: 0.5, m: 0.3 };
    // The torque that holds the pendulum at φ = 0.3.
    let hold = p.m * p.g * p.l * 0.3f64.sin();
    let sol = Dopri5::new().solve(&p, &Constant(vec![hold]), 0.0, 5.0, &[0.3, 0.0]).unwrap();
    assert!((sol.final_state()[0] - 0.3).abs() < 1e-9);
    let same = Dopri5::new()
        .solve(&p, &FnInput(|_t, _x: &[f64], u: &mut [f64]| u[0] = hold), 0.0, 5.0, &[0.3, 0.0])
        .unwrap();
    assert_eq!(sol.final_state(), same.final_state());
    assert_eq!(sol.column("T").unwrap()[3], hold);
    assert!(matches!(
        Dopri5::new().solve(&p, &Constant(vec![1.0, 2.0]), 0.0, 1.0, &[0.0, 0.0]),
        Err(SimError::Dimension { expected: 1, found: 2, .. })
    ));
}
