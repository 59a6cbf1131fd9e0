//! Propagation of the state and its sensitivities as dual numbers, and accumulation of the
//! information at the sample times.
//!
//! The parameter count is a const generic of the dual type; a run-time parameter set is
//! dispatched onto a monomorphised size. The base scalar `B` of the duals is `f64` for
//! information and `Dual64` for information *and* its derivative along a direction in the
//! space of design variables (the fills then carry that derivative).
use crate::{Checkpoint, Experiment, MAX_SAMPLES, SensitivityError, SensitivitySample};
use ballast_actuator::FillTrajectory;
use glider_model::integrate::{Integrator, OdeSystem};
use glider_model::twin::FillSource;
use glider_model::{
    HydroForces, HydroPartials, ObservationModel, OutputSet, Parameter, QuadraticHydro, Scalar, TwinEngineGlider,
};
use nalgebra::{Const, DMatrix, SVector};
use num_dual::{Derivative, Dual64, DualVec};

/// Engine fills of base scalar type `B`, as functions of time.
pub trait BaseFills<B> {
    /// Fore and aft fills at `t` (kg).
    fn fills_at(&self, t: f64) -> (B, B);
    /// Times of the kinks, increasing.
    fn kinks(&self) -> Vec<f64>;
    /// End of the run (s).
    fn end(&self) -> f64;
    /// Per engine, the time from which its fill no longer depends on the fill at the start
    /// (it has reached a command): see [`FillTrajectory::initial_memory`]. Infinite by default.
    fn initial_memory(&self) -> [f64; 2] {
        [f64::INFINITY; 2]
    }
}

impl BaseFills<f64> for FillTrajectory {
    fn fills_at(&self, t: f64) -> (f64, f64) {
        self.fills(t)
    }
    fn kinks(&self) -> Vec<f64> {
        self.breakpoints()
    }
    fn end(&self) -> f64 {
        FillTrajectory::end(self)
    }
    fn initial_memory(&self) -> [f64; 2] {
        FillTrajectory::initial_memory(self)
    }
}

/// Base fills lifted to parameter duals: their parameter derivative is the one of the start's
/// fills (`d_start`, 2 x N row-major: zero unless the start's fills follow the parameters)
/// until each engine reaches a command, zero from then on.
struct Lift<'a, F, B> {
    fills: &'a F,
    d_start: &'a [B],
    /// The columns of `d_start` (at most N).
    p: usize,
    memory: [f64; 2],
}

impl<B: Scalar, const N: usize, F: BaseFills<B>> FillSource<DualVec<B, Const<N>>> for Lift<'_, F, B>
where
    DualVec<B, Const<N>>: Scalar,
{
    #[inline]
    fn fills_at(&self, t: f64) -> (DualVec<B, Const<N>>, DualVec<B, Const<N>>) {
        let (a, b) = self.fills.fills_at(t);
        let part = |e: usize| {
            if self.d_start.is_empty() || t >= self.memory[e] {
                Derivative::none()
            } else {
                Derivative::some(SVector::from_fn(
                    |j, _| if j < self.p { self.d_start[e * self.p + j] } else { B::from(0.0) },
                ))
            }
        };
        (DualVec::new(a, part(0)), DualVec::new(b, part(1)))
    }
    /// The fills' kinks (an engine's arrival, where its derivative drops to zero, is one).
    fn kinks(&self) -> Vec<f64> {
        self.fills.kinks()
    }
}

/// The result of one propagation.
pub(crate) struct Run<B> {
    /// Information added by the samples (P x P, row-major).
    pub info: Vec<B>,
    /// Final state.
    pub state: [B; 6],
    /// Final state sensitivities (6 x P, row-major).
    pub sens: Vec<B>,
    /// Final fill sensitivities (2 x P, row-major; empty when the fills follow no parameter).
    pub fill_sens: Vec<B>,
    pub samples: usize,
    pub max_abs_alpha: f64,
    /// The first derivative part of |alpha| at the observation where `max_abs_alpha` was
    /// reached (0 when the maximum is the start's, or for `f64`).
    pub max_abs_alpha_slope: f64,
    pub depth_range: (f64, f64),
    pub history: Vec<SensitivitySample>,
}

