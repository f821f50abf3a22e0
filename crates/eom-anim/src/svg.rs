//! The SVG writer: one or more panels of frames, animated with SMIL (plays in any
//! browser, also inside `<img>`), or one still frame (which the GIF writer rasterizes).
//!
//! Every number is printed with fixed precision and every element in a fixed order, so the
//! same frames give byte-identical files.

use std::fmt::Write;

use crate::AnimError;
use crate::frames::{Frames, Geometry};

/// How an animation is laid out and played.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Width of the picture in pixels.
    pub width: u32,
    /// Playback speed: 1 is real time, 0.5 slow motion.
    pub speed: f64,
    /// Seconds the last frame is held before the animation starts again.
    pub hold: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options { width: 720, speed: 1.0, hold: 1.0 }
    }
}

const FONT: &str = "DejaVu Sans, Verdana, Arial, sans-serif";
const STAMP_SIZE: f64 = 18.0;
const TOP: f64 = 36.0;
const LABEL: f64 = 24.0;
const MARGIN: f64 = 28.0;

const ROD: &str = "#005ab5";
const WHEEL_RIM: &str = "#3c3c3c";
const WHEEL_FILL: &str = "#e6e6e6";
const BOX_FILL: &str = "#f2c078";
const BOX_EDGE: &str = "#8a5a00";
const MASS: &str = "#dc3220";
const GROUND: &str = "#555555";

/// Where the panels go and how model coordinates map to pixels.
#[derive(Clone, Debug)]
pub(crate) struct Layout {
    pub width: f64,
    pub height: f64,
    /// Pixels per model unit.
    scale: f64,
    /// Top-left corner of each panel's drawing area, and of its label.
    panels: Vec<([f64; 2], [f64; 2])>,
    /// Model-space left and top of the drawing area.
    xmin: f64,
    ymax: f64,
    /// Drawing area size in pixels.
    area: [f64; 2],
    /// Model-space extent.
    extent: [f64; 2],
}

