//! Hydrostatics against closed forms: the cylinder exactly, the tail polynomial analytically,
//! the nose through the Beta function, hemisphere and half-spheroid limits, and convergence
//! under refinement of the quadrature tolerance.
mod common;

use approx::assert_relative_eq;
use myring_geometry::hydrostatics::{area_integral, disc_integral};
use myring_geometry::{Hydrostatics, Myring, Quadrature, Section};
use std::f64::consts::PI;

fn hulls() -> Vec<Myring> {
    vec![
        Myring::hulke(),
        Myring::new(0.2, 1.0, 0.5, 0.3, 2.0, 20f64.to_radians()).unwrap(),
        Myring::new(0.05, 0.3, 0.08, 0.1, 0.7, 40f64.to_radians()).unwrap(),
        Myring::new(0.3, 0.1, 0.2, 0.25, 8.0, 5f64.to_radians()).unwrap(),
    ]
}

#[test]
fn body_section_is_the_exact_cylinder() {
    // GK15 is exact for constants and linear weights: agreement to rounding (1e-14).
    for h in hulls() {
        let s = *Hydrostatics::new(&h).unwrap().section(Section::Body);
        let (a, b, r) = (h.nose_length(), h.body_length(), h.diameter() / 2.0);
        assert_relative_eq!(s.volume, PI * r * r * b, max_relative = 1e-14);
        assert_relative_eq!(s.wetted_area, 2.0 * PI * r * b, max_relative = 1e-14);
        assert_relative_eq!(s.moment, PI * r * r * b * (a + b / 2.0), max_relative = 1e-14);
    }
}

#[test]
fn tail_volume_and_moment_match_the_polynomial_closed_form() {
    // r(s) is a cubic, pi r^2 a sextic: exact polynomial integration is the reference; the
    // quadrature (GK15 is exact to degree 22) agrees to rounding, 1e-13.
    for h in hulls() {
        let s = *Hydrostatics::new(&h).unwrap().section(Section::Tail);
        let t = common::tail_poly(h.tail_length(), h.diameter(), h.tail_angle());
        let r2 = common::mul(&t, &t);
        let x0 = h.nose_length() + h.body_length();
        let vol = PI * common::integrate(&r2, 0.0, h.tail_length());
        let mom = PI * common::integrate(&common::mul(&r2, &[x0, 1.0]), 0.0, h.tail_length());
        assert_relative_eq!(s.volume, vol, max_relative = 1e-13);
        assert_relative_eq!(s.moment, mom, max_relative = 1e-13);
    }
}

#[test]
fn nose_volume_and_moment_match_the_beta_function_closed_form() {
    // Reference: pi R^2 a sqrt(pi) Gamma(2/n + 1) / (2 Gamma(2/n + 3/2)) with a Lanczos gamma
    // (relative error ~1e-15); the quadrature is asked for 1e-12. Tolerance 1e-11.
    for n in [0.3, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 7.0, 10.0, 50.0] {
        let h = Myring::new(0.042, 0.688, 0.1, 0.085, n, 25f64.to_radians()).unwrap();
        let s = *Hydrostatics::new(&h).unwrap().section(Section::Nose);
        assert_relative_eq!(s.volume, common::nose_volume(0.042, 0.085, n), max_relative = 1e-11);
        assert_relative_eq!(s.moment, common::nose_moment(0.042, 0.085, n), max_relative = 1e-11);
    }
}

#[test]
fn hemisphere_and_half_spheroid_noses() {
    // n = 2 makes the nose half a spheroid of semi-axes a (along x) and R.
    for (a, d) in [(0.05, 0.1), (0.2, 0.1), (0.02, 0.1)] {
        let h = Myring::new(a, 0.5, 0.1, d, 2.0, 10f64.to_radians()).unwrap();
        let s = *Hydrostatics::new(&h).unwrap().section(Section::Nose);
        let r = d / 2.0;
        assert_relative_eq!(s.volume, 2.0 / 3.0 * PI * r * r * a, max_relative = 1e-12);
        assert_relative_eq!(s.wetted_area, common::half_spheroid_area(a, r), max_relative = 1e-11);
    }
    // The hemisphere: a = R.
    let h = Myring::new(0.05, 0.5, 0.1, 0.1, 2.0, 10f64.to_radians()).unwrap();
    let s = *Hydrostatics::new(&h).unwrap().section(Section::Nose);
    assert_relative_eq!(s.volume, 2.0 / 3.0 * PI * 0.05f64.powi(3), max_relative = 1e-12);
    assert_relative_eq!(s.wetted_area, 2.0 * PI * 0.05f64.powi(2), max_relative = 1e-11);
}

