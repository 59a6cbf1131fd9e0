//! Sensitivities of every built-in output (omega2, v1, v3, theta, depth, speed, alpha, w) from
//! the three kinds of start (known, trim, estimate, with the depth offset estimated) equal
//! central finite differences of independent f64 runs, by both propagations. The trim start
//! is known either by its fills or by its glide angle and speed (the fills then follow the
//! coefficients: their derivative enters until each engine reaches its command).
use ballast_actuator::{FillTrajectory, Schedule, Stage, TwinEngines};
use glider_model::integrate::{Dopri5, Integrator};
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::trim::{trim_at_fills, trim_at_glide};
use glider_model::{GlideSpec, Output, OutputSet, Parameter, QuadraticHydro, TwinEngineGlider, Vehicle};
use nalgebra::SVector;
use proptest::prelude::*;
use sensitivity::{Experiment, InitialState, SensitivityMethod, Sensors};

/// All eight outputs at `t` of a reference run (rtol 1e-12) from `y0`.
fn outputs(
    h: &QuadraticHydro,
    e: &TwinEngines,
    fills: &FillTrajectory,
    y0: &SVector<f64, 6>,
    t: &[f64],
) -> Vec<Vec<f64>> {
    let g = TwinEngineGlider { vehicle: Vehicle::report(), engines: *e, hydro: *h };
    let mut out = Vec::new();
    Dopri5::new(1e-12, 1e-14)
        .unwrap()
        .integrate(&g.system(fills), 0.0, y0, fills.end(), &fills.breakpoints(), t, |_, _, y| {
            let x: [f64; 6] = (*y).into();
            out.push(Output::ALL.iter().map(|o| o.value(&x)).collect())
        })
        .unwrap();
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Tolerance 5e-6 of each column's largest |S| over the run, as for the state
    /// sensitivities (crate test `exact`): relative FD step 1e-4 of max(|p|, 1) (1e-5 for the
    /// initial-state unknowns), reference runs at rtol 1e-12, exact sensitivities at rtol
    /// 1e-10; plus ten times what the reference runs' integration noise leaves unresolved,
    /// 1e-12 of the output over the step. A missing `S(0)` (trim or estimate
    /// start) or a wrong output gradient gives deviations of order one.
    #[test]
    fn every_output_and_start_matches_finite_differences(
        stages in prop::collection::vec((20.0f64..50.0, -0.3f64..0.3, -0.3f64..0.3, 0.003f64..0.006), 1..3),
        scale in prop::collection::vec(0.85f64..1.15, 4),
        depth0 in 0.0f64..200.0,
        mode in prop::sample::select(vec![InitialState::Known, InitialState::Trim, InitialState::Estimate]),
        dual in any::<bool>(),
        glide in any::<bool>(),
    ) {
        // A trim start known by its glide angle and speed: the fills follow the coefficients.
        let glide = glide && mode == InitialState::Trim;
        let xi = (-30f64).to_radians();
        let b = QuadraticHydro::report();
        let h = QuadraticHydro { k_l: b.k_l * scale[0], k_d0: b.k_d0 * scale[1], k_d: b.k_d * scale[2], k_m: b.k_m * scale[3], ..b };
        let engines = TwinEngines::new(0.5, -0.5, 1.0).unwrap();
        let v = Vehicle::report();
        // A draw without a steady glide at -30 deg, 0.4 m/s inside the engines is rejected
        // (proptest draws another), not counted as a pass.
        let start = steady_glide(&v, &h, (-30f64).to_radians(), GlideSpec::Speed(0.4))
            .ok()
            .and_then(|s| twin_fills(&v, &engines, &s).ok().map(|f| (s, f)));
        prop_assume!(start.is_some(), "no steady glide inside the engines");
        let (s, f0) = start.unwrap();
        let mut t = 0.0;
        let rows: Vec<Stage> = stages.iter().map(|&(dur, df, da, rate)| {
            let st = Stage { t_start: t, fore_cmd: (f0.0 + df).clamp(0.0, 1.0), aft_cmd: (f0.1 + da).clamp(0.0, 1.0), max_rate: rate };
            t += dur;
            st
        }).collect();
        let (sched, t_end) = (Schedule::new(rows, 1.0, "test").unwrap(), t);
        // A start off the steady glide (known and estimate), or the trim of the fills.
        let mut y0 = s.twin_state();
        y0[1] = depth0;
        if mode != InitialState::Trim {
            y0[2] += 0.05;
            y0[3] = 0.01;
            y0[4] *= 1.1;
        }
        let all = OutputSet::new(&Output::ALL).unwrap();
        let sensors = Sensors::new(all, &[1.0; 8]).unwrap();
        let method = if dual { SensitivityMethod::DualNumbers } else { SensitivityMethod::Auto };
        let exp = Experiment::new(v, h, engines)
            .with_sensors(sensors).unwrap()
            .with_initial_state(mode).unwrap()
            .with_method(method)
            .with_trim_glide(glide.then_some((xi, 0.4))).unwrap()
            .with_integrator(Dopri5::new(1e-10, 1e-12).unwrap());
        let names = exp.names();
        let times: Vec<f64> = (1..=(t_end as usize)).map(|k| k as f64).collect();
        let hist = exp.history(&sched, &y0, f0, t_end, &times).unwrap();
        let fills = FillTrajectory::new(&sched, f0, t_end).unwrap();
        // The perturbed start of each column, and its fills.
        let start = |hh: &QuadraticHydro, y: &SVector<f64, 6>| {
            if mode == InitialState::Trim {
                let g = TwinEngineGlider { vehicle: v, engines, hydro: *hh };
                let mut y = *y;
                let (trim, f) = if glide {
                    let t = trim_at_glide(&g, xi, 0.4, &[]).unwrap();
                    (t.state, t.fills)
                } else {
                    (trim_at_fills(&g, f0, &[]).unwrap().state, f0)
                };
                for i in 2..6 { y[i] = trim[i]; }
                (y, FillTrajectory::new(&sched, f, t_end).unwrap())
            } else { (*y, fills.clone()) }
        };
        for (j, name) in names.iter().enumerate() {
            let ((yp, ym), step) = if let Ok(p) = name.parse::<Parameter>() {
                let step = 1e-4 * p.get(&v, &h).abs().max(1.0);
                let (mut vp, mut hp, mut vm, mut hm) = (v, h, v, h);
                *p.slot(&mut vp, &mut hp) += step;
                *p.slot(&mut vm, &mut hm) -= step;
                let run = |hh: &QuadraticHydro| {
                    let (y, f) = start(hh, &y0);
                    outputs(hh, &engines, &f, &y, &times)
                };
                ((run(&hp), run(&hm)), step)
            } else {
                let i = match name.as_str() {
                    "depth0" => 1, "omega2_0" => 3, "v1_0" => 4, "v3_0" => 5, "theta_0" => 2, n => panic!("{n}"),
                };
                let step = 1e-5;
                let (mut p, mut m) = (y0, y0);
                p[i] += step;
                m[i] -= step;
                ((outputs(&h, &engines, &fills, &p, &times), outputs(&h, &engines, &fills, &m, &times)), step)
            };
            for r in 0..8 {
                let col_max = hist.iter().map(|s| s.sens[(r, j)].abs()).fold(0.0, f64::max);
                // The reference runs' integration noise (rtol 1e-12 of the output) over the step,
                // times 10: what a finite difference cannot resolve.
                let y_max = yp.iter().map(|y| y[r].abs()).fold(1e-3, f64::max);
                let floor = 1e-11 * y_max / step;
                for (k, s) in hist.iter().enumerate() {
                    let fd = (yp[k][r] - ym[k][r]) / (2.0 * step);
                    let ad = s.sens[(r, j)];
                    prop_assert!((ad - fd).abs() <= 5e-6 * col_max + floor,
                        "{mode:?} {name} output {} t = {}: exact {ad:e}, finite difference {fd:e}, column max {col_max:e}",
                        Output::ALL[r], s.t);
                }
            }
        }
        // The outputs of the history are the outputs of the state.
        let first: [f64; 6] = hist[0].state;
        prop_assert_eq!(&hist[0].outputs, &Output::ALL.iter().map(|o| o.value(&first)).collect::<Vec<_>>());
    }
}
