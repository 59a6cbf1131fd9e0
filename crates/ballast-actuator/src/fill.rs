//! The exact actual fill of both engines under a schedule: piecewise linear, with its kinks.
//!
//! During a stage starting at `t_s` with command `c` and rate `r`, an engine starting from fill
//! `f_s` follows `f(t) = f_s + sign(c - f_s) r min(t - t_s, |c - f_s| / r)`. The kinks are the
//! stage starts and the arrival times `t_s + |c - f_s| / r` that fall inside the stage.
use crate::{ActuatorError, Schedule, Stage};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Knot of the piecewise-linear fill: time [s], fore and aft fills [kg].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Knot {
    t: f64,
    fill: [f64; 2],
}

/// Exact piecewise-linear fills of the fore and aft engines on `[0, end]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FillTrajectory {
    knots: Vec<Knot>,
    /// Per engine, the first time its fill reaches a command (infinite: never).
    memory: [f64; 2],
    hint: Hint,
}

/// The segment of the last lookup: integrators ask for nearby times in turn, so the search
/// starts there. Shared between threads without locking (a stale hint only costs a search).
#[derive(Debug, Default)]
struct Hint(AtomicUsize);

impl Clone for Hint {
    fn clone(&self) -> Self {
        Hint(AtomicUsize::new(self.0.load(Ordering::Relaxed)))
    }
}

impl PartialEq for Hint {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl FillTrajectory {
    /// Fills produced by `schedule` from the initial fills `(fore, aft)` over `[0, end]`.
    pub fn new(schedule: &Schedule, initial: (f64, f64), end: f64) -> Result<Self, ActuatorError> {
        Self::from_stages(0.0, initial, schedule.stages(), schedule.capacity(), end)
    }

    /// Fills produced by `stages` (validated, in time order, the first starting at `t0`) from
    /// the fills `initial` at `t0`, over `[t0, end]`. This is how a continuation of a schedule
    /// from a saved checkpoint is built.
    pub fn from_stages(
        t0: f64,
        initial: (f64, f64),
        stages: &[Stage],
        capacity: f64,
        end: f64,
    ) -> Result<Self, ActuatorError> {
        let cap = capacity;
        for (engine, v) in [("fore", initial.0), ("aft", initial.1)] {
            if !(v.is_finite() && (0.0..=cap).contains(&v)) {
                return Err(ActuatorError::InitialFill { engine, value: v, capacity: cap });
            }
        }
        if !(end.is_finite() && end > t0) {
            return Err(ActuatorError::Generator {
                field: "duration",
                value: end - t0,
                reason: "must be a positive time in s".into(),
            });
        }
        if stages.first().is_none_or(|s| (s.t_start - t0).abs() > 1e-9 * t0.abs().max(1.0)) {
            return Err(ActuatorError::Generator {
                field: "t_start_s",
                value: stages.first().map_or(f64::NAN, |s| s.t_start),
                reason: format!("the first stage must start at the trajectory start t0 = {t0} s"),
            });
        }
        let mut knots = vec![Knot { t: t0, fill: [initial.0, initial.1] }];
        let mut fill = [initial.0, initial.1];
        let mut memory = [f64::INFINITY; 2];
        for (k, stage) in stages.iter().enumerate() {
            let t_s = stage.t_start.max(t0);
            if t_s >= end {
                break;
            }
            let t_e = stages.get(k + 1).map_or(end, |s| s.t_start.min(end));
            let cmd = [stage.fore_cmd, stage.aft_cmd];
            let r = stage.max_rate;
            if !(r.is_finite() && r > 0.0) || cmd.iter().any(|c| !(0.0..=cap).contains(c)) || t_e < t_s {
                return Err(ActuatorError::Generator {
                    field: "stage",
                    value: k as f64,
                    reason: format!("invalid stage {stage:?} (commands in 0..={cap}, rate > 0, increasing times)"),
                });
            }
            let start = fill;
            let at = |i: usize, t: f64| {
                let gap = cmd[i] - start[i];
                let moved = (r * (t - t_s)).min(gap.abs());
                if gap >= 0.0 { (start[i] + moved).min(cmd[i]) } else { (start[i] - moved).max(cmd[i]) }
            };
            let mut events: Vec<f64> =
                (0..2).map(|i| t_s + (cmd[i] - start[i]).abs() / r).filter(|&ta| ta > t_s && ta < t_e).collect();
            for (i, m) in memory.iter_mut().enumerate() {
                let ta = t_s + (cmd[i] - start[i]).abs() / r;
                if m.is_infinite() && ta <= t_e {
                    *m = ta;
                }
            }
            events.push(t_e);
            events.sort_by(f64::total_cmp);
            for t in events {
                let f = [at(0, t), at(1, t)];
                // A stage's end (the end of the trajectory included) keeps its exact time when
                // an arrival within rounding of it is merged into it; the start never moves.
                let movable = knots.len() > 1 && t == t_e;
                let last = knots.last_mut().expect("knots start non-empty");
                if t - last.t <= 1e-12 * t.abs().max(1.0) {
                    if movable {
                        last.t = t;
                    }
                    last.fill = f;
                } else {
                    knots.push(Knot { t, fill: f });
                }
            }
            fill = [at(0, t_e), at(1, t_e)];
        }
        Ok(Self { knots, memory, hint: Hint::default() })
    }

