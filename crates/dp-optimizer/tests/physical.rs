//! The physical problem's search: never worse than the dynamic programming, the optimum of a
//! dense exhaustive search on a small problem, first-order optimality at the returned design,
//! a perturbed start improved, saturating commands, identical results for any thread count.
use dp_optimizer::{
    DesignConfig, DesignResult, Observation, StageChoice, command_box, design, evaluate_schedule, refine_stages,
    schedule_of_stages,
};
use glider_model::VehicleFile;
use rayon::prelude::*;

/// Two stages of the physical problem.
fn two_stages() -> DesignConfig {
    let mut c = DesignConfig::default();
    c.grid.stages = 2;
    // A budget that lets the small problem converge (the default's is sized for 5 s on four
    // stages).
    c.search.refine_iterations = 60;
    c.search.polish_sweeps = 200;
    c.search.starts = 4;
    c
}

fn stages_of(d: &DesignResult) -> Vec<StageChoice> {
    d.stages.iter().map(|s| s.stage).collect()
}

/// The cost of `stages` when every constraint holds.
fn cost(cfg: &DesignConfig, stages: &[StageChoice]) -> Option<f64> {
    let (s, t) = schedule_of_stages(stages, 1.0).ok()?;
    let e = evaluate_schedule(&VehicleFile::report(), cfg, &s, t).ok()?;
    e.constraints_ok.then_some(e.cost)
}

fn within_bounds(cfg: &DesignConfig, d: &DesignResult, trim: (f64, f64)) {
    let b = &cfg.bounds;
    let (fore, aft) = (command_box(trim.0, b.command_range_kg, 1.0), command_box(trim.1, b.command_range_kg, 1.0));
    for s in stages_of(d) {
        assert!((b.min_stage_s - 1e-9..=b.max_stage_s + 1e-9).contains(&s.duration), "{s:?}");
        assert!((b.min_rate_g_per_s * 1e-3 - 1e-15..=b.max_rate_g_per_s * 1e-3 + 1e-15).contains(&s.rate), "{s:?}");
        assert!((fore.0..=fore.1).contains(&s.fore_cmd) && (aft.0..=aft.1).contains(&s.aft_cmd), "{s:?}");
    }
}

/// The trim fills of the report glider's initial glide (the first stage of the conventional
/// input starts there; its commands are relative to nothing).
fn trim() -> (f64, f64) {
    let f = VehicleFile::report();
    let s = glider_model::steady::steady_glide(
        &f.vehicle,
        &f.hydrodynamics,
        (-30f64).to_radians(),
        glider_model::GlideSpec::Speed(0.4),
    )
    .unwrap();
    glider_model::steady::twin_fills(&f.vehicle, &f.require_engines().unwrap(), &s).unwrap()
}

#[test]
fn multistart_is_never_worse_than_the_search_and_keeps_the_bounds() {
    let cfg = two_stages();
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    assert!(opt.constraints_ok);
    assert!(opt.cost <= opt.search_cost, "{} > {}", opt.cost, opt.search_cost);
    // The refinement does something here: at least 1 % better than the search.
    assert!(opt.cost < 0.99 * opt.search_cost, "{} vs {}", opt.cost, opt.search_cost);
    within_bounds(&cfg, &opt, trim());
    // Re-evaluated independently, the cost is the reported one.
    assert!((cost(&cfg, &stages_of(&opt)).unwrap() - opt.cost).abs() <= 1e-12 * opt.cost);
}

