//! The backend-independent part of a solve: input checks, column scaling, the rank test with
//! its null-space diagnosis, unscaling, residual and covariance.
//!
//! A [`Backend`] factors the scaled matrix A_s = A D^-1 (D = diag of column norms): it supplies
//! the singular values of A_s for the rank test, the right singular vectors V only when the
//! test fails (for the diagnosis), and, when it passes, the scaled solution z and the scaled
//! covariance C_s = (A_s^T A_s)^-1. Then x = D^-1 z and (A^T A)^-1 = D^-1 C_s D^-1.
use crate::{LsqError, LsqSolution};
use nalgebra::{DMatrix, DVector};

/// A column takes part in the null space when the norm of its row of V restricted to the
/// null-space columns (a basis-independent quantity) exceeds this.
pub(crate) const NULL_SPACE_COMPONENT: f64 = 0.1;

/// The decompositions a backend provides.
pub(crate) trait Backend {
    /// Whatever `factor` computes that `solve_full_rank` and `right_singular_vectors` can reuse.
    type Factor;
    /// Factors the scaled matrix; returns its singular values (descending) and the factor.
    fn factor(&self, scaled: &DMatrix<f64>) -> Result<(DVector<f64>, Self::Factor), LsqError>;
    /// Right singular vectors of the scaled matrix as columns (n x n), ordered like the
    /// singular values; only called for the rank-deficiency diagnosis.
    fn right_singular_vectors(&self, scaled: &DMatrix<f64>, factor: Self::Factor) -> Result<DMatrix<f64>, LsqError>;
    /// The least-squares solution z of A_s z = b and (A_s^T A_s)^-1, for a full-rank A_s.
    fn solve_full_rank(
        &self,
        scaled: &DMatrix<f64>,
        factor: Self::Factor,
        b: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), LsqError>;
    /// Singular values of the unscaled matrix, descending.
    fn singular_values(&self, a: &DMatrix<f64>) -> Result<DVector<f64>, LsqError>;
}

/// Solves min ||A x - b|| with `backend` and the relative threshold `rcond`.
pub(crate) fn solve_with<B: Backend>(
    backend: &B,
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    names: &[&str],
    rcond: f64,
) -> Result<LsqSolution, LsqError> {
    check_inputs(a, b, names)?;
    let n = a.ncols();
    let scale = column_scales(a);
    let mut scaled = a.clone();
    for (j, mut col) in scaled.column_iter_mut().enumerate() {
        col /= scale[j];
    }
    let (s, factor) = backend.factor(&scaled)?;
    check_len("singular values", s.len(), n)?;
    if s.iter().any(|s| !s.is_finite()) {
        return Err(numerical("non-finite singular value (overflow)"));
    }
    let s_max = s[0];
    let rank = s.iter().filter(|&&s| s > rcond * s_max).count();
    if rank < n {
        let v = backend.right_singular_vectors(&scaled, factor)?;
        check_square("matrix of right singular vectors", &v, n)?;
        let ratio = if s_max > 0.0 { s[n - 1] / s_max } else { 0.0 };
        return Err(LsqError::RankDeficient {
            rank,
            cols: n,
            ratio,
            threshold: rcond,
            involved: null_space_columns(&v, rank, names),
        });
    }
    let (z, cov_scaled) = backend.solve_full_rank(&scaled, factor, b)?;
    check_len("solution", z.len(), n)?;
    check_square("covariance", &cov_scaled, n)?;
    let x = DVector::from_fn(n, |j, _| z[j] / scale[j]);
    let residual = b - a * &x;
    let residual_norm = stable_norm(residual.iter().copied());
    let cov_unscaled = DMatrix::from_fn(n, n, |i, j| cov_scaled[(i, j)] / (scale[i] * scale[j]));
    let singular_values = backend.singular_values(a)?;
    check_len("singular values", singular_values.len(), n)?;
    Ok(LsqSolution { x, residual, residual_norm, singular_values, scaled_singular_values: s, cov_unscaled, rank })
}

/// A [`LsqError::Numerical`] with the given message.
pub(crate) fn numerical(message: &str) -> LsqError {
    LsqError::Numerical { message: message.to_string() }
}

fn check_len(what: &str, len: usize, n: usize) -> Result<(), LsqError> {
    if len == n { Ok(()) } else { Err(numerical(&format!("backend returned {len} {what} for {n} columns"))) }
}

fn check_square(what: &str, m: &DMatrix<f64>, n: usize) -> Result<(), LsqError> {
    if m.shape() == (n, n) {
        Ok(())
    } else {
        Err(numerical(&format!("backend returned a {}x{} {what} for {n} columns", m.nrows(), m.ncols())))
    }
}

