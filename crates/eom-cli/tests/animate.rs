//! `eom animate`: files, formats and exit codes.

use std::path::PathBuf;
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn eom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eom")).args(args).current_dir(root()).output().unwrap()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("eom-animate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn animate_writes_svg_and_gif_side_by_side() {
    let svg = temp("fig5.svg");
    let gif = temp("fig5.gif");
    for out in [&svg, &gif] {
        let o = eom(&[
            "animate",
            "models/wheel_rod.toml",
            "--input",
            "T=1",
            "--t-end",
            "1",
            "--compare",
            "models/wheel_rod_motor.toml",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<tspan font-weight=\"bold\">wheel_rod_motor</tspan>"));
    assert!(text.contains("dur=\"1.000s\""));
    assert!(std::fs::read(&gif).unwrap().starts_with(b"GIF89a"));
    // The same command, the same bytes.
    let again = temp("again.svg");
    let o = eom(&[
        "animate",
        "models/wheel_rod.toml",
        "--input",
        "T=1",
        "--t-end",
        "1",
        "--compare",
        "models/wheel_rod_motor.toml",
        "-o",
        again.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert_eq!(std::fs::read(&again).unwrap(), text.as_bytes());
}

#[test]
fn animate_usage_and_model_errors() {
    let out = temp("x.mp4");
    let o = eom(&["animate", "models/wheel_rod.toml", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("must end in .svg or .gif"));
    let out = temp("y.svg");
    let o = eom(&["animate", "models/wheel_rod.toml", "--set", "m=1", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let o =
        eom(&["animate", "models/wheel_rod.toml", "--t-end", "100", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("at most 1500"));
    let o =
        eom(&["animate", "tests/malformed/body_without_mass.toml", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(!out.exists());
}
