//! Runs of the 3D twin-engine glider sampled on an output grid (what
//! `glider simulate --model six-dof` writes), and an SVG figure of the path: an oblique
//! projection of the 3D track next to its plan view.
use super::dynamics::TwinGlider3d;
use super::hydro3d::HydrodynamicModel3d;
use super::kinematics::EulerZyx;
use super::{NS_EULER, V3};
use crate::ModelError;
use crate::integrate::{Integrator, Stats};
use ballast_actuator::FillTrajectory;
use nalgebra::SVector;
use std::fmt::Write as _;

/// One output sample of a 3D run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample3d {
    /// Time (s).
    pub t: f64,
    /// Position `x, y, z` (m) (z down).
    pub position: V3<f64>,
    /// Roll, pitch and heading (rad).
    pub euler: EulerZyx<f64>,
    /// Body angular velocity `Omega1, Omega2, Omega3` [rad/s].
    pub omega: V3<f64>,
    /// Body velocity `v1, v2, v3` [m/s].
    pub v: V3<f64>,
    /// Angle of attack atan2(v3, v1) (rad).
    pub alpha: f64,
    /// Speed |v| [m/s].
    pub speed: f64,
    /// Fore and aft fills (kg).
    pub fills: (f64, f64),
}

impl Sample3d {
    /// The values in CSV column order
    /// `t,x,z,theta,omega2,v1,v3,alpha,speed,fore_fill,aft_fill,y,phi,psi,v2,omega1,omega3`.
    pub fn columns(&self) -> [f64; 17] {
        let (p, e, o, v) = (self.position, self.euler, self.omega, self.v);
        [
            self.t,
            p[0],
            p[2],
            e.theta,
            o[1],
            v[0],
            v[2],
            self.alpha,
            self.speed,
            self.fills.0,
            self.fills.1,
            p[1],
            e.phi,
            e.psi,
            v[1],
            o[0],
            o[2],
        ]
    }
}

/// The CSV header of a 3D trajectory: the planar header plus `y,phi,psi,v2,omega1,omega3`.
pub const HEADER_3D: &str = "t,x,z,theta,omega2,v1,v3,alpha,speed,fore_fill,aft_fill,y,phi,psi,v2,omega1,omega3";

/// Simulates the glider (Euler-angle state) from `y0` at t = 0 under `fills` until
/// `fills.end()`, sampling at `outputs`; the integrator restarts at every kink of the fills.
pub fn run<I: Integrator, H: HydrodynamicModel3d<f64>>(
    glider: &TwinGlider3d<f64, H>,
    fills: &FillTrajectory,
    y0: &SVector<f64, NS_EULER>,
    outputs: &[f64],
    integrator: &I,
) -> Result<(Vec<Sample3d>, Stats), ModelError> {
    let mut samples = Vec::with_capacity(outputs.len());
    let stats = run_with(glider, fills, y0, outputs, integrator, |s| samples.push(*s))?;
    Ok((samples, stats))
}

