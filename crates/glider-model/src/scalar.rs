//! The scalar type every model is generic over: `f64`, or a forward-mode dual number.
use num_dual::{DualNum, DualSVec64, DualStruct};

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

impl<const N: usize> Scalar for DualSVec64<N> {
    #[inline]
    fn value(&self) -> f64 {
        self.re()
    }
    #[inline]
    fn n_parts() -> usize {
        N
    }
    #[inline]
    fn part(&self, j: usize) -> f64 {
        self.eps.0.as_ref().map_or(0.0, |e| e[j])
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
