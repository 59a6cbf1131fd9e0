//! CFD tables: parsing errors name line and field; the interpolating model reproduces the table
//! at its nodes and carries dual-number derivatives; the least-squares fit recovers known K's.
use approx::assert_relative_eq;
use glider_model::{HydrodynamicModel, QuadraticHydro};
use lsq_solver::{FaerSvd, NalgebraSvd};
use myring_geometry::cfd::{CfdError, CfdTable, ReferenceConditions, TabulatedHydro, fit_quadratic};
use num_dual::Dual64;

const TRUE_K: [f64; 6] = [0.3, 132.5, 2.15, 25.0, -0.2, -100.0];

fn reference() -> ReferenceConditions {
    ReferenceConditions::new(0.1, 0.83, 0.5, 1005.0).unwrap()
}

/// A table generated from known K's at alpha = -8..8 deg in 2-deg steps (the paper's sweep):
/// C = K / (1/2 rho S), times 1/l for the moment. Written with round-trip precision.
fn synthetic_csv(k: [f64; 6], r: &ReferenceConditions) -> String {
    let q = 0.5 * r.density * r.area;
    let mut s = String::from("# synthetic table\nalpha_deg,cl,cd,cm\n");
    for i in -4..=4 {
        let deg = 2.0 * i as f64;
        let a = deg.to_radians();
        let (cl, cd, cm) = ((k[0] + k[1] * a) / q, (k[2] + k[3] * a * a) / q, (k[4] + k[5] * a) / (q * r.length));
        s += &format!("{deg:?}, {cl:e}, {cd:e}, {cm:e}\n\n");
    }
    s
}

fn table() -> CfdTable {
    CfdTable::from_csv_str(&synthetic_csv(TRUE_K, &reference()), "synthetic.csv").unwrap()
}

#[test]
fn fit_recovers_known_coefficients_with_both_backends() {
    // Noiseless data that the model represents exactly: recovery to rounding. Tolerance 1e-10
    // relative to the largest coefficient (the SVD solve of a 9x2 problem is accurate to ~1e-14).
    let (t, r) = (table(), reference());
    for fit in [fit_quadratic(&t, &r, &NalgebraSvd::new()).unwrap(), fit_quadratic(&t, &r, &FaerSvd::new()).unwrap()] {
        for (got, want) in fit.hydro.six().iter().zip(TRUE_K) {
            assert!((got - want).abs() <= 1e-10 * 132.5, "{got} vs {want}");
        }
        let q = r.half_rho_s() * r.speed * r.speed;
        assert!(fit.rms.lift < 1e-12 * q && fit.rms.drag < 1e-12 * q && fit.rms.moment < 1e-12 * q, "{:?}", fit.rms);
        assert_eq!(fit.hydro.k_omega2, 0.0);
    }
}

#[test]
fn fit_residuals_are_the_rms_of_the_force_misfit() {
    // A cubic lift term the quadratic model cannot represent: the reported rms must equal the rms
    // of (table force - fitted force) recomputed here from the fitted K's.
    let r = reference();
    let q = r.half_rho_s();
    let mut text = String::from("alpha_deg,cl,cd,cm\n");
    for deg in [-8.0f64, -5.0, -1.0, 0.0, 2.0, 3.0, 7.0] {
        let a = deg.to_radians();
        text += &format!(
            "{deg},{:e},{:e},{:e}\n",
            (132.5 * a + 400.0 * a.powi(3)) / q,
            (2.0 + 30.0 * a * a + a.powi(4)) / q,
            -0.5 * a / q
        );
    }
    let t = CfdTable::from_csv_str(&text, "cubic.csv").unwrap();
    let fit = fit_quadratic(&t, &r, &NalgebraSvd::new()).unwrap();
    let v2 = r.speed * r.speed;
    let rms = |f: &dyn Fn(usize, f64) -> f64| {
        ((0..t.len()).map(|i| f(i, t.alpha_deg[i].to_radians()).powi(2)).sum::<f64>() / t.len() as f64).sqrt()
    };
    let k = fit.hydro;
    let lift = rms(&|i, a| q * v2 * t.cl[i] - (k.k_l0 + k.k_l * a) * v2);
    let drag = rms(&|i, a| q * v2 * t.cd[i] - (k.k_d0 + k.k_d * a * a) * v2);
    assert_relative_eq!(fit.rms.lift, lift, max_relative = 1e-9);
    assert_relative_eq!(fit.rms.drag, drag, max_relative = 1e-9);
    assert!(fit.rms.lift > 1e-3 && fit.rms.moment < 1e-12);
}

