//! The variables of a refinement: one block per kind of variable (stage times first), each with
//! one entry per stage, `x = (T_1..T_n, ...)`, their bounds, and the conversions between a
//! vector of them and the stages of a design.
//!
//! The physical problem's blocks are stage times, fore commands, aft commands and rates
//! ([`Layout::physical`]); the report grid's are stage times, amplitudes and rates, the
//! directions held fixed ([`Layout::report_grid`]).
use crate::decision::{Decision, StageChoice, command_box};
use crate::{Bounds, Grid};
use ballast_actuator::generators::Direction;
use std::ops::Range;

/// A block of the variables: one entry per stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Block {
    /// Stage times (s).
    StageTime,
    /// Fore engine commands (kg).
    Fore,
    /// Aft engine commands (kg).
    Aft,
    /// Command amplitudes relative to the trim fills (kg), both engines.
    Amplitude,
    /// Maximum pumping rates (kg/s).
    Rate,
}

/// The blocks of the physical problem.
const PHYSICAL: [Block; 4] = [Block::StageTime, Block::Fore, Block::Aft, Block::Rate];
/// The blocks of the report grid.
const REPORT_GRID: [Block; 3] = [Block::StageTime, Block::Amplitude, Block::Rate];

/// The bounds of the variables of one report-grid stage.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StageBounds {
    /// Stage time (s).
    pub dur: (f64, f64),
    /// Amplitude (kg).
    pub amp: (f64, f64),
    /// Rate (kg/s).
    pub rate: (f64, f64),
}

impl StageBounds {
    /// The box of a decision of `grid`: durations and rates span the grid (rates in kg/s),
    /// amplitudes too but capped by the room each engine has in its direction from `trim`.
    pub(crate) fn of(grid: &Grid, d: &Decision, trim: (f64, f64), capacity: f64) -> Self {
        let g = grid;
        let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        let room = |dir: Direction, f: f64| if dir == Direction::Absorb { capacity - f } else { f };
        let amp_hi = hi(&g.amplitudes_kg).min(room(d.fore, trim.0)).min(room(d.aft, trim.1));
        Self {
            dur: (lo(&g.durations_s), hi(&g.durations_s)),
            amp: (lo(&g.amplitudes_kg).min(amp_hi), amp_hi),
            rate: (lo(&g.rates_g_per_s) * 1e-3, hi(&g.rates_g_per_s) * 1e-3),
        }
    }
}

