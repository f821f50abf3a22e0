//! The SVG and GIF writers.

use eom_anim::{AnimError, Rasterizer, svg};

use crate::frames;

static FONT: &[u8] = include_bytes!("../../../eom-cli/assets/DejaVuSans.ttf");

#[test]
fn the_svg_animation_is_deterministic_and_animates_what_moves() {
    let a = frames("wheel_rod", &[0.0; 4], &[1.0], 2.0, 51);
    let b = frames("wheel_rod_motor", &[0.0; 4], &[1.0], 2.0, 51);
    let o = svg::Options::default();
    let one = svg::animated(&[a.clone(), b.clone()], &o).unwrap();
    let two = svg::animated(&[a.clone(), b.clone()], &o).unwrap();
    assert_eq!(one, two);
    assert!(one.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"720\""));
    assert!(one.ends_with("</svg>\n"));
    // The clock restarts after the hold; everything else starts with it.
    assert!(one.contains("<animate id=\"clock\" attributeName=\"x\" from=\"0\" to=\"0\" dur=\"2.000s\" begin=\"0s;clock.end+1.000s\"/>"));
    // Per panel: a rod's four ends, the wheel's translation and rotation, the pin and
    // two centres of mass; and the time stamp's digits.
    assert_eq!(one.matches("<animate attributeName=\"x1\"").count(), 2);
    assert_eq!(one.matches("type=\"rotate\"").count(), 2);
    assert_eq!(one.matches("calcMode=\"discrete\"").count(), 3);
    assert!(one.contains("<tspan font-weight=\"bold\">wheel_rod</tspan>"));
    assert!(one.contains("<tspan font-weight=\"bold\">wheel_rod_motor</tspan>"));
    assert!(one.contains(">0.5 m</text>"), "a scale bar");
    // Every value list has one value per frame.
    for list in one.split(" values=\"").skip(1) {
        let values = list.split('"').next().unwrap();
        let n = values.split(';').count();
        assert!(n == 51 || one.contains("calcMode=\"discrete\" values=\"") && n <= 51, "{n}");
    }
    // A still frame shows the time stamp as text and animates nothing.
    let still = svg::still(&[a, b], &o, 25).unwrap();
    assert!(!still.contains("<animate"));
    assert!(still.contains(">1</text>") && still.contains(">0</text>"));
}

#[test]
fn models_of_different_lengths_are_refused() {
    let a = frames("wheel_rod", &[0.0; 4], &[1.0], 1.0, 11);
    let b = frames("wheel_rod", &[0.0; 4], &[1.0], 1.0, 12);
    let err = svg::animated(&[a, b], &svg::Options::default()).unwrap_err();
    assert_eq!(
        err,
        AnimError::Size { what: "frames of the compared model", expected: 11, got: 12 }
    );
    let a = frames("cart_pole", &[0.0, 0.2, 0.0, 0.0], &[0.0], 1.0, 11);
    let err = svg::animated(&[a], &svg::Options { speed: 0.0, ..Default::default() }).unwrap_err();
    assert!(matches!(err, AnimError::Options(_)), "{err}");
}

#[test]
fn the_gif_has_every_frame_and_keeps_time() {
    let a = frames("double_pendulum", &[1.0, 0.5, 0.0, 0.0], &[], 1.0, 26);
    let o = svg::Options { width: 320, ..Default::default() };
    let bytes = eom_anim::gif::gif(&[a], &o, &Rasterizer::new(FONT)).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(bytes.as_slice()).unwrap();
    assert_eq!(decoder.width(), 320);
    let mut delays = Vec::new();
    let mut changed = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        delays.push(frame.delay);
        changed += usize::from(frame.width) * usize::from(frame.height);
    }
    assert_eq!(delays.len(), 26);
    // 1 s at 25 frames per second: 4 hundredths each, then the 1 s hold.
    assert!(delays[..25].iter().all(|&d| d == 4), "{delays:?}");
    assert_eq!(delays[25], 100);
    // Only what moved is stored after the first frame.
    let full = 320 * usize::from(decoder.height());
    assert!(changed < 26 * full / 2, "{changed} of {}", 26 * full);
}

#[test]
fn a_still_frame_rasterizes_with_the_bundled_font() {
    let a = frames("cart_pole", &[0.0, 0.2, 0.0, 0.0], &[0.0], 0.5, 3);
    let svg = svg::still(&[a], &svg::Options::default(), 1).unwrap();
    let raster = Rasterizer::new(FONT);
    let image = raster.render(&svg, 1.0).unwrap();
    assert_eq!(image.width(), 720);
    // Text was drawn: the time stamp's corner is not blank.
    let dark = image.pixels()[..720 * 34].iter().filter(|p| p.red() < 128).count();
    assert!(dark > 50, "{dark} dark pixels in the stamp's rows");
    assert!(raster.png(&svg, 2.0).unwrap().starts_with(b"\x89PNG"));
}

#[test]
fn titles_are_shortened_to_their_panel() {
    // A double pendulum is taller than wide: the panels stand side by side, 200 px each.
    let a = frames("double_pendulum", &[0.5, 0.0, 0.0, 0.0], &[], 0.2, 3);
    let o = svg::Options { width: 400, ..Default::default() };
    let two = svg::animated(&[a.clone(), a.clone()], &o).unwrap();
    assert!(
        two.contains("<tspan font-weight=\"bold\">double_pendulum</tspan>: Doub…</text>"),
        "{two}"
    );
    let one = svg::animated(&[a], &svg::Options::default()).unwrap();
    assert!(one.contains(": Double pendulum of two uniform rods</text>"));
}
