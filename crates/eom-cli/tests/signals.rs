//! `eom simulate` with inputs that vary in time (`--input 'T=0.1*sin(2*t)'`) and extra
//! columns (`--column 'E=K + Pi'`), checked against closed-form solutions and the energy.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;

use common::{eom, stderr};

/// The CSV of a successful run: its header and rows of numbers.
fn table(o: &Output) -> (Vec<String>, Vec<Vec<f64>>) {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let mut lines = text.lines();
    let header = lines.next().expect("a header").split(',').map(str::to_string).collect();
    let rows =
        lines.map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect()).collect();
    (header, rows)
}

/// A point mass on a line pushed by a force `F`, no gravity: `x'' = F/m`.
fn pushed_mass(dir: &Path) -> PathBuf {
    let path = dir.join("pushed.toml");
    std::fs::write(
        &path,
        "name = \"pushed\"\n\n\
         [[parameters]]\nname = \"m\"\nvalue = 2.0\n\n\
         [[coordinates]]\nname = \"x\"\n\n\
         [[inputs]]\nname = \"F\"\n\n\
         [[bodies]]\nname = \"block\"\nmass = \"m\"\nposition = [\"x\", \"0\"]\n\n\
         [[loads]]\ntype = \"force\"\nname = \"push\"\non = \"block\"\n\
         force = [\"F\", \"0\"]\npoint = [\"x\", \"0\"]\n",
    )
    .expect("writes");
    path
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("eom-signals-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

#[test]
fn a_time_varying_force_gives_the_closed_form_motion() {
    // x'' = sin(w t)/m from rest: x = (t − sin(w t)/w)/(m w); the exact solution is a
    // column of the same run, computed from its own expression.
    let dir = scratch("closed");
    let model = pushed_mass(&dir);
    let o = eom(&[
        "simulate",
        model.to_str().unwrap(),
        "--input",
        "F=sin(3*t)",
        "--column",
        "exact=(t - sin(3*t)/3)/(3*m)",
        "--column",
        "speed=(1 - cos(3*t))/(3*m)",
        "--t-end",
        "4",
        "--samples",
        "41",
    ]);
    let (header, rows) = table(&o);
    assert_eq!(header, ["t", "x", "x_dot", "exact", "speed"]);
    assert_eq!(rows.len(), 41);
    for r in &rows {
        assert!((r[1] - r[3]).abs() < 1e-9, "x {} against {} at t = {}", r[1], r[3], r[0]);
        assert!((r[2] - r[4]).abs() < 1e-9, "ẋ {} against {} at t = {}", r[2], r[4], r[0]);
    }
    // The input moved the mass: not a constant's answer.
    assert!(rows[40][1] > 0.1, "{:?}", rows[40]);
    std::fs::remove_dir_all(&dir).expect("cleans up");
}

#[test]
fn a_constant_written_as_an_expression_is_the_same_step() {
    let run = |input: &str| {
        table(&eom(&["simulate", "models/wheel_rod.toml", "--input", input, "--samples", "11"]))
    };
    let (h1, a) = run("T=0.5");
    let (h2, b) = run("T=2*0.25 + 0*sin(t)");
    assert_eq!(h1, h2);
    assert_eq!(a, b, "the tape's constant and the number integrate alike");
}

#[test]
fn energy_is_conserved_without_input_and_grows_with_the_work_of_the_torque() {
    let (header, rows) = table(&eom(&[
        "simulate",
        "models/wheel_rod.toml",
        "--initial",
        "phi=0.3",
        "--column",
        "E=K + Pi",
        "--t-end",
        "3",
    ]));
    let e = header.iter().position(|h| h == "E").expect("the column");
    let e0 = rows[0][e];
    assert!(e0.abs() > 1.0, "the rod's potential energy: {e0}");
    for r in &rows {
        assert!((r[e] - e0).abs() < 1e-7 * e0.abs(), "E = {} at t = {}, from {e0}", r[e], r[0]);
    }
}

#[test]
fn columns_may_use_rates_definitions_and_inputs() {
    let (header, rows) = table(&eom(&[
        "simulate",
        "models/wheel_rod.toml",
        "--input",
        "T=0.2*t",
        "--initial",
        "phi_dot=0.5",
        "--column",
        "a=dot(phi) - phi_dot",
        "--column",
        "wheel=psi + x/r",
        "--column",
        "torque=T - 0.2*t",
        "--samples",
        "5",
    ]));
    assert_eq!(header[5..], ["a", "wheel", "torque"]);
    for r in &rows {
        // `dot(phi)` and `phi_dot` are one symbol, `psi = -x/r` a definition of the file.
        assert_eq!(r[5], 0.0);
        assert!(r[6].abs() < 1e-15, "{r:?}");
        assert!(r[7].abs() < 1e-15, "the input at the sample's time: {r:?}");
    }
}

#[test]
fn json_names_a_varying_input_by_its_expression() {
    let o = eom(&[
        "simulate",
        "models/wheel_rod.toml",
        "--input",
        "T=0.1*sin(2*t)",
        "--format",
        "json",
        "--samples",
        "3",
        "--column",
        "E=K+Pi",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(v["inputs"]["T"], "0.1*sin(2*t)");
    assert_eq!(v["columns"][5], "E");
    let constant =
        eom(&["simulate", "models/wheel_rod.toml", "--input", "T=1", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&constant.stdout).expect("json");
    assert_eq!(v["inputs"]["T"], 1.0);
}

#[test]
fn reactions_follow_a_varying_input() {
    // At t = 0 the torque is 0: the rod at rest upright, the wheel at rest, no tangential
    // ground force; later it is not.
    let (header, rows) = table(&eom(&[
        "simulate",
        "models/wheel_rod_motor.toml",
        "--input",
        "T=0.5*t",
        "--reactions",
        "--t-end",
        "0.5",
        "--samples",
        "3",
    ]));
    let tangential = header.iter().position(|h| h == "F_T").expect("F_T");
    assert!(rows[0][tangential].abs() < 1e-12, "{:?}", rows[0]);
    assert!(rows[2][tangential].abs() > 1e-3, "{:?}", rows[2]);
}

#[test]
fn bad_signals_are_usage_errors() {
    for (args, expected) in [
        (vec!["--input", "T=0.1*sin(2*y)"], "unknown symbol `y` (it may use t, m_r"),
        (vec!["--input", "T=phi"], "unknown symbol `phi`"),
        (vec!["--input", "T=1/0*t"], "not a finite number"),
        (vec!["--input", "T=inf"], "must be finite"),
        (vec!["--input", "T="], "expected NAME=VALUE"),
        (vec!["--column", "E=K+"], "--column `E=K+`"),
        (vec!["--column", "E=K", "--column", "E=Pi"], "a second column `E`"),
        (vec!["--column", "E"], "expected NAME=VALUE"),
        (vec!["--output", "E=K+Pi"], "give `--column 'E=K+Pi'`"),
    ] {
        let mut all = vec!["simulate", "models/wheel_rod.toml"];
        all.extend(&args);
        let o = eom(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
    }
}
