//! A controller designed on a model, applied to the nonlinear model it was designed on
//! (through the tape): the rod stays up and the response settles.

use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

use eom_control::response::{overshoot, peak_abs, settling_time};
use eom_control::symbolic::{self, OperatingPoint};
use eom_sim::{Direction, Dopri5, Event, StateFeedback, StopReason};
use eom_tape::TapeModel;
use nalgebra::{DMatrix, DVector, dmatrix};

fn equations(model: &str) -> eom_mech::Equations {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models").join(model);
    eom_mech::lagrange(&eom_model::load_file(&path).unwrap()).unwrap()
}

/// The LQR gain with Q = diag(1, 100, 1, 1), R = 1 at the upright, and the tape model.
fn design(model: &str) -> (DMatrix<f64>, TapeModel) {
    let mut eq = equations(model);
    let point = OperatingPoint::zero(&eq);
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    let q = DMatrix::from_diagonal(&DVector::from_column_slice(&[1.0, 100.0, 1.0, 1.0]));
    let d = lin.system.lqr(&q, &dmatrix![1.0]).unwrap();
    assert!(d.residual < 1e-9);
    (d.k, TapeModel::new(&eq).unwrap())
}

fn simulate(
    k: &DMatrix<f64>,
    plant: &TapeModel,
    x0: [f64; 4],
    x_ref: [f64; 4],
) -> eom_sim::Solution {
    let gain: Vec<f64> = k.row(0).iter().copied().collect();
    let law =
        StateFeedback::new(gain, 1, 4).unwrap().with_reference(x_ref.to_vec(), vec![0.0]).unwrap();
    let fallen = Event::new(|_t, x: &[f64]| x[1].abs() - FRAC_PI_2)
        .with_direction(Direction::Rising)
        .terminal();
    let times: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.01).collect();
    Dopri5::new()
        .with_rtol(1e-9)
        .with_atol(1e-12)
        .with_sample_times(times)
        .with_event(fallen)
        .solve(plant, &law, 0.0, 20.0, &x0)
        .unwrap()
}

#[test]
fn matched_designs_recover_from_a_tilt_and_settle() {
    for model in ["wheel_rod.toml", "wheel_rod_motor.toml"] {
        let (k, plant) = design(model);
        let sol = simulate(&k, &plant, [0.0, 0.1, 0.0, 0.0], [0.0; 4]);
        assert_eq!(sol.stop_reason(), StopReason::Finished, "{model}: the rod fell");
        let phi = sol.column("phi").unwrap();
        assert!(phi.iter().all(|p| p.abs() < FRAC_PI_2));
        let ts = settling_time(sol.times(), &phi, 0.0, 0.002).expect("settles");
        assert!(ts < 15.0, "{model}: {ts}");
        let end = sol.final_state();
        assert!(end.iter().all(|v| v.abs() < 1e-3), "{model}: {end:?}");
        let torque = peak_abs(&sol.input_column(0));
        assert!(torque > 0.1 && torque < 50.0, "{model}: {torque}");
    }
}

#[test]
fn matched_designs_follow_a_position_step() {
    for model in ["wheel_rod.toml", "wheel_rod_motor.toml"] {
        let (k, plant) = design(model);
        let sol = simulate(&k, &plant, [0.0; 4], [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(sol.stop_reason(), StopReason::Finished, "{model}: the rod fell");
        let x = sol.column("x").unwrap();
        let ts = settling_time(sol.times(), &x, 1.0, 0.02).expect("settles");
        assert!(ts < 15.0, "{model}: {ts}");
        assert!(overshoot(&x, 0.0, 1.0) < 0.5, "{model}");
        assert!((sol.final_state()[0] - 1.0).abs() < 1e-3);
    }
}
