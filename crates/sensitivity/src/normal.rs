//! Seeded, portable measurement noise: standard normals from the ChaCha8 stream by the
//! Box-Muller transform (Box & Muller 1958, *Ann. Math. Stat.* 29),
//! `z1 = sqrt(-2 ln u1) cos(2 pi u2)`, `z2 = sqrt(-2 ln u1) sin(2 pi u2)`, `u1` in (0, 1].
//!
//! ChaCha8 (`rand_chacha`) yields the same uniform stream on every platform and every thread
//! count, so a seed fixes an experiment's noise exactly (up to the last bit of `ln`, `cos` and
//! `sin` of the platform's libm).
use crate::NoiseModel;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` independent standard normal numbers from `seed` (the first `n` of [`NormalStream`]).
pub fn standard_normals(seed: u64, n: usize) -> Vec<f64> {
    NormalStream::new(seed).take(n).collect()
}

/// An endless stream of independent standard normal numbers from `seed`, for noise that is
/// drawn row by row (the same sequence as [`standard_normals`]).
#[derive(Debug, Clone)]
pub struct NormalStream {
    rng: ChaCha8Rng,
    spare: Option<f64>,
}

impl NormalStream {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self { rng: ChaCha8Rng::seed_from_u64(seed), spare: None }
    }
}

impl Iterator for NormalStream {
    type Item = f64;
    fn next(&mut self) -> Option<f64> {
        if let Some(z2) = self.spare.take() {
            return Some(z2);
        }
        // random::<f64>() is uniform in [0, 1): 1 - u is in (0, 1], so ln never sees 0.
        let u1 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        Some(r * c)
    }
}

/// The outputs `clean` with white Gaussian noise of `noise` added, from `seed` (the normals
/// are used in sample order: Omega2, v1, v3 of the first sample, then the second, ...).
pub fn add_noise(clean: &[[f64; 3]], noise: &NoiseModel, seed: u64) -> Vec<[f64; 3]> {
    let z = standard_normals(seed, 3 * clean.len());
    let s = noise.sigma();
    clean.iter().enumerate().map(|(k, y)| std::array::from_fn(|j| y[j] + s[j] * z[3 * k + j])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normals_have_unit_moments_and_are_reproducible() {
        let n = 200_000;
        let z = standard_normals(7, n);
        assert_eq!(z, standard_normals(7, n));
        assert_ne!(z[..10], standard_normals(8, 10)[..]);
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let kurt = z.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / n as f64 / (var * var);
        // Standard errors: mean 1/sqrt(n) = 2.2e-3, variance sqrt(2/n) = 3.2e-3, kurtosis
        // sqrt(24/n) = 1.1e-2; bounds at 5 standard errors.
        assert!(mean.abs() < 5.0 * (1.0 / n as f64).sqrt(), "mean {mean}");
        assert!((var - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(), "var {var}");
        assert!((kurt - 3.0).abs() < 5.0 * (24.0 / n as f64).sqrt(), "kurtosis {kurt}");
        // An odd count is a prefix of the even one.
        assert_eq!(standard_normals(7, 5)[..], z[..5]);
    }

    #[test]
    fn noise_has_the_model_scale() {
        let clean = vec![[1.0, 2.0, 3.0]; 50_000];
        let noisy = add_noise(&clean, &NoiseModel::default(), 3);
        for (j, s) in NoiseModel::default().sigma().into_iter().enumerate() {
            let var = noisy.iter().map(|y| (y[j] - clean[0][j]).powi(2)).sum::<f64>() / noisy.len() as f64;
            // Relative sd of a sample standard deviation: sqrt(1 / (2 n)) = 3.2e-3; 5 of them.
            assert!((var.sqrt() / s - 1.0).abs() < 5.0 * (0.5 / noisy.len() as f64).sqrt(), "{j}: {var}");
        }
    }
}