/// The variables of `n` stages in blocks, and their bounds.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    blocks: &'static [Block],
    n: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Layout {
    /// The layout of the given blocks, the bounds of block `b` at stage `k` being `bounds(b, k)`.
    fn new(blocks: &'static [Block], n: usize, bounds: impl Fn(usize, usize) -> (f64, f64)) -> Self {
        let lo = (0..blocks.len() * n).map(|i| bounds(i / n, i % n).0).collect();
        let hi = (0..blocks.len() * n).map(|i| bounds(i / n, i % n).1).collect();
        Self { blocks, n, lo, hi }
    }

    /// The physical problem of `n` stages: stage times in `[min_stage_s, max_stage_s]`,
    /// commands in each engine's box around `trim` ([`command_box`]), rates in kg/s.
    pub(crate) fn physical(n: usize, b: &Bounds, trim: (f64, f64), capacity: f64) -> Self {
        let (fore, aft) =
            (command_box(trim.0, b.command_range_kg, capacity), command_box(trim.1, b.command_range_kg, capacity));
        let per = [(b.min_stage_s, b.max_stage_s), fore, aft, (b.min_rate_g_per_s * 1e-3, b.max_rate_g_per_s * 1e-3)];
        Self::new(&PHYSICAL, n, |block, _| per[block])
    }

    /// The report grid's variables of the decisions `base` ([`StageBounds`]).
    pub(crate) fn report_grid(grid: &Grid, base: &[Decision], trim: (f64, f64), capacity: f64) -> Self {
        let b: Vec<StageBounds> = base.iter().map(|d| StageBounds::of(grid, d, trim, capacity)).collect();
        Self::new(&REPORT_GRID, base.len(), |block, k| [b[k].dur, b[k].amp, b[k].rate][block])
    }

    /// The number of variables.
    pub(crate) fn len(&self) -> usize {
        self.blocks.len() * self.n
    }

    /// The index of `block` at stage `k`.
    pub(crate) fn index(&self, block: Block, k: usize) -> usize {
        let b = self.blocks.iter().position(|&x| x == block).expect("a block of the layout");
        b * self.n + k
    }

    /// The indices of the stage times (the first block).
    pub(crate) fn stage_times(&self) -> Range<usize> {
        0..self.n
    }

    /// The indices of every other variable.
    pub(crate) fn others(&self) -> Range<usize> {
        self.n..self.len()
    }

    /// The lower bound of variable `i`.
    pub(crate) fn lo(&self, i: usize) -> f64 {
        self.lo[i]
    }

    /// The upper bound of variable `i`.
    pub(crate) fn hi(&self, i: usize) -> f64 {
        self.hi[i]
    }

    /// The bounds `(lo, hi)` of variable `i`.
    pub(crate) fn bounds(&self, i: usize) -> (f64, f64) {
        (self.lo[i], self.hi[i])
    }

    /// The width of variable `i`'s range, at least 1e-12 (the scale of a step in it).
    pub(crate) fn range(&self, i: usize) -> f64 {
        (self.hi[i] - self.lo[i]).max(1e-12)
    }

    /// The bounds of each stage time.
    pub(crate) fn stage_time_bounds(&self) -> Vec<(f64, f64)> {
        self.stage_times().map(|k| (self.lo[k], self.hi[k])).collect()
    }

    /// Projects the stage times of `x` onto their bounds with total duration `total`
    /// ([`project_durations`]).
    pub(crate) fn project_stage_times(&self, x: &mut [f64], total: f64) {
        let b = self.stage_time_bounds();
        project_durations(&mut x[self.stage_times()], &b, total);
    }

    /// `x` projected onto the bounds with total duration `total`.
    pub(crate) fn project(&self, x: &mut [f64], total: f64) {
        for i in self.others() {
            x[i] = x[i].clamp(self.lo[i], self.hi[i]);
        }
        self.project_stage_times(x, total);
    }

    /// The vector whose entry of block `b` at stage `k` is `value(b, k)`.
    fn pack(&self, value: impl Fn(Block, usize) -> f64) -> Vec<f64> {
        (0..self.len()).map(|i| value(self.blocks[i / self.n], i % self.n)).collect()
    }

    /// The physical variables of `stages`.
    pub(crate) fn of_stages(&self, stages: &[StageChoice]) -> Vec<f64> {
        self.pack(|block, k| {
            let s = &stages[k];
            match block {
                Block::StageTime => s.duration,
                Block::Fore => s.fore_cmd,
                Block::Aft => s.aft_cmd,
                Block::Rate => s.rate,
                Block::Amplitude => unreachable!("the physical problem has no amplitude"),
            }
        })
    }

    /// The physical stages `(stage time, fore command, aft command, rate)` of `x`, in any scalar.
    pub(crate) fn commands<T: Copy>(&self, x: &[T]) -> Vec<(T, T, T, T)> {
        let at = |block, k| x[self.index(block, k)];
        (0..self.n)
            .map(|k| (at(Block::StageTime, k), at(Block::Fore, k), at(Block::Aft, k), at(Block::Rate, k)))
            .collect()
    }

    /// The physical stages of `x`.
    pub(crate) fn to_stages(&self, x: &[f64]) -> Vec<StageChoice> {
        self.commands(x)
            .into_iter()
            .map(|(duration, fore_cmd, aft_cmd, rate)| StageChoice { duration, fore_cmd, aft_cmd, rate })
            .collect()
    }

    /// The report-grid variables of `decisions`.
    pub(crate) fn of_decisions(&self, decisions: &[Decision]) -> Vec<f64> {
        self.pack(|block, k| {
            let d = &decisions[k];
            match block {
                Block::StageTime => d.duration,
                Block::Amplitude => d.amplitude,
                Block::Rate => d.rate,
                Block::Fore | Block::Aft => unreachable!("the report grid's commands are amplitudes"),
            }
        })
    }

    /// The report-grid stages `(stage time, amplitude, rate)` of `x`, in any scalar.
    pub(crate) fn pulses<T: Copy>(&self, x: &[T]) -> Vec<(T, T, T)> {
        let at = |block, k| x[self.index(block, k)];
        (0..self.n).map(|k| (at(Block::StageTime, k), at(Block::Amplitude, k), at(Block::Rate, k))).collect()
    }

    /// The decisions of `x`, with the directions of `base`.
    pub(crate) fn to_decisions(&self, x: &[f64], base: &[Decision]) -> Vec<Decision> {
        self.pulses(x)
            .into_iter()
            .zip(base)
            .map(|((duration, amplitude, rate), d)| Decision { duration, amplitude, rate, ..*d })
            .collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DesignConfig;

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
        let b = StageBounds::of(&cfg.grid, &d(Direction::Absorb, Direction::Drain), (0.76, 0.31), 1.0);
        assert_eq!((b.dur, b.rate), ((40.0, 60.0), (3e-3, 6e-3)));
        assert!((b.amp.0 - 0.1).abs() < 1e-15 && (b.amp.1 - 0.24).abs() < 1e-15, "{:?}", b.amp);
        let b = StageBounds::of(&cfg.grid, &d(Direction::Drain, Direction::Absorb), (0.76, 0.31), 1.0);
        assert_eq!(b.amp, (0.1, 0.3));
        let b = StageBounds::of(&cfg.grid, &d(Direction::Drain, Direction::Drain), (0.76, 0.05), 1.0);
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
}
