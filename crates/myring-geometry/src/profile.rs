//! The Myring (1976) hull profile r(x), x from the nose tip, as used by the CFD paper (eqs. 1-2):
//!
//! ```text
//! nose (0 <= x <= a):      r = D/2 [1 - ((x - a)/a)^2]^(1/n)
//! body (a <= x <= a + b):  r = D/2
//! tail (s = x - a - b):    r = D/2 - [3D/(2c^2) - tan(theta_t)/c] s^2 + [D/c^3 - tan(theta_t)/c^2] s^3
//! ```
//!
//! **Tail validity, derived.** With `t = s/c` and `q = c tan(theta_t) / D`,
//! `r = D [1/2 + (q - 3/2) t^2 + (1 - q) t^3] = D (1 - t) [1/2 + t/2 + (q - 1) t^2]` and
//! `dr/dt = D t [-(3 - 2q) + 3 (1 - q) t]`. The bracket is linear in `t`, so it is `<= 0` on
//! `[0, 1]` iff it is at both ends: at `t = 1` it is `-q` (fine for `theta_t >= 0`), at `t = 0`
//! it is `2q - 3`. Hence the tail is **monotone non-increasing iff `tan(theta_t) <= 3D/(2c)`**
//! (otherwise it bulges above D/2 just behind the body). The quadratic factor equals 1/2 at
//! `t = 0` and `q` at `t = 1`, and is either concave (`q < 1`, minimum at an end) or positive, so
//! **`r >= 0` on `[0, c]` iff `q >= 0`**, i.e. `theta_t >= 0`; a negative tail angle would cross
//! the axis before the end. Both conditions are checked by [`Myring::new`].
//!
//! Joints: the nose meets the body with slope 0 for every `n > 0` and the tail leaves it with
//! slope 0, so the profile is C1; it ends at `r(L) = 0` with slope `-tan(theta_t)`.
use crate::HullError;
use crate::error::{check, positive};
use serde::Serialize;

/// The smallest nose index accepted (see [`crate::hydrostatics`], "Sharp noses").
pub const MIN_NOSE_INDEX: f64 = 0.01;

/// The three sections of a Myring hull.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Section {
    /// Nose, `0 <= x <= a`.
    Nose,
    /// Cylindrical mid-body, `a <= x <= a + b`.
    Body,
    /// Cubic tail, `a + b <= x <= L`.
    Tail,
}

impl Section {
    /// All three, nose first.
    pub const ALL: [Section; 3] = [Section::Nose, Section::Body, Section::Tail];
}

/// A validated Myring hull. Lengths in metres, angles in radians; x runs from the nose tip (0)
/// to the tail end (L = a + b + c).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Myring {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    n: f64,
    theta_t: f64,
}

/// A point of the nose in the tip-regular parametrisation `x = a u^n`, `u` in `[0, 1]`:
/// `r = D/2 u (2 - u^n)^(1/n)` is smooth in `u`, which removes the infinite slope at the tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NosePoint {
    /// x [m].
    pub x: f64,
    /// r [m].
    pub r: f64,
    /// r / u = D/2 (2 - u^n)^(1/n) [m] (finite at the tip).
    pub r_over_u: f64,
    /// dr/du [m].
    pub dr_du: f64,
}

impl Myring {
    /// Validates and builds a hull: nose length `a`, mid-body length `b`, tail length `c`,
    /// diameter `D` (m) (all > 0), nose index `n >= 0.01` and tail half-angle `theta_t` (rad) in
    /// `(0, pi/2)` with `tan(theta_t) <= 3D/(2c)` (module docs).
    pub fn new(a: f64, b: f64, c: f64, d: f64, n: f64, theta_t: f64) -> Result<Self, HullError> {
        positive("nose_length a", a)?;
        positive("body_length b", b)?;
        positive("tail_length c", c)?;
        positive("diameter D", d)?;
        check(
            "nose_index n",
            n,
            n >= MIN_NOSE_INDEX,
            "must be at least 0.01 (a sharper nose is a needle ending in a flat face, whose profile power 1/n overflows)",
        )?;
        check(
            "tail_angle theta_t [rad]",
            theta_t,
            theta_t > 0.0,
            "must be > 0 (theta_t <= 0 makes the tail radius negative before the tail end)",
        )?;
        check("tail_angle theta_t [rad]", theta_t, theta_t < std::f64::consts::FRAC_PI_2, "must be < pi/2 (90 deg)")?;
        let (tan, limit) = (theta_t.tan(), 1.5 * d / c);
        if tan > limit {
            return Err(HullError::TailNotMonotone {
                theta_t_deg: theta_t.to_degrees(),
                tan_theta_t: tan,
                limit,
                diameter: d,
                tail_length: c,
            });
        }
        Ok(Self { a, b, c, d, n, theta_t })
    }

