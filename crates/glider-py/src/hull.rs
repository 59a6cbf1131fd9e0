//! `hull`: the Myring hull's dimensions, hydrostatics, added masses and, with the flow, the
//! ITTC meshing numbers (`glider hull --json`).
use crate::{bad, to_json, to_py, value, within};
use myring_geometry::{FlowConditions, HullError, HullReport, Myring};
use pyo3::prelude::*;

/// The hull report as JSON text; lengths in m, the tail angle in deg, the flow in SI units.
#[pyfunction]
#[pyo3(signature = (nose_length, body_length, tail_length, diameter, nose_index, tail_angle_deg, speed, density, viscosity, y_plus))]
pub(crate) fn hull(
    py: Python<'_>,
    nose_length: f64,
    body_length: f64,
    tail_length: f64,
    diameter: f64,
    nose_index: f64,
    tail_angle_deg: f64,
    speed: Option<f64>,
    density: Option<f64>,
    viscosity: Option<f64>,
    y_plus: f64,
) -> PyResult<Py<PyAny>> {
    let rad = tail_angle_deg.to_radians();
    let hull = Myring::new(nose_length, body_length, tail_length, diameter, nose_index, rad).map_err(|e| {
        // The angle in radians helps only with an error about the tail angle (as the command).
        let about_tail = matches!(e, HullError::TailNotMonotone { .. })
            || matches!(&e, HullError::Invalid { parameter, .. } if parameter.starts_with("tail_angle"));
        if about_tail { within(&format!("tail_angle_deg {tail_angle_deg} is {rad:.6} rad"), e) } else { value(e) }
    })?;
    let flow = match (speed, density, viscosity) {
        (Some(v), Some(rho), Some(mu)) => Some(FlowConditions::new(v, rho, mu, y_plus).map_err(value)?),
        (None, None, None) => None,
        (None, _, _) => return Err(bad("density and viscosity need speed".into()).into()),
        _ => return Err(bad("speed needs density and viscosity".into()).into()),
    };
    let report = to_json(&HullReport::new(&hull, flow.as_ref()).map_err(value)?)?;
    Ok(to_py(py, &report)?.unbind())
}
