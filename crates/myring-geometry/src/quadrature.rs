//! Globally adaptive Gauss-Kronrod (7-point Gauss, 15-point Kronrod) quadrature, the scheme of
//! QUADPACK's QAG (Piessens et al. 1983) with the plain error estimate |K15 - G7| per interval.
//!
//! The interval with the largest error estimate is bisected until the summed estimate is below
//! `max(abs_tol, rel_tol |I|)` (or below the round-off floor `50 eps ∫|f|`). The nodes are
//! interior, so integrands may be singular (but integrable) at the end points; the hull code
//! nevertheless removes the nose-tip singularity by a substitution (see [`crate::hydrostatics`]).
use crate::HullError;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Kronrod abscissae on [-1, 1] (positive half; the last is the centre).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss weights for the odd Kronrod abscissae `XGK[1], XGK[3], XGK[5]` and the centre.
const WG: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// Tolerances and budget of the adaptive quadrature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// Relative tolerance on the integral.
    pub rel_tol: f64,
    /// Absolute tolerance on the integral (in the unit of the integral).
    pub abs_tol: f64,
    /// Maximum number of subintervals.
    pub max_intervals: usize,
}

impl Default for Quadrature {
    /// `rel_tol = 1e-12`, `abs_tol = 0`, 2000 intervals.
    fn default() -> Self {
        Self { rel_tol: 1e-12, abs_tol: 0.0, max_intervals: 2000 }
    }
}

/// An integral with its error estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The integral.
    pub value: f64,
    /// The summed |K15 - G7| error estimate.
    pub error: f64,
    /// Number of subintervals used.
    pub intervals: usize,
}

#[derive(Debug, Clone, Copy)]
struct Piece {
    lo: f64,
    hi: f64,
    value: f64,
    error: f64,
    abs: f64,
}

impl PartialEq for Piece {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Piece {}
impl PartialOrd for Piece {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Piece {
    fn cmp(&self, other: &Self) -> Ordering {
        self.error.total_cmp(&other.error)
    }
}

fn kronrod<F: Fn(f64) -> f64>(f: &F, lo: f64, hi: f64) -> Piece {
    let (c, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let fc = f(c);
    let (mut k, mut g, mut abs) = (WGK[7] * fc, WG[3] * fc, WGK[7] * fc.abs());
    for j in 0..7 {
        let (f1, f2) = (f(c - h * XGK[j]), f(c + h * XGK[j]));
        k += WGK[j] * (f1 + f2);
        abs += WGK[j] * (f1.abs() + f2.abs());
        if j % 2 == 1 {
            g += WG[j / 2] * (f1 + f2);
        }
    }
    Piece { lo, hi, value: k * h, error: ((k - g) * h).abs(), abs: abs * h.abs() }
}

impl Quadrature {
    /// A quadrature with relative tolerance `rel_tol` (abs_tol 0, 2000 intervals).
    pub fn with_rel_tol(rel_tol: f64) -> Self {
        Self { rel_tol, ..Self::default() }
    }

    /// Integrates `f` over `[lo, hi]`; `quantity` names the integral in the error.
    pub fn integrate<F: Fn(f64) -> f64>(
        &self,
        f: F,
        lo: f64,
        hi: f64,
        quantity: &'static str,
    ) -> Result<Estimate, HullError> {
        let first = kronrod(&f, lo, hi);
        let (mut value, mut error, mut abs) = (first.value, first.error, first.abs);
        let mut heap = BinaryHeap::from([first]);
        loop {
            let tol = self.abs_tol.max(self.rel_tol * value.abs()).max(50.0 * f64::EPSILON * abs);
            if !(value.is_finite() && error.is_finite()) || heap.len() >= self.max_intervals.max(1) {
                return Err(HullError::Quadrature {
                    quantity,
                    error_estimate: error,
                    tolerance: tol,
                    intervals: heap.len(),
                });
            }
            if error <= tol {
                // Re-sum to remove the drift of the running totals.
                let value = heap.iter().map(|p| p.value).sum();
                let error = heap.iter().map(|p| p.error).sum();
                return Ok(Estimate { value, error, intervals: heap.len() });
            }
            let worst = heap.pop().expect("the heap is never empty");
            let mid = 0.5 * (worst.lo + worst.hi);
            let (left, right) = (kronrod(&f, worst.lo, mid), kronrod(&f, mid, worst.hi));
            value += left.value + right.value - worst.value;
            error += left.error + right.error - worst.error;
            abs += left.abs + right.abs - worst.abs;
            heap.push(left);
            heap.push(right);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn polynomials_of_degree_up_to_22_are_exact_on_one_interval() {
        // K15 integrates degree 3*7+1 = 22 exactly; x^22 on [0, 1] = 1/23.
        let q = Quadrature::default();
        let e = q.integrate(|x: f64| x.powi(22), 0.0, 1.0, "test").unwrap();
        assert_relative_eq!(e.value, 1.0 / 23.0, max_relative = 1e-14);
    }

    #[test]
    fn endpoint_singularities_converge_to_the_closed_form() {
        // ∫0^1 x^-1/2 dx = 2 and ∫0^1 x^1/3 dx = 3/4: the adaptive scheme reaches 1e-10.
        let q = Quadrature { rel_tol: 1e-10, abs_tol: 0.0, max_intervals: 5000 };
        let e = q.integrate(|x: f64| 1.0 / x.sqrt(), 0.0, 1.0, "test").unwrap();
        assert_relative_eq!(e.value, 2.0, max_relative = 1e-9);
        let e = q.integrate(|x: f64| x.cbrt(), 0.0, 1.0, "test").unwrap();
        assert_relative_eq!(e.value, 0.75, max_relative = 1e-10);
    }

    #[test]
    fn error_estimate_bounds_the_true_error() {
        // The estimate |K - G| is pessimistic for smooth integrands: true error <= estimate.
        for tol in [1e-4, 1e-7, 1e-10] {
            let q = Quadrature::with_rel_tol(tol);
            let e = q.integrate(|x: f64| (10.0 * x).sin().powi(2) * x.exp(), 0.0, 3.0, "test").unwrap();
            // Closed form of ∫0^3 e^x sin^2(10x) dx = ∫ e^x (1 - cos 20x)/2.
            let exact =
                0.5 * (3f64.exp() - 1.0) - 0.5 * (3f64.exp() * (60f64.cos() + 20.0 * 60f64.sin()) - 1.0) / 401.0;
            assert!((e.value - exact).abs() <= e.error.max(1e-15), "tol {tol}: {} vs {exact}", e.value);
            assert!(e.error <= tol * exact.abs());
        }
    }

    #[test]
    fn budget_exhaustion_is_an_error_naming_the_quantity() {
        let q = Quadrature { rel_tol: 1e-15, abs_tol: 0.0, max_intervals: 3 };
        let e = q.integrate(|x: f64| 1.0 / x.sqrt(), 0.0, 1.0, "spike").unwrap_err();
        assert!(e.to_string().contains("spike"), "{e}");
    }
}