/// One observation time: a sample (adds information) and/or a history point.
#[derive(Clone, Copy)]
struct Obs {
    sample: bool,
    history: Option<usize>,
}

/// The samples, history points and monitoring points in `(t0, t_end]`, sorted; at most
/// [`MAX_SAMPLES`] samples and as many monitoring points, checked before allocating.
fn observation_times<I: Integrator>(
    exp: &Experiment<I>,
    t0: f64,
    t_end: f64,
    history: Option<&[f64]>,
) -> Result<(Vec<f64>, Vec<Obs>), SensitivityError> {
    let monitors = match exp.monitor_interval_value() {
        Some(dt) => {
            let n = ((t_end - t0) / dt).floor();
            if !(n <= MAX_SAMPLES as f64) {
                return Err(SensitivityError::Invalid {
                    field: "monitor_interval",
                    value: dt.to_string(),
                    reason: format!(
                        "with duration {t_end} s this gives {n} monitoring points in ({t0}, {t_end}] s, more than the limit of {MAX_SAMPLES}: use a monitor interval of at least {} s or a shorter duration",
                        (t_end - t0) / MAX_SAMPLES as f64
                    ),
                });
            }
            Some((dt, n.max(0.0) as usize))
        }
        None => None,
    };
    let mut obs: Vec<(f64, Obs)> =
        exp.sample_times(t0, t_end)?.into_iter().map(|t| (t, Obs { sample: true, history: None })).collect();
    if let Some(h) = history {
        obs.extend(h.iter().enumerate().map(|(i, &t)| (t, Obs { sample: false, history: Some(i) })));
    }
    if let Some((dt, n)) = monitors {
        obs.extend((1..=n).map(|k| (t0 + k as f64 * dt, Obs { sample: false, history: None })));
    }
    obs.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(obs.into_iter().unzip())
}

/// Propagates from `(t0, state, sens)` along `fills` to `fills.end()`; `fill_sens` (2 x P,
/// row-major, or empty) is the fills' parameter derivative at `t0`.
pub(crate) fn run<B, F, I: Integrator>(
    exp: &Experiment<I>,
    t0: f64,
    state: &[B; 6],
    sens: &[B],
    fill_sens: &[B],
    start_alpha: f64,
    start_depth: (f64, f64),
    fills: &F,
    history: Option<&[f64]>,
) -> Result<Run<B>, SensitivityError>
where
    B: Scalar,
    F: BaseFills<B>,
    DualVec<B, Const<1>>: Scalar,
    DualVec<B, Const<2>>: Scalar,
    DualVec<B, Const<3>>: Scalar,
    DualVec<B, Const<4>>: Scalar,
    DualVec<B, Const<5>>: Scalar,
    DualVec<B, Const<6>>: Scalar,
    DualVec<B, Const<8>>: Scalar,
    DualVec<B, Const<14>>: Scalar,
{
    let a = (t0, state, sens, fill_sens, start_alpha, start_depth, fills, history);
    // The flat state holds 6 values and 6 N derivative parts: D = 6 (N + 1).
    match exp.columns() {
        1 => run_n::<B, 1, 12, F, I>(exp, a),
        2 => run_n::<B, 2, 18, F, I>(exp, a),
        3 => run_n::<B, 3, 24, F, I>(exp, a),
        4 => run_n::<B, 4, 30, F, I>(exp, a),
        5 => run_n::<B, 5, 36, F, I>(exp, a),
        6 => run_n::<B, 6, 42, F, I>(exp, a),
        7 | 8 => run_n::<B, 8, 54, F, I>(exp, a),
        _ => run_n::<B, 14, 90, F, I>(exp, a),
    }
}

type RunArgs<'a, B, F> = (f64, &'a [B; 6], &'a [B], &'a [B], f64, (f64, f64), &'a F, Option<&'a [f64]>);

