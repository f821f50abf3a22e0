//! The Riccati solver and LQR against closed forms, residuals, and a classic cart–pole.

use std::path::PathBuf;

use approx::assert_relative_eq;
use eom_control::symbolic::{self, OperatingPoint};
use eom_control::{ControlError, RESIDUAL_TOLERANCE, care, controllability, lqr, riccati_residual};
use nalgebra::{DMatrix, DVector, dmatrix};

fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_column_slice(v))
}

#[test]
fn scalar_lqr_has_its_closed_form() {
    // ẋ = a x + b u, cost ∫ q x² + r u²: 2aP − P²b²/r + q = 0,
    // P = r (a + √(a² + b² q / r)) / b², K = (a + √(a² + b² q / r)) / b, pole −√(a² + b² q / r).
    for &(a, b, q, r) in
        &[(1.0f64, 2.0f64, 3.0f64, 0.5f64), (-2.0, 1.0, 1.0, 1.0), (10.0, 0.1, 1e3, 1e-2)]
    {
        let s: f64 = (a * a + b * b * q / r).sqrt();
        let d = lqr(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r]).unwrap();
        assert_relative_eq!(d.p[(0, 0)], r * (a + s) / (b * b), max_relative = 1e-12);
        assert_relative_eq!(d.k[(0, 0)], (a + s) / b, max_relative = 1e-12);
        assert_relative_eq!(d.poles[0].re, -s, max_relative = 1e-12);
        assert!(d.residual < 1e-12, "{}", d.residual);
    }
}

#[test]
fn double_integrator_lqr_has_its_closed_form() {
    // ẍ = u, Q = diag(q₁, q₂), R = r: p₁₂ = √(q₁ r), p₂₂ = √(r (q₂ + 2 p₁₂)), p₁₁ = p₁₂ p₂₂ / r,
    // K = [√(q₁/r), √(q₂/r + 2√(q₁/r))].
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let b = dmatrix![0.0; 1.0];
    for &(q1, q2, r) in &[(1.0, 0.0, 1.0), (1.0, 100.0, 1.0), (1e4, 1.0, 0.01), (0.5, 3.0, 7.0)] {
        let d = lqr(&a, &b, &diag(&[q1, q2]), &dmatrix![r]).unwrap();
        let k1: f64 = (q1 / r).sqrt();
        let k2 = (q2 / r + 2.0 * k1).sqrt();
        assert_relative_eq!(d.k[(0, 0)], k1, max_relative = 1e-12);
        assert_relative_eq!(d.k[(0, 1)], k2, max_relative = 1e-12);
        let p12 = (q1 * r).sqrt();
        let p22 = (r * (q2 + 2.0 * p12)).sqrt();
        assert_relative_eq!(d.p[(0, 1)], p12, max_relative = 1e-12);
        assert_relative_eq!(d.p[(1, 0)], p12, max_relative = 1e-12);
        assert_relative_eq!(d.p[(1, 1)], p22, max_relative = 1e-12);
        assert_relative_eq!(d.p[(0, 0)], p12 * p22 / r, max_relative = 1e-12);
        // s² + k₂ s + k₁ = 0.
        let sum: f64 = d.poles.iter().map(|p| p.re).sum();
        assert_relative_eq!(sum, -k2, max_relative = 1e-10);
        assert!(d.poles.iter().all(|p| p.re < 0.0));
        assert!(d.residual < RESIDUAL_TOLERANCE);
    }
}

#[test]
fn two_inputs_decouple() {
    // Two double integrators side by side with R = diag(r₁, r₂): the gain is block
    // diagonal, each block the closed form above.
    let a =
        dmatrix![0.0, 1.0, 0.0, 0.0; 0.0, 0.0, 0.0, 0.0; 0.0, 0.0, 0.0, 1.0; 0.0, 0.0, 0.0, 0.0];
    let b = dmatrix![0.0, 0.0; 1.0, 0.0; 0.0, 0.0; 0.0, 1.0];
    let d = lqr(&a, &b, &diag(&[4.0, 1.0, 9.0, 0.0]), &diag(&[1.0, 4.0])).unwrap();
    let k = |q1: f64, q2: f64, r: f64| {
        let k1 = (q1 / r).sqrt();
        [k1, (q2 / r + 2.0 * k1).sqrt()]
    };
    let [a1, a2] = k(4.0, 1.0, 1.0);
    let [b1, b2] = k(9.0, 0.0, 4.0);
    let want = dmatrix![a1, a2, 0.0, 0.0; 0.0, 0.0, b1, b2];
    assert!((&d.k - &want).amax() < 1e-12, "{}", d.k);
}

/// A dense system with an unstable mode, over four decades of weights: every residual
/// below the tolerance, `P = Pᵀ ≻ 0` (the refinement does the work where the sign
/// function alone is not accurate enough).
#[test]
fn care_residual_is_below_1e_9_relative() {
    let n = 6;
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let a = DMatrix::from_fn(n, n, |_, _| rnd());
    let b = DMatrix::from_fn(n, 2, |_, _| rnd());
    assert!(eom_control::eigenvalues(&a)[0].re > 0.0);
    for &(qs, rs) in &[(1.0, 1.0), (100.0, 1.0), (1.0, 100.0), (1e4, 1.0), (1.0, 1e4)] {
        let q = diag(&(0..n).map(|k| qs * (1.0 + k as f64)).collect::<Vec<_>>());
        let r = diag(&[rs, 2.0 * rs]);
        let c = care(&a, &b, &q, &r).unwrap();
        assert!(c.residual < RESIDUAL_TOLERANCE, "{}", c.residual);
        let recomputed = riccati_residual(&a, &b, &q, &r, &c.p);
        assert!(recomputed < RESIDUAL_TOLERANCE, "{recomputed} vs {}", c.residual);
        assert!((&c.p - c.p.transpose()).amax() <= 1e-12 * c.p.amax());
        assert!(c.p.clone().symmetric_eigenvalues().min() > 0.0);
        assert!(c.sign_iterations < 20, "{}", c.sign_iterations);
        // The gain stabilizes.
        let d = lqr(&a, &b, &q, &r).unwrap();
        assert!(d.poles.iter().all(|p| p.re < 0.0));
    }
}

