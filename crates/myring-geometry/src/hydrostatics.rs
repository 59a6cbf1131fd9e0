//! Volume, wetted area and centre of buoyancy of a Myring hull by adaptive Gauss-Kronrod
//! quadrature ([`crate::quadrature`]), section by section:
//!
//! ```text
//! V = ∫ pi r^2 dx,   S = ∫ 2 pi r sqrt(1 + r'^2) dx,   x_cb = ∫ pi r^2 x dx / V  (from the nose tip)
//! ```
//!
//! The nose slope is infinite at the tip for `n > 1` (`r ~ x^(1/n)`), so the nose is integrated
//! in the parameter `u` of `x = a u^n`, in which `r = D/2 u (2 - u^n)^(1/n)` is smooth and both
//! integrands, `pi r^2 x_u` and `2 pi r sqrt(x_u^2 + r_u^2)`, are bounded for every `n > 0`.
//! The body and the tail are smooth in `x`.
//!
//! **Blunt noses.** For a large nose index the parametrisation crowds every `x` into
//! `u -> 1` (`x = a u^n`), and the profile becomes a cylinder with a flat disc at the tip: at
//! `n = 3e5`, `r` reaches `0.9977 R` at `t = x / a = 1e-300`. Above [`U_PARAM_MAX_INDEX`] the
//! nose is therefore integrated in `x` for the volume and the moment (the integrand
//! `pi r^2 = pi R^2 (t (2 - t))^(2/n)` is bounded), and its surface in two parts split where the
//! slope is 1: the steep tip in `r` (`ds = sqrt(1 + x_r^2) dr`, `x_r <= 1`), the rest in `x`
//! (`ds = sqrt(1 + r_x^2) dx`, `r_x <= 1`). As `n -> infinity` the volume tends to `pi R^2 a`
//! and the area to `2 pi R a + pi R^2`, which the tests check.
//!
//! **Sharp noses.** [`crate::Myring::new`] refuses `n` below `0.01`: `(2 - u^n)^(1/n)`
//! overflows near `n = 1e-3`, and such a nose is a needle ending in a flat face at `x = a`.
use crate::quadrature::{Estimate, Quadrature};
use crate::{HullError, Myring, Section};
use serde::Serialize;
use std::f64::consts::PI;

/// Above this nose index the nose is integrated in `x` and `r` instead of `u` (module docs).
pub const U_PARAM_MAX_INDEX: f64 = 64.0;

/// The two sums of estimates.
fn sum(a: Estimate, b: Estimate) -> Estimate {
    Estimate { value: a.value + b.value, error: a.error + b.error, intervals: a.intervals + b.intervals }
}

/// For a blunt nose (`n > 1`): the `x` in `(0, a)` where the slope `dr/dx` is 1 (it falls
/// monotonically from infinity at the tip to 0 at the joint), by bisection in `ln x`.
fn unit_slope_x(hull: &Myring) -> f64 {
    let a = hull.nose_length();
    let (mut lo, mut hi) = ((1e-300_f64).ln(), a.ln());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if hull.slope(mid.exp()) > 1.0 { lo = mid } else { hi = mid }
    }
    (0.5 * (lo + hi)).exp().min(a)
}

/// `∫ pi r(x)^2 w(x) dx` over one section: the volume for `w = 1`, the first moment for
/// `w = x`, the strip-theory pitch inertia per unit density for `w = (x - x_cb)^2`.
pub fn disc_integral<W: Fn(f64) -> f64>(
    hull: &Myring,
    section: Section,
    weight: W,
    quadrature: &Quadrature,
    quantity: &'static str,
) -> Result<Estimate, HullError> {
    match section {
        Section::Nose if hull.nose_index() > U_PARAM_MAX_INDEX => {
            // In x, split at the unit slope so that each piece sees one scale.
            let f = |x: f64| PI * hull.radius(x).powi(2) * weight(x);
            let xs = unit_slope_x(hull);
            Ok(sum(
                quadrature.integrate(f, 0.0, xs, quantity)?,
                quadrature.integrate(f, xs, hull.nose_length(), quantity)?,
            ))
        }
        Section::Nose => quadrature.integrate(
            |u| {
                let p = hull.nose_point(u);
                // pi r^2 x_u = pi (r/u)^2 u (u x_u): bounded at u = 0 for every n > 0.
                PI * p.r_over_u * p.r_over_u * u * hull.nose_u_dx_du(u) * weight(p.x)
            },
            0.0,
            1.0,
            quantity,
        ),
        _ => {
            let (lo, hi) = hull.section_range(section);
            quadrature.integrate(
                |x| {
                    let r = hull.radius(x);
                    PI * r * r * weight(x)
                },
                lo,
                hi,
                quantity,
            )
        }
    }
}