fn run_n<B, const N: usize, const D: usize, F, I: Integrator>(
    exp: &Experiment<I>,
    args: RunArgs<'_, B, F>,
) -> Result<Run<B>, SensitivityError>
where
    B: Scalar,
    F: BaseFills<B>,
    DualVec<B, Const<N>>: Scalar,
    DualVec<B, Const<2>>: Scalar,
{
    let (t0, state, sens, fill_sens, start_alpha, start_depth, fills, history) = args;
    // The fills follow the parameters only where a start's fills did.
    let fill_sens = if fill_sens.iter().any(|d| d.value() != 0.0) { fill_sens } else { &[] };
    let memory = fills.initial_memory();
    let params = exp.params();
    let p = exp.columns();
    let zero = B::from(0.0);
    // The state carries its sensitivities from the checkpoint.
    let y0 = SVector::<B, D>::from_fn(|k, _| {
        let (i, slot) = (k / (N + 1), k % (N + 1));
        match slot {
            0 => state[i],
            s if s <= p => sens[i * p + s - 1],
            _ => zero,
        }
    });
    let t_end = fills.end();
    let (times, obs) = observation_times(exp, t0, t_end, history)?;
    let mut acc = Accumulator {
        obs: &obs,
        outputs: exp.sensors().outputs(),
        weights: exp.sensors().weights(),
        p,
        info: vec![zero; p * p],
        samples: 0,
        max_alpha: start_alpha,
        max_alpha_slope: 0.0,
        depth: start_depth,
        history: vec![None; history.map_or(0, |h| h.len())],
    };
    let kinks = fills.kinks();
    let observe = |k: usize, t: f64, y: &SVector<B, D>| acc.observe::<N, D>(k, t, y);
    let y1 = if exp.uses_closed_form() {
        let (vehicle, hydro) = (exp.vehicle.cast::<B>(), exp.hydro.cast::<B>());
        let by_fills = TwinEngineGlider {
            vehicle: exp.vehicle.cast::<DualVec<B, Const<2>>>(),
            engines: exp.engines,
            hydro: exp.hydro.cast::<DualVec<B, Const<2>>>(),
        };
        let sys = Tangent::<_, _, N> {
            glider: TwinEngineGlider { vehicle, engines: exp.engines, hydro },
            params,
            fills,
            fill_d: fill_sens,
            p,
            memory,
            by_fills,
        };
        exp.integrator().integrate(&sys, t0, &y0, t_end, &kinks, &times, observe)?.0
    } else {
        // Parameters as duals: the j-th carries the unit derivative e_j.
        let (mut vehicle, mut hydro) =
            (exp.vehicle.cast::<DualVec<B, Const<N>>>(), exp.hydro.cast::<DualVec<B, Const<N>>>());
        for (j, par) in params.iter().enumerate() {
            let slot = par.slot(&mut vehicle, &mut hydro);
            *slot = DualVec::new(slot.re, Derivative::derivative_generic(Const::<N>, nalgebra::U1, j));
        }
        let glider = TwinEngineGlider { vehicle, engines: exp.engines, hydro };
        let lifted = Lift { fills, d_start: fill_sens, p, memory };
        let sys = Dual::<_, N>(glider.system(&lifted));
        exp.integrator().integrate(&sys, t0, &y0, t_end, &kinks, &times, observe)?.0
    };
    let Accumulator { mut info, samples, max_alpha, max_alpha_slope, depth, history: hist, .. } = acc;
    for a in 0..p {
        for b in 0..a {
            info[a * p + b] = info[b * p + a];
        }
    }
    let sens1 = (0..6).flat_map(|i| (1..=p).map(move |j| y1[i * (N + 1) + j])).collect();
    let zero = B::from(0.0);
    let fill_sens1 = if fill_sens.is_empty() {
        Vec::new()
    } else {
        (0..2)
            .flat_map(|e| (0..p).map(move |j| (e, j)))
            .map(|(e, j)| if t_end < memory[e] { fill_sens[e * p + j] } else { zero })
            .collect()
    };
    Ok(Run {
        info,
        state: std::array::from_fn(|i| y1[i * (N + 1)]),
        sens: sens1,
        fill_sens: fill_sens1,
        samples,
        max_abs_alpha: max_alpha,
        max_abs_alpha_slope: max_alpha_slope,
        depth_range: depth,
        history: hist.into_iter().flatten().collect(),
    })
}

