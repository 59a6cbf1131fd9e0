//! Exact compression of a block-sparse tall system into a small dense one.
//!
//! A least-squares system `A x ~ b` whose rows fall into blocks, each block non-zero only in a
//! few columns (the shared unknowns and one segment's own: the arrow-shaped normal matrix of a
//! per-dive calibration), is replaced block by block by the triangular factor of its
//! Householder QR: for block `B` (m_B rows over the k_B columns `c_B`, m_B > k_B),
//! `Q_B^T [A_B | b_B] = [R_B | g_B; 0 | h_B]`, so
//!
//! `|A x - b|^2 = sum_B |R_B x_cB - g_B|^2 + sum_B |h_B|^2`.
//!
//! The stacked `[R_B]` has the same `A^T A` (hence the same solution, column norms, singular
//! values and `(A^T A)^-1`) as `A`, with `sum_B min(m_B, k_B)` rows instead of `sum_B m_B`: a
//! deployment's 125,600 samples and 361 unknowns become 722 rows, and neither the tall matrix
//! nor its SVD is ever formed. A block with no more rows than columns is kept as it is. The
//! compressed system has at least as many rows as columns (zero rows are added if needed), so a
//! rank-deficient problem still reaches the solver's rank test and its diagnosis.
use nalgebra::{DMatrix, DVector};

/// Accumulates blocks of rows and compresses each as it arrives.
#[derive(Debug, Clone)]
pub struct BlockCompression {
    cols: usize,
    /// (column, value) entries of every compressed row, and its right-hand side.
    rows: Vec<(Vec<(usize, f64)>, f64)>,
    discarded: f64,
}

impl BlockCompression {
    /// An empty system of `cols` unknowns.
    pub fn new(cols: usize) -> Self {
        Self { cols, rows: Vec::new(), discarded: 0.0 }
    }

    /// Adds the block `a x_columns ~ b`: `a` has one column for each of `columns` (distinct,
    /// each below the number of unknowns) and one row for each entry of `b`.
    ///
    /// # Panics
    /// If the shapes disagree or a column is out of range (a caller's bug, not the data's).
    pub fn push(&mut self, columns: &[usize], a: DMatrix<f64>, b: DVector<f64>) {
        assert_eq!(a.shape(), (b.len(), columns.len()), "block shape");
        assert!(columns.iter().all(|&c| c < self.cols), "block column out of range");
        let k = columns.len();
        if a.nrows() <= k {
            for (i, &rhs) in b.iter().enumerate() {
                self.rows.push((columns.iter().enumerate().map(|(j, &c)| (c, a[(i, j)])).collect(), rhs));
            }
            return;
        }
        let qr = a.qr();
        let mut g = b;
        qr.q_tr_mul(&mut g);
        let r = qr.r();
        for i in 0..k {
            self.rows.push(((i..k).map(|j| (columns[j], r[(i, j)])).collect(), g[i]));
        }
        self.discarded += g.rows(k, g.len() - k).norm_squared();
    }

    /// The sum of squares of the parts of the right-hand sides that no `x` can fit (the
    /// `|h_B|^2` above): the residual of the full system is this plus that of the compressed one.
    pub fn discarded(&self) -> f64 {
        self.discarded
    }

    /// The compressed system `(A_c, b_c)`, at least as many rows as unknowns.
    pub fn finish(self) -> (DMatrix<f64>, DVector<f64>) {
        let m = self.rows.len().max(self.cols);
        let mut a = DMatrix::zeros(m, self.cols);
        let mut b = DVector::zeros(m);
        for (i, (entries, rhs)) in self.rows.into_iter().enumerate() {
            for (c, v) in entries {
                a[(i, c)] = v;
            }
            b[i] = rhs;
        }
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LeastSquares, NalgebraSvd};

    /// An arrow system: 2 shared columns and one per block, 4 blocks of 7 rows, values from a
    /// fixed linear congruential sequence.
    /// The columns and the rows of each block.
    type Layout = Vec<(Vec<usize>, std::ops::Range<usize>)>;

    fn arrow() -> (DMatrix<f64>, DVector<f64>, Layout) {
        let (blocks, per, shared) = (4, 7, 2);
        let cols = shared + blocks;
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut a = DMatrix::zeros(blocks * per, cols);
        let mut b = DVector::zeros(blocks * per);
        let mut layout = Vec::new();
        for s in 0..blocks {
            for i in s * per..(s + 1) * per {
                a[(i, 0)] = next();
                a[(i, 1)] = next();
                a[(i, shared + s)] = next();
                b[i] = next();
            }
            layout.push((vec![0, 1, shared + s], s * per..(s + 1) * per));
        }
        (a, b, layout)
    }

    fn compress(
        a: &DMatrix<f64>,
        b: &DVector<f64>,
        layout: &[(Vec<usize>, std::ops::Range<usize>)],
    ) -> BlockCompression {
        let mut c = BlockCompression::new(a.ncols());
        for (columns, rows) in layout {
            let block = DMatrix::from_fn(rows.len(), columns.len(), |i, j| a[(rows.start + i, columns[j])]);
            c.push(columns, block, b.rows(rows.start, rows.len()).into_owned());
        }
        c
    }

    #[test]
    fn compressed_system_has_the_solution_covariance_and_residual_of_the_full_one() {
        let (a, b, layout) = arrow();
        let names = ["p", "q", "v0", "v1", "v2", "v3"];
        let full = NalgebraSvd::new().solve(&a, &b, &names).unwrap();
        let c = compress(&a, &b, &layout);
        let discarded = c.discarded();
        let (ac, bc) = c.finish();
        assert_eq!(ac.shape(), (12, 6));
        let small = NalgebraSvd::new().solve(&ac, &bc, &names).unwrap();
        for k in 0..6 {
            approx::assert_relative_eq!(small.x[k], full.x[k], max_relative = 1e-12);
            approx::assert_relative_eq!(small.singular_values[k], full.singular_values[k], max_relative = 1e-12);
            for l in 0..6 {
                approx::assert_abs_diff_eq!(small.cov_unscaled[(k, l)], full.cov_unscaled[(k, l)], epsilon = 1e-12);
            }
            approx::assert_relative_eq!(ac.column(k).norm(), a.column(k).norm(), max_relative = 1e-13);
        }
        let rss_full = (&a * &full.x - &b).norm_squared();
        let rss_small = (&ac * &small.x - &bc).norm_squared() + discarded;
        approx::assert_relative_eq!(rss_small, rss_full, max_relative = 1e-12);
    }

    #[test]
    fn short_blocks_are_kept_and_a_rank_deficient_system_reaches_the_rank_test() {
        // One row per block over three columns: kept as it is, and padded to six rows.
        let (a, b, _) = arrow();
        let layout: Layout = (0..4).map(|s| (vec![0, 1, 2 + s], 7 * s..7 * s + 1)).collect();
        let (ac, bc) = compress(&a, &b, &layout).finish();
        assert_eq!(ac.shape(), (6, 6));
        assert_eq!(ac[(0, 0)], a[(0, 0)]);
        assert_eq!(bc[3], b[21]);
        let names = ["p", "q", "v0", "v1", "v2", "v3"];
        assert!(matches!(NalgebraSvd::new().solve(&ac, &bc, &names), Err(crate::LsqError::RankDeficient { .. })));
    }
}
