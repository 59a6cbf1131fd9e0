//! A plot of the hull profile as hand-written SVG text: upper and lower outline `±r(x)`, equal
//! scaling of both axes, axis ticks labelled in metres, and a title with the parameters.
use crate::Myring;
use std::fmt::Write;

/// Plot width of the drawing area [px].
const PLOT_WIDTH: f64 = 800.0;
/// Margins (left, right, top, bottom) [px].
const MARGIN: (f64, f64, f64, f64) = (70.0, 30.0, 50.0, 60.0);

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `span`.
fn tick_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * p).find(|s| *s >= raw).unwrap_or(10.0 * p)
}

/// Formats a tick value without trailing noise (and a value that rounds to zero as `0`, never
/// `-0.00`).
fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { "0".into() } else { s }
}

/// The profile of `hull` as a standalone SVG document. One metre is the same number of pixels
/// along both axes, so the drawing shows the true shape.
pub fn profile_svg(hull: &Myring) -> String {
    let (l, big_r) = (hull.length(), 0.5 * hull.diameter());
    let scale = PLOT_WIDTH / l; // px per metre, both axes
    let plot_h = 2.0 * big_r * scale;
    let (ml, mr, mt, mb) = MARGIN;
    let (width, height) = (ml + PLOT_WIDTH + mr, mt + plot_h + mb);
    let px = |x: f64| ml + x * scale;
    let py = |r: f64| mt + (big_r - r) * scale;

    // Stations: uniform in u of x = a u^n on the nose (dense at the tip), uniform elsewhere.
    let mut pts: Vec<(f64, f64)> = (0..=100).map(|i| hull.nose_point(i as f64 / 100.0)).map(|p| (p.x, p.r)).collect();
    let x0 = hull.nose_length();
    pts.extend((1..=300).map(|i| {
        let x = x0 + (l - x0) * i as f64 / 300.0;
        (x, hull.radius(x))
    }));
    let outline =
        |sign: f64| pts.iter().map(|&(x, r)| format!("{:.3},{:.3}", px(x), py(sign * r))).collect::<Vec<_>>().join(" ");

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.3} {height:.3}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{:.3}" y="20" text-anchor="middle" font-size="14">Myring hull: a = {} m, b = {} m, c = {} m, D = {} m, n = {}, theta_t = {:.2} deg (L = {:.4} m, L/D = {:.2})</text>"#,
        ml + 0.5 * PLOT_WIDTH,
        hull.nose_length(),
        hull.body_length(),
        hull.tail_length(),
        hull.diameter(),
        hull.nose_index(),
        hull.tail_angle().to_degrees(),
        l,
        hull.fineness()
    );
    // Axes frame and centre line.
    let _ = writeln!(
        s,
        r#"<rect x="{ml:.3}" y="{mt:.3}" width="{PLOT_WIDTH:.3}" height="{plot_h:.3}" fill="none" stroke="black" stroke-width="0.8"/>"#
    );
    let _ = writeln!(
        s,
        r##"<line x1="{:.3}" y1="{:.3}" x2="{:.3}" y2="{:.3}" stroke="#888" stroke-dasharray="4 3" stroke-width="0.6"/>"##,
        px(0.0),
        py(0.0),
        px(l),
        py(0.0)
    );
    // Ticks.
    let xs = tick_step(l, 8.0);
    let mut k = 0.0;
    while k * xs <= l * (1.0 + 1e-9) {
        let x = k * xs;
        let _ = writeln!(
            s,
            r#"<line x1="{0:.3}" y1="{1:.3}" x2="{0:.3}" y2="{2:.3}" stroke="black"/><text x="{0:.3}" y="{3:.3}" text-anchor="middle">{4}</text>"#,
            px(x),
            mt + plot_h,
            mt + plot_h + 5.0,
            mt + plot_h + 18.0,
            tick_label(x, xs)
        );
        k += 1.0;
    }
    let rs = tick_step(2.0 * big_r, 4.0);
    let mut k = (-big_r / rs).ceil();
    while k * rs <= big_r * (1.0 + 1e-9) {
        let r = k * rs;
        let _ = writeln!(
            s,
            r#"<line x1="{0:.3}" y1="{1:.3}" x2="{2:.3}" y2="{1:.3}" stroke="black"/><text x="{3:.3}" y="{4:.3}" text-anchor="end">{5}</text>"#,
            ml - 5.0,
            py(r),
            ml,
            ml - 8.0,
            py(r) + 4.0,
            tick_label(r, rs)
        );
        k += 1.0;
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.3}" y="{:.3}" text-anchor="middle">x [m]</text>"#,
        ml + 0.5 * PLOT_WIDTH,
        mt + plot_h + 40.0
    );
    let _ = writeln!(
        s,
        r#"<text x="18" y="{0:.3}" text-anchor="middle" transform="rotate(-90 18 {0:.3})">r [m]</text>"#,
        mt + 0.5 * plot_h
    );
    for (sign, id) in [(1.0, "upper"), (-1.0, "lower")] {
        let _ = writeln!(
            s,
            r##"<polyline id="{id}" fill="none" stroke="#1f4e9c" stroke-width="1.5" points="{}"/>"##,
            outline(sign)
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polyline(svg: &str, id: &str) -> Vec<(f64, f64)> {
        let start = svg.find(&format!(r#"id="{id}""#)).unwrap();
        let pts = &svg[start..];
        let pts = &pts[pts.find("points=\"").unwrap() + 8..];
        let pts = &pts[..pts.find('"').unwrap()];
        pts.split(' ')
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }

    #[test]
    fn svg_has_labels_title_and_equal_axis_scaling() {
        let h = Myring::hulke();
        let svg = profile_svg(&h);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for needle in ["x [m]", "r [m]", "a = 0.042 m", "n = 3", "theta_t = 25.00 deg"] {
            assert!(svg.contains(needle), "missing {needle}");
        }
        let (up, low) = (polyline(&svg, "upper"), polyline(&svg, "lower"));
        assert_eq!(up.len(), low.len());
        let ext = |p: &[(f64, f64)], f: fn(&(f64, f64)) -> f64| {
            let v: Vec<f64> = p.iter().map(f).collect();
            v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
        };
        // Same px per metre on both axes: width / height of the outline = L / D (coordinates are
        // printed to 1e-3 px, i.e. 1e-5 relative on the 82-px height).
        let w = ext(&up, |p| p.0);
        let hgt = ext(&[up.clone(), low.clone()].concat(), |p| p.1);
        assert!((w / hgt - h.fineness()).abs() / h.fineness() < 1e-4, "{} vs {}", w / hgt, h.fineness());
        // Upper and lower outlines are mirror images about the centre line.
        let centre = 0.5 * (up[150].1 + low[150].1);
        for (u, l) in up.iter().zip(&low) {
            assert!((u.0 - l.0).abs() < 1e-9 && (u.1 + l.1 - 2.0 * centre).abs() < 2e-3);
        }
    }

    #[test]
    fn tick_steps_are_nice() {
        assert_eq!(tick_step(0.83, 8.0), 0.2);
        assert_eq!(tick_step(0.085, 4.0), 0.05);
        assert_eq!(tick_label(0.6000000001, 0.2), "0.6");
        assert_eq!(tick_label(-1e-18, 0.02), "0");
        assert_eq!(tick_label(-0.04, 0.02), "-0.04");
    }
}
