//! The full Slocum model on the comet deployment's raw files (the log of `glider flight-log`,
//! with the ADCP speed of the published log joined by time stamp).
use glider_flight::rigid::{RigidConfig, RigidReport, SlocumVehicle, identify_rigid};
use glider_flight::{ColumnMap, FlightLog};
use lsq_solver::FaerSvd;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The comet log from the raw files, with the battery, and the ADCP speed of the published log.
fn comet() -> FlightLog {
    let dbd = root().join("tests/data/comet-2016-174/dbd");
    let options = slocum_log::LogOptions {
        read: slocum_dbd::ReadOptions { cache_dir: Some(dbd.join("cache")), ..Default::default() },
        pitch_scale: 0.86,
        pitch_offset: -0.004,
        ..slocum_log::LogOptions::at(15.0, 54.0)
    };
    let table = slocum_log::build_log(&slocum_dbd::files_in(&dbd).unwrap(), &options).unwrap();
    let (mut log, _) = FlightLog::read(table.to_csv().as_bytes(), "comet raw", &ColumnMap::default()).unwrap();
    let published =
        FlightLog::from_path(&root().join("crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv"))
            .unwrap();
    assert_eq!(published.time_s, log.time_s, "the raw files give the published log's samples");
    log.u_adcp_m_s = published.u_adcp_m_s;
    log
}

fn vehicle() -> SlocumVehicle {
    SlocumVehicle::from_path(&root().join("params/slocum-comet.toml")).unwrap()
}

/// On the comet log the full model, which predicts the pitch from the battery and the pump,
/// fits the pitch well below gliderflight's static relation fitted on the same samples (over
/// all flown samples with |pitch| > 11 deg, and within the 10-35 m window), and its speed
/// through water matches the ADCP at least as well as the steady model's 0.0283 m/s rms.
#[test]
fn the_full_model_predicts_the_comet_pitch_better_than_the_static_relation() {
    let log = comet();
    let fit = identify_rigid(&log, "comet", &vehicle(), &RigidConfig::default(), &FaerSvd::new()).unwrap();
    let r = RigidReport::new(&fit, &log, "comet");
    let c = r.pitch_comparison.as_ref().expect("the static relation fits");
    // The static relation here is fitted independently by linear least squares on exactly the
    // samples the model is scored on.
    let threshold = 11f64.to_radians();
    let flown: Vec<usize> =
        (0..log.len()).filter(|&i| fit.flown.state[i].is_some() && log.pitch_rad[i].abs() > threshold).collect();
    assert_eq!(c.samples, flown.len());
    assert!(c.samples > 10_000, "{} samples", c.samples);
    assert!(c.model_rms_deg < 0.8 * c.static_rms_deg, "model {} vs static {} deg", c.model_rms_deg, c.static_rms_deg);
    assert!(c.window_model_rms_deg <= c.window_static_rms_deg, "{c:?}");
    let adcp = r.adcp.as_ref().expect("the log has the ADCP");
    assert!(adcp.samples > 3000 && adcp.rms_m_s <= 0.0283, "{adcp:?}");
    // Every estimate has a finite, positive corrected standard error.
    for e in &fit.estimates {
        assert!(e.std_error_corrected.is_finite() && e.std_error_corrected > 0.0, "{e:?}");
    }
    assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
}