/// Shape, size and finiteness checks, in that order.
fn check_inputs(a: &DMatrix<f64>, b: &DVector<f64>, names: &[&str]) -> Result<(), LsqError> {
    let (rows, cols) = a.shape();
    if b.len() != rows || names.len() != cols || cols == 0 {
        return Err(LsqError::Shape { rows, cols, rhs: b.len(), names: names.len() });
    }
    if rows < cols {
        return Err(LsqError::Underdetermined { rows, cols });
    }
    for row in 0..rows {
        if let Some(col) = (0..cols).find(|&col| !a[(row, col)].is_finite()) {
            return Err(LsqError::NonFinite { row, col: Some(col) });
        }
    }
    if let Some(row) = b.iter().position(|v| !v.is_finite()) {
        return Err(LsqError::NonFinite { row, col: None });
    }
    Ok(())
}

/// Column norms used as scale factors; a column whose norm is zero (or whose reciprocal would
/// overflow) keeps scale 1, so it stays (numerically) zero and the rank test names it.
fn column_scales(a: &DMatrix<f64>) -> Vec<f64> {
    a.column_iter()
        .map(|col| {
            let norm = stable_norm(col.iter().copied());
            if norm > 0.0 && (1.0 / norm).is_finite() { norm } else { 1.0 }
        })
        .collect()
}

/// Euclidean norm without overflow or underflow of the squares.
fn stable_norm(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let max = values.clone().fold(0.0_f64, |m, v| m.max(v.abs()));
    if max == 0.0 || !max.is_finite() {
        return max;
    }
    max * values.map(|v| (v / max) * (v / max)).sum::<f64>().sqrt()
}

/// Names of the columns whose row of V[:, rank..] has norm above [`NULL_SPACE_COMPONENT`]
/// (the largest one if none does, so the list is never empty).
fn null_space_columns(v: &DMatrix<f64>, rank: usize, names: &[&str]) -> Vec<String> {
    let n = v.ncols();
    let weight: Vec<f64> = (0..n).map(|j| stable_norm((rank..n).map(|k| v[(j, k)]))).collect();
    let mut involved: Vec<String> =
        (0..n).filter(|&j| weight[j] > NULL_SPACE_COMPONENT).map(|j| names[j].to_string()).collect();
    if involved.is_empty() {
        let j = (0..n).max_by(|&p, &q| weight[p].total_cmp(&weight[q])).unwrap_or(0);
        involved.push(names[j].to_string());
    }
    involved
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stable_norm_survives_huge_and_tiny_entries() {
        // sqrt(3^2 + 4^2) = 5, scaled by 1e200 and 1e-200: the naive sum of squares would
        // overflow / underflow.
        for scale in [1e200, 1e-200, 1.0] {
            let n = stable_norm([3.0 * scale, -4.0 * scale].into_iter());
            assert!((n / (5.0 * scale) - 1.0).abs() < 1e-15, "scale {scale}: {n}");
        }
        assert_eq!(stable_norm([0.0, 0.0].into_iter()), 0.0);
    }

    #[test]
    fn null_space_weights_are_basis_independent() {
        // V = rotation in the (0, 1) plane plus e_2; null space span(V[:, 1..3]) = span of
        // (-s, c, 0) and e_2: row weights 0.8, 0.6 and 1, all involved.
        let (c, s) = (0.6_f64, 0.8_f64);
        let v = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(null_space_columns(&v, 1, &["a", "b", "c"]), vec!["a", "b", "c"]);
        // Null space = span(e_2) only.
        assert_eq!(null_space_columns(&v, 2, &["a", "b", "c"]), vec!["c"]);
    }

    #[test]
    fn input_checks_come_in_order() {
        let a = DMatrix::from_element(2, 3, 1.0);
        let b = DVector::from_element(2, 1.0);
        assert_eq!(check_inputs(&a, &b, &["p", "q", "r"]), Err(LsqError::Underdetermined { rows: 2, cols: 3 }));
        assert_eq!(check_inputs(&a, &b, &["p", "q"]), Err(LsqError::Shape { rows: 2, cols: 3, rhs: 2, names: 2 }));
        let empty = DMatrix::<f64>::zeros(3, 0);
        assert_eq!(
            check_inputs(&empty, &DVector::zeros(3), &[]),
            Err(LsqError::Shape { rows: 3, cols: 0, rhs: 3, names: 0 })
        );
    }
}