impl Layout {
    fn new(panels: &[Frames], o: &Options) -> Result<Layout, AnimError> {
        let first = panels.first().ok_or(AnimError::Empty)?;
        let n = first.frames.len();
        if n == 0 {
            return Err(AnimError::Empty);
        }
        for p in panels {
            if p.frames.len() != n {
                return Err(AnimError::Size {
                    what: "frames of the compared model",
                    expected: n,
                    got: p.frames.len(),
                });
            }
        }
        if !(o.width >= 160 && o.width <= 8000) {
            return Err(AnimError::Options(format!(
                "the width {} px is outside 160..=8000",
                o.width
            )));
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut take = |p: [f64; 2], r: f64| {
            for i in 0..2 {
                lo[i] = lo[i].min(p[i] - r);
                hi[i] = hi[i].max(p[i] + r);
            }
        };
        for p in panels {
            if let Some(g) = p.ground {
                take([p.frames[0].centres.first().map_or(0.0, |c| c[0]), g], 0.0);
            }
            for f in &p.frames {
                for g in &f.parts {
                    match *g {
                        Geometry::Rod { from, to } => {
                            take(from, 0.0);
                            take(to, 0.0);
                        }
                        Geometry::Disc { centre, radius, .. } => take(centre, radius.abs()),
                        Geometry::Box { centre, size, .. } => {
                            take(centre, 0.5 * size[0].hypot(size[1]));
                        }
                        Geometry::Point { at } => take(at, 0.0),
                    }
                }
                for &p in f.pivots.iter().chain(&f.pins).chain(&f.centres) {
                    take(p, 0.0);
                }
            }
        }
        if !(lo[0].is_finite() && lo[1].is_finite() && hi[0].is_finite() && hi[1].is_finite()) {
            // Nothing to draw: a unit square around the origin.
            (lo, hi) = ([-0.5; 2], [0.5; 2]);
        }
        let mut extent = [hi[0] - lo[0], hi[1] - lo[1]];
        let big = extent[0].max(extent[1]).max(1e-3);
        for i in 0..2 {
            if extent[i] < 0.3 * big {
                let grow = 0.3 * big - extent[i];
                lo[i] -= grow / 2.0;
                extent[i] = 0.3 * big;
            }
        }
        let width = f64::from(o.width);
        // Wide scenes one above the other, tall ones side by side.
        let stacked = panels.len() > 1 && extent[0] > 1.3 * extent[1];
        let (pw, cols) =
            if stacked { (width, 1) } else { (width / panels.len() as f64, panels.len()) };
        let max_h = if stacked { 0.6 * width } else { 1.1 * pw };
        let scale = ((pw - 2.0 * MARGIN) / extent[0]).min((max_h - 2.0 * MARGIN) / extent[1]);
        let area = [pw, extent[1] * scale + 2.0 * MARGIN];
        let mut boxes = Vec::new();
        for k in 0..panels.len() {
            let (col, row) = (k % cols, k / cols);
            let x = col as f64 * pw;
            let y = TOP + row as f64 * (LABEL + area[1]);
            boxes.push(([x, y + LABEL], [x, y]));
        }
        let rows = panels.len().div_ceil(cols);
        let height = TOP + rows as f64 * (LABEL + area[1]);
        Ok(Layout {
            width,
            height: height.ceil(),
            scale,
            panels: boxes,
            xmin: lo[0],
            ymax: hi[1],
            area,
            extent,
        })
    }

    /// Model point → pixel, in panel `k`.
    fn px(&self, k: usize, p: [f64; 2]) -> [f64; 2] {
        let o = self.panels[k].0;
        let pad = 0.5 * (self.area[0] - self.extent[0] * self.scale);
        [
            o[0] + pad + (p[0] - self.xmin) * self.scale,
            o[1] + MARGIN + (self.ymax - p[1]) * self.scale,
        ]
    }
}

/// A number of pixels or degrees, to a tenth, without `-0` or a trailing `.0`.
fn num(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    let r = if r == 0.0 { 0.0 } else { r };
    let s = format!("{r:.1}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

fn pair(p: [f64; 2]) -> String {
    format!("{},{}", num(p[0]), num(p[1]))
}

/// Animated (every frame, SMIL) or one still frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Animated,
    Still(usize),
}

struct Writer {
    out: String,
    mode: Mode,
    /// `begin`, `dur`, `fill` and, for uneven frames, `keyTimes`, of every animation.
    timing: String,
}

impl Writer {
    /// Opens `<g>` translated along `track` (closed by the caller).
    fn translate(&mut self, track: &[[f64; 2]]) {
        let values: Vec<String> = track.iter().map(|&p| pair(p)).collect();
        self.transform("translate", &values);
    }

    /// Opens `<g>` rotated by `degrees` (counter-clockwise on screen is negative).
    fn rotate(&mut self, degrees: &[f64]) {
        let values: Vec<String> = degrees.iter().map(|&d| num(d)).collect();
        self.transform("rotate", &values);
    }

    fn transform(&mut self, kind: &str, values: &[String]) {
        match self.mode {
            Mode::Still(k) => {
                let _ = write!(self.out, "<g transform=\"{kind}({})\">", values[k]);
            }
            Mode::Animated => {
                let _ = write!(self.out, "<g transform=\"{kind}({})\">", values[0]);
                if values.iter().any(|v| *v != values[0]) {
                    let _ = write!(
                        self.out,
                        "<animateTransform attributeName=\"transform\" type=\"{kind}\" values=\"{}\" {}/>",
                        values.join(";"),
                        self.timing
                    );
                }
            }
        }
    }

    /// An attribute `name` along `track`: the static attribute text, and the animation
    /// (empty when the value does not change or the frame is still).
    fn attr(&self, name: &str, track: &[f64]) -> (String, String) {
        let values: Vec<String> = track.iter().map(|&v| num(v)).collect();
        match self.mode {
            Mode::Still(k) => (format!(" {name}=\"{}\"", values[k]), String::new()),
            Mode::Animated => {
                let fixed = format!(" {name}=\"{}\"", values[0]);
                if values.iter().all(|v| *v == values[0]) {
                    (fixed, String::new())
                } else {
                    let anim = format!(
                        "<animate attributeName=\"{name}\" values=\"{}\" {}/>",
                        values.join(";"),
                        self.timing
                    );
                    (fixed, anim)
                }
            }
        }
    }

    /// `<tag` attrs (animated) `style>` … `</tag>`.
    fn element(&mut self, tag: &str, attrs: &[(&str, Vec<f64>)], style: &str) {
        let mut fixed = String::new();
        let mut anims = String::new();
        for (name, track) in attrs {
            let (f, a) = self.attr(name, track);
            fixed.push_str(&f);
            anims.push_str(&a);
        }
        if anims.is_empty() {
            let _ = write!(self.out, "<{tag}{fixed} {style}/>");
        } else {
            let _ = write!(self.out, "<{tag}{fixed} {style}>{anims}</{tag}>");
        }
    }
}

/// The animation of `panels` (one model, or several side by side on the same scale), all
/// with the same sample times: each panel labelled, a common time stamp, the ground.
pub fn animated(panels: &[Frames], o: &Options) -> Result<String, AnimError> {
    write(panels, o, Mode::Animated)
}

/// Frame `k` of the same picture, without animation.
pub fn still(panels: &[Frames], o: &Options, k: usize) -> Result<String, AnimError> {
    write(panels, o, Mode::Still(k))
}

fn write(panels: &[Frames], o: &Options, mode: Mode) -> Result<String, AnimError> {
    if !(o.speed > 0.0 && o.speed.is_finite()) {
        return Err(AnimError::Options(format!("the speed {} must be positive", o.speed)));
    }
    if !(o.hold >= 0.0 && o.hold.is_finite()) {
        return Err(AnimError::Options(format!("the hold {} s must not be negative", o.hold)));
    }
    let layout = Layout::new(panels, o)?;
    let frames = &panels[0].frames;
    let n = frames.len();
    if let Mode::Still(k) = mode
        && k >= n
    {
        return Err(AnimError::Size { what: "frame index", expected: n, got: k });
    }
    let times: Vec<f64> = frames.iter().map(|f| f.t).collect();
    let span = times[n - 1] - times[0];
    let duration = (span / o.speed).max(0.04);
    let mut timing = format!("begin=\"clock.begin\" dur=\"{duration:.3}s\" fill=\"freeze\"");
    let even = (1..n).all(|k| {
        let want = times[0] + span * k as f64 / (n - 1) as f64;
        (times[k] - want).abs() <= 1e-9 * span.max(1.0)
    });
    if !even {
        let keys: Vec<String> =
            times.iter().map(|t| format!("{:.5}", (t - times[0]) / span.max(1e-300))).collect();
        let _ = write!(timing, " keyTimes=\"{}\"", keys.join(";"));
    }
    let (w, h) = (layout.width, layout.height);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{FONT}\">"
    );
    let _ = writeln!(out, "<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>");
    if mode == Mode::Animated {
        // The clock every animation starts with; it starts again after the hold.
        let _ = writeln!(
            out,
            "<rect width=\"0\" height=\"0\"><animate id=\"clock\" attributeName=\"x\" from=\"0\" to=\"0\" dur=\"{duration:.3}s\" begin=\"0s;clock.end+{:.3}s\"/></rect>",
            o.hold
        );
    }
    let mut wr = Writer { out, mode, timing };
    stamp(&mut wr, &times);
    for (k, p) in panels.iter().enumerate() {
        panel(&mut wr, &layout, k, p);
    }
    wr.out.push_str("</svg>\n");
    Ok(wr.out)
}

/// `t = 1.24 s`, top left: in an animation each digit is a strip of 0–9 behind a window,
/// moved by a discrete animation at the frames where it changes.
fn stamp(wr: &mut Writer, times: &[f64]) {
    let fs = STAMP_SIZE;
    let base = 25.0;
    let text = |t: f64| format!("{:.2}", t.max(0.0));
    let width = times.iter().map(|&t| text(t).len()).max().unwrap_or(4);
    let cell = 0.64 * fs;
    let x0 = 44.0;
    let _ = write!(
        wr.out,
        "<text x=\"{}\" y=\"{base}\" font-size=\"{fs}\" text-anchor=\"end\" fill=\"#000\">t =</text>",
        num(x0 - 6.0)
    );
    let padded: Vec<Vec<char>> =
        times.iter().map(|&t| format!("{:>width$}", text(t)).chars().collect()).collect();
    // The decimal point takes a narrow cell, digits a wide one.
    let widths: Vec<f64> = (0..width)
        .map(|p| if padded.iter().all(|c| c[p] == '.') { 0.4 * cell } else { cell })
        .collect();
    let end = x0 + widths.iter().sum::<f64>();
    let _ = writeln!(
        wr.out,
        "<text x=\"{}\" y=\"{base}\" font-size=\"{fs}\" fill=\"#000\">s</text>",
        num(end + 5.0)
    );
    let n = times.len();
    for place in 0..width {
        let cx = x0 + widths[..place].iter().sum::<f64>() + 0.5 * widths[place];
        let chars: Vec<char> = padded.iter().map(|c| c[place]).collect();
        match wr.mode {
            Mode::Still(k) => {
                let _ = write!(
                    wr.out,
                    "<text x=\"{}\" y=\"{base}\" font-size=\"{fs}\" text-anchor=\"middle\">{}</text>",
                    num(cx),
                    chars[k]
                );
            }
            Mode::Animated if chars.iter().all(|c| *c == chars[0]) => {
                let _ = write!(
                    wr.out,
                    "<text x=\"{}\" y=\"{base}\" font-size=\"{fs}\" text-anchor=\"middle\">{}</text>",
                    num(cx),
                    chars[0]
                );
            }
            Mode::Animated => {
                // Rows: ' ' then 0-9, two font sizes apart; the window shows one.
                let step = 2.0 * fs;
                let row = |c: char| c.to_digit(10).map_or(0.0, |d| f64::from(d) + 1.0);
                let span = times[n - 1] - times[0];
                let mut values = Vec::new();
                let mut keys = Vec::new();
                for (k, &c) in chars.iter().enumerate() {
                    if k == 0 || c != chars[k - 1] {
                        values.push(format!("0,{}", num(-step * row(c))));
                        keys.push(format!("{:.5}", (times[k] - times[0]) / span.max(1e-300)));
                    }
                }
                let _ = write!(
                    wr.out,
                    "<clipPath id=\"digit{place}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
                    num(cx - cell / 2.0),
                    num(base - fs),
                    num(cell),
                    num(1.4 * fs)
                );
                let timing = wr.timing.split(" keyTimes").next().unwrap_or("").to_string();
                let _ = write!(
                    wr.out,
                    "<g clip-path=\"url(#digit{place})\"><g transform=\"translate({})\"><animateTransform attributeName=\"transform\" type=\"translate\" calcMode=\"discrete\" values=\"{}\" keyTimes=\"{}\" {timing}/>",
                    values[0],
                    values.join(";"),
                    keys.join(";")
                );
                for d in 0..10 {
                    let _ = write!(
                        wr.out,
                        "<text x=\"{}\" y=\"{}\" font-size=\"{fs}\" text-anchor=\"middle\">{d}</text>",
                        num(cx),
                        num(base + step * (f64::from(d) + 1.0))
                    );
                }
                wr.out.push_str("</g></g>");
            }
        }
    }
    wr.out.push('\n');
}

fn panel(wr: &mut Writer, layout: &Layout, k: usize, p: &Frames) {
    let (area, label) = layout.panels[k];
    let frames = &p.frames;
    if k > 0 {
        let _ = writeln!(
            wr.out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#cccccc\"/>",
            num(label[0]),
            num(label[1]),
            num(layout.area[0]),
            num(LABEL + layout.area[1])
        );
    }
    // The title shortened to the panel's width (about 7.7 px a character at 14 px).
    let room = ((layout.area[0] - 24.0) / 7.7) as usize;
    let title: String = if p.name.chars().count() + 2 + p.title.chars().count() <= room {
        p.title.clone()
    } else {
        let keep = room.saturating_sub(p.name.chars().count() + 3);
        p.title.chars().take(keep).collect::<String>() + "…"
    };
    let _ = writeln!(
        wr.out,
        "<text x=\"{}\" y=\"{}\" font-size=\"14\"><tspan font-weight=\"bold\">{}</tspan>: {}</text>",
        num(label[0] + 12.0),
        num(label[1] + 17.0),
        escape(&p.name),
        escape(&title)
    );
    // The ground: a line and hatching below it, across the panel.
    if let Some(g) = p.ground {
        let y = layout.px(k, [0.0, g])[1];
        let (x0, x1) = (area[0] + 4.0, area[0] + layout.area[0] - 4.0);
        let mut d = String::new();
        let mut x = x0 + 4.0;
        while x + 8.0 <= x1 {
            let _ = write!(d, "M{},{}l-8,10", num(x + 8.0), num(y));
            x += 12.0;
        }
        let _ = writeln!(
            wr.out,
            "<path d=\"{d}\" stroke=\"{GROUND}\" stroke-width=\"1\" fill=\"none\"/><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{GROUND}\" stroke-width=\"2\"/>",
            num(x0),
            num(y),
            num(x1),
            num(y)
        );
    }
    scale_bar(wr, layout, k, &p.unit);
    let s = layout.scale;
    let deg = |a: f64| -a.to_degrees();
    for i in 0..frames[0].parts.len() {
        let track: Vec<Geometry> = frames.iter().map(|f| f.parts[i]).collect();
        match track[0] {
            Geometry::Rod { .. } => {
                let ends: Vec<([f64; 2], [f64; 2])> = track
                    .iter()
                    .map(|g| match *g {
                        Geometry::Rod { from, to } => (layout.px(k, from), layout.px(k, to)),
                        _ => ([0.0; 2], [0.0; 2]),
                    })
                    .collect();
                let col = |f: fn(&([f64; 2], [f64; 2])) -> f64| ends.iter().map(f).collect();
                wr.element(
                    "line",
                    &[
                        ("x1", col(|e| e.0[0])),
                        ("y1", col(|e| e.0[1])),
                        ("x2", col(|e| e.1[0])),
                        ("y2", col(|e| e.1[1])),
                    ],
                    &format!("stroke=\"{ROD}\" stroke-width=\"7\" stroke-linecap=\"round\""),
                );
                wr.out.push('\n');
            }
            Geometry::Disc { .. } => {
                let (mut centres, mut radii, mut angles) = (Vec::new(), Vec::new(), Vec::new());
                for g in &track {
                    if let Geometry::Disc { centre, radius, angle } = *g {
                        centres.push(layout.px(k, centre));
                        radii.push(radius.abs() * s);
                        angles.push(angle.map(deg));
                    }
                }
                wr.translate(&centres);
                wr.element(
                    "circle",
                    &[("r", radii.clone())],
                    &format!("fill=\"{WHEEL_FILL}\" stroke=\"{WHEEL_RIM}\" stroke-width=\"3\""),
                );
                if angles.iter().all(Option::is_some) {
                    let angles: Vec<f64> = angles.iter().map(|a| a.unwrap_or(0.0)).collect();
                    wr.rotate(&angles);
                    wr.element(
                        "line",
                        &[("x2", radii.clone())],
                        &format!(
                            "x1=\"0\" y1=\"0\" y2=\"0\" stroke=\"{WHEEL_RIM}\" stroke-width=\"3\""
                        ),
                    );
                    let halves: Vec<f64> = radii.iter().map(|r| -0.6 * r).collect();
                    wr.element(
                        "line",
                        &[("x2", halves)],
                        &format!(
                            "x1=\"0\" y1=\"0\" y2=\"0\" stroke=\"{WHEEL_RIM}\" stroke-width=\"1.5\""
                        ),
                    );
                    wr.out.push_str("</g>");
                }
                let _ = write!(wr.out, "<circle r=\"3\" fill=\"{WHEEL_RIM}\"/></g>");
                wr.out.push('\n');
            }
            Geometry::Box { .. } => {
                let (mut centres, mut sizes, mut angles) = (Vec::new(), Vec::new(), Vec::new());
                for g in &track {
                    if let Geometry::Box { centre, size, angle } = *g {
                        centres.push(layout.px(k, centre));
                        sizes.push([size[0].abs() * s, size[1].abs() * s]);
                        angles.push(angle.map(deg));
                    }
                }
                wr.translate(&centres);
                let turns = angles.iter().all(Option::is_some);
                if turns {
                    let angles: Vec<f64> = angles.iter().map(|a| a.unwrap_or(0.0)).collect();
                    wr.rotate(&angles);
                }
                wr.element(
                    "rect",
                    &[
                        ("x", sizes.iter().map(|z| -z[0] / 2.0).collect()),
                        ("y", sizes.iter().map(|z| -z[1] / 2.0).collect()),
                        ("width", sizes.iter().map(|z| z[0]).collect()),
                        ("height", sizes.iter().map(|z| z[1]).collect()),
                    ],
                    &format!(
                        "rx=\"3\" fill=\"{BOX_FILL}\" stroke=\"{BOX_EDGE}\" stroke-width=\"2\""
                    ),
                );
                wr.out.push_str(if turns { "</g></g>\n" } else { "</g>\n" });
            }
            Geometry::Point { .. } => {
                let at: Vec<[f64; 2]> = track
                    .iter()
                    .map(|g| match *g {
                        Geometry::Point { at } => layout.px(k, at),
                        _ => [0.0; 2],
                    })
                    .collect();
                wr.translate(&at);
                let _ = writeln!(
                    wr.out,
                    "<circle r=\"8\" fill=\"{MASS}\" stroke=\"#000\" stroke-width=\"1\"/></g>"
                );
            }
        }
    }
    let points = |f: fn(&crate::frames::Frame) -> &Vec<[f64; 2]>, i: usize| -> Vec<[f64; 2]> {
        frames.iter().map(|fr| layout.px(k, f(fr)[i])).collect()
    };
    for i in 0..frames[0].pivots.len() {
        wr.translate(&points(|f| &f.pivots, i));
        let _ = writeln!(
            wr.out,
            "<path d=\"M0,0L-9,14H9Z\" fill=\"#ffffff\" stroke=\"{GROUND}\" stroke-width=\"2\"/><path d=\"M-14,14H14M-10,14l-5,6M-3,14l-5,6M4,14l-5,6M11,14l-5,6\" stroke=\"{GROUND}\" stroke-width=\"1.5\"/><circle r=\"4\" fill=\"#ffffff\" stroke=\"#222\" stroke-width=\"1.5\"/></g>"
        );
    }
    for i in 0..frames[0].pins.len() {
        wr.translate(&points(|f| &f.pins, i));
        wr.out.push_str(
            "<circle r=\"4\" fill=\"#ffffff\" stroke=\"#222\" stroke-width=\"1.5\"/></g>\n",
        );
    }
    // Centres of mass: the usual quartered circle.
    for i in 0..frames[0].centres.len() {
        wr.translate(&points(|f| &f.centres, i));
        wr.out.push_str(
            "<circle r=\"5\" fill=\"#ffffff\" stroke=\"#000\" stroke-width=\"1\"/><path d=\"M0,0H5A5,5 0 0 0 0,-5ZM0,0H-5A5,5 0 0 0 0,5Z\" fill=\"#000\"/></g>\n",
        );
    }
}

/// A bar of a round length at the panel's lower right.
fn scale_bar(wr: &mut Writer, layout: &Layout, k: usize, unit: &str) {
    let target = layout.extent[0] / 5.0;
    let decade = 10f64.powf(target.log10().floor());
    let len = [5.0, 2.0, 1.0].iter().map(|m| m * decade).find(|&l| l <= target).unwrap_or(decade);
    let (area, _) = layout.panels[k];
    let px = len * layout.scale;
    let x1 = area[0] + layout.area[0] - 12.0;
    let x0 = x1 - px;
    let y = area[1] + layout.area[1] - 10.0;
    let value = format!("{}", (len * 1e6).round() / 1e6);
    let label = if unit.is_empty() { value } else { format!("{value} {}", escape(unit)) };
    let _ = writeln!(
        wr.out,
        "<path d=\"M{},{}v-5M{},{}H{}v-5\" stroke=\"#000\" stroke-width=\"1.5\" fill=\"none\"/><text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\">{label}</text>",
        num(x0),
        num(y),
        num(x0),
        num(y),
        num(x1),
        num((x0 + x1) / 2.0),
        num(y - 8.0)
    );
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
