//! Marquardt's damping schedule and one damped step (Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., section 10.3; Marquardt 1963, *J. SIAM* 11).
use crate::{LeastSquares, LsqError};
use nalgebra::{DMatrix, DVector};

/// Marquardt's damping schedule: none (the Gauss-Newton step) until a step is rejected; then
/// lambda = 1e-3, raised tenfold after each rejected step up to 1e12 (after which the fit gives
/// up) and lowered tenfold after each accepted one down to 1e-6, then none again. Counted in
/// decades, so every lambda is the double nearest its power of ten (repeated products and
/// quotients drift: 1e-5 / 10 is 1.0000000000000002e-6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Damping(Option<i32>);

impl Damping {
    /// The current lambda (0 for the Gauss-Newton step).
    pub fn lambda(self) -> f64 {
        self.0.map_or(0.0, |e| 10f64.powi(e))
    }

    /// After a rejected step: raises the damping; `false` once it is exhausted.
    pub fn raise(&mut self) -> bool {
        let e = self.0.map_or(-3, |e| e + 1);
        self.0 = Some(e);
        e <= 12
    }

    /// After an accepted step: lowers the damping.
    pub fn relax(&mut self) {
        self.0 = self.0.and_then(|e| (e > -6).then_some(e - 1));
    }
}

/// One step of Levenberg-Marquardt with Marquardt's scaling: the Gauss-Newton step
/// `min |A x - b|` for `lambda = 0`, otherwise `min |[A; sqrt(lambda) D] x - [b; 0]|` with
/// `D = diag(d)` (the column norms of `A`).
pub fn marquardt_step<S: LeastSquares>(
    solver: &S,
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    d: &[f64],
    lambda: f64,
    names: &[&str],
) -> Result<DVector<f64>, LsqError> {
    if lambda == 0.0 {
        return Ok(solver.solve(a, b, names)?.x);
    }
    let (m, n) = a.shape();
    let mut aa = DMatrix::zeros(m + n, n);
    aa.rows_mut(0, m).copy_from(a);
    let mut bb = DVector::zeros(m + n);
    bb.rows_mut(0, m).copy_from(b);
    for j in 0..n {
        aa[(m + j, j)] = lambda.sqrt() * d[j];
    }
    Ok(solver.solve(&aa, &bb, names)?.x)
}

#[cfg(test)]
mod tests {
    use super::Damping;

    /// Rejected steps raise lambda through exactly 1e-3, 1e-2, ..., 1e12 (16 damped trials
    /// after the Gauss-Newton step), then the damping is exhausted.
    #[test]
    fn rejections_raise_the_damping_from_1e_3_to_1e12() {
        let mut d = Damping::default();
        assert_eq!(d.lambda(), 0.0);
        for e in -3..=12 {
            assert!(d.raise(), "10^{e}");
            assert_eq!(d.lambda(), format!("1e{e}").parse::<f64>().unwrap());
        }
        assert!(!d.raise());
    }

    /// Accepted steps lower lambda tenfold, exactly, down to 1e-6, then return to the
    /// Gauss-Newton step, which stays undamped.
    #[test]
    fn acceptances_relax_the_damping_to_the_gauss_newton_step() {
        let mut d = Damping::default();
        for _ in 0..16 {
            d.raise();
        }
        for e in (-6..12).rev() {
            d.relax();
            assert_eq!(d.lambda(), format!("1e{e}").parse::<f64>().unwrap());
        }
        d.relax();
        assert_eq!((d, d.lambda()), (Damping::default(), 0.0));
        d.relax();
        assert_eq!(d.lambda(), 0.0);
        // A rejection after a partial relaxation resumes from there.
        for _ in 0..3 {
            d.raise();
        }
        d.relax();
        d.raise();
        assert_eq!(d.lambda(), 1e-1);
    }
}
