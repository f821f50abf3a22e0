//! Plots of time histories with plotters: SVG or PNG, a bundled font, no system libraries.

use std::path::Path;
use std::sync::Once;

use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::Failure;
use crate::simulate::Run;

/// DejaVu Sans (Bitstream Vera licence, see assets/DejaVuSans-LICENSE.txt), so labels
/// render on machines without fonts.
pub(crate) static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is bundled and known to be valid.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Plots must be .svg or .png (the format goes by the extension); anything else, and `-`
/// (standard output has no extension), is a usage error, found before simulating.
pub fn check_extension(path: &Path) -> Result<(), Failure> {
    if crate::output::is_stdout(path) {
        return Err(Failure::Usage(
            "--plot -: a plot is written to a file, whose extension (.svg or .png) gives its \
             format, not to standard output"
                .into(),
        ));
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg" | "png") => Ok(()),
        _ => Err(Failure::Usage(format!(
            "--plot {}: the file must end in .svg or .png",
            path.display()
        ))),
    }
}

/// The colours of the runs in a plot, in order.
pub(crate) const COLORS: [RGBColor; 4] =
    [RGBColor(0, 90, 181), RGBColor(220, 50, 32), RGBColor(0, 140, 70), RGBColor(140, 80, 160)];

/// One panel per coordinate, the runs overlaid with a legend.
pub fn time_histories(path: &Path, title: &str, runs: &[&Run]) -> Result<(), Failure> {
    let size = (900, 300 * runs[0].coordinates.len().max(1) as u32 + 60);
    render(path, size, |root| draw(root, title, runs))
}

/// plotters places everything on whole backend pixels, which makes curves visibly step;
/// figures are drawn `K` times larger and shown at their size through the SVG's
/// `viewBox`, a quarter-pixel grid. Every length a figure's code gives goes through [`k`].
pub(crate) const K: u32 = 4;

/// A length of the figure in its own pixels, in backend pixels.
pub(crate) const fn k(v: u32) -> u32 {
    v * K
}

/// The figure's styles of mesh and axes, in its own pixels.
pub(crate) fn mesh_style<DB: DrawingBackend, X: Ranged, Y: Ranged>(
    mesh: &mut MeshStyle<'_, '_, X, Y, DB>,
) {
    mesh.bold_line_style(BLACK.mix(0.15).stroke_width(k(1)))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(k(1)))
        .set_all_tick_mark_size(k(5))
        .label_style(("sans-serif", k(15)))
        .axis_desc_style(("sans-serif", k(17)));
}

/// Draws a figure of `size` with `draw` and writes it to `path` (through `crate::output`:
/// atomically for a file, in place for a device or FIFO): as SVG, or as
/// PNG rasterized from the same SVG at twice the size (anti-aliased, with the bundled
/// font), so both files show the same figure.
pub(crate) fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
) -> Result<(), Failure> {
    check_extension(path)?;
    let svg = svg_text(size, draw)
        .map_err(|e| Failure::Other(anyhow::anyhow!("cannot draw {}: {e}", path.display())))?;
    let png = path.extension().is_some_and(|e| e == "png");
    let bytes = if png {
        eom_anim::Rasterizer::new(FONT)
            .png(&svg, 2.0)
            .map_err(|e| Failure::Other(anyhow::anyhow!("{}: {e}", path.display())))?
    } else {
        svg.into_bytes()
    };
    crate::output::write_file(path, "the plot ", &bytes)
}

/// The SVG text of a figure of `size` drawn by `draw` (see [`K`]).
pub(crate) fn svg_text(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
) -> Result<String, String> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (k(size.0), k(size.1))).into_drawing_area();
        draw(&root).and_then(|()| root.present().map_err(|e| e.to_string()))?;
    }
    // Shown at its own size: the header plotters writes gets the unscaled width and height.
    let header = format!("<svg width=\"{}\" height=\"{}\"", k(size.0), k(size.1));
    Ok(svg.replacen(&header, &format!("<svg width=\"{}\" height=\"{}\"", size.0, size.1), 1))
}