    /// The CFD paper's "Hulke": a = 0.042, b = 0.688, c = 0.1, D = 0.085 m, n = 3,
    /// theta_t = 25 deg (L = 0.83 m).
    pub fn hulke() -> Self {
        Self::new(0.042, 0.688, 0.1, 0.085, 3.0, 25f64.to_radians()).expect("Hulke is a valid hull")
    }

    /// Nose length a (m).
    pub fn nose_length(&self) -> f64 {
        self.a
    }
    /// Mid-body length b (m).
    pub fn body_length(&self) -> f64 {
        self.b
    }
    /// Tail length c (m).
    pub fn tail_length(&self) -> f64 {
        self.c
    }
    /// Maximum diameter D (m).
    pub fn diameter(&self) -> f64 {
        self.d
    }
    /// Nose index n [-].
    pub fn nose_index(&self) -> f64 {
        self.n
    }
    /// Tail half-angle theta_t (rad).
    pub fn tail_angle(&self) -> f64 {
        self.theta_t
    }
    /// Total length L = a + b + c (m).
    pub fn length(&self) -> f64 {
        self.a + self.b + self.c
    }
    /// Fineness ratio L/D [-].
    pub fn fineness(&self) -> f64 {
        self.length() / self.d
    }

    /// The x-range of a section (m).
    pub fn section_range(&self, s: Section) -> (f64, f64) {
        match s {
            Section::Nose => (0.0, self.a),
            Section::Body => (self.a, self.a + self.b),
            Section::Tail => (self.a + self.b, self.length()),
        }
    }

    /// The section containing `x` (joints belong to the body; `x` outside `[0, L]` to the nearest end).
    pub fn section_at(&self, x: f64) -> Section {
        if x < self.a {
            Section::Nose
        } else if x <= self.a + self.b {
            Section::Body
        } else {
            Section::Tail
        }
    }

    /// Tail cubic coefficients `(k2, k3)`: `r = D/2 - k2 s^2 + k3 s^3`.
    fn tail_coefficients(&self) -> (f64, f64) {
        let (c, d, tan) = (self.c, self.d, self.theta_t.tan());
        (1.5 * d / (c * c) - tan / c, d / (c * c * c) - tan / (c * c))
    }

    /// Radius r(x) (m); 0 outside `[0, L]`.
    pub fn radius(&self, x: f64) -> f64 {
        if !(0.0..=self.length()).contains(&x) {
            return 0.0;
        }
        match self.section_at(x) {
            Section::Nose => {
                // 1 - ((x - a)/a)^2 = t (2 - t) with t = x/a: no cancellation near the tip.
                let t = x / self.a;
                0.5 * self.d * (t * (2.0 - t)).max(0.0).powf(1.0 / self.n)
            }
            Section::Body => 0.5 * self.d,
            Section::Tail => {
                let s = x - self.a - self.b;
                let (k2, k3) = self.tail_coefficients();
                (0.5 * self.d - k2 * s * s + k3 * s * s * s).max(0.0)
            }
        }
    }

    /// Slope dr/dx [-]; `+inf` at the nose tip when `n > 1`, 0 outside `[0, L]`.
    pub fn slope(&self, x: f64) -> f64 {
        if !(0.0..=self.length()).contains(&x) {
            return 0.0;
        }
        match self.section_at(x) {
            Section::Nose => {
                let t = x / self.a;
                let (xi, w) = (1.0 - t, (t * (2.0 - t)).max(0.0));
                if xi == 0.0 {
                    return 0.0;
                }
                self.d * xi / (self.n * self.a) * w.powf(1.0 / self.n - 1.0)
            }
            Section::Body => 0.0,
            Section::Tail => {
                let s = x - self.a - self.b;
                let (k2, k3) = self.tail_coefficients();
                -2.0 * k2 * s + 3.0 * k3 * s * s
            }
        }
    }

