//! Gradient refinement of a report-grid design's continuous variables: stage times (the
//! switching times), amplitudes and rates, with exact gradients and projection onto the bounds
//! (the physical problem's refinement, over every variable and the total duration, is in
//! `multistart`).
//!
//! The fills of a pulse design are written as functions of its variables ([`DesignFills`]);
//! evaluated with a dual number seeded on one variable, they carry its derivative through the
//! dual-number propagation of the sensitivities, which yields `dF/dtheta_i` exactly, and the
//! criterion's derivative gives `dJ/dtheta_i`. The fills are continuous in time, so their kinks
//! moving with the variables add no impulsive terms. The total duration is held fixed (the
//! samples are at fixed times; a change of duration would add or drop a sample, a jump of the
//! cost), so the stage times move on the plane `sum T_k = T`. Steps are projected steepest
//! descent in variables normalised to their ranges, with backtracking; a step is accepted only
//! if it lowers the cost and keeps every constraint, so the result is never worse than the
//! design it started from.
use crate::beam::{DesignResult, Setup, StageRecord};
use crate::decision::{Decision, StageChoice, schedule_of};
use crate::{DesignConfig, DesignError};
use ballast_actuator::generators::Direction;
use num_dual::Dual64;
use rayon::prelude::*;
use sensitivity::{BaseFills, FisherInfo, information_directional};

/// Fills of a pulse design as functions of its continuous variables, in the scalar `B`.
#[derive(Debug, Clone)]
pub struct DesignFills<B> {
    /// Per stage: start time, fills at the start, commands, rate.
    stages: Vec<(B, [B; 2], [B; 2], B)>,
    end: B,
    /// Per engine, the first time it reaches a command (infinite: never).
    memory: [f64; 2],
}

impl<B: glider_model::Scalar> DesignFills<B> {
    /// The fills of stages `(duration, amplitude, rate)` with the given directions from the
    /// trim fills, which are also the reference of the commands.
    pub fn new(vars: &[(B, B, B)], dirs: &[(Direction, Direction)], trim: (f64, f64)) -> Self {
        let commands: Vec<(B, B, B, B)> = vars
            .iter()
            .zip(dirs)
            .map(|(&(dur, amp, rate), &(df, da))| {
                (dur, B::from(trim.0) + amp * df.sign(), B::from(trim.1) + amp * da.sign(), rate)
            })
            .collect();
        Self::with_commands(&commands, trim)
    }

    /// The fills of stages `(duration, fore command, aft command, rate)` from the fills `start`
    /// at t = 0 (the physical problem's variables).
    pub fn with_commands(vars: &[(B, B, B, B)], start: (f64, f64)) -> Self {
        let mut t = B::from(0.0);
        let mut fill = [B::from(start.0), B::from(start.1)];
        let mut stages = Vec::with_capacity(vars.len());
        let mut memory = [f64::INFINITY; 2];
        for &(dur, fore, aft, rate) in vars {
            let cmd = [fore, aft];
            stages.push((t, fill, cmd, rate));
            for (e, m) in memory.iter_mut().enumerate() {
                let ta = t.value() + (cmd[e] - fill[e]).value().abs() / rate.value();
                if m.is_infinite() && ta <= (t + dur).value() {
                    *m = ta;
                }
            }
            let end = t + dur;
            fill = [Self::ramp(fill[0], cmd[0], rate, dur), Self::ramp(fill[1], cmd[1], rate, dur)];
            t = end;
        }
        Self { stages, end: t, memory }
    }

    /// The fill after `dt` from `f` toward `c` at rate `r`.
    #[inline]
    fn ramp(f: B, c: B, r: B, dt: B) -> B {
        let gap = c - f;
        let moved = r * dt;
        if moved.value() >= gap.value().abs() {
            c
        } else if gap.value() >= 0.0 {
            f + moved
        } else {
            f - moved
        }
    }
}

