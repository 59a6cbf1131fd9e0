//! The table both measurement readers read: CSV text (a header, then one record per line) or
//! named columns of numbers (as numpy arrays arrive from Python), row by row with one cell
//! reader, so that the two give the same data and the same messages for the same numbers.
//! Rows of columns are numbered as the lines of the CSV they stand for: row k is line k + 2.
use crate::IdentError;

/// The rows under the header.
enum Body<'a> {
    /// CSV records, and the text to count their lines in.
    Csv(csv::Reader<&'a [u8]>, &'a [u8]),
    /// Columns of numbers, all of one length.
    Columns(Vec<&'a [f64]>),
}

/// A table of measurements: its header and its rows.
pub(crate) struct Table<'a> {
    /// The column names.
    pub header: Vec<String>,
    source: &'a str,
    body: Body<'a>,
}

impl<'a> Table<'a> {
    /// CSV text (cells trimmed); `source` names it in errors.
    pub(crate) fn csv(text: &'a str, source: &'a str) -> Result<Self, IdentError> {
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(text.as_bytes());
        let header = rdr.headers().map_err(|e| line_error(source, 1, &e.to_string()))?;
        let header = header.iter().map(str::to_string).collect();
        Ok(Self { header, source, body: Body::Csv(rdr, text.as_bytes()) })
    }

    /// Named columns of equal length; `source` names them in errors.
    pub(crate) fn columns(columns: &'a [(&'a str, &'a [f64])], source: &'a str) -> Result<Self, IdentError> {
        let Some((first, head)) = columns.first() else {
            return Err(line_error(source, 1, "no columns"));
        };
        if let Some((name, c)) = columns.iter().find(|(_, c)| c.len() != head.len()) {
            return Err(line_error(
                source,
                1,
                &format!(
                    "column `{name}` has {} values, `{first}` has {}: columns must be of one length",
                    c.len(),
                    head.len()
                ),
            ));
        }
        let header = columns.iter().map(|(n, _)| n.trim().to_string()).collect();
        Ok(Self { header, source, body: Body::Columns(columns.iter().map(|(_, c)| *c).collect()) })
    }

    /// The index of the column `name`, if the header has it.
    pub(crate) fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Calls `row(line, cell)` for every row in order, where `cell(c)` is the finite number in
    /// column `c` (an error naming the line and the column otherwise); stops at the first error.
    pub(crate) fn rows(
        &mut self,
        mut row: impl FnMut(usize, &dyn Fn(usize) -> Result<f64, IdentError>) -> Result<(), IdentError>,
    ) -> Result<(), IdentError> {
        let (source, header) = (self.source, &self.header);
        let not_finite = |line: usize, c: usize, shown: &str| {
            line_error(source, line, &format!("column `{}` = {shown} is not finite", header[c]))
        };
        match &mut self.body {
            Body::Csv(rdr, text) => {
                // Lines counted from the byte offsets (line feeds before the record), so that
                // files with CRLF endings are numbered as an editor shows them.
                let mut lines = LineCounter::new(text);
                for rec in rdr.records() {
                    let rec = rec.map_err(|e| {
                        let line = e.position().map_or(0, |p| lines.at(p.byte() as usize));
                        line_error(source, line, &csv_message(&e))
                    })?;
                    let line = rec.position().map_or(0, |p| lines.at(p.byte() as usize));
                    let cell = |c: usize| -> Result<f64, IdentError> {
                        let text = rec.get(c).unwrap_or("");
                        let v: f64 = text.parse().map_err(|_| {
                            line_error(source, line, &format!("column `{}` = `{text}` is not a number", header[c]))
                        })?;
                        if v.is_finite() { Ok(v) } else { Err(not_finite(line, c, text)) }
                    };
                    row(line, &cell)?;
                }
            }
            Body::Columns(columns) => {
                for k in 0..columns.first().map_or(0, |c| c.len()) {
                    let line = k + 2;
                    let cell = |c: usize| -> Result<f64, IdentError> {
                        let v = columns[c][k];
                        if v.is_finite() { Ok(v) } else { Err(not_finite(line, c, &format!("{v:?}"))) }
                    };
                    row(line, &cell)?;
                }
            }
        }
        Ok(())
    }
}

