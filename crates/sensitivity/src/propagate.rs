//! Propagation of the state and its sensitivities as dual numbers, and accumulation of the
//! information at the sample times. The parameter count is a const generic of the dual type;
//! [`advance`] dispatches a run-time parameter set onto a monomorphised size.
use crate::{Checkpoint, Experiment, SensitivityError, SensitivitySample};
use ballast_actuator::FillTrajectory;
use glider_model::TwinEngineGlider;
use glider_model::integrate::Integrator;
use nalgebra::{DMatrix, SVector};
use num_dual::{Derivative, DualSVec64};

/// Advances `cp` along `fills` to `fills.end()`. With `history`, records the outputs and
/// sensitivities at those times instead of nothing.
pub(crate) fn advance(
    exp: &Experiment,
    cp: &Checkpoint,
    fills: &FillTrajectory,
    history: Option<&[f64]>,
) -> Result<(Checkpoint, Vec<SensitivitySample>), SensitivityError> {
    match exp.params().len() {
        1 => advance_n::<1>(exp, cp, fills, history),
        2 => advance_n::<2>(exp, cp, fills, history),
        3 => advance_n::<3>(exp, cp, fills, history),
        4 => advance_n::<4>(exp, cp, fills, history),
        5 => advance_n::<5>(exp, cp, fills, history),
        6 => advance_n::<6>(exp, cp, fills, history),
        7 | 8 => advance_n::<8>(exp, cp, fills, history),
        _ => advance_n::<14>(exp, cp, fills, history),
    }
}

/// One observation time: is it a sample (adds information), and where does it go in the history.
#[derive(Clone, Copy)]
struct Obs {
    t: f64,
    sample: bool,
    history: Option<usize>,
}

fn observation_times(exp: &Experiment, t0: f64, t_end: f64, history: Option<&[f64]>) -> Vec<Obs> {
    let mut obs: Vec<Obs> =
        exp.sample_times(t0, t_end).into_iter().map(|t| Obs { t, sample: true, history: None }).collect();
    if let Some(h) = history {
        obs.extend(h.iter().enumerate().map(|(i, &t)| Obs { t, sample: false, history: Some(i) }));
    }
    if let Some(dt) = exp.monitor_interval_value() {
        let n = ((t_end - t0) / dt).floor() as usize;
        obs.extend((1..=n).map(|k| Obs { t: t0 + k as f64 * dt, sample: false, history: None }));
    }
    obs.sort_by(|a, b| a.t.total_cmp(&b.t));
    obs
}

fn advance_n<const N: usize>(
    exp: &Experiment,
    cp: &Checkpoint,
    fills: &FillTrajectory,
    history: Option<&[f64]>,
) -> Result<(Checkpoint, Vec<SensitivitySample>), SensitivityError> {
    type D<const N: usize> = DualSVec64<N>;
    let p = exp.params().len();
    // Parameters as duals: the j-th carries the unit derivative e_j.
    let (mut vehicle, mut hydro) = (exp.vehicle.cast::<D<N>>(), exp.hydro.cast::<D<N>>());
    for (j, par) in exp.params().iter().enumerate() {
        let slot = par.slot(&mut vehicle, &mut hydro);
        *slot = D::<N>::from(slot.re).derivative(j);
    }
    let glider = TwinEngineGlider { vehicle, engines: exp.engines, hydro };
    // The state carries its sensitivities from the checkpoint.
    let y0: SVector<D<N>, 6> = SVector::from_fn(|i, _| {
        let mut eps = SVector::<f64, N>::zeros();
        for j in 0..p {
            eps[j] = cp.sens[(i, j)];
        }
        D::<N>::new(cp.state[i], Derivative::some(eps))
    });
    let t_end = fills.end();
    let obs = observation_times(exp, cp.t, t_end, history);
    let times: Vec<f64> = obs.iter().map(|o| o.t).collect();
    let w = exp.noise().weights();
    let mut info = [[0.0f64; N]; N];
    let mut samples = 0usize;
    let mut max_alpha = cp.max_abs_alpha;
    let mut depth = cp.depth_range;
    let mut hist = vec![None; history.map_or(0, |h| h.len())];
    let sys = glider.system(fills);
    let (y1, _) = exp.integrator().integrate(&sys, cp.t, &y0, t_end, &fills.breakpoints(), &times, |k, t, y| {
        let o = obs[k];
        max_alpha = max_alpha.max(y[5].re.atan2(y[4].re).abs());
        depth = (depth.0.min(y[1].re), depth.1.max(y[1].re));
        if o.sample {
            let rows = [part(&y[3]), part(&y[4]), part(&y[5])];
            for (r, wr) in rows.iter().zip(w) {
                for a in 0..p {
                    let ra = r[a] * wr;
                    for b in a..p {
                        info[a][b] += ra * r[b];
                    }
                }
            }
            samples += 1;
        }
        if let Some(i) = o.history {
            let rows = [part(&y[3]), part(&y[4]), part(&y[5])];
            hist[i] = Some(SensitivitySample {
                t,
                state: std::array::from_fn(|s| y[s].re),
                sens: DMatrix::from_fn(3, p, |r, c| rows[r][c]),
            });
        }
    })?;
    let mut total = cp.info.clone();
    for a in 0..p {
        for b in a..p {
            total[(a, b)] += info[a][b];
            if a != b {
                total[(b, a)] += info[a][b];
            }
        }
    }
    let next = Checkpoint {
        t: t_end,
        state: std::array::from_fn(|s| y1[s].re),
        sens: DMatrix::from_fn(6, p, |i, j| part(&y1[i])[j]),
        fills: fills.fills(t_end),
        info: total,
        samples: cp.samples + samples,
        max_abs_alpha: max_alpha,
        depth_range: depth,
    };
    Ok((next, hist.into_iter().flatten().collect()))
}

#[inline]
fn part<const N: usize>(x: &DualSVec64<N>) -> [f64; N] {
    x.eps.0.as_ref().map_or([0.0; N], |e| std::array::from_fn(|j| e[j]))
}
