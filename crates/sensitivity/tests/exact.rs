//! The sensitivities are exact derivatives of the simulation (checked against central finite
//! differences of independent f64 runs), the information is additive over stages, and a
//! constant input is reported as unidentifiable.
use ballast_actuator::{FillTrajectory, Schedule, Stage, TwinEngines};
use glider_model::integrate::{Dop853, Dopri5, Integrator};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, Parameter, QuadraticHydro, TwinEngineGlider, Vehicle};
use nalgebra::SVector;
use num_dual::Dual64;
use proptest::prelude::*;
use sensitivity::{
    AOptimal, BaseFills, DesignCriterion, Experiment, SensitivityError, SensitivityMethod, information_directional,
};

fn outputs(
    v: &Vehicle,
    h: &QuadraticHydro,
    e: &TwinEngines,
    fills: &FillTrajectory,
    y0: &SVector<f64, 6>,
    t: &[f64],
) -> Vec<[f64; 3]> {
    let g = TwinEngineGlider { vehicle: *v, engines: *e, hydro: *h };
    let mut out = Vec::new();
    Dopri5::new(1e-12, 1e-14)
        .unwrap()
        .integrate(&g.system(fills), 0.0, y0, fills.end(), &fills.breakpoints(), t, |_, _, y| {
            out.push([y[3], y[4], y[5]])
        })
        .unwrap();
    out
}

fn schedule(f0: (f64, f64), stages: &[(f64, f64, f64, f64)]) -> (Schedule, f64) {
    let mut t = 0.0;
    let mut rows = Vec::new();
    for &(dur, df, da, rate) in stages {
        rows.push(Stage {
            t_start: t,
            fore_cmd: (f0.0 + df).clamp(0.0, 1.0),
            aft_cmd: (f0.1 + da).clamp(0.0, 1.0),
            max_rate: rate,
        });
        t += dur;
    }
    (Schedule::new(rows, 1.0, "test").unwrap(), t)
}

/// Cases of the finite-difference property: each runs 18 simulations of up to 150 s.
const CASES: u32 = 64;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// Sensitivities of (Omega2, v1, v3) to the six K's and to J2 and m_f3 agree with central
    /// finite differences of the f64 simulation.
    ///
    /// Tolerance: 5e-6 of each column's largest |S| over the run. The finite differences use a
    /// relative step of 1e-4 (truncation error ~1e-8 of the column) on runs at rtol 1e-12,
    /// whose integration noise divided by the step is ~1e-8; the exact sensitivities are
    /// integrated at rtol 1e-10 with their derivative parts in the error test. The worst
    /// deviation observed over these cases is about 4e-7 (for J2, whose step is the largest);
    /// a wrong or missing term in the model's derivatives gives deviations of order one.
    ///
    /// J2 and m_f3 make this run use dual numbers; the six K's alone use the closed-form
    /// variational equations, checked here against the same finite differences and against
    /// the dual numbers' columns to 1e-7 of the column (both are exact; they differ by the
    /// integration error of runs whose error tests cover different parts, ~1e-9).
    #[test]
    fn sensitivities_match_finite_differences(
        stages in prop::collection::vec((20.0f64..50.0, -0.3f64..0.3, -0.3f64..0.3, 0.003f64..0.006), 1..4),
        scale in prop::collection::vec(0.8f64..1.2, 6),
        offsets in (-0.5f64..0.5, -0.5f64..0.5),
    ) {
        let v = Vehicle::report();
        let base = QuadraticHydro::report();
        let h = QuadraticHydro {
            k_l0: offsets.0, k_l: base.k_l * scale[0], k_d0: base.k_d0 * scale[1], k_d: base.k_d * scale[2],
            k_m0: offsets.1, k_m: base.k_m * scale[3], k_omega2: 0.0,
        };
        let v = Vehicle { pitch_inertia: v.pitch_inertia * scale[4], added_mass_normal: v.added_mass_normal * scale[5], ..v };
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        // A draw without a steady glide at -30 deg, 0.4 m/s inside the engines is rejected
        // (proptest draws another), not counted as a pass.
        let start = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4))
            .ok()
            .and_then(|s| twin_fills(&v, &engines, &s).ok().map(|f| (s, f)));
        prop_assume!(start.is_some(), "no steady glide inside the engines");
        let (s, f0) = start.unwrap();
        let y0 = s.twin_state();
        let (sched, t_end) = schedule(f0, &stages);
        let params = [Parameter::KL0, Parameter::KL, Parameter::KD0, Parameter::KD, Parameter::KM0, Parameter::KM,
                      Parameter::PitchInertia, Parameter::AddedMassNormal];
        let exp = Experiment::new(v, h, engines)
            .with_parameters(&params).unwrap()
            .with_integrator(Dopri5::new(1e-10, 1e-12).unwrap());
        let times: Vec<f64> = (1..=(t_end as usize)).map(|k| k as f64).collect();
        let hist = exp.history(&sched, &y0, f0, t_end, &times).unwrap();
        let closed = exp.clone().with_parameters(&params[..6]).unwrap().history(&sched, &y0, f0, t_end, &times).unwrap();
        let fills = FillTrajectory::new(&sched, f0, t_end).unwrap();
        for (j, p) in params.iter().enumerate() {
            let step = 1e-4 * p.get(&v, &h).abs().max(1.0);
            let (mut vp, mut hp) = (v, h);
            *p.slot(&mut vp, &mut hp) += step;
            let (mut vm, mut hm) = (v, h);
            *p.slot(&mut vm, &mut hm) -= step;
            let yp = outputs(&vp, &hp, &engines, &fills, &y0, &times);
            let ym = outputs(&vm, &hm, &engines, &fills, &y0, &times);
            let col_max = hist.iter().map(|s| (0..3).map(|r| s.sens[(r, j)].abs()).fold(0.0, f64::max)).fold(0.0, f64::max);
            for (k, s) in hist.iter().enumerate() {
                for r in 0..3 {
                    let fd = (yp[k][r] - ym[k][r]) / (2.0 * step);
                    let ad = s.sens[(r, j)];
                    prop_assert!((ad - fd).abs() <= 5e-6 * col_max + 1e-12,
                        "{p} output {r} t = {}: exact {ad:e}, finite difference {fd:e}, column max {col_max:e}", s.t);
                    if j < 6 {
                        let cf = closed[k].sens[(r, j)];
                        prop_assert!((cf - fd).abs() <= 5e-6 * col_max + 1e-12,
                            "{p} output {r} t = {}: closed form {cf:e}, finite difference {fd:e}", s.t);
                        prop_assert!((cf - ad).abs() <= 1e-7 * col_max + 1e-12,
                            "{p} output {r} t = {}: closed form {cf:e}, dual numbers {ad:e}", s.t);
                    }
                }
            }
        }
    }
}