    /// A constant fill pair held over `[0, end]` (no schedule).
    pub fn constant(fill: (f64, f64), end: f64) -> Self {
        Self {
            knots: vec![Knot { t: 0.0, fill: [fill.0, fill.1] }, Knot { t: end, fill: [fill.0, fill.1] }],
            memory: [f64::INFINITY; 2],
            hint: Hint::default(),
        }
    }

    /// Start of the trajectory (s).
    pub fn start(&self) -> f64 {
        self.knots[0].t
    }

    /// End of the trajectory (s).
    pub fn end(&self) -> f64 {
        self.knots.last().map_or(0.0, |k| k.t)
    }

    /// Per engine (fore, aft), the time until which its fill depends on the initial fill: a
    /// ramp starting from `f0 + d` runs `d` ahead of the one from `f0` until it reaches its
    /// command, so `d fill(t) / d f0` is 1 before this time and 0 from it on (infinite: the
    /// engine reaches no command before the end; the start when it starts at its command).
    pub fn initial_memory(&self) -> [f64; 2] {
        self.memory
    }

    /// The times at which the fills have a kink (including 0 and the end), increasing.
    pub fn breakpoints(&self) -> Vec<f64> {
        self.knots.iter().map(|k| k.t).collect()
    }

    fn segment(&self, t: f64) -> usize {
        let h = self.hint.0.load(Ordering::Relaxed);
        let n = self.knots.len();
        if h + 1 < n && self.knots[h].t <= t && (t < self.knots[h + 1].t || h + 2 == n) {
            return h;
        }
        let i = self.knots.partition_point(|k| k.t <= t);
        let seg = i.clamp(1, n - 1) - 1;
        self.hint.0.store(seg, Ordering::Relaxed);
        seg
    }

    /// Fore and aft fills at time `t` (kg) (held constant outside `[0, end]`).
    pub fn fills(&self, t: f64) -> (f64, f64) {
        if self.knots.len() == 1 || t <= self.knots[0].t {
            let f = self.knots[0].fill;
            return (f[0], f[1]);
        }
        let i = self.segment(t);
        let (a, b) = (self.knots[i], self.knots[i + 1]);
        if t >= b.t {
            return (b.fill[0], b.fill[1]);
        }
        let w = (t - a.t) / (b.t - a.t);
        let lerp = |j: usize| a.fill[j] + w * (b.fill[j] - a.fill[j]);
        (lerp(0), lerp(1))
    }

