//! A radix-2 fast Fourier transform (Cooley & Tukey 1965, *Math. Comp.* 19), enough for the
//! lagged products of the colored-residual correction in `O(N log N)`: iterative, in place,
//! on power-of-two lengths, with the twiddle factors computed once per length.
use nalgebra::Complex;

/// Transforms of one power-of-two length `m`.
pub(crate) struct Fft {
    m: usize,
    /// `exp(-2 pi i k / m)` for `k < m / 2`.
    twiddles: Vec<Complex<f64>>,
}

impl Fft {
    /// Transforms of the smallest power of two not below `len` (at least 2).
    pub(crate) fn at_least(len: usize) -> Self {
        let m = len.max(2).next_power_of_two();
        let twiddles = (0..m / 2)
            .map(|k| {
                let (s, c) = (-std::f64::consts::TAU * k as f64 / m as f64).sin_cos();
                Complex::new(c, s)
            })
            .collect();
        Self { m, twiddles }
    }

    /// The transform length.
    pub(crate) fn len(&self) -> usize {
        self.m
    }

    /// The forward transform `X_j = sum_k x_k exp(-2 pi i j k / m)` of a real series, zero
    /// padded to the length.
    pub(crate) fn forward_real(&self, x: impl Iterator<Item = f64>) -> Vec<Complex<f64>> {
        let mut a: Vec<Complex<f64>> = x.map(|v| Complex::new(v, 0.0)).collect();
        assert!(a.len() <= self.m, "the series fits the transform");
        a.resize(self.m, Complex::new(0.0, 0.0));
        self.transform(&mut a, false);
        a
    }

    /// The real part of the inverse transform `x_k = 1/m sum_j X_j exp(2 pi i j k / m)`.
    pub(crate) fn inverse_real(&self, mut a: Vec<Complex<f64>>) -> Vec<f64> {
        self.transform(&mut a, true);
        let scale = 1.0 / self.m as f64;
        a.into_iter().map(|c| c.re * scale).collect()
    }

    /// In-place transform (unscaled); `inverse` conjugates the twiddles.
    fn transform(&self, a: &mut [Complex<f64>], inverse: bool) {
        let m = self.m;
        // Bit-reversal permutation.
        let mut j = 0;
        for i in 1..m {
            let mut bit = m >> 1;
            while j & bit != 0 {
                j ^= bit;
                bit >>= 1;
            }
            j |= bit;
            if i < j {
                a.swap(i, j);
            }
        }
        let mut len = 2;
        while len <= m {
            let stride = m / len;
            for start in (0..m).step_by(len) {
                for k in 0..len / 2 {
                    let w = self.twiddles[k * stride];
                    let w = if inverse { w.conj() } else { w };
                    let u = a[start + k];
                    let v = a[start + k + len / 2] * w;
                    a[start + k] = u + v;
                    a[start + k + len / 2] = u - v;
                }
            }
            len <<= 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The transform against the defining sum, and the inverse against the input.
    #[test]
    fn matches_the_discrete_fourier_sum() {
        let x: Vec<f64> = (0..13).map(|k| (k as f64 * 0.7).sin() + 0.1 * k as f64).collect();
        let f = Fft::at_least(x.len());
        assert_eq!(f.len(), 16);
        let big = f.forward_real(x.iter().copied());
        for (j, got) in big.iter().enumerate() {
            let mut s = Complex::new(0.0, 0.0);
            for (k, v) in x.iter().enumerate() {
                let (sn, cs) = (-std::f64::consts::TAU * (j * k) as f64 / 16.0).sin_cos();
                s += Complex::new(cs, sn) * *v;
            }
            assert!((got - s).norm() < 1e-12, "{j}: {got} vs {s}");
        }
        let back = f.inverse_real(big);
        for (k, v) in back.iter().enumerate() {
            let expect = x.get(k).copied().unwrap_or(0.0);
            assert!((v - expect).abs() < 1e-13, "{k}: {v} vs {expect}");
        }
    }
}
