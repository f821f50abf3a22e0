//! Where `eom::model!` finds a model file (see "Model paths" in the `eom` docs), and that
//! the code it generates compiles without warnings in a crate denying them.
#![deny(warnings)]

/// Relative to the crate's `Cargo.toml` (`crates/eom`).
mod crate_relative {
    eom::model!("../../models/wheel_rod.toml");
}

/// Not in `crates/eom`: found in a directory above it, the workspace root.
mod workspace_relative {
    eom::model!("models/wheel_rod.toml");
}

/// Neither: found next to this source file, as `include_str!` would.
mod source_relative {
    eom::model!("macro_paths_pendulum.toml");
}

#[test]
fn the_same_model_from_the_crate_and_from_the_workspace_root() {
    let x = [0.3, -0.2, 1.5, 0.7];
    let a = crate_relative::wheel_rod::WheelRod::default().rhs(&x, &[0.25]);
    let b = workspace_relative::wheel_rod::WheelRod::default().rhs(&x, &[0.25]);
    assert_eq!(a, b);
}

#[test]
fn a_model_next_to_the_source_file() {
    use source_relative::pendulum::Pendulum;
    let [phidd] = Pendulum::default().accelerations(&[0.5], &[0.0], &[]);
    let expected = -9.81 / 2.0 * 0.5_f64.sin();
    assert!((phidd - expected).abs() < 1e-12, "{phidd} vs {expected}");
}