impl<B: glider_model::Scalar> BaseFills<B> for DesignFills<B> {
    fn fills_at(&self, t: f64) -> (B, B) {
        let k = self.stages.partition_point(|s| s.0.value() <= t).max(1) - 1;
        let (t_s, f, c, r) = self.stages[k];
        let dt = B::from(t) - t_s;
        (Self::ramp(f[0], c[0], r, dt), Self::ramp(f[1], c[1], r, dt))
    }
    fn kinks(&self) -> Vec<f64> {
        let mut k = Vec::new();
        for (i, (t_s, f, c, r)) in self.stages.iter().enumerate() {
            let t_e = self.stages.get(i + 1).map_or(self.end.value(), |s| s.0.value());
            k.push(t_s.value());
            for e in 0..2 {
                let ta = t_s.value() + (c[e] - f[e]).value().abs() / r.value();
                if ta > t_s.value() && ta < t_e {
                    k.push(ta);
                }
            }
        }
        k.push(self.end.value());
        k.sort_by(f64::total_cmp);
        k
    }
    fn end(&self) -> f64 {
        self.end.value()
    }
    fn initial_memory(&self) -> [f64; 2] {
        self.memory
    }
}

/// Bounds of the variables of one stage.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    dur: (f64, f64),
    amp: (f64, f64),
    rate: (f64, f64),
}

fn bounds(cfg: &DesignConfig, d: &Decision, trim: (f64, f64), capacity: f64) -> Bounds {
    let g = &cfg.grid;
    let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let room = |dir: Direction, f: f64| if dir == Direction::Absorb { capacity - f } else { f };
    let amp_hi = hi(&g.amplitudes_kg).min(room(d.fore, trim.0)).min(room(d.aft, trim.1));
    Bounds {
        dur: (lo(&g.durations_s), hi(&g.durations_s)),
        amp: (lo(&g.amplitudes_kg).min(amp_hi), amp_hi),
        rate: (lo(&g.rates_g_per_s) * 1e-3, hi(&g.rates_g_per_s) * 1e-3),
    }
}

/// Projects the stage times onto `lo <= T_k <= hi`, `sum T_k = total` (bisection on a shift),
/// `b` the `(lo, hi)` of each stage.
pub(crate) fn project_durations(x: &mut [f64], b: &[(f64, f64)], total: f64) {
    let sum = |s: f64, x: &[f64]| -> f64 { x.iter().zip(b).map(|(v, b)| (v - s).clamp(b.0, b.1)).sum() };
    let (mut lo, mut hi) = (-1e4, 1e4);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if sum(mid, x) > total { lo = mid } else { hi = mid }
    }
    let s = 0.5 * (lo + hi);
    for (v, b) in x.iter_mut().zip(b) {
        *v = (*v - s).clamp(b.0, b.1);
    }
    // Close the sum exactly with the last stage that can take the rounding within its bounds,
    // so the schedule ends on the sample grid without rounding.
    for k in (0..x.len()).rev() {
        let r = total - x.iter().enumerate().filter(|&(j, _)| j != k).map(|(_, v)| v).sum::<f64>();
        if r >= b[k].0 && r <= b[k].1 {
            x[k] = r;
            break;
        }
    }
}

fn decisions_of(x: &[f64], base: &[Decision]) -> Vec<Decision> {
    let n = base.len();
    base.iter()
        .enumerate()
        .map(|(k, d)| Decision { duration: x[k], amplitude: x[n + k], rate: x[2 * n + k], ..*d })
        .collect()
}

