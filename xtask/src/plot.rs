//! Line plots written as SVG and as PNG with real text (an embedded DejaVu Sans font).
use anyhow::{Context, Result};
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A tick label on an axis spanning `span`: a plain decimal, rounded to a millionth of the span
/// (so round-off such as 1e-17 or 0.30000000000000004 never shows) and without trailing zeros.
/// Panels whose values are very large or very small are scaled first (see [`scale_exponent`]),
/// so every label of a figure is a plain decimal.
fn tick(v: f64, span: f64) -> String {
    let decimals = (6.0 - span.abs().max(1e-300).log10().floor()).clamp(0.0, 12.0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" { "0".into() } else { s }
}

/// The power of ten a panel's values are divided by so that its tick labels are plain
/// decimals of at most four digits before the point and none of them lost below 0.01: 0 for
/// magnitudes in [0.01, 10^4), else the magnitude's exponent (shown as `x 1e-3` on the axis).
fn scale_exponent(lo: f64, hi: f64) -> i32 {
    let m = lo.abs().max(hi.abs());
    if !(m > 0.0) || !m.is_finite() {
        return 0;
    }
    let e = m.log10().floor() as i32;
    if (-2..4).contains(&e) { 0 } else { e }
}

/// One curve.
pub struct Series {
    /// Legend entry.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Dashed (drawn as a thinner line with markers every few points).
    pub dashed: bool,
}

/// One panel of a figure.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
}

/// The colours of the two inputs.
pub const OPTIMAL: RGBColor = RGBColor(0, 90, 181);
/// The conventional input's colour.
pub const CONVENTIONAL: RGBColor = RGBColor(220, 50, 32);

fn range(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let xs = panel.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = panel.series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let pad = ((y1 - y0) * 0.08).max(1e-12 * y1.abs().max(1e-30));
    ((x0, x1.max(x0 + 1e-9)), (y0 - pad, y1 + pad))
}

/// Width of the legend column right of each chart (px): legends never cover data.
const LEGEND_WIDTH: i32 = 150;

fn plot_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("{e:?}")
}

fn line_style(s: &Series) -> ShapeStyle {
    ShapeStyle { color: s.color.to_rgba(), filled: false, stroke_width: if s.dashed { 1 } else { 2 } }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, title: &str, panels: &[Panel]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(plot_err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(plot_err)?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, panel) in areas.iter().zip(panels) {
        let ((x0, x1), (y0, y1)) = range(panel);
        let e = scale_exponent(y0, y1);
        let f = 10f64.powi(-e);
        let (y0, y1) = (y0 * f, y1 * f);
        let y_label = if e == 0 { panel.y_label.clone() } else { format!("{} (x 1e{e})", panel.y_label) };
        let (x_span, y_span) = (x1 - x0, y1 - y0);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(8)
            .margin_right(LEGEND_WIDTH)
            .x_label_area_size(36)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(&panel.x_label)
            .y_desc(&y_label)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .x_label_formatter(&|v| tick(*v, x_span))
            .y_label_formatter(&|v| tick(*v, y_span))
            .draw()
            .map_err(plot_err)?;
        for s in &panel.series {
            let pts = s.points.iter().map(|&(x, y)| (x, y * f));
            chart.draw_series(LineSeries::new(pts, line_style(s))).map_err(plot_err)?;
            if s.dashed {
                let step = (s.points.len() / 25).max(1);
                let marks = s.points.iter().step_by(step).map(|&(x, y)| Circle::new((x, y * f), 2, s.color.filled()));
                chart.draw_series(marks).map_err(plot_err)?;
            }
        }
        // The legend, in its own column right of the chart.
        let (w, _) = area.dim_in_pixel();
        let x = w as i32 - LEGEND_WIDTH + 14;
        for (i, s) in panel.series.iter().enumerate() {
            let y = 44 + 20 * i as i32;
            area.draw(&PathElement::new(vec![(x, y), (x + 22, y)], line_style(s))).map_err(plot_err)?;
            if s.dashed {
                area.draw(&Circle::new((x + 11, y), 2, s.color.filled())).map_err(plot_err)?;
            }
            area.draw(&Text::new(s.label.clone(), (x + 28, y - 7), ("sans-serif", 12))).map_err(plot_err)?;
        }
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

/// Writes `stem.svg` and `stem.png` (both 900 px wide, 260 px per panel).
pub fn figure(stem: &Path, title: &str, panels: &[Panel]) -> Result<()> {
    register_font();
    let size = (900u32, 60 + 260 * panels.len() as u32);
    let svg = stem.with_extension("svg");
    draw(SVGBackend::new(&svg, size).into_drawing_area(), title, panels).with_context(|| svg.display().to_string())?;
    let png = stem.with_extension("png");
    draw(BitMapBackend::new(&png, size).into_drawing_area(), title, panels)
        .with_context(|| png.display().to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_plain_short_decimals() {
        assert_eq!(tick(50.0, 220.0), "50");
        assert_eq!(tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick(-1e-17, 0.8), "0");
        assert_eq!(tick(0.25, 1.0), "0.25");
        assert_eq!(tick(-2.5, 10.0), "-2.5");
        assert_eq!(scale_exponent(-3e-3, 5e-3), -3);
        assert_eq!(scale_exponent(-0.01, 0.02), 0);
        assert_eq!(scale_exponent(-0.004, 0.008), -3);
        assert_eq!(scale_exponent(-20.0, 10.0), 0);
        assert_eq!(scale_exponent(0.0, 2.5e4), 4);
    }
}
