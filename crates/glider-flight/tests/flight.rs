//! The steady-state flight-model calibration: the published comet reference fit, recovery of
//! known parameters from a synthetic log made by the model itself, and bad logs.
use glider_flight::model::steady_flight;
use glider_flight::profiles::{ProfileKind, ProfileRule, detect_profiles, yo_segments};
use glider_flight::{
    FitConfig, FlightError, FlightInput, FlightLog, FlightParam, FlightParams, LogError, calibrate, calibrate_segments,
};
use lsq_solver::{FaerSvd, NalgebraSvd};
use std::path::PathBuf;

fn comet() -> FlightLog {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/comet-2016-174/comet-2016-174.csv");
    FlightLog::from_path(&path).expect("the shipped comet log reads")
}

/// The published gliderflight fit of the comet log (shared README, "A published reference
/// fit"): C_d0 = 0.14962, m_g = 70.103 kg, rms 0.039 m/s, ADCP rms 0.028 m/s.
#[test]
fn comet_reference_fit_agrees_with_gliderflight() {
    let log = comet();
    assert_eq!(log.len(), 13_140);
    let fit = calibrate(&log, &FitConfig::comet_reference(), &NalgebraSvd::new()).expect("fit converges");
    let (cd0, mg) = (fit.params.cd0, fit.params.mg);
    // Tolerances: the published numbers' rounding (5e-6 on C_d0, 5e-4 kg on m_g, 5e-4 m/s on
    // the rms values) plus gliderflight's Nelder-Mead tolerance (xtol 1e-4 on the scaled
    // parameters C_d0/0.15 and m_g/70, i.e. 1.5e-5 and 7e-3 kg); its tabulated angle of attack
    // (100 pitches, linear interpolation) stays well inside them.
    assert!((cd0 - 0.14962).abs() <= 5e-6 + 1.5e-5, "C_d0 = {cd0}");
    assert!((mg - 70.103).abs() <= 5e-4 + 7e-3, "m_g = {mg}");
    assert!((fit.rms_vertical_speed - 0.039).abs() <= 5e-4, "rms = {}", fit.rms_vertical_speed);
    assert_eq!(fit.samples_without_flight, 0);
    // The ADCP is an independent reference: the published 0.028 m/s rms.
    let adcp = fit.adcp.expect("the comet log has ADCP speeds");
    assert!((adcp.rms - 0.028).abs() <= 5e-4, "ADCP rms = {}", adcp.rms);
    assert!(adcp.samples > 1000 && adcp.bias.abs() < adcp.rms);
    // Two backends behind the same trait give the same fit (to the LM tolerance).
    let faer = calibrate(&log, &FitConfig::comet_reference(), &FaerSvd::new()).expect("fit converges");
    assert!((faer.params.cd0 - cd0).abs() < 1e-8 && (faer.params.mg - mg).abs() < 1e-6);
    // Standard errors are positive and small against the values; C_d0 and m_g are separable.
    assert!(fit.std_error.iter().zip(&fit.values).all(|(s, v)| *s > 0.0 && *s < 0.01 * v.abs()));
    assert!(fit.unidentifiable_pairs.is_empty());
}

#[test]
fn mass_and_volume_trade_off_on_the_comet_log() {
    let mut cfg = FitConfig::comet_reference();
    cfg.fit = vec![FlightParam::Cd0, FlightParam::Mg, FlightParam::Vg];
    let fit = calibrate(&comet(), &cfg, &NalgebraSvd::new()).expect("still full rank");
    let pair = fit.unidentifiable_pairs.iter().find(|(a, b, _)| (*a, *b) == (FlightParam::Mg, FlightParam::Vg));
    assert!(pair.is_some(), "{:?}", fit.correlation);
    assert!(fit.identifiability_notes()[0].contains("mg and vg cannot be separately identified"));
}

