//! Time stamps made strictly increasing, as central differences of the pressure need them.
//!
//! A glider's clock is set from GPS at the surface, and a fix can step it backwards; logs also
//! repeat a stamp now and then. The rule: walking forward, a sample is kept only if its time is
//! after the latest time kept so far. A sample that repeats that time is a duplicate (the first
//! is kept); a sample before it starts a clock step backwards, and every sample up to the one
//! whose time passes the latest kept time again is removed with it (the overlap that the step
//! created; the samples after it are on a consistent clock). No time is shifted or invented.

/// One repair of the time stamps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeEvent {
    /// Sample `index` repeats the latest kept time and is removed.
    Duplicate {
        /// Index of the removed sample.
        index: usize,
    },
    /// The clock stepped back at sample `index`; `removed` samples (it included) were removed.
    Backwards {
        /// Index of the first sample after the step.
        index: usize,
        /// Latest kept time before the step (s).
        before_s: f64,
        /// Time of the first sample after the step (s).
        after_s: f64,
        /// Samples removed until the clock passed `before_s` again.
        removed: usize,
    },
}

/// Which samples of `time_s` to keep (in order, strictly increasing) and what was removed.
pub fn monotonic_samples(time_s: &[f64]) -> (Vec<bool>, Vec<TimeEvent>) {
    let mut keep = vec![true; time_s.len()];
    let mut events: Vec<TimeEvent> = Vec::new();
    let mut latest = f64::NEG_INFINITY;
    // The open clock step: its position in `events`.
    let mut open: Option<usize> = None;
    for (i, &t) in time_s.iter().enumerate() {
        if t > latest {
            latest = t;
            open = None;
            continue;
        }
        keep[i] = false;
        match open {
            Some(k) => {
                if let TimeEvent::Backwards { removed, .. } = &mut events[k] {
                    *removed += 1;
                }
            }
            None if t == latest => events.push(TimeEvent::Duplicate { index: i }),
            None => {
                events.push(TimeEvent::Backwards { index: i, before_s: latest, after_s: t, removed: 1 });
                open = Some(events.len() - 1);
            }
        }
    }
    (keep, events)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_and_a_step_back_are_removed_and_reported() {
        let t = [0.0, 1.0, 1.0, 2.0, 3.0, 1.5, 2.5, 3.0, 3.5, 4.0];
        let (keep, events) = monotonic_samples(&t);
        let kept: Vec<f64> = t.iter().zip(&keep).filter(|(_, k)| **k).map(|(t, _)| *t).collect();
        assert_eq!(kept, [0.0, 1.0, 2.0, 3.0, 3.5, 4.0]);
        assert_eq!(
            events,
            [
                TimeEvent::Duplicate { index: 2 },
                TimeEvent::Backwards { index: 5, before_s: 3.0, after_s: 1.5, removed: 3 }
            ]
        );
    }

    #[test]
    fn an_increasing_clock_is_untouched() {
        let (keep, events) = monotonic_samples(&[1.0, 2.0, 2.5]);
        assert!(keep.iter().all(|k| *k) && events.is_empty());
    }
}