/// The figure of [`time_histories`] as SVG text (the page of `eom serve` shows it).
pub(crate) fn time_histories_svg(title: &str, runs: &[&Run]) -> Result<String, String> {
    let size = (900, 300 * runs[0].coordinates.len().max(1) as u32 + 60);
    svg_text(size, |root| draw(root, title, runs))
}

/// Tick labels of an axis over `range`: every label with the same number of decimals,
/// the fewest that show plotters' tick values exactly (so `0`, `0.5`, `1.0`; never `-0.0`).
pub(crate) fn tick_formatter(range: std::ops::Range<f64>) -> impl Fn(&f64) -> String {
    let span = (range.end - range.start).abs().max(f64::MIN_POSITIVE);
    let coord: RangedCoordf64 = range.into();
    let decimals = coord
        .key_points(11)
        .iter()
        .map(|&v| (0..=9).find(|&d| (round_to(v, d) - v).abs() <= 1e-6 * span).unwrap_or(9))
        .max()
        .unwrap_or(0);
    move |&v: &f64| {
        let r = round_to(v, decimals);
        let r = if r.abs() <= 1e-9 * span { 0.0 } else { r };
        // A typographic minus, as in print.
        format!("{r:.decimals$}").replace('-', "\u{2212}")
    }
}

fn round_to(v: f64, decimals: usize) -> f64 {
    let k = 10f64.powi(decimals as i32);
    (v * k).round() / k
}

/// The pieces of a polyline inside `lo ≤ y ≤ hi`, cut where it crosses the bounds (so a
/// curve that leaves the axes ends at the frame instead of being drawn along it); NaN
/// values break the line.
pub(crate) fn clip(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.1 >= lo && p.1 <= hi;
    let mut pieces = Vec::new();
    let mut piece: Vec<(f64, f64)> = Vec::new();
    let mut finish = |piece: &mut Vec<(f64, f64)>| {
        if piece.len() > 1 {
            pieces.push(std::mem::take(piece));
        }
        piece.clear();
    };
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
            finish(&mut piece);
            continue;
        }
        // The part of the segment a→b with y in [lo, hi], as parameters s in [0, 1].
        let (mut s0, mut s1) = (0.0f64, 1.0f64);
        let dy = b.1 - a.1;
        if dy == 0.0 {
            if !inside(a) {
                finish(&mut piece);
                continue;
            }
        } else {
            let (t_lo, t_hi) = ((lo - a.1) / dy, (hi - a.1) / dy);
            s0 = s0.max(t_lo.min(t_hi));
            s1 = s1.min(t_lo.max(t_hi));
            if s0 > s1 {
                finish(&mut piece);
                continue;
            }
        }
        let at = |s: f64| (a.0 + s * (b.0 - a.0), (a.1 + s * dy).clamp(lo, hi));
        if s0 > 0.0 || piece.is_empty() {
            finish(&mut piece);
            piece.push(at(s0));
        }
        piece.push(at(s1));
        if s1 < 1.0 {
            finish(&mut piece);
        }
    }
    finish(&mut piece);
    pieces
}

