use super::*;
use crate::model::steady_flight;

fn params() -> FlightParams {
    FlightParams { cd1: Some(10.5), mg: 70.1, ..FlightParams::default() }
}

/// A synthetic 1-Hz log: a dive at -26 deg with the pump at -230 cc, an inflection at 300 s
/// (pump to +230 cc over 40 s, pitch to +26 deg over 30 s), a climb, then 20 s at the surface
/// and the start of the next dive; density rising with depth.
fn synthetic() -> (Vec<f64>, Vec<FlightInput>) {
    let mut t = Vec::new();
    let mut x = Vec::new();
    let ramp = |s: f64, a: f64, b: f64, t0: f64, d: f64| a + (b - a) * ((s - t0) / d).clamp(0.0, 1.0);
    let mut depth = 1.0_f64;
    for i in 0..700 {
        let s = i as f64 + 0.1 * (i as f64 * 0.7).sin(); // uneven sample times
        let (pitch, dv) = if s < 600.0 {
            (ramp(s, -0.45, 0.45, 300.0, 30.0), ramp(s, -230e-6, 230e-6, 300.0, 40.0))
        } else {
            (-0.45, -230e-6)
        };
        depth += if s < 300.0 {
            0.15
        } else if s < 600.0 {
            -0.14
        } else {
            0.1
        };
        let depth_m = if (560.0..600.0).contains(&s) { 0.2 } else { depth.max(0.0) };
        t.push(s);
        x.push(FlightInput { pitch, rho: 1004.0 + 0.05 * depth_m, pressure_pa: depth_m * 1e4, dv_m3: dv });
    }
    (t, x)
}

fn fly(m: &DynamicSlocum, p: &FlightParams, t: &[f64], x: &[FlightInput], wrt: &[FlightParam]) -> Vec<SampleFlight> {
    let at: Vec<usize> = (0..t.len()).collect();
    let series = Series { time_s: t, inputs: x, sets: std::slice::from_ref(p), set_of: &vec![0; t.len()] };
    m.flights(&series, &at, wrt, None, false).expect("integrates")
}

/// Started in the steady flight of constant inputs, the dynamic model stays there: its w and U
/// equal the steady model's to the integration tolerance, with either integrator.
#[test]
fn the_steady_flight_is_an_equilibrium() {
    let p = params();
    let x0 = FlightInput { pitch: -0.45, rho: 1006.0, pressure_pa: 2.5e5, dv_m3: -231e-6 };
    let t: Vec<f64> = (0..200).map(|i| i as f64 * 1.5).collect();
    let x = vec![x0; t.len()];
    let steady = steady_flight(&p, &x0);
    for integration in [Integration::default(), Integration::Rk4 { dt: 0.5 }] {
        let m = DynamicSlocum { integration, ..DynamicSlocum::default() };
        for f in fly(&m, &p, &t, &x, &[]) {
            assert!((f.flight.w - steady.w).abs() < 1e-9 * steady.w.abs(), "{integration:?}: {f:?} vs {steady:?}");
            assert!((f.flight.speed - steady.speed).abs() < 1e-9 * steady.speed);
            assert!((f.flight.alpha - steady.alpha).abs() < 1e-8);
        }
    }
}

/// From rest (a first sample at the surface) under constant inputs the glider accelerates
/// into the steady flight; with the added masses it takes longer to get there than without.
#[test]
fn from_rest_the_flight_settles_into_the_steady_one() {
    let p = params();
    let x0 = FlightInput { pitch: -0.45, rho: 1006.0, pressure_pa: 2.5e5, dv_m3: -231e-6 };
    let t: Vec<f64> = (0..400).map(|i| i as f64).collect();
    let mut x = vec![x0; t.len()];
    x[0].pressure_pa = 0.0;
    let steady = steady_flight(&p, &x0);
    let settle = |k1: f64, k2: f64| {
        let m = DynamicSlocum { added_mass: AddedMass { k1, k2 }, ..DynamicSlocum::default() };
        let f = fly(&m, &p, &t, &x, &[]);
        assert_eq!((f[0].flight.w, f[1].flight.speed), (0.0, 0.0), "held at rest next to the surface");
        assert!((f[399].flight.w - steady.w).abs() < 1e-6 * steady.w.abs(), "{:?} vs {steady:?}", f[399]);
        (1..400).find(|&i| (f[i].flight.w - steady.w).abs() < 0.01 * steady.w.abs()).expect("settles")
    };
    let (heavy, light) = (settle(0.2, 0.92), settle(0.0, 0.0));
    assert!(heavy > light && light > 1, "within 1 % after {heavy} s with added masses, {light} s without");
}

