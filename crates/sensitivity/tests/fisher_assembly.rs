//! The Fisher information `F = sum_k S_k^T R^-1 S_k` rebuilt outside the library: from the
//! per-sample output sensitivities of [`Experiment::history`] and the noise weights
//! `1 / sigma_r^2` computed here from the standard deviations, by a loop written in this file,
//! and a hand-worked case whose sensitivity is known in closed form.
//!
//! The history does not pass through the information's accumulation (no weights, no
//! symmetrisation), so a wrong weight, a missing or double-counted sample or a factor in the
//! sum shows here as a relative error of order one.
use ballast_actuator::Schedule;
use glider_model::{Output, OutputSet, Parameter};
use nalgebra::{DMatrix, SVector};
use sensitivity::{Experiment, NoiseModel, SensitivityMethod, SensitivitySample, Sensors};

fn report_experiment() -> (Experiment, Schedule, SVector<f64, 6>, (f64, f64)) {
    let e = glider_model::example::four_stage();
    let g = e.glider;
    (Experiment::new(g.vehicle, g.hydro, g.engines), e.schedule, e.y0, e.fills0)
}

/// `sum_k sum_r S_k[r, a] S_k[r, b] / sigma_r^2` over the given samples, written out.
fn rebuilt(history: &[SensitivitySample], sigma: &[f64]) -> DMatrix<f64> {
    let p = history[0].sens.ncols();
    let mut f = DMatrix::zeros(p, p);
    for s in history {
        for (r, sd) in sigma.iter().enumerate() {
            for a in 0..p {
                for b in 0..p {
                    f[(a, b)] += s.sens[(r, a)] * s.sens[(r, b)] / (sd * sd);
                }
            }
        }
    }
    f
}

/// Largest entry-wise error relative to `sqrt(F_aa F_bb)` (the scale of each entry that a
/// Cauchy-Schwarz bound gives).
fn worst_error(f: &DMatrix<f64>, reference: &DMatrix<f64>) -> f64 {
    let mut worst = 0.0f64;
    for a in 0..f.nrows() {
        for b in 0..f.ncols() {
            let scale = (reference[(a, a)] * reference[(b, b)]).sqrt();
            worst = worst.max((f[(a, b)] - reference[(a, b)]).abs() / scale);
        }
    }
    worst
}

/// The report's four-stage schedule over 250 s with three different standard deviations (so
/// that a weight applied to the wrong output also shows): the library's F equals the sum
/// rebuilt from the history at the sample times 1, 2, ..., 250 s, for the closed-form
/// variational equations and for the dual numbers, and with two non-hydrodynamic parameters.
///
/// Tolerance: 1e-9 of `sqrt(F_aa F_bb)`. Both runs integrate the same equations at the same
/// tolerances and stop at the same times; they differ only in the extra history bookkeeping,
/// i.e. by rounding (observed below 1e-13). A v3 weight of 1 instead of `1 / sigma^2` changes
/// entries by a factor ~2e4, a factor 2 on the weights or on the sum by 100 %.
#[test]
fn information_equals_the_sum_rebuilt_from_the_history() {
    let (exp, sched, y0, f0) = report_experiment();
    let sigma = [2e-3, 4e-3, 7e-3];
    let exp = exp.with_noise(NoiseModel::new(sigma).unwrap());
    let times: Vec<f64> = (1..=250).map(f64::from).collect();
    let six_and_two = [
        Parameter::KL0,
        Parameter::KL,
        Parameter::KD0,
        Parameter::KD,
        Parameter::KM0,
        Parameter::KM,
        Parameter::PitchInertia,
        Parameter::AddedMassNormal,
    ];
    let cases = [
        ("closed form", exp.clone()),
        ("dual numbers", exp.clone().with_method(SensitivityMethod::DualNumbers)),
        ("dual numbers, J2 and m_f3", exp.clone().with_parameters(&six_and_two).unwrap()),
    ];
    for (label, e) in cases {
        let f = e.information(&sched, &y0, f0, 250.0).unwrap();
        let hist = e.history(&sched, &y0, f0, 250.0, &times).unwrap();
        assert_eq!(f.samples, 250, "{label}: samples at 1, ..., 250 s");
        assert_eq!(hist.len(), 250);
        assert!(hist.iter().zip(&times).all(|(s, t)| s.t == *t));
        let reference = rebuilt(&hist, &sigma);
        let err = worst_error(&f.matrix, &reference);
        assert!(err <= 1e-9, "{label}: F differs from the rebuilt sum by {err:e} of sqrt(F_aa F_bb)");
    }
}