#[test]
fn nose_area_agrees_with_an_independent_parametrisation() {
    // The nose as x = a (1 - cos phi), r = R sin(phi)^(2/n), phi in [0, pi/2]: a different
    // substitution of the same surface integral, integrated to 1e-13. The two must agree to 1e-10.
    for n in [1.0, 3.0, 5.0] {
        let h = Myring::new(0.042, 0.688, 0.1, 0.085, n, 25f64.to_radians()).unwrap();
        let (a, r) = (0.042, 0.0425);
        let q = Quadrature { rel_tol: 1e-13, abs_tol: 0.0, max_intervals: 20_000 };
        let f = |phi: f64| {
            let (s, c) = phi.sin_cos();
            let rr = r * s.powf(2.0 / n);
            let dr = 2.0 * r / n * s.powf(2.0 / n - 1.0) * c;
            2.0 * PI * rr * (a * s).hypot(dr)
        };
        let reference = q.integrate(f, 0.0, PI / 2.0, "reference nose area").unwrap().value;
        let ours = area_integral(&h, Section::Nose, &Quadrature::default()).unwrap().value;
        assert_relative_eq!(ours, reference, max_relative = 1e-10);
    }
}

#[test]
fn integrals_converge_under_refinement_of_the_tolerance() {
    // Reference at rel_tol 1e-14. At each tolerance the error is below the tolerance (the
    // estimate |K15 - G7| is pessimistic), and the answers approach the reference.
    let h = Myring::hulke();
    let tight = Quadrature { rel_tol: 1e-14, abs_tol: 0.0, max_intervals: 20_000 };
    let reference = Hydrostatics::with_quadrature(&h, &tight).unwrap();
    let mut last = (f64::INFINITY, f64::INFINITY);
    for tol in [1e-3, 1e-5, 1e-7, 1e-9, 1e-11] {
        let q = Quadrature::with_rel_tol(tol);
        let s = Hydrostatics::with_quadrature(&h, &q).unwrap();
        let ev = (s.volume - reference.volume).abs() / reference.volume;
        let ea = (s.wetted_area - reference.wetted_area).abs() / reference.wetted_area;
        assert!(ev <= tol && ea <= tol, "tol {tol}: volume {ev:e}, area {ea:e}");
        assert!(ev <= last.0.max(1e-15) && ea <= last.1.max(1e-15), "tol {tol}: not converging");
        last = (ev, ea);
    }
}

#[test]
fn hulke_volume_and_x_cb_from_the_closed_forms() {
    // Whole-hull reference: nose (Beta function) + cylinder + tail (polynomial).
    let h = Myring::hulke();
    let s = Hydrostatics::new(&h).unwrap();
    let (a, b, c, d) = (0.042, 0.688, 0.1, 0.085);
    let t = common::tail_poly(c, d, 25f64.to_radians());
    let t2 = common::mul(&t, &t);
    let r2 = (d / 2.0) * (d / 2.0);
    let vol = common::nose_volume(a, d, 3.0) + PI * r2 * b + PI * common::integrate(&t2, 0.0, c);
    let mom = common::nose_moment(a, d, 3.0)
        + PI * r2 * b * (a + b / 2.0)
        + PI * common::integrate(&common::mul(&t2, &[a + b, 1.0]), 0.0, c);
    assert_relative_eq!(s.volume, vol, max_relative = 1e-12);
    assert_relative_eq!(s.x_cb, mom / vol, max_relative = 1e-12);
    assert_relative_eq!(s.displaced_mass(1005.0), 1005.0 * vol, max_relative = 1e-12);
}

#[test]
fn disc_integral_of_a_weight_matches_the_polynomial_n2_hull() {
    // n = 2: r^2 is a polynomial on every section, so ∫ pi r^2 x^2 dx is exact.
    let (a, b, c, d, th) = (0.1, 0.6, 0.2, 0.12, 15f64.to_radians());
    let h = Myring::new(a, b, c, d, 2.0, th).unwrap();
    let parts = common::n2_r_squared(a, b, c, d, th);
    for (s, part) in Section::ALL.into_iter().zip(parts) {
        let ours = disc_integral(&h, s, |x| x * x, &Quadrature::default(), "test").unwrap().value;
        let exact = common::n2_disc(&part, &[0.0, 0.0, 1.0], 0.0);
        assert_relative_eq!(ours, exact, max_relative = 1e-12);
    }
}