#[test]
fn toml_section_is_a_valid_hydrodynamics_table() {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        hydrodynamics: QuadraticHydro,
    }
    let fit = fit_quadratic(&table(), &reference(), &NalgebraSvd::new()).unwrap();
    let text = fit.toml_section();
    assert!(text.starts_with("[hydrodynamics]"));
    let back: File = toml::from_str(&text).unwrap();
    assert_eq!(back.hydrodynamics, fit.hydro, "round trip must be exact");
    for key in ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m"] {
        assert!(text.lines().any(|l| l.starts_with(&format!("{key} = "))), "missing {key}");
    }
}

#[test]
fn interpolated_model_equals_the_table_at_the_nodes() {
    let (t, r) = (table(), reference());
    let model = TabulatedHydro::new(t.clone(), r).unwrap();
    for v in [0.3f64, 0.5, 1.2] {
        let q = 0.5 * r.density * r.area * v * v;
        for i in 0..t.len() {
            let f = HydrodynamicModel::<f64>::forces(&model, t.alpha_deg[i].to_radians(), v * v, 0.0);
            assert_relative_eq!(f.lift, q * t.cl[i], max_relative = 1e-13, epsilon = 1e-15);
            assert_relative_eq!(f.drag, q * t.cd[i], max_relative = 1e-13);
            assert_relative_eq!(f.moment, q * r.length * t.cm[i], max_relative = 1e-13, epsilon = 1e-15);
        }
    }
}

#[test]
fn interpolation_error_of_the_quadratic_drag_is_bounded() {
    // Linear interpolation of K_D alpha^2 errs by K_D (a - a0)(a1 - a) <= K_D h^2 / 4 (h = 2 deg)
    // (max|f"| h^2 / 8 with f" = 2 K_D), always from above.
    let model = TabulatedHydro::new(table(), reference()).unwrap();
    let h = 2f64.to_radians();
    for k in 0..=320 {
        let a = (-8.0 + 0.05 * k as f64).to_radians();
        let f = HydrodynamicModel::<f64>::forces(&model, a, 1.0, 0.0);
        let exact = TRUE_K[2] + TRUE_K[3] * a * a;
        assert!(
            f.drag >= exact - 1e-12 && f.drag - exact <= TRUE_K[3] * h * h / 4.0 + 1e-12,
            "{k}: {} {exact}",
            f.drag
        );
        // At interval midpoints the bound is attained.
        if k % 40 == 20 {
            assert_relative_eq!(f.drag - exact, TRUE_K[3] * h * h / 4.0, max_relative = 1e-9);
        }
        // Lift and moment are linear in alpha: reproduced everywhere.
        assert_relative_eq!(f.lift, TRUE_K[0] + TRUE_K[1] * a, max_relative = 1e-12, epsilon = 1e-12);
    }
}

