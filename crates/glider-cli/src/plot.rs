//! Figures of a flight calibration drawn with plotters, as PNG (text in the embedded DejaVu Sans
//! of xtask/assets, with its licence there) or SVG, returned as bytes so that they are written
//! with the other outputs.
use anyhow::{Context, Result, bail};
use glider_flight::{FlightParam, FlightTrace, SegmentEstimate};
use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../../xtask/assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Observed dh/dt.
const OBSERVED: RGBColor = RGBColor(0, 90, 181);
/// Modelled w and U.
const MODEL: RGBColor = RGBColor(220, 50, 32);

/// The file format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// PNG raster.
    Png,
    /// SVG vector.
    Svg,
}

impl Format {
    /// From the path's extension (`.png` or `.svg`).
    pub fn of(flag: &str, path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            _ => bail!("{flag} {}: the figure's name must end in .png or .svg", path.display()),
        }
    }
}

fn pe<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing the figure: {e:?}")
}

/// Draws with `draw` on a backend of `format` and returns the file's bytes.
macro_rules! render {
    ($format:expr, $size:expr, $draw:ident ( $($arg:expr),* )) => {{
        REGISTER.call_once(|| {
            let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
        });
        let size: (u32, u32) = $size;
        match $format {
            Format::Svg => {
                let mut s = String::new();
                $draw(SVGBackend::with_string(&mut s, size).into_drawing_area(), $($arg),*)?;
                s.into_bytes()
            }
            Format::Png => {
                let mut buf = vec![255u8; (size.0 * size.1 * 3) as usize];
                $draw(BitMapBackend::with_buffer(&mut buf, size).into_drawing_area(), $($arg),*)?;
                let mut png = Vec::new();
                image::codecs::png::PngEncoder::new(&mut png)
                    .write_image(&buf, size.0, size.1, image::ColorType::Rgb8)
                    .context("encoding the PNG")?;
                png
            }
        }
    }};
}

/// A tick label with `digits` decimals, without a minus sign on zero.
fn tick(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// A chart with a caption, axis titles and tick labels of `digits` decimals on both axes.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One panel: the caption, the ranges, the axis titles (x, y) and the decimals of the ticks.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    (x, y): ((f64, f64), (f64, f64)),
    (x_desc, y_desc): (&str, &str),
    (x_digits, y_digits): (usize, usize),
) -> Result<Chart<'a, DB>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(pe)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| tick(*v, x_digits))
        .y_label_formatter(&|v| tick(*v, y_digits))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(pe)?;
    Ok(chart)
}

/// The legend of the labelled series at `position`.
fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, position: SeriesLabelPosition) -> Result<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(pe)
}

/// `lo..hi` widened to multiples of `step`.
fn round_range(lo: f64, hi: f64, step: f64) -> (f64, f64) {
    ((lo / step).floor() * step, (hi / step).ceil() * step)
}

/// Draws each curve (values, colour, label, width) against `hours` within the panel's time
/// `x0..x1`, clamped to `y0..y1`; gaps (non-finite values) split a curve, and each curve is
/// labelled once for the legend.
fn draw_curves<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    hours: &[f64],
    curves: &[(&[f64], RGBColor, &'static str, u32)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Result<()> {
    for &(v, color, label, width) in curves {
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (t, y) in hours.iter().zip(v) {
            if y.is_finite() && (x0..=x1).contains(t) {
                runs.last_mut().expect("one run").push((*t, y.clamp(y0, y1)));
            } else if !runs.last().expect("one run").is_empty() {
                runs.push(Vec::new());
            }
        }
        let mut first = true;
        for run in runs.into_iter().filter(|r| !r.is_empty()) {
            let drawn = chart.draw_series(LineSeries::new(run, color.stroke_width(width))).map_err(pe)?;
            if std::mem::take(&mut first) {
                drawn
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3)));
            }
        }
    }
    Ok(())
}

/// The flight figure: w observed and modelled along the mission (top), one hour of it
/// (bottom left), modelled U against the ADCP's (bottom right, if there is one).
pub fn flight_figure(format: Format, tr: &FlightTrace, adcp: Option<&[Option<f64>]>, title: &str) -> Result<Vec<u8>> {
    Ok(render!(format, (1400, 900), draw_flight(tr, adcp, title)))
}

