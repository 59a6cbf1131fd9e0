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

/// Blunt noses (issue input `--nose-index 3e5`): the volume keeps its nose. Against the
/// closed form (the Lanczos gamma, relative error ~1e-15) for indices on both sides of the
/// switch to the x and r parametrisations, and against the limit: as n -> infinity the nose
/// volume is pi R^2 a (1 + (2 ln 2 - 2) 2 / n + O(1/n^2)) and its area 2 pi R a + pi R^2 (the
/// side of a cylinder and the flat disc at its tip).
#[test]
fn blunt_noses_keep_their_volume_and_area() {
    let (a, d) = (0.042, 0.085);
    let r = d / 2.0;
    for n in [50.0, 64.0, 64.5, 100.0, 1e3, 1e4, 3e5, 1e8] {
        let h = Myring::new(a, 0.688, 0.1, d, n, 25f64.to_radians()).unwrap();
        let s = *Hydrostatics::new(&h).unwrap().section(Section::Nose);
        assert_relative_eq!(s.volume, common::nose_volume(a, d, n), max_relative = 1e-10);
        if n >= 1e4 {
            let limit = PI * r * r * a * (1.0 + (2.0 * 2f64.ln() - 2.0) * 2.0 / n);
            // The expansion's remainder is O(1/n^2).
            assert_relative_eq!(s.volume, limit, max_relative = 10.0 / (n * n) + 1e-12);
            // The area approaches its limit like ln(n) / n.
            let area_limit = 2.0 * PI * r * a + PI * r * r;
            assert_relative_eq!(s.wetted_area, area_limit, max_relative = 20.0 * n.ln() / n);
        }
    }
    // The whole hull at n = 3e5: nose, body and tail (was 0.0041599 m^3, the nose lost).
    let h = Myring::new(a, 0.688, 0.1, d, 3e5, 25f64.to_radians()).unwrap();
    let v = Hydrostatics::new(&h).unwrap().volume;
    assert!((v - 0.0044).abs() < 1e-4, "{v}");
}

/// The two nose parametrisations agree where both are accurate (n = 10, 30, 60): the area by
/// the split x/r integrals against the u integral the default path uses.
#[test]
fn blunt_nose_parametrisation_agrees_with_the_default_one() {
    for n in [10.0, 30.0, 60.0] {
        let h = Myring::new(0.042, 0.688, 0.1, 0.085, n, 25f64.to_radians()).unwrap();
        let by_u = area_integral(&h, Section::Nose, &Quadrature::default()).unwrap().value;
        // The same surface integral split at the unit slope, in r and x, written out here.
        let (a, big_r) = (0.042f64, 0.0425);
        let q = Quadrature { rel_tol: 1e-13, abs_tol: 0.0, max_intervals: 20_000 };
        let (mut lo, mut hi) = (1e-300f64.ln(), a.ln());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if h.slope(mid.exp()) > 1.0 { lo = mid } else { hi = mid }
        }
        let xs = (0.5 * (lo + hi)).exp();
        let tip = q
            .integrate(
                |r| {
                    let rho = r / big_r;
                    let x_r = a * n * rho.powf(n - 1.0) / (2.0 * big_r * (1.0 - rho.powf(n)).sqrt());
                    2.0 * PI * r * x_r.hypot(1.0)
                },
                0.0,
                h.radius(xs),
                "tip",
            )
            .unwrap()
            .value;
        let rest = q.integrate(|x| 2.0 * PI * h.radius(x) * h.slope(x).hypot(1.0), xs, a, "rest").unwrap().value;
        assert_relative_eq!(by_u, tip + rest, max_relative = 1e-10);
    }
}

/// Sharp noses below n = 0.01 are refused with the reason (was "error estimate inf >
/// tolerance inf").
#[test]
fn sharp_noses_are_refused_with_the_reason() {
    let e = Myring::new(0.042, 0.688, 0.1, 0.085, 1e-5, 25f64.to_radians()).unwrap_err().to_string();
    assert!(e.starts_with("nose_index n = 1e-5: must be at least 0.01"), "{e}");
    let nose = |n: f64| {
        let h = Myring::new(0.042, 0.688, 0.1, 0.085, n, 25f64.to_radians()).unwrap();
        *Hydrostatics::new(&h).unwrap().section(Section::Nose)
    };
    assert_relative_eq!(nose(0.05).volume, common::nose_volume(0.042, 0.085, 0.05), max_relative = 1e-9);
    // At the limit itself (the closed form's gamma overflows there): finite, positive, below n = 0.05.
    let s = nose(0.01);
    assert!(s.volume > 0.0 && s.volume < nose(0.05).volume && s.wetted_area.is_finite(), "{s:?}");
}
