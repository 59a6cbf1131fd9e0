//! The measurement file `meas.csv` (the `glider identify` interface): header with at least
//! `t,omega2,v1,v3` (any order, extra columns allowed), one row per sample, times increasing.
//!
//! A row at t = 0 is not a sample (the initial state is known, S(0) = 0) but it is kept as the
//! [`InitialRow`]: with the optional columns `theta`, `fore_fill`, `aft_fill` (as written by
//! `glider simulate`) it gives the initial state and fills. A `theta` column, when present, is
//! read for every row. Every problem (missing column, unparsable or non-finite value,
//! non-increasing or negative time, sample after the end of the experiment) is an error naming
//! the file and the one-based line (the header is line 1).
use crate::IdentError;
use crate::table::{Table, line_error};
use std::path::Path;

/// The required columns.
pub const REQUIRED: [&str; 4] = ["t", "omega2", "v1", "v3"];

/// The row at t = 0, if the file has one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialRow {
    /// One-based line in the file.
    pub line: usize,
    /// Omega2, v1, v3 at t = 0 [rad/s, m/s, m/s].
    pub y: [f64; 3],
    /// theta at t = 0 (rad), if the file has a `theta` column.
    pub theta: Option<f64>,
    /// Fore and aft fills at t = 0 (kg), if the file has `fore_fill` and `aft_fill`.
    pub fills: Option<(f64, f64)>,
}

/// Measured outputs `(Omega2, v1, v3)` at the sample times t > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurements {
    /// Where the data came from (for messages).
    pub source: String,
    /// Sample times (s), strictly increasing, all > 0.
    pub t: Vec<f64>,
    /// Omega2 [rad/s], v1, v3 [m/s] at each sample time.
    pub y: Vec<[f64; 3]>,
    /// Measured pitch theta (rad) at each sample time, if the file has a `theta` column.
    pub theta: Option<Vec<f64>>,
    /// Fore and aft fills (kg) at each sample time, if the file has `fore_fill` and `aft_fill`
    /// (a `glider simulate` trajectory has them), to check the data against a schedule.
    pub fills: Option<Vec<(f64, f64)>>,
    /// One-based line of each sample in the file (for messages).
    pub lines: Vec<usize>,
    /// The row at t = 0, if any.
    pub initial: Option<InitialRow>,
}

impl Measurements {
    /// Samples built in memory (e.g. synthetic data); `t` strictly increasing and positive,
    /// lines numbered as if row `k` were on line `k + 2`.
    pub fn new(t: Vec<f64>, y: Vec<[f64; 3]>) -> Result<Self, IdentError> {
        if t.len() != y.len() {
            return Err(IdentError::Invalid {
                field: "measurements",
                value: format!("{} times, {} samples", t.len(), y.len()),
                reason: "need one sample per time".into(),
            });
        }
        let source = "<data>".to_string();
        let lines: Vec<usize> = (0..t.len()).map(|k| k + 2).collect();
        for k in 0..t.len() {
            let prev = if k == 0 { 0.0 } else { t[k - 1] };
            check_row(&source, lines[k], t[k], &y[k], prev, k == 0)?;
        }
        if t.is_empty() {
            return Err(IdentError::NoSamples { file: source });
        }
        Ok(Self { source, t, y, theta: None, fills: None, lines, initial: None })
    }

    /// Reads a measurement file.
    pub fn from_csv_path(path: &Path) -> Result<Self, IdentError> {
        let source = path.display().to_string();
        let text = ballast_actuator::read_text(path)
            .map_err(|e| IdentError::Io { file: source.clone(), message: e.to_string() })?;
        Self::from_csv_str(&text, &source)
    }