/// A hand-worked case: depth is the only output (sigma = 0.05 m) and its offset `depth0` is
/// estimated with one coefficient, K_L. The depth is the state z, which enters no equation,
/// so `d depth(t) / d depth0 = 1` at every t and the depth0 entry of F is exactly
/// `N / sigma^2 = 400 N`, N the number of samples in `(0, T]`: t = 0 is not a sample (its
/// sensitivity to the parameters is zero, but not to depth0: counting it would add 400), the
/// last sample t = T is. The cross term is `sum_k S_KL(t_k) / sigma^2` and the K_L entry
/// `sum_k S_KL(t_k)^2 / sigma^2`, from the history at the same times.
#[test]
fn a_unit_sensitivity_counts_every_sample_in_the_open_closed_interval() {
    let (exp, sched, y0, f0) = report_experiment();
    let sd = 0.05;
    let depth = Sensors::new(OutputSet::new(&[Output::Depth]).unwrap(), &[sd]).unwrap();
    let base = exp.with_parameters(&[Parameter::KL]).unwrap().with_sensors(depth).unwrap();
    assert_eq!(base.names(), ["k_l", "depth0"]);
    // (sample interval, duration, samples counted by hand: dt, 2 dt, ..., floor(T / dt) dt)
    for (dt, t_end, n) in [(1.0, 250.0, 250), (1.0, 249.5, 249), (0.7, 7.0, 10), (2.5, 2.5, 1)] {
        let e = base.clone().with_sample_interval(dt).unwrap();
        let f = e.information(&sched, &y0, f0, t_end).unwrap();
        assert_eq!(f.samples, n, "dt = {dt} s, T = {t_end} s");
        let expected = n as f64 / (sd * sd);
        let got = f.matrix[(1, 1)];
        assert!(
            (got - expected).abs() <= 1e-12 * expected,
            "dt = {dt}, T = {t_end}: F_depth0 = {got}, by hand {expected}"
        );
        let times: Vec<f64> = (1..=n).map(|k| k as f64 * dt).collect();
        let hist = e.history(&sched, &y0, f0, t_end, &times).unwrap();
        assert!(hist.iter().all(|s| s.sens[(0, 1)] == 1.0), "d depth / d depth0 = 1");
        let cross: f64 = hist.iter().map(|s| s.sens[(0, 0)]).sum::<f64>() / (sd * sd);
        let own: f64 = hist.iter().map(|s| s.sens[(0, 0)].powi(2)).sum::<f64>() / (sd * sd);
        let scale = (own * expected).sqrt();
        for (a, b, want) in [(0, 1, cross), (1, 0, cross), (0, 0, own)] {
            let got = f.matrix[(a, b)];
            assert!(
                (got - want).abs() <= 1e-9 * scale,
                "dt = {dt}, T = {t_end}: F[{a}][{b}] = {got:e}, from the history {want:e}"
            );
        }
    }
}

/// Fills without a design derivative, for [`information_directional`].
struct Plain(ballast_actuator::FillTrajectory);

impl sensitivity::BaseFills<num_dual::Dual64> for Plain {
    fn fills_at(&self, t: f64) -> (num_dual::Dual64, num_dual::Dual64) {
        let (a, b) = self.0.fills(t);
        (a.into(), b.into())
    }
    fn kinks(&self) -> Vec<f64> {
        self.0.breakpoints()
    }
    fn end(&self) -> f64 {
        self.0.end()
    }
}

/// From starts whose sensitivity S(0) is not zero (the four initial-state unknowns of an
/// estimated start, unit columns; the trim of the fills), the information the design search's
/// directional propagation carries equals the experiment's information to 2e-6 of
/// `sqrt(F_aa F_bb)` (observed 3e-7: both at rtol 1e-8, the directional run's error norm also
/// counting its zero design parts, so the steps differ; the default accuracy of F is 1e-6). A
/// wrong S(0) is off by order one.
#[test]
fn directional_information_starts_from_the_initial_sensitivity() {
    use sensitivity::{InitialState, information_directional};
    let (exp, sched, y0, f0) = report_experiment();
    let fills = ballast_actuator::FillTrajectory::new(&sched, f0, 250.0).unwrap();
    for mode in [InitialState::Estimate, InitialState::Trim] {
        let e = exp.clone().with_initial_state(mode).unwrap();
        let f = e.information(&sched, &y0, f0, 250.0).unwrap().matrix;
        let d = information_directional(&e, &y0, &Plain(fills.clone())).unwrap();
        let err = worst_error(&d.info, &f);
        assert!(err <= 2e-6, "{mode:?}: directional information off by {err:e} of sqrt(F_aa F_bb)");
        assert!(d.d_info.amax() == 0.0, "no design derivative without one in the fills");
    }
}