/// As [`run`], handing each sample to `sink` as it is computed instead of keeping them
/// (memory independent of the number of samples).
pub fn run_with<I: Integrator, H: HydrodynamicModel3d<f64>>(
    glider: &TwinGlider3d<f64, H>,
    fills: &FillTrajectory,
    y0: &SVector<f64, NS_EULER>,
    outputs: &[f64],
    integrator: &I,
    mut sink: impl FnMut(&Sample3d),
) -> Result<Stats, ModelError> {
    let sys = glider.system::<EulerZyx<f64>, _>(fills);
    let (_, stats) = integrator.integrate(&sys, 0.0, y0, fills.end(), &fills.breakpoints(), outputs, |_, t, y| {
        let v = [y[9], y[10], y[11]];
        sink(&Sample3d {
            t,
            position: [y[0], y[1], y[2]],
            euler: EulerZyx { phi: y[3], theta: y[4], psi: y[5] },
            omega: [y[6], y[7], y[8]],
            v,
            alpha: v[2].atan2(v[0]),
            speed: (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(),
            fills: fills.fills(t),
        })
    })?;
    Ok(stats)
}

/// Tick positions: about five round numbers covering `[lo, hi]`.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-9);
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|k| k * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// An SVG figure (plain text) of the path: left, an oblique (cabinet) projection of the 3D
/// track, depth down; right, the plan view x-y at equal scale. `title` goes on top.
pub fn spiral_svg(samples: &[Sample3d], title: &str) -> String {
    let (w, h) = (960.0, 480.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#, w / 2.0, esc(title));
    if samples.is_empty() {
        s.push_str("</svg>\n");
        return s;
    }
    let range = |f: &dyn Fn(&Sample3d) -> f64| {
        samples.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
    };
    // Oblique projection: screen u = x + k y cos(a), screen depth w = z - k y sin(a).
    let (k, a) = (0.5, 30f64.to_radians());
    let proj = |p: &V3<f64>| (p[0] + k * p[1] * a.cos(), p[2] - k * p[1] * a.sin());
    let (u0, u1) = range(&|q| proj(&q.position).0);
    let (w0, w1) = range(&|q| proj(&q.position).1);
    panel(
        &mut s,
        (60.0, 50.0, 380.0, 380.0),
        (u0, u1),
        (w0, w1),
        "oblique view: x + y/2 cos 30\u{b0} [m]",
        "depth z - y/2 sin 30\u{b0} [m]",
        true,
        samples.iter().map(|q| proj(&q.position)),
    );
    let (x0, x1) = range(&|q| q.position[0]);
    let (y0, y1) = range(&|q| q.position[1]);
    panel(
        &mut s,
        (540.0, 50.0, 380.0, 380.0),
        (x0, x1),
        (y0, y1),
        "plan view: x [m]",
        "y [m] (starboard)",
        false,
        samples.iter().map(|q| (q.position[0], q.position[1])),
    );
    s.push_str("</svg>\n");
    s
}

fn esc(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// One panel at `(left, top, width, height)` with equal scales on both axes; the vertical
/// axis points down when `down` (depth), up otherwise.
#[allow(clippy::type_complexity)]
fn panel(
    s: &mut String,
    (left, top, pw, ph): (f64, f64, f64, f64),
    (a0, a1): (f64, f64),
    (b0, b1): (f64, f64),
    xlabel: &str,
    ylabel: &str,
    down: bool,
    pts: impl Iterator<Item = (f64, f64)>,
) {
    let pad = 0.05 * (a1 - a0).max(b1 - b0).max(1e-9);
    let span = ((a1 - a0).max(b1 - b0) + 2.0 * pad).max(1e-9);
    let (ca, cb) = (0.5 * (a0 + a1), 0.5 * (b0 + b1));
    let (lo_a, lo_b) = (ca - 0.5 * span, cb - 0.5 * span);
    let sx = |a: f64| left + (a - lo_a) / span * pw;
    let sy = |b: f64| if down { top + (b - lo_b) / span * ph } else { top + ph - (b - lo_b) / span * ph };
    let _ = writeln!(s, r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##);
    for t in ticks(lo_a, lo_a + span) {
        let x = sx(t);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444"/>"##,
            top + ph,
            top + ph + 5.0
        );
        let _ =
            writeln!(s, r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#, top + ph + 18.0, fmt_tick(t));
    }
    for t in ticks(lo_b, lo_b + span) {
        let y = sy(t);
        let _ = writeln!(s, r##"<line x1="{:.1}" y1="{y:.1}" x2="{left}" y2="{y:.1}" stroke="#444"/>"##, left - 5.0);
        let _ =
            writeln!(s, r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#, left - 8.0, y + 4.0, fmt_tick(t));
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        left + pw / 2.0,
        top + ph + 36.0,
        esc(xlabel)
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">{}</text>"#,
        left - 42.0,
        top + ph / 2.0,
        left - 42.0,
        top + ph / 2.0,
        esc(ylabel)
    );
    let mut poly = String::new();
    for (a, b) in pts {
        let _ = write!(poly, "{:.1},{:.1} ", sx(a), sy(b));
    }
    let _ =
        writeln!(s, r##"<polyline points="{}" fill="none" stroke="#1f5fa8" stroke-width="1.5"/>"##, poly.trim_end());
}

fn fmt_tick(t: f64) -> String {
    let r = (t * 1e6).round() / 1e6;
    if r == r.trunc() { format!("{}", r as i64) } else { format!("{r}") }
}
