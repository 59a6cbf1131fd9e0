//! Input schedules: one row per stage, `t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s`.
//!
//! From `t_start_s` until the next row's start (or the end of the run) each engine's command is
//! constant. Rows are in strictly increasing time and the first one starts at t = 0. Commands
//! outside `0..=capacity` and non-positive rates are errors, never clamped.
use crate::ActuatorError;
use std::path::Path;

/// The most stages a schedule may have: a million (a stage a second for eleven days; the
/// designs have at most twelve). Beyond it a schedule is refused before it is held, so a
/// wrong input cannot fill the memory.
pub const MAX_STAGES: usize = 1_000_000;

/// The CSV header of a schedule file.
pub const HEADER: [&str; 4] = ["t_start_s", "fore_cmd_kg", "aft_cmd_kg", "max_rate_kg_per_s"];

/// One stage of a schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// Start time of the stage (s).
    pub t_start: f64,
    /// Command of the fore engine (kg).
    pub fore_cmd: f64,
    /// Command of the aft engine (kg).
    pub aft_cmd: f64,
    /// Maximum pumping rate of both engines during the stage [kg/s].
    pub max_rate: f64,
}

/// A validated piecewise-constant input schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    stages: Vec<Stage>,
    capacity: f64,
}

impl Schedule {
    /// Validates stages against an engine capacity. `source` names the origin in errors.
    pub fn new(stages: Vec<Stage>, capacity: f64, source: &str) -> Result<Self, ActuatorError> {
        if stages.is_empty() {
            return Err(ActuatorError::Empty { file: source.to_string() });
        }
        if stages.len() > MAX_STAGES {
            return Err(ActuatorError::TooManyStages {
                file: source.to_string(),
                line: MAX_STAGES + 2,
                max: MAX_STAGES,
            });
        }
        for (i, s) in stages.iter().enumerate() {
            let line = i + 2;
            let field = |field, value: f64, reason: String| ActuatorError::Field {
                file: source.to_string(),
                line,
                field,
                value: value.to_string(),
                reason,
            };
            if i == 0 && s.t_start != 0.0 {
                return Err(field("t_start_s", s.t_start, "the first stage must start at t = 0".into()));
            }
            if !s.t_start.is_finite() {
                return Err(field("t_start_s", s.t_start, "must be a finite time in s".into()));
            }
            if i > 0 && s.t_start <= stages[i - 1].t_start {
                return Err(field(
                    "t_start_s",
                    s.t_start,
                    format!(
                        "rows must be in strictly increasing time (previous row starts at {})",
                        stages[i - 1].t_start
                    ),
                ));
            }
            for (name, v) in [("fore_cmd_kg", s.fore_cmd), ("aft_cmd_kg", s.aft_cmd)] {
                if !(v.is_finite() && (0.0..=capacity).contains(&v)) {
                    return Err(field(name, v, format!("must be inside 0..={capacity} kg (the engine capacity)")));
                }
            }
            if !(s.max_rate.is_finite() && s.max_rate > 0.0) {
                return Err(field("max_rate_kg_per_s", s.max_rate, "must be a positive rate in kg/s".into()));
            }
        }
        Ok(Self { stages, capacity })
    }

    /// The stages, in time order.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// The engine capacity the schedule was validated against (kg).
    pub fn capacity(&self) -> f64 {
        self.capacity
    }

    /// The stage active at time `t` (the last one that started at or before `t`).
    pub fn stage_at(&self, t: f64) -> &Stage {
        let i = self.stages.partition_point(|s| s.t_start <= t);
        &self.stages[i.saturating_sub(1)]
    }

    /// Parses the CSV text of a schedule; `source` names the file in errors.
    pub fn from_csv_str(text: &str, capacity: f64, source: &str) -> Result<Self, ActuatorError> {
        let mut reader = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
        let io = |e: csv::Error| ActuatorError::Io { file: source.to_string(), message: e.to_string() };
        let header = reader.headers().map_err(io)?.clone();
        if header.iter().collect::<Vec<_>>() != HEADER {
            return Err(ActuatorError::Header {
                file: source.to_string(),
                expected: HEADER.join(","),
                found: header.iter().collect::<Vec<_>>().join(","),
            });
        }
        let mut stages = Vec::new();
        for (i, record) in reader.records().enumerate() {
            let line = i + 2;
            if i == MAX_STAGES {
                return Err(ActuatorError::TooManyStages { file: source.to_string(), line, max: MAX_STAGES });
            }
            let record = record
                .map_err(|e| ActuatorError::Io { file: source.to_string(), message: format!("line {line}: {e}") })?;
            let mut values = [0.0; 4];
            for (k, name) in HEADER.iter().enumerate() {
                let raw = record.get(k).unwrap_or("");
                values[k] = raw.parse::<f64>().map_err(|_| ActuatorError::Field {
                    file: source.to_string(),
                    line,
                    field: name,
                    value: format!("`{raw}`"),
                    reason: "expected a number".into(),
                })?;
            }
            stages.push(Stage { t_start: values[0], fore_cmd: values[1], aft_cmd: values[2], max_rate: values[3] });
        }
        Self::new(stages, capacity, source)
    }

