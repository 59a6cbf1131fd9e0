//! `glider design` end to end: the schedules it writes reproduce its costs in `glider fisher`
//! and keep the constraints when re-simulated by `glider simulate`.
use std::path::PathBuf;
use std::process::{Command, Output};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glider-design-test-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// `glider simulate` of a schedule on a 0.005-s grid (10x finer than the search's monitor).
fn resimulate(schedule: &std::path::Path, duration: &str) -> serde_json::Value {
    let path = schedule.to_str().unwrap();
    json(&glider(&["simulate", "--schedule", path, "--duration", duration, "--output-interval", "0.005", "--json"]))
}

#[test]
fn written_schedules_reproduce_the_costs_and_keep_the_constraints() {
    // A reduced grid keeps the test quick; the default grid is exercised by the xtask.
    let cfg = tmp("design.toml");
    std::fs::write(
        &cfg,
        "[grid]\nstages = 3\nrates_g_per_s = [4.0, 6.0]\namplitudes_kg = [0.1, 0.2]\ndurations_s = [40.0, 60.0]\n\
         [search]\nbeam_width = 4\nrefine_iterations = 2\n[constraints]\nmax_depth_m = 40.0\n",
    )
    .unwrap();
    let (opt, conv) = (tmp("opt.csv"), tmp("conv.csv"));
    let d = json(&glider(&[
        "design",
        "--config",
        cfg.to_str().unwrap(),
        "--out-optimal",
        opt.to_str().unwrap(),
        "--out-conventional",
        conv.to_str().unwrap(),
        "--json",
    ]));
    for k in ["criterion", "optimal", "conventional", "constraints_ok", "max_abs_alpha_deg"] {
        assert!(d.get(k).is_some(), "missing {k}");
    }
    assert_eq!(d["criterion"], "a_optimal");
    assert_eq!(d["constraints_ok"], true);
    for (which, path) in [("optimal", &opt), ("conventional", &conv)] {
        let duration = d[which]["duration"].as_f64().unwrap().to_string();
        let f = json(&glider(&["fisher", "--schedule", path.to_str().unwrap(), "--duration", &duration, "--json"]));
        let (a, b) = (f["criteria"]["a_optimal"].as_f64().unwrap(), d[which]["cost"].as_f64().unwrap());
        // Same integrator, tolerances, samples and noise: equal up to the last bits.
        assert!((a - b).abs() <= 1e-10 * b, "{which}: fisher {a} vs design {b}");
    }
    assert!(d["optimal"]["cost"].as_f64().unwrap() < d["conventional"]["cost"].as_f64().unwrap());
    // Re-simulated on a grid 10x finer than the search's monitor, the constraints hold.
    let duration = d["optimal"]["duration"].as_f64().unwrap().to_string();
    let s = resimulate(&opt, &duration);
    assert!(s["max_abs_alpha_deg"].as_f64().unwrap() < 20.0);
    assert!(s["depth_range"][1].as_f64().unwrap() <= 40.0);
}