#[test]
fn an_uncontrollable_unstable_mode_has_no_lqr() {
    // The second state grows and the input cannot reach it.
    let a = dmatrix![1.0, 0.0; 0.0, 2.0];
    let b = dmatrix![1.0; 0.0];
    let c = controllability(&a, &b);
    assert!(!c.is_controllable());
    assert_eq!(c.rank, 1);
    assert_eq!(c.uncontrollable_modes.len(), 1);
    assert!((c.uncontrollable_modes[0].re - 2.0).abs() < 1e-12);
    let text = c.to_string();
    assert!(text.starts_with("not controllable") && text.contains("λ = 2.0"), "{text}");
    let err = lqr(&a, &b, &diag(&[1.0, 1.0]), &dmatrix![1.0]).unwrap_err();
    assert!(matches!(err, ControlError::NoStabilizingSolution(_)), "{err}");
}

#[test]
fn bad_weights_are_errors() {
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let b = dmatrix![0.0; 1.0];
    let e = lqr(&a, &b, &diag(&[1.0, -1.0]), &dmatrix![1.0]).unwrap_err();
    assert!(e.to_string().contains("positive semidefinite"), "{e}");
    let e = lqr(&a, &b, &diag(&[1.0, 1.0]), &dmatrix![0.0]).unwrap_err();
    assert!(e.to_string().contains("positive definite"), "{e}");
    let e = lqr(&a, &b, &diag(&[1.0, 1.0, 1.0]), &dmatrix![1.0]).unwrap_err();
    assert!(matches!(e, ControlError::Dimension(_)), "{e}");
    let e = lqr(&a, &b, &dmatrix![1.0, 2.0; 0.0, 1.0], &dmatrix![1.0]).unwrap_err();
    assert!(e.to_string().contains("symmetric"), "{e}");
}

fn cart_pole() -> eom_mech::Equations {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/cart_pole.toml");
    eom_mech::lagrange(&eom_model::load_file(&path).unwrap()).unwrap()
}

/// The classic cart–pole (cart m_c, pole m_p with inertia Θ_p about its centre at
/// distance l), linearized at the upright by hand: with D = (m_c + m_p)(Θ_p + m_p l²) −
/// m_p² l² and state [x, φ, ẋ, φ̇],
/// ẍ = (m_p² l² g φ + (Θ_p + m_p l²) F) / D, φ̈ = ((m_c + m_p) m_p g l φ + m_p l F) / D.
#[test]
fn cart_pole_linearization_and_lqr() {
    let (mc, mp, l, th, g) = (1.0, 0.1, 0.5, 0.008333333333333333, 9.81);
    let d = (mc + mp) * (th + mp * l * l) - mp * mp * l * l;
    let mut eq = cart_pole();
    let point = OperatingPoint::zero(&eq);
    let (_, lin) = symbolic::linearize(&mut eq, &point).unwrap();
    let sys = &lin.system;
    assert_eq!(sys.state_names, ["x", "phi", "x_dot", "phi_dot"]);
    let want_a = dmatrix![
        0.0, 0.0, 1.0, 0.0;
        0.0, 0.0, 0.0, 1.0;
        0.0, mp * mp * l * l * g / d, 0.0, 0.0;
        0.0, (mc + mp) * mp * g * l / d, 0.0, 0.0
    ];
    let want_b = dmatrix![0.0; 0.0; (th + mp * l * l) / d; mp * l / d];
    assert!((&sys.a - &want_a).amax() < 1e-12, "{}", sys.a);
    assert!((&sys.b - &want_b).amax() < 1e-12, "{}", sys.b);
    assert!(sys.controllability().is_controllable());

    let q = diag(&[1.0, 10.0, 1.0, 1.0]);
    let r = dmatrix![0.1];
    let design = sys.lqr(&q, &r).unwrap();
    assert!(design.residual < RESIDUAL_TOLERANCE, "{}", design.residual);
    assert!(design.poles.iter().all(|p| p.re < 0.0), "{:?}", design.poles);
    // The poles are those of A − BK, and the optimal cost-to-go of the Hamiltonian's
    // mirror: the poles of A − BK together with their negatives are the eigenvalues of H.
    let closed = eom_control::eigenvalues(&sys.closed_loop(&design.k));
    for (p, c) in design.poles.iter().zip(&closed) {
        assert!((p - c).norm() < 1e-9);
    }
    let n = 4;
    let g_mat = &sys.b * r.clone().try_inverse().unwrap() * sys.b.transpose();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&sys.a);
    h.view_mut((0, n), (n, n)).copy_from(&-&g_mat);
    h.view_mut((n, 0), (n, n)).copy_from(&-&q);
    h.view_mut((n, n), (n, n)).copy_from(&-sys.a.transpose());
    let eh = eom_control::eigenvalues(&h);
    for p in &design.poles {
        let nearest = eh.iter().map(|e| (e - p).norm()).fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-6 * p.norm().max(1.0), "{p} not among {eh:?}");
    }
    // A force to the right when the pole leans right (φ < 0 is the top to the right:
    // the top is at x − l sin φ), as one balances a stick.
    assert!(design.k[(0, 1)] > 0.0, "{}", design.k);
}
