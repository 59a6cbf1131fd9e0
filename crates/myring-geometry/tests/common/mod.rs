//! Independent references for the tests: polynomial arithmetic, the gamma function and closed
//! forms of the Myring sections, written from the formulas (not from the crate's code).
#![allow(dead_code)]
use std::f64::consts::PI;

/// Coefficients `c[k]` of `sum c[k] x^k`.
pub type Poly = Vec<f64>;

/// Product of two polynomials.
pub fn mul(p: &[f64], q: &[f64]) -> Poly {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

/// Exact integral of a polynomial over `[lo, hi]`.
pub fn integrate(p: &[f64], lo: f64, hi: f64) -> f64 {
    p.iter().enumerate().map(|(k, c)| c * (hi.powi(k as i32 + 1) - lo.powi(k as i32 + 1)) / (k as f64 + 1.0)).sum()
}

/// The polynomial `p(x - shift)` expressed in powers of x (for moving a section to its place).
pub fn shift(p: &[f64], shift: f64) -> Poly {
    // p(x - s) = sum c_k (x - s)^k
    let mut out = vec![0.0; p.len()];
    let mut power: Poly = vec![1.0]; // (x - s)^k
    for c in p {
        for (i, v) in power.iter().enumerate() {
            out[i] += c * v;
        }
        power = mul(&power, &[-shift, 1.0]);
    }
    out
}

/// Tail radius polynomial in s = x - a - b, coefficients from the `myring-geometry` README, "The Myring profile":
/// r = D/2 - [3D/(2c^2) - tan/c] s^2 + [D/c^3 - tan/c^2] s^3.
pub fn tail_poly(c: f64, d: f64, theta_t: f64) -> Poly {
    let t = theta_t.tan();
    vec![d / 2.0, 0.0, -(3.0 * d / (2.0 * c * c) - t / c), d / (c * c * c) - t / (c * c)]
}

/// Lanczos approximation of Gamma(z), z >= 0.5 (g = 7, 9 terms; relative error ~1e-15).
pub fn gamma(z: f64) -> f64 {
    const P: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    assert!(z >= 0.5);
    let z = z - 1.0;
    let mut x = P[0];
    for (i, p) in P.iter().enumerate().skip(1) {
        x += p / (z + i as f64);
    }
    let t = z + 7.5;
    (2.0 * PI).sqrt() * t.powf(z + 0.5) * (-t).exp() * x
}

/// ∫0^1 (1 - xi^2)^p dxi = sqrt(pi) Gamma(p + 1) / (2 Gamma(p + 3/2)).
pub fn wallis(p: f64) -> f64 {
    PI.sqrt() * gamma(p + 1.0) / (2.0 * gamma(p + 1.5))
}

/// Nose volume pi R^2 a ∫0^1 (1 - xi^2)^(2/n) dxi.
pub fn nose_volume(a: f64, d: f64, n: f64) -> f64 {
    PI * (d / 2.0).powi(2) * a * wallis(2.0 / n)
}

/// Nose first moment about the tip: with x = a (1 - xi),
/// pi R^2 a^2 [∫(1 - xi^2)^p - ∫ xi (1 - xi^2)^p] = pi R^2 a^2 [wallis(p) - 1/(2(p + 1))].
pub fn nose_moment(a: f64, d: f64, n: f64) -> f64 {
    let p = 2.0 / n;
    PI * (d / 2.0).powi(2) * a * a * (wallis(p) - 1.0 / (2.0 * (p + 1.0)))
}

/// Lateral area of half a spheroid with polar semi-axis `a` (along x) and equatorial radius `r`.
pub fn half_spheroid_area(a: f64, r: f64) -> f64 {
    if (a - r).abs() < 1e-15 * r {
        2.0 * PI * r * r
    } else if a > r {
        let e = (1.0 - (r / a).powi(2)).sqrt();
        PI * r * r * (1.0 + a / (r * e) * e.asin())
    } else {
        let e = (1.0 - (a / r).powi(2)).sqrt();
        PI * r * r * (1.0 + (1.0 - e * e) / e * e.atanh())
    }
}

/// r^2 of a whole hull with an n = 2 nose, as three polynomials in a local coordinate
/// s = x - x0 on [0, len]: `(poly, x0, len)`. With n = 2, r^2 = R^2 (2x/a - x^2/a^2) on the nose.
/// Local coordinates avoid the cancellation of expanding the tail in powers of x.
pub fn n2_r_squared(a: f64, b: f64, c: f64, d: f64, theta_t: f64) -> [(Poly, f64, f64); 3] {
    let r2 = (d / 2.0).powi(2);
    let nose = vec![0.0, 2.0 * r2 / a, -r2 / (a * a)];
    let body = vec![r2];
    let t = tail_poly(c, d, theta_t);
    [(nose, 0.0, a), (body, a, b), (mul(&t, &t), a + b, c)]
}

/// `∫ pi r^2 w(x) dx` over a section given by [`n2_r_squared`], for a polynomial weight
/// `w` given in powers of `(x - x_w)`.
pub fn n2_disc(part: &(Poly, f64, f64), weight: &[f64], x_w: f64) -> f64 {
    let (p, x0, len) = part;
    // w(x) in powers of s = x - x0: w(s + x0 - x_w).
    let w = shift(weight, x_w - x0);
    PI * integrate(&mul(p, &w), 0.0, *len)
}