    /// Fill rates at time `t` [kg/s] (right derivative: the rate of the segment starting at `t`).
    pub fn rates(&self, t: f64) -> (f64, f64) {
        if self.knots.len() == 1 || t < self.knots[0].t || t >= self.end() {
            return (0.0, 0.0);
        }
        let i = self.segment(t);
        let (a, b) = (self.knots[i], self.knots[i + 1]);
        let dt = b.t - a.t;
        ((b.fill[0] - a.fill[0]) / dt, (b.fill[1] - a.fill[1]) / dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn schedule(rows: &[(f64, f64, f64, f64)]) -> Schedule {
        let stages = rows
            .iter()
            .map(|&(t_start, fore_cmd, aft_cmd, max_rate)| Stage { t_start, fore_cmd, aft_cmd, max_rate })
            .collect();
        Schedule::new(stages, 1.0, "test").unwrap()
    }

    #[test]
    fn ramps_at_the_rate_and_stops_at_the_command() {
        let s = schedule(&[(0.0, 0.9, 0.1, 0.004), (100.0, 0.5, 0.5, 0.005)]);
        let f = FillTrajectory::new(&s, (0.5, 0.5), 200.0).unwrap();
        // fore: 0.5 -> 0.9 at 4 g/s arrives at t = 100 exactly; aft: 0.5 -> 0.1 also.
        assert_relative_eq!(f.fills(50.0).0, 0.7, epsilon = 1e-12);
        assert_relative_eq!(f.fills(50.0).1, 0.3, epsilon = 1e-12);
        // second stage: back to 0.5 at 5 g/s, arrives at t = 180.
        assert_relative_eq!(f.fills(140.0).0, 0.7, epsilon = 1e-12);
        assert_relative_eq!(f.fills(190.0).0, 0.5, epsilon = 1e-12);
        assert_relative_eq!(f.rates(150.0).0, -0.005, epsilon = 1e-12);
        assert_eq!(f.rates(185.0), (0.0, 0.0));
        let bp = f.breakpoints();
        assert!(bp.iter().any(|&t| (t - 180.0).abs() < 1e-9), "{bp:?}");
    }

    /// The memory of the initial fill against finite differences of the fills in the
    /// initial fill: the fore ramp is cut short by the next stage (0.5 -> 0.9 at 2 g/s for
    /// 100 s reaches 0.7) and arrives in the second stage (0.7 -> 0.3 at 5 g/s: t = 180 s);
    /// the aft engine reaches its first command at t = 50 s.
    #[test]
    fn the_initial_fill_is_remembered_until_the_first_arrival() {
        let s = schedule(&[(0.0, 0.9, 0.3, 0.002), (100.0, 0.3, 0.4, 0.005)]);
        let f = FillTrajectory::new(&s, (0.5, 0.4), 250.0).unwrap();
        assert_relative_eq!(f.initial_memory()[0], 180.0, epsilon = 1e-9);
        assert_relative_eq!(f.initial_memory()[1], 50.0, epsilon = 1e-9);
        let h = 1e-6;
        let plus = FillTrajectory::new(&s, (0.5 + h, 0.4 + h), 250.0).unwrap();
        let minus = FillTrajectory::new(&s, (0.5 - h, 0.4 - h), 250.0).unwrap();
        for t in [10.0, 49.0, 51.0, 99.0, 101.0, 179.0, 181.0, 240.0] {
            let (p, m) = (plus.fills(t), minus.fills(t));
            let fd = [(p.0 - m.0) / (2.0 * h), (p.1 - m.1) / (2.0 * h)];
            for e in 0..2 {
                let want = if t < f.initial_memory()[e] { 1.0 } else { 0.0 };
                assert!((fd[e] - want).abs() < 1e-6, "t = {t}, engine {e}: {} vs {want}", fd[e]);
            }
        }
        // A constant fill never forgets; an engine starting at its command forgets at once.
        assert_eq!(FillTrajectory::constant((0.5, 0.5), 10.0).initial_memory(), [f64::INFINITY; 2]);
        let at = FillTrajectory::new(&s, (0.9, 0.3), 250.0).unwrap();
        assert_eq!(at.initial_memory(), [0.0, 0.0]);
    }

    /// Lookups in any order (the segment hint is only a cache) and outside the trajectory:
    /// the fills and rates against their hand values. Fore: 0.5 + 0.002 t to 0.7 at t = 100,
    /// then 0.7 - 0.005 (t - 100) to 0.3 at t = 180; aft: 0.4 - 0.002 t to 0.3 at t = 50, then
    /// 0.3 + 0.005 (t - 100) to 0.4 at t = 120; held before 0 and after the end, with rate 0.
    #[test]
    fn lookups_in_any_order_and_outside_give_the_hand_values() {
        let s = schedule(&[(0.0, 0.9, 0.3, 0.002), (100.0, 0.3, 0.4, 0.005)]);
        let f = FillTrajectory::new(&s, (0.5, 0.4), 250.0).unwrap();
        let hand = |t: f64| {
            let t = t.clamp(0.0, 250.0);
            let fore = if t <= 100.0 { 0.5 + 0.002 * t } else { (0.7 - 0.005 * (t - 100.0)).max(0.3) };
            let aft = if t <= 100.0 { (0.4 - 0.002 * t).max(0.3) } else { (0.3 + 0.005 * (t - 100.0)).min(0.4) };
            (fore, aft)
        };
        let hand_rate = |t: f64| {
            if !(0.0..250.0).contains(&t) {
                return (0.0, 0.0);
            }
            let fore = if t < 100.0 {
                0.002
            } else if t < 180.0 {
                -0.005
            } else {
                0.0
            };
            let aft = if t < 50.0 {
                -0.002
            } else if (100.0..120.0).contains(&t) {
                0.005
            } else {
                0.0
            };
            (fore, aft)
        };
        // After a lookup in [50, 100), the stage start t = 100 (an exact knot) belongs to the
        // next segment (rates are right derivatives); after one in [120, 180), t = 240 lies two
        // segments further on.
        let order = [240.0, 10.0, 150.0, 60.0, 110.0, 0.0, 250.0, 179.0, 30.0, 101.0, -5.0, 300.0, 49.0, 119.0, 181.0];
        for t in order.into_iter().chain([60.0, 100.0, 150.0, 240.0]) {
            let (a, b) = (f.fills(t), hand(t));
            assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12, "fills at {t}: {a:?} vs {b:?}");
            let (a, b) = (f.rates(t), hand_rate(t));
            assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12, "rates at {t}: {a:?} vs {b:?}");
        }
    }

