//! The forced dynamic model on the comet log against two independent references
//! (`tests/data/comet-2016-174/reference/`, made by the scripts beside it): gliderflight
//! 1.2.1's `DynamicCalibrate` on the same log, window and starting values, and a high-accuracy
//! integration of the same equations by scipy (DOP853, rtol 1e-11) at fixed constants.
use glider_flight::dynamic::Integration;
use glider_flight::{
    DynamicSlocum, FitConfig, FlightLog, FlightModel, FlightParams, Series, calibrate, calibrate_with,
};
use lsq_solver::NalgebraSvd;
use serde_json::Value;
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/comet-2016-174").join(name)
}

fn comet() -> FlightLog {
    FlightLog::from_path(&data("comet-2016-174.csv")).expect("the shipped comet log reads")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data("reference/dynamic-reference.json")).expect("the reference");
    serde_json::from_str(&text).expect("JSON")
}

/// The comet fit of C_d0 and m_g (a_h = 3.8, C_d1 = 10.5, 10-35 m, rho0 = 1004, k1 = 0.2,
/// k2 = 0.92, from C_d0 = 0.15, m_g = 70 kg) agrees with gliderflight's DynamicCalibrate within
/// its optimiser's tolerance: Nelder-Mead with xtol 1e-2 on C_d0 / 0.15 and m_g / 65 (its
/// REFERENCE_VALUES), i.e. 1.5e-3 on C_d0 and 0.65 kg on m_g. It differs from the steady fit.
#[test]
fn the_comet_fit_agrees_with_gliderflights_dynamic_calibration() {
    let log = comet();
    let config = FitConfig::comet_reference();
    let fit = calibrate_with(&DynamicSlocum::default(), &log, &config, &NalgebraSvd::new()).expect("fit converges");
    let gf = &reference()["gliderflight"]["processed"];
    let (cd0, mg) = (gf["cd0"].as_f64().unwrap(), gf["mg"].as_f64().unwrap());
    assert!((fit.params.cd0 - cd0).abs() <= 0.01 * 0.15, "C_d0 {} vs gliderflight {cd0}", fit.params.cd0);
    assert!((fit.params.mg - mg).abs() <= 0.01 * 65.0, "m_g {} vs gliderflight {mg}", fit.params.mg);
    assert_eq!((fit.samples_used, fit.names.len()), (6280, 2));
    let steady = calibrate(&log, &config, &NalgebraSvd::new()).expect("steady fit");
    let shift = fit.params.cd0 - steady.params.cd0;
    assert!(
        shift > 2.0 * fit.std_error[0],
        "the dynamic C_d0 {} against the steady {}",
        fit.params.cd0,
        steady.params.cd0
    );
}

/// At fixed constants the flight along the whole log (13,140 samples) equals the independent
/// integration: within the adaptive integrator's relative tolerance of the largest |w|
/// (1e-6 x 0.16 m/s) at its default, and within 1e-9 m/s at tolerance 1e-11 and with RK4 at
/// 0.01 s (measured 5.9e-10 for both: the reference steps in seconds since 1970, resolved to
/// 2.4e-7 s, which limits it to about that).
#[test]
fn the_flight_equals_an_independent_integration() {
    let log = comet();
    let r = reference();
    let flight = &r["flight"];
    let p = &flight["params"];
    let get = |k: &str| p[k].as_f64().unwrap();
    let params = FlightParams {
        cd0: get("cd0"),
        cd1: Some(get("cd1")),
        ah: get("ah"),
        mg: get("mg"),
        vg: get("vg"),
        ..FlightParams::default()
    };
    let every = flight["every"].as_u64().unwrap() as usize;
    let w_ref: Vec<f64> = flight["w"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let t_ref: Vec<f64> = flight["time_s"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let at: Vec<usize> = (0..log.len()).step_by(every).collect();
    assert_eq!(at.len(), w_ref.len());
    let inputs: Vec<_> = (0..log.len()).map(|i| log.input(i)).collect();
    let set_of = vec![0; log.len()];
    let series = Series { time_s: &log.time_s, inputs: &inputs, sets: std::slice::from_ref(&params), set_of: &set_of };
    let w_max = w_ref.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
    for (integration, bound) in [
        (Integration::default(), 1e-6 * w_max),
        (Integration::Adaptive { rtol: 1e-11, atol: 1e-13 }, 1e-9),
        (Integration::Rk4 { dt: 0.01 }, 1e-9),
    ] {
        let m = DynamicSlocum { integration, ..DynamicSlocum::default() };
        let f = m.flights(&series, &at, &[], None, false).expect("flies");
        let mut worst = 0.0_f64;
        for ((k, s), (&w, &t)) in at.iter().zip(&f).zip(w_ref.iter().zip(&t_ref)) {
            // The same sample (serde_json's default float reading may miss the last bit).
            assert!((log.time_s[*k] - t).abs() < 1e-6, "{} vs {t}", log.time_s[*k]);
            if (s.flight.w - w).abs() > 5e-9 && std::env::var("DBG").is_ok() {
                eprintln!("{k} {t} {} {w} {}", s.flight.w, log.pressure_bar[*k]);
            }
            worst = worst.max((s.flight.w - w).abs());
        }
        assert!(worst <= bound, "{integration:?}: {worst:e} m/s from the reference (bound {bound:e})");
        eprintln!("{integration:?}: largest difference {worst:e} m/s");
    }
}