/// A tiny deterministic Gaussian generator (splitmix64 + Box-Muller), portable across platforms.
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (1.0 - self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// A synthetic log from the model itself: legs between 3 and 45 m at different pitches and
/// pump settings, density rising with depth, dz/dt = -w(z) integrated over each 1-s sample step
/// by RK4 (so that central differences of the pressure reproduce w to O(dt^2 z''')), pressure
/// noise.
fn synthetic(truth: &FlightParams, rho0: f64, noise_bar: f64, density_gradient: f64) -> String {
    synthetic_yos(|_| *truth, rho0, noise_bar, density_gradient)
}

/// As [`synthetic`], with the constants `truth(k)` on the k-th dive and the climb after it.
fn synthetic_yos(truth: impl Fn(usize) -> FlightParams, rho0: f64, noise_bar: f64, density_gradient: f64) -> String {
    let mut csv = String::from("time_s,extra,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,u_adcp_m_s\n");
    let mut rng = Noise(7);
    let (mut t, mut depth) = (1.0e9, 3.0);
    let legs = [(-0.45, -230.0), (0.42, 220.0), (-0.35, -150.0), (0.5, 240.0), (-0.55, -200.0), (0.38, 180.0)];
    for k in 0..4 {
        for (leg, (pitch, cc)) in legs.into_iter().enumerate() {
            let truth = &truth((6 * k + leg) / 2);
            let down = pitch < 0.0;
            for _ in 0..10_000 {
                let rho = 1004.0 + density_gradient * depth;
                let x = FlightInput { pitch, rho, pressure_pa: depth * rho0 * 9.81, dv_m3: cc * 1e-6 };
                let bar = depth * rho0 * 9.81 / 1e5 + noise_bar * rng.gauss();
                let flight = steady_flight(truth, &x);
                // An ADCP speed on dives only (as on comet), with 5 mm/s noise when noisy.
                let u =
                    if down { format!("{:.10}", flight.speed + 25.0 * noise_bar * rng.gauss()) } else { String::new() };
                csv += &format!("{t},{k},{bar:.10},{pitch},{cc},{rho},{u}\n");
                let w = flight.w;
                depth = rk4_depth_step(truth, rho0, pitch, cc, density_gradient, depth);
                t += 1.0;
                assert!(w != 0.0, "synthetic leg {pitch} {cc} does not fly at {depth} m");
                if (down && depth > 45.0) || (!down && depth < 3.0) {
                    break;
                }
            }
        }
    }
    csv
}

/// One RK4 step of 1 s of dz/dt = -w(z) (w depends on z through the density and pressure).
fn rk4_depth_step(truth: &FlightParams, rho0: f64, pitch: f64, cc: f64, gradient: f64, z: f64) -> f64 {
    let f = |z: f64| {
        let rho = 1004.0 + gradient * z;
        -steady_flight(truth, &FlightInput { pitch, rho, pressure_pa: z * rho0 * 9.81, dv_m3: cc * 1e-6 }).w
    };
    let k1 = f(z);
    let k2 = f(z + 0.5 * k1);
    let k3 = f(z + 0.5 * k2);
    let k4 = f(z + k3);
    z + (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
}

fn truth() -> FlightParams {
    // V_g makes the glider neutral at mid-depth for a density gradient of 0.05 kg/m^3/m.
    FlightParams { cd0: 0.21, mg: 65.4, vg: 65.4 / 1005.2, ..FlightParams::default() }
}

#[test]
fn fit_recovers_known_parameters_from_a_synthetic_log() {
    let truth = truth();
    let log = FlightLog::from_csv_str(&synthetic(&truth, 1025.0, 2e-4, 0.05), "synthetic.csv").expect("reads");
    let mut cfg = FitConfig::comet_reference();
    cfg.rho0 = 1025.0;
    cfg.min_depth = 5.0;
    cfg.max_depth = 40.0;
    cfg.initial = FlightParams { vg: truth.vg, ..FlightParams::default() };
    let fit = calibrate(&log, &cfg, &NalgebraSvd::new()).expect("fit converges");
    // Errors: pressure noise 2 mbar -> ~1.4 mm/s on dh/dt (central differences over 2 s), plus
    // the O(dt^2 w'') depth-integration error; the fit must land within 4 standard errors and
    // within 0.5 % of the truth.
    for ((q, v), se) in fit.names.iter().zip(&fit.values).zip(&fit.std_error) {
        let want = truth.get(*q);
        assert!((v - want).abs() < 4.0 * se + 1e-9 && (v / want - 1.0).abs() < 5e-3, "{q}: {v} vs {want} (se {se})");
    }
    assert!(fit.rms_vertical_speed < 3e-3, "{}", fit.rms_vertical_speed);
    // Noise-free: the only error left is the RK4 integration and the central differences.
    let clean = FlightLog::from_csv_str(&synthetic(&truth, 1025.0, 0.0, 0.05), "clean.csv").expect("reads");
    let fit = calibrate(&clean, &cfg, &NalgebraSvd::new()).expect("fit converges");
    for (q, v) in fit.names.iter().zip(&fit.values) {
        assert!((v / truth.get(*q) - 1.0).abs() < 1e-6, "{q}: {v}");
    }
}

#[test]
fn hull_lift_needs_the_speed_through_water() {
    // From dh/dt alone a_h is nearly unidentifiable: w peaks in a_h (here near 3.3), so a_h
    // and its mirror image on the other side of the peak give almost the same w. The measured
    // speed through water (weight 1 per sample) pins it down, as in gliderflight.
    let truth = truth();
    let log = FlightLog::from_csv_str(&synthetic(&truth, 1025.0, 2e-4, 0.05), "synthetic.csv").expect("reads");
    let mut cfg = FitConfig::comet_reference();
    cfg.rho0 = 1025.0;
    (cfg.min_depth, cfg.max_depth) = (5.0, 40.0);
    // Start 0.4 kg off in mass (a ballasting sheet gives m_g to ~0.1 kg), 30 % off in C_d0.
    cfg.initial = FlightParams { vg: truth.vg, ah: 3.0, mg: 65.0, ..FlightParams::default() };
    cfg.fit = vec![FlightParam::Cd0, FlightParam::Mg, FlightParam::Ah];
    cfg.adcp_weight = Some(1.0);
    let fit = calibrate(&log, &cfg, &NalgebraSvd::new()).expect("fit converges");
    for ((q, v), se) in fit.names.iter().zip(&fit.values).zip(&fit.std_error) {
        let want = truth.get(*q);
        // 4 standard errors, and a_h to 5 % (its standard error is ~1 %).
        assert!((v - want).abs() < 4.0 * se && (v / want - 1.0).abs() < 5e-2, "{q}: {v} vs {want} (se {se})");
    }
    let adcp = fit.adcp.expect("ADCP present");
    assert!(adcp.rms < 0.01 && adcp.samples > 1000, "{adcp:?}");
}

#[test]
fn exactly_collinear_mass_and_volume_are_an_error_naming_both() {
    // Constant density and no compressibility: w depends on rho V_g - m_g only.
    let mut truth = truth();
    truth.epsilon = 0.0;
    let log = FlightLog::from_csv_str(&synthetic(&truth, 1025.0, 0.0, 0.0), "flat.csv").expect("reads");
    let mut cfg = FitConfig::comet_reference();
    cfg.rho0 = 1025.0;
    cfg.initial = truth;
    cfg.fit = vec![FlightParam::Cd0, FlightParam::Mg, FlightParam::Vg];
    match calibrate(&log, &cfg, &NalgebraSvd::new()) {
        Err(FlightError::NotIdentifiable { involved, .. }) => {
            assert!(involved.contains(&"mg".to_string()) && involved.contains(&"vg".to_string()), "{involved:?}");
        }
        other => panic!("expected NotIdentifiable, got {other:?}"),
    }
}

const HEADER: &str = "time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kg_m3,u_adcp_m_s\n";

#[test]
fn bad_logs_are_clear_errors() {
    let e =
        FlightLog::from_csv_str("time_s,pressure_bar,pitch_rad,density_kg_m3\n1,2,0.1,1000\n", "a.csv").unwrap_err();
    assert!(matches!(&e, LogError::MissingColumn { column, .. } if column == "buoyancy_change_cc"), "{e}");
    assert!(e.to_string().contains("a.csv") && e.to_string().contains("buoyancy_change_cc"));

    let text = format!("{HEADER}1,0.1,-0.4,-200,1005,\n2,0.2,abc,-200,1005,\n3,0.3,-0.4,-200,1005,\n");
    let e = FlightLog::from_csv_str(&text, "c.csv").unwrap_err().to_string();
    assert!(e.contains("c.csv: line 3, column `pitch_rad`: `abc`"), "{e}");

    let text = format!("{HEADER}1,0.1,-0.4,-200,1005,\n2,0.2,-0.4,-200,-3,\n3,0.3,-0.4,-200,1005,\n");
    let e = FlightLog::from_csv_str(&text, "d.csv").unwrap_err().to_string();
    assert!(e.contains("line 3, column `density_kg_m3`") && e.contains("500..=2000 kg/m^3"), "{e}");

    // A window with no samples: the comet log never goes below 45 m.
    let mut cfg = FitConfig::comet_reference();
    (cfg.min_depth, cfg.max_depth) = (60.0, 80.0);
    let e = calibrate(&comet(), &cfg, &NalgebraSvd::new()).unwrap_err();
    assert!(matches!(e, FlightError::EmptyWindow { samples: 0, .. }), "{e}");
    assert!(e.to_string().contains("60..80 m"), "{e}");

    cfg = FitConfig::comet_reference();
    cfg.fit.push(FlightParam::S);
    assert!(matches!(calibrate(&comet(), &cfg, &NalgebraSvd::new()), Err(FlightError::NotFittable { name: "s" })));
}

/// The volume of each yo (a dive and its climb) recovered with C_d0 shared: the truth changes
/// by +-8 cm^3 from yo to yo (as a glider's volume drifts with temperature and trapped air).
#[test]
fn per_yo_volumes_are_recovered_with_a_shared_drag() {
    let base = truth();
    let truth_of = |k: usize| FlightParams { vg: base.vg + 8e-6 * ((k % 3) as f64 - 1.0), ..base };
    let mut cfg = FitConfig::comet_reference();
    cfg.rho0 = 1025.0;
    (cfg.min_depth, cfg.max_depth) = (5.0, 40.0);
    cfg.fit = vec![FlightParam::Cd0];
    cfg.initial = FlightParams { vg: base.vg, mg: base.mg, ..FlightParams::default() };
    for noise in [0.0, 2e-4] {
        let log = FlightLog::from_csv_str(&synthetic_yos(truth_of, 1025.0, noise, 0.05), "yos.csv").expect("reads");
        let profiles = detect_profiles(&log, &ProfileRule::default());
        assert_eq!(profiles.len(), 24, "4 cycles of 3 dives and 3 climbs");
        let segments = yo_segments(&profiles);
        assert_eq!(segments.len(), 12);
        let fit = calibrate_segments(&log, &cfg, FlightParam::Vg, &segments, &NalgebraSvd::new()).expect("fits");
        let (q, est) = fit.per_segment.as_ref().expect("per-segment estimates");
        assert_eq!((*q, est.len()), (FlightParam::Vg, 12));
        for (k, e) in est.iter().enumerate() {
            let want = truth_of(k).vg;
            // Noise-free: RK4 and central differences only (1e-7 relative is 7 mm^3); noisy:
            // within 4 standard errors.
            let tol = if noise == 0.0 { 1e-7 * want } else { 4.0 * e.std_error };
            assert!((e.value - want).abs() < tol, "{}: {} vs {want} (se {:e})", e.label, e.value, e.std_error);
        }
        let cd0 = fit.values[0];
        let tol = if noise == 0.0 { 1e-6 * base.cd0 } else { 4.0 * fit.std_error[0] };
        assert!((cd0 - base.cd0).abs() < tol, "cd0 {cd0}");
        assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
    }
}

#[test]
fn comet_has_18_dives_and_the_per_dive_fit_runs_on_all() {
    let log = comet();
    let profiles = detect_profiles(&log, &ProfileRule::default());
    let dives = profiles.iter().filter(|p| p.kind == ProfileKind::Dive).count();
    let climbs = profiles.len() - dives;
    assert_eq!((dives, climbs), (18, 18), "{profiles:?}");
    let segments = yo_segments(&profiles);
    assert_eq!(segments.len(), 18);
    // m_g fixed at 70 kg (V_g and m_g trade off), C_d0 shared, V_g per dive.
    let mut cfg = FitConfig::comet_reference();
    cfg.fit = vec![FlightParam::Cd0];
    let fit = calibrate_segments(&log, &cfg, FlightParam::Vg, &segments, &NalgebraSvd::new()).expect("per-dive fit");
    let (_, est) = fit.per_segment.as_ref().unwrap();
    assert_eq!(est.len(), 18);
    // Every dive is determined from over 300 samples, to about 7 cm^3 (the volume of 69.6 l
    // stays within that along the 4 hours, so the per-dive values agree within their errors).
    assert!(est.iter().all(|e| e.std_error > 0.0 && e.std_error < 1e-5 && e.samples > 300), "{est:?}");
    assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
    // A second method: the single fit of (C_d0, V_g) is the special case of one segment; the
    // per-dive fit nests it, so its misfit is not larger, and its C_d0 and mean V_g are close.
    cfg.fit = vec![FlightParam::Cd0, FlightParam::Vg];
    let single = calibrate(&log, &cfg, &NalgebraSvd::new()).unwrap();
    assert!(
        fit.rms_vertical_speed <= single.rms_vertical_speed,
        "{} vs {}",
        fit.rms_vertical_speed,
        single.rms_vertical_speed
    );
    let spread = est.iter().map(|e| (e.value - fit.params.vg).abs()).fold(0.0, f64::max);
    assert!((fit.params.vg - single.values[1]).abs() < spread, "{} vs {}", fit.params.vg, single.values[1]);
    assert!((fit.values[0] / single.values[0] - 1.0).abs() < 0.05, "{} vs {}", fit.values[0], single.values[0]);
}

fn level_log(depth_of: impl Fn(usize) -> f64, pitch: f64, cc: f64) -> FlightLog {
    let mut csv = String::from(HEADER);
    for i in 0..600 {
        csv += &format!("{i},{},{pitch},{cc},1005,\n", depth_of(i) / 10.0);
    }
    FlightLog::from_csv_str(&csv, "level.csv").expect("reads")
}

#[test]
fn a_log_at_constant_depth_is_refused() {
    let log = level_log(|_| 20.0, -0.4, -200.0);
    let e = calibrate(&log, &FitConfig::comet_reference(), &NalgebraSvd::new()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "no vertical motion in the depth window: none of its 600 samples dives or climbs faster than 0.02 m/s \
         (rms dh/dt 0.0000 m/s); the flight parameters cannot be determined from this log"
    );
}

#[test]
fn a_log_of_dives_only_warns() {
    // Dives at one pump setting and pitch, made by the model: C_d0 and m_g trade off.
    let p = truth();
    let x = |depth: f64| FlightInput { pitch: -0.45, rho: 1005.0, pressure_pa: depth * 1004.0 * 9.81, dv_m3: -200e-6 };
    let mut csv = String::from(HEADER);
    let mut depth = 3.0;
    for i in 0..400 {
        csv += &format!("{i},{},-0.45,-200,1005,\n", depth * 1004.0 * 9.81 / 1e5);
        depth -= steady_flight(&p, &x(depth)).w;
    }
    let log = FlightLog::from_csv_str(&csv, "dives.csv").unwrap();
    let mut cfg = FitConfig::comet_reference();
    cfg.initial = FlightParams { vg: p.vg, ..FlightParams::default() };
    match calibrate(&log, &cfg, &NalgebraSvd::new()) {
        Ok(fit) => {
            assert_eq!(fit.dives_and_climbs.1, 0);
            assert!(
                fit.warnings.iter().any(|w| w.starts_with("the depth window has no climbs (only dives)")),
                "{:?}",
                fit.warnings
            );
        }
        Err(e) => assert!(matches!(e, FlightError::NotIdentifiable { .. }), "{e}"),
    }
}

/// Reliability round 2, item 4: the comet log with its times scaled by 1e-9 (a unit error)
/// gave C_d0 = 1.2e-19 without a word; its median |dh/dt| of millions of m/s is an error.
#[test]
fn a_log_in_the_wrong_units_is_refused() {
    let mut log = comet();
    for t in &mut log.time_s {
        *t *= 1e-9;
    }
    let e = calibrate(&log, &FitConfig::comet_reference(), &NalgebraSvd::new()).unwrap_err();
    assert!(matches!(e, FlightError::ImplausibleSpeed { median } if median > 1e6), "{e:?}");
    let text = e.to_string();
    assert!(text.starts_with("the median |dh/dt| over the depth window is "), "{text}");
    assert!(
        text.ends_with(
            " m/s, beyond any glider's (at most 2 m/s; they fly at 0.05-0.3 m/s): are time_s in seconds and pressure_bar in bar?"
        ),
        "{text}"
    );
    // The log as it is flies at a median of about 0.1 m/s.
    assert!(calibrate(&comet(), &FitConfig::comet_reference(), &NalgebraSvd::new()).is_ok());
}
