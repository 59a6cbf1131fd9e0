//! Latitude and longitude as the glider logs them, NMEA `[-]dddmm.mmmm` (degrees times 100
//! plus minutes), converted to decimal degrees; the glider's placeholders for "no fix"
//! (69696969 and the like) lie outside +-90 deg (latitude) or +-180 deg (longitude) and are
//! dropped, as dbdreader does.
use crate::sensors::Sensor;

/// Whether a sensor holds an NMEA latitude or longitude: units `lat` or `lon`, or (for lists
/// with other units) a name ending in `_lat` or `_lon`. Returns the largest valid
/// `|dddmm.mmmm|`: 9000 for a latitude, 18000 for a longitude.
pub fn nmea_limit(sensor: &Sensor) -> Option<f64> {
    let units = sensor.units.to_ascii_lowercase();
    if units == "lat" || (units != "lon" && sensor.name.ends_with("_lat")) {
        Some(9000.0)
    } else if units == "lon" || sensor.name.ends_with("_lon") {
        Some(18000.0)
    } else {
        None
    }
}

/// Decimal degrees of `dddmm.mmmm`; `None` for a value outside `+-limit` (a placeholder).
pub fn to_decimal(x: f64, limit: f64) -> Option<f64> {
    if !(x.abs() <= limit) {
        return None;
    }
    let degrees = (x / 100.0).trunc();
    let minutes = x - 100.0 * degrees;
    Some(degrees + minutes / 60.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn converts_and_drops_placeholders() {
        assert!((to_decimal(5445.1234, 9000.0).unwrap() - (54.0 + 45.1234 / 60.0)).abs() < 1e-12);
        assert!((to_decimal(-1506.0, 18000.0).unwrap() + 15.1).abs() < 1e-12);
        assert_eq!(to_decimal(69696969.0, 9000.0), None);
        assert_eq!(to_decimal(69696969.0, 18000.0), None);
        assert_eq!(to_decimal(f64::NAN, 9000.0), None);
    }

    proptest! {
        /// Degrees and minutes written as dddmm.mmmm read back, with the sign kept.
        #[test]
        fn round_trip(deg in 0u32..180, min in 0.0f64..59.9999, west in any::<bool>()) {
            let s = if west { -1.0 } else { 1.0 };
            let x = s * (f64::from(deg) * 100.0 + min);
            let d = to_decimal(x, 18000.0).unwrap();
            prop_assert!((d - s * (f64::from(deg) + min / 60.0)).abs() < 1e-9);
        }
    }
}
