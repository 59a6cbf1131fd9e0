//! Dives and climbs found from the pressure, and the segments of a per-dive or per-period
//! calibration.
//!
//! The rule ([`ProfileRule`]): depth is the pressure in dbar taken as metres. Turning points
//! are found with a hysteresis: the depth has turned when it has come back from its latest
//! extreme by more than `hysteresis_m` (so surface waves, the CTD's noise and the small
//! overshoots at the inflections do not split a profile). The legs between consecutive turning
//! points (and the ends of the log) that go down are dives, those that go up climbs; a leg counts
//! only if it spans at least `min_range_m` of depth and lasts at least `min_duration_s`
//! (shorter legs are surface manoeuvres or aborted inflections, with no steady flight to fit).
//!
//! A calibration per profile uses one segment per dive together with the climb that follows it
//! (a "yo"): with a volume of its own for every dive and every climb, the drag coefficient
//! would no longer be identifiable, because on a leg of constant pump setting w^2 depends on
//! the net buoyancy and the drag only through their ratio; a dive and a climb with opposite
//! pump settings but one volume separate the two.
use super::log::FlightLog;

/// The thresholds of profile detection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileRule {
    /// Reversal that makes a turning point (m).
    pub hysteresis_m: f64,
    /// Least depth range of a dive or climb (m).
    pub min_range_m: f64,
    /// Least duration of a dive or climb `[s]`.
    pub min_duration_s: f64,
}

impl Default for ProfileRule {
    /// 2 m hysteresis, 10 m depth range, 120 s.
    fn default() -> Self {
        Self { hysteresis_m: 2.0, min_range_m: 10.0, min_duration_s: 120.0 }
    }
}

/// Down or up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    /// Depth increasing.
    Dive,
    /// Depth decreasing.
    Climb,
}

/// A dive or a climb: samples `start..=end` of the log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    /// Down or up.
    pub kind: ProfileKind,
    /// First sample (a turning point or the start of the log).
    pub start: usize,
    /// Last sample (the next turning point or the end of the log).
    pub end: usize,
}

/// Dives and climbs of `log` by `rule`, in time order.
pub fn detect_profiles(log: &FlightLog, rule: &ProfileRule) -> Vec<Profile> {
    let n = log.len();
    if n == 0 {
        return Vec::new();
    }
    let d = |i: usize| log.depth_m(i);
    // Turning points by hysteresis; the direction is unknown until the first reversal.
    let mut turns = vec![0usize];
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut down: Option<bool> = None;
    for i in 1..n {
        match down {
            None => {
                if d(i) < d(lo) {
                    lo = i;
                }
                if d(i) > d(hi) {
                    hi = i;
                }
                if d(i) - d(lo) > rule.hysteresis_m {
                    (down, hi) = (Some(true), i);
                    if lo > 0 {
                        turns.push(lo);
                    }
                } else if d(hi) - d(i) > rule.hysteresis_m {
                    (down, lo) = (Some(false), i);
                    if hi > 0 {
                        turns.push(hi);
                    }
                }
            }
            Some(true) => {
                if d(i) > d(hi) {
                    hi = i;
                } else if d(hi) - d(i) > rule.hysteresis_m {
                    turns.push(hi);
                    (down, lo) = (Some(false), i);
                }
            }
            Some(false) => {
                if d(i) < d(lo) {
                    lo = i;
                } else if d(i) - d(lo) > rule.hysteresis_m {
                    turns.push(lo);
                    (down, hi) = (Some(true), i);
                }
            }
        }
    }
    if *turns.last().unwrap_or(&0) != n - 1 {
        turns.push(n - 1);
    }
    turns
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (w[0], w[1]);
            let range = (d(b) - d(a)).abs();
            let duration = log.time_s[b] - log.time_s[a];
            (range >= rule.min_range_m && duration >= rule.min_duration_s).then_some(Profile {
                kind: if d(b) > d(a) { ProfileKind::Dive } else { ProfileKind::Climb },
                start: a,
                end: b,
            })
        })
        .collect()
}

/// A segment of a per-segment calibration: samples `start..=end`.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Label for tables: `dive 3` (with its climb) or `hours 1-2`.
    pub label: String,
    /// First sample.
    pub start: usize,
    /// Last sample.
    pub end: usize,
}

