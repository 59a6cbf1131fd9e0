//! The search against exhaustive enumeration on a small grid, thread independence, the
//! refinement, and the constraints.
use dp_optimizer::{Decision, DesignConfig, DesignError, design, evaluate_schedule, legal_decisions, schedule_of};
use glider_model::VehicleFile;
use glider_model::steady::{steady_glide, twin_fills};
use glider_model::{GlideSpec, QuadraticHydro, Vehicle};

fn small() -> DesignConfig {
    let mut c = DesignConfig::default();
    c.grid.stages = 2;
    c.grid.rates_g_per_s = vec![4.0];
    c.grid.amplitudes_kg = vec![0.1, 0.2];
    c.grid.durations_s = vec![40.0];
    c.search.space = dp_optimizer::Space::ReportGrid.into();
    c.search.refine = false;
    c
}

fn trim() -> (f64, f64) {
    let f = VehicleFile::report();
    let s = steady_glide(&Vehicle::report(), &QuadraticHydro::report(), (-30f64).to_radians(), GlideSpec::Speed(0.4))
        .unwrap();
    twin_fills(&f.vehicle, &f.require_engines().unwrap(), &s).unwrap()
}

/// Exhaustive enumeration of the 8 x 8 two-stage designs at the final tolerance.
fn exhaustive(cfg: &DesignConfig) -> (f64, Vec<Decision>) {
    let file = VehicleFile::report();
    let legal = legal_decisions(&cfg.grid, trim(), 1.0);
    assert_eq!(legal.len(), 8);
    let mut best = (f64::INFINITY, Vec::new());
    for a in &legal {
        for b in &legal {
            let (s, t) = schedule_of(&[*a, *b], trim(), 1.0).unwrap();
            let e = evaluate_schedule(&file, cfg, &s, t).unwrap();
            if e.constraints_ok && e.cost < best.0 {
                best = (e.cost, vec![*a, *b]);
            }
        }
    }
    best
}

#[test]
fn full_beam_finds_the_exhaustive_optimum_and_a_narrow_one_is_no_better() {
    let mut cfg = small();
    let (best, decisions) = exhaustive(&cfg);
    cfg.search.beam_width = 8; // every partial design after stage 1: the search is exhaustive
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    let found: Vec<Decision> = opt.stages.iter().map(|s| s.decision.unwrap()).collect();
    assert_eq!(found, decisions);
    assert!((opt.cost - best).abs() <= 1e-12 * best, "{} vs {best}", opt.cost);
    // A beam of one keeps only the best first stage: it can only be as good or worse.
    cfg.search.beam_width = 1;
    let (greedy, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    assert!(greedy.cost >= best * (1.0 - 1e-12));
}

#[test]
fn result_does_not_depend_on_the_number_of_threads() {
    let mut cfg = small();
    cfg.search.refine = true;
    cfg.search.refine_iterations = 3;
    cfg.search.threads = 1;
    let (a, ca) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    cfg.search.threads = 2;
    let (b, cb) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    assert_eq!(a.cost.to_bits(), b.cost.to_bits());
    assert_eq!(a.schedule, b.schedule);
    assert_eq!(ca.cost.to_bits(), cb.cost.to_bits());
}

#[test]
fn refinement_never_worsens_the_search_result() {
    let mut cfg = small();
    cfg.search.refine = true;
    cfg.search.refine_iterations = 4;
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    assert!(opt.cost <= opt.search_cost, "{} > {}", opt.cost, opt.search_cost);
    assert!(opt.constraints_ok);
    // The refined design is re-evaluated independently and keeps its cost.
    let e = evaluate_schedule(&VehicleFile::report(), &cfg, &opt.schedule, opt.duration).unwrap();
    assert!((e.cost - opt.cost).abs() <= 1e-12 * opt.cost);
}

#[test]
fn depth_window_is_respected_and_impossible_constraints_are_errors() {
    let mut cfg = small();
    cfg.constraints.max_depth_m = Some(12.0);
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    assert!(opt.depth_range.1 <= 12.0, "{:?}", opt.depth_range);
    cfg.constraints.max_depth_m = Some(2.0); // the glide itself goes deeper within a stage
    match design(&VehicleFile::report(), &cfg, &|_, _| {}) {
        Err(DesignError::Infeasible { reason }) => assert!(reason.contains("depth <= 2"), "{reason}"),
        other => panic!("expected an infeasible design, got {:?}", other.map(|r| r.0.cost)),
    }
    let mut cfg = small();
    cfg.constraints.max_duration_s = Some(60.0);
    assert!(matches!(design(&VehicleFile::report(), &cfg, &|_, _| {}), Err(DesignError::Infeasible { .. })));
}

#[test]
fn grid_without_a_legal_decision_is_an_error() {
    let mut cfg = small();
    cfg.grid.amplitudes_kg = vec![0.9];
    let e = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap_err().to_string();
    assert!(e.contains("outside 0..=1"), "{e}");
}

/// The refinement ends at a stationary point of its box (a two-stage report grid with
/// several durations, amplitudes and rates, so that the box is wide): a feasible step along
/// any variable, either way (the durations in pairs, keeping the total), does not lower the
/// cost by more than 1e-6 of it. At a stationary point the change is second order; a
/// first-order descent of the gradient would show as more.
#[test]
fn refinement_ends_at_a_stationary_point_of_its_box() {
    let mut cfg = small();
    cfg.grid.rates_g_per_s = vec![3.0, 6.0];
    cfg.grid.amplitudes_kg = vec![0.1, 0.3];
    cfg.grid.durations_s = vec![40.0, 60.0];
    cfg.search.refine = true;
    cfg.search.refine_iterations = 60;
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    // The refinement does something here (2.2 % below the search; the first stage's rate ends
    // inside its range).
    assert!(opt.cost < opt.search_cost * (1.0 - 1e-3), "refined {} vs search {}", opt.cost, opt.search_cost);
    let dec: Vec<Decision> = opt.stages.iter().map(|s| s.decision.unwrap()).collect();
    let cost = |d: &[Decision]| {
        let (s, t) = schedule_of(d, trim(), 1.0).ok()?;
        let e = evaluate_schedule(&VehicleFile::report(), &cfg, &s, t).ok()?;
        e.constraints_ok.then_some(e.cost)
    };
    let c0 = cost(&dec).unwrap();
    assert!((c0 - opt.cost).abs() <= 1e-12 * c0);
    let mut checked = 0;
    for var in 0..5 {
        for sign in [1.0, -1.0] {
            let mut d = dec.clone();
            let ok = match var {
                0 | 1 => {
                    d[var].amplitude += sign * 1e-3;
                    (0.1..=0.3).contains(&d[var].amplitude)
                }
                2 | 3 => {
                    d[var - 2].rate += sign * 1e-5;
                    (3e-3..=6e-3).contains(&d[var - 2].rate)
                }
                _ => {
                    d[0].duration += sign * 0.1;
                    d[1].duration -= sign * 0.1;
                    d.iter().all(|x| (40.0..=60.0).contains(&x.duration))
                }
            };
            if let Some(c) = cost(&d).filter(|_| ok) {
                checked += 1;
                eprintln!("variable {var}, {sign:+}: {:+e}", c / c0 - 1.0);
                assert!(c >= c0 * (1.0 - 1e-6), "variable {var}, {sign:+}: {c} below {c0}");
            }
        }
    }
    assert!(checked >= 5, "{checked} feasible directions");
}
