//! Declared generalized speeds (`models/heavy_top_body_rates.toml`: the heavy top in its
//! body-frame angular velocity components) against results that do not come from the
//! transformation: the mass matrix `diag(A + m l², A + m l², C)` and Euler's equations
//! about the fixed point, every method agreeing, and the motion of the Euler-angle model.

use eom_mech::{Equations, Method, compare, kane, lagrange, newton};
use eom_models::{heavy_top, heavy_top_body_rates};

fn system() -> eom_mech::System {
    eom_model::load_file(&eom_tests::model_path("heavy_top_body_rates")).unwrap()
}

fn texts(eq: &Equations, v: &[eom_sym::Id]) -> Vec<String> {
    v.iter().map(|&e| eq.system.exprs.to_text(e)).collect()
}

/// In the body rates `K = ½ A' (w₁² + w₂²) + ½ C w₃²` with `A' = A + m l²` (the transverse
/// moment about the fixed point): `M` is diagonal, and the state is `[ψ, θ, φ, w]`.
#[test]
fn the_mass_matrix_in_body_rates_is_diagonal() {
    let eq = lagrange(&system()).unwrap();
    let rows: Vec<Vec<String>> = eq.mass_matrix.iter().map(|r| texts(&eq, r)).collect();
    assert_eq!(rows, [["A + l^2*m", "0", "0"], ["0", "A + l^2*m", "0"], ["0", "0", "C"]]);
    let ex = &eq.system.exprs;
    assert_eq!(
        ex.to_text(eq.kinetic_energy),
        "A*w_1^2/2 + A*w_2^2/2 + C*w_3^2/2 + l^2*m*w_1^2/2 + l^2*m*w_2^2/2"
    );
    assert_eq!(eq.state.names(ex), ["psi", "theta", "phi", "w_1", "w_2", "w_3"]);
    assert_eq!(eq.state.rate_names(ex)[3..], ["w_1_dot", "w_2_dot", "w_3_dot"]);
}

/// Each method's `F` is Euler's equations about the fixed point, with the weight's moment
/// `m g l sin θ (cos φ, −sin φ, 0)` in the body frame:
/// `A' ẇ₁ = (A' − C) w₂ w₃ + m g l sin θ cos φ`, `A' ẇ₂ = (C − A') w₃ w₁ − m g l sin θ sin φ`,
/// `C ẇ₃ = 0`; and the three methods agree by canonical form.
#[test]
fn every_method_gives_euler_s_equations() {
    let system = system();
    let euler = [
        "(A + m*l^2 - C)*w_2*w_3 + m*g*l*sin(theta)*cos(phi)",
        "(C - A - m*l^2)*w_3*w_1 - m*g*l*sin(theta)*sin(phi)",
        "0",
    ];
    let l = lagrange(&system).unwrap();
    for eq in [&l, &kane(&system).unwrap(), &newton(&system).unwrap()] {
        let mut ex = eq.system.exprs.clone();
        for (k, (&f, closed)) in eq.forcing.iter().zip(euler).enumerate() {
            let closed = ex.parse(closed).unwrap();
            let same = ex.equivalent(f, closed);
            assert!(same.equal, "{:?} F[{k}]: {same:?}", eq.method());
        }
        if eq.method() != Method::Lagrange {
            let a = compare(&l, eq);
            assert!(a.equal && a.method == eom_sym::Method::Canonical, "{a:?}");
        }
    }
}

/// Integrated in body rates, the top moves as the Euler-angle model does: the same
/// angles over a second of fast nutation, from the same initial state (`w` from `q̇` by
/// `w = ω_B(q, q̇)`), to the integrators' tolerance.
#[test]
fn body_rates_follow_the_euler_angle_model() {
    let (psi_d, theta_d, phi_d) = (2.0f64, 0.5f64, 120.0f64);
    let (theta, phi) = (0.7f64, 0.3f64);
    let w = [
        psi_d * theta.sin() * phi.sin() + theta_d * phi.cos(),
        psi_d * theta.sin() * phi.cos() - theta_d * phi.sin(),
        psi_d * theta.cos() + phi_d,
    ];
    let solve = |d: &dyn eom_sim::Dynamics, x0: &[f64]| {
        eom_sim::Dopri5::new()
            .with_rtol(1e-11)
            .with_atol(1e-12)
            .solve(d, &eom_sim::ZeroInput, 0.0, 1.0, x0)
            .unwrap()
            .final_state()
            .to_vec()
    };
    let angles =
        solve(&heavy_top::HeavyTop::<f64>::default(), &[0.0, theta, phi, psi_d, theta_d, phi_d]);
    let rates = solve(
        &heavy_top_body_rates::HeavyTopBodyRates::<f64>::default(),
        &[0.0, theta, phi, w[0], w[1], w[2]],
    );
    for k in 0..3 {
        assert!((angles[k] - rates[k]).abs() < 1e-7, "{angles:?} against {rates:?}");
    }
}

/// The file written back loads to the same speeds, kinematic equations and equations.
#[test]
fn declared_speeds_round_trip_through_the_writer() {
    let system = system();
    let text = eom_model::to_toml(&system, "");
    assert!(text.contains("[[speeds]]\nname = \"w_1\"") && text.contains("rate = "), "{text}");
    let again = eom_model::load_str(&text, "again.toml").unwrap_or_else(|e| panic!("{e}"));
    let (a, b) = (lagrange(&system).unwrap(), lagrange(&again).unwrap());
    assert!(compare(&a, &b).equal);
    assert_eq!(texts(&a, &a.state.kinematic), texts(&b, &b.state.kinematic));
}

/// Declared speeds whose kinematic equations are singular at `q = 0` (here `θ̇ = w sin θ`)
/// make `M = Wᵀ M W` singular there, by the choice of speeds: `M` is checked positive
/// definite at seeded configurations instead, as for spatial models, and the pendulum
/// derives.
#[test]
fn speeds_singular_at_zero_are_checked_elsewhere() {
    let text = r#"
name = "pendulum_in_w"
gravity = ["0", "-g"]

[[parameters]]
name = "m"
value = 1.0
unit = "kg"

[[parameters]]
name = "l"
value = 1.0
unit = "m"

[[parameters]]
name = "g"
value = 9.81
unit = "m/s^2"

[[coordinates]]
name = "theta"
unit = "rad"
rate = "w*sin(theta)"

[[speeds]]
name = "w"
unit = "rad/s"

[[bodies]]
name = "bob"
mass = "m"
position = ["l*sin(theta)", "-l*cos(theta)"]
"#;
    let system = eom_model::load_str(text, "pendulum_in_w.toml").unwrap_or_else(|e| panic!("{e}"));
    let eq = lagrange(&system).unwrap_or_else(|e| panic!("{e}"));
    let ex = &eq.system.exprs;
    // K = ½ m l² θ̇² = ½ m l² sin²θ w².
    let k = ex.to_text(eq.kinetic_energy);
    assert!(k.contains("w^2") && k.contains("l^2*m"), "{k}");
}
