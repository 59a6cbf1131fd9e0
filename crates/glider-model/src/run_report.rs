//! What a simulated run reports (`glider simulate --json`): the final state, the largest
//! |alpha|, the depth range and the integrator's work, gathered sample by sample as the rows
//! stream by ([`RunSummary`], [`SpiralSummary`] for the 6-DOF model) and serialised as
//! [`SimulateReport`] and [`SpiralReport`].
use crate::integrate::Stats;
use crate::simulate::Sample;
use crate::six_dof::trajectory::Sample3d;
use serde::Serialize;

/// The integrator and its work.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct IntegratorReport {
    /// `adaptive`, `dopri5` or `rk4`.
    pub method: String,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
}

impl IntegratorReport {
    /// The report of `method`'s work `stats`.
    pub fn new(method: &str, stats: &Stats) -> Self {
        Self { method: method.to_string(), steps: stats.steps, rejected: stats.rejected, rhs_evals: stats.rhs_evals }
    }
}

/// The last sample of a planar run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanarFinal {
    /// Time (s).
    pub t: f64,
    /// Position (m).
    pub x: f64,
    /// Depth (m).
    pub z: f64,
    /// Pitch (rad).
    pub theta: f64,
    /// Pitch rate (rad/s).
    pub omega2: f64,
    /// Body velocities (m/s).
    pub v1: f64,
    /// See `v1`.
    pub v3: f64,
    /// Fore fill (kg).
    pub fore_fill: f64,
    /// Aft fill (kg).
    pub aft_fill: f64,
}

/// A planar run's report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulateReport {
    /// The CSV written, if any.
    pub out: Option<String>,
    /// Rows written.
    pub rows: usize,
    /// Duration (s).
    pub duration: f64,
    /// The last sample.
    #[serde(rename = "final")]
    pub last: PlanarFinal,
    /// The largest |alpha| at the output times (deg).
    pub max_abs_alpha_deg: f64,
    /// The smallest and largest depth at the output times (m).
    pub depth_range: [f64; 2],
    /// The integrator's work.
    pub integrator: IntegratorReport,
}

/// What a planar run's report needs, gathered as the samples stream by.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunSummary {
    last: Option<Sample>,
    max_abs_alpha: f64,
    depth_range: Option<(f64, f64)>,
}

impl RunSummary {
    /// Adds one output sample.
    pub fn add(&mut self, s: &Sample) {
        self.last = Some(*s);
        self.max_abs_alpha = self.max_abs_alpha.max(s.alpha.abs());
        let z = s.state[1];
        self.depth_range = Some(self.depth_range.map_or((z, z), |(lo, hi)| (lo.min(z), hi.max(z))));
    }

    /// The smallest depth so far (m), if any sample was added.
    pub fn top(&self) -> Option<f64> {
        self.depth_range.map(|r| r.0)
    }

    /// The report; `None` without samples.
    pub fn report(
        &self,
        out: Option<String>,
        rows: usize,
        duration: f64,
        integrator: IntegratorReport,
    ) -> Option<SimulateReport> {
        let (last, (lo, hi)) = (self.last?, self.depth_range?);
        let s = last.state;
        Some(SimulateReport {
            out,
            rows,
            duration,
            last: PlanarFinal {
                t: last.t,
                x: s[0],
                z: s[1],
                theta: s[2],
                omega2: s[3],
                v1: s[4],
                v3: s[5],
                fore_fill: last.fills.0,
                aft_fill: last.fills.1,
            },
            max_abs_alpha_deg: self.max_abs_alpha.to_degrees(),
            depth_range: [lo, hi],
            integrator,
        })
    }
}

/// The last sample of a 6-DOF run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpatialFinal {
    /// Time (s).
    pub t: f64,
    /// Position (m, z down).
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// See `x`.
    pub z: f64,
    /// Roll, pitch, heading (rad).
    pub phi: f64,
    /// See `phi`.
    pub theta: f64,
    /// See `phi`.
    pub psi: f64,
    /// Body angular velocity (rad/s).
    pub omega1: f64,
    /// See `omega1`.
    pub omega2: f64,
    /// See `omega1`.
    pub omega3: f64,
    /// Body velocity (m/s).
    pub v1: f64,
    /// See `v1`.
    pub v2: f64,
    /// See `v1`.
    pub v3: f64,
    /// Fore fill (kg).
    pub fore_fill: f64,
    /// Aft fill (kg).
    pub aft_fill: f64,
}

/// A 6-DOF run's report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpiralReport {
    /// `six-dof`.
    pub model: &'static str,
    /// The CSV written, if any.
    pub out: Option<String>,
    /// The SVG figure written, if any.
    pub svg: Option<String>,
    /// Rows written.
    pub rows: usize,
    /// Duration (s).
    pub duration: f64,
    /// The lateral offset of the movable mass (m).
    pub rp2: f64,
    /// The last sample.
    #[serde(rename = "final")]
    pub last: SpatialFinal,
    /// The largest |alpha| at the output times (deg).
    pub max_abs_alpha_deg: f64,
    /// The largest |roll| at the output times (deg).
    pub max_abs_phi_deg: f64,
    /// The smallest and largest depth at the output times (m).
    pub depth_range: [f64; 2],
    /// The integrator's work.
    pub integrator: IntegratorReport,
}

/// What a 6-DOF run's report needs, gathered as the samples stream by.
#[derive(Debug, Clone, PartialEq)]
pub struct SpiralSummary {
    last: Option<Sample3d>,
    max_alpha: f64,
    min_depth: f64,
    max_depth: f64,
    max_roll: f64,
}

impl Default for SpiralSummary {
    fn default() -> Self {
        Self { last: None, max_alpha: 0.0, min_depth: f64::INFINITY, max_depth: f64::NEG_INFINITY, max_roll: 0.0 }
    }
}

impl SpiralSummary {
    /// Adds one output sample.
    pub fn add(&mut self, s: &Sample3d) {
        self.last = Some(*s);
        self.max_alpha = self.max_alpha.max(s.alpha.abs());
        self.min_depth = self.min_depth.min(s.position[2]);
        self.max_depth = self.max_depth.max(s.position[2]);
        self.max_roll = self.max_roll.max(s.euler.phi.abs());
    }

    /// The smallest depth so far (m; infinite before any sample).
    pub fn top(&self) -> f64 {
        self.min_depth
    }

    /// The report; `None` without samples. `files` are the CSV and the figure written.
    pub fn report(
        &self,
        files: (Option<String>, Option<String>),
        rows: usize,
        duration: f64,
        rp2: f64,
        integrator: IntegratorReport,
    ) -> Option<SpiralReport> {
        let last = self.last?;
        let (p, e, o, v) = (last.position, last.euler, last.omega, last.v);
        Some(SpiralReport {
            model: "six-dof",
            out: files.0,
            svg: files.1,
            rows,
            duration,
            rp2,
            last: SpatialFinal {
                t: last.t,
                x: p[0],
                y: p[1],
                z: p[2],
                phi: e.phi,
                theta: e.theta,
                psi: e.psi,
                omega1: o[0],
                omega2: o[1],
                omega3: o[2],
                v1: v[0],
                v2: v[1],
                v3: v[2],
                fore_fill: last.fills.0,
                aft_fill: last.fills.1,
            },
            max_abs_alpha_deg: self.max_alpha.to_degrees(),
            max_abs_phi_deg: self.max_roll.to_degrees(),
            depth_range: [self.min_depth, self.max_depth],
            integrator,
        })
    }
}
