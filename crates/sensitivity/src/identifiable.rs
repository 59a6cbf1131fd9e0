//! Identifiability: whether the information matrix `F` is numerically non-singular, judged on
//! the normalised matrix `N = D^-1 F D^-1` (`D = sqrt(diag F)`, docs/model.md, "Sensitivities
//! and information"), and otherwise which parameters it cannot see.
use crate::SensitivityError;
use nalgebra::DMatrix;

/// Smallest eigenvalue ratio of the normalised information matrix below which it is singular.
pub const SINGULAR_RATIO: f64 = 1e-12;

/// Checks that the information matrix is numerically non-singular; otherwise the error names
/// the parameters in the directions it cannot see.
///
/// The test is made on the normalised matrix `N = D^-1 F D^-1` (`D = sqrt(diag F)`), whose
/// eigenvalues do not depend on the parameters' units: `lambda_min(N) / lambda_max(N)` below
/// `SINGULAR_RATIO` is singular, and the parameters with a component above 0.1 in the
/// corresponding eigenvectors are named. A parameter with no information at all (zero
/// diagonal) is named directly.
pub fn check_identifiable(f: &DMatrix<f64>, names: &[String]) -> Result<(), SensitivityError> {
    let n = f.nrows();
    if f.iter().any(|v| !v.is_finite()) {
        return Err(SensitivityError::Invalid {
            field: "information matrix",
            value: "non-finite entries".into(),
            reason: "the sensitivities diverged".into(),
        });
    }
    let max_diag = (0..n).map(|i| f[(i, i)]).fold(0.0, f64::max);
    let blind: Vec<String> =
        (0..n).filter(|&i| !(f[(i, i)] > max_diag * 1e-300 && f[(i, i)] > 0.0)).map(|i| names[i].clone()).collect();
    if !blind.is_empty() {
        return Err(SensitivityError::Singular { ratio: 0.0, threshold: SINGULAR_RATIO, involved: blind });
    }
    let d: Vec<f64> = (0..n).map(|i| f[(i, i)].sqrt()).collect();
    let norm = DMatrix::from_fn(n, n, |i, j| f[(i, j)] / (d[i] * d[j]));
    let eig = norm.symmetric_eigen();
    let max = eig.eigenvalues.max();
    // Rounding can leave the smallest eigenvalue of a singular matrix slightly negative.
    let ratio = (eig.eigenvalues.min() / max).max(0.0);
    if ratio < SINGULAR_RATIO {
        let mut involved = Vec::new();
        for k in 0..n {
            if eig.eigenvalues[k] / max < SINGULAR_RATIO {
                for i in 0..n {
                    if eig.eigenvectors[(i, k)].abs() > 0.1 && !involved.contains(&names[i]) {
                        involved.push(names[i].clone());
                    }
                }
            }
        }
        return Err(SensitivityError::Singular { ratio, threshold: SINGULAR_RATIO, involved });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A singular matrix whose smallest eigenvalue rounds below 0 reports the ratio as 0, never
    /// as a negative number.
    #[test]
    fn a_rounded_negative_eigenvalue_ratio_is_printed_as_zero() {
        // F = a a^T + b b^T has rank 2; the smallest eigenvalue of its normalised matrix comes
        // out as -1.1e-16.
        let a = [-0.07679082912728674, 0.00940744288372064, 0.14835939396343056];
        let b = [-0.11713660949173987, 0.295447749253532, 0.000511282795004453];
        let m: Vec<f64> = (0..9).map(|k| a[k / 3] * a[k % 3] + b[k / 3] * b[k % 3]).collect();
        let names: Vec<String> = (0..3).map(|i| format!("p{i}")).collect();
        let e = check_identifiable(&DMatrix::from_row_slice(3, 3, &m), &names).unwrap_err();
        match &e {
            SensitivityError::Singular { ratio, .. } => assert_eq!(*ratio, 0.0),
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("eigenvalue ratio 0 (to rounding) below"), "{e}");
        let e = SensitivityError::Singular { ratio: 0.0, threshold: SINGULAR_RATIO, involved: vec!["p0".into()] };
        assert!(e.to_string().contains("eigenvalue ratio 0 (to rounding) below 1.0e-12"), "{e}");
        let e = SensitivityError::Singular { ratio: 3.25e-15, threshold: SINGULAR_RATIO, involved: vec!["p0".into()] };
        assert!(e.to_string().contains("eigenvalue ratio 3.250e-15 below"), "{e}");
    }

    /// The identifiability test is made on the normalised matrix: a diagonal information of
    /// entries 1e12 and 1 is perfectly conditioned there and passes; a diagonal entry at or
    /// below 1e-300 of the largest is no information and is named; a 2 x 2 normalised matrix
    /// [[1, r], [r, 1]] with 1 - r = 1.5e-12 has the eigenvalue ratio (1 - r) / (1 + r) =
    /// 7.5e-13 below 1e-12 (while the product (1 - r)(1 + r) = 3e-12 is above it) and names both.
    #[test]
    fn identifiability_is_judged_on_the_normalised_matrix() {
        let names: Vec<String> = vec!["p0".into(), "p1".into()];
        let check = |m: [f64; 4]| check_identifiable(&DMatrix::from_row_slice(2, 2, &m), &names);
        assert!(check([1e12, 0.0, 0.0, 1.0]).is_ok());
        for tiny in [1e-300, 1e-310] {
            match check([1.0, 0.0, 0.0, tiny]) {
                Err(SensitivityError::Singular { involved, ratio, .. }) => {
                    assert_eq!((involved, ratio), (vec!["p1".to_string()], 0.0), "{tiny}")
                }
                other => panic!("{tiny}: {other:?}"),
            }
        }
        let r = 1.0 - 1.5e-12;
        match check([1.0, r, r, 1.0]) {
            Err(SensitivityError::Singular { involved, ratio, .. }) => {
                assert_eq!(involved, names);
                assert!((ratio - 7.5e-13).abs() < 1e-15, "{ratio:e}");
            }
            other => panic!("{other:?}"),
        }
        // Named are the parameters of the directions below the ratio, not those of the largest
        // eigenvalue: a well-determined but strongly correlated triple (p2, p3, p4; correlation
        // 0.999, largest eigenvalue 2.998) beside the near-singular pair.
        let names: Vec<String> = (0..5).map(|i| format!("p{i}")).collect();
        let f = DMatrix::from_fn(5, 5, |i, j| match (i, j) {
            _ if i == j => 1.0,
            (0, 1) | (1, 0) => r,
            (2..=4, 2..=4) => 0.999,
            _ => 0.0,
        });
        match check_identifiable(&f, &names) {
            Err(SensitivityError::Singular { involved, .. }) => assert_eq!(involved, vec!["p0", "p1"]),
            other => panic!("{other:?}"),
        }
    }
}
