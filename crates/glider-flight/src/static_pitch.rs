//! The static pitch relation of gliderflight's `glidertrim` (Merckelbach et al. 2019): the
//! pitch a Slocum holds, as a linear function of its pump volume and battery position,
//!
//! ```text
//! tan(theta) = T1 V_b + T2 x_b + T3 (+ T4 p)
//! ```
//!
//! fitted by linear least squares on the samples with |theta| above a threshold (11 deg in
//! glidertrim: the inflections and the surface are left out). It is the baseline a dynamic
//! pitch model has to beat. glidertrim converts the battery position with 2.56e-2 m per inch
//! (an inch is 2.54e-2 m) and the pressure with 1e-3 per bar; here x_b is in metres and p in
//! bar, which changes T2 and T4 by those factors and nothing else.
use lsq_solver::{LeastSquares, NalgebraSvd};
use nalgebra::{DMatrix, DVector};

/// The fitted relation.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticPitch {
    /// T1 (1/m^3), T2 (1/m), T3 (-) and, with the pressure term, T4 (1/bar).
    pub coefficients: Vec<f64>,
    /// rms of theta_model - theta over the fitted samples (rad), theta_model = atan(...).
    pub rms_rad: f64,
    /// Samples fitted.
    pub samples: usize,
}

impl StaticPitch {
    /// The pitch the relation gives (rad) for pump volume `v_b` (m^3), battery position `x_b`
    /// (m) and pressure `p` (bar).
    pub fn pitch(&self, v_b: f64, x_b: f64, p: f64) -> f64 {
        let c = &self.coefficients;
        let t = c[0] * v_b + c[1] * x_b + c[2] + c.get(3).map_or(0.0, |t4| t4 * p);
        t.atan()
    }
}

/// Fits the relation on the samples whose |pitch| exceeds `min_pitch_rad` and whose values are
/// finite; `with_pressure` adds the term T4 p. `None` if fewer samples than coefficients or
/// the columns are linearly dependent (a battery that never moves).
pub fn fit_static_pitch(
    pitch_rad: &[f64],
    v_b_m3: &[f64],
    battery_m: &[f64],
    pressure_bar: &[f64],
    min_pitch_rad: f64,
    with_pressure: bool,
) -> Option<StaticPitch> {
    let rows: Vec<usize> = (0..pitch_rad.len())
        .filter(|&i| {
            pitch_rad[i].abs() > min_pitch_rad
                && [pitch_rad[i], v_b_m3[i], battery_m[i], pressure_bar[i]].iter().all(|v| v.is_finite())
        })
        .collect();
    let n = if with_pressure { 4 } else { 3 };
    if rows.len() <= n {
        return None;
    }
    let a = DMatrix::from_fn(rows.len(), n, |r, c| {
        let i = rows[r];
        [v_b_m3[i], battery_m[i], 1.0, pressure_bar[i]][c]
    });
    let b = DVector::from_iterator(rows.len(), rows.iter().map(|&i| pitch_rad[i].tan()));
    // The workspace's least-squares solver, with its rank test (a battery that never moves).
    let x = NalgebraSvd::new().solve(&a, &b, &["T1", "T2", "T3", "T4"][..n]).ok()?.x;
    let coefficients: Vec<f64> = x.iter().copied().collect();
    let fit = StaticPitch { coefficients, rms_rad: 0.0, samples: rows.len() };
    let sq: f64 =
        rows.iter().map(|&i| (fit.pitch(v_b_m3[i], battery_m[i], pressure_bar[i]) - pitch_rad[i]).powi(2)).sum();
    Some(StaticPitch { rms_rad: (sq / rows.len() as f64).sqrt(), ..fit })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pitches made by a known relation are fitted back exactly, with and without the pressure
    /// term; samples at small pitch are left out; a battery that never moves is no fit.
    #[test]
    fn a_known_relation_is_recovered() {
        let (t1, t2, t3, t4) = (1500.0, -20.0, 0.05, 0.01);
        let (mut pitch, mut vb, mut xb, mut p) = (vec![], vec![], vec![], vec![]);
        for i in 0..200 {
            let s = i as f64;
            let v = if i % 40 < 20 { -230e-6 } else { 230e-6 } + 1e-6 * (s * 0.3).sin();
            let x = 0.01 * (s * 0.17).cos();
            let pr = 2.0 + (s * 0.05).sin();
            vb.push(v);
            xb.push(x);
            p.push(pr);
            pitch.push((t1 * v + t2 * x + t3 + t4 * pr).atan());
        }
        pitch[7] = 0.01; // below the threshold: left out
        let threshold = 11f64.to_radians();
        let f = fit_static_pitch(&pitch, &vb, &xb, &p, threshold, true).expect("fits");
        assert_eq!(f.samples, pitch.iter().filter(|t| t.abs() > threshold).count());
        assert!(f.samples > 100 && f.samples < 199);
        for (c, e) in f.coefficients.iter().zip([t1, t2, t3, t4]) {
            assert!((c - e).abs() < 1e-9 * e.abs(), "{c} vs {e}");
        }
        assert!(f.rms_rad < 1e-12);
        let still = vec![0.0; xb.len()];
        assert!(fit_static_pitch(&pitch, &vb, &still, &p, 0.2, false).is_none());
    }
}
