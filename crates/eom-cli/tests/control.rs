//! `eom linearize`, `eom lqr` and `eom control-study` end to end: outputs, and exit codes
//! (2 usage, 1 model or run error).

use std::path::PathBuf;
use std::process::Output;

mod common;

use common::{eom, stderr, stdout};

fn json(o: &Output) -> serde_json::Value {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("valid JSON")
}

fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect()
}

/// Table I and the upright linearization of eq. (15) by hand, b = 0, in our state order.
fn wheel_rod_by_hand() -> ([[f64; 4]; 4], [f64; 4]) {
    let (m_r, th_r, m_w, th_w, l, r, g) = (2.0, 0.15, 5.0, 0.04, 0.4, 0.1, 9.81);
    let (m11, m12, m21, m22) =
        (th_r + m_r * l * l, -m_r * l, -m_r * r * l, th_w / r + (m_w + m_r) * r);
    let det = m11 * m22 - m12 * m21;
    let f = g * m_r * l;
    let a = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, -m21 / det * f, 0.0, 0.0],
        [0.0, m22 / det * f, 0.0, 0.0],
    ];
    // [φ̈; ẍ] = M⁻¹(… − [0; 1] T): ẍ_T = −m11/det, φ̈_T = m12/det.
    (a, [0.0, 0.0, -m11 / det, m12 / det])
}

#[test]
fn linearize_json_is_eq15_by_hand() {
    let v = json(&eom(&["linearize", "models/wheel_rod.toml", "--format", "json"]));
    assert_eq!(v["state"], serde_json::json!(["x", "phi", "x_dot", "phi_dot"]));
    assert_eq!(v["inputs"], serde_json::json!(["T"]));
    let (a, b) = wheel_rod_by_hand();
    let (ga, gb) = (matrix(&v["A"]), matrix(&v["B"]));
    for i in 0..4 {
        for j in 0..4 {
            assert!(
                (ga[i][j] - a[i][j]).abs() < 1e-12,
                "A[{i}][{j}] = {} vs {}",
                ga[i][j],
                a[i][j]
            );
        }
        assert!((gb[i][0] - b[i]).abs() < 1e-12, "B[{i}] = {} vs {}", gb[i][0], b[i]);
    }
    assert_eq!(v["controllable"], true);
}