    /// The nose at parameter `u` in `[0, 1]` (`x = a u^n`).
    pub(crate) fn nose_point(&self, u: f64) -> NosePoint {
        let (n, big_r) = (self.n, 0.5 * self.d);
        let un = u.powf(n);
        let w = 2.0 - un;
        let r_over_u = big_r * w.powf(1.0 / n);
        NosePoint { x: self.a * un, r: r_over_u * u, r_over_u, dr_du: 2.0 * big_r * (1.0 - un) * w.powf(1.0 / n - 1.0) }
    }

    /// dx/du of the nose parametrisation times `u`: `a n u^n` (finite for every `n > 0`).
    pub(crate) fn nose_u_dx_du(&self, u: f64) -> f64 {
        self.a * self.n * u.powf(self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn hulke_length_and_fineness() {
        let h = Myring::hulke();
        assert_relative_eq!(h.length(), 0.83, max_relative = 1e-14);
        // The paper prints L/D = 9.76 (two decimals).
        assert!((h.fineness() - 9.76).abs() < 0.005, "{}", h.fineness());
    }

    #[test]
    fn every_invalid_parameter_is_named_with_its_value_and_condition() {
        let t = 25f64.to_radians();
        let cases = [
            (Myring::new(0.0, 0.688, 0.1, 0.085, 3.0, t), "nose_length a", "> 0"),
            (Myring::new(0.042, -1.0, 0.1, 0.085, 3.0, t), "body_length b", "-1"),
            (Myring::new(0.042, 0.688, f64::NAN, 0.085, 3.0, t), "tail_length c", "finite"),
            (Myring::new(0.042, 0.688, 0.1, 0.0, 3.0, t), "diameter D", "> 0"),
            (Myring::new(0.042, 0.688, 0.1, 0.085, -3.0, t), "nose_index n", "-3"),
            (Myring::new(0.042, 0.688, 0.1, 0.085, 3.0, 0.0), "tail_angle", "negative"),
            (Myring::new(0.042, 0.688, 0.1, 0.085, 3.0, 1.6), "tail_angle", "pi/2"),
            (Myring::new(0.042, 0.688, 0.1, 0.085, 3.0, 60f64.to_radians()), "tail_angle", "monotone"),
        ];
        for (r, name, cond) in cases {
            let e = r.unwrap_err().to_string();
            assert!(e.contains(name) && e.contains(cond), "{e}");
        }
    }

    #[test]
    fn monotonicity_limit_is_exactly_tan_theta_equals_3d_over_2c() {
        // At the limit the tail is flat to second order at the joint; just above it bulges.
        let (c, d) = (0.1f64, 0.085);
        let limit = (1.5 * d / c).atan();
        assert!(Myring::new(0.042, 0.688, c, d, 3.0, limit).is_ok());
        let e = Myring::new(0.042, 0.688, c, d, 3.0, limit * (1.0 + 1e-9)).unwrap_err();
        assert!(matches!(e, HullError::TailNotMonotone { .. }), "{e}");
    }

    #[test]
    fn radius_and_slope_at_the_ends_and_joints() {
        let h = Myring::hulke();
        let (a, b, big_r) = (h.nose_length(), h.body_length(), 0.5 * h.diameter());
        assert_eq!(h.radius(0.0), 0.0);
        assert_eq!(h.slope(0.0), f64::INFINITY);
        assert_eq!(h.radius(a), big_r);
        assert_eq!(h.slope(a), 0.0);
        assert_eq!(h.radius(a + b), big_r);
        assert!(h.radius(h.length()).abs() < 1e-16);
        assert_relative_eq!(h.slope(h.length()), -h.tail_angle().tan(), max_relative = 1e-12);
        assert_eq!(h.radius(-1.0), 0.0);
        assert_eq!(h.radius(1.0), 0.0);
    }

    #[test]
    fn nose_parametrisation_reproduces_the_explicit_profile() {
        let h = Myring::hulke();
        for i in 0..=50 {
            let u = i as f64 / 50.0;
            let p = h.nose_point(u);
            assert_relative_eq!(p.r, h.radius(p.x), max_relative = 1e-12, epsilon = 1e-16);
            // dr/du against a central difference (step 1e-6, truncation ~1e-12).
            if i > 0 && i < 50 {
                let fd = (h.nose_point(u + 1e-6).r - h.nose_point(u - 1e-6).r) / 2e-6;
                assert_relative_eq!(p.dr_du, fd, max_relative = 1e-6, epsilon = 1e-9);
            }
        }
    }
}
