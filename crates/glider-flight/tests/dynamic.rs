//! The forced dynamic model (gliderflight's DynamicCalibrate) calibrated on the comet log.
use glider_flight::{DynamicSlocum, FitConfig, FlightLog, calibrate, calibrate_with};
use lsq_solver::NalgebraSvd;
use std::path::PathBuf;

fn comet() -> FlightLog {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/comet-2016-174/comet-2016-174.csv");
    FlightLog::from_path(&path).expect("the shipped comet log reads")
}

#[test]
fn comet_dynamic_fit() {
    let log = comet();
    let config = FitConfig::comet_reference();
    let t = std::time::Instant::now();
    let fit = calibrate_with(&DynamicSlocum::default(), &log, &config, &NalgebraSvd::new()).expect("fit converges");
    let el = t.elapsed();
    let steady = calibrate(&log, &config, &NalgebraSvd::new()).unwrap();
    eprintln!(
        "dynamic {:?} se {:?} rms {} adcp {:?} it {} in {el:?}",
        fit.values, fit.std_error, fit.rms_vertical_speed, fit.adcp, fit.iterations
    );
    eprintln!(
        "steady {:?} se {:?} rms {} adcp {:?}",
        steady.values, steady.std_error, steady.rms_vertical_speed, steady.adcp
    );
}

#[test]
fn timing_probe() {
    use glider_flight::{FlightModel, FlightParam, Series};
    let log = comet();
    let inputs: Vec<_> = (0..log.len()).map(|i| log.input(i)).collect();
    let p = FitConfig::comet_reference().initial;
    let set_of = vec![0; log.len()];
    let series = Series { time_s: &log.time_s, inputs: &inputs, sets: std::slice::from_ref(&p), set_of: &set_of };
    let at: Vec<usize> = (0..log.len()).collect();
    for wrt in [vec![], vec![FlightParam::Cd0, FlightParam::Mg]] {
        let t = std::time::Instant::now();
        for _ in 0..10 {
            DynamicSlocum::default().flights(&series, &at, &wrt, None, false).unwrap();
        }
        eprintln!("{} params: {:?} per flight", wrt.len(), t.elapsed() / 10);
    }
}