    /// Parses CSV text; `source` names the file in errors.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self, IdentError> {
        Self::from_table(Table::csv(text, source)?, source)
    }

    /// The same measurements from named columns of numbers (as the CSV's header and columns
    /// would give them): row k stands for line k + 2 in messages; `source` names the columns.
    pub fn from_columns(columns: &[(&str, &[f64])], source: &str) -> Result<Self, IdentError> {
        Self::from_table(Table::columns(columns, source)?, source)
    }

    fn from_table(mut table: Table<'_>, source: &str) -> Result<Self, IdentError> {
        let file = source.to_string();
        let mut idx = [0usize; 4];
        for (i, name) in REQUIRED.into_iter().enumerate() {
            idx[i] = table.col(name).ok_or(IdentError::MissingColumn { file: file.clone(), column: name })?;
        }
        let theta_col = table.col("theta");
        let fill_cols = table.col("fore_fill").zip(table.col("aft_fill"));
        let mut m =
            Self { source: file.clone(), t: vec![], y: vec![], theta: None, fills: None, lines: vec![], initial: None };
        let mut theta = Vec::new();
        let mut fills = Vec::new();
        let mut prev_t: Option<f64> = None;
        table.rows(|line, num| {
            let t = num(idx[0])?;
            let y = [num(idx[1])?, num(idx[2])?, num(idx[3])?];
            let th = theta_col.map(num).transpose()?;
            check_row(&file, line, t, &y, prev_t.unwrap_or(0.0), prev_t.is_none())?;
            prev_t = Some(t);
            let row_fills = match fill_cols {
                Some((f, a)) => Some((num(f)?, num(a)?)),
                None => None,
            };
            if t == 0.0 {
                m.initial = Some(InitialRow { line, y, theta: th, fills: row_fills });
                return Ok(());
            }
            if let Some(f) = row_fills {
                fills.push(f);
            }
            m.t.push(t);
            m.y.push(y);
            m.lines.push(line);
            if let Some(th) = th {
                theta.push(th);
            }
            Ok(())
        })?;
        if m.t.is_empty() {
            return Err(IdentError::NoSamples { file });
        }
        if theta_col.is_some() {
            m.theta = Some(theta);
        }
        if fill_cols.is_some() {
            m.fills = Some(fills);
        }
        Ok(m)
    }

    /// Checks the data's fill columns, if any, against the fills a schedule produces (to
    /// `tol` kg): data from another schedule, or a schedule started from other fills, fail
    /// naming the first sample that disagrees.
    pub fn check_fills(&self, expected: impl Fn(f64) -> (f64, f64), tol: f64, what: &str) -> Result<(), IdentError> {
        fills_agree(&self.source, &self.t, &self.lines, self.fills.as_deref(), expected, tol, what)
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
        samples_end_by(&self.source, &self.t, &self.lines, t_end)
    }

    /// The same samples with other output values (e.g. noise added), keeping times and lines.
    pub fn with_outputs(&self, y: Vec<[f64; 3]>) -> Self {
        assert_eq!(y.len(), self.t.len(), "one output triple per sample");
        Self { y, ..self.clone() }
    }
}

/// Fails, naming the line, if a sample time of `t` lies after `t_end` (shared by the data types).
pub(crate) fn samples_end_by(source: &str, t: &[f64], lines: &[usize], t_end: f64) -> Result<(), IdentError> {
    let tiny = 1e-12 * t_end.abs().max(1.0);
    match t.iter().position(|&t| t > t_end + tiny) {
        Some(k) => Err(line_error(
            source,
            lines[k],
            &format!("sample at t = {} s is after the end of the experiment ({t_end} s)", t[k]),
        )),
        None => Ok(()),
    }
}

/// Checks fill columns, if any, against the fills a schedule produces (to `tol` kg), naming the
/// first sample that disagrees (shared by the data types).
pub(crate) fn fills_agree(
    source: &str,
    t: &[f64],
    lines: &[usize],
    fills: Option<&[(f64, f64)]>,
    expected: impl Fn(f64) -> (f64, f64),
    tol: f64,
    what: &str,
) -> Result<(), IdentError> {
    let Some(fills) = fills else { return Ok(()) };
    for (k, &(f, a)) in fills.iter().enumerate() {
        let (ef, ea) = expected(t[k]);
        if (f - ef).abs() > tol || (a - ea).abs() > tol {
            let message = format!(
                "fills ({f}, {a}) kg at t = {} s, but {what} gives ({ef:.6}, {ea:.6}) kg: the data come from another input",
                t[k]
            );
            return Err(line_error(source, lines[k], &message));
        }
    }
    Ok(())
}

