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
use crate::quadrature::{Estimate, Quadrature};
use crate::{HullError, Myring, Section};
use serde::Serialize;
use std::f64::consts::PI;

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
    /// Centre of buoyancy, measured from the nose tip [m].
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

    /// Displaced mass rho V [kg] at fluid density `density` [kg/m^3].
    pub fn displaced_mass(&self, density: f64) -> f64 {
        density * self.volume
    }

    /// The integrals of one section.
    pub fn section(&self, s: Section) -> &SectionHydrostatics {
        &self.sections[s as usize]
    }
}