/// RK4's error against the adaptive flight at tight tolerance falls as dt^4 (halving dt
/// divides it by about 16), and the adaptive flight at the default tolerance is within 1e-7
/// m/s of the tight one.
#[test]
fn rk4_converges_at_fourth_order_to_the_adaptive_flight() {
    let (t, x) = synthetic();
    let p = params();
    let tight = DynamicSlocum { integration: Integration::Adaptive { rtol: 1e-12, atol: 1e-14 }, ..Default::default() };
    let reference = fly(&tight, &p, &t, &x, &[]);
    let err = |m: &DynamicSlocum| {
        fly(m, &p, &t, &x, &[]).iter().zip(&reference).map(|(a, b)| (a.flight.w - b.flight.w).abs()).fold(0.0, f64::max)
    };
    let e1 = err(&DynamicSlocum { integration: Integration::Rk4 { dt: 0.5 }, ..Default::default() });
    let e2 = err(&DynamicSlocum { integration: Integration::Rk4 { dt: 0.25 }, ..Default::default() });
    assert!(e1 > 0.0 && (12.0..20.0).contains(&(e1 / e2)), "{e1:e} / {e2:e} = {}", e1 / e2);
    let e = err(&DynamicSlocum::default());
    assert!(e < 1e-7, "{e:e}");
}

/// The sensitivities of w and U in every fittable parameter (adaptive and RK4, including the
/// steady start's) agree with central differences of independent runs.
#[test]
fn sensitivities_match_central_differences_of_independent_runs() {
    let (t, mut x) = synthetic();
    x[0].pressure_pa = 5e4; // the first sample submerged: the flight starts steady
    let p = params();
    let tight = Integration::Adaptive { rtol: 1e-12, atol: 1e-14 };
    for integration in [tight, Integration::Rk4 { dt: 0.5 }] {
        let m = DynamicSlocum { integration, ..DynamicSlocum::default() };
        let f = fly(&m, &p, &t, &x, &FlightParam::FITTABLE);
        let mut worst = 0.0_f64;
        for (k, &q) in FlightParam::FITTABLE.iter().enumerate() {
            let h = 1e-5 * p.get(q).abs();
            let run = |v: f64| {
                let mut pp = p;
                pp.set(q, v).unwrap();
                fly(&m, &pp, &t, &x, &[])
            };
            let (fp, fm) = (run(p.get(q) + h), run(p.get(q) - h));
            let scale_w = f.iter().map(|s| s.dw[k].abs()).fold(0.0, f64::max);
            let scale_u = f.iter().map(|s| s.du[k].abs()).fold(0.0, f64::max);
            for i in (0..t.len()).step_by(7) {
                let fdw = (fp[i].flight.w - fm[i].flight.w) / (2.0 * h);
                let fdu = (fp[i].flight.speed - fm[i].flight.speed) / (2.0 * h);
                let (ew, eu) = ((f[i].dw[k] - fdw).abs() / scale_w, (f[i].du[k] - fdu).abs() / scale_u);
                worst = worst.max(ew).max(eu);
                assert!(
                    ew < 1e-5 && eu < 1e-5,
                    "{integration:?} {q} sample {i}: dw {} vs {fdw}, dU {} vs {fdu}",
                    f[i].dw[k],
                    f[i].du[k]
                );
            }
        }
        assert!(worst > 0.0, "{integration:?}: {worst:e}");
    }
}