/// A two-stage problem with fixed stage times and rates (4 continuous commands), solved by a
/// dense exhaustive search of the command box (11^4 points, then two zoomed grids of 9^4 around
/// the best point, each a quarter of the previous spacing): the design search reaches its
/// optimum to 1e-3 relative.
///
/// The search runs with 9 command points per engine and every finalist as a start: with the
/// default 5 points it ends 6.6 % higher (2.4387e-2 against 2.2877e-2), in a basin that an
/// |alpha| > 20 deg ridge separates from the optimum's, which no local method crosses.
#[test]
fn two_stage_search_reaches_the_dense_exhaustive_optimum() {
    let mut cfg = two_stages();
    cfg.bounds.command_range_kg = 0.25;
    cfg.bounds.min_rate_g_per_s = 6.0;
    cfg.bounds.min_stage_s = 50.0;
    cfg.bounds.max_stage_s = 50.0;
    cfg.search.grid_rates = 1;
    cfg.search.grid_stage_times = 1;
    cfg.search.grid_commands = 9;
    cfg.search.starts = 12;
    let trim = trim();
    let (fb, ab) = (command_box(trim.0, 0.25, 1.0), command_box(trim.1, 0.25, 1.0));
    let st = |f: f64, a: f64| StageChoice { rate: 0.006, duration: 50.0, fore_cmd: f, aft_cmd: a };
    let grid = |lo: f64, hi: f64, c: f64, h: f64, n: usize| -> Vec<f64> {
        (0..n).map(|k| (c + h * (k as f64 - (n / 2) as f64)).clamp(lo, hi)).collect()
    };
    let search = |centre: [f64; 4], h: [f64; 2], n: usize| -> (f64, [f64; 4]) {
        let (f1, a1) = (grid(fb.0, fb.1, centre[0], h[0], n), grid(ab.0, ab.1, centre[1], h[1], n));
        let (f2, a2) = (grid(fb.0, fb.1, centre[2], h[0], n), grid(ab.0, ab.1, centre[3], h[1], n));
        let mut points: Vec<[f64; 4]> = Vec::new();
        for &a in &f1 {
            for &b in &a1 {
                for &c in &f2 {
                    for &d in &a2 {
                        points.push([a, b, c, d]);
                    }
                }
            }
        }
        points
            .par_iter()
            .filter_map(|p| cost(&cfg, &[st(p[0], p[1]), st(p[2], p[3])]).map(|c| (c, *p)))
            .reduce(|| (f64::INFINITY, [0.0; 4]), |x, y| if y.0 < x.0 { y } else { x })
    };
    let mut h = [(fb.1 - fb.0) / 10.0, (ab.1 - ab.0) / 10.0];
    let mid = [(fb.0 + fb.1) / 2.0, (ab.0 + ab.1) / 2.0, (fb.0 + fb.1) / 2.0, (ab.0 + ab.1) / 2.0];
    let (mut best, mut at) = search(mid, h, 11);
    for _ in 0..2 {
        h = [h[0] / 4.0, h[1] / 4.0];
        (best, at) = search(at, h, 9);
    }
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    assert!(
        opt.cost <= best * (1.0 + 1e-3),
        "search {} vs exhaustive {best} at {at:?}: {:?}",
        opt.cost,
        stages_of(&opt)
    );
}

