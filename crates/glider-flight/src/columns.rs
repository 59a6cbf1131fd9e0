//! A flight log from named columns of numbers (a DataFrame's or a dict's arrays in the Python
//! bindings), read as the CSV reader reads the same numbers written as text: the same column
//! names, the same checks, NaN where the file has an empty or `NaN` cell (a required one leaves
//! its sample out and is counted, an ADCP one is "no value"), time stamps made increasing the
//! same way. Errors name the column and the 0-based row.
use super::log::{Assembler, Cell, ColumnMap, FlightLog, Layout, LogError, header_name};

impl FlightLog {
    /// The log of the columns `(name, values)`, all of one length, with the canonical column
    /// names (extra columns are ignored, the first of two equal names is taken);
    /// `source_name` names them in errors. The log equals, bit for bit, what
    /// [`FlightLog::from_csv_str`] reads from the same numbers written exactly as CSV.
    pub fn from_columns(columns: &[(&str, &[f64])], source_name: &str) -> Result<Self, LogError> {
        let n = columns.first().map_or(0, |(_, c)| c.len());
        if let Some((name, c)) = columns.iter().find(|(_, c)| c.len() != n) {
            return Err(LogError::Ragged {
                source_name: source_name.to_string(),
                column: name.to_string(),
                len: c.len(),
                first: columns[0].0.to_string(),
                first_len: n,
            });
        }
        let header: Vec<&str> = columns.iter().enumerate().map(|(k, (name, _))| header_name(k, name)).collect();
        let layout = Layout::find(&header, &ColumnMap::default())
            .map_err(|column| LogError::MissingArray { source_name: source_name.to_string(), column })?;
        let mut rows = Assembler::new(layout, &header);
        for row in 0..n {
            let cell = |col: usize| match columns[col].1[row] {
                x if x.is_nan() => Cell::Missing,
                x => Cell::Number(x),
            };
            rows.push(row, cell).map_err(|r| LogError::BadNumber {
                source_name: source_name.to_string(),
                row,
                column: header[r.col].to_string(),
                value: columns[r.col].1[row],
                expected: r.expected,
            })?;
        }
        rows.finish(source_name).map(|(log, _)| log)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped comet log as its text and its columns (every number parsed as the CSV
    /// reader parses it; an empty cell is NaN).
    fn comet() -> (String, Vec<(String, Vec<f64>)>) {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/comet-2016-174/comet-2016-174.csv");
        let text = std::fs::read_to_string(path).expect("the comet log");
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
        let mut columns: Vec<(String, Vec<f64>)> = header.iter().map(|h| (h.to_string(), Vec::new())).collect();
        for line in lines.filter(|l| !l.is_empty()) {
            for (cell, (_, c)) in line.split(',').zip(columns.iter_mut()) {
                c.push(if cell.is_empty() { f64::NAN } else { cell.parse().expect("a number") });
            }
        }
        (text, columns)
    }

    fn slices(columns: &[(String, Vec<f64>)]) -> Vec<(&str, &[f64])> {
        columns.iter().map(|(n, c)| (n.as_str(), c.as_slice())).collect()
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn the_comet_columns_give_the_csv_log_bit_for_bit() {
        let (text, columns) = comet();
        let csv = FlightLog::from_csv_str(&text, "comet").unwrap();
        let log = FlightLog::from_columns(&slices(&columns), "comet").unwrap();
        assert!(log.len() > 10_000);
        for (a, b) in [
            (&log.time_s, &csv.time_s),
            (&log.pressure_bar, &csv.pressure_bar),
            (&log.pitch_rad, &csv.pitch_rad),
            (&log.buoyancy_change_cc, &csv.buoyancy_change_cc),
            (&log.density_kg_m3, &csv.density_kg_m3),
        ] {
            assert_eq!(bits(a), bits(b));
        }
        let adcp =
            |l: &FlightLog| l.u_adcp_m_s.as_ref().unwrap().iter().map(|u| u.map(f64::to_bits)).collect::<Vec<_>>();
        assert_eq!(adcp(&log), adcp(&csv));
        assert!(adcp(&log).iter().any(Option::is_none) && adcp(&log).iter().any(Option::is_some));
        assert_eq!(log, csv);
    }

    #[test]
    fn nan_clock_steps_and_extra_columns_as_in_the_csv_reader() {
        let t = [1.0, 2.0, 2.0, 3.0, 4.0, 2.5, 3.5, 4.5, 5.0, 6.0];
        let mut p: Vec<f64> = (1..=10).map(|k| k as f64 * 0.1).collect();
        p[8] = f64::NAN;
        let u = [f64::NAN, 0.3, f64::NAN, 0.31, 0.0, 0.2, 0.2, f64::NAN, 0.3, -0.0];
        let (pitch, dv, rho, note) = ([-0.4; 10], [-200.0; 10], [1005.0; 10], [7.0; 10]);
        let columns = [
            ("note", &note[..]),
            (" time_s", &t[..]),
            ("pressure_bar", &p),
            ("pitch_rad", &pitch),
            ("buoyancy_change_cc", &dv),
            ("density_kg_m3", &rho),
            ("u_adcp_m_s", &u),
            ("time_s", &note),
        ];
        let log = FlightLog::from_columns(&columns, "data").unwrap();
        let mut text = columns.iter().map(|(n, _)| n.trim()).collect::<Vec<_>>().join(",");
        for i in 0..10 {
            let cell = |k: usize| {
                let x = columns[k].1[i];
                if x.is_nan() && k == 6 { String::new() } else { format!("{x:?}") }
            };
            text += &format!("\n{}", (0..columns.len()).map(cell).collect::<Vec<_>>().join(","));
        }
        let csv = FlightLog::from_csv_str(&text, "data").unwrap();
        assert_eq!(log.time_s, [1.0, 2.0, 3.0, 4.0, 4.5, 6.0]);
        assert_eq!(log.u_adcp_m_s.as_ref().unwrap()[0], None);
        assert_eq!(log.u_adcp_m_s.as_ref().unwrap()[5].map(f64::to_bits), Some((-0.0f64).to_bits()));
        assert_eq!(log, csv);
    }

    #[test]
    fn bad_columns_are_clear_errors() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let (p, pitch, dv, rho) = ([0.1; 4], [-0.4; 4], [-200.0; 4], [1005.0; 4]);
        let good = [
            ("time_s", &t[..]),
            ("pressure_bar", &p[..]),
            ("pitch_rad", &pitch[..]),
            ("buoyancy_change_cc", &dv[..]),
            ("density_kg_m3", &rho[..]),
        ];
        assert_eq!(FlightLog::from_columns(&good, "data").unwrap().len(), 4);
        let error = |columns: &[(&str, &[f64])]| FlightLog::from_columns(columns, "data").unwrap_err().to_string();

        let mut short = good;
        short[2].1 = &pitch[..3];
        assert_eq!(error(&short), "data: column `pitch_rad` has 3 values, `time_s` has 4");

        assert_eq!(
            error(&[good[0], good[1], good[3], good[4]]),
            "data: missing column `pitch_rad` (need time_s, pressure_bar, pitch_rad, buoyancy_change_cc, \
             density_kg_m3; u_adcp_m_s, battery_position_m optional)"
        );
        assert!(error(&[]).starts_with("data: missing column `time_s`"));

        // Time going backwards is repaired as in a file (a clock step); a log that only goes
        // backwards keeps its first sample, too few to fit.
        let back = [3.0, 2.0, 1.0, 0.0];
        let mut decreasing = good;
        decreasing[0].1 = &back;
        assert_eq!(
            error(&decreasing),
            "data: 1 usable samples (need at least 3; 0 left out for empty or NaN cells, 0 for repeating a time \
             stamp, 3 after the clock stepped back)"
        );

        let steep = [-0.4, -0.4, 1.6, -0.4];
        let mut bad = good;
        bad[2].1 = &steep;
        assert_eq!(error(&bad), "data: row 2, column `pitch_rad`: `1.6` must be in (-pi/2, pi/2) rad");
        let inf = [0.1, f64::INFINITY, 0.1, 0.1];
        let mut bad = good;
        bad[1].1 = &inf;
        assert_eq!(error(&bad), "data: row 1, column `pressure_bar`: `inf` is not finite");
        let negative = [0.3, -0.1, 0.3, 0.3];
        let with_adcp = [good[0], good[1], good[2], good[3], good[4], ("u_adcp_m_s", &negative[..])];
        assert_eq!(error(&with_adcp), "data: row 1, column `u_adcp_m_s`: `-0.1` must be a speed >= 0 m/s or empty");
        let far = [0.01, 0.02, 0.6, 0.03];
        let with_battery = [good[0], good[1], good[2], good[3], good[4], ("battery_position_m", &far[..])];
        assert_eq!(
            error(&with_battery),
            "data: row 2, column `battery_position_m`: `0.6` is a battery position outside -0.5..=0.5 m"
        );
        let inf = [0.01, f64::NEG_INFINITY, 0.02, 0.03];
        let with_battery = [good[0], good[1], good[2], good[3], good[4], ("battery_position_m", &inf[..])];
        assert_eq!(error(&with_battery), "data: row 1, column `battery_position_m`: `-inf` is not finite");
    }

    /// The battery column as numbers: the CSV reader's log from the same numbers, a NaN leaving
    /// its sample out and counted.
    #[test]
    fn the_battery_column_as_in_the_csv_reader() {
        let t = [1.0, 2.0, 3.0, 4.0, 5.0];
        let (p, pitch, dv, rho) = ([0.1; 5], [-0.4; 5], [-200.0; 5], [1005.0; 5]);
        let b = [0.0016093570748770803, f64::NAN, -0.0254, 0.5, -0.5];
        let columns = [
            ("battery_position_m", &b[..]),
            ("time_s", &t[..]),
            ("pressure_bar", &p[..]),
            ("pitch_rad", &pitch[..]),
            ("buoyancy_change_cc", &dv[..]),
            ("density_kg_m3", &rho[..]),
        ];
        let log = FlightLog::from_columns(&columns, "data").unwrap();
        assert_eq!(log.time_s, [1.0, 3.0, 4.0, 5.0]);
        assert_eq!(bits(log.battery_position_m.as_ref().unwrap()), bits(&[b[0], b[2], b[3], b[4]]));
        let mut text = columns.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(",");
        for i in 0..5 {
            text += &format!("\n{}", columns.iter().map(|(_, c)| format!("{:?}", c[i])).collect::<Vec<_>>().join(","));
        }
        assert_eq!(FlightLog::from_csv_str(&text, "data").unwrap(), log);
        assert_eq!(FlightLog::from_columns(&columns[1..], "data").unwrap().battery_position_m, None);
    }
}
