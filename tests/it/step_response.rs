//! The paper's step response (Fig. 4, 5) through the compiled tape, against an independent
//! solution of eq. (15) typed by hand; and energy conservation through the tape.

use eom_sim::{Constant, Dopri5, Dynamics, ZeroInput};
use eom_tape::TapeModel;

/// Eq. (15) by hand, state z = [φ, x, φ̇, ẋ], Table I values; `b` = 0 corrected, 1 benchmark.
struct Eq15 {
    b: f64,
}

impl Dynamics for Eq15 {
    fn n_states(&self) -> usize {
        4
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, z: &[f64], u: &[f64], dz: &mut [f64]) {
        let (m_r, th_r, m_w, th_w, l, r, g) = (2.0, 0.15, 5.0, 0.04, 0.4, 0.1, 9.81);
        let (s, c) = z[0].sin_cos();
        let m =
            [[th_r + m_r * l * l, -m_r * l * c], [-m_r * r * l * c, th_w / r + (m_w + m_r) * r]];
        let f = [g * m_r * l * s - self.b * u[0], -r * z[2] * z[2] * m_r * l * s - u[0]];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        dz[0] = z[2];
        dz[1] = z[3];
        dz[2] = (m[1][1] * f[0] - m[0][1] * f[1]) / det;
        dz[3] = (m[0][0] * f[1] - m[1][0] * f[0]) / det;
    }
}

fn tape(model: &str) -> TapeModel {
    TapeModel::new(&eom_tests::derive(model)).unwrap()
}

#[test]
fn step_responses_match_eq_15_by_hand() {
    let times: Vec<f64> = (0..=100).map(|k| 0.02 * k as f64).collect();
    for (model, b) in [("wheel_rod", 0.0), ("wheel_rod_motor", 1.0)] {
        for torque in [0.1, 1.0] {
            let solver =
                Dopri5::new().with_rtol(1e-12).with_atol(1e-14).with_sample_times(times.clone());
            let ours =
                solver.solve(&tape(model), &Constant(vec![torque]), 0.0, 2.0, &[0.0; 4]).unwrap();
            let hand =
                solver.solve(&Eq15 { b }, &Constant(vec![torque]), 0.0, 2.0, &[0.0; 4]).unwrap();
            assert_eq!(ours.len(), hand.len());
            for k in 0..ours.len() {
                let (x, z) = (ours.state(k), hand.state(k));
                // ours: [x, φ, ẋ, φ̇]; the paper's: [φ, x, φ̇, ẋ]
                for (a, b) in [(x[0], z[1]), (x[1], z[0]), (x[2], z[3]), (x[3], z[2])] {
                    assert!(
                        (a - b).abs() <= 1e-8 * (1.0 + b.abs()),
                        "{model} T={torque} t={}: {a} vs {b}",
                        ours.times()[k]
                    );
                }
            }
        }
    }
}

#[test]
fn energy_is_conserved_without_input_through_the_tape() {
    for (model, x0) in [
        ("double_pendulum", [1.0, -0.5, 0.0, 0.0]),
        ("wheel_rod", [0.0, 0.3, 0.1, 0.0]),
        ("cart_pole", [0.0, 2.0, 0.0, 1.0]),
    ] {
        let m = tape(model);
        let sol = Dopri5::new()
            .with_rtol(1e-12)
            .with_atol(1e-14)
            .solve(&m, &ZeroInput, 0.0, 10.0, &x0)
            .unwrap();
        let (e0, e1) = (m.energy(&x0), m.energy(sol.final_state()));
        assert!((e1 - e0).abs() <= 1e-9 * e0.abs().max(1.0), "{model}: {e0} → {e1}");
    }
}