fn report_experiment() -> (Experiment, Schedule, SVector<f64, 6>, (f64, f64)) {
    let e = glider_model::example::four_stage();
    let g = e.glider;
    (Experiment::new(g.vehicle, g.hydro, g.engines), e.schedule, e.y0, e.fills0)
}

/// The default experiment (Dop853 at rtol 1e-8, atol 1e-9, closed-form variational equations)
/// gives the information of the report's four-stage schedule to 1e-6 of
/// `sqrt(F_ii F_jj)` per entry, against a reference at rtol 1e-12 (observed 2.5e-7); the dual
/// numbers at the same tolerances give the same matrix to 1e-11 (the same step sequence, so
/// only rounding differs; observed 4e-14).
#[test]
fn default_information_is_accurate_to_1e_6() {
    let (exp, sched, y0, f0) = report_experiment();
    let f = exp.information(&sched, &y0, f0, 250.0).unwrap().matrix;
    let dual =
        exp.clone().with_method(SensitivityMethod::DualNumbers).information(&sched, &y0, f0, 250.0).unwrap().matrix;
    let reference = exp
        .clone()
        .with_integrator(Dop853::new(1e-12, 1e-14).unwrap())
        .information(&sched, &y0, f0, 250.0)
        .unwrap()
        .matrix;
    for i in 0..6 {
        for j in 0..6 {
            let scale = (reference[(i, i)] * reference[(j, j)]).sqrt();
            let err = (f[(i, j)] - reference[(i, j)]).abs() / scale;
            assert!(err <= 1e-6, "F[{i}][{j}]: {} vs reference {}, error {err:e}", f[(i, j)], reference[(i, j)]);
            let diff = (f[(i, j)] - dual[(i, j)]).abs() / scale;
            assert!(diff <= 1e-11, "F[{i}][{j}]: closed form {} vs dual numbers {}", f[(i, j)], dual[(i, j)]);
        }
    }
}

/// F is symmetric and positive semi-definite.
#[test]
fn information_is_symmetric_psd() {
    let (exp, sched, y0, f0) = report_experiment();
    let f = exp.information(&sched, &y0, f0, 250.0).unwrap();
    assert_eq!(f.samples, 250);
    let m = &f.matrix;
    for i in 0..6 {
        for j in 0..6 {
            assert_eq!(m[(i, j)], m[(j, i)]);
        }
    }
    let eig = m.clone().symmetric_eigenvalues();
    assert!(eig.min() >= -1e-12 * eig.max(), "{eig}");
}

