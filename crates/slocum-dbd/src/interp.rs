//! Linear interpolation in time, as a time base is put onto another (dbdreader's `get_sync`,
//! numpy's `interp`).

/// What an interpolated series gives outside the times it has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outside {
    /// NaN (an empty cell in CSV): dbdreader's `get_sync`.
    Nan,
    /// The first or last value held (numpy's `interp` default).
    Hold,
}

/// `v(t)` at the times `at`, linear between neighbours: for `t[j] <= x < t[j+1]`,
/// `v[j] + (v[j+1] - v[j]) / (t[j+1] - t[j]) (x - t[j])`, and `v` at the last time itself.
/// `t` must be non-decreasing; `at` need not be. An empty series gives NaN everywhere.
pub fn interpolate(t: &[f64], v: &[f64], at: &[f64], outside: Outside) -> Vec<f64> {
    assert_eq!(t.len(), v.len(), "times and values of one series");
    let n = t.len();
    at.iter()
        .map(|&x| {
            if n == 0 || x.is_nan() {
                return f64::NAN;
            }
            if x < t[0] || x > t[n - 1] {
                return match outside {
                    Outside::Nan => f64::NAN,
                    Outside::Hold if x < t[0] => v[0],
                    Outside::Hold => v[n - 1],
                };
            }
            let j = t.partition_point(|&ti| ti <= x) - 1;
            if j + 1 == n {
                return v[n - 1];
            }
            let slope = (v[j + 1] - v[j]) / (t[j + 1] - t[j]);
            slope * (x - t[j]) + v[j]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn ends_and_nodes() {
        let (t, v) = ([0.0, 1.0, 3.0], [1.0, 3.0, 7.0]);
        assert_eq!(
            interpolate(&t, &v, &[-1.0, 0.0, 0.5, 2.0, 3.0, 4.0], Outside::Hold),
            vec![1.0, 1.0, 2.0, 5.0, 7.0, 7.0]
        );
        let nan = interpolate(&t, &v, &[-1.0, 4.0], Outside::Nan);
        assert!(nan.iter().all(|x| x.is_nan()));
    }

    proptest! {
        /// A straight line is reproduced exactly (to rounding) anywhere between its samples.
        #[test]
        fn lines_are_exact(a in -10.0f64..10.0, b in -10.0f64..10.0, mut t in proptest::collection::vec(0.0f64..100.0, 2..20), x in 0.0f64..1.0) {
            t.sort_by(f64::total_cmp);
            t.dedup();
            prop_assume!(t.len() >= 2);
            let v: Vec<f64> = t.iter().map(|&ti| a + b * ti).collect();
            let xi = t[0] + x * (t[t.len() - 1] - t[0]);
            let y = interpolate(&t, &v, &[xi], Outside::Nan)[0];
            prop_assert!((y - (a + b * xi)).abs() <= 1e-9 * (1.0 + (a + b * xi).abs()));
        }
    }
}
