//! The fills of a pulse design as functions of its continuous variables ([`DesignFills`]):
//! evaluated with a dual number seeded on one variable, they carry its derivative through the
//! dual-number propagation of the sensitivities, which yields `dF/dtheta_i` exactly, and the
//! criterion's derivative gives `dJ/dtheta_i`. The fills are continuous in time, so their kinks
//! moving with the variables add no impulsive terms.
use ballast_actuator::generators::Direction;
use sensitivity::BaseFills;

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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::decision::{Decision, schedule_of};
    use ballast_actuator::FillTrajectory;

    /// The directions of a three-stage pulse design (both engines' ramps cut short at times).
    pub(crate) fn dirs() -> Vec<(Direction, Direction)> {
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
}