/// The information of a schedule equals the sum over its stages computed from checkpoints.
#[test]
fn information_is_additive_over_stages_from_checkpoints() {
    let (exp, sched, y0, f0) = report_experiment();
    let whole = exp.information(&sched, &y0, f0, 250.0).unwrap();
    let stages = sched.stages();
    let mut cp = exp.start(&y0, f0).unwrap();
    let mut parts = Vec::new();
    for k in 0..stages.len() {
        let end = stages.get(k + 1).map_or(250.0, |s| s.t_start);
        let next = exp.advance(&cp, &stages[k..=k], end).unwrap();
        parts.push(&next.info - &cp.info);
        cp = next;
    }
    assert_eq!(cp.samples, whole.samples);
    let sum = parts.iter().fold(nalgebra::DMatrix::zeros(6, 6), |a, b| a + b);
    // Stage-wise and whole runs take different step sequences: agreement to the integrator's accuracy.
    let rel = (&sum - &whole.matrix).norm() / whole.matrix.norm();
    assert!(rel < 1e-6, "relative difference {rel:e}");
    for p in &parts {
        let eig = p.clone().symmetric_eigenvalues();
        assert!(eig.min() >= -1e-9 * eig.max());
    }
}

/// Reordering the parameters permutes F and leaves the criteria unchanged.
#[test]
fn parameter_order_does_not_matter() {
    let (exp, sched, y0, f0) = report_experiment();
    let f = exp.information(&sched, &y0, f0, 250.0).unwrap();
    let order = [Parameter::KM, Parameter::KD0, Parameter::KL, Parameter::KM0, Parameter::KL0, Parameter::KD];
    let g = exp.clone().with_parameters(&order).unwrap().information(&sched, &y0, f0, 250.0).unwrap();
    for (a, pa) in order.iter().enumerate() {
        for (b, pb) in order.iter().enumerate() {
            let (i, j) = (
                Parameter::SIX.iter().position(|p| p == pa).unwrap(),
                Parameter::SIX.iter().position(|p| p == pb).unwrap(),
            );
            assert!(
                (g.matrix[(a, b)] - f.matrix[(i, j)]).abs()
                    <= 1e-9 * f.matrix[(i, j)].abs().max(f.matrix.norm() * 1e-6)
            );
        }
    }
    assert!((AOptimal.cost(&f).unwrap() - AOptimal.cost(&g).unwrap()).abs() < 1e-8 * AOptimal.cost(&f).unwrap());
}

/// Holding the trim fills at one angle of attack alpha0, K_L and K_L0 (likewise the D and M
/// pairs) enter the linearised motion only as K_L0 + K_L alpha0: F has rank 3 and the
/// coefficients are named.
#[test]
fn constant_input_is_unidentifiable() {
    let (exp, _, y0, f0) = report_experiment();
    let (sched, _) = schedule(f0, &[(250.0, 0.0, 0.0, 0.004)]);
    let f = exp.information(&sched, &y0, f0, 250.0).unwrap();
    match AOptimal.cost(&f) {
        Err(SensitivityError::Singular { involved, .. }) => {
            for name in ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m"] {
                assert!(involved.iter().any(|n| n == name), "{name} not in {involved:?}");
            }
        }
        other => panic!("expected a singular matrix, got {other:?}"),
    }
}

/// Fills `f0 + (1 + eta) (u(t) - f0)`: the schedule's excursions scaled, with `eta` carrying a
/// derivative when `seed` is set.
struct Scaled {
    u: FillTrajectory,
    f0: (f64, f64),
    eta: f64,
    seed: bool,
}

impl BaseFills<Dual64> for Scaled {
    fn fills_at(&self, t: f64) -> (Dual64, Dual64) {
        let k = Dual64::new(1.0 + self.eta, if self.seed { 1.0 } else { 0.0 });
        let (a, b) = self.u.fills(t);
        (k * (a - self.f0.0) + self.f0.0, k * (b - self.f0.1) + self.f0.1)
    }
    fn kinks(&self) -> Vec<f64> {
        self.u.breakpoints()
    }
    fn end(&self) -> f64 {
        self.u.end()
    }
}

/// The derivative of F along a design direction (the design search's gradient) agrees with
/// central differences of F, and the closed-form and dual-number propagations give the same
/// F and dF in dual arithmetic.
///
/// Tolerance: 1e-5 of the largest |dF| entry. The step 1e-4 leaves a truncation error of about
/// 1e-8 of dF; the runs at rtol 1e-11 leave integration noise ~1e-11 / 1e-4 = 1e-7 of F in the
/// difference quotient.
#[test]
fn directional_derivative_of_information_matches_finite_differences() {
    let (exp, sched, y0, f0) = report_experiment();
    let exp = exp.with_integrator(Dop853::new(1e-11, 1e-13).unwrap());
    let u = FillTrajectory::new(&sched, f0, 250.0).unwrap();
    let at = |eta: f64, seed: bool, e: &Experiment<Dop853>| {
        information_directional(e, &y0, &Scaled { u: u.clone(), f0, eta, seed }).unwrap()
    };
    let d = at(0.0, true, &exp);
    let dual = at(0.0, true, &exp.clone().with_method(SensitivityMethod::DualNumbers));
    let h = 1e-4;
    let (plus, minus) = (at(h, false, &exp).info, at(-h, false, &exp).info);
    let scale = d.d_info.amax();
    for i in 0..6 {
        for j in 0..6 {
            let fd = (plus[(i, j)] - minus[(i, j)]) / (2.0 * h);
            assert!((d.d_info[(i, j)] - fd).abs() <= 1e-5 * scale, "dF[{i}][{j}] {} vs {fd}", d.d_info[(i, j)]);
            assert!((d.d_info[(i, j)] - dual.d_info[(i, j)]).abs() <= 1e-11 * scale);
            assert!((d.info[(i, j)] - dual.info[(i, j)]).abs() <= 1e-11 * d.info.amax());
        }
    }
}