/// At the returned design of a two-stage problem, no feasible move along any single variable
/// (stage times in opposite pairs, so the total stays on the sample grid; commands; rates) by
/// +-1e-3 of its range, and no change of the total duration by +-1 sample (stage times scaled),
/// lowers the cost by more than 1e-5 relative (the first-order optimality of a bound- and
/// |alpha|-constrained problem, by central differences).
#[test]
fn returned_design_is_first_order_optimal() {
    let cfg = two_stages();
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    let x = stages_of(&opt);
    let j = opt.cost;
    let b = &cfg.bounds;
    let trim = trim();
    let (fb, ab) = (command_box(trim.0, b.command_range_kg, 1.0), command_box(trim.1, b.command_range_kg, 1.0));
    let mut moves: Vec<Vec<StageChoice>> = Vec::new();
    for sign in [1.0, -1.0] {
        let h = sign * 1e-3 * (b.max_stage_s - b.min_stage_s);
        let mut y = x.clone();
        y[0].duration += h;
        y[1].duration -= h;
        moves.push(y);
        for k in 0..2 {
            for (field, range) in [(0, fb), (1, ab), (2, (b.min_rate_g_per_s * 1e-3, b.max_rate_g_per_s * 1e-3))] {
                let mut y = x.clone();
                let v = match field {
                    0 => &mut y[k].fore_cmd,
                    1 => &mut y[k].aft_cmd,
                    _ => &mut y[k].rate,
                };
                *v = (*v + sign * 1e-3 * (range.1 - range.0)).clamp(range.0, range.1);
                moves.push(y);
            }
        }
        // One sample more or less in all.
        let total: f64 = x.iter().map(|s| s.duration).sum();
        let mut y = x.clone();
        for s in &mut y {
            s.duration *= (total + sign) / total;
        }
        moves.push(y);
    }
    let feasible_moves = moves
        .iter()
        .filter(|y| y.iter().all(|s| (b.min_stage_s - 1e-9..=b.max_stage_s + 1e-9).contains(&s.duration)))
        .filter_map(|y| cost(&cfg, y).map(|c| (c, y)))
        .inspect(|(c, y)| assert!(*c >= j * (1.0 - 1e-5), "{c} < {j} at {y:?}"))
        .count();
    assert!(feasible_moves >= 6, "only {feasible_moves} feasible moves tested");
}

/// A start moved away from the returned design (commands toward the trim by 0.15 kg, rates to
/// the middle of their range) is refined back: it ends lower than it started, within 2 % of the
/// design's cost.
#[test]
fn a_perturbed_start_is_improved() {
    let cfg = two_stages();
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    let trim = trim();
    let toward = |c: f64, t: f64| if c > t { (c - 0.15).max(t) } else { (c + 0.15).min(t) };
    let start: Vec<StageChoice> = stages_of(&opt)
        .into_iter()
        .map(|s| StageChoice {
            rate: 0.0045,
            fore_cmd: toward(s.fore_cmd, trim.0),
            aft_cmd: toward(s.aft_cmd, trim.1),
            ..s
        })
        .collect();
    let c0 = cost(&cfg, &start).expect("the perturbed start is feasible");
    assert!(c0 > 1.05 * opt.cost, "the perturbation must matter: {c0} vs {}", opt.cost);
    let r = refine_stages(&VehicleFile::report(), &cfg, &Observation::default(), &start).unwrap();
    assert!(r.constraints_ok);
    assert!(r.cost < c0, "{} !< {c0}", r.cost);
    assert!(r.cost <= 1.02 * opt.cost, "refined {} vs design {} (start {c0})", r.cost, opt.cost);
}

/// The returned two-stage design has a command at a bound of its box (the default four-stage
/// design's saturating commands, at 0 and at capacity, are checked in the CLI's tests).
#[test]
fn box_bounds_are_reached() {
    let cfg = two_stages();
    let (opt, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    let trim = trim();
    let (fb, ab) = (command_box(trim.0, 0.5, 1.0), command_box(trim.1, 0.5, 1.0));
    let at_bound = stages_of(&opt)
        .iter()
        .any(|s| s.fore_cmd == fb.0 || s.fore_cmd == fb.1 || s.aft_cmd == ab.0 || s.aft_cmd == ab.1);
    assert!(at_bound, "{:?}", stages_of(&opt));
}

#[test]
fn result_does_not_depend_on_the_number_of_threads() {
    let mut cfg = two_stages();
    cfg.search.refine_iterations = 6;
    cfg.search.threads = 1;
    let (a, ca) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    cfg.search.threads = 2;
    let (b, cb) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    cfg.search.threads = 3;
    let (c, _) = design(&VehicleFile::report(), &cfg, &|_, _| {}).unwrap();
    assert_eq!(a.cost.to_bits(), b.cost.to_bits());
    assert_eq!(a.cost.to_bits(), c.cost.to_bits());
    assert_eq!(a.schedule, b.schedule);
    assert_eq!(a.schedule, c.schedule);
    assert_eq!(ca.cost.to_bits(), cb.cost.to_bits());
}
