//! Design criteria on the Fisher information (docs/model.md, "Sensitivities and information"):
//!
//! * A-optimal (default): `J_A = sum_i (F^-1)_ii / s_i^2`, `s_i = max(|p_i|, 1)`, the summed
//!   squared relative Cramer-Rao bounds (absolute for parameters whose value is below 1);
//! * D-optimal: `J_D = -ln det F`;
//! * E-optimal: `J_E = 1 / lambda_min(F)`.
//!
//! All three are smaller for better experiments. A singular information matrix is an error
//! that names the parameters that cannot be identified.
use crate::identifiable::{SINGULAR_RATIO, check_identifiable};
use crate::{FisherInfo, SensitivityError};
use nalgebra::DMatrix;

/// A scalar cost of an information matrix: smaller is better.
pub trait DesignCriterion: Send + Sync {
    /// Short name (`a_optimal`, ...).
    fn name(&self) -> &'static str;
    /// The cost of the information `fim`.
    fn cost(&self, fim: &FisherInfo) -> Result<f64, SensitivityError>;
    /// The derivative of the cost along a change `d_fim` of the information (exact, from the
    /// derivative of the matrix function).
    fn derivative(&self, fim: &FisherInfo, d_fim: &DMatrix<f64>) -> Result<f64, SensitivityError>;
}

/// A-optimal criterion with the report's scaling `s_i = max(|p_i|, 1)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AOptimal;

/// D-optimal criterion `-ln det F`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DOptimal;

/// E-optimal criterion `1 / lambda_min(F)`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EOptimal;

impl DesignCriterion for AOptimal {
    fn name(&self) -> &'static str {
        "a_optimal"
    }
    fn cost(&self, fim: &FisherInfo) -> Result<f64, SensitivityError> {
        let c = fim.covariance()?;
        Ok(fim.nominal.iter().enumerate().map(|(i, p)| c[(i, i)] / p.abs().max(1.0).powi(2)).sum())
    }
    /// d(F^-1) = -F^-1 dF F^-1.
    fn derivative(&self, fim: &FisherInfo, d_fim: &DMatrix<f64>) -> Result<f64, SensitivityError> {
        let c = fim.covariance()?;
        let m = &c * d_fim * &c;
        Ok(-fim.nominal.iter().enumerate().map(|(i, p)| m[(i, i)] / p.abs().max(1.0).powi(2)).sum::<f64>())
    }
}

impl DesignCriterion for DOptimal {
    fn name(&self) -> &'static str {
        "d_optimal"
    }
    fn cost(&self, fim: &FisherInfo) -> Result<f64, SensitivityError> {
        check_identifiable(&fim.matrix, &fim.names)?;
        // ln det F = ln det(D N D) = 2 sum ln d_i + ln det N, N normalised.
        let d: Vec<f64> = (0..fim.matrix.nrows()).map(|i| fim.matrix[(i, i)].sqrt()).collect();
        let n = DMatrix::from_fn(d.len(), d.len(), |i, j| fim.matrix[(i, j)] / (d[i] * d[j]));
        let chol = n.cholesky().ok_or_else(|| SensitivityError::Singular {
            ratio: 0.0,
            threshold: SINGULAR_RATIO,
            involved: fim.names.clone(),
        })?;
        let ln_det_n: f64 = (0..d.len()).map(|i| 2.0 * chol.l_dirty()[(i, i)].ln()).sum();
        Ok(-(ln_det_n + d.iter().map(|x| 2.0 * x.ln()).sum::<f64>()))
    }
    /// d ln det F = tr(F^-1 dF).
    fn derivative(&self, fim: &FisherInfo, d_fim: &DMatrix<f64>) -> Result<f64, SensitivityError> {
        let c = fim.covariance()?;
        Ok(-(&c * d_fim).trace())
    }
}