fn draw_flight<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    tr: &FlightTrace,
    adcp: Option<&[Option<f64>]>,
    title: &str,
) -> Result<()> {
    root.fill(&WHITE).map_err(pe)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(pe)?;
    let (top, bottom) = root.split_vertically(440);
    let (left, right) = bottom.split_horizontally(860);
    let t0 = tr.time_s.first().copied().unwrap_or(0.0);
    let hours: Vec<f64> = tr.time_s.iter().map(|t| (t - t0) / 3600.0).collect();
    let wmax = tr.w_observed.iter().chain(&tr.w_model).filter(|v| v.is_finite()).fold(0.1_f64, |a, v| a.max(v.abs()));
    let (_, w_hi) = round_range(0.0, wmax, 0.1);
    let t_end = hours.last().copied().unwrap_or(1.0).max(1e-3);
    let (_, t_hi) = round_range(0.0, t_end, 0.5);
    // Headroom above the data for the legend.
    w_panel(&top, &hours, tr, (0.0, t_hi), (-w_hi, 1.5 * w_hi), "whole mission")?;
    let mid = (t_end / 2.0).floor();
    w_panel(&left, &hours, tr, (mid, mid + 1.0), (-w_hi, 1.5 * w_hi), "one hour")?;
    if let Some(u) = adcp {
        speed_panel(&right, tr, u)?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

fn w_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    hours: &[f64],
    tr: &FlightTrace,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    what: &str,
) -> Result<()> {
    let caption = format!("Vertical speed, {what}");
    let axes = ("time since the first sample (h)", "w, positive up (m/s)");
    let mut chart = panel(area, &caption, ((x0, x1), (y0, y1)), axes, (1, 1))?;
    // Observed first, modelled on top of it.
    let curves = [(&tr.w_observed[..], OBSERVED, "observed dh/dt", 1), (&tr.w_model[..], MODEL, "modelled w", 2)];
    draw_curves(&mut chart, hours, &curves, (x0, x1), (y0, y1))?;
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}

fn speed_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, tr: &FlightTrace, u: &[Option<f64>]) -> Result<()> {
    let pairs: Vec<(f64, f64)> = u
        .iter()
        .zip(&tr.speed)
        .zip(&tr.in_window)
        .filter_map(|((a, m), w)| a.filter(|_| *w).map(|a| (a, *m)))
        .collect();
    let umax = pairs.iter().fold(0.1_f64, |a, (x, y)| a.max(*x).max(*y));
    let (_, hi) = round_range(0.0, umax, 0.1);
    let axes = ("ADCP speed (m/s)", "modelled U (m/s)");
    let mut chart = panel(area, "Speed through water (depth window)", ((0.0, hi), (0.0, hi)), axes, (1, 1))?;
    chart
        .draw_series(pairs.iter().map(|p| Circle::new(*p, 1, MODEL.mix(0.35).filled())))
        .map_err(pe)?
        .label("samples")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, MODEL.filled()));
    chart
        .draw_series(LineSeries::new([(0.0, 0.0), (hi, hi)], BLACK.stroke_width(1)))
        .map_err(pe)?
        .label("1:1")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
    legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    Ok(())
}

/// The per-segment estimates with +-1 standard error, as the difference from their mean
/// (cm^3 for V_g, g for m_g), against the segment's mid-time.
pub fn segment_figure(format: Format, param: FlightParam, est: &[SegmentEstimate], title: &str) -> Result<Vec<u8>> {
    Ok(render!(format, (1000, 500), draw_segments(param, est, title)))
}

fn draw_segments<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    param: FlightParam,
    est: &[SegmentEstimate],
    title: &str,
) -> Result<()> {
    let n = est.len().max(1) as f64;
    let mean = est.iter().map(|e| e.value).sum::<f64>() / n;
    let (scale, unit, what) = match param {
        FlightParam::Vg => (1e6, "cm^3", format!("V_g minus its mean {:.4} l", mean * 1e3)),
        FlightParam::Mg => (1e3, "g", format!("m_g minus its mean {mean:.4} kg")),
        _ => (1.0, "", format!("{param} minus its mean {mean:.6e}")),
    };
    root.fill(&WHITE).map_err(pe)?;
    let t0 = est.first().map_or(0.0, |e| e.time_s.0);
    let pts: Vec<(f64, f64, f64)> = est
        .iter()
        .map(|e| ((0.5 * (e.time_s.0 + e.time_s.1) - t0) / 3600.0, (e.value - mean) * scale, e.std_error * scale))
        .collect();
    let ext = pts.iter().fold(1.0_f64, |a, (_, v, s)| a.max(v.abs() + s));
    let step = if ext > 20.0 {
        10.0
    } else if ext > 5.0 {
        2.0
    } else {
        1.0
    };
    let (_, y) = round_range(0.0, ext, step);
    let t_end = est.last().map_or(1.0, |e| (e.time_s.1 - t0) / 3600.0);
    let (_, t_hi) = round_range(0.0, t_end, 0.5);
    let y_desc = format!("{what} ({unit})");
    let axes = ("segment mid-time since the first segment (h)", y_desc.as_str());
    let mut chart = panel(&root, title, ((0.0, t_hi), (-y, y)), axes, (1, 0))?;
    chart
        .draw_series(
            pts.iter().map(|&(t, v, s)| PathElement::new(vec![(t, v - s), (t, v + s)], OBSERVED.stroke_width(2))),
        )
        .map_err(pe)?;
    chart.draw_series(pts.iter().map(|&(t, v, _)| Circle::new((t, v), 4, OBSERVED.filled()))).map_err(pe)?;
    root.present().map_err(pe)?;
    Ok(())
}

