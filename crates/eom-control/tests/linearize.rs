//! The exact linearization of wheel_rod and wheel_rod_motor against the paper's eq. (15)
//! linearized by hand, against finite differences of the tape, and the equilibrium checks.

use std::path::PathBuf;

use eom_control::symbolic::{self, OperatingPoint};
use eom_control::{ControlError, LinearSystem};
use eom_mech::Equations;
use eom_tape::TapeModel;

fn equations(model: &str) -> Equations {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models").join(model);
    let system = eom_model::load_file(&path).unwrap_or_else(|e| panic!("{model}: {e}"));
    eom_mech::lagrange(&system).unwrap()
}

/// Table I.
const M_R: f64 = 2.0;
const THETA_R: f64 = 0.15;
const M_W: f64 = 5.0;
const THETA_W: f64 = 0.04;
const L: f64 = 0.4;
const R: f64 = 0.1;
const G: f64 = 9.81;

/// Eq. (15) linearized at z = 0 by hand, in the paper's state z = [φ, x, φ̇, ẋ]:
///
/// M(0) [φ̈; ẍ] = ∂f/∂z₁ · φ − [b; 1] T, with
/// M(0) = [Θ_r + m_r ℓ², −m_r ℓ; −m_r r ℓ, Θ_w/r + (m_w + m_r) r], ∂f/∂z₁ = [g m_r ℓ; 0]
/// (the −r z₃² m_r ℓ sin z₁ row has zero derivatives at z = 0), and M(0)⁻¹ written out.
fn paper_linearization(b: f64) -> ([[f64; 4]; 4], [f64; 4]) {
    let m11 = THETA_R + M_R * L * L;
    let m12 = -M_R * L;
    let m21 = -M_R * R * L;
    let m22 = THETA_W / R + (M_W + M_R) * R;
    let det = m11 * m22 - m12 * m21;
    let inv = [[m22 / det, -m12 / det], [-m21 / det, m11 / det]];
    let f_phi = G * M_R * L;
    // [φ̈; ẍ] = inv · ([f_phi φ; 0] − [b; 1] T)
    let phidd_phi = inv[0][0] * f_phi;
    let xdd_phi = inv[1][0] * f_phi;
    let phidd_t = -(inv[0][0] * b + inv[0][1]);
    let xdd_t = -(inv[1][0] * b + inv[1][1]);
    let a = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [phidd_phi, 0.0, 0.0, 0.0],
        [xdd_phi, 0.0, 0.0, 0.0],
    ];
    (a, [0.0, 0.0, phidd_t, xdd_t])
}

/// Our state [x, φ, ẋ, φ̇] is the paper's z = [φ, x, φ̇, ẋ] permuted: ours i is z[P[i]].
const P: [usize; 4] = [1, 0, 3, 2];

fn assert_close(what: &str, got: f64, want: f64) {
    let tol = 1e-12 * want.abs().max(1.0);
    assert!((got - want).abs() <= tol, "{what}: {got} vs {want}");
}

fn check_against_paper(model: &str, b: f64) {
    let mut eq = equations(model);
    let point = OperatingPoint::zero(&eq);
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    assert!(lin.exact_equilibrium && lin.is_equilibrium());
    let sys = &lin.system;
    assert_eq!(sys.state_names, ["x", "phi", "x_dot", "phi_dot"]);
    assert_eq!(sys.input_names, ["T"]);
    let (a, bb) = paper_linearization(b);
    for i in 0..4 {
        for j in 0..4 {
            assert_close(&format!("{model} A[{i}][{j}]"), sys.a[(i, j)], a[P[i]][P[j]]);
        }
        assert_close(&format!("{model} B[{i}]"), sys.b[(i, 0)], bb[P[i]]);
    }
}

#[test]
fn wheel_rod_matches_eq15_linearized_by_hand_with_b_0() {
    check_against_paper("wheel_rod.toml", 0.0);
}

#[test]
fn wheel_rod_motor_matches_eq15_linearized_by_hand_with_b_1() {
    check_against_paper("wheel_rod_motor.toml", 1.0);
}

