//! Non-finite numbers in a fit are errors naming the sample that made them (its line, time and
//! column in the data), never a `null` cost or an infinite standard error.
use crate::{IdentError, Measurements, ObservedData};

const COLUMNS: [&str; 3] = ["omega2", "v1", "v3"];

/// The error for sample `k` of `data`, column `j`, with what went wrong.
fn at_sample(data: &Measurements, k: usize, j: usize, what: &str) -> IdentError {
    IdentError::Line {
        file: data.source.clone(),
        line: data.lines.get(k).copied().unwrap_or(0),
        message: format!("t = {} s: column `{}` = {:e}: {what}", data.t[k], COLUMNS[j], data.y[k][j]),
    }
}

/// Output error: every weighted squared residual `v_j^2 / r_j` and the variances `r` must be
/// finite; otherwise the sample with the largest residual is named (`resid` holds the samples
/// of every experiment in order, one value per output).
pub(crate) fn check_residuals(
    experiments: &[(crate::IdentProblem, ObservedData)],
    resid: &[Vec<f64>],
    r: &[f64],
) -> Result<(), IdentError> {
    let finite =
        r.iter().all(|x| x.is_finite()) && resid.iter().all(|v| v.iter().zip(r).all(|(x, r)| (x * x / r).is_finite()));
    if finite {
        return Ok(());
    }
    let (mut worst, mut size) = ((0, 0), -1.0);
    for (k, v) in resid.iter().enumerate() {
        for (j, x) in v.iter().enumerate() {
            let m = if x.is_finite() { x.abs() } else { f64::INFINITY };
            if m > size {
                (worst, size) = ((k, j), m);
            }
        }
    }
    let (mut k, j) = worst;
    let mut data = &experiments[0].1;
    for (_, d) in experiments {
        data = d;
        if k < d.len() {
            break;
        }
        k -= d.len();
    }
    let name = data.outputs.outputs().get(j).map_or("?", |o| o.name());
    Err(IdentError::Line {
        file: data.source.clone(),
        line: data.lines.get(k).copied().unwrap_or(0),
        message: format!(
            "t = {} s: column `{name}` = {:e}: its residual against the simulated output, {:e}, makes the output-error cost infinite (a squared residual or their mean overflows): check this sample",
            data.t[k], data.y[k][j], resid[worst.0][j]
        ),
    })
}

/// Equation error: each regression row (regressors and forces of sample `k`) must be finite;
/// otherwise the sample is named, with its largest output as the column.
pub(crate) fn check_row(data: &Measurements, k: usize, row: &[f64]) -> Result<(), IdentError> {
    if row.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    let j = (0..3).max_by(|&a, &b| data.y[k][a].abs().total_cmp(&data.y[k][b].abs())).unwrap_or(0);
    Err(at_sample(
        data,
        k,
        j,
        "the equation-error regressors or forces of this sample are not finite (V^2 or the inverse dynamics overflow): check this sample",
    ))
}

/// Equation error: a fit whose cost or standard errors are not finite names the sample with
/// the largest residual `r` (the derivatives mix each sample with its differentiator window,
/// and the initial state at t = 0 is the first point of every series).
pub(crate) fn check_fit(data: &Measurements, r: &[f64], values: &[f64]) -> Result<(), IdentError> {
    if values.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    let k = (0..r.len())
        .max_by(|&a, &b| {
            let m = |x: f64| if x.is_finite() { x.abs() } else { f64::INFINITY };
            m(r[a]).total_cmp(&m(r[b]))
        })
        .unwrap_or(0);
    let j = (0..3).max_by(|&a, &b| data.y[k][a].abs().total_cmp(&data.y[k][b].abs())).unwrap_or(0);
    Err(at_sample(
        data,
        k,
        j,
        "the equation-error fit is not finite and this sample has the largest residual: check it, its neighbours within the differentiator window and the initial state at t = 0",
    ))
}
