//! Runs of the twin-engine glider sampled on an output grid (what `glider simulate` writes).
use crate::integrate::{Integrator, Stats};
use crate::twin::{NS, TwinEngineGlider};
use crate::{HydrodynamicModel, ModelError};
use ballast_actuator::FillTrajectory;
use nalgebra::SVector;

/// One output sample of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// State `x, z, theta, Omega2, v1, v3` [m, m, rad, rad/s, m/s, m/s].
    pub state: [f64; NS],
    /// Angle of attack atan2(v3, v1) (rad).
    pub alpha: f64,
    /// Speed sqrt(v1^2 + v3^2) [m/s].
    pub speed: f64,
    /// Fore and aft fills (kg).
    pub fills: (f64, f64),
}

/// The most rows [`output_grid`] builds (about 1 GB of samples in memory, several in CSV).
pub const MAX_OUTPUT_ROWS: usize = 10_000_000;

/// The `k`-th time `k h` of a grid of interval `h`, rounded to the nearest multiple of 1e-9 s
/// (1 ns) so that a decimal interval gives times that print as short decimals (`0.3`, not the
/// `0.30000000000000004` of `3 * 0.1`; `171.1`, not `171.10000000000002`). The rounding moves a
/// time by at most 0.5 ns, well below any integration tolerance. It is skipped for intervals under
/// 1 us, where 0.5 ns would be a sizeable fraction of the interval, and for times beyond 2^53 ns
/// (about 104 days), where a double no longer resolves 1 ns. Times stay strictly increasing in
/// `k`: for h >= 1 us consecutive rounded times differ by at least h - 1 ns > 0.
pub fn grid_time(k: usize, interval: f64) -> f64 {
    let t = k as f64 * interval;
    let ns = (t * 1e9).round();
    // ns is an integer below 2^53, so ns / 1e9 is the double nearest to the decimal ns * 1e-9.
    if interval >= 1e-6 && ns < 9_007_199_254_740_992.0 { ns / 1e9 } else { t }
}

/// The times `0, h, 2h, ...` up to `t_end`, with `t_end` itself always last; each time is
/// [`grid_time`] (rounded to 1 ns). At most [`MAX_OUTPUT_ROWS`] times.
pub fn output_grid(t_end: f64, interval: f64) -> Result<Vec<f64>, ModelError> {
    if !(interval.is_finite() && interval > 0.0) {
        return Err(ModelError::Infeasible {
            field: "output_interval",
            value: interval,
            reason: "must be a positive time in s".into(),
        });
    }
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(ModelError::Infeasible {
            field: "duration",
            value: t_end,
            reason: "must be a positive time in s".into(),
        });
    }
    // Checked in floating point before anything is allocated (t_end / interval may overflow).
    let steps = (t_end / interval + 1e-9).floor();
    if !(steps < MAX_OUTPUT_ROWS as f64) {
        return Err(ModelError::TooManyRows { duration: t_end, interval, rows: steps + 1.0, limit: MAX_OUTPUT_ROWS });
    }
    let n = steps as usize;
    let mut grid: Vec<f64> = (0..=n).map(|k| grid_time(k, interval)).collect();
    if t_end - grid[n] > 1e-9 * t_end {
        grid.push(t_end);
    } else {
        grid[n] = t_end;
    }
    Ok(grid)
}

/// Simulates the glider from `y0` at t = 0 under `fills` until `fills.end()`, sampling at
/// `outputs`; the integrator restarts at every kink of the fills.
pub fn run<I: Integrator, H: HydrodynamicModel<f64>>(
    glider: &TwinEngineGlider<f64, H>,
    fills: &FillTrajectory,
    y0: &SVector<f64, NS>,
    outputs: &[f64],
    integrator: &I,
) -> Result<(Vec<Sample>, Stats), ModelError> {
    let mut samples = Vec::with_capacity(outputs.len());
    let stats = run_with(glider, fills, y0, outputs, integrator, |s| samples.push(*s))?;
    Ok((samples, stats))
}

