//! Property tests over random valid Myring parameters: continuity at the
//! joints, the tail end, monotone tail, the analytic tail condition, sphere- and cylinder-like
//! limits against closed forms, and convergence under refinement.
mod common;

use myring_geometry::{HullError, Hydrostatics, Mesh, Myring, Quadrature, Section};
use proptest::prelude::*;
use std::f64::consts::PI;

/// (a, b, c, D, n, theta_t) with theta_t a fraction of the largest monotone tail angle
/// atan(3D/(2c)) (capped below 90 deg).
fn params() -> impl Strategy<Value = (f64, f64, f64, f64, f64, f64)> {
    (0.01f64..1.0, 0.01f64..2.0, 0.01f64..1.0, 0.01f64..0.5, 0.3f64..8.0, 0.01f64..1.0).prop_map(
        |(a, b, c, d, n, f)| {
            let max = (1.5 * d / c).atan().min(89f64.to_radians());
            (a, b, c, d, n, f * max)
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn profile_is_continuous_at_both_joints((a, b, c, d, n, th) in params()) {
        let h = Myring::new(a, b, c, d, n, th).unwrap();
        let r = d / 2.0;
        // Nose side of x = a: with eps = h/a, r = R (1 - eps^2)^(1/n), so R - r <= 2 R eps^2 / n
        // and |r'| <= 2 R eps / (n a) (1 + 1e-6) for eps = 1e-4.
        let eps = 1e-4;
        let x = a * (1.0 - eps);
        prop_assert!((r - h.radius(x)).abs() <= 2.0 * r * eps * eps / n + 1e-15 * r);
        prop_assert!(h.slope(x) >= 0.0 && h.slope(x) <= 2.0 * r * eps / (n * a) * (1.0 + 1e-6));
        prop_assert_eq!(h.radius(a), r);
        prop_assert_eq!(h.slope(a), 0.0);
        // Tail side of x = a + b: |R - r| <= |k2| s^2 + |k3| s^3, |r'| <= 2|k2| s + 3|k3| s^2,
        // bounding |k2| <= 3D/(2c^2) + tan/c and |k3| <= D/c^3 + tan/c^2.
        let (k2, k3) = (1.5 * d / (c * c) + th.tan() / c, d / (c * c * c) + th.tan() / (c * c));
        let s = c * eps;
        let x = a + b + s;
        prop_assert!((r - h.radius(x)).abs() <= k2 * s * s + k3 * s * s * s + 1e-15 * r);
        prop_assert!(h.slope(x).abs() <= 2.0 * k2 * s + 3.0 * k3 * s * s + 1e-15);
        prop_assert_eq!(h.radius(a + b), r);
        prop_assert_eq!(h.slope(a + b), 0.0);
    }

    #[test]
    fn tail_ends_at_zero_radius_with_slope_minus_tan_theta((a, b, c, d, n, th) in params()) {
        let h = Myring::new(a, b, c, d, n, th).unwrap();
        let l = h.length();
        // Rounding of the cubic's terms (each <= 3D/2) at s = c, plus the rounding of
        // s = L - a - b itself (a few ulps of L), which the tail's slope tan(theta_t) turns into
        // a radius: the tail is short and thin next to a long nose and body in some cases.
        prop_assert!(h.radius(l).abs() <= 1e-14 * d + 8.0 * f64::EPSILON * l * th.tan());
        let scale = 3.0 * d / c + 3.0 * th.tan();
        prop_assert!((h.slope(l) + th.tan()).abs() <= 1e-13 * scale);
    }

    #[test]
    fn tail_is_monotone_non_increasing_and_non_negative((a, b, c, d, n, th) in params()) {
        let h = Myring::new(a, b, c, d, n, th).unwrap();
        let x0 = a + b;
        let mut prev = h.radius(x0);
        for i in 1..=1000 {
            let r = h.radius(x0 + c * i as f64 / 1000.0);
            prop_assert!(r <= prev + 1e-15 * d && r >= 0.0, "i = {}: {} after {}", i, r, prev);
            prop_assert!(h.slope(x0 + c * i as f64 / 1000.0) <= 1e-15 * d / c);
            prev = r;
        }
    }

    #[test]
    fn tail_condition_is_necessary(c in 0.01f64..1.0, d in 0.01f64..0.5, over in 1e-6f64..1.0) {
        // tan(theta_t) above 3D/(2c) is refused, and the raw cubic (evaluated from the formula,
        // not by the crate) does rise above D/2 just behind the joint: the condition is needed.
        let tan = 1.5 * d / c * (1.0 + over);
        prop_assume!(tan.atan() < 89.9f64.to_radians());
        let e = Myring::new(0.1, 0.5, c, d, 2.0, tan.atan()).unwrap_err();
        prop_assert!(matches!(e, HullError::TailNotMonotone { .. }), "{}", e);
        let p = common::tail_poly(c, d, tan.atan());
        // r - D/2 = s^2 (p2 + p3 s) with p2 > 0 here: positive for 0 < s < p2/|p3|.
        prop_assert!(p[2] > 0.0);
        let s = (0.5 * p[2] / p[3].abs()).min(0.5 * c);
        let r = p[0] + p[2] * s * s + p[3] * s * s * s;
        prop_assert!(r > d / 2.0);
    }

    #[test]
    fn nose_volume_matches_the_closed_form_for_any_index((a, b, c, d, n, th) in params()) {
        // Includes the cylinder-like limit (large n: the nose fills pi R^2 a) through the Beta
        // function, and the body cylinder exactly.
        let hs = Hydrostatics::new(&Myring::new(a, b, c, d, n, th).unwrap()).unwrap();
        let nose = hs.section(Section::Nose);
        prop_assert!((nose.volume / common::nose_volume(a, d, n) - 1.0).abs() < 1e-10);
        prop_assert!(nose.volume < PI * d * d / 4.0 * a);
        let body = hs.section(Section::Body);
        prop_assert!((body.volume / (PI * d * d / 4.0 * b) - 1.0).abs() < 1e-14);
        prop_assert!((body.wetted_area / (PI * d * b) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn sphere_like_nose_is_a_hemisphere(d in 0.01f64..1.0, b in 0.01f64..2.0, c in 0.05f64..1.0) {
        // n = 2, a = D/2: the nose is a hemisphere, V = 2/3 pi R^3, S = 2 pi R^2.
        let r = d / 2.0;
        let h = Myring::new(r, b, c, d, 2.0, 0.5 * (1.5 * d / c).atan()).unwrap();
        let nose = *Hydrostatics::new(&h).unwrap().section(Section::Nose);
        prop_assert!((nose.volume / (2.0 / 3.0 * PI * r.powi(3)) - 1.0).abs() < 1e-11);
        prop_assert!((nose.wetted_area / (2.0 * PI * r * r) - 1.0).abs() < 1e-10);
    }

    #[test]
    fn integrals_converge_under_refinement((a, b, c, d, n, th) in params()) {
        let h = Myring::new(a, b, c, d, n, th).unwrap();
        let fine = Hydrostatics::with_quadrature(&h, &Quadrature::with_rel_tol(1e-13)).unwrap();
        for tol in [1e-4, 1e-8] {
            let s = Hydrostatics::with_quadrature(&h, &Quadrature::with_rel_tol(tol)).unwrap();
            prop_assert!((s.volume / fine.volume - 1.0).abs() <= tol);
            prop_assert!((s.wetted_area / fine.wetted_area - 1.0).abs() <= tol);
            prop_assert!((s.x_cb / fine.x_cb - 1.0).abs() <= 3.0 * tol);
        }
        // The mesh approaches the same volume from the other side of the discretisation.
        let coarse = (Mesh::hull(&h, 40, 16).unwrap().volume() - fine.volume).abs();
        let finer = (Mesh::hull(&h, 160, 64).unwrap().volume() - fine.volume).abs();
        prop_assert!(finer < coarse, "{} !< {}", finer, coarse);
    }

    #[test]
    fn random_meshes_are_watertight((a, b, c, d, n, th) in params(), na in 4usize..40, nc in 3usize..24) {
        let h = Myring::new(a, b, c, d, n, th).unwrap();
        let m = Mesh::hull(&h, na, nc).unwrap();
        prop_assert!(m.check_watertight().is_ok());
        prop_assert!(m.volume() > 0.0);
    }
}
