//! Measured outputs of any sensor set ([`OutputSet`]): the data of output-error
//! identification from what a glider actually logs (pitch, depth, speed, ...).
//!
//! The CSV has a header with `t` and one column per output name (any order, extra columns
//! allowed), one row per sample, times increasing. A row at t = 0 is not a sample; the state
//! columns it has (`theta`, `omega2`, `v1`, `v3`, `depth`, `fore_fill`, `aft_fill`) are kept as
//! [`InitialValues`]. Every problem is an error naming the file, the line and the column.
use crate::table::{Table, line_error};
use crate::{IdentError, Measurements};
use glider_model::{Output, OutputSet};
use nalgebra::SVector;

/// What the row at t = 0 says about the initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialValues {
    /// One-based line in the file.
    pub line: usize,
    /// theta (rad), Omega2 (rad/s), v1, v3 (m/s) at t = 0, where the file has the column.
    pub theta: Option<f64>,
    /// See `theta`.
    pub omega2: Option<f64>,
    /// See `theta`.
    pub v1: Option<f64>,
    /// See `theta`.
    pub v3: Option<f64>,
    /// Depth at t = 0 (m), if the file has a `depth` column.
    pub depth: Option<f64>,
    /// Fore and aft fills at t = 0 (kg), if the file has `fore_fill` and `aft_fill`.
    pub fills: Option<(f64, f64)>,
}

impl InitialValues {
    /// The state `x, z, theta, Omega2, v1, v3` at t = 0 when the row gives it whole (theta,
    /// Omega2, v1, v3 and the fills; z is the depth column's value or 0).
    pub fn full_state(&self) -> Option<SVector<f64, 6>> {
        let (theta, om, v1, v3) = (self.theta?, self.omega2?, self.v1?, self.v3?);
        self.fills?;
        Some(SVector::from([0.0, self.depth.unwrap_or(0.0), theta, om, v1, v3]))
    }
}

/// Samples of the outputs `outputs` at times t > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservedData {
    /// Where the data came from (for messages).
    pub source: String,
    /// The measured outputs, in the order of each sample's values.
    pub outputs: OutputSet,
    /// Sample times (s), strictly increasing, all > 0.
    pub t: Vec<f64>,
    /// The outputs at each sample time (one value per output).
    pub y: Vec<Vec<f64>>,
    /// Fore and aft fills (kg) at each sample time, if the file has the fill columns.
    pub fills: Option<Vec<(f64, f64)>>,
    /// One-based line of each sample in the file.
    pub lines: Vec<usize>,
    /// The row at t = 0, if any.
    pub initial: Option<InitialValues>,
}

impl From<&Measurements> for ObservedData {
    /// The report's outputs `omega2, v1, v3` (and the initial row's theta and fills).
    fn from(m: &Measurements) -> Self {
        Self {
            source: m.source.clone(),
            outputs: OutputSet::default(),
            t: m.t.clone(),
            y: m.y.iter().map(|y| y.to_vec()).collect(),
            fills: m.fills.clone(),
            lines: m.lines.clone(),
            initial: m.initial.map(|r| InitialValues {
                line: r.line,
                theta: r.theta,
                omega2: Some(r.y[0]),
                v1: Some(r.y[1]),
                v3: Some(r.y[2]),
                depth: None,
                fills: r.fills,
            }),
        }
    }
}

impl ObservedData {
    /// Samples built in memory (e.g. synthetic data): one value per output per time, times
    /// strictly increasing and positive.
    pub fn new(outputs: OutputSet, t: Vec<f64>, y: Vec<Vec<f64>>) -> Result<Self, IdentError> {
        let source = "<data>".to_string();
        let n = outputs.outputs().len();
        if t.len() != y.len() || y.iter().any(|v| v.len() != n) {
            return Err(IdentError::Invalid {
                field: "measurements",
                value: format!("{} times, {} samples", t.len(), y.len()),
                reason: format!("need one sample of {n} values ({outputs}) per time"),
            });
        }
        let lines: Vec<usize> = (0..t.len()).map(|k| k + 2).collect();
        for k in 0..t.len() {
            let ok =
                t[k].is_finite() && t[k] > 0.0 && (k == 0 || t[k] > t[k - 1]) && y[k].iter().all(|v| v.is_finite());
            if !ok {
                return Err(line_error(&source, lines[k], "times must be positive and increasing, values finite"));
            }
        }
        if t.is_empty() {
            return Err(IdentError::NoSamples { file: source });
        }
        Ok(Self { source, outputs, t, y, fills: None, lines, initial: None })
    }

    /// Reads a measurement file with the columns `t` and `outputs`.
    pub fn from_csv_path(path: &std::path::Path, outputs: &OutputSet) -> Result<Self, IdentError> {
        let source = path.display().to_string();
        let text = ballast_actuator::read_text(path)
            .map_err(|e| IdentError::Io { file: source.clone(), message: e.to_string() })?;
        Self::from_csv_str(&text, &source, outputs)
    }

    /// Parses CSV text; `source` names the file in errors.
    pub fn from_csv_str(text: &str, source: &str, outputs: &OutputSet) -> Result<Self, IdentError> {
        Self::from_table(Table::csv(text, source)?, source, outputs)
    }