/// With one value per set, a set's value moves its own samples and, through the dynamics,
/// the first samples of the next set; the derivatives match central differences in each.
#[test]
fn per_set_sensitivities_carry_across_the_boundary() {
    let (t, x) = synthetic();
    let p = params();
    let m = DynamicSlocum { integration: Integration::Adaptive { rtol: 1e-12, atol: 1e-14 }, ..Default::default() };
    let set_of: Vec<usize> = t.iter().map(|&s| usize::from(s >= 200.0)).collect();
    let at: Vec<usize> = (0..t.len()).collect();
    let fly_sets = |sets: &[FlightParams], wrt: &[FlightParam], per| {
        let series = Series { time_s: &t, inputs: &x, sets, set_of: &set_of };
        m.flights(&series, &at, wrt, per, false).unwrap()
    };
    let sets = [p, FlightParams { vg: p.vg + 2e-5, ..p }];
    let f = fly_sets(&sets, &[FlightParam::Cd0], Some((FlightParam::Vg, 2)));
    assert_eq!(f[0].dw.len(), 1);
    // dw/dV_g of `set` at sample `i` (zero where the set does not move it).
    let d = |i: usize, set: usize| f[i].per_set.iter().find(|(s, ..)| *s == set).map_or(0.0, |(_, dw, _)| *dw);
    let first_of_second = set_of.iter().position(|&s| s == 1).unwrap();
    for set in 0..2 {
        // 1e-6 of the volume: small enough for the truncation error, large enough that the
        // step-size choices of the runs (to 1e-12) do not show.
        let h = 1e-6 * p.vg;
        let run = |d: f64| {
            let mut s = sets;
            s[set].vg += d;
            fly_sets(&s, &[], None)
        };
        let (fp, fm) = (run(h), run(-h));
        for i in 0..t.len() {
            let fd = (fp[i].flight.w - fm[i].flight.w) / (2.0 * h);
            assert!((d(i, set) - fd).abs() < 1e-5 * fd.abs().max(1e-2), "set {set} sample {i}: {} vs {fd}", d(i, set));
        }
        if set == 0 {
            // The first set's volume still moves the second set's first samples.
            assert!(d(first_of_second + 2, 0).abs() > 1e-3 * d(first_of_second - 1, 0).abs());
            assert!((0..first_of_second).all(|i| d(i, 1) == 0.0), "no effect before its set");
        }
    }
}

/// On a surface interval the glider is held at rest, and the flight after it starts from rest.
#[test]
fn the_glider_rests_at_the_surface() {
    let (t, x) = synthetic();
    let f = fly(&DynamicSlocum::default(), &params(), &t, &x, &[FlightParam::Cd0]);
    for i in 1..t.len() {
        if x[i].pressure_pa < 0.5e4 {
            assert_eq!((f[i].flight.speed, f[i].dw[0]), (0.0, 0.0), "sample {i}");
        }
    }
    let first_after = (1..t.len()).find(|&i| t[i] > 600.0 && x[i - 1].pressure_pa >= 0.5e4).unwrap();
    assert!(f[first_after].flight.speed < 0.05, "{:?}", f[first_after]);
}

/// Settings out of range are refused, naming the setting.
#[test]
fn settings_are_checked() {
    let d = DynamicSlocum::default();
    assert!(d.checked().is_ok());
    for (m, name) in [
        (DynamicSlocum { added_mass: AddedMass { k1: -0.1, k2: 0.9 }, ..d }, "k1"),
        (DynamicSlocum { added_mass: AddedMass { k1: 0.1, k2: f64::NAN }, ..d }, "k2"),
        (DynamicSlocum { integration: Integration::Rk4 { dt: 0.0 }, ..d }, "dt"),
        (DynamicSlocum { integration: Integration::Adaptive { rtol: 1e-16, atol: 1e-9 }, ..d }, "rtol"),
        (DynamicSlocum { surface_depth_m: -1.0, ..d }, "surface_depth"),
    ] {
        match m.checked() {
            Err(FlightError::InvalidValue { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// RK4's step budget is checked before the first step: a step of 1e-4 s along 700 s of log
/// (6.99 million steps) is refused at the start, naming the step and the count.
#[test]
fn rk4_beyond_the_step_budget_is_refused_before_it_starts() {
    let (t, x) = synthetic();
    let m = DynamicSlocum { integration: Integration::Rk4 { dt: 1e-4 }, ..DynamicSlocum::default() };
    let p = params();
    let set_of = vec![0; t.len()];
    let series = Series { time_s: &t, inputs: &x, sets: std::slice::from_ref(&p), set_of: &set_of };
    let at: Vec<usize> = (0..t.len()).collect();
    match m.flights(&series, &at, &[], None, false) {
        // Refused at the log's first time: before any step (the running count would stop later).
        Err(FlightError::Integration { reason, time_s }) => {
            assert!(
                reason.contains("RK4 at dt = 0.0001 s needs 6.990e6 steps") && reason.contains("at most 5000000"),
                "{reason}"
            );
            assert_eq!(time_s, t[0]);
        }
        other => panic!("{other:?}"),
    }
}
