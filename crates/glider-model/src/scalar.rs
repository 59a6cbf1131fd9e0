//! The scalar type every model is generic over: `f64`, or a forward-mode dual number.
use nalgebra::Const;
use num_dual::{DualNum, DualVec};

/// A real number or a dual number carrying derivatives with respect to `N` parameters.
///
/// The extra methods let the adaptive integrator put the derivative parts into its error
/// test, so that sensitivities are as accurate as the states.
pub trait Scalar: DualNum<Primitive = f64> + Copy + Send + Sync + 'static {
    /// The value (real part).
    fn value(&self) -> f64;
    /// Number of derivative parts (0 for `f64`).
    fn n_parts() -> usize;
    /// Derivative part `j` (`j < n_parts()`).
    fn part(&self, j: usize) -> f64;
}

impl Scalar for f64 {
    #[inline]
    fn value(&self) -> f64 {
        *self
    }
    #[inline]
    fn n_parts() -> usize {
        0
    }
    #[inline]
    fn part(&self, _j: usize) -> f64 {
        0.0
    }
}

/// Dual vectors over any scalar: `DualSVec64<N>` (parameter sensitivities) and nested duals
/// such as `DualVec<Dual64, N>` (their derivatives along a design direction). The derivative
/// parts are listed as: the base's parts of the real part, then each derivative's value and
/// base parts.
impl<B: Scalar, const N: usize> Scalar for DualVec<B, Const<N>>
where
    DualVec<B, Const<N>>: DualNum<Primitive = f64> + Copy + Send + Sync,
{
    #[inline]
    fn value(&self) -> f64 {
        self.re.value()
    }
    #[inline]
    fn n_parts() -> usize {
        (1 + N) * (1 + B::n_parts()) - 1
    }
    #[inline]
    fn part(&self, j: usize) -> f64 {
        let m = 1 + B::n_parts();
        let (slot, sub) = ((j + 1) / m, (j + 1) % m);
        let x = if slot == 0 { self.re } else { self.eps.0.as_ref().map_or(B::from(0.0), |e| e[slot - 1]) };
        if sub == 0 { x.value() } else { x.part(sub - 1) }
    }
}

impl Scalar for num_dual::Dual64 {
    #[inline]
    fn value(&self) -> f64 {
        self.re
    }
    #[inline]
    fn n_parts() -> usize {
        1
    }
    #[inline]
    fn part(&self, _j: usize) -> f64 {
        self.eps
    }
}