/// What the observations collect: the information of the samples, the history and the
/// constraint monitors.
struct Accumulator<'a, B> {
    obs: &'a [Obs],
    outputs: &'a OutputSet,
    weights: Vec<f64>,
    p: usize,
    info: Vec<B>,
    samples: usize,
    max_alpha: f64,
    max_alpha_slope: f64,
    depth: (f64, f64),
    history: Vec<Option<SensitivitySample>>,
}

impl<B: Scalar> Accumulator<'_, B> {
    /// Observation `k` at `t` of the flat state `y` (the layout of [`Dual`]).
    #[inline]
    fn observe<const N: usize, const D: usize>(&mut self, k: usize, t: f64, y: &SVector<B, D>) {
        let (o, p) = (self.obs[k], self.p);
        let value = |i: usize| y[i * (N + 1)].value();
        let alpha = value(5).atan2(value(4));
        if alpha.abs() > self.max_alpha {
            self.max_alpha = alpha.abs();
            // d|alpha| = sign(alpha) (v1 dv3 - v3 dv1) / (v1^2 + v3^2), from the values' first
            // derivative parts (a design direction's, when B carries one).
            self.max_alpha_slope = if B::n_parts() > 0 {
                let (v1, v3) = (y[4 * (N + 1)], y[5 * (N + 1)]);
                let (a, b) = (v1.value(), v3.value());
                alpha.signum() * (a * v3.part(0) - b * v1.part(0)) / (a * a + b * b)
            } else {
                0.0
            };
        }
        self.depth = (self.depth.0.min(value(1)), self.depth.1.max(value(1)));
        if !(o.sample || o.history.is_some()) {
            return;
        }
        // Output sensitivities (dh/dy) S, one row per output.
        let x: [B; 6] = std::array::from_fn(|i| y[i * (N + 1)]);
        let zero = B::from(0.0);
        let rows: Vec<Vec<B>> = (0..self.outputs.len())
            .map(|r| {
                let g = self.outputs.gradient(r, &x);
                (0..p).map(|a| (0..6).fold(zero, |acc, i| acc + g[i] * y[i * (N + 1) + 1 + a])).collect()
            })
            .collect();
        if o.sample {
            for (r, &wr) in rows.iter().zip(&self.weights) {
                for a in 0..p {
                    let ra = r[a] * wr;
                    for b in a..p {
                        self.info[a * p + b] += ra * r[b];
                    }
                }
            }
            self.samples += 1;
        }
        if let Some(i) = o.history {
            self.history[i] = Some(SensitivitySample {
                t,
                state: std::array::from_fn(value),
                outputs: (0..self.outputs.len()).map(|r| self.outputs.value(r, &x).value()).collect(),
                sens: DMatrix::from_fn(rows.len(), p, |r, c| rows[r][c].value()),
            });
        }
    }
}

/// A system in dual numbers seen by the integrator as the flat vector of its values and
/// derivative parts, `[y_i, dy_i/dp_1, ..., dy_i/dp_N]` for each of the 6 states
/// (`D = 6 (N + 1)`): the integrator's linear combinations are then plain arithmetic on the
/// base scalar, and its error test covers the parts exactly as it covers the values.
struct Dual<S, const N: usize>(S);

impl<B, S, const N: usize, const D: usize> OdeSystem<B, D> for Dual<S, N>
where
    B: Scalar,
    DualVec<B, Const<N>>: Scalar,
    S: OdeSystem<DualVec<B, Const<N>>, 6>,
{
    #[inline]
    fn rhs(&self, t: f64, y: &SVector<B, D>) -> SVector<B, D> {
        const { assert!(D == 6 * (N + 1), "the flat state holds 6 (N + 1) numbers") };
        let dual = SVector::<DualVec<B, Const<N>>, 6>::from_fn(|i, _| {
            let k = i * (N + 1);
            DualVec::new(y[k], Derivative::some(SVector::from_fn(|j, _| y[k + 1 + j])))
        });
        let f = self.0.rhs(t, &dual);
        let mut out = SVector::<B, D>::from_element(B::from(0.0));
        for i in 0..6 {
            let k = i * (N + 1);
            out[k] = f[i].re;
            if let Some(e) = f[i].eps.0.as_ref() {
                out.as_mut_slice()[k + 1..k + 1 + N].copy_from_slice(e.as_slice());
            }
        }
        out
    }
}