/// Refines `start` (a design of the search) and returns the better of the two.
pub(crate) fn refine(setup: &Setup, cfg: &DesignConfig, start: DesignResult) -> Result<DesignResult, DesignError> {
    let Some(base) = start.stages.iter().map(|s| s.decision).collect::<Option<Vec<Decision>>>() else {
        return Ok(start);
    };
    let n = base.len();
    let b: Vec<Bounds> = base.iter().map(|d| bounds(cfg, d, setup.trim, setup.capacity)).collect();
    let durations: Vec<(f64, f64)> = b.iter().map(|b| b.dur).collect();
    let dirs: Vec<(Direction, Direction)> = base.iter().map(|d| (d.fore, d.aft)).collect();
    let total = start.duration;
    let range = |i: usize| -> (f64, f64) {
        let k = i % n;
        match i / n {
            0 => b[k].dur,
            1 => b[k].amp,
            _ => b[k].rate,
        }
    };
    let mut x: Vec<f64> = (0..3 * n)
        .map(|i| {
            let d = &base[i % n];
            [d.duration, d.amplitude, d.rate][i / n]
        })
        .collect();
    let (search_cost, evaluations) = (start.search_cost, start.evaluations);
    let mut best = start;
    let evaluate = |x: &[f64]| -> Result<Option<(DesignResult, f64)>, DesignError> {
        let dec = decisions_of(x, &base);
        let (schedule, duration) = schedule_of(&dec, setup.trim, setup.capacity)?;
        let e = setup.evaluate(cfg, &schedule, duration)?;
        if !e.constraints_ok {
            return Ok(None);
        }
        let stages = dec
            .iter()
            .map(|&decision| StageRecord {
                stage: StageChoice::of(&decision, setup.trim),
                decision: Some(decision),
                partial_cost: f64::NAN,
            })
            .collect();
        let cost = e.cost;
        let mut r = DesignResult::new(stages, schedule, duration, e, evaluations);
        r.search_cost = search_cost;
        Ok(Some((r, cost)))
    };
    let mut step = 0.25;
    for _ in 0..cfg.search.refine_iterations {
        let g = gradient(setup, &x, &dirs, &best.fim)?;
        // Steepest descent in variables normalised to their ranges.
        let scaled: Vec<f64> = (0..3 * n).map(|i| g[i] * (range(i).1 - range(i).0)).collect();
        let norm = scaled.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            break;
        }
        let mut improved = false;
        for _ in 0..8 {
            let mut trial: Vec<f64> = (0..3 * n)
                .map(|i| {
                    let (lo, hi) = range(i);
                    (x[i] - step * (hi - lo) * scaled[i] / norm).clamp(lo, hi)
                })
                .collect();
            project_durations(&mut trial[..n], &durations, total);
            if let Some((cand, cost)) = evaluate(&trial)?
                && cost < best.cost * (1.0 - 1e-9)
            {
                best = cand;
                x = trial;
                improved = true;
                step = (step * 1.5).min(0.5);
                break;
            }
            step *= 0.5;
        }
        if !improved {
            break;
        }
    }
    Ok(best)
}

