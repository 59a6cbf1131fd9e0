//! Both least-squares backends against independent references (exact data, Cholesky on the
//! normal equations, the closed-form straight-line fit), against each other (proptest), and on
//! rank-deficient and malformed problems.
//!
//! Tolerances are stated per test; every matrix used for a numerical comparison has a known
//! small condition number, so the tolerances are many orders above the expected rounding error.
use lsq_solver::{FaerSvd, LeastSquares, LsqError, LsqSolution, NalgebraSvd};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// Deterministic SplitMix64 stream mapped to uniform numbers in [-1, 1).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }

    fn vector(&mut self, n: usize) -> DVector<f64> {
        DVector::from_fn(n, |_, _| self.uniform())
    }
}

/// A = [E_top + c I; E_bottom] with entries of E in [-1, 1) and c = 2 sqrt(m n) + n:
/// sigma_min >= c - ||E||_F >= c - sqrt(m n) and sigma_max <= c + sqrt(m n), so cond(A) < 3.
fn well_conditioned(entries: &[f64], m: usize, n: usize) -> DMatrix<f64> {
    let c = 2.0 * ((m * n) as f64).sqrt() + n as f64;
    DMatrix::from_fn(m, n, |i, j| entries[i * n + j] + if i == j { c } else { 0.0 })
}

fn random_well_conditioned(rng: &mut Rng, m: usize, n: usize) -> DMatrix<f64> {
    let entries: Vec<f64> = (0..m * n).map(|_| rng.uniform()).collect();
    well_conditioned(&entries, m, n)
}