#[test]
fn dual_numbers_carry_the_interpolants_derivative() {
    let (t, r) = (table(), reference());
    let model = TabulatedHydro::new(t.clone(), r).unwrap();
    let q = r.half_rho_s();
    // Inside the interval [2, 4] deg: d drag / d alpha = q (cd_i+1 - cd_i) / h; d / d(V^2) = q cd.
    let a = 3f64.to_radians();
    let i = 5; // alpha_deg[5] = 2
    assert_eq!(t.alpha_deg[i], 2.0);
    let f = HydrodynamicModel::<Dual64>::forces(&model, Dual64::new(a, 1.0), Dual64::from(0.25), Dual64::from(0.0));
    let slope = (t.cd[i + 1] - t.cd[i]) / 2f64.to_radians();
    assert_relative_eq!(f.drag.eps, 0.25 * q * slope, max_relative = 1e-12);
    let plain = HydrodynamicModel::<f64>::forces(&model, a, 0.25, 0.0);
    assert_relative_eq!(f.drag.re, plain.drag, max_relative = 1e-15);
    let g = HydrodynamicModel::<Dual64>::forces(&model, Dual64::from(a), Dual64::new(0.25, 1.0), Dual64::from(0.0));
    assert_relative_eq!(g.lift.eps, plain.lift / 0.25, max_relative = 1e-14);
    // Lift is exactly linear: its derivative is K_L everywhere (V^2 = 1).
    let f = HydrodynamicModel::<Dual64>::forces(&model, Dual64::new(-0.05, 1.0), Dual64::from(1.0), Dual64::from(0.0));
    assert_relative_eq!(f.lift.eps, TRUE_K[1], max_relative = 1e-10);
}

#[test]
fn outside_the_table_the_end_intervals_are_extrapolated_linearly() {
    let (t, r) = (table(), reference());
    let model = TabulatedHydro::new(t.clone(), r).unwrap();
    let q = r.half_rho_s();
    let n = t.len();
    let (h, a) = (2f64.to_radians(), 12f64.to_radians());
    let slope = (t.cd[n - 1] - t.cd[n - 2]) / h;
    let want = q * (t.cd[n - 1] + slope * (a - 8f64.to_radians()));
    let f = HydrodynamicModel::<f64>::forces(&model, a, 1.0, 0.0);
    assert_relative_eq!(f.drag, want, max_relative = 1e-12);
    assert_eq!(model.interval(-1.0), 0);
    assert_eq!(model.interval(1.0), n - 2);
}

#[test]
fn parse_errors_name_the_line_and_field() {
    let err = |s: &str| CfdTable::from_csv_str(s, "t.csv").unwrap_err();
    let ok = "alpha_deg,cl,cd,cm\n-2,0.1,0.02,0\n0,0.2,0.02,0\n2,0.3,0.03,0\n";
    assert_eq!(CfdTable::from_csv_str(ok, "t.csv").unwrap().len(), 3);
    let e = err("alpha,cl,cd,cm\n");
    assert!(matches!(e, CfdError::Header { line: 1, .. }), "{e}");
    let e = err(&ok.replace("0,0.2,0.02,0", "0,0.2,0.02"));
    assert!(matches!(e, CfdError::FieldCount { line: 3, found: 3, .. }), "{e}");
    let e = err(&ok.replace("0,0.2,0.02,0", "0,abc,0.02,0"));
    assert!(matches!(e, CfdError::Field { line: 3, field: "cl", .. }), "{e}");
    assert!(e.to_string().contains("t.csv:3") && e.to_string().contains("cl"), "{e}");
    let e = err(&ok.replace("2,0.3,0.03,0", "2,0.3,NaN,0"));
    assert!(matches!(e, CfdError::Field { line: 4, field: "cd", .. }), "{e}");
    let e = err(&ok.replace("2,0.3", "0,0.3"));
    assert!(matches!(e, CfdError::NotIncreasing { line: 4, .. }), "{e}");
    assert!(e.to_string().contains("alpha_deg"), "{e}");
    let e = err("alpha_deg,cl,cd,cm\n0,1,1,1\n1,1,1,1\n");
    assert!(matches!(e, CfdError::TooFewRows { rows: 2, .. }), "{e}");
    let e = ReferenceConditions::new(0.1, 0.0, 0.5, 1005.0).unwrap_err();
    assert!(e.to_string().contains("length"), "{e}");
}