    #[test]
    fn continuation_from_a_checkpoint_matches_the_whole() {
        let s = schedule(&[(0.0, 0.9, 0.1, 0.004), (70.0, 0.2, 0.6, 0.005), (130.0, 0.5, 0.5, 0.003)]);
        let whole = FillTrajectory::new(&s, (0.5, 0.5), 200.0).unwrap();
        let tail = FillTrajectory::from_stages(70.0, whole.fills(70.0), &s.stages()[1..], 1.0, 200.0).unwrap();
        for k in 0..=130 {
            let t = 70.0 + k as f64;
            let (a, b) = (whole.fills(t), tail.fills(t));
            assert!((a.0 - b.0).abs() < 1e-14 && (a.1 - b.1).abs() < 1e-14, "t = {t}");
        }
        assert_eq!(tail.start(), 70.0);
    }

    #[test]
    fn initial_fill_outside_capacity_is_an_error() {
        let s = schedule(&[(0.0, 0.5, 0.5, 0.004)]);
        let e = FillTrajectory::new(&s, (1.5, 0.5), 10.0).unwrap_err();
        assert!(e.to_string().contains("fore"), "{e}");
    }

    /// Every input check of `from_stages` names its input and value, and accepts its limit:
    /// fills at 0 and at capacity, an end just after the start, a first stage within
    /// `1e-9 max(|t0|, 1)` of `t0` (its limit included), a zero rate refused, two stages
    /// starting together (the first lasts no time), but not stages out of order.
    #[test]
    fn from_stages_checks_each_input_and_accepts_its_limits() {
        let st =
            |t_start: f64, fore_cmd: f64, aft_cmd: f64, max_rate: f64| Stage { t_start, fore_cmd, aft_cmd, max_rate };
        let one = [st(0.0, 0.5, 0.5, 0.004)];
        let build = |t0: f64, init: (f64, f64), stages: &[Stage], end: f64| {
            FillTrajectory::from_stages(t0, init, stages, 1.0, end)
        };
        for (init, engine) in [
            ((-1e-9, 0.5), "fore"),
            ((0.5, 1.0 + 1e-9), "aft"),
            ((f64::NAN, 0.5), "fore"),
            ((0.5, f64::INFINITY), "aft"),
        ] {
            match build(0.0, init, &one, 10.0) {
                Err(ActuatorError::InitialFill { engine: e, capacity, .. }) => {
                    assert_eq!((e, capacity), (engine, 1.0), "{init:?}")
                }
                other => panic!("{init:?}: {other:?}"),
            }
        }
        assert!(build(0.0, (0.0, 1.0), &one, 10.0).is_ok());
        for (t0, end) in [(0.0, 0.0), (5.0, 3.0), (0.0, f64::NAN), (0.0, f64::INFINITY)] {
            let stages = [st(t0, 0.5, 0.5, 0.004)];
            match build(t0, (0.5, 0.5), &stages, end) {
                Err(ActuatorError::Generator { field: "duration", value, .. }) => {
                    assert!(value == end - t0 || (value.is_nan() && end.is_nan()), "{t0}, {end}: {value}")
                }
                other => panic!("t0 {t0}, end {end}: {other:?}"),
            }
        }
        assert!(build(5.0, (0.5, 0.5), &[st(5.0, 0.5, 0.5, 0.004)], 5.0 + 1e-6).is_ok());
        // The first stage's start: 1e-9 s of slack at t0 = 0 (the limit itself accepted),
        // 1e-6 s at t0 = 1000 s.
        assert!(build(0.0, (0.5, 0.5), &[st(1e-9, 0.5, 0.5, 0.004)], 10.0).is_ok());
        assert!(build(1000.0, (0.5, 0.5), &[st(1000.0 + 5e-7, 0.5, 0.5, 0.004)], 1010.0).is_ok());
        for (t0, first) in [(0.0, 2e-9), (1000.0, 1000.0 + 2e-6), (1000.0, 999.0), (1000.0, 0.0)] {
            match build(t0, (0.5, 0.5), &[st(first, 0.5, 0.5, 0.004)], t0 + 10.0) {
                Err(ActuatorError::Generator { field: "t_start_s", value, .. }) => assert_eq!(value, first),
                other => panic!("t0 {t0}, first {first}: {other:?}"),
            }
        }
        match build(0.0, (0.5, 0.5), &[], 10.0) {
            Err(ActuatorError::Generator { field: "t_start_s", value, .. }) => assert!(value.is_nan()),
            other => panic!("no stages: {other:?}"),
        }
        // Each bad stage is named by its index.
        let bad = [
            st(5.0, 0.5, 0.5, 0.0),
            st(5.0, 0.5, 0.5, -0.004),
            st(5.0, 0.5, 0.5, f64::NAN),
            st(5.0, 0.5, 0.5, f64::INFINITY),
            st(5.0, 1.0 + 1e-9, 0.5, 0.004),
            st(5.0, 0.5, -1e-9, 0.004),
            st(5.0, f64::NAN, 0.5, 0.004),
        ];
        for b in bad {
            match build(0.0, (0.5, 0.5), &[one[0], b], 10.0) {
                Err(ActuatorError::Generator { field: "stage", value, .. }) => assert_eq!(value, 1.0, "{b:?}"),
                other => panic!("{b:?}: {other:?}"),
            }
        }
        let out_of_order = [one[0], st(6.0, 0.2, 0.2, 0.004), st(4.0, 0.2, 0.2, 0.004)];
        match build(0.0, (0.5, 0.5), &out_of_order, 10.0) {
            Err(ActuatorError::Generator { field: "stage", value, .. }) => assert_eq!(value, 1.0),
            other => panic!("out of order: {other:?}"),
        }
        // Limits that are legal: commands at 0 and at capacity, two stages starting together
        // (the second one rules), a stage at the end (it lasts no time).
        let f = build(
            0.0,
            (0.5, 0.5),
            &[st(0.0, 0.9, 0.9, 0.004), st(0.0, 0.0, 1.0, 0.005), st(10.0, 0.2, 0.2, 0.004)],
            10.0,
        )
        .unwrap();
        assert!((f.fills(4.0).0 - 0.48).abs() < 1e-12 && (f.fills(4.0).1 - 0.52).abs() < 1e-12, "{:?}", f.fills(4.0));
        assert_eq!(f.breakpoints(), vec![0.0, 10.0]);
    }