fn backends() -> [(&'static str, Box<dyn LeastSquares>); 2] {
    [("nalgebra", Box::new(NalgebraSvd::new())), ("faer", Box::new(FaerSvd::new()))]
}

fn names(n: usize) -> Vec<String> {
    (0..n).map(|j| format!("c{j}")).collect()
}

fn solve(solver: &dyn LeastSquares, a: &DMatrix<f64>, b: &DVector<f64>) -> Result<LsqSolution, LsqError> {
    let owned = names(a.ncols());
    let refs: Vec<&str> = owned.iter().map(String::as_str).collect();
    solver.solve(a, b, &refs)
}

/// max_ij |P_ij - Q_ij| / sqrt(Q_ii Q_jj): entrywise error of a covariance-like matrix relative
/// to the scale of its entries (invariant under column scaling).
fn cov_error(p: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
    let n = q.nrows();
    let mut worst = 0.0_f64;
    for i in 0..n {
        for j in 0..n {
            worst = worst.max((p[(i, j)] - q[(i, j)]).abs() / (q[(i, i)] * q[(j, j)]).sqrt());
        }
    }
    worst
}

#[test]
fn consistent_overdetermined_system_is_recovered_exactly() {
    // b = A x_true exactly (cond(A) < 3): each x_j to 1e-12 relative, residual below 1e-12 |b|.
    let mut rng = Rng(1);
    let a = random_well_conditioned(&mut rng, 40, 5);
    let x_true = DVector::from_vec(vec![1.5, -2.0, 0.25, 3.0, -0.75]);
    let b = &a * &x_true;
    for (name, solver) in backends() {
        let sol = solve(solver.as_ref(), &a, &b).expect("full rank");
        for j in 0..5 {
            let rel = (sol.x[j] - x_true[j]).abs() / x_true[j].abs();
            assert!(rel <= 1e-12, "{name}: x[{j}] = {} vs {} (rel {rel:e})", sol.x[j], x_true[j]);
        }
        assert!(sol.residual_norm <= 1e-12 * b.norm(), "{name}: |r| = {:e}", sol.residual_norm);
        assert_eq!(sol.rank, 5);
        assert_eq!(sol.dof(40), 35);
    }
}

#[test]
fn agrees_with_cholesky_on_the_normal_equations() {
    // Reference: (A^T A) x = A^T b by nalgebra's Cholesky, cov = (A^T A)^-1 from the same
    // factor, sigma_i^2 = eigenvalues of A^T A. cond(A) < 3, so cond(A^T A) < 9 and the normal
    // equations lose nothing: 1e-12 relative everywhere.
    let mut rng = Rng(2);
    let (m, n) = (50, 6);
    let a = random_well_conditioned(&mut rng, m, n);
    let b = rng.vector(m);
    let normal = a.transpose() * &a;
    let chol = normal.clone().cholesky().expect("A^T A is positive definite");
    let x_ref = chol.solve(&(a.transpose() * &b));
    let cov_ref = chol.inverse();
    let r_ref = &b - &a * &x_ref;
    let mut sigma_ref: Vec<f64> = normal.symmetric_eigenvalues().iter().map(|l| l.sqrt()).collect();
    sigma_ref.sort_by(|p, q| q.total_cmp(p));
    for (name, solver) in backends() {
        let sol = solve(solver.as_ref(), &a, &b).expect("full rank");
        assert!((&sol.x - &x_ref).norm() <= 1e-12 * x_ref.norm(), "{name}: x");
        assert!((&sol.residual - &r_ref).norm() <= 1e-12 * b.norm(), "{name}: residual");
        assert!((sol.residual_norm - r_ref.norm()).abs() <= 1e-12 * r_ref.norm(), "{name}: |r|");
        assert!(cov_error(&sol.cov_unscaled, &cov_ref) <= 1e-12, "{name}: cov");
        for (k, s) in sigma_ref.iter().enumerate() {
            assert!((sol.singular_values[k] - s).abs() <= 1e-12 * s, "{name}: sigma_{k}");
        }
        let s2 = r_ref.norm_squared() / (m - n) as f64;
        assert!((sol.noise_variance() - s2).abs() <= 1e-12 * s2, "{name}: s^2");
        for j in 0..n {
            let se = (s2 * cov_ref[(j, j)]).sqrt();
            assert!((sol.std_errors()[j] - se).abs() <= 1e-12 * se, "{name}: se[{j}]");
        }
    }
}

#[test]
fn straight_line_fit_matches_the_textbook_formulas() {
    // y = a + b t + e: b = Sty / Stt, a = ybar - b tbar, s^2 = SSR / (n - 2),
    // se(b) = sqrt(s^2 / Stt), se(a) = sqrt(s^2 (1/n + tbar^2 / Stt)), cov(a, b) = -tbar / Stt
    // (unscaled). 1e-12 relative.
    let mut rng = Rng(3);
    let t: Vec<f64> = (0..30).map(|i| 0.25 * i as f64).collect();
    let y: Vec<f64> = t.iter().map(|&t| 2.0 - 0.4 * t + 0.1 * rng.uniform()).collect();
    let n = t.len() as f64;
    let (tbar, ybar) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let stt: f64 = t.iter().map(|t| (t - tbar).powi(2)).sum();
    let sty: f64 = t.iter().zip(&y).map(|(t, y)| (t - tbar) * (y - ybar)).sum();
    let slope = sty / stt;
    let intercept = ybar - slope * tbar;
    let ssr: f64 = t.iter().zip(&y).map(|(t, y)| (y - intercept - slope * t).powi(2)).sum();
    let s2 = ssr / (n - 2.0);
    let se_slope = (s2 / stt).sqrt();
    let se_intercept = (s2 * (1.0 / n + tbar * tbar / stt)).sqrt();

    let a = DMatrix::from_fn(t.len(), 2, |i, j| if j == 0 { 1.0 } else { t[i] });
    let b = DVector::from_vec(y.clone());
    let close = |p: f64, q: f64| (p - q).abs() <= 1e-12 * q.abs();
    for (name, solver) in backends() {
        let sol = solver.solve(&a, &b, &["intercept", "slope"]).expect("full rank");
        assert!(close(sol.x[0], intercept) && close(sol.x[1], slope), "{name}: {:?}", sol.x);
        assert!(close(sol.residual_norm, ssr.sqrt()), "{name}: |r|");
        assert!(close(sol.noise_variance(), s2), "{name}: s^2");
        let se = sol.std_errors();
        assert!(close(se[0], se_intercept) && close(se[1], se_slope), "{name}: se {se:?}");
        assert!(close(sol.cov_unscaled[(0, 1)], -tbar / stt), "{name}: cov(a, b)");
        assert_eq!(sol.dof(t.len()), 28);
    }
}

#[test]
fn column_scaling_makes_the_solution_scale_equivariant() {
    // Scaling column j by c_j must divide x_j by c_j and cov_ij by c_i c_j and leave the
    // scaled singular values unchanged (1e-12 relative). With c spanning 1e-6..1e6 the raw
    // condition number exceeds 1 / rcond, yet the problem is (correctly) solved.
    let mut rng = Rng(4);
    let (m, n) = (30, 4);
    let a = random_well_conditioned(&mut rng, m, n);
    let b = rng.vector(m);
    let c = [1e-6, 1.0, 1e6, 1e3];
    let a_c = DMatrix::from_fn(m, n, |i, j| a[(i, j)] * c[j]);
    for (name, solver) in backends() {
        let base = solve(solver.as_ref(), &a, &b).expect("full rank");
        let sol = solve(solver.as_ref(), &a_c, &b).expect("scaling must not create rank deficiency");
        assert!(sol.condition_number() > 1e10, "{name}: raw cond {:e}", sol.condition_number());
        for (j, cj) in c.iter().enumerate() {
            let x = sol.x[j] * cj;
            assert!((x - base.x[j]).abs() <= 1e-12 * base.x.norm(), "{name}: x[{j}]");
            let (s, s0) = (sol.scaled_singular_values[j], base.scaled_singular_values[j]);
            assert!((s - s0).abs() <= 1e-12 * s0, "{name}: scaled sigma_{j}");
        }
        let cov = DMatrix::from_fn(n, n, |i, j| sol.cov_unscaled[(i, j)] * c[i] * c[j]);
        assert!(cov_error(&cov, &base.cov_unscaled) <= 1e-12, "{name}: cov");
        assert!((sol.residual_norm - base.residual_norm).abs() <= 1e-12 * base.residual_norm);
    }
}

fn problem() -> impl Strategy<Value = (DMatrix<f64>, DVector<f64>)> {
    (8usize..60, 1usize..8).prop_flat_map(|(m, n)| {
        (
            prop::collection::vec(-1.0..1.0f64, m * n),
            prop::collection::vec(-1.0..1.0f64, m),
            prop::collection::vec(-1.5..1.5f64, n),
        )
            .prop_map(move |(e, b, k)| {
                // cond < 3 before the column scales 10^k (k in [-1.5, 1.5]).
                let base = well_conditioned(&e, m, n);
                (DMatrix::from_fn(m, n, |i, j| base[(i, j)] * 10f64.powf(k[j])), DVector::from_vec(b))
            })
    })
}

proptest! {
    /// The two backends agree to 1e-10 relative: x in the scaled coordinates D x (norm-wise,
    /// relative to max(|D x|, |b|): rounding in either backend is O(eps |b|), which a chance
    /// near-orthogonality of b to the range would otherwise inflate), |r| (relative to
    /// max(|r|, |b|), likewise), every singular value (raw and scaled) and cov (entrywise,
    /// relative to sqrt(cov_ii cov_jj)).
    #[test]
    fn backends_agree((a, b) in problem()) {
        let n = a.ncols();
        let p = solve(&NalgebraSvd::new(), &a, &b).expect("well conditioned");
        let q = solve(&FaerSvd::new(), &a, &b).expect("well conditioned");
        let norms: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
        let dx = DVector::from_fn(n, |j, _| (p.x[j] - q.x[j]) * norms[j]);
        let dq = DVector::from_fn(n, |j, _| q.x[j] * norms[j]);
        prop_assert!(dx.norm() <= 1e-10 * dq.norm().max(b.norm()), "x: {} vs {}", p.x, q.x);
        let r_scale = q.residual_norm.max(b.norm());
        prop_assert!((p.residual_norm - q.residual_norm).abs() <= 1e-10 * r_scale);
        for k in 0..n {
            let (s, t) = (p.singular_values[k], q.singular_values[k]);
            prop_assert!((s - t).abs() <= 1e-10 * t, "sigma_{}: {} vs {}", k, s, t);
            let (s, t) = (p.scaled_singular_values[k], q.scaled_singular_values[k]);
            prop_assert!((s - t).abs() <= 1e-10 * t, "scaled sigma_{}: {} vs {}", k, s, t);
        }
        prop_assert!(cov_error(&p.cov_unscaled, &q.cov_unscaled) <= 1e-10);
        prop_assert_eq!(p.rank, q.rank);
    }
}

/// Asserts a rank-deficiency error with the given rank and involved names, for both backends.
fn assert_rank_deficient(a: &DMatrix<f64>, names: &[&str], rank: usize, involved: &[&str]) {
    let b = DVector::from_fn(a.nrows(), |i, _| (i as f64).sin());
    for (name, solver) in backends() {
        match solver.solve(a, &b, names) {
            Err(err @ LsqError::RankDeficient { .. }) => {
                let LsqError::RankDeficient { rank: r, cols, ratio, threshold, involved: inv } = &err else {
                    unreachable!()
                };
                assert_eq!((*r, *cols), (rank, a.ncols()), "{name}");
                assert_eq!(inv, involved, "{name}");
                assert!(*ratio < *threshold, "{name}: ratio {ratio:e}");
                let msg = err.to_string();
                assert!(!msg.contains('\n') && msg.contains("cannot be separately identified"), "{msg}");
                assert!(involved.iter().all(|n| msg.contains(n)), "{name}: {msg}");
            }
            other => panic!("{name}: expected RankDeficient, got {other:?}"),
        }
    }
}

fn columns(rng: &mut Rng, m: usize, n: usize) -> Vec<DVector<f64>> {
    (0..n).map(|_| rng.vector(m)).collect()
}

#[test]
fn identical_columns_are_named() {
    let mut rng = Rng(5);
    let c = columns(&mut rng, 25, 3);
    let a = DMatrix::from_columns(&[c[0].clone(), c[1].clone(), c[1].clone(), c[2].clone()]);
    assert_rank_deficient(&a, &["k_l0", "k_l", "k_l_copy", "k_d"], 3, &["k_l", "k_l_copy"]);
}

#[test]
fn a_combination_of_two_columns_is_named_with_both() {
    let mut rng = Rng(6);
    let c = columns(&mut rng, 25, 3);
    let combo = 2.0 * &c[0] - 3.0 * &c[1];
    let a = DMatrix::from_columns(&[c[0].clone(), c[1].clone(), c[2].clone(), combo]);
    assert_rank_deficient(&a, &["p", "q", "r", "s"], 3, &["p", "q", "s"]);
}

#[test]
fn a_zero_column_is_named() {
    let mut rng = Rng(7);
    let c = columns(&mut rng, 25, 3);
    let a = DMatrix::from_columns(&[c[0].clone(), DVector::zeros(25), c[1].clone(), c[2].clone()]);
    assert_rank_deficient(&a, &["p", "zero", "r", "s"], 3, &["zero"]);
}

#[test]
fn two_independent_null_directions_name_all_their_columns() {
    // A duplicated column and a zero column: a two-dimensional null space whose basis the
    // backends may choose differently; the involved set must not depend on it.
    let mut rng = Rng(8);
    let c = columns(&mut rng, 25, 3);
    let a = DMatrix::from_columns(&[c[0].clone(), c[1].clone(), DVector::zeros(25), c[1].clone(), c[2].clone()]);
    assert_rank_deficient(&a, &["p", "q", "zero", "q_copy", "s"], 3, &["q", "zero", "q_copy"]);
}

#[test]
fn the_threshold_separates_near_collinearity_from_collinearity() {
    // Column 2 = column 1 + eps * noise: the scaled sigma_min is O(eps). eps = 1e-4 is
    // identifiable at rcond = 1e-10 but not at rcond = 1e-2; eps = 1e-13 is not at 1e-10.
    let mut rng = Rng(9);
    let c = columns(&mut rng, 40, 3);
    let noise = rng.vector(40);
    let near = |eps: f64| DMatrix::from_columns(&[c[0].clone(), c[1].clone(), &c[1] + eps * &noise, c[2].clone()]);
    let b = rng.vector(40);
    let names = ["p", "q", "q_near", "s"];
    for (name, solver) in backends() {
        assert!(solver.solve(&near(1e-4), &b, &names).is_ok(), "{name}");
    }
    let strict: [Box<dyn LeastSquares>; 2] =
        [Box::new(NalgebraSvd::with_rcond(1e-2).unwrap()), Box::new(FaerSvd::with_rcond(1e-2).unwrap())];
    for solver in strict {
        let err = solver.solve(&near(1e-4), &b, &names).unwrap_err();
        assert!(matches!(&err, LsqError::RankDeficient { involved, .. } if involved == &["q", "q_near"]), "{err}");
    }
    assert_rank_deficient(&near(1e-13), &names, 3, &["q", "q_near"]);
}

#[test]
fn malformed_inputs_give_the_right_errors() {
    let mut rng = Rng(10);
    let a = random_well_conditioned(&mut rng, 10, 3);
    let b = rng.vector(10);
    let names = ["p", "q", "r"];
    for (name, solver) in backends() {
        let s = solver.as_ref();
        let short = DVector::zeros(9);
        assert_eq!(s.solve(&a, &short, &names), Err(LsqError::Shape { rows: 10, cols: 3, rhs: 9, names: 3 }), "{name}");
        assert_eq!(s.solve(&a, &b, &["p", "q"]), Err(LsqError::Shape { rows: 10, cols: 3, rhs: 10, names: 2 }));
        let wide = DMatrix::from_element(2, 3, 1.0);
        assert_eq!(s.solve(&wide, &DVector::zeros(2), &names), Err(LsqError::Underdetermined { rows: 2, cols: 3 }));
        let mut bad_a = a.clone();
        bad_a[(3, 1)] = f64::NAN;
        bad_a[(7, 0)] = f64::INFINITY;
        let mut bad_b = b.clone();
        bad_b[5] = f64::NEG_INFINITY;
        assert_eq!(s.solve(&bad_a, &bad_b, &names), Err(LsqError::NonFinite { row: 3, col: Some(1) }));
        assert_eq!(s.solve(&a, &bad_b, &names), Err(LsqError::NonFinite { row: 5, col: None }));
    }
    let shape = LsqError::Shape { rows: 10, cols: 3, rhs: 9, names: 3 }.to_string();
    assert!(shape.contains("10x3") && shape.contains("9 entries"), "{shape}");
    assert_eq!(LsqError::NonFinite { row: 5, col: None }.to_string(), "non-finite entry in b at row 5");
    assert_eq!(LsqError::NonFinite { row: 3, col: Some(1) }.to_string(), "non-finite entry in A at row 3, column 1");
}