    /// The same data from named columns of numbers (as the CSV's header and columns would
    /// give them): row k stands for line k + 2 in messages; `source` names the columns.
    pub fn from_columns(columns: &[(&str, &[f64])], source: &str, outputs: &OutputSet) -> Result<Self, IdentError> {
        Self::from_table(Table::columns(columns, source)?, source, outputs)
    }

    fn from_table(mut table: Table<'_>, source: &str, outputs: &OutputSet) -> Result<Self, IdentError> {
        let file = source.to_string();
        let missing = |name: &str| {
            line_error(
                &file,
                1,
                &format!("missing column `{name}` (the header must contain t and one column per output: t,{outputs})"),
            )
        };
        let t_col = table.col("t").ok_or_else(|| missing("t"))?;
        let out_cols: Vec<usize> = outputs
            .outputs()
            .iter()
            .map(|o| table.col(o.name()).ok_or_else(|| missing(o.name())))
            .collect::<Result<_, _>>()?;
        let state_cols =
            [Output::Theta, Output::Omega2, Output::V1, Output::V3, Output::Depth].map(|o| table.col(o.name()));
        let fill_cols = table.col("fore_fill").zip(table.col("aft_fill"));
        let mut m = Self {
            source: file.clone(),
            outputs: outputs.clone(),
            t: vec![],
            y: vec![],
            fills: None,
            lines: vec![],
            initial: None,
        };
        let mut fills = Vec::new();
        table.rows(|line, num| {
            let t = num(t_col)?;
            if t < 0.0 {
                return Err(line_error(
                    &file,
                    line,
                    &format!("t = {t} s is before the start of the experiment (t = 0)"),
                ));
            }
            if let Some(&prev) = m.t.last().or(m.initial.as_ref().map(|_| &0.0))
                && t <= prev
            {
                return Err(line_error(&file, line, &format!("t = {t} s does not increase (previous row: {prev} s)")));
            }
            let row_fills = fill_cols.map(|(f, a)| Ok::<_, IdentError>((num(f)?, num(a)?))).transpose()?;
            if t == 0.0 {
                let s = state_cols.map(|c| c.map(num).transpose());
                let [theta, omega2, v1, v3, depth] = s;
                m.initial = Some(InitialValues {
                    line,
                    theta: theta?,
                    omega2: omega2?,
                    v1: v1?,
                    v3: v3?,
                    depth: depth?,
                    fills: row_fills,
                });
                return Ok(());
            }
            m.y.push(out_cols.iter().map(|&c| num(c)).collect::<Result<_, _>>()?);
            m.t.push(t);
            m.lines.push(line);
            if let Some(f) = row_fills {
                fills.push(f);
            }
            Ok(())
        })?;
        if m.t.is_empty() {
            return Err(IdentError::NoSamples { file });
        }
        if fill_cols.is_some() {
            m.fills = Some(fills);
        }
        Ok(m)
    }

    /// Number of samples (t > 0).
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples (never true for a value built by this module).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The last sample time (s).
    pub fn last_time(&self) -> f64 {
        *self.t.last().expect("at least one sample")
    }

    /// Fails, naming the line, if a sample lies after `t_end` (the end of the experiment).
    pub fn check_span(&self, t_end: f64) -> Result<(), IdentError> {
        crate::data::samples_end_by(&self.source, &self.t, &self.lines, t_end)
    }

    /// Checks the data's fill columns, if any, against the fills a schedule produces (to
    /// `tol` kg), naming the first sample that disagrees.
    pub fn check_fills(&self, expected: impl Fn(f64) -> (f64, f64), tol: f64, what: &str) -> Result<(), IdentError> {
        crate::data::fills_agree(&self.source, &self.t, &self.lines, self.fills.as_deref(), expected, tol, what)
    }

    /// The same samples with other output values (e.g. noise added).
    pub fn with_outputs(&self, y: Vec<Vec<f64>>) -> Self {
        assert_eq!(y.len(), self.t.len(), "one sample per time");
        Self { y, ..self.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(s: &str) -> OutputSet {
        s.parse().unwrap()
    }

    #[test]
    fn reads_any_outputs_and_the_initial_row() {
        let text = "depth,t,theta,x,speed,fore_fill,aft_fill\n5,0,-0.5,a,0.4,0.7,0.3\n5.2,1,-0.49,b,0.41,0.7,0.3\n";
        let m = ObservedData::from_csv_str(text, "m.csv", &set("theta,depth,speed")).unwrap();
        assert_eq!((m.t.clone(), m.y[0].clone()), (vec![1.0], vec![-0.49, 5.2, 0.41]));
        let i = m.initial.unwrap();
        assert_eq!((i.theta, i.depth, i.omega2, i.fills), (Some(-0.5), Some(5.0), None, Some((0.7, 0.3))));
        assert!(i.full_state().is_none());
    }

    #[test]
    fn bad_files_name_the_line_and_column() {
        let e = ObservedData::from_csv_str("t,theta\n1,0\n", "m.csv", &set("theta,depth")).unwrap_err().to_string();
        assert!(e.contains("m.csv: line 1") && e.contains("`depth`") && e.contains("t,theta,depth"), "{e}");
        let e = ObservedData::from_csv_str("t,theta\n1,0\n2,x\n", "m.csv", &set("theta")).unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("`theta` = `x`"), "{e}");
        let e = ObservedData::from_csv_str("t,theta\n1,0\n1,0\n", "m.csv", &set("theta")).unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("does not increase"), "{e}");
    }
}