#[test]
fn linearize_at_a_given_point_and_text() {
    let o = eom(&["linearize", "models/wheel_rod.toml", "--at", "phi=0,x=0.5"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.starts_with("wheel_rod linearized at x = 1/2, phi = 0, x_dot = 0, phi_dot = 0, T = 0"),
        "{text}"
    );
    assert!(text.contains("controllable: "), "{text}");
    assert!(text.contains("19.057"), "{text}");
}

#[test]
fn linearize_symbolic_gives_expressions() {
    let o = eom(&["linearize", "models/wheel_rod_motor.toml", "--symbolic"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("∂F[phi]/∂T = -1"), "{text}");
    assert!(text.contains("∂F[phi]/∂phi = g*l*m_r"), "{text}");
    assert!(text.contains("det M = "), "{text}");
    assert!(text.contains("A[phi_dot][phi] = "), "{text}");
    let v = json(&eom(&["linearize", "models/wheel_rod.toml", "--symbolic", "--format", "json"]));
    assert_eq!(v["A"][0][2], "1");
    assert_eq!(v["A"][2][0], "0");
    assert!(v["B"][3][0].as_str().unwrap().contains("l*m_r"), "{}", v["B"]);
    let o = eom(&["linearize", "models/wheel_rod.toml", "--symbolic", "--format", "latex"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("\\begin{bmatrix}"));
}

#[test]
fn a_point_that_is_not_an_equilibrium_exits_1() {
    let o = eom(&["linearize", "models/wheel_rod.toml", "--at", "phi=0.3,x=0"]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    let err = stderr(&o);
    assert!(err.contains("is not an equilibrium"), "{err}");
    assert!(err.contains("phi_ddot = "), "{err}");
    assert!(err.contains("help: "), "{err}");
    // A moving wheel is no equilibrium either; neither is a torque on the resting robot.
    let o = eom(&["lqr", "models/wheel_rod.toml", "--at", "x_dot=1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("velocities do not vanish"), "{}", stderr(&o));
    let o = eom(&["linearize", "models/wheel_rod.toml", "--input", "T=0.5"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("x_ddot"), "{}", stderr(&o));
}

#[test]
fn a_free_coordinate_is_searched_for_an_equilibrium() {
    // Only x given: phi is found, from 0 (where it already is).
    let v = json(&eom(&["linearize", "models/cart_pole.toml", "--at", "x=2", "--format", "json"]));
    assert_eq!(v["at"], "x = 2, phi = 0, x_dot = 0, phi_dot = 0, F = 0");
}

#[test]
fn bad_flags_exit_2() {
    for args in [
        &["linearize", "models/wheel_rod.toml", "--at", "theta=0"][..],
        &["linearize", "models/wheel_rod.toml", "--at", "phi=zero"],
        &["linearize", "models/wheel_rod.toml", "--at", "phi=0,phi=0"],
        &["linearize", "models/wheel_rod.toml", "--set", "mass=1"],
        &["lqr", "models/wheel_rod.toml", "--q", "1,100,1"],
        &["lqr", "models/wheel_rod.toml", "--q", "1,100,1,1,1"],
        &["lqr", "models/wheel_rod.toml", "--q", "1,-100,1,1"],
        &["lqr", "models/wheel_rod.toml", "--r", "0"],
        &["lqr", "models/wheel_rod.toml", "--r", "1,1"],
        &["lqr", "models/wheel_rod.toml", "--q", "1,x,1,1"],
    ] {
        let o = eom(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("error"), "{args:?}: {}", stderr(&o));
    }
    let o = eom(&["lqr", "models/wheel_rod.toml", "--q", "1,100,1"]);
    assert!(stderr(&o).contains("3 weights for 4 states"), "{}", stderr(&o));
}

#[test]
fn lqr_json() {
    let v = json(&eom(&[
        "lqr",
        "models/wheel_rod.toml",
        "--q",
        "1,100,1,1",
        "--r",
        "1",
        "--format",
        "json",
    ]));
    let k = matrix(&v["K"]);
    assert_eq!((k.len(), k[0].len()), (1, 4));
    let poles = matrix(&v["poles"]);
    assert_eq!(poles.len(), 4);
    assert!(poles.iter().all(|p| p.len() == 2 && p[0] < 0.0), "{poles:?}");
    assert!(v["residual"].as_f64().unwrap() < 1e-9);
    // With q = (1, …) and R = 1 the position gain is 1 in magnitude: P's x row is fixed by
    // the integrator chain.
    assert!((k[0][0].abs() - 1.0).abs() < 1e-9, "{k:?}");
    // The text form.
    let o = eom(&["lqr", "models/cart_pole.toml", "--q", "1,10,1,1", "--r", "0.1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("closed-loop poles") && text.contains("CARE residual"), "{text}");
}

#[test]
fn lqr_needs_an_input() {
    let o = eom(&["lqr", "models/double_pendulum.toml"]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(stderr(&o).contains("no inputs"), "{}", stderr(&o));
}

#[test]
fn control_study_matched_loops_stay_up_and_settle() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("control-study");
    let _ = std::fs::remove_dir_all(&dir);
    let o = eom(&["control-study", "--out-dir", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let report = stdout(&o);
    assert!(report.contains("## What the numbers say"), "{report}");
    for f in
        ["control_study.md", "control_study.json", "tilt.svg", "tilt.png", "step.svg", "step.png"]
    {
        assert!(dir.join(f).exists(), "{f}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("control_study.json")).unwrap())
            .unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 8);
    for r in runs {
        let csv = format!(
            "{}_{}_on_{}.csv",
            r["scenario"].as_str().unwrap(),
            r["design"].as_str().unwrap(),
            r["plant"].as_str().unwrap()
        );
        assert!(dir.join(&csv).exists(), "{csv}");
        if r["matched"] == true {
            assert_eq!(r["stays_up"], true, "{r}");
            assert_eq!(r["linear_stable"], true, "{r}");
            let ts = r["settling_time"].as_f64().expect("settles");
            assert!(ts < 10.0, "{r}");
        }
    }
    // The benchmark design on the corrected plant: unstable, and the rod falls.
    let wrong = runs
        .iter()
        .find(|r| {
            r["scenario"] == "tilt" && r["design"] == "wheel_rod_motor" && r["plant"] == "wheel_rod"
        })
        .unwrap();
    assert_eq!(wrong["linear_stable"], false, "{wrong}");
    assert_eq!(wrong["stays_up"], false, "{wrong}");
}

/// The largest real part of the eigenvalues of `eom linearize --format json`.
fn growth(args: &[&str]) -> (f64, serde_json::Value) {
    let v = json(&eom(args));
    let g = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[0].as_f64().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    (g, v)
}

/// A disc rolling upright is a steady motion: linearized there, with the coordinates its
/// equations do not depend on left out (x, y, heading, spin angle), its lean is stable
/// above the critical spin `sqrt(g/(3r))` of a thin disc and unstable below; the threshold
/// found by bisection is the closed form's.
#[test]
fn a_rolling_disc_is_stable_above_its_critical_spin() {
    let at = |w: f64| format!("phi_dot={w}");
    let run = |w: f64| {
        growth(&["linearize", "models/rolling_disc.toml", "--at", &at(w), "--format", "json"])
    };
    let (fast, v) = run(10.0);
    assert!(fast < 1e-6, "rolling fast grows at {fast}");
    assert_eq!(v["state"], serde_json::json!(["theta", "psi_dot", "theta_dot", "phi_dot"]));
    let dropped: Vec<&str> =
        v["dropped"].as_array().unwrap().iter().map(|d| d["name"].as_str().unwrap()).collect();
    assert_eq!(dropped, ["x", "y", "psi", "phi"]);
    assert!(run(1.0).0 > 0.5, "rolling slowly does not fall");
    let (mut lo, mut hi) = (1.0, 10.0);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if run(mid).0 > 1e-4 { lo = mid } else { hi = mid }
    }
    let critical = (9.81_f64 / (3.0 * 0.3)).sqrt();
    assert!((hi - critical).abs() < 1e-3, "threshold {hi} against {critical}");
}

/// The robot balanced upright: `lqr` designs a stabilizing gain on the states that remain
/// (its position, heading and wheel angles left out); the four-bar linearized on its loop
/// has the one mode of its closed form.
#[test]
fn constrained_models_are_designed_for_on_the_states_that_remain() {
    let v = json(&eom(&["lqr", "models/two_wheeled_robot.toml", "--format", "json"]));
    let poles = v["poles"].as_array().expect("closed-loop poles");
    assert!(poles.iter().all(|p| p[0].as_f64().unwrap() < 0.0), "{poles:?}");
    let (_, v) = growth(&["linearize", "models/four_bar.toml", "--format", "json"]);
    assert_eq!(v["state"], serde_json::json!(["theta_1", "theta_1_dot"]));
    let omega = ((0.25 + 0.25 + 1.0) * 9.81 * 0.3 / (0.5 * 0.09 / 3.0 * 2.0 + 0.09_f64)).sqrt();
    let im = v["eigenvalues"][0][1].as_f64().unwrap().abs();
    assert!((im - omega).abs() < 1e-6 * omega, "{im} against {omega}");
}
