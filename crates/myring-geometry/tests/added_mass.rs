//! Added masses: strip theory against the polynomial closed forms of an n = 2 hull, and Lamb's
//! equivalent spheroid (same length, same volume).
mod common;

use approx::assert_relative_eq;
use myring_geometry::{
    AddedMass, AddedMassMethod, EquivalentSpheroid, Hydrostatics, LambCoefficients, Myring, Quadrature,
};
use std::f64::consts::PI;

#[test]
fn strip_theory_matches_the_closed_form_of_an_n2_hull() {
    // n = 2 makes pi r^2 a polynomial on every section: V, x_cb and the second moment about the
    // CB are exact polynomial integrals. Tolerance 1e-11 (quadrature at 1e-12 plus rounding).
    let (a, b, c, d, th, rho) = (0.1, 0.6, 0.2, 0.12, 15f64.to_radians(), 1025.0);
    let h = Myring::new(a, b, c, d, 2.0, th).unwrap();
    let parts = common::n2_r_squared(a, b, c, d, th);
    let vol: f64 = parts.iter().map(|p| common::n2_disc(p, &[1.0], 0.0)).sum();
    let mom: f64 = parts.iter().map(|p| common::n2_disc(p, &[0.0, 1.0], 0.0)).sum();
    let x_cb = mom / vol;
    let j: f64 = parts.iter().map(|p| common::n2_disc(p, &[0.0, 0.0, 1.0], x_cb)).sum();
    let hs = Hydrostatics::new(&h).unwrap();
    assert_relative_eq!(hs.volume, vol, max_relative = 1e-12);
    assert_relative_eq!(hs.x_cb, x_cb, max_relative = 1e-12);
    let m = AddedMass::strip_theory(&h, &hs, rho, &Quadrature::default()).unwrap();
    assert_eq!(m.method, AddedMassMethod::StripTheory);
    assert_relative_eq!(m.normal, rho * vol, max_relative = 1e-12);
    assert_relative_eq!(m.pitch, rho * j, max_relative = 1e-11);
    // Axial: Lamb's k1 of the equivalent spheroid times the displaced mass.
    let s = EquivalentSpheroid::new(h.length(), vol).unwrap();
    assert_relative_eq!(m.axial, s.coefficients.k1 * rho * vol, max_relative = 1e-12);
}

#[test]
fn equivalent_spheroid_has_the_hulls_length_and_volume() {
    let h = Myring::hulke();
    let hs = Hydrostatics::new(&h).unwrap();
    let s = EquivalentSpheroid::new(h.length(), hs.volume).unwrap();
    assert_relative_eq!(2.0 * s.semi_major, h.length(), max_relative = 1e-15);
    assert_relative_eq!(4.0 / 3.0 * PI * s.semi_major * s.semi_minor.powi(2), hs.volume, max_relative = 1e-14);
    let k = LambCoefficients::from_axis_ratio(s.semi_major / s.semi_minor).unwrap();
    let m = AddedMass::lamb(&h, &hs, 1005.0).unwrap();
    let md = 1005.0 * hs.volume;
    assert_relative_eq!(m.axial, k.k1 * md, max_relative = 1e-14);
    assert_relative_eq!(m.normal, k.k2 * md, max_relative = 1e-14);
    let inertia = md * (s.semi_major.powi(2) + s.semi_minor.powi(2)) / 5.0;
    assert_relative_eq!(m.pitch, k.k_prime * inertia, max_relative = 1e-14);
    // For a slender hull strip theory's m_f3 = rho V exceeds Lamb's k2 rho V (k2 < 1).
    assert!(m.normal < md);
}

#[test]
fn stubby_hulls_whose_spheroid_would_be_oblate_are_refused_by_name() {
    // L = 0.06 m, D = 0.1 m: the spheroid of the same length and volume is oblate.
    let h = Myring::new(0.02, 0.02, 0.02, 0.1, 2.0, 10f64.to_radians()).unwrap();
    let hs = Hydrostatics::new(&h).unwrap();
    let e = AddedMass::lamb(&h, &hs, 1000.0).unwrap_err().to_string();
    assert!(e.contains("length L") && e.contains("oblate"), "{e}");
    assert!(AddedMass::lamb(&h, &hs, -1.0).unwrap_err().to_string().contains("density"));
}