#[test]
fn bad_design_config_names_the_key() {
    let cfg = tmp("bad.toml");
    std::fs::write(&cfg, "[search]\nbeam_width = 0\n").unwrap();
    let o = glider(&["design", "--config", cfg.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("bad.toml") && e.contains("search.beam_width"), "{e}");
}

/// The default problem (the physical one) on the report glider: the A-cost of the written
/// schedule, re-evaluated by `glider fisher`, is at most 5.0e-3 (a random search refined by
/// Powell's method found 5.279e-3 on the same problem); every stage is within its bounds, a
/// command saturates at 0 or capacity, and |alpha| < 20 deg on a 0.005-s re-simulation.
#[test]
fn default_design_beats_the_random_search_and_keeps_its_bounds() {
    let opt = tmp("default-opt.csv");
    let d = json(&glider(&[
        "design",
        "--params",
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../params/report-glider.toml"),
        "--out-optimal",
        opt.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(d["constraints_ok"], true);
    let duration = d["optimal"]["duration"].as_f64().unwrap().to_string();
    let f = json(&glider(&["fisher", "--schedule", opt.to_str().unwrap(), "--duration", &duration, "--json"]));
    let cost = f["criteria"]["a_optimal"].as_f64().unwrap();
    assert!(cost <= 5.0e-3, "A-cost {cost}");
    assert!((cost - d["optimal"]["cost"].as_f64().unwrap()).abs() <= 1e-10 * cost);
    // Bounds: stage times 40-60 s, rates 3-6 g/s, commands within trim +- 0.5 kg and [0, 1] kg
    // (trim 0.760028, 0.310761 kg).
    let stages = d["stages"].as_array().unwrap();
    assert_eq!(stages.len(), 4);
    let mut saturated = false;
    for s in stages {
        let (t, r) = (s["duration_s"].as_f64().unwrap(), s["rate_g_per_s"].as_f64().unwrap());
        let (fc, ac) = (s["fore_cmd_kg"].as_f64().unwrap(), s["aft_cmd_kg"].as_f64().unwrap());
        assert!((40.0 - 1e-9..=60.0 + 1e-9).contains(&t) && (3.0 - 1e-9..=6.0 + 1e-9).contains(&r), "{s}");
        assert!((0.260028 - 1e-6..=1.0).contains(&fc) && (0.0..=0.810761 + 1e-6).contains(&ac), "{s}");
        saturated |= fc == 1.0 || ac == 0.0;
    }
    assert!(saturated, "no command at 0 or capacity: {stages:?}");
    let s = resimulate(&opt, &duration);
    assert!(s["max_abs_alpha_deg"].as_f64().unwrap() < 20.0, "{}", s["max_abs_alpha_deg"]);
}

/// Sequential design (docs/design.md): design at the guess, fly the design (the truth,
/// simulated with the report's noise), identify from the guess, redesign at the estimate. The
/// estimate is closer to the truth than the guess for every coefficient the guess got wrong,
/// and `glider fisher` at the estimate reproduces the redesign's cost.
#[test]
fn sequential_design_runs_end_to_end() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let (truth, guess) = (format!("{root}/params/report-glider.toml"), format!("{root}/examples/guess-glider.toml"));
    let cfg = tmp("seq.toml");
    std::fs::write(&cfg, "[grid]\nstages = 3\n[search]\nbeam_width = 4\nrefine_iterations = 4\npolish_sweeps = 4\n")
        .unwrap();
    let (opt1, meas, fit, opt2) = (tmp("seq-opt1.csv"), tmp("seq-meas.csv"), tmp("seq-fit.toml"), tmp("seq-opt2.csv"));
    let p = |x: &PathBuf| x.to_str().unwrap().to_string();
    let d1 = json(&glider(&["design", "--params", &guess, "--config", &p(&cfg), "--out-optimal", &p(&opt1), "--json"]));
    let duration = d1["optimal"]["duration"].as_f64().unwrap().to_string();
    let sim = glider(&[
        "simulate",
        "--params",
        &truth,
        "--schedule",
        &p(&opt1),
        "--duration",
        &duration,
        "--output-interval",
        "1",
        "--noise",
        "1e-3,5e-3,5e-3",
        "--seed",
        "7",
        "--out",
        &p(&meas),
    ]);
    assert!(sim.status.success(), "{}", String::from_utf8_lossy(&sim.stderr));
    let id = json(&glider(&[
        "identify",
        "--params",
        &guess,
        "--schedule",
        &p(&opt1),
        "--data",
        &p(&meas),
        "--method",
        "output-error",
        "--out-params",
        &p(&fit),
        "--json",
    ]));
    let list = |k: &str| -> Vec<f64> { id[k].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect() };
    let (est, se) = (list("estimate"), list("std_error"));
    let (t, g) = ([0.0, 132.5, 2.15, 25.0, 0.0, -100.0], [0.0, 110.0, 2.6, 35.0, 0.0, -80.0]);
    for i in 0..6 {
        // Within 4 standard errors of the truth (one seeded experiment), and closer than the guess.
        assert!((est[i] - t[i]).abs() < 4.0 * se[i], "coefficient {i}: {} +- {} (truth {})", est[i], se[i], t[i]);
        if g[i] != t[i] {
            assert!((est[i] - t[i]).abs() < (g[i] - t[i]).abs(), "coefficient {i}: {} (guess {})", est[i], g[i]);
        }
    }
    // The fitted file carries the colored-residual standard errors beside the estimates, and
    // serves as the prior of a robust redesign (its values as means, its errors as sds).
    let se_c = list("std_error_corrected");
    let written = std::fs::read_to_string(&fit).unwrap();
    let section: Vec<(String, f64)> = written
        .lines()
        .skip_while(|l| l.trim() != "[std_error]")
        .skip(1)
        .take_while(|l| !l.trim_start().starts_with('['))
        .filter_map(|l| l.split_once('=').map(|(k, v)| (k.trim().to_string(), v.trim().parse().unwrap())))
        .collect();
    let names = ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m"];
    let of = |n: &str| section.iter().find(|(k, _)| k == n).map(|e| e.1);
    for (i, n) in names.iter().enumerate() {
        assert_eq!(of(n), Some(se_c[i]), "{n}: {written}");
    }
    let robust = json(&glider(&[
        "design",
        "--params",
        &p(&fit),
        "--config",
        &p(&cfg),
        "--prior",
        &p(&fit),
        "--prior-samples",
        "3",
        "--json",
    ]));
    let prior = robust["robust"]["prior"].as_array().unwrap();
    assert_eq!(prior.len(), 6);
    for (i, n) in names.iter().enumerate() {
        let e = prior.iter().find(|e| e["parameter"] == *n).unwrap();
        assert_eq!(e["mean"].as_f64(), Some(est[i]), "{e}");
        assert_eq!(e["sd"].as_f64(), Some(se_c[i]), "{e}");
    }
    let d2 =
        json(&glider(&["design", "--params", &p(&fit), "--config", &p(&cfg), "--out-optimal", &p(&opt2), "--json"]));
    let duration = d2["optimal"]["duration"].as_f64().unwrap().to_string();
    let f =
        json(&glider(&["fisher", "--params", &p(&fit), "--schedule", &p(&opt2), "--duration", &duration, "--json"]));
    let (a, b) = (f["criteria"]["a_optimal"].as_f64().unwrap(), d2["optimal"]["cost"].as_f64().unwrap());
    assert!((a - b).abs() <= 1e-10 * b, "fisher {a} vs design {b}");
    assert_ne!(d1["optimal"]["schedule"], d2["optimal"]["schedule"], "the redesign uses the estimate");
}

/// `--prior`: the JSON reports the mean, worst and nominal costs of the robust and of the
/// nominal design; `--out-optimal` is the robust design, whose nominal cost `glider fisher`
/// reproduces; a prior naming no coefficient is refused with the file's name.
#[test]
fn robust_design_reports_both_designs_over_the_prior() {
    let cfg = tmp("robust.toml");
    std::fs::write(&cfg, "[grid]\nstages = 2\n[search]\nrefine_iterations = 3\npolish_sweeps = 2\n").unwrap();
    let prior = tmp("prior.toml");
    std::fs::write(&prior, "relative_sd = 0.2\n").unwrap();
    let opt = tmp("robust-opt.csv");
    let p = |x: &PathBuf| x.to_str().unwrap().to_string();
    let d = json(&glider(&[
        "design",
        "--config",
        &p(&cfg),
        "--prior",
        &p(&prior),
        "--prior-samples",
        "10",
        "--seed",
        "3",
        "--out-optimal",
        &p(&opt),
        "--json",
    ]));
    let r = &d["robust"];
    assert_eq!((r["samples"].as_u64(), r["seed"].as_u64()), (Some(10), Some(3)));
    for which in ["robust_design", "nominal_design"] {
        let c = |k: &str| r[which][k].as_f64().unwrap();
        assert!(c("worst") >= c("mean") && c("mean") > 0.0 && c("nominal") > 0.0, "{which}: {}", r[which]);
    }
    let duration = d["optimal"]["duration"].as_f64().unwrap().to_string();
    let f = json(&glider(&["fisher", "--schedule", &p(&opt), "--duration", &duration, "--json"]));
    let a = f["criteria"]["a_optimal"].as_f64().unwrap();
    let b = r["robust_design"]["nominal"].as_f64().unwrap();
    assert!((a - b).abs() <= 1e-10 * b, "fisher {a} vs robust design's nominal cost {b}");
    std::fs::write(&prior, "").unwrap();
    let o = glider(&["design", "--config", &p(&cfg), "--prior", &p(&prior)]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("prior.toml") && e.contains("names no coefficient"), "{e}");
    // More samples than a design can use: one line naming the flag, before any work.
    std::fs::write(&prior, "relative_sd = 0.2\n").unwrap();
    for (flag, n) in [("--prior-samples", "10000001"), ("--prior-search-samples", "20000")] {
        let o = glider(&["design", "--config", &p(&cfg), "--prior", &p(&prior), flag, n]);
        assert!(!o.status.success());
        assert_eq!(String::from_utf8_lossy(&o.stderr), format!("error: {flag} {n}: at most 10000\n"));
    }
}
