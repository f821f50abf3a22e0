//! `eom animate`: files, formats and exit codes.

use std::path::PathBuf;

mod common;

use common::{eom, root};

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

/// The number after `key="` in `text`.
fn attr(text: &str, key: &str) -> f64 {
    let at = text.find(&format!(" {key}=\"")).unwrap_or_else(|| panic!("no {key} in {text}"));
    let rest = &text[at + key.len() + 3..];
    rest[..rest.find('"').unwrap()].parse().unwrap()
}

/// Where the group around the element at byte `k` is at t = 0 (pixels).
fn translation(svg: &str, k: usize) -> [f64; 2] {
    let before = &svg[..k];
    let g = before.rfind("<g transform=\"translate(").unwrap() + 24;
    let (x, y) = before[g..g + before[g..].find(')').unwrap()].split_once(',').unwrap();
    [x.parse().unwrap(), y.parse().unwrap()]
}

/// The boxes (width, height) and discs (radius) an animation draws, in order, and where
/// each box and each pin is at t = 0.
type Drawn = (Vec<[f64; 2]>, Vec<f64>, Vec<[f64; 2]>, Vec<[f64; 2]>);

fn shapes(svg: &str) -> Drawn {
    let (mut boxes, mut discs, mut at, mut pins) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (k, _) in svg.match_indices("<rect x=\"-") {
        let element = &svg[k..k + svg[k..].find('>').unwrap()];
        boxes.push([attr(element, "width"), attr(element, "height")]);
        at.push(translation(svg, k));
    }
    let pin = "<circle r=\"4\" fill=\"#ffffff\" stroke=\"#222\" stroke-width=\"1.5\"/></g>\n";
    for (k, _) in svg.match_indices(pin) {
        pins.push(translation(svg, k));
    }
    for (k, _) in svg.match_indices("<circle r=\"") {
        let element = &svg[k..k + svg[k..].find('>').unwrap()];
        if element.contains("fill=\"#e6e6e6\"") {
            discs.push(attr(element, "r"));
        }
    }
    (boxes, discs, at, pins)
}

#[test]
fn animate_draws_a_models_own_shapes_beside_the_defaults() {
    let out = temp("shapes.svg");
    let o = eom(&[
        "animate",
        "models/cart_pole.toml",
        "--compare",
        "models/cart_pole_shapes.toml",
        "--initial",
        "phi=0.2",
        "--t-end",
        "0.5",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    let (boxes, discs, at, pins) = shapes(&svg);
    // cart_pole: its default box, 1/2 by 1/4 of the pole's 1 m, and no wheel. Beside it,
    // cart_pole_shapes' own box of 0.8 l by 0.3 l (l = 0.5 m) and its two wheels of 0.1 l.
    assert_eq!(boxes.len(), 2, "{boxes:?}");
    let scale = boxes[0][0] / 0.5; // pixels per metre, the same in both panels
    assert!((boxes[0][1] - 0.25 * scale).abs() < 0.1, "{boxes:?}");
    assert!((boxes[1][0] - 0.4 * scale).abs() < 0.1, "{boxes:?} at {scale} px/m");
    assert!((boxes[1][1] - 0.15 * scale).abs() < 0.1, "{boxes:?} at {scale} px/m");
    assert_eq!(discs.len(), 2, "{discs:?}");
    assert!(discs.iter().all(|r| (r - 0.05 * scale).abs() < 0.1), "{discs:?}");
    // At t = 0 each box is centred on the pole's pivot on its cart.
    assert_eq!(at, pins);
    // The model alone: the same shapes.
    let alone = temp("alone.svg");
    let o = eom(&["animate", "models/cart_pole_shapes.toml", "-o", alone.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (boxes, discs, ..) = shapes(&std::fs::read_to_string(&alone).unwrap());
    assert_eq!((boxes.len(), discs.len()), (1, 2));
    assert!((boxes[0][0] / boxes[0][1] - 8.0 / 3.0).abs() < 0.01, "{boxes:?}");
    assert!((boxes[0][0] / discs[0] - 8.0).abs() < 0.02, "{boxes:?} {discs:?}");
}

#[test]
fn a_shape_that_names_no_body_is_a_diagnostic_at_its_line() {
    let text = std::fs::read_to_string(root().join("models/cart_pole_shapes.toml")).unwrap();
    let line = text.lines().position(|l| l == "body = \"pole\"").unwrap() + 1;
    let model = temp("wrong_body.toml");
    std::fs::write(&model, text.replace("body = \"pole\"", "body = \"poles\"")).unwrap();
    let out = temp("wrong_body.svg");
    let o = eom(&["animate", model.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    let place = format!("wrong_body.toml:{line}:8: error: no body named `poles`");
    assert!(err.contains(&place), "{err}");
    assert!(err.contains("did you mean `pole`?"), "{err}");
    assert!(!out.exists());
}
