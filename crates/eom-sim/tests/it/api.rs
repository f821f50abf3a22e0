//! The public surface: trait objects, the stepper, the solution's helpers, linearization.

use eom_sim::{
    Dopri5, Dynamics, FixedStep, Input, Rk4, SimError, StateFeedback, ZeroInput, linearize,
};

use crate::systems::{DoubleIntegrator, Oscillator, Pendulum};

#[test]
fn trait_objects_solve() {
    let osc = Oscillator { omega: 1.0 };
    let sys: &dyn Dynamics = &osc;
    let input: &dyn Input = &ZeroInput;
    let a = Dopri5::new().solve(sys, input, 0.0, 1.0, &[1.0, 0.0]).unwrap();
    let boxed: Box<dyn Dynamics> = Box::new(Oscillator { omega: 1.0 });
    let b = Dopri5::new().solve(&boxed, &ZeroInput, 0.0, 1.0, &[1.0, 0.0]).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.state_names(), &["q", "dot(q)"]);
}

#[test]
fn rk4_stepper_on_a_stack_buffer_matches_the_driver() {
    let osc = Oscillator { omega: 1.0 };
    let mut rk = Rk4::with_buffer([0.0; 10]);
    let mut x = [1.0, 0.0];
    let h = 0.01;
    for i in 0..100 {
        rk.step(&osc, i as f64 * h, &mut x, &[], h).unwrap();
    }
    let sol = FixedStep::rk4(h).solve(&osc, &ZeroInput, 0.0, 1.0, &[1.0, 0.0]).unwrap();
    assert_eq!(sol.len(), 101);
    assert_eq!(sol.stats().rhs_evals, 400);
    for (a, b) in x.iter().zip(sol.final_state()) {
        assert!((a - b).abs() < 1e-14);
    }
    // Held input, heap buffer, and a buffer that is too short.
    let mut rk = Rk4::new(2);
    let mut x = [0.0, 0.0];
    rk.step(&DoubleIntegrator, 0.0, &mut x, &[2.0], 0.5).unwrap();
    assert!((x[0] - 0.25).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15);
    let mut short = Rk4::with_buffer([0.0; 9]);
    assert!(matches!(
        short.step(&osc, 0.0, &mut x, &[], 0.1),
        Err(SimError::Dimension { expected: 10, .. })
    ));
    assert_eq!(Rk4::work_len(3), 15);
}

#[test]
fn fixed_step_samples_and_the_last_short_step() {
    let osc = Oscillator { omega: 1.0 };
    let sol = FixedStep::rk4(0.3)
        .with_sample_every(2)
        .solve(&osc, &ZeroInput, 0.0, 1.0, &[1.0, 0.0])
        .unwrap();
    // Steps end at 0.3, 0.6, 0.9, 1.0; samples at 0, 0.6 and the end.
    assert_eq!(sol.len(), 3);
    assert_eq!(sol.final_time(), 1.0);
    assert!((sol.times()[1] - 0.6).abs() < 1e-15);
}

#[test]
fn solution_helpers() {
    let osc = Oscillator { omega: 1.0 };
    let sol = Dopri5::new()
        .with_sample_times(vec![0.0, 0.5, 1.0])
        .solve(&osc, &ZeroInput, 0.0, 1.0, &[1.0, 0.0])
        .unwrap();
    assert_eq!(sol.len(), 3);
    assert!(!sol.is_empty());
    assert_eq!(sol.n_states(), 2);
    assert_eq!(sol.n_inputs(), 0);
    assert_eq!(sol.state_column(0), sol.column("q").unwrap());
    assert_eq!(sol.column("nope"), None);
    assert_eq!(sol.state(0), &[1.0, 0.0]);
    assert_eq!(sol.input(1), &[] as &[f64]);
    let csv = sol.to_csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t,q,dot(q)"));
    assert_eq!(lines.next(), Some("0.0,1.0,0.0"));
    assert_eq!(csv.lines().count(), 4);
    let stats = sol.stats();
    assert_eq!(stats.rhs_evals, 2 + 6 * (stats.accepted_steps + stats.rejected_steps));
}

#[test]
fn linearize_uses_the_jacobian_or_finite_differences() {
    let lin = linearize(&DoubleIntegrator, 0.0, &[0.0, 0.0], &[0.0]).unwrap();
    assert!(lin.analytic);
    assert_eq!(lin.a, vec![0.0, 1.0, 0.0, 0.0]);
    let p = Pendulum { g: 9.81, l: 0.5, m: 0.3 };
    let lin = linearize(&p, 0.0, &[0.0, 0.0], &[0.0]).unwrap();
    assert!(!lin.analytic);
    assert!((lin.a(1, 0) + p.g / p.l).abs() < 1e-7);
    assert!((lin.a(0, 1) - 1.0).abs() < 1e-9);
    assert!((lin.b(1, 0) - 1.0 / (p.m * p.l * p.l)).abs() < 1e-7);
    assert!(linearize(&p, 0.0, &[0.0], &[0.0]).is_err());
    // An LQR-style loop closed about upright would use these; here, a pole check: the
    // hanging pendulum's A has eigenvalues ±i√(g/l), so A² = −(g/l) I.
    let a2_00 = lin.a(0, 0) * lin.a(0, 0) + lin.a(0, 1) * lin.a(1, 0);
    assert!((a2_00 + p.g / p.l).abs() < 1e-6);
    let _ = StateFeedback::new(vec![0.0, 0.0], 1, 2).unwrap();
}