/// The pitch series of a Slocum identification, in degrees against hours.
pub struct PitchSeries {
    /// Hours since the first sample.
    pub hours: Vec<f64>,
    /// Observed pitch (deg).
    pub observed: Vec<f64>,
    /// The full model's pitch (deg; NaN where it does not fly).
    pub model: Vec<f64>,
    /// The static relation's pitch (deg; NaN where the model does not fly).
    pub fixed: Vec<f64>,
    /// The close-ups: (centre in hours, what it shows).
    pub close_ups: [(f64, &'static str); 2],
}

impl PitchSeries {
    /// The series of `fit` on `log`; the close-ups centre on the largest battery move and on
    /// the deep inflection nearest the middle of the log.
    pub fn new(
        fit: &glider_flight::rigid::RigidFit,
        log: &glider_flight::FlightLog,
        r: &glider_flight::rigid::RigidReport,
    ) -> Self {
        let t0 = log.time_s.first().copied().unwrap_or(0.0);
        let hours: Vec<f64> = log.time_s.iter().map(|t| (t - t0) / 3600.0).collect();
        let model: Vec<f64> =
            (0..log.len()).map(|i| fit.flown.state[i].map_or(f64::NAN, |y| y[3].to_degrees())).collect();
        let coefficients = r.pitch_comparison.as_ref().map(|c| c.static_coefficients.clone());
        let battery = log.battery_position_m.clone().unwrap_or_default();
        let fixed: Vec<f64> = (0..log.len())
            .map(|i| match (&coefficients, fit.flown.state[i]) {
                (Some(c), Some(_)) => {
                    (c[0] * log.buoyancy_change_cc[i] * 1e-6 + c[1] * battery[i] + c[2]).atan().to_degrees()
                }
                _ => f64::NAN,
            })
            .collect();
        let flown = |i: usize| fit.flown.state[i].is_some() && fit.flown.state[i.saturating_sub(30)].is_some();
        let mid = log.len() / 2;
        let distance = |i: usize| i.abs_diff(mid);
        let battery_move = (1..battery.len())
            .filter(|&i| flown(i))
            .max_by(|&a, &b| {
                let rate =
                    |k: usize| (battery[k] - battery[k - 1]).abs() / (log.time_s[k] - log.time_s[k - 1]).max(1e-9);
                rate(a).total_cmp(&rate(b))
            })
            .unwrap_or(mid);
        let inflection = (1..log.len())
            .filter(|&i| flown(i) && log.buoyancy_change_cc[i - 1] < 0.0 && log.buoyancy_change_cc[i] >= 0.0)
            .min_by_key(|&i| distance(i))
            .unwrap_or(mid);
        Self {
            hours: hours.clone(),
            observed: log.pitch_rad.iter().map(|p| p.to_degrees()).collect(),
            model,
            fixed,
            close_ups: [(hours[battery_move], "the fastest battery move"), (hours[inflection], "a deep inflection")],
        }
    }
}

/// Observed, modelled and static pitch along the log (top) and in two 5-minute close-ups.
pub fn pitch_figure(format: Format, s: &PitchSeries, title: &str) -> Result<Vec<u8>> {
    Ok(render!(format, (1400, 900), draw_pitch(s, title)))
}

/// The static relation's colour.
const STATIC: RGBColor = RGBColor(60, 160, 60);

fn draw_pitch<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, s: &PitchSeries, title: &str) -> Result<()> {
    root.fill(&WHITE).map_err(pe)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(pe)?;
    let (top, bottom) = root.split_vertically(440);
    let (left, right) = bottom.split_horizontally(700);
    let t_end = s.hours.last().copied().unwrap_or(1.0).max(1e-3);
    pitch_panel(&top, s, (0.0, t_end), "whole log")?;
    let half = 2.5 / 60.0;
    for (area, (centre, what)) in [(&left, s.close_ups[0]), (&right, s.close_ups[1])] {
        pitch_panel(area, s, (centre - half, centre + half), what)?;
    }
    root.present().map_err(pe)?;
    Ok(())
}

fn pitch_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &PitchSeries,
    (x0, x1): (f64, f64),
    what: &str,
) -> Result<()> {
    let caption = format!("Pitch, {what}");
    let axes = ("time since the first sample (h)", "pitch (deg)");
    let digits = if x1 - x0 < 0.2 {
        3
    } else if x1 - x0 < 1.0 {
        2
    } else {
        1
    };
    // The pitch range of what the panel shows, 5 deg beyond it (the whole log: -45 to 60 deg).
    let shown = s
        .hours
        .iter()
        .enumerate()
        .filter(|(_, h)| (x0..=x1).contains(*h))
        .flat_map(|(i, _)| [s.observed[i], s.fixed[i], s.model[i]].into_iter().filter(|v| v.is_finite()));
    let (lo, hi) = shown.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let y = if x1 - x0 < 1.0 && lo < hi { ((lo - 5.0).floor(), (hi + 5.0).ceil()) } else { (-45.0, 60.0) };
    let mut chart = panel(area, &caption, ((x0, x1), y), axes, (digits, 0))?;
    let curves = [
        (&s.observed[..], OBSERVED, "observed", 1),
        (&s.fixed[..], STATIC, "static relation", 1),
        (&s.model[..], MODEL, "full model", 2),
    ];
    draw_curves(&mut chart, &s.hours, &curves, (x0, x1), y)?;
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}