/// A run with no sample in (0, T] is its own error, naming the sample interval and the
/// duration, not a singular information matrix; likewise for the directional information.
#[test]
fn a_run_without_samples_is_named() {
    let (exp, sched, y0, f0) = report_experiment();
    let long = exp.clone().with_sample_interval(300.0).unwrap();
    let e = long.information(&sched, &y0, f0, 250.0).unwrap_err();
    assert_eq!(e, SensitivityError::NoSamples { sample_interval: 300.0, duration: 250.0 });
    let text = e.to_string();
    assert!(
        text.contains("sample_interval = 300 s")
            && text.contains("duration = 250 s")
            && text.contains("no samples in (0, 250] s"),
        "{text}"
    );
    // A run shorter than one (default, 1-s) interval.
    let short = FillTrajectory::constant(f0, 0.5);
    let e = exp.information(&sched, &y0, f0, 0.5).unwrap_err();
    assert_eq!(e, SensitivityError::NoSamples { sample_interval: 1.0, duration: 0.5 });
    let e = information_directional(&exp, &y0, &Scaled { u: short, f0, eta: 0.0, seed: false }).unwrap_err();
    assert_eq!(e, SensitivityError::NoSamples { sample_interval: 1.0, duration: 0.5 });
    // Exactly one interval has one sample.
    let f = exp.information(&sched, &y0, f0, 1.0).unwrap();
    assert_eq!(f.samples, 1);
}

/// Huge but finite sample and monitoring counts are refused before anything is allocated,
/// naming the interval, the duration and the limit.
#[test]
fn huge_sample_counts_are_refused() {
    let (exp, sched, y0, f0) = report_experiment();
    let fine = exp.clone().with_sample_interval(1e-6).unwrap();
    let text = fine.information(&sched, &y0, f0, 250.0).unwrap_err().to_string();
    assert!(
        text.starts_with("sample_interval = 0.000001:")
            && text.contains("duration 250 s")
            && text.contains(" samples in (0, 250] s")
            && text.contains(&format!("limit of {}", sensitivity::MAX_SAMPLES)),
        "{text}"
    );
    assert!(fine.sample_times(0.0, 1e300).is_err());
    let monitored = exp.clone().with_monitor_interval(Some(1e-7)).unwrap();
    let text = monitored.information(&sched, &y0, f0, 250.0).unwrap_err().to_string();
    assert!(
        text.starts_with("monitor_interval = 0.0000001:")
            && text.contains("duration 250 s")
            && text.contains("monitoring points"),
        "{text}"
    );
    // The limit itself is allowed.
    let limit = sensitivity::MAX_SAMPLES as f64;
    assert_eq!(exp.sample_times(0.0, limit).unwrap().len(), sensitivity::MAX_SAMPLES);
    assert!(exp.sample_times(0.0, limit + 1.0).is_err());
}

/// Sample times at a decimal interval are short decimals, increase strictly, lie in (t0, t_end]
/// and are shared consistently by consecutive stages.
#[test]
fn sample_times_are_clean_decimals() {
    let (exp, ..) = report_experiment();
    let exp = exp.with_sample_interval(0.1).unwrap();
    let t = exp.sample_times(0.0, 250.0).unwrap();
    assert_eq!(t.len(), 2500);
    for (i, ti) in t.iter().enumerate() {
        let k = i + 1;
        let expected = format!("{}.{}", k / 10, k % 10);
        assert_eq!(ti.to_string(), expected.strip_suffix(".0").unwrap_or(&expected));
    }
    assert_eq!(*t.last().unwrap(), 250.0);
    let (a, b) = (exp.sample_times(0.0, 171.1).unwrap(), exp.sample_times(171.1, 250.0).unwrap());
    assert_eq!(a.last().unwrap().to_string(), "171.1");
    assert_eq!(b[0].to_string(), "171.2");
    assert_eq!([a, b].concat(), t);
}