#[test]
fn the_two_models_differ_only_in_b() {
    let lin = |m: &str| {
        let mut eq = equations(m);
        let p = OperatingPoint::zero(&eq);
        symbolic::linearize(&mut eq, &p).unwrap().1.system
    };
    let (c, m) = (lin("wheel_rod.toml"), lin("wheel_rod_motor.toml"));
    assert_eq!(c.a, m.a);
    assert!((c.b[(3, 0)] - m.b[(3, 0)]).abs() > 1.0);
}

#[test]
fn symbolic_a_and_b_evaluate_to_the_numeric_ones() {
    for model in ["wheel_rod.toml", "wheel_rod_motor.toml", "cart_pole.toml"] {
        let mut eq = equations(model);
        let point = OperatingPoint::zero(&eq);
        let (jac, lin) = symbolic::linearize(&mut eq, &point).unwrap();
        let ss = jac.state_space(&mut eq.system.exprs).expect("2 coordinates at an equilibrium");
        let values = symbolic::parameter_values(&eq);
        let ex = &eq.system.exprs;
        for (i, row) in ss.a.iter().enumerate() {
            for (j, &e) in row.iter().enumerate() {
                let v = ex.eval(e, &values).unwrap();
                assert_close(
                    &format!("{model} A[{i}][{j}] = {}", ex.to_text(e)),
                    v,
                    lin.system.a[(i, j)],
                );
            }
        }
        for (i, row) in ss.b.iter().enumerate() {
            for (j, &e) in row.iter().enumerate() {
                let v = ex.eval(e, &values).unwrap();
                assert_close(&format!("{model} B[{i}][{j}]"), v, lin.system.b[(i, j)]);
            }
        }
        // Entries that vanish are the number 0, not an unsimplified expression.
        assert!(ex.is_zero(ss.a[2][0]) && ex.is_zero(ss.a[2][2]) && ex.is_zero(ss.b[0][0]));
    }
}

#[test]
fn the_symbolic_b_of_wheel_rod_is_the_adjugate_over_det_m() {
    let mut eq = equations("wheel_rod.toml");
    let point = OperatingPoint::zero(&eq);
    let jac = symbolic::jacobians(&mut eq, &point);
    let ss = jac.state_space(&mut eq.system.exprs).unwrap();
    let ex = &mut eq.system.exprs;
    // B[phi_dot] = −M₂₁ · (−1/r) / det M = −l m_r / (r det M): compare symbolically.
    let want = ex.parse("-l*m_r/r").unwrap();
    let inv = ex.powi(ss.determinant, -1);
    let want = ex.mul2(want, inv);
    let diff = ex.sub(ss.b[3][0], want);
    let diff = ex.canonical(diff);
    assert!(ex.is_zero(diff), "{}", ex.to_text(ss.b[3][0]));
}

#[test]
fn exact_linearization_agrees_with_finite_differences_away_from_equilibrium() {
    // Away from an equilibrium q̈ ≠ 0 and the −(∂M/∂q) q̈ term counts.
    for model in
        ["wheel_rod.toml", "wheel_rod_motor.toml", "cart_pole.toml", "double_pendulum.toml"]
    {
        let mut eq = equations(model);
        let n = eq.dof();
        let q: Vec<f64> = (0..n).map(|k| 0.3 + 0.2 * k as f64).collect();
        let qd: Vec<f64> = (0..n).map(|k| 0.5 - 0.4 * k as f64).collect();
        let u: Vec<f64> = vec![0.2; eq.system.inputs.len()];
        let point = OperatingPoint::from_values(&mut eq, &q, &qd, &u).unwrap();
        let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
        assert!(!lin.is_equilibrium());
        let tape = TapeModel::new(&eq).unwrap();
        let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
        let fd = LinearSystem::linearize(&tape, &x, &u).unwrap();
        let scale = fd.a.amax().max(1.0);
        assert!(
            (&lin.system.a - &fd.a).amax() < 1e-6 * scale,
            "{model}: A\n{}\n{}",
            lin.system.a,
            fd.a
        );
        assert!((&lin.system.b - &fd.b).amax() < 1e-6 * scale.max(fd.b.amax()), "{model}: B");
        // The rhs is the tape's.
        let mut dx = vec![0.0; 2 * n];
        eom_sim::Dynamics::rhs(&tape, 0.0, &x, &u, &mut dx);
        for (a, b) in lin.rhs.iter().zip(&dx) {
            assert!((a - b).abs() < 1e-12 * b.abs().max(1.0));
        }
    }
}

