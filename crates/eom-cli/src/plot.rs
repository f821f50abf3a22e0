//! Plots of time histories with plotters: SVG or PNG, a bundled font, no system libraries.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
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

/// Plots must be .svg or .png; anything else is a usage error, found before simulating.
pub fn check_extension(path: &Path) -> Result<(), Failure> {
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

/// One panel per coordinate, the runs overlaid with a legend; written atomically.
pub fn time_histories(path: &Path, title: &str, runs: &[&Run]) -> Result<(), Failure> {
    check_extension(path)?;
    register_font();
    let size = (900, 300 * runs[0].coordinates.len().max(1) as u32 + 60);
    let svg = path.extension().is_some_and(|e| e == "svg");
    crate::write_atomically(path, "the plot ", |tmp| {
        if svg {
            let root = SVGBackend::new(tmp, size).into_drawing_area();
            draw(&root, title, runs).and_then(|()| root.present().map_err(|e| e.to_string()))
        } else {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            draw(&root, title, runs).and_then(|()| root.present().map_err(|e| e.to_string()))
        }
    })
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    runs: &[&Run],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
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
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
            .map_err(err)?;
        let y_label = if unit.is_empty() { coord.clone() } else { format!("{coord} [{unit}]") };
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc(y_label)
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(err)?;
        for (k, (label, points)) in series.into_iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        if runs.len() > 1 || i == 0 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(err)?;
        }
    }
    Ok(())
}