/// Draws `points` clipped to the chart's `lo..hi` in y, labelled once for the legend.
pub(crate) fn draw_clipped<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    points: &[(f64, f64)],
    (lo, hi): (f64, f64),
    style: ShapeStyle,
    label: &str,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let pieces = clip(points, lo, hi);
    chart
        .draw_series(LineSeries::new(pieces.first().cloned().unwrap_or_default(), style))
        .map_err(err)?
        .label(label.to_string())
        .legend(move |(x, y)| PathElement::new([(x, y), (x + k(20) as i32, y)], style));
    for piece in pieces.into_iter().skip(1) {
        chart.draw_series(LineSeries::new(piece, style)).map_err(err)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    runs: &[&Run],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", k(22))).map_err(err)?;
    let coords = &runs[0].coordinates;
    let panels = root.split_evenly((coords.len().max(1), 1));
    for (i, (panel, (coord, unit))) in panels.iter().zip(coords).enumerate() {
        let series: Vec<(String, Vec<(f64, f64)>)> = runs
            .iter()
            .map(|r| {
                let col = r.solution.state_column(i);
                (r.name.clone(), r.solution.times().iter().copied().zip(col).collect())
            })
            .collect();
        let t_end =
            series.iter().flat_map(|s| s.1.last().map(|p| p.0)).fold(0.0, f64::max).max(1e-9);
        let (mut lo, mut hi) = series
            .iter()
            .flat_map(|s| s.1.iter().map(|p| p.1))
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        if !lo.is_finite() {
            (lo, hi) = (-1.0, 1.0);
        }
        if hi - lo < 1e-12 {
            lo -= 1.0;
            hi += 1.0;
        }
        let pad = 0.05 * (hi - lo);
        let y_range = (lo - pad, hi + pad);
        let mut chart = ChartBuilder::on(panel)
            .margin(k(12))
            .x_label_area_size(k(40))
            .y_label_area_size(k(70))
            .build_cartesian_2d(0.0..t_end, y_range.0..y_range.1)
            .map_err(err)?;
        let y_label = if unit.is_empty() { coord.clone() } else { format!("{coord} [{unit}]") };
        let (x_ticks, y_ticks) = (tick_formatter(0.0..t_end), tick_formatter(y_range.0..y_range.1));
        let mut mesh = chart.configure_mesh();
        mesh_style(&mut mesh);
        mesh.x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .x_desc("t [s]")
            .y_desc(y_label)
            .draw()
            .map_err(err)?;
        for (n, (label, points)) in series.into_iter().enumerate() {
            let color = COLORS[n % COLORS.len()];
            draw_clipped(&mut chart, &points, y_range, color.stroke_width(k(2)), &label)?;
        }
        if runs.len() > 1 || i == 0 {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK.stroke_width(k(1)))
                .margin(k(5))
                .legend_area_size(k(30))
                .label_font(("sans-serif", k(15)))
                .draw()
                .map_err(err)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{clip, tick_formatter};

    #[test]
    fn ticks_have_one_number_of_decimals_and_no_negative_zero() {
        let f = tick_formatter(-1.05..0.05);
        assert_eq!(f(&-1e-17), "0.0");
        assert_eq!(f(&-0.4), "\u{2212}0.4");
        assert_eq!(f(&0.30000000000000004), "0.3");
        let f = tick_formatter(0.0..30.0);
        assert_eq!([f(&0.0), f(&15.0), f(&30.0)], ["0", "15", "30"]);
        let f = tick_formatter(-0.07..0.03);
        assert_eq!(f(&-0.05), "\u{2212}0.05");
    }

    #[test]
    fn curves_are_cut_at_the_frame_not_drawn_along_it() {
        // Up through the top, out of range, and back down.
        let points = [(0.0, 0.0), (1.0, 2.0), (2.0, 5.0), (3.0, 0.0)];
        let pieces = clip(&points, -1.0, 1.0);
        assert_eq!(pieces, [vec![(0.0, 0.0), (0.5, 1.0)], vec![(2.8, 1.0), (3.0, 0.0)]]);
        // Inside throughout: one piece, the points as they are.
        assert_eq!(clip(&points[..2], -5.0, 5.0), [vec![(0.0, 0.0), (1.0, 2.0)]]);
        // Outside throughout, or broken by NaN.
        assert!(clip(&[(0.0, 3.0), (1.0, 4.0)], -1.0, 1.0).is_empty());
        let broken =
            clip(&[(0.0, 0.0), (1.0, 0.5), (2.0, f64::NAN), (3.0, 0.5), (4.0, 0.0)], -1.0, 1.0);
        assert_eq!(broken.len(), 2);
    }
}