/// The exact gradient dJ/dx of the cost with respect to (durations, amplitudes, rates), one
/// dual-seeded propagation per variable (in parallel; the order of the result is fixed).
fn gradient(
    setup: &Setup,
    x: &[f64],
    dirs: &[(Direction, Direction)],
    fim: &FisherInfo,
) -> Result<Vec<f64>, DesignError> {
    let n = dirs.len();
    let y0 = setup.y0();
    (0..3 * n)
        .into_par_iter()
        .map(|i| {
            let vars: Vec<(Dual64, Dual64, Dual64)> = (0..n)
                .map(|k| {
                    let v = |j: usize| {
                        let idx = j * n + k;
                        if idx == i { Dual64::new(x[idx], 1.0) } else { Dual64::from(x[idx]) }
                    };
                    (v(0), v(1), v(2))
                })
                .collect();
            let fills = DesignFills::new(&vars, dirs, setup.trim);
            let d = information_directional(&setup.exact, &y0, &fills)?;
            Ok(setup.criterion.derivative(fim, &d.d_info)?)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DesignConfig;
    use ballast_actuator::FillTrajectory;

    fn dirs() -> Vec<(Direction, Direction)> {
        vec![
            (Direction::Drain, Direction::Absorb),
            (Direction::Absorb, Direction::Drain),
            (Direction::Drain, Direction::Drain),
        ]
    }

    /// The design fills equal the actuator's exact fills of the same schedule.
    #[test]
    fn design_fills_match_the_actuator() {
        let trim = (0.76, 0.31);
        // The actuator's fills of the stages (duration, amplitude, rate), the design's, the end.
        let both = |vars: &[(f64, f64, f64)]| {
            let dec: Vec<Decision> = vars
                .iter()
                .zip(dirs())
                .map(|(&(duration, amplitude, rate), (fore, aft))| Decision { rate, amplitude, duration, fore, aft })
                .collect();
            let (sched, total) = schedule_of(&dec, trim, 1.0).unwrap();
            (FillTrajectory::new(&sched, trim, total).unwrap(), DesignFills::<f64>::new(vars, &dirs(), trim), total)
        };
        let (exact, f, total) = both(&[(40.0, 0.2, 0.004), (55.0, 0.15, 0.006), (47.0, 0.1, 0.003)]);
        for k in 0..=1420 {
            let t = k as f64 * 0.1;
            let (a, b) = (exact.fills(t), f.fills_at(t));
            assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12, "t = {t}: {a:?} vs {b:?}");
        }
        assert_eq!(f.end(), total);
        // The same kinks, and the same memory of the initial fills (both engines' first ramps
        // are cut short; each arrives in the second stage, at 40 + 0.31 / 0.006 s).
        // (Two arrivals at the same time within rounding are one kink of the actuator's.)
        let (mut kinks, breaks) = (f.kinks(), exact.breakpoints());
        kinks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        assert!(
            kinks.len() == breaks.len() && kinks.iter().zip(&breaks).all(|(a, b)| (a - b).abs() < 1e-9),
            "{kinks:?} vs {breaks:?}"
        );
        let (m, want) = (f.initial_memory(), exact.initial_memory());
        assert!((m[0] - want[0]).abs() < 1e-9 && (m[1] - want[1]).abs() < 1e-9, "{m:?} vs {want:?}");
        assert!((want[0] - (40.0 + 0.31 / 0.006)).abs() < 1e-9, "{want:?}");
        // Both engines reaching their first commands within the first stage (0.1 kg at 4 g/s).
        let (exact, f, _) = both(&[(40.0, 0.1, 0.004), (55.0, 0.15, 0.006), (47.0, 0.1, 0.003)]);
        let (m, want) = (f.initial_memory(), exact.initial_memory());
        assert!(m.iter().chain(&want).all(|t| (t - 25.0).abs() < 1e-9), "{m:?} vs {want:?}");
    }

    /// The variables' box from the grid, by hand: durations and rates span the grid (rates in
    /// kg/s), amplitudes too but capped by the room each engine has in its direction (an
    /// absorbing engine up to capacity, a draining one down to empty), the lower end never
    /// above the cap.
    #[test]
    fn bounds_are_the_grid_within_the_engines_room() {
        let mut cfg = DesignConfig::default();
        cfg.grid.durations_s = vec![50.0, 40.0, 60.0];
        cfg.grid.amplitudes_kg = vec![0.2, 0.1, 0.3];
        cfg.grid.rates_g_per_s = vec![6.0, 3.0];
        let d = |fore, aft| Decision { rate: 0.0, amplitude: 0.0, duration: 0.0, fore, aft };
        let b = bounds(&cfg, &d(Direction::Absorb, Direction::Drain), (0.76, 0.31), 1.0);
        assert_eq!((b.dur, b.rate), ((40.0, 60.0), (3e-3, 6e-3)));
        assert!((b.amp.0 - 0.1).abs() < 1e-15 && (b.amp.1 - 0.24).abs() < 1e-15, "{:?}", b.amp);
        let b = bounds(&cfg, &d(Direction::Drain, Direction::Absorb), (0.76, 0.31), 1.0);
        assert_eq!(b.amp, (0.1, 0.3));
        let b = bounds(&cfg, &d(Direction::Drain, Direction::Drain), (0.76, 0.05), 1.0);
        assert_eq!(b.amp, (0.05, 0.05));
    }

    /// The projection of the stage times onto their box and the total: a common shift of the
    /// times clamped to the box (the Euclidean projection's form), the total met exactly (also
    /// when the last stage sits at a bound: another stage takes the rounding), and times
    /// already feasible left as they are.
    #[test]
    fn durations_are_projected_onto_their_box_and_total() {
        let b = [(40.0, 60.0), (40.0, 60.0), (30.0, 45.0), (40.0, 60.0)];
        for (x0, total) in
            [([70.0, 41.0, 44.0, 50.0], 190.0), ([40.0, 40.0, 30.0, 40.0], 200.0), ([59.0, 41.0, 31.0, 49.0], 160.0)]
        {
            let mut x = x0;
            project_durations(&mut x, &b, total);
            assert_eq!(x.iter().sum::<f64>(), total, "{x:?}");
            assert!(x.iter().zip(&b).all(|(v, b)| (b.0..=b.1).contains(v)), "{x:?}");
            let inside: Vec<f64> = x0
                .iter()
                .zip(&x)
                .zip(&b)
                .filter(|((_, v), b)| **v > b.0 && **v < b.1)
                .map(|((x0, v), _)| x0 - v)
                .collect();
            assert!(
                !inside.is_empty() && inside.iter().all(|s| (s - inside[0]).abs() < 1e-9),
                "{x0:?} -> {x:?}: {inside:?}"
            );
            for ((x0, v), b) in x0.iter().zip(&x).zip(&b) {
                // A clamped time sits at the bound the shift pushed it to.
                if *v == b.0 {
                    assert!(x0 - inside[0] <= b.0 + 1e-9, "{x0} -> {v}");
                } else if *v == b.1 {
                    assert!(x0 - inside[0] >= b.1 - 1e-9, "{x0} -> {v}");
                }
            }
        }
        let mut x = [50.0, 45.0, 40.0, 55.0];
        project_durations(&mut x, &b, 190.0);
        assert_eq!(x, [50.0, 45.0, 40.0, 55.0]);
    }

    /// A report-grid design problem of `stages` stages with rates of 3 to 6 g/s.
    fn report_grid(stages: usize, durations_s: &[f64], amplitudes_kg: &[f64]) -> DesignConfig {
        let mut cfg = DesignConfig::default();
        cfg.search.space = crate::Space::ReportGrid.into();
        cfg.grid.stages = stages;
        cfg.grid.durations_s = durations_s.to_vec();
        cfg.grid.amplitudes_kg = amplitudes_kg.to_vec();
        cfg.grid.rates_g_per_s = vec![3.0, 6.0];
        cfg
    }

    /// A report-grid start as the search returns it: evaluated at the final tolerance, its
    /// stages' partial costs marked 1, 2, ... (the refinement cannot compute them, so a
    /// returned design that kept them is the start itself).
    fn start_of(setup: &Setup, cfg: &DesignConfig, dec: &[Decision]) -> DesignResult {
        let (schedule, total) = schedule_of(dec, setup.trim, setup.capacity).unwrap();
        let e = setup.evaluate(cfg, &schedule, total).unwrap();
        assert!(e.constraints_ok);
        let stages = dec
            .iter()
            .enumerate()
            .map(|(k, &d)| StageRecord {
                stage: StageChoice::of(&d, setup.trim),
                decision: Some(d),
                partial_cost: (k + 1) as f64,
            })
            .collect();
        DesignResult::new(stages, schedule, total, e, 0)
    }

    /// The variables `(durations, amplitudes, rates)` of a design.
    fn variables_of(r: &DesignResult) -> Vec<f64> {
        let dec: Vec<Decision> = r.stages.iter().map(|s| s.decision.unwrap()).collect();
        let pick = |f: fn(&Decision) -> f64| dec.iter().map(f).collect::<Vec<f64>>();
        [pick(|d| d.duration), pick(|d| d.amplitude), pick(|d| d.rate)].concat()
    }

    /// The refinement's iterates are those of the rule its documentation states, restated
    /// here in variables normalised to their boxes: from the design's variables x with box
    /// [lo, hi] (width w = hi - lo), the gradient of the cost in the normalised variables is
    /// w g; a trial moves x by -s w (w g) / |w g|, is clamped to the box and its stage times
    /// projected onto their total; the first step tried is s = 1/4, a trial that does not
    /// lower the cost by 1e-9 of it (or breaks a constraint) halves s (at most 8 trials), and
    /// after an accepted trial the next iteration starts from 1.5 s (at most 1/2). Three
    /// stages from the middle of a wide box, with unequal stage times that stay inside it.
    #[test]
    fn refinement_steps_are_normalised_steepest_descent_with_backtracking() {
        let file = glider_model::VehicleFile::report();
        let cfg = report_grid(3, &[40.0, 60.0], &[0.03, 0.1]);
        let setup = Setup::new(&file, &cfg).unwrap();
        let dec: Vec<Decision> = dirs()
            .into_iter()
            .zip([(45.0, 0.05, 0.004), (55.0, 0.08, 0.005), (50.0, 0.05, 0.0045)])
            .map(|((fore, aft), (duration, amplitude, rate))| Decision { rate, amplitude, duration, fore, aft })
            .collect();
        let start = start_of(&setup, &cfg, &dec);
        let boxes: Vec<(f64, f64)> = (0..9)
            .map(|i| {
                let b = bounds(&cfg, &dec[i % 3], setup.trim, setup.capacity);
                [b.dur, b.amp, b.rate][i / 3]
            })
            .collect();
        assert!(boxes.iter().all(|(lo, hi)| hi > lo), "{boxes:?}");
        let evaluate = |x: &[f64]| {
            let (s, t) = schedule_of(&decisions_of(x, &dec), setup.trim, setup.capacity).unwrap();
            setup.evaluate(&cfg, &s, t).unwrap()
        };
        let (mut x, mut s, mut cost, mut fim) = (variables_of(&start), 0.25, start.cost, start.fim.clone());
        let mut first_trials_taken = 0;
        for iterations in 1..=3 {
            // The rule's next iterate.
            let g = gradient(&setup, &x, &dirs(), &fim).unwrap();
            let wg: Vec<f64> = g.iter().zip(&boxes).map(|(g, (lo, hi))| (hi - lo) * g).collect();
            let length = wg.iter().map(|v| v * v).sum::<f64>().sqrt();
            let mut accepted = None;
            for trial in 0..8 {
                let mut xt: Vec<f64> = (0..9)
                    .map(|i| {
                        let (lo, hi) = boxes[i];
                        (x[i] - s * (hi - lo) * wg[i] / length).clamp(lo, hi)
                    })
                    .collect();
                project_durations(&mut xt[..3], &boxes[..3], start.duration);
                let e = evaluate(&xt);
                if e.constraints_ok && e.cost < cost * (1.0 - 1e-9) {
                    first_trials_taken += usize::from(trial == 0);
                    accepted = Some((xt, e));
                    break;
                }
                s *= 0.5;
            }
            let (xt, e) = accepted.expect("a descent step lowers the cost");
            (x, cost, fim, s) = (xt, e.cost, e.fim, (1.5 * s).min(0.5));
            // The refinement's.
            let limited = DesignConfig {
                search: crate::config::SearchConfig { refine_iterations: iterations, ..cfg.search.clone() },
                ..cfg.clone()
            };
            let r = refine(&setup, &limited, start.clone()).unwrap();
            let got = variables_of(&r);
            for (i, (a, b)) in got.iter().zip(&x).enumerate() {
                let w = boxes[i].1 - boxes[i].0;
                assert!((a - b).abs() <= 1e-9 * w, "iteration {iterations}, variable {i}: {a} vs the rule's {b}");
            }
            assert!((r.cost - cost).abs() <= 1e-9 * cost, "{} vs {cost}", r.cost);
            assert!(r.stages.iter().all(|s| s.partial_cost.is_nan()), "a refined design has no partial costs");
        }
        // The test exercises the rule: the cost fell, some iteration took its first trial
        // (then the next starts from a longer step), and the stage times moved apart inside
        // their box.
        assert!(cost < start.cost * (1.0 - 1e-3), "{cost} vs {}", start.cost);
        assert!(first_trials_taken >= 1, "no iteration accepted its first trial");
        let d = &x[..3];
        assert!(d.iter().all(|t| *t > 40.0 && *t < 60.0) && (d[0] - d[1]).abs() > 1.0, "stage times {d:?}");
    }

    /// A design that no feasible step improves comes back as it came: here one stage whose
    /// only free variable, the rate, sits at the end of its range the gradient pushes it
    /// beyond, so every trial is the design itself (clamped), of exactly its cost.
    #[test]
    fn a_design_no_step_improves_is_returned_as_it_came() {
        let file = glider_model::VehicleFile::report();
        let mut cfg = report_grid(1, &[60.0], &[0.2]);
        cfg.search.refine_iterations = 5;
        let setup = Setup::new(&file, &cfg).unwrap();
        let dir = [(Direction::Absorb, Direction::Absorb)];
        let mut pushed_out = 0;
        for rate in [3e-3, 6e-3] {
            let dec = [Decision { rate, amplitude: 0.2, duration: 60.0, fore: dir[0].0, aft: dir[0].1 }];
            let start = start_of(&setup, &cfg, &dec);
            let g = gradient(&setup, &variables_of(&start), &dir, &start.fim).unwrap();
            // Descent moves the rate by -g: out of its range at 3 g/s if g > 0, at 6 g/s if g < 0.
            if (rate == 3e-3) != (g[2] < 0.0) {
                pushed_out += 1;
                let r = refine(&setup, &cfg, start.clone()).unwrap();
                assert_eq!(r.cost, start.cost);
                assert_eq!(r.stages, start.stages, "rate {rate}");
            }
        }
        assert!(pushed_out >= 1, "the gradient points into the range at both ends");
    }

    /// The exact gradient agrees with central differences of the cost.
    #[test]
    fn gradient_matches_finite_differences() {
        let file = glider_model::VehicleFile::report();
        let mut cfg = DesignConfig::default();
        cfg.search.final_rtol = 1e-11;
        let setup = Setup::new(&file, &cfg).unwrap();
        let x = [40.0, 55.0, 47.0, 0.2, 0.15, 0.1, 0.004, 0.006, 0.003];
        let base: Vec<Decision> = dirs()
            .into_iter()
            .map(|(fore, aft)| Decision { rate: 0.0, amplitude: 0.0, duration: 0.0, fore, aft })
            .collect();
        let cost = |x: &[f64]| {
            let (s, t) = schedule_of(&decisions_of(x, &base), setup.trim, setup.capacity).unwrap();
            let e = setup.evaluate(&cfg, &s, t).unwrap();
            (e.fim, e.cost)
        };
        let (fim, _) = cost(&x);
        let g = gradient(&setup, &x, &dirs(), &fim).unwrap();
        // Directions: stage times moved on the plane of fixed total duration (as the
        // refinement moves them: a change of the total would add or drop a sample), an
        // amplitude, two rates.
        let mut dirs_x: Vec<[f64; 9]> = Vec::new();
        for (i, j) in [(0usize, 2usize), (1, 0)] {
            let mut d = [0.0; 9];
            d[i] = 1.0;
            d[j] = -1.0;
            dirs_x.push(d);
        }
        for i in [4usize, 7, 8] {
            let mut d = [0.0; 9];
            d[i] = 1.0;
            dirs_x.push(d);
        }
        for d in dirs_x {
            let h = d
                .iter()
                .zip(&x)
                .map(|(di, xi)| if *di != 0.0 { 1e-4 * xi.abs() } else { f64::INFINITY })
                .fold(f64::INFINITY, f64::min);
            let xp: Vec<f64> = x.iter().zip(&d).map(|(xi, di)| xi + h * di).collect();
            let xm: Vec<f64> = x.iter().zip(&d).map(|(xi, di)| xi - h * di).collect();
            let fd = (cost(&xp).1 - cost(&xm).1) / (2.0 * h);
            let exact: f64 = g.iter().zip(&d).map(|(gi, di)| gi * di).sum();
            // Costs integrated at rtol 1e-11 (noise ~1e-10 of the cost, divided by the relative
            // step 1e-4: ~1e-6). The cost is C1 but only piecewise C2 in the rates and stage
            // times (an engine's arrival kink moves with them), which limits the central
            // difference's truncation error to ~h |J''| jumps: 1e-4 relative observed at worst
            // 2e-5.
            assert!(
                (exact - fd).abs() <= 1e-4 * exact.abs() + 1e-9,
                "direction {d:?}: exact {exact} vs finite difference {fd}"
            );
        }
    }
}