    /// Reads a schedule file.
    pub fn from_csv_path(path: &Path, capacity: f64) -> Result<Self, ActuatorError> {
        let source = path.display().to_string();
        let text =
            crate::read_text(path).map_err(|e| ActuatorError::Io { file: source.clone(), message: e.to_string() })?;
        Self::from_csv_str(&text, capacity, &source)
    }

    /// The schedule as CSV text, in the documented format (values printed exactly: they read
    /// back bit for bit).
    pub fn to_csv_string(&self) -> String {
        let mut out = HEADER.join(",");
        out.push('\n');
        for s in &self.stages {
            out.push_str(&format!("{:?},{:?},{:?},{:?}\n", s.t_start, s.fore_cmd, s.aft_cmd, s.max_rate));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s\n0,0.5,0.5,0.004\n50,0.9,0.1,0.005\n";

    #[test]
    fn reads_and_round_trips() {
        let s = Schedule::from_csv_str(GOOD, 1.0, "s.csv").unwrap();
        assert_eq!(s.stages().len(), 2);
        assert_eq!(s.stage_at(49.9).fore_cmd, 0.5);
        assert_eq!(s.stage_at(50.0).fore_cmd, 0.9);
        let again = Schedule::from_csv_str(&s.to_csv_string(), 1.0, "s.csv").unwrap();
        assert_eq!(again, s);
    }

    fn err(text: &str) -> String {
        Schedule::from_csv_str(text, 1.0, "s.csv").unwrap_err().to_string()
    }

    #[test]
    fn bad_inputs_name_the_line_and_field() {
        let h = "t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s\n";
        let e = err(&format!("{h}0,0.5,1.2,0.004\n"));
        assert!(e.contains("line 2") && e.contains("aft_cmd_kg") && e.contains("0..=1"), "{e}");
        let e = err(&format!("{h}0,0.5,0.5,0.004\n10,0.5,0.5,0\n"));
        assert!(e.contains("line 3") && e.contains("max_rate_kg_per_s"), "{e}");
        let e = err(&format!("{h}0,0.5,0.5,0.004\n10,0.5,0.5,0.004\n5,0.5,0.5,0.004\n"));
        assert!(e.contains("line 4") && e.contains("increasing"), "{e}");
        let e = err(&format!("{h}1,0.5,0.5,0.004\n"));
        assert!(e.contains("t = 0"), "{e}");
        let e = err(&format!("{h}0,abc,0.5,0.004\n"));
        assert!(e.contains("line 2") && e.contains("fore_cmd_kg") && e.contains("number"), "{e}");
        let e = err("t,fore,aft,rate\n0,0.5,0.5,0.004\n");
        assert!(e.contains("header"), "{e}");
        let e = err(h);
        assert!(e.contains("no stages"), "{e}");
        let e = err(&format!("{h}0,0.5,0.5\n"));
        assert!(e.contains("line 2"), "{e}");
        let e = err(&format!("{h}0,NaN,0.5,0.004\n"));
        assert!(e.contains("fore_cmd_kg"), "{e}");
    }

    /// Reliability round 2, item 1: a million and one stages are refused, from a CSV and from
    /// stages given directly, naming the limit and the first line beyond it.
    #[test]
    fn more_than_a_million_stages_are_refused() {
        let want =
            "s.csv: the schedule has more than 1000000 stages, the limit of a schedule (line 1000002 is stage 1000001)";
        let stages: Vec<Stage> = (0..=MAX_STAGES)
            .map(|k| Stage { t_start: k as f64, fore_cmd: 0.5, aft_cmd: 0.5, max_rate: 0.004 })
            .collect();
        assert_eq!(Schedule::new(stages, 1.0, "s.csv").unwrap_err().to_string(), want);
        let mut text = HEADER.join(",") + "\n";
        for k in 0..=MAX_STAGES {
            text += &format!("{k},0.5,0.5,0.004\n");
        }
        assert_eq!(Schedule::from_csv_str(&text, 1.0, "s.csv").unwrap_err().to_string(), want);
        // A million are a schedule.
        let cut = text.len() - format!("{MAX_STAGES},0.5,0.5,0.004\n").len();
        assert_eq!(Schedule::from_csv_str(&text[..cut], 1.0, "s.csv").unwrap().stages().len(), MAX_STAGES);
    }
}
