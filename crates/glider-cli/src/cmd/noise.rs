//! `glider simulate --noise`: seeded white Gaussian measurement noise on chosen CSV columns,
//! so that a simulated run reads like a logger's file (`y_k = y(t_k) + sigma e_k`, `e_k`
//! independent standard normals from `--seed`, drawn row by row in column order).
use anyhow::{Result, bail};
use lsq_ident::NormalStream;

/// The noise of one run: which columns, how much, and the stream it is drawn from.
#[derive(Debug, Clone)]
pub struct ColumnNoise {
    /// (column index in the row, standard deviation).
    picks: Vec<(usize, f64)>,
    /// Whether the clean values are appended as `<name>_clean` columns.
    keep_clean: bool,
    normals: NormalStream,
}

impl ColumnNoise {
    /// Noise of `sigma` (one per name of `columns`) on the columns of `header`; `t` has none.
    pub fn new(header: &str, columns: &[String], sigma: &[f64], seed: u64, keep_clean: bool) -> Result<Self> {
        if columns.len() != sigma.len() {
            bail!(
                "--noise has {} values for the {} columns of --noise-columns ({}): give one standard deviation per column",
                sigma.len(),
                columns.len(),
                columns.join(",")
            );
        }
        let names: Vec<&str> = header.split(',').collect();
        let mut picks = Vec::with_capacity(columns.len());
        for (name, &s) in columns.iter().zip(sigma) {
            let Some(i) = names.iter().position(|n| n == name).filter(|&i| i > 0) else {
                bail!("--noise-columns {name}: not a noisy column; choose from {}", names[1..].join(","));
            };
            if picks.iter().any(|&(j, _)| j == i) {
                bail!("--noise-columns {name}: named twice");
            }
            if !(s.is_finite() && s >= 0.0) {
                bail!("--noise {s} for {name}: must be a finite standard deviation >= 0 (in the column's unit)");
            }
            picks.push((i, s));
        }
        Ok(Self { picks, keep_clean, normals: NormalStream::new(seed) })
    }

    /// The header with the `<name>_clean` columns when they are kept.
    pub fn header(&self, header: &str) -> String {
        let names: Vec<&str> = header.split(',').collect();
        let mut h = header.to_string();
        if self.keep_clean {
            for &(i, _) in &self.picks {
                h.push_str(&format!(",{}_clean", names[i]));
            }
        }
        h
    }

    /// Adds the noise to one row in place (and appends its clean values when they are kept).
    pub fn apply(&mut self, row: &mut Vec<f64>) {
        let clean: Vec<f64> = self.picks.iter().map(|&(i, _)| row[i]).collect();
        for &(i, s) in &self.picks {
            row[i] += s * self.normals.next().expect("the normal stream is endless");
        }
        if self.keep_clean {
            row.extend(clean);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "t,x,z,theta,omega2,v1,v3";

    fn names(s: &str) -> Vec<String> {
        s.split(',').map(str::to_string).collect()
    }

    #[test]
    fn noise_has_its_standard_deviation_and_its_seed() {
        let mut n = ColumnNoise::new(HEADER, &names("omega2,v3"), &[1e-3, 5e-3], 7, true).unwrap();
        assert_eq!(n.header(HEADER), "t,x,z,theta,omega2,v1,v3,omega2_clean,v3_clean");
        let rows = 40_000;
        let (mut s4, mut s6) = (0.0, 0.0);
        for _ in 0..rows {
            let mut row = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
            n.apply(&mut row);
            assert_eq!(row.len(), 9);
            assert_eq!(
                (row[0], row[1], row[5], row[7], row[8]),
                (1.0, 2.0, 6.0, 5.0, 7.0),
                "only the named columns move"
            );
            s4 += (row[4] - 5.0).powi(2);
            s6 += (row[6] - 7.0).powi(2);
        }
        // A sample standard deviation of n normals has relative sd 1/sqrt(2n) = 3.5e-3; 5 of them.
        let tol = 5.0 / (2.0 * rows as f64).sqrt();
        assert!(((s4 / rows as f64).sqrt() / 1e-3 - 1.0).abs() < tol);
        assert!(((s6 / rows as f64).sqrt() / 5e-3 - 1.0).abs() < tol);
        // The same seed gives the same noise: the stream is lsq-ident's, value for value.
        let mut again = ColumnNoise::new(HEADER, &names("omega2,v3"), &[1.0, 1.0], 7, false).unwrap();
        let mut row = vec![0.0; 7];
        again.apply(&mut row);
        let z = lsq_ident::standard_normals(7, 2);
        assert_eq!((row[4], row[6]), (z[0], z[1]));
    }

    #[test]
    fn bad_requests_name_the_flag() {
        let e = |c: &str, s: &[f64]| ColumnNoise::new(HEADER, &names(c), s, 1, false).unwrap_err().to_string();
        assert!(e("omega2,v1", &[1e-3]).contains("--noise has 1 values for the 2 columns"));
        assert!(e("t", &[1e-3]).contains("--noise-columns t: not a noisy column"));
        assert!(e("depth", &[1e-3]).contains("--noise-columns depth: not a noisy column; choose from x,z,theta"));
        assert!(e("v1,v1", &[1e-3, 1e-3]).contains("named twice"));
        assert!(e("v1", &[f64::NAN]).contains("--noise NaN for v1: must be a finite standard deviation"));
        assert!(e("v1", &[-1.0]).contains("must be a finite standard deviation >= 0"));
    }
}
