//! The `glider hull` JSON: exactly the documented keys, optional flow keys omitted without flow,
//! and the Hulke numbers against independent closed forms.
mod common;

use approx::assert_relative_eq;
use myring_geometry::report::DEFAULT_DENSITY;
use myring_geometry::{FlowConditions, HullReport, Myring};
use std::collections::BTreeSet;
use std::f64::consts::PI;

fn keys(v: &serde_json::Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

fn set(k: &[&str]) -> BTreeSet<String> {
    k.iter().map(|s| s.to_string()).collect()
}

#[test]
fn json_keys_without_and_with_flow() {
    let h = Myring::hulke();
    let base = ["length", "fineness", "volume", "wetted_area", "x_cb", "density", "displaced_mass", "added_mass"];
    let v = serde_json::to_value(HullReport::new(&h, None).unwrap()).unwrap();
    assert_eq!(keys(&v), set(&base));
    assert_eq!(keys(&v["added_mass"]), set(&["method", "axial", "normal", "pitch", "lamb_spheroid"]));
    assert_eq!(v["added_mass"]["method"], "strip-theory");
    assert_eq!(
        keys(&v["added_mass"]["lamb_spheroid"]),
        set(&["axial", "normal", "pitch", "semi_minor", "k1", "k2", "k_prime"])
    );
    assert_eq!(v["density"], DEFAULT_DENSITY);
    let v = serde_json::to_value(HullReport::new(&h, Some(&FlowConditions::paper())).unwrap()).unwrap();
    let mut with = set(&base);
    with.extend(set(&["reynolds", "cf_ittc57", "bl_thickness", "first_cell_height"]));
    assert_eq!(keys(&v), with);
    assert_eq!(v["density"], 1005.0);
}

#[test]
fn hulke_report_against_closed_forms() {
    let h = Myring::hulke();
    let r = HullReport::new(&h, Some(&FlowConditions::paper())).unwrap();
    let (a, b, c, d) = (0.042, 0.688, 0.1, 0.085);
    assert_relative_eq!(r.length, 0.83, max_relative = 1e-14);
    assert_eq!(format!("{:.2}", r.fineness), "9.76");
    let t = common::tail_poly(c, d, 25f64.to_radians());
    let vol = common::nose_volume(a, d, 3.0)
        + PI * (d / 2.0).powi(2) * b
        + PI * common::integrate(&common::mul(&t, &t), 0.0, c);
    assert_relative_eq!(r.volume, vol, max_relative = 1e-12);
    assert_relative_eq!(r.displaced_mass, 1005.0 * vol, max_relative = 1e-12);
    // Strip theory: m_f3 = rho V exactly.
    assert_relative_eq!(r.added_mass.normal, 1005.0 * vol, max_relative = 1e-12);
    // Bounds that need no formula: the wetted area lies between the cylinder part alone and the
    // enclosing cylinder's lateral area; the CB lies in the body, near its middle.
    assert!(r.wetted_area > PI * d * b && r.wetted_area < PI * d * r.length);
    assert!(r.x_cb > a && r.x_cb < a + b);
    // The flow numbers are those of IttcNumbers (Re = V L rho / mu).
    assert_relative_eq!(r.reynolds.unwrap(), 0.5 * 0.83 * 1005.0 / 1.33e-3, max_relative = 1e-14);
}

#[test]
fn invalid_density_and_flow_are_refused_by_name() {
    let h = Myring::hulke();
    let q = myring_geometry::Quadrature::default();
    let e = HullReport::build(&h, 0.0, None, &q).unwrap_err().to_string();
    assert!(e.contains("density rho"), "{e}");
    let bad = FlowConditions { speed: -1.0, ..FlowConditions::paper() };
    let e = HullReport::new(&h, Some(&bad)).unwrap_err().to_string();
    assert!(e.contains("speed V"), "{e}");
}