    /// Arrivals exactly at a stage's end, exactly at its start (an engine already at its
    /// command) and within rounding of a stage's end (knots closer than 1e-12 of their time
    /// are merged, at the stage's exact end) give one knot each: 0.5 -> 0.9 at 4 g/s arrives
    /// at t = 100 s, where the next stage begins.
    #[test]
    fn arrivals_at_a_stage_boundary_are_one_knot() {
        let s = schedule(&[(0.0, 0.9, 0.5, 0.004), (100.0, 0.9, 0.3, 0.004)]);
        let f = FillTrajectory::new(&s, (0.5, 0.5), 200.0).unwrap();
        assert_eq!(f.breakpoints(), vec![0.0, 100.0, 150.0, 200.0]);
        assert_eq!(f.initial_memory(), [100.0, 0.0]);
        assert_eq!(f.fills(100.0), (0.9, 0.5));
        assert!((f.fills(125.0).1 - 0.4).abs() < 1e-12);
        // An arrival 1e-13 s before the stage's end: one knot, at the end.
        let t_a = 100.0 - 1e-13;
        let s = schedule(&[(0.0, 0.5 + 0.004 * t_a, 0.5, 0.004), (100.0, 0.5, 0.5, 0.004)]);
        let f = FillTrajectory::new(&s, (0.5, 0.5), 200.0).unwrap();
        assert_eq!(f.breakpoints(), vec![0.0, 100.0, 200.0]);
        assert_eq!(f.end(), 200.0);
        // An arrival within rounding after a stage's start merges into the start, which keeps
        // its time (fore: 0.9 -> 0.9 - 2e-16 at 4 g/s arrives 5e-14 s after t = 100 s), and a
        // first stage lasting 1e-13 s leaves the trajectory's start at t0.
        let s = schedule(&[(0.0, 0.9, 0.5, 0.004), (100.0, 0.9 - 2e-16, 0.5, 0.004)]);
        let f = FillTrajectory::new(&s, (0.5, 0.5), 200.0).unwrap();
        assert_eq!(f.breakpoints(), vec![0.0, 100.0, 200.0]);
        let st = |t_start: f64| Stage { t_start, fore_cmd: 0.75, aft_cmd: 0.5, max_rate: 0.0078125 };
        let f = FillTrajectory::from_stages(0.0, (0.5, 0.5), &[st(0.0), st(1e-13)], 1.0, 50.0).unwrap();
        let bp = f.breakpoints();
        assert_eq!((bp.len(), bp[0], bp[2]), (3, 0.0, 50.0), "{bp:?}");
        assert!((bp[1] - 32.0).abs() < 1e-12, "{bp:?}");
        // Knots 0.5 s apart are not merged: the ramp to 0.502 ends at 0.5 s.
        let s = schedule(&[(0.0, 0.502, 0.5, 0.004), (0.7, 0.5, 0.5, 0.004)]);
        let f = FillTrajectory::new(&s, (0.5, 0.5), 2.0).unwrap();
        let bp = f.breakpoints();
        assert_eq!(bp.len(), 5, "{bp:?}");
        assert!(bp.iter().zip([0.0, 0.5, 0.7, 1.2, 2.0]).all(|(a, b)| (a - b).abs() < 1e-12), "{bp:?}");
        assert!((f.fills(0.25).0 - 0.501).abs() < 1e-12);
    }

