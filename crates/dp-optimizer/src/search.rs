//! The stage-wise search (dynamic programming with a beam): partial designs extended stage by
//! stage from their checkpoints, and its finalists re-evaluated at the final tolerance.
use crate::decision::{Decision, StageChoice, legal_decisions, physical_decisions};
use crate::problem::DesignProblem;
use crate::result::{DesignResult, StageRecord};
use crate::{DesignConfig, DesignError, Space};
use ballast_actuator::Stage;
use rayon::prelude::*;
use sensitivity::Checkpoint;

/// The final beam: stage records and ranking cost of each partial design, best first.
type Beam = Vec<(Vec<StageRecord>, f64)>;

/// A partial design in the beam.
#[derive(Clone)]
struct Node {
    stages: Vec<StageRecord>,
    cp: Checkpoint,
    cost: f64,
}

impl Node {
    fn duration(&self) -> f64 {
        self.cp.t
    }
}

/// Whether two checkpoints are the same point of the search (same fills and state).
fn same_point(a: &Checkpoint, b: &Checkpoint) -> bool {
    (a.fills.0 - b.fills.0).abs() < 1e-12
        && (a.fills.1 - b.fills.1).abs() < 1e-12
        && (a.t - b.t).abs() < 1e-9
        && a.state.iter().zip(&b.state).all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(1.0))
}

/// The stage-wise beam search; returns the final beam, best first, and the evaluation count.
fn search(
    problem: &DesignProblem,
    cfg: &DesignConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Beam, usize), DesignError> {
    let legal: Vec<(StageChoice, Option<Decision>)> = match cfg.space() {
        Space::ReportGrid => legal_decisions(&cfg.grid, problem.trim, problem.capacity)
            .into_iter()
            .map(|d| (StageChoice::of(&d, problem.trim), Some(d)))
            .collect(),
        Space::Physical => {
            physical_decisions(cfg, problem.trim, problem.capacity).into_iter().map(|c| (c, None)).collect()
        }
    };
    if legal.is_empty() {
        return Err(DesignError::Infeasible {
            reason: format!(
                "every decision of the grid commands a fill outside 0..={} kg from the trim fills ({:.4}, {:.4}) kg",
                problem.capacity, problem.trim.0, problem.trim.1
            ),
        });
    }
    let start = problem.search.start(&problem.y0(), problem.trim)?;
    let mut beam = vec![Node { stages: Vec::new(), cp: start, cost: f64::INFINITY }];
    let stages = cfg.grid.stages;
    let total_work = legal.len() * (1 + (stages - 1) * cfg.search.beam_width);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut evaluations = 0;
    let max_duration = problem.constraints.max_duration_s;
    for _stage in 0..stages {
        let jobs: Vec<(usize, usize)> = (0..beam.len())
            .flat_map(|p| (0..legal.len()).map(move |d| (p, d)))
            .filter(|&(p, d)| max_duration.is_none_or(|m| beam[p].duration() + legal[d].0.duration <= m + 1e-9))
            .collect();
        evaluations += jobs.len();
        let results: Vec<Option<Node>> = jobs
            .par_iter()
            .map(|&(p, d)| {
                let parent = &beam[p];
                let (choice, decision) = legal[d];
                let stage = Stage {
                    t_start: parent.cp.t,
                    fore_cmd: choice.fore_cmd,
                    aft_cmd: choice.aft_cmd,
                    max_rate: choice.rate,
                };
                let out =
                    problem.search.advance(&parent.cp, &[stage], parent.cp.t + choice.duration).ok().and_then(|cp| {
                        if !problem.feasible(cp.max_abs_alpha, cp.depth_range) {
                            return None;
                        }
                        let cost = problem.partial_cost(&cp);
                        let mut stages = parent.stages.clone();
                        stages.push(StageRecord { stage: choice, decision, partial_cost: cost });
                        Some(Node { stages, cp, cost })
                    });
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n.min(total_work), total_work);
                out
            })
            .collect();
        // Rank by (cost, job order): independent of the number of threads.
        let mut ranked: Vec<(usize, Node)> =
            results.into_iter().enumerate().filter_map(|(i, n)| n.map(|n| (i, n))).collect();
        ranked.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost).then(a.0.cmp(&b.0)));
        let mut next: Vec<Node> = Vec::with_capacity(cfg.search.beam_width);
        // Physical space: at most `search.children` continuations of one parent, so that the
        // beam keeps several different prefixes (0: no limit; the report grid has none).
        let cap = match cfg.space() {
            Space::Physical if cfg.search.children > 0 && beam.len() > 1 => cfg.search.children,
            _ => usize::MAX,
        };
        let mut children = vec![0usize; beam.len()];
        for (i, node) in ranked {
            if next.len() == cfg.search.beam_width {
                break;
            }
            let parent = jobs[i].0;
            if children[parent] < cap && !next.iter().any(|kept| same_point(&kept.cp, &node.cp)) {
                children[parent] += 1;
                next.push(node);
            }
        }
        if next.is_empty() {
            let c = &problem.constraints;
            return Err(DesignError::Infeasible {
                reason: format!(
                    "no continuation of stage {} keeps |alpha| < {} deg{}{}",
                    beam[0].stages.len() + 1,
                    c.max_abs_alpha_deg,
                    c.min_depth_m.map_or(String::new(), |d| format!(", depth >= {d} m")),
                    c.max_depth_m.map_or(String::new(), |d| format!(", depth <= {d} m")),
                ),
            });
        }
        beam = next;
    }
    Ok((beam.into_iter().map(|n| (n.stages, n.cost)).collect(), evaluations))
}

/// The search's final beam re-evaluated at the final tolerance without the prior: the feasible
/// designs, best first (ties by the beam's order, independent of the number of threads).
pub(crate) fn finalists(
    problem: &DesignProblem,
    cfg: &DesignConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<DesignResult>, DesignError> {
    let (finalists, evaluations) = search(problem, cfg, progress)?;
    let evaluated: Vec<Result<(usize, DesignResult), DesignError>> = finalists
        .par_iter()
        .enumerate()
        .map(|(i, (stages, _))| {
            let (schedule, duration) = problem.schedule_of_records(stages)?;
            let e = problem.evaluate(&schedule, duration)?;
            Ok((i, DesignResult::new(stages.clone(), schedule, duration, e, evaluations)))
        })
        .collect();
    let mut feasible: Vec<(usize, DesignResult)> = Vec::new();
    for r in evaluated {
        let (i, d) = r?;
        if d.constraints_ok {
            feasible.push((i, d));
        }
    }
    feasible.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost).then(a.0.cmp(&b.0)));
    if feasible.is_empty() {
        return Err(DesignError::Infeasible {
            reason: "no finalist satisfies the constraints at the final tolerance".into(),
        });
    }
    Ok(feasible.into_iter().map(|(_, d)| d).collect())
}