/// The same flat state propagated by the variational equations in closed form
/// ([`glider_model::tangent`]): one linearisation per evaluation, then a few multiply-adds per
/// parameter. For hydrodynamic coefficients only (their partials are the model's). When the
/// fills follow the parameters (`fill_d`, 2 x p row-major, until each engine's `memory`), the
/// term `(df/dfills) dfills/dp` is added, with `df/dfills` from one evaluation of the
/// right-hand side in dual numbers over the two fills (`by_fills`).
struct Tangent<'a, B, F, const N: usize>
where
    DualVec<B, Const<2>>: Scalar,
    B: Scalar,
{
    glider: TwinEngineGlider<B, QuadraticHydro<B>>,
    params: &'a [Parameter],
    fills: &'a F,
    fill_d: &'a [B],
    p: usize,
    memory: [f64; 2],
    by_fills: TwinEngineGlider<DualVec<B, Const<2>>, QuadraticHydro<DualVec<B, Const<2>>>>,
}

impl<B, F, const N: usize> Tangent<'_, B, F, N>
where
    B: Scalar,
    DualVec<B, Const<2>>: Scalar,
{
    /// `df_i/d(fore, aft)` at `(x, fills)` for the engines still following their start
    /// (zero for the others), or `None` when none does.
    fn fill_partials(&self, t: f64, x: &SVector<B, 6>, fills: (B, B)) -> Option<[[B; 2]; 6]> {
        let live = [t < self.memory[0], t < self.memory[1]];
        if self.fill_d.is_empty() || !(live[0] || live[1]) {
            return None;
        }
        let seed = |v: B, k: usize| {
            if live[k] {
                DualVec::new(v, Derivative::derivative_generic(Const::<2>, nalgebra::U1, k))
            } else {
                DualVec::new(v, Derivative::none())
            }
        };
        let xd = x.map(|v| DualVec::new(v, Derivative::none()));
        let f = self.by_fills.rhs(&xd, (seed(fills.0, 0), seed(fills.1, 1)));
        let zero = B::from(0.0);
        Some(std::array::from_fn(|i| match f[i].eps.0.as_ref() {
            Some(e) => [e[0], e[1]],
            None => [zero, zero],
        }))
    }
}

impl<B, F, const N: usize, const D: usize> OdeSystem<B, D> for Tangent<'_, B, F, N>
where
    B: Scalar,
    F: BaseFills<B>,
    DualVec<B, Const<2>>: Scalar,
{
    #[inline]
    fn rhs(&self, t: f64, y: &SVector<B, D>) -> SVector<B, D> {
        const { assert!(D == 6 * (N + 1), "the flat state holds 6 (N + 1) numbers") };
        let x = SVector::<B, 6>::from_fn(|i, _| y[i * (N + 1)]);
        let fills = self.fills.fills_at(t);
        let lin = self.glider.linearize(&x, fills);
        let zero = B::from(0.0);
        let none = HydroForces { lift: zero, drag: zero, moment: zero };
        let mut d_forces = [none; N];
        for (d, &par) in d_forces.iter_mut().zip(self.params) {
            *d = self
                .glider
                .hydro
                .coefficient_partial(par, lin.alpha, lin.speed_sq, lin.omega2)
                .expect("the closed form is used for hydrodynamic coefficients only");
        }
        let mut dy = [[zero; N]; 6];
        for (i, d) in dy.iter_mut().enumerate() {
            d.copy_from_slice(&y.as_slice()[i * (N + 1) + 1..i * (N + 1) + 1 + N]);
        }
        let mut d = lin.tangents(&dy, &d_forces);
        if let Some(df) = self.fill_partials(t, &x, fills) {
            let p = self.p;
            for (di, dfi) in d.iter_mut().zip(&df) {
                for (j, dij) in di.iter_mut().enumerate().take(p) {
                    *dij += dfi[0] * self.fill_d[j] + dfi[1] * self.fill_d[p + j];
                }
            }
        }
        let mut out = SVector::<B, D>::from_element(zero);
        for i in 0..6 {
            let k = i * (N + 1);
            out[k] = lin.rhs[i];
            out.as_mut_slice()[k + 1..k + 1 + N].copy_from_slice(&d[i]);
        }
        out
    }
}