/// Wetted (lateral surface) area `∫ 2 pi r ds` of one section [m^2].
pub fn area_integral(hull: &Myring, section: Section, quadrature: &Quadrature) -> Result<Estimate, HullError> {
    match section {
        Section::Nose if hull.nose_index() > U_PARAM_MAX_INDEX => {
            let (a, big_r, n) = (hull.nose_length(), 0.5 * hull.diameter(), hull.nose_index());
            let xs = unit_slope_x(hull);
            let rs = hull.radius(xs);
            // The tip in r: x = a (1 - sqrt(1 - rho^n)), x_r = a n rho^(n-1) / (2 R sqrt(1 - rho^n)).
            let tip = quadrature.integrate(
                |r| {
                    let rho = r / big_r;
                    let rn = rho.powf(n);
                    let x_r = a * n * rho.powf(n - 1.0) / (2.0 * big_r * (1.0 - rn).sqrt());
                    2.0 * PI * r * x_r.hypot(1.0)
                },
                0.0,
                rs,
                "nose wetted area",
            )?;
            let rest = quadrature.integrate(
                |x| 2.0 * PI * hull.radius(x) * hull.slope(x).hypot(1.0),
                xs,
                a,
                "nose wetted area",
            )?;
            Ok(sum(tip, rest))
        }
        Section::Nose => quadrature.integrate(
            |u| {
                let p = hull.nose_point(u);
                // 2 pi r sqrt(x_u^2 + r_u^2) = 2 pi (r/u) sqrt((u x_u)^2 + (u r_u)^2).
                2.0 * PI * p.r_over_u * hull.nose_u_dx_du(u).hypot(u * p.dr_du)
            },
            0.0,
            1.0,
            "nose wetted area",
        ),
        _ => {
            let (lo, hi) = hull.section_range(section);
            quadrature.integrate(
                |x| 2.0 * PI * hull.radius(x) * hull.slope(x).hypot(1.0),
                lo,
                hi,
                if section == Section::Body { "body wetted area" } else { "tail wetted area" },
            )
        }
    }
}

/// Integrals of one section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionHydrostatics {
    /// Which section.
    pub section: Section,
    /// Volume [m^3].
    pub volume: f64,
    /// Wetted area [m^2].
    pub wetted_area: f64,
    /// First moment of volume about the nose tip, `∫ pi r^2 x dx` [m^4].
    pub moment: f64,
    /// Quadrature error estimates of (volume, wetted area, moment).
    pub error: [f64; 3],
}

/// Hydrostatics of the whole hull.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Hydrostatics {
    /// Displaced volume V [m^3].
    pub volume: f64,
    /// Wetted area S [m^2].
    pub wetted_area: f64,
    /// Centre of buoyancy, measured from the nose tip (m).
    pub x_cb: f64,
    /// Nose, body and tail.
    pub sections: [SectionHydrostatics; 3],
}

impl Hydrostatics {
    /// The hydrostatics with the default quadrature (relative tolerance 1e-12).
    pub fn new(hull: &Myring) -> Result<Self, HullError> {
        Self::with_quadrature(hull, &Quadrature::default())
    }

    /// The hydrostatics with the given quadrature tolerances.
    pub fn with_quadrature(hull: &Myring, q: &Quadrature) -> Result<Self, HullError> {
        let names = [("nose volume", "nose moment"), ("body volume", "body moment"), ("tail volume", "tail moment")];
        let mut sections = [Section::Nose, Section::Body, Section::Tail].map(|section| SectionHydrostatics {
            section,
            volume: 0.0,
            wetted_area: 0.0,
            moment: 0.0,
            error: [0.0; 3],
        });
        for (s, (vn, mn)) in sections.iter_mut().zip(names) {
            let v = disc_integral(hull, s.section, |_| 1.0, q, vn)?;
            let a = area_integral(hull, s.section, q)?;
            let m = disc_integral(hull, s.section, |x| x, q, mn)?;
            *s = SectionHydrostatics {
                volume: v.value,
                wetted_area: a.value,
                moment: m.value,
                error: [v.error, a.error, m.error],
                ..*s
            };
        }
        let volume: f64 = sections.iter().map(|s| s.volume).sum();
        let wetted_area = sections.iter().map(|s| s.wetted_area).sum();
        let x_cb = sections.iter().map(|s| s.moment).sum::<f64>() / volume;
        Ok(Self { volume, wetted_area, x_cb, sections })
    }

    /// Displaced mass rho V (kg) at fluid density `density` [kg/m^3].
    pub fn displaced_mass(&self, density: f64) -> f64 {
        density * self.volume
    }

    /// The integrals of one section.
    pub fn section(&self, s: Section) -> &SectionHydrostatics {
        &self.sections[s as usize]
    }
}