#[test]
fn a_tilted_rod_is_not_an_equilibrium() {
    let mut eq = equations("wheel_rod.toml");
    let point = OperatingPoint::from_values(&mut eq, &[0.0, 0.3], &[0.0, 0.0], &[0.0]).unwrap();
    let described = point.describe(&eq);
    assert_eq!(described, "x = 0, phi = 3/10, x_dot = 0, phi_dot = 0, T = 0");
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    let err = lin.check_equilibrium(&described).unwrap_err();
    let ControlError::NotEquilibrium { detail, .. } = &err else { panic!("{err:?}") };
    assert!(detail.contains("phi_ddot = ") && detail.contains("x_ddot = "), "{detail}");
    assert!(!detail.contains("velocities"), "{detail}");
    assert!(err.to_string().starts_with("x = 0, phi = 3/10"), "{err}");

    // Moving wheel: the velocity does not vanish.
    let point = OperatingPoint::from_values(&mut eq, &[0.0, 0.0], &[1.0, 0.0], &[0.0]).unwrap();
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    let err = lin.check_equilibrium("here").unwrap_err().to_string();
    assert!(err.contains("velocities do not vanish (x_dot = 1.0"), "{err}");

    // The motor model's rod is held at phi = 0.1 by T = g l m_r sin(0.1), but then the
    // wheel accelerates: no equilibrium either.
    let mut eq = equations("wheel_rod_motor.toml");
    let t = G * L * M_R * 0.1f64.sin();
    let point = OperatingPoint::from_values(&mut eq, &[0.0, 0.1], &[0.0, 0.0], &[t]).unwrap();
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    assert!(!lin.is_equilibrium());
}

#[test]
fn the_upright_is_found_from_a_tilt() {
    let mut eq = equations("wheel_rod.toml");
    let q = symbolic::find_equilibrium(&mut eq, &[0.5, 0.3], &[false, true], &[0.0]).unwrap();
    assert_eq!(q[0], 0.5, "x is not searched");
    assert!(q[1].abs() < 1e-12, "{q:?}");
    let point = OperatingPoint::from_values(&mut eq, &q, &[0.0, 0.0], &[0.0]).unwrap();
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    assert!(lin.is_equilibrium());
    // The hanging position of a double pendulum, from near it.
    let mut eq = equations("double_pendulum.toml");
    let n = eq.dof();
    let qd = vec![0.0; n];
    let u = vec![0.0; eq.system.inputs.len()];
    let q = symbolic::find_equilibrium(&mut eq, &vec![0.2; n], &vec![true; n], &u).unwrap();
    let point = OperatingPoint::from_values(&mut eq, &q, &qd, &u).unwrap();
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    assert!(lin.is_equilibrium(), "{q:?}: {:?}", lin.rhs);
}

#[test]
fn wheel_rod_is_controllable_and_unstable_upright() {
    let mut eq = equations("wheel_rod.toml");
    let p = OperatingPoint::zero(&eq);
    let (_, lin) = symbolic::linearize(&mut eq, &p).unwrap();
    let c = lin.system.controllability();
    assert!(c.is_controllable(), "{c}");
    assert!(c.to_string().starts_with("controllable: "), "{c}");
    let ev = lin.system.eigenvalues();
    // 0, 0 (the wheel's position and speed) and ±√(∂φ̈/∂φ).
    let w = lin.system.a[(3, 1)].sqrt();
    assert!((ev[0].re - w).abs() < 1e-9 && ev[0].im.abs() < 1e-12, "{ev:?}");
    assert!((ev[3].re + w).abs() < 1e-9, "{ev:?}");
}
