//! Energy of conservative systems.

use eom_sim::{Dopri5, FixedStep, ZeroInput};

use crate::systems::{Oscillator, Pendulum};

#[test]
fn pendulum_energy_drift_is_below_1e_9_at_tight_tolerance() {
    let p = Pendulum { g: 9.81, l: 0.5, m: 0.3 };
    let x0 = [2.5, 0.0];
    let e0 = p.energy(&x0);
    let sol = Dopri5::new()
        .with_rtol(1e-12)
        .with_atol(1e-12)
        .solve(&p, &ZeroInput, 0.0, 10.0, &x0)
        .unwrap();
    let drift = sol.states().map(|x| ((p.energy(x) - e0) / e0).abs()).fold(0.0, f64::max);
    eprintln!("pendulum drift {drift:.3e} over {} steps", sol.len() - 1);
    assert!(drift < 1e-9, "drift {drift}");
}

#[test]
fn oscillator_energy_drift_is_below_1e_9_at_tight_tolerance() {
    let osc = Oscillator { omega: 2.0 };
    let energy = |x: &[f64]| 0.5 * (x[1] * x[1] + 4.0 * x[0] * x[0]);
    let e0 = energy(&[1.0, 0.0]);
    let sol = Dopri5::new()
        .with_rtol(1e-12)
        .with_atol(1e-12)
        .solve(&osc, &ZeroInput, 0.0, 10.0, &[1.0, 0.0])
        .unwrap();
    let drift = ((energy(sol.final_state()) - e0) / e0).abs();
    assert!(drift < 1e-9, "drift {drift}");
}

#[test]
fn rk4_energy_drift_shrinks_with_the_step() {
    let p = Pendulum { g: 9.81, l: 0.5, m: 0.3 };
    let x0 = [1.0, 0.0];
    let e0 = p.energy(&x0);
    let drift = |h: f64| {
        let sol = FixedStep::rk4(h).solve(&p, &ZeroInput, 0.0, 10.0, &x0).unwrap();
        ((p.energy(sol.final_state()) - e0) / e0).abs()
    };
    let (coarse, fine) = (drift(1e-2), drift(5e-3));
    assert!(coarse < 1e-5, "{coarse}");
    assert!(fine < coarse / 10.0, "{coarse} then {fine}");
}
