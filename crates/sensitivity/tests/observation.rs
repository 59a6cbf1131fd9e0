//! Where the propagation looks at the state: the kinks of the fills (integration stops there)
//! and the monitoring points of the constraints (alpha and depth between samples).
use ballast_actuator::{Schedule, Stage};
use glider_model::integrate::Dop853;
use nalgebra::SVector;
use sensitivity::{Experiment, SensitivityMethod};

fn report_experiment() -> (Experiment, SVector<f64, 6>, (f64, f64)) {
    let e = glider_model::example::four_stage();
    let g = e.glider;
    (Experiment::new(g.vehicle, g.hydro, g.engines), e.y0, e.fills0)
}

/// Stages whose ramps end between samples: fore +0.23 kg at 3.7 g/s arrives at 62.16 s, aft
/// -0.17 kg at 61.27 s, and so on; the stages start at 0, 97.5 and 163.3 s.
fn off_grid_schedule(f0: (f64, f64)) -> Schedule {
    let rows = [(0.0, 0.23, -0.17, 0.0037), (97.5, -0.21, 0.13, 0.0053), (163.3, 0.05, 0.09, 0.0041)];
    let stages = rows
        .iter()
        .map(|&(t_start, df, da, max_rate)| Stage { t_start, fore_cmd: f0.0 + df, aft_cmd: f0.1 + da, max_rate })
        .collect();
    Schedule::new(stages, 1.0, "off-grid").unwrap()
}

/// Both propagations stop at every kink of the fills, so with kinks between the samples they
/// take the same steps and give the same information to rounding (1e-11 of
/// `sqrt(F_ii F_jj)`); had one of them stepped across the kinks it would differ by its error
/// control's tolerance, ~1e-8. (Without kinks at all, both wrong the same way, the
/// finite-difference and reference tests of `exact.rs` fail.)
#[test]
fn both_propagations_stop_at_kinks_between_samples() {
    let (exp, y0, f0) = report_experiment();
    let sched = off_grid_schedule(f0);
    let closed = exp.information(&sched, &y0, f0, 230.0).unwrap().matrix;
    let dual =
        exp.clone().with_method(SensitivityMethod::DualNumbers).information(&sched, &y0, f0, 230.0).unwrap().matrix;
    for i in 0..6 {
        for j in 0..6 {
            let scale = (closed[(i, i)] * closed[(j, j)]).sqrt();
            let d = (closed[(i, j)] - dual[(i, j)]).abs() / scale;
            assert!(d <= 1e-11, "F[{i}][{j}]: closed form {}, dual numbers {}: {d:e}", closed[(i, j)], dual[(i, j)]);
        }
    }
}

/// The largest |alpha| and the depth range of a continuation from a checkpoint at t0 = 97.5 s
/// with monitoring every 0.25 s are those of the states at the checkpoint, the samples and the
/// monitoring points t0 + k 0.25 s in (t0, T], taken here from a history at those times (a
/// separate run: agreement to 1e-7 rad and 1e-6 m, the integrators' accuracy); without the
/// monitoring the extremes are those of the 1-s samples alone, and they differ.
#[test]
fn monitoring_points_cover_the_continuation() {
    let (exp, y0, f0) = report_experiment();
    let exp = exp.with_integrator(Dop853::new(1e-10, 1e-12).unwrap());
    let sched = off_grid_schedule(f0);
    let (t0, t_end, dt) = (97.5, 230.0, 0.25);
    let start = exp.start(&y0, f0).unwrap();
    let at_t0 = exp.advance(&start, &sched.stages()[..1], t0).unwrap();
    let extremes = |times: &[f64]| {
        let h = exp.history(&sched, &y0, f0, t_end, times).unwrap();
        let alpha = h.iter().map(|s| s.state[5].atan2(s.state[4]).abs()).fold(at_t0.max_abs_alpha, f64::max);
        let lo = h.iter().map(|s| s.state[1]).fold(at_t0.depth_range.0, f64::min);
        let hi = h.iter().map(|s| s.state[1]).fold(at_t0.depth_range.1, f64::max);
        (alpha, lo, hi)
    };
    let samples: Vec<f64> = (98..=230).map(f64::from).collect();
    let n = ((t_end - t0) / dt).floor() as usize;
    let mut points: Vec<f64> = (1..=n).map(|k| t0 + k as f64 * dt).chain(samples.iter().copied()).collect();
    points.sort_by(f64::total_cmp);
    for (monitor, times) in [(Some(dt), &points), (None, &samples)] {
        let e = exp.clone().with_monitor_interval(monitor).unwrap();
        let cp = e.advance(&at_t0, &sched.stages()[1..], t_end).unwrap();
        let (alpha, lo, hi) = extremes(times);
        assert!((cp.max_abs_alpha - alpha).abs() < 1e-7, "{monitor:?}: max |alpha| {} vs {alpha}", cp.max_abs_alpha);
        assert!(
            (cp.depth_range.0 - lo).abs() < 1e-6 && (cp.depth_range.1 - hi).abs() < 1e-6,
            "{monitor:?}: depth {:?} vs ({lo}, {hi})",
            cp.depth_range
        );
    }
    let (a_fine, ..) = extremes(&points);
    let (a_coarse, ..) = extremes(&samples);
    assert!(a_fine - a_coarse > 1e-6, "the monitoring points see more than the samples: {a_fine} vs {a_coarse}");
}