/// [`run`] handing each sample to `sink` as it is computed, in time order, instead of keeping
/// them (memory independent of the number of outputs).
pub fn run_with<I: Integrator, H: HydrodynamicModel<f64>>(
    glider: &TwinEngineGlider<f64, H>,
    fills: &FillTrajectory,
    y0: &SVector<f64, NS>,
    outputs: &[f64],
    integrator: &I,
    mut sink: impl FnMut(&Sample),
) -> Result<Stats, ModelError> {
    let sys = glider.system(fills);
    let (_, stats) = integrator.integrate(&sys, 0.0, y0, fills.end(), &fills.breakpoints(), outputs, |_, t, y| {
        sink(&Sample { t, state: (*y).into(), alpha: y[5].atan2(y[4]), speed: y[4].hypot(y[5]), fills: fills.fills(t) })
    })?;
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_ends_at_the_duration() {
        let g = output_grid(1.0, 0.3).unwrap();
        assert_eq!(g.len(), 5);
        assert_eq!(*g.last().unwrap(), 1.0);
        let g = output_grid(250.0, 0.1).unwrap();
        assert_eq!(g.len(), 2501);
        assert_eq!(*g.last().unwrap(), 250.0);
        assert!(output_grid(10.0, 0.0).is_err());
    }

    /// The 0.1-s grid over 250 s prints as short decimals: `k / 10` and no float noise.
    #[test]
    fn decimal_grids_print_as_short_decimals() {
        let g = output_grid(250.0, 0.1).unwrap();
        for (k, t) in g.iter().enumerate() {
            let expected = format!("{}.{}", k / 10, k % 10);
            let expected = expected.strip_suffix(".0").unwrap_or(&expected);
            assert_eq!(t.to_string(), expected, "row {k}");
        }
        assert_eq!(grid_time(3, 0.1).to_string(), "0.3");
        assert_eq!(grid_time(1711, 0.1).to_string(), "171.1");
        assert_eq!(grid_time(7, 0.01).to_string(), "0.07");
    }

    /// Whatever the interval, the grid increases strictly and ends at the duration exactly.
    #[test]
    fn grids_increase_strictly_and_end_at_the_duration() {
        for (t_end, h) in [
            (250.0, 0.1),
            (171.1, 0.1),
            (1.0, 0.3),
            (1.0, 1e-6),
            (1.0, 1.3e-6),
            (1e-5, 3e-7),
            (1e-8, 1e-10),
            (9.5e6, 1.0),
            (0.05, 1.0),
            (100.0, 1.0 / 3.0),
        ] {
            let g = output_grid(t_end, h).unwrap();
            assert_eq!(g[0], 0.0);
            assert_eq!(*g.last().unwrap(), t_end, "t_end {t_end}, h {h}");
            assert!(g.windows(2).all(|w| w[1] > w[0]), "t_end {t_end}, h {h}");
            // Every time but the last is k h to within 1 ns.
            for (k, t) in g[..g.len() - 1].iter().enumerate() {
                assert!((t - k as f64 * h).abs() <= 0.5e-9 + 1e-15 * t, "t_end {t_end}, h {h}, k {k}: {t}");
            }
        }
    }

    /// A huge but finite grid is refused before anything is allocated, naming the duration,
    /// the interval, the row count and the limit.
    #[test]
    fn huge_grids_are_refused() {
        let e = output_grid(1e9, 1e-3).unwrap_err();
        assert_eq!(
            e,
            ModelError::TooManyRows { duration: 1e9, interval: 1e-3, rows: 1e12 + 1.0, limit: MAX_OUTPUT_ROWS }
        );
        let text = e.to_string();
        for part in ["duration = 1000000000 s", "output_interval = 0.001 s", "1000000000001", "10000000"] {
            assert!(text.contains(part), "{text}");
        }
        assert!(matches!(output_grid(1.0, 1e-300), Err(ModelError::TooManyRows { .. })));
        assert!(matches!(output_grid(1e300, 1e-300), Err(ModelError::TooManyRows { .. })));
        // The limit itself is allowed.
        assert_eq!(output_grid((MAX_OUTPUT_ROWS - 1) as f64, 1.0).unwrap().len(), MAX_OUTPUT_ROWS);
    }
}
