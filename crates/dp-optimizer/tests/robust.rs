//! Robust design on the report glider with a prior of 20 % standard deviation on each K.
use dp_optimizer::{DesignConfig, Observation, Prior, RobustOptions, design_robust, evaluate_schedule};
use glider_model::{Parameter, VehicleFile};

fn prior(file: &VehicleFile) -> Prior {
    let six = [Parameter::KL0, Parameter::KL, Parameter::KD0, Parameter::KD, Parameter::KM0, Parameter::KM];
    Prior::from_toml_str("relative_sd = 0.2\n", "prior.toml", file, &six).unwrap()
}

/// With 100 samples (seed 1), the robust design's worst sample is better than the nominal
/// design's worst sample, and so is its mean; the costs at the prior mean are reported (the
/// nominal design's is the plain design's cost). The sample statistics are recomputed here from
/// the prior's samples with `evaluate_schedule`.
#[test]
fn robust_design_has_a_better_worst_sample_than_the_nominal_design() {
    let file = VehicleFile::report();
    let cfg = DesignConfig::default();
    let p = prior(&file);
    assert_eq!(p.entries.len(), 6);
    assert!((p.entries.iter().find(|e| e.parameter == Parameter::KL).unwrap().sd - 26.5).abs() < 1e-12);
    let opts = RobustOptions { samples: 100, search_samples: 0, seed: 1 };
    let r = design_robust(&file, &cfg, &Observation::default(), &p, &opts, &|_, _| {}).unwrap();
    assert!(r.robust.constraints_ok && r.nominal.constraints_ok);
    let (rc, nc) = (r.robust_costs, r.nominal_costs);
    assert!(rc.worst < nc.worst, "robust worst {} vs nominal worst {}", rc.worst, nc.worst);
    assert!(rc.mean < nc.mean, "robust mean {} vs nominal mean {}", rc.mean, nc.mean);
    assert_eq!((rc.nominal, nc.nominal), (r.robust.cost, r.nominal.cost));
    // The statistics from the samples themselves.
    let samples = p.samples(&file, 100, 1);
    let costs: Vec<f64> = samples
        .iter()
        .map(|f| evaluate_schedule(f, &cfg, &r.nominal.schedule, r.nominal.duration).unwrap().cost)
        .collect();
    let worst = costs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = costs.iter().sum::<f64>() / 100.0;
    assert!((worst - nc.worst).abs() <= 1e-12 * worst && (mean - nc.mean).abs() <= 1e-12 * mean);
}

/// More samples than a design can use are refused before any is drawn (10,000,001 used to
/// allocate 8 GB and abort).
#[test]
fn too_many_prior_samples_are_refused_at_once() {
    let file = VehicleFile::report();
    let p = prior(&file);
    for (samples, search_samples, field) in [(10_000_001, 0, "samples"), (100, 10_000_001, "search_samples")] {
        let opts = RobustOptions { samples, search_samples, seed: 1 };
        let e = design_robust(&file, &DesignConfig::default(), &Observation::default(), &p, &opts, &|_, _| {})
            .unwrap_err()
            .to_string();
        assert!(e.contains(field) && e.contains("10000001") && e.contains("at most 10000"), "{e}");
    }
}

/// Prior files: relative_sd fills in the estimated coefficients, a table sets one, a bad key
/// or a negative sd is named.
#[test]
fn prior_files_are_read_and_checked() {
    let file = VehicleFile::report();
    let p = Prior::from_toml_str("[k_d]\nmean = 30.0\nsd = 3.0\n", "p.toml", &file, &[Parameter::KD]).unwrap();
    assert_eq!(p.entries.len(), 1);
    assert_eq!((p.entries[0].mean, p.entries[0].sd), (30.0, 3.0));
    let e = Prior::from_toml_str("[k_x]\nsd = 1.0\n", "p.toml", &file, &[]).unwrap_err().to_string();
    assert!(e.starts_with("p.toml: k_x"), "{e}");
    let e = Prior::from_toml_str("[k_l]\nsd = -1.0\n", "p.toml", &file, &[]).unwrap_err().to_string();
    assert!(e.starts_with("p.toml: k_l") && e.contains("non-negative"), "{e}");
    let e = Prior::from_toml_str("[k_l]\nmean = 1.0\n", "p.toml", &file, &[]).unwrap_err().to_string();
    assert!(e.contains("k_l.sd"), "{e}");
    // From an identification: the initial-state unknowns are skipped.
    let names = ["k_l".to_string(), "theta_0".to_string()];
    let p = Prior::from_estimates(&names, &[130.0, 0.1], &[2.0, 0.01], "fit.json").unwrap();
    assert_eq!(p.entries.len(), 1);
    // The cubature points: 2 per uncertain coefficient, at +- sqrt(d) sd.
    let pts = p.cubature(&file);
    assert_eq!(pts.len(), 2);
    assert_eq!((pts[0].hydrodynamics.k_l, pts[1].hydrodynamics.k_l), (132.0, 128.0));
}

/// Reliability round 2, item 2: `[k_l] mean = 1e308, sd = 1` (and `mean = 1e5`, which never
/// returned) is refused before any sample is drawn, with the bound and its reason.
#[test]
fn prior_means_and_sds_beyond_the_coefficient_range_are_refused() {
    let file = VehicleFile::report();
    for (text, value) in [
        ("[k_l]\nmean = 1e308\nsd = 1\n", "mean 1e308, sd 1"),
        ("[k_l]\nmean = 1e5\nsd = 1\n", "mean 100000, sd 1"),
        ("[k_m]\nmean = -100\nsd = 2500\n", "mean -100, sd 2500"),
    ] {
        let e = Prior::from_toml_str(text, "p.toml", &file, &[]).unwrap_err().to_string();
        let field = if text.contains("k_m") { "k_m" } else { "k_l" };
        assert_eq!(
            e,
            format!(
                "p.toml: {field} = {value}: |mean| + 4 sd must be at most 1e4: beyond it the equations are so stiff \
                 that every sample's run takes the whole step budget"
            )
        );
    }
    let p = Prior::from_toml_str("[k_l]\nmean = 9000\nsd = 250\n", "p.toml", &file, &[]).unwrap();
    assert_eq!(p.entries[0].mean + 4.0 * p.entries[0].sd, dp_optimizer::MAX_PRIOR_COEFFICIENT);
}