    /// Both ramps of the first stage are cut short by the next stage: fore 0.5 -> 0.9 at
    /// 4 g/s would arrive at t = 100 s, aft 0.5 -> 0.2 at t = 75 s, but the second stage starts
    /// at t = 50 s with fore 0.7 and aft 0.3 reached. From there fore returns to 0.5 at 5 g/s
    /// (arriving at 50 + 0.2 / 0.005 = 90 s) and aft rises to 0.6 (50 + 0.3 / 0.005 = 110 s).
    /// The unreached arrivals (75 s, 100 s) are not kinks.
    #[test]
    fn a_ramp_cut_short_by_the_next_stage_continues_from_where_it_stopped() {
        let s = schedule(&[(0.0, 0.9, 0.2, 0.004), (50.0, 0.5, 0.6, 0.005)]);
        let f = FillTrajectory::new(&s, (0.5, 0.5), 200.0).unwrap();
        let by_hand = [
            (25.0, 0.6, 0.4),
            (50.0, 0.7, 0.3),
            (70.0, 0.6, 0.4),
            (90.0, 0.5, 0.5),
            (100.0, 0.5, 0.55),
            (110.0, 0.5, 0.6),
            (150.0, 0.5, 0.6),
        ];
        for (t, fore, aft) in by_hand {
            let (a, b) = f.fills(t);
            assert!(
                (a - fore).abs() < 1e-12 && (b - aft).abs() < 1e-12,
                "t = {t}: ({a}, {b}), by hand ({fore}, {aft})"
            );
        }
        let rates = [(40.0, 0.004, -0.004), (60.0, -0.005, 0.005), (95.0, 0.0, 0.005), (120.0, 0.0, 0.0)];
        for (t, fore, aft) in rates {
            let (a, b) = f.rates(t);
            assert!((a - fore).abs() < 1e-12 && (b - aft).abs() < 1e-12, "t = {t}: rates ({a}, {b})");
        }
        let bp = f.breakpoints();
        let kinks = [0.0, 50.0, 90.0, 110.0, 200.0];
        assert_eq!(bp.len(), kinks.len(), "{bp:?}");
        assert!(bp.iter().zip(kinks).all(|(a, b)| (a - b).abs() < 1e-9), "{bp:?}");
    }