impl DesignCriterion for EOptimal {
    fn name(&self) -> &'static str {
        "e_optimal"
    }
    fn cost(&self, fim: &FisherInfo) -> Result<f64, SensitivityError> {
        check_identifiable(&fim.matrix, &fim.names)?;
        let min = fim.matrix.clone().symmetric_eigenvalues().min();
        Ok(1.0 / min)
    }
    /// d lambda_min = v^T dF v for the unit eigenvector v of a simple smallest eigenvalue.
    fn derivative(&self, fim: &FisherInfo, d_fim: &DMatrix<f64>) -> Result<f64, SensitivityError> {
        check_identifiable(&fim.matrix, &fim.names)?;
        let eig = fim.matrix.clone().symmetric_eigen();
        let k = eig.eigenvalues.imin();
        let v = eig.eigenvectors.column(k);
        let lambda = eig.eigenvalues[k];
        Ok(-(v.transpose() * d_fim * v)[(0, 0)] / (lambda * lambda))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn fim(m: &[f64], nominal: &[f64]) -> FisherInfo {
        let n = nominal.len();
        FisherInfo::new(
            (0..n).map(|i| format!("p{i}")).collect(),
            nominal.to_vec(),
            DMatrix::from_row_slice(n, n, m),
            1,
        )
    }

    /// F = [[4, 2], [2, 3]], p = (0.5, 10): F^-1 = [[3, -2], [-2, 4]] / 8, det F = 8,
    /// eigenvalues (7 -+ sqrt 17) / 2.
    #[test]
    fn criteria_match_hand_computation() {
        let f = fim(&[4.0, 2.0, 2.0, 3.0], &[0.5, 10.0]);
        assert_relative_eq!(AOptimal.cost(&f).unwrap(), 3.0 / 8.0 + 4.0 / 8.0 / 100.0, epsilon = 1e-14);
        assert_relative_eq!(DOptimal.cost(&f).unwrap(), -(8.0f64.ln()), epsilon = 1e-14);
        assert_relative_eq!(EOptimal.cost(&f).unwrap(), 2.0 / (7.0 - 17f64.sqrt()), epsilon = 1e-13);
        let sd = f.crb_sd().unwrap();
        assert_relative_eq!(sd[0], (3.0f64 / 8.0).sqrt(), epsilon = 1e-14);
    }

    /// The derivatives agree with central differences of the costs along F + h dF.
    #[test]
    fn derivatives_match_finite_differences() {
        let f = fim(&[9.0, 1.0, 2.0, 1.0, 5.0, 0.5, 2.0, 0.5, 4.0], &[0.1, 132.5, -100.0]);
        let d = DMatrix::from_row_slice(3, 3, &[0.3, -0.2, 0.1, -0.2, 0.5, 0.05, 0.1, 0.05, -0.4]);
        let h = 1e-6;
        for c in [&AOptimal as &dyn DesignCriterion, &DOptimal, &EOptimal] {
            let shifted = |s: f64| FisherInfo { matrix: &f.matrix + &d * s, ..f.clone() };
            let fd = (c.cost(&shifted(h)).unwrap() - c.cost(&shifted(-h)).unwrap()) / (2.0 * h);
            let exact = c.derivative(&f, &d).unwrap();
            // Central differences: truncation ~h^2 |J'''| and round-off ~1e-16 |J| / h, both < 1e-8 here.
            assert_relative_eq!(exact, fd, max_relative = 1e-7, epsilon = 1e-10);
        }
    }

    #[test]
    fn criteria_are_invariant_to_reordering() {
        let m = [9.0, 1.0, 2.0, 1.0, 5.0, 0.5, 2.0, 0.5, 4.0];
        let f = fim(&m, &[0.1, 132.5, -100.0]);
        // Permutation (2, 0, 1).
        let perm = [2usize, 0, 1];
        let pm: Vec<f64> = (0..9).map(|k| m[perm[k / 3] * 3 + perm[k % 3]]).collect();
        let g = fim(&pm, &[-100.0, 0.1, 132.5]);
        for c in [&AOptimal as &dyn DesignCriterion, &DOptimal, &EOptimal] {
            assert_relative_eq!(c.cost(&f).unwrap(), c.cost(&g).unwrap(), max_relative = 1e-13);
        }
    }

    #[test]
    fn singular_information_names_the_parameters() {
        // p1 and p2 enter only through p1 + p2: rank 2 of 3.
        let f = fim(&[4.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0], &[1.0, 1.0, 1.0]);
        let e = AOptimal.cost(&f).unwrap_err();
        match &e {
            SensitivityError::Singular { involved, .. } => assert_eq!(involved, &vec!["p1".to_string(), "p2".into()]),
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("p1, p2"), "{e}");
        let f = fim(&[4.0, 0.0, 0.0, 0.0], &[1.0, 1.0]);
        let e = DOptimal.cost(&f).unwrap_err().to_string();
        assert!(e.contains("p1 cannot be identified"), "{e}");
    }

    /// The names are the `[search] criterion` values of design.toml.
    #[test]
    fn criteria_are_named_as_the_configuration_names_them() {
        assert_eq!((AOptimal.name(), DOptimal.name(), EOptimal.name()), ("a_optimal", "d_optimal", "e_optimal"));
    }
}