/// One-based line numbers of byte offsets, counted forward (offsets only increase).
pub(crate) struct LineCounter<'a> {
    text: &'a [u8],
    offset: usize,
    line: usize,
}

impl<'a> LineCounter<'a> {
    /// A counter at the start of `text` (line 1).
    pub(crate) fn new(text: &'a [u8]) -> Self {
        Self { text, offset: 0, line: 1 }
    }

    pub(crate) fn at(&mut self, byte: usize) -> usize {
        // A record of a CRLF file can start at the line feed of the line before it.
        let mut byte = byte.min(self.text.len());
        while byte < self.text.len() && matches!(self.text[byte], b'\r' | b'\n') {
            byte += 1;
        }
        if byte > self.offset {
            self.line += self.text[self.offset..byte].iter().filter(|&&b| b == b'\n').count();
            self.offset = byte;
        }
        self.line
    }
}

pub(crate) fn line_error(file: &str, line: usize, message: &str) -> IdentError {
    IdentError::Line { file: file.to_string(), line, message: message.to_string() }
}

pub(crate) fn csv_message(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { expected_len, len, .. } => {
            format!("{len} fields, expected {expected_len} (as many as the header)")
        }
        _ => e.to_string().lines().next().unwrap_or("").to_string(),
    }
}

#[cfg(test)]
mod tests {
    use crate::{Measurements, ObservedData};

    /// The CSV text of columns, every number written exactly (`{:?}` reads back bit for bit).
    fn csv(columns: &[(&str, &[f64])]) -> String {
        let mut s = columns.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(",") + "\n";
        for k in 0..columns[0].1.len() {
            s += &columns.iter().map(|(_, c)| format!("{:?}", c[k])).collect::<Vec<_>>().join(",");
            s += "\n";
        }
        s
    }

    #[test]
    fn columns_give_the_data_the_csv_of_the_same_numbers_gives() {
        let t = [0.0, 1.0, 2.5, 4.0];
        let theta = [-0.5, -0.49, 0.1 + 0.2, -1e-300];
        let depth = [2.0, 3.0, 3.5, -0.0];
        let speed = [0.4, 0.41, 0.39, 0.4];
        let om = [0.0, 1e-3, -2e-3, 0.0];
        let fills = [0.76, 0.75, 0.74, 0.73];
        let cols: Vec<(&str, &[f64])> = vec![
            ("t", &t),
            ("theta", &theta),
            ("depth", &depth),
            ("speed", &speed),
            ("omega2", &om),
            ("v1", &speed),
            ("v3", &om),
            ("fore_fill", &fills),
            ("aft_fill", &fills),
        ];
        let text = csv(&cols);
        let outputs = "theta,depth,speed".parse().unwrap();
        let a = ObservedData::from_columns(&cols, "data", &outputs).unwrap();
        let b = ObservedData::from_csv_str(&text, "data", &outputs).unwrap();
        assert_eq!(a, b);
        assert!(a.initial.is_some_and(|i| i.full_state().is_some()));
        assert_eq!(
            Measurements::from_columns(&cols, "data").unwrap(),
            Measurements::from_csv_str(&text, "data").unwrap()
        );
        // The same messages for the same bad numbers: a NaN in the third row, line 4.
        let bad = [0.4, 0.41, f64::NAN, 0.4];
        let cols = [("t", &t[..]), ("omega2", &om[..]), ("v1", &bad[..]), ("v3", &om[..])];
        let e = Measurements::from_columns(&cols, "data").unwrap_err().to_string();
        assert_eq!(e, Measurements::from_csv_str(&csv(&cols), "data").unwrap_err().to_string());
        assert_eq!(e, "data: line 4: column `v1` = NaN is not finite");
        let short = [0.0, 1.0];
        let e = Measurements::from_columns(&[("t", &t[..]), ("v1", &short[..])], "data").unwrap_err().to_string();
        assert!(e.contains("column `v1` has 2 values, `t` has 4"), "{e}");
    }
}