    proptest! {
        /// The rate limiter never leaves 0..=capacity and never moves faster than the rate.
        #[test]
        fn never_exceeds_capacity_or_rate(
            rows in prop::collection::vec((1.0f64..80.0, 0.0f64..=1.0, 0.0f64..=1.0, 1e-3f64..1e-2), 1..6),
            f0 in (0.0f64..=1.0, 0.0f64..=1.0),
            probes in prop::collection::vec(0.0f64..1.0, 50),
        ) {
            let mut t = 0.0;
            let mut stages = Vec::new();
            for (dt, fore_cmd, aft_cmd, max_rate) in rows {
                stages.push(Stage { t_start: t, fore_cmd, aft_cmd, max_rate });
                t += dt;
            }
            let s = Schedule::new(stages, 1.0, "prop").unwrap();
            let f = FillTrajectory::new(&s, f0, t).unwrap();
            let bp = f.breakpoints();
            for w in bp.windows(2) {
                let (a, b) = (f.fills(w[0]), f.fills(w[1]));
                let rate = s.stage_at(w[0]).max_rate;
                let dt = w[1] - w[0];
                prop_assert!((b.0 - a.0).abs() <= rate * dt * (1.0 + 1e-9) + 1e-15);
                prop_assert!((b.1 - a.1).abs() <= rate * dt * (1.0 + 1e-9) + 1e-15);
            }
            for p in probes {
                let (fo, af) = f.fills(p * t);
                prop_assert!((0.0..=1.0).contains(&fo) && (0.0..=1.0).contains(&af));
            }
        }
    }
}
