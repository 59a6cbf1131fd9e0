//! The regression fixture: the study's numbers and the tolerances used to compare them.
use serde_json::Value;

/// Relative tolerance of the comparison.
pub const RELATIVE: f64 = 1e-5;
/// Absolute tolerance of the comparison (for values near zero).
pub const ABSOLUTE: f64 = 1e-6;

/// Why the tolerance can be tight: written into the fixture.
pub const WHY: &str = "The study is deterministic: seeded portable noise (ChaCha8, one seed per experiment), \
results independent of the thread count, integration tolerances of 1e-8 or tighter, so a rerun of \
the same code reproduces every number bit for bit. The output-error estimates are defined only to \
their Gauss-Newton step tolerance, 1e-6 max(|K|, 1), so a change of the solution path (a tolerance \
schedule, a solver backend) may move them by that much without changing the result; the tolerance \
(1e-5 relative plus 1e-6 absolute) admits that and nothing more. Anything beyond it is a change of \
the results: review it and rerun with --bless.";

/// The flattened numeric leaves `path = value` of a JSON value.
pub fn flatten(v: &Value, path: &str, out: &mut Vec<(String, f64)>) {
    match v {
        Value::Number(n) => out.push((path.to_string(), n.as_f64().unwrap_or(f64::NAN))),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                flatten(x, &format!("{path}[{i}]"), out);
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                if k != "tolerance" {
                    flatten(x, &if path.is_empty() { k.clone() } else { format!("{path}.{k}") }, out);
                }
            }
        }
        _ => {}
    }
}

/// The entries of `new` that left the tolerance [`RELATIVE`], [`ABSOLUTE`] around `old` (or
/// appeared or vanished). The tolerance is this code's: the `tolerance` the fixture records is
/// there for a reader and is never read back, so editing the JSON cannot loosen the check.
pub fn moved(old: &Value, new: &Value) -> Vec<String> {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    flatten(old, "", &mut a);
    flatten(new, "", &mut b);
    let (rel, abs) = (RELATIVE, ABSOLUTE);
    let mut out = Vec::new();
    for (k, x) in &b {
        match a.iter().find(|(j, _)| j == k) {
            None => out.push(format!("{k}: new entry {x}")),
            Some((_, y)) => {
                if !((x - y).abs() <= abs + rel * y.abs()) {
                    out.push(format!("{k}: {y} -> {x}"));
                }
            }
        }
    }
    for (k, y) in &a {
        if !b.iter().any(|(j, _)| j == k) {
            out.push(format!("{k}: entry {y} vanished"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn moved_entries_are_named() {
        let old = json!({"tolerance": {"relative": RELATIVE, "absolute": ABSOLUTE}, "cost": {"optimal": 1.0, "conventional": 2.0}});
        let same = json!({"cost": {"optimal": 1.0 + 5e-6, "conventional": 2.0}});
        assert!(moved(&old, &same).is_empty());
        let off = json!({"cost": {"optimal": 1.001, "conventional": 2.0, "extra": 3.0}});
        let m = moved(&old, &off);
        assert_eq!(m.len(), 2, "{m:?}");
        assert!(m.iter().any(|e| e.starts_with("cost.optimal: 1 -> 1.001")), "{m:?}");
        assert!(m.iter().any(|e| e.starts_with("cost.extra: new entry")), "{m:?}");
    }

    /// A fixture whose recorded tolerance was edited to be loose is still held to the code's.
    #[test]
    fn the_fixture_cannot_loosen_its_tolerance() {
        let old = json!({"tolerance": {"relative": 1.0, "absolute": 1.0}, "cost": {"optimal": 1.0}});
        let m = moved(&old, &json!({"cost": {"optimal": 1.001}}));
        assert_eq!(m, ["cost.optimal: 1 -> 1.001"]);
    }
}