fn check_row(file: &str, line: usize, t: f64, y: &[f64; 3], prev: f64, first: bool) -> Result<(), IdentError> {
    if !t.is_finite() || y.iter().any(|v| !v.is_finite()) {
        return Err(line_error(file, line, "values must be finite numbers"));
    }
    if t < 0.0 {
        return Err(line_error(file, line, &format!("t = {t} s is before the start of the experiment (t = 0)")));
    }
    if !first && t <= prev {
        return Err(line_error(file, line, &format!("t = {t} s does not increase (previous row: {prev} s)")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        Measurements::from_csv_str(text, "m.csv").unwrap_err().to_string()
    }

    #[test]
    fn reads_columns_in_any_order_with_an_initial_row() {
        let text = "v3,t,extra,omega2,v1,theta,fore_fill,aft_fill\n\
                    0.01,0,x,0,0.4,-0.5,0.7,0.3\n0.02,1,y,0.001,0.41,-0.49,0.71,0.3\n0.03,2,z,0.002,0.42,-0.48,0.72,0.3\n";
        let m = Measurements::from_csv_str(text, "m.csv").unwrap();
        assert_eq!(m.t, vec![1.0, 2.0]);
        assert_eq!(m.y[1], [0.002, 0.42, 0.03]);
        assert_eq!(m.lines, vec![3, 4]);
        assert_eq!(m.theta, Some(vec![-0.49, -0.48]));
        let i = m.initial.unwrap();
        assert_eq!((i.line, i.y, i.theta, i.fills), (2, [0.0, 0.4, 0.01], Some(-0.5), Some((0.7, 0.3))));
    }

    #[test]
    fn bad_files_name_the_line() {
        let e = err("t,omega2,v1\n1,0,0.4\n");
        assert!(e.contains("m.csv") && e.contains("line 1") && e.contains("`v3`"), "{e}");
        let e = err("t,omega2,v1,v3\n1,0,0.4,0\n1,0,0.4,0\n");
        assert!(e.contains("line 3") && e.contains("does not increase"), "{e}");
        let e = err("t,omega2,v1,v3\n1,0,0.4,0\n2,0,NaN,0\n");
        assert!(e.contains("line 3") && e.contains("v1"), "{e}");
        let e = err("t,omega2,v1,v3\n1,0,0.4,0\n2,0,abc,0\n");
        assert!(e.contains("line 3") && e.contains("`abc`"), "{e}");
        let e = err("t,omega2,v1,v3\n-1,0,0.4,0\n");
        assert!(e.contains("line 2") && e.contains("before the start"), "{e}");
        let e = err("t,omega2,v1,v3\n1,0,0.4,0\n2,0,0.4\n");
        assert!(e.contains("line 3") && e.contains("fields"), "{e}");
        let e = err("t,omega2,v1,v3\n0,0,0.4,0\n");
        assert!(e.contains("no samples"), "{e}");
        let m = Measurements::from_csv_str("t,omega2,v1,v3\n1,0,0.4,0\n5,0,0.4,0\n", "m.csv").unwrap();
        let e = m.check_span(4.0).unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("after the end"), "{e}");
        assert!(m.check_span(5.0).is_ok());
    }

    /// Files with CRLF endings (spreadsheets, Python's csv module) are numbered as with LF.
    #[test]
    fn crlf_files_name_the_same_lines() {
        let e = err("t,omega2,v1,v3\r\n1,0,0.4,0\r\n2,0,abc,0\r\n");
        assert!(e.contains("line 3") && e.contains("`abc`"), "{e}");
        let e = err("t,omega2,v1,v3\r\n1,0,0.4,0\r\n1,0,0.4,0\r\n");
        assert!(e.contains("line 3") && e.contains("does not increase"), "{e}");
    }

    /// The fill columns are kept and checked against the fills a schedule gives.
    #[test]
    fn fill_columns_are_checked_against_a_schedule() {
        let text = "t,omega2,v1,v3,fore_fill,aft_fill\n0,0,0.4,0,0.5,0.5\n1,0,0.4,0,0.5,0.5\n2,0,0.4,0,0.6,0.4\n";
        let m = Measurements::from_csv_str(text, "m.csv").unwrap();
        assert_eq!(m.fills, Some(vec![(0.5, 0.5), (0.6, 0.4)]));
        assert!(m.check_fills(|t| if t < 1.5 { (0.5, 0.5) } else { (0.6, 0.4) }, 1e-9, "the schedule").is_ok());
        let e = m.check_fills(|_| (0.5, 0.5), 1e-9, "the schedule").unwrap_err().to_string();
        assert!(e.contains("line 4") && e.contains("another input"), "{e}");
        let plain = Measurements::from_csv_str("t,omega2,v1,v3\n1,0,0.4,0\n", "m.csv").unwrap();
        assert!(plain.fills.is_none() && plain.check_fills(|_| (0.0, 0.0), 1e-9, "x").is_ok());
    }
}
