//! Numbers in messages: plain decimals in the everyday range, scientific notation beyond it,
//! so that `1e-300` prints as `1e-300` and not as 300 digits.

/// `v` as `{}` prints it when `1e-4 <= |v| < 1e15` (or `v` is 0 or not finite), else as `{:e}`.
pub fn show_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extremes_print_short() {
        assert_eq!(show_number(1e-300), "1e-300");
        assert_eq!(show_number(-1e300), "-1e300");
        assert_eq!(show_number(f64::MAX), "1.7976931348623157e308");
        assert_eq!(show_number(0.25), "0.25");
        assert_eq!(show_number(-30.0), "-30");
        assert_eq!(show_number(f64::NAN), "NaN");
        assert_eq!(show_number(-0.0), "-0");
    }
}