/// Advances a checkpoint along real-valued fills.
pub(crate) fn advance<I: Integrator>(
    exp: &Experiment<I>,
    cp: &Checkpoint,
    fills: &FillTrajectory,
    history: Option<&[f64]>,
) -> Result<(Checkpoint, Vec<SensitivitySample>), SensitivityError> {
    let p = exp.columns();
    let sens: Vec<f64> = (0..6).flat_map(|i| (0..p).map(move |j| (i, j))).map(|(i, j)| cp.sens[(i, j)]).collect();
    let fill_sens: Vec<f64> = (0..2).flat_map(|e| (0..p).map(move |j| cp.fill_sens[(e, j)])).collect();
    let r = run(exp, cp.t, &cp.state, &sens, &fill_sens, cp.max_abs_alpha, cp.depth_range, fills, history)?;
    let next = Checkpoint {
        t: fills.end(),
        state: r.state,
        sens: DMatrix::from_row_slice(6, p, &r.sens),
        fills: fills.fills(fills.end()),
        fill_sens: if r.fill_sens.is_empty() {
            DMatrix::zeros(2, p)
        } else {
            DMatrix::from_row_slice(2, p, &r.fill_sens)
        },
        info: &cp.info + DMatrix::from_row_slice(p, p, &r.info),
        samples: cp.samples + r.samples,
        max_abs_alpha: r.max_abs_alpha,
        depth_range: r.depth_range,
    };
    Ok((next, r.history))
}

/// The information of a run from the state `y0` at t = 0 (as [`Experiment::start`] defines
/// it) along fills that carry a derivative with respect to one design direction, and the
/// derivative of the information along it.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionalInfo {
    /// The information F.
    pub info: DMatrix<f64>,
    /// dF along the direction.
    pub d_info: DMatrix<f64>,
    /// Number of samples.
    pub samples: usize,
    /// Largest |alpha| at the observation times (rad).
    pub max_abs_alpha: f64,
    /// Its derivative along the direction (rad per unit of the direction), at the observation
    /// time where the maximum is reached (0 when the maximum is the initial state's).
    pub d_max_abs_alpha: f64,
    /// Depth range at the observation times (m).
    pub depth_range: (f64, f64),
}

/// See [`DirectionalInfo`]. An error ([`SensitivityError::NoSamples`]) when the run ends before
/// its first sample.
pub fn information_directional<F: BaseFills<Dual64>, I: Integrator>(
    exp: &Experiment<I>,
    y0: &SVector<f64, 6>,
    fills: &F,
) -> Result<DirectionalInfo, SensitivityError> {
    exp.check_samples(fills.end())?;
    let p = exp.columns();
    // The initial state depends on the parameters, not on the design direction.
    let (fore, aft) = fills.fills_at(0.0);
    let cp = exp.start(y0, (fore.re, aft.re))?;
    let state: [Dual64; 6] = std::array::from_fn(|i| Dual64::from(cp.state[i]));
    let sens: Vec<Dual64> = (0..6 * p).map(|k| Dual64::from(cp.sens[(k / p, k % p)])).collect();
    let fill_sens: Vec<Dual64> = (0..2 * p).map(|k| Dual64::from(cp.fill_sens[(k / p, k % p)])).collect();
    let r = run(exp, 0.0, &state, &sens, &fill_sens, cp.max_abs_alpha, cp.depth_range, fills, None)?;
    Ok(DirectionalInfo {
        info: DMatrix::from_fn(p, p, |a, b| r.info[a * p + b].re),
        d_info: DMatrix::from_fn(p, p, |a, b| r.info[a * p + b].eps),
        samples: r.samples,
        max_abs_alpha: r.max_abs_alpha,
        d_max_abs_alpha: r.max_abs_alpha_slope,
        depth_range: r.depth_range,
    })
}