/// One segment per dive, with the climb that directly follows it (see the module doc); a climb
/// that follows no dive is a segment of its own.
pub fn yo_segments(profiles: &[Profile]) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::new();
    let mut k = 0;
    while k < profiles.len() {
        let p = profiles[k];
        let paired = p.kind == ProfileKind::Dive
            && profiles.get(k + 1).is_some_and(|q| q.kind == ProfileKind::Climb && q.start == p.end);
        let end = if paired { profiles[k + 1].end } else { p.end };
        let what = if p.kind == ProfileKind::Dive { "dive" } else { "climb" };
        out.push(Segment { label: format!("{what} {}", out.len() + 1), start: p.start, end });
        k += if paired { 2 } else { 1 };
    }
    out
}

/// Consecutive periods of `hours` from the first sample (the last may be shorter).
pub fn period_segments(log: &FlightLog, hours: f64) -> Vec<Segment> {
    let Some(&t0) = log.time_s.first() else { return Vec::new() };
    let mut out: Vec<Segment> = Vec::new();
    for i in 0..log.len() {
        let k = ((log.time_s[i] - t0) / (hours * 3600.0)).floor() as usize;
        match out.last_mut() {
            Some(s) if s.label == period_label(k, hours) => s.end = i,
            _ => out.push(Segment { label: period_label(k, hours), start: i, end: i }),
        }
    }
    out
}

fn period_label(k: usize, hours: f64) -> String {
    format!("hours {}-{}", k as f64 * hours, (k + 1) as f64 * hours)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log_of(depths: &[f64]) -> FlightLog {
        FlightLog {
            time_s: (0..depths.len()).map(|i| 10.0 * i as f64).collect(),
            pressure_bar: depths.iter().map(|d| d / 10.0).collect(),
            ..FlightLog::default()
        }
    }

    #[test]
    fn two_yos_with_surface_waves_and_a_short_wiggle() {
        // 0 -> 30 m, back to 1 m, a 1.5-m wiggle, 0 -> 25 m, up to 0 m: two dives, two climbs.
        let mut d: Vec<f64> = (0..=30).map(f64::from).collect();
        d.extend((1..=29).rev().map(f64::from));
        d.extend([2.5, 1.0, 2.0, 0.5]);
        d.extend((1..=25).map(f64::from));
        d.extend((0..=24).rev().map(f64::from));
        let p = detect_profiles(&log_of(&d), &ProfileRule::default());
        let kinds: Vec<ProfileKind> = p.iter().map(|p| p.kind).collect();
        use ProfileKind::*;
        assert_eq!(kinds, [Dive, Climb, Dive, Climb]);
        assert_eq!((p[0].start, p[0].end), (0, 30));
        let s = yo_segments(&p);
        assert_eq!(s.len(), 2);
        assert_eq!((s[1].label.as_str(), s[1].end), ("dive 2", d.len() - 1));
    }

    #[test]
    fn constant_depth_has_no_profiles() {
        assert!(detect_profiles(&log_of(&[20.0; 100]), &ProfileRule::default()).is_empty());
    }
}

/// How a log is split for a per-segment fit (`flight-fit --per`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Split {
    /// One segment per dive with the climb after it, the profiles found by the rule.
    Profile(ProfileRule),
    /// Consecutive periods of this many hours.
    Hours(f64),
}

impl Split {
    /// `profile` or `hours:N` (N > 0 hours). The error says what is wrong after the text, e.g.
    /// "hours:x: `x` is not a number of hours", for the caller to put its flag's name before.
    pub fn parse(text: &str, rule: ProfileRule) -> Result<Self, String> {
        match text.trim() {
            "profile" => Ok(Self::Profile(rule)),
            t => {
                let n = t.strip_prefix("hours:").ok_or_else(|| format!("{t}: expected `profile` or `hours:N`"))?;
                let h: f64 = n.trim().parse().map_err(|_| format!("{t}: `{n}` is not a number of hours"))?;
                if h.is_finite() && h > 0.0 {
                    Ok(Self::Hours(h))
                } else {
                    Err(format!("hours: {h}: must be > 0 hours"))
                }
            }
        }
    }

    /// The segments of `log`, and for [`Split::Profile`] the dives and climbs found.
    pub fn segments(&self, log: &FlightLog) -> (Vec<Segment>, Option<(usize, usize)>) {
        match self {
            Self::Profile(rule) => {
                let p = detect_profiles(log, rule);
                let dives = p.iter().filter(|p| p.kind == ProfileKind::Dive).count();
                (yo_segments(&p), Some((dives, p.len() - dives)))
            }
            Self::Hours(h) => (period_segments(log, *h), None),
        }
    }
}
