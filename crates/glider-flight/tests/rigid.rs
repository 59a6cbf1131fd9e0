//! The full Slocum model on the comet deployment's raw files (the log of `glider flight-log`,
//! with the ADCP speed of the published log joined by time stamp).
use glider_flight::dynamic::{AddedMass, DynamicSlocum};
use glider_flight::rigid::{RigidConfig, RigidReport, SlocumVehicle, identify_rigid};
use glider_flight::{ColumnMap, FitConfig, FlightLog, calibrate, calibrate_with};
use lsq_solver::{FaerSvd, NalgebraSvd};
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
///
/// Its C_d0 is the forced dynamic model's (flown with the same added masses, on the same
/// samples and the same dh/dt) within that fit's standard error, and both lie above the
/// steady fit's by more than two of its standard errors: the shift is the glider's inertia in
/// the density gradient, which both dynamic models have and the steady one has not
/// (docs/slocum-dynamics.md).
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
    let config = FitConfig::comet_reference();
    let v = &fit.vehicle;
    let added_mass = AddedMass { k1: v.added.axial / v.flight.mg, k2: v.added.normal / v.flight.mg };
    let forced = DynamicSlocum { added_mass, ..DynamicSlocum::default() };
    let forced = calibrate_with(&forced, &log, &config, &NalgebraSvd::new()).unwrap();
    let steady = calibrate(&log, &config, &NalgebraSvd::new()).unwrap();
    let cd0 = fit.estimates[0].value;
    assert_eq!(fit.estimates[0].param.name(), "cd0");
    assert!((cd0 - forced.params.cd0).abs() < forced.std_error[0], "full {cd0} vs forced {}", forced.params.cd0);
    assert!(cd0 - steady.params.cd0 > 2.0 * steady.std_error[0], "full {cd0} vs steady {}", steady.params.cd0);
    assert_eq!(r.steady_cd0, Some(steady.params.cd0));
}

/// A small deterministic normal generator (xorshift64* and Box-Muller).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Monte Carlo of synthetic Slocum dives: the comet log's first two underwater stretches (its
/// logged pump, battery, density and pressure, the trim start of every stretch), the pitch and
/// the speed through water of the model at known parameters plus white noise of the comet
/// fit's levels (0.29 deg, 0.027 m/s). Over 400 noisy copies the estimates of the default
/// parameters are unbiased (|mean - truth| < 1 sd) and their spread is the Cramer-Rao bound of
/// the white-noise information matrix at the truth (sd / CRB within 10 %; with 400 replicates
/// the sampling error of an sd is 3.5 %).
#[test]
fn monte_carlo_estimates_are_unbiased_and_efficient() {
    use glider_flight::rigid::{Logged, Output, Plan, fly_plain};
    let full = comet();
    // The first two stretches.
    let logged = Logged::from_log(&full, "comet", 1004.0).unwrap();
    let fitted: Vec<bool> = logged.pressure_dbar.iter().map(|d| (10.0..=35.0).contains(d)).collect();
    let plan = Plan::new(&logged, 0.5, &fitted);
    let end = plan.stretches[1].end;
    let log = FlightLog {
        time_s: full.time_s[..end].to_vec(),
        pressure_bar: full.pressure_bar[..end].to_vec(),
        pitch_rad: full.pitch_rad[..end].to_vec(),
        buoyancy_change_cc: full.buoyancy_change_cc[..end].to_vec(),
        density_kg_m3: full.density_kg_m3[..end].to_vec(),
        u_adcp_m_s: None,
        battery_position_m: full.battery_position_m.as_ref().map(|b| b[..end].to_vec()),
    };
    let logged = Logged::from_log(&log, "comet", 1004.0).unwrap();
    let plan = Plan::new(&logged, 0.5, &fitted[..end]);
    assert_eq!(plan.stretches.len(), 2);
    let mut truth = vehicle();
    (truth.cm0, truth.cm_alpha, truth.flight.cd0) = (0.0055, -1.08, 0.16);
    let clean = fly_plain(&truth, &logged, &plan).unwrap();
    let (sp, su) = (0.29f64.to_radians(), 0.027);
    let config = RigidConfig {
        outputs: vec![Output::Pitch, Output::Speed],
        noise: Some(vec![sp, su]),
        ..RigidConfig::default()
    };
    let synthetic = |seed: u64| {
        let mut g = Normal(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        let mut l = log.clone();
        let mut u = vec![None; l.len()];
        for i in 0..l.len() {
            if let Some(y) = clean.state[i] {
                l.pitch_rad[i] = y[3] + sp * g.sample();
                u[i] = Some(y[0].hypot(y[1]) + su * g.sample());
            }
        }
        l.u_adcp_m_s = Some(u);
        l
    };
    // The bound: the white-noise standard errors at the truth on noise-free data.
    let mut noiseless = log.clone();
    noiseless.u_adcp_m_s = Some((0..log.len()).map(|i| clean.state[i].map(|y| y[0].hypot(y[1]))).collect());
    for i in 0..log.len() {
        if let Some(y) = clean.state[i] {
            noiseless.pitch_rad[i] = y[3];
        }
    }
    let at_truth = identify_rigid(&noiseless, "noiseless", &truth, &config, &FaerSvd::new()).unwrap();
    let crb: Vec<f64> = at_truth.estimates.iter().map(|e| e.std_error).collect();
    let runs = 400;
    let estimates: Vec<Vec<f64>> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|w| {
                let (synthetic, truth, config) = (&synthetic, &truth, &config);
                s.spawn(move || {
                    (w..runs)
                        .step_by(2)
                        .map(|k| {
                            let l = synthetic(k as u64 + 1);
                            let f = identify_rigid(&l, "synthetic", truth, config, &FaerSvd::new()).unwrap();
                            f.estimates.iter().map(|e| e.value).collect::<Vec<f64>>()
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers.into_iter().flat_map(|w| w.join().unwrap()).collect()
    });
    for (j, e) in at_truth.estimates.iter().enumerate() {
        let values: Vec<f64> = estimates.iter().map(|x| x[j]).collect();
        let mean = values.iter().sum::<f64>() / runs as f64;
        let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (runs - 1) as f64).sqrt();
        let truth_j = truth.get(e.param);
        eprintln!(
            "{}: truth {truth_j:.6e} mean {mean:.6e} sd {sd:.3e} crb {:.3e} sd/crb {:.3}",
            e.param,
            crb[j],
            sd / crb[j]
        );
        assert!((mean - truth_j).abs() < sd, "{}: bias {:e} vs sd {sd:e}", e.param, mean - truth_j);
        assert!((sd / crb[j] - 1.0).abs() < 0.10, "{}: sd {sd:e} vs CRB {:e}", e.param, crb[j]);
    }
}
