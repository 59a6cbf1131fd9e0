//! The steady glide the twin-engine glider settles into at given engine fills, and its exact
//! derivative with respect to the model parameters (implicit function theorem).
//!
//! At fixed fills `(m_bf, m_ba)` a steady glide has `Omega2 = 0` and solves the three
//! equations `F(u; p) = (Omega2', v1', v3') = 0` for `u = (theta, v1, v3)` (docs/model.md,
//! "The report's glider"). The solution is found by Newton's method from the closed-form glide
//! of docs/model.md, "Steady glides" (the glide angle whose movable-mass position matches the
//! fills' `r_P1`). Differentiating `F(u(p); p) = 0`,
//!
//! ```text
//! du/dp = -(dF/du)^-1 dF/dp
//! ```
//!
//! with both Jacobians exact (dual numbers through [`TwinEngineGlider::rhs`]). This is the
//! initial-state sensitivity of an experiment that starts in a steady glide whose fills are
//! known but whose attitude and speed follow from the (unknown) coefficients.
use crate::steady::{GlideSpec, min_glide_angle, steady_glide, twin_fills};
use crate::twin::NS;
use crate::{ModelError, Parameter, QuadraticHydro, TwinEngineGlider, Vehicle};
use ballast_actuator::TwinEngines;
use nalgebra::{Matrix3, Matrix5, SVector, Vector3, Vector5};
use num_dual::{Derivative, DualSVec64};

type D1 = DualSVec64<1>;

/// A steady glide at given fills and its derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct Trim {
    /// The state `x, z, theta, Omega2, v1, v3` (x = z = 0, Omega2 = 0).
    pub state: SVector<f64, NS>,
    /// `d state / d p_j` for each requested parameter, in order.
    pub d_state: Vec<[f64; NS]>,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The steady glide of `glider` at the fills `(fore, aft)` (kg) and its derivative with
/// respect to `params`; an error when the fills hold no steady glide (e.g. neutral buoyancy)
/// or Newton's method does not converge.
pub fn trim_at_fills(
    glider: &TwinEngineGlider<f64, QuadraticHydro>,
    fills: (f64, f64),
    params: &[Parameter],
) -> Result<Trim, ModelError> {
    let (vehicle, hydro) = (&glider.vehicle, &glider.hydro);
    let mut u = initial_guess(vehicle, hydro, &glider.engines, fills)?;
    let state = |u: &Vector3<f64>| SVector::<f64, NS>::from([0.0, 0.0, u[0], 0.0, u[1], u[2]]);
    let residual = |u: &Vector3<f64>| {
        let f = glider.rhs(&state(u), fills);
        Vector3::new(f[3], f[4], f[5])
    };
    let mut r = residual(&u);
    let mut iterations = 0;
    while r.amax() > 1e-14 {
        iterations += 1;
        if iterations > 50 {
            return Err(not_converged(fills, r.amax()));
        }
        let j = jacobian_u(glider, &u, fills);
        let step = j.lu().solve(&-r).ok_or_else(|| not_converged(fills, r.amax()))?;
        // Halve the step until the residual falls (and the speed stays forward).
        let mut t = 1.0;
        loop {
            let trial = u + step * t;
            let rt = residual(&trial);
            if trial[1] > 0.0 && rt.amax() < r.amax() {
                u = trial;
                r = rt;
                break;
            }
            t *= 0.5;
            if t < 1e-6 {
                // No further decrease: converged to rounding if the residual is small.
                if r.amax() < 1e-10 {
                    return finish(glider, u, fills, params, iterations);
                }
                return Err(not_converged(fills, r.amax()));
            }
        }
    }
    finish(glider, u, fills, params, iterations)
}

fn finish(
    glider: &TwinEngineGlider<f64, QuadraticHydro>,
    u: Vector3<f64>,
    fills: (f64, f64),
    params: &[Parameter],
    iterations: usize,
) -> Result<Trim, ModelError> {
    let lu = jacobian_u(glider, &u, fills).lu();
    let y = SVector::<f64, NS>::from([0.0, 0.0, u[0], 0.0, u[1], u[2]]);
    let d_state = params
        .iter()
        .map(|&p| {
            let dfdp = steady_partial(glider, &y, fills, p);
            let du = lu.solve(&-dfdp).ok_or_else(|| not_converged(fills, f64::NAN))?;
            Ok([0.0, 0.0, du[0], 0.0, du[1], du[2]])
        })
        .collect::<Result<_, ModelError>>()?;
    Ok(Trim { state: SVector::from([0.0, 0.0, u[0], 0.0, u[1], u[2]]), d_state, iterations })
}

/// A steady glide of given glide-path angle and speed, the fills that hold it, and the
/// derivatives of both with respect to the model parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GlideTrim {
    /// The state `x, z, theta, Omega2, v1, v3` (x = z = 0, Omega2 = 0).
    pub state: SVector<f64, NS>,
    /// Fore and aft fills (kg).
    pub fills: (f64, f64),
    /// `d state / d p_j` for each requested parameter, in order.
    pub d_state: Vec<[f64; NS]>,
    /// `d (fore, aft) / d p_j` (kg per unit of p_j).
    pub d_fills: Vec<[f64; 2]>,
}

/// The steady glide of glide-path angle `xi` (rad, negative descending) and speed `speed`
/// (m/s) for `glider`'s coefficients: the attitude, velocities and the fills that hold it,
/// and their derivatives with respect to `params` by the implicit function theorem on the
/// five equations
///
/// ```text
/// Omega2' = v1' = v3' = 0,   theta - atan2(v3, v1) = xi,   sqrt(v1^2 + v3^2) = V
/// ```
///
/// in the five unknowns `(theta, v1, v3, m_bf, m_ba)`. An error when the glide is infeasible
/// (too shallow) or its fills leave `0..=capacity`.
pub fn trim_at_glide(
    glider: &TwinEngineGlider<f64, QuadraticHydro>,
    xi: f64,
    speed: f64,
    params: &[Parameter],
) -> Result<GlideTrim, ModelError> {
    let (vehicle, hydro) = (&glider.vehicle, &glider.hydro);
    let glide = steady_glide(vehicle, hydro, xi, GlideSpec::Speed(speed))?;
    let fills = twin_fills(vehicle, &glider.engines, &glide)?;
    let mut u = Vector5::new(glide.theta, glide.v1, glide.v3, fills.0, fills.1);
    let residual = |u: &Vector5<f64>| {
        let f = glider.rhs(&SVector::from([0.0, 0.0, u[0], 0.0, u[1], u[2]]), (u[3], u[4]));
        Vector5::new(f[3], f[4], f[5], u[0] - u[2].atan2(u[1]) - xi, u[1].hypot(u[2]) - speed)
    };
    // The closed form solves the equations to rounding; Newton polishes what is left.
    let mut r = residual(&u);
    for _ in 0..5 {
        if r.amax() <= 1e-14 {
            break;
        }
        let Some(step) = glide_jacobian(glider, &u).lu().solve(&-r) else { break };
        let trial = u + step;
        let rt = residual(&trial);
        if rt.amax() >= r.amax() {
            break;
        }
        (u, r) = (trial, rt);
    }
    if r.amax() > 1e-10 {
        return Err(glide_not_converged(xi, speed, r.amax()));
    }
    let lu = glide_jacobian(glider, &u).lu();
    let y = SVector::<f64, NS>::from([0.0, 0.0, u[0], 0.0, u[1], u[2]]);
    let mut d_state = Vec::with_capacity(params.len());
    let mut d_fills = Vec::with_capacity(params.len());
    for &p in params {
        let f = steady_partial(glider, &y, (u[3], u[4]), p);
        // The two kinematic equations do not depend on the parameters.
        let dgdp = Vector5::new(f[0], f[1], f[2], 0.0, 0.0);
        let du = lu.solve(&-dgdp).ok_or_else(|| glide_not_converged(xi, speed, f64::NAN))?;
        d_state.push([0.0, 0.0, du[0], 0.0, du[1], du[2]]);
        d_fills.push([du[3], du[4]]);
    }
    Ok(GlideTrim { state: SVector::from([0.0, 0.0, u[0], 0.0, u[1], u[2]]), fills: (u[3], u[4]), d_state, d_fills })
}

/// The Jacobian of the five glide equations of [`trim_at_glide`] in
/// `(theta, v1, v3, m_bf, m_ba)`: the dynamics' columns by dual numbers, the kinematic rows
/// in closed form.
fn glide_jacobian(glider: &TwinEngineGlider<f64, QuadraticHydro>, u: &Vector5<f64>) -> Matrix5<f64> {
    let g = TwinEngineGlider {
        vehicle: glider.vehicle.cast::<D1>(),
        engines: glider.engines,
        hydro: glider.hydro.cast::<D1>(),
    };
    let seed = |x: f64, on: bool| if on { D1::new(x, Derivative::some([1.0].into())) } else { D1::from(x) };
    let mut j = Matrix5::zeros();
    for c in 0..5 {
        let y = SVector::<D1, NS>::from([
            D1::from(0.0),
            D1::from(0.0),
            seed(u[0], c == 0),
            D1::from(0.0),
            seed(u[1], c == 1),
            seed(u[2], c == 2),
        ]);
        let f = g.rhs(&y, (seed(u[3], c == 3), seed(u[4], c == 4)));
        for r in 0..3 {
            j[(r, c)] = part(f[3 + r]);
        }
    }
    let v_sq = u[1] * u[1] + u[2] * u[2];
    let v = v_sq.sqrt();
    // theta - atan2(v3, v1) and sqrt(v1^2 + v3^2).
    j[(3, 0)] = 1.0;
    j[(3, 1)] = u[2] / v_sq;
    j[(3, 2)] = -u[1] / v_sq;
    j[(4, 1)] = u[1] / v;
    j[(4, 2)] = u[2] / v;
    j
}

fn glide_not_converged(xi: f64, speed: f64, residual: f64) -> ModelError {
    ModelError::Infeasible {
        field: "glide",
        value: xi.to_degrees(),
        reason: format!(
            "the steady glide at {} deg and {speed} m/s is singular or does not converge (residual {residual:e}) with these coefficients",
            xi.to_degrees()
        ),
    }
}

/// `d (Omega2', v1', v3') / d p` at the state `y` and `fills`, by a dual number on `p`.
fn steady_partial(
    glider: &TwinEngineGlider<f64, QuadraticHydro>,
    y: &SVector<f64, NS>,
    fills: (f64, f64),
    p: Parameter,
) -> Vector3<f64> {
    let (mut v, mut h) = (glider.vehicle.cast::<D1>(), glider.hydro.cast::<D1>());
    let slot = p.slot(&mut v, &mut h);
    *slot = D1::new(slot.re, Derivative::some([1.0].into()));
    let g = TwinEngineGlider { vehicle: v, engines: glider.engines, hydro: h };
    let f = g.rhs(&y.map(D1::from), (D1::from(fills.0), D1::from(fills.1)));
    Vector3::from_fn(|i, _| part(f[3 + i]))
}

fn part(x: D1) -> f64 {
    x.eps.0.map_or(0.0, |e| e[0])
}

/// `dF/du` at `u = (theta, v1, v3)`: the dynamics' block of the glide equations' Jacobian.
fn jacobian_u(glider: &TwinEngineGlider<f64, QuadraticHydro>, u: &Vector3<f64>, fills: (f64, f64)) -> Matrix3<f64> {
    glide_jacobian(glider, &Vector5::new(u[0], u[1], u[2], fills.0, fills.1)).fixed_view::<3, 3>(0, 0).into_owned()
}

/// The closed-form glide (docs/model.md, "Steady glides") with the fills' excess mass whose
/// movable-mass position `r_P1` is nearest the fills' one, from a scan of glide angles.
fn initial_guess(
    v: &Vehicle,
    h: &QuadraticHydro,
    engines: &TwinEngines,
    fills: (f64, f64),
) -> Result<Vector3<f64>, ModelError> {
    let eq = engines.equivalent(fills.0, fills.1, v.movable_mass);
    let m0 = eq.ballast - v.neutral_ballast();
    if !(m0.abs() > 1e-9) {
        return Err(ModelError::Infeasible {
            field: "initial fills",
            value: fills.0 + fills.1,
            reason: format!(
                "fills {} + {} kg make the glider neutrally buoyant: it holds no steady glide (trim needs a heavy or light glider)",
                fills.0, fills.1
            ),
        });
    }
    // Heavy descends, light ascends; scan from the shallowest feasible angle to 85 deg.
    let sign = -m0.signum();
    let shallow = min_glide_angle(h, sign).abs() + 1e-6;
    let steep = 85f64.to_radians();
    let n = 400;
    let mut best: Option<(f64, Vector3<f64>)> = None;
    for k in 0..=n {
        let xi = sign * (shallow + (steep - shallow) * k as f64 / n as f64);
        if let Ok(g) = steady_glide(v, h, xi, GlideSpec::ExcessMass(m0)) {
            let miss = (g.rp1 - eq.rp1).abs();
            if best.as_ref().is_none_or(|b| miss < b.0) {
                best = Some((miss, Vector3::new(g.theta, g.v1, g.v3)));
            }
        }
    }
    best.map(|b| b.1).ok_or_else(|| not_converged(fills, f64::NAN))
}

fn not_converged(fills: (f64, f64), residual: f64) -> ModelError {
    ModelError::Infeasible {
        field: "initial fills",
        value: fills.0 + fills.1,
        reason: format!(
            "no steady glide found for the fills {} (fore), {} (aft) kg with these coefficients (Newton residual {residual:e}); check the fills and the coefficients",
            fills.0, fills.1
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn glider(h: QuadraticHydro) -> TwinEngineGlider<f64, QuadraticHydro> {
        TwinEngineGlider { vehicle: Vehicle::report(), engines: TwinEngines::new(0.5, -0.5, 1.0).unwrap(), hydro: h }
    }

    /// The fills of the closed-form -30 deg, 0.4 m/s glide give back that glide.
    #[test]
    fn recovers_the_closed_form_glide() {
        let g = glider(QuadraticHydro::report());
        let glide = steady_glide(&g.vehicle, &g.hydro, (-30f64).to_radians(), GlideSpec::Speed(0.4)).unwrap();
        let fills = twin_fills(&g.vehicle, &g.engines, &glide).unwrap();
        let t = trim_at_fills(&g, fills, &[]).unwrap();
        let want = glide.twin_state();
        assert!((t.state - want).amax() < 1e-12, "{:?} vs {:?}", t.state, want);
        let e = trim_at_fills(&g, (0.5, 0.5), &[]).unwrap_err().to_string();
        assert!(e.contains("neutrally buoyant"), "{e}");
    }

    /// The quadratic model of a property test's draw `(K_L, K_D0, K_D, K_M)`.
    fn drawn(k: (f64, f64, f64, f64)) -> QuadraticHydro {
        QuadraticHydro { k_l0: 0.0, k_l: k.0, k_d0: k.1, k_d: k.2, k_m0: 0.0, k_m: k.3, k_omega2: 0.0 }
    }

    /// The coefficients and two mass parameters whose derivatives the property tests check.
    const PARAMS: [Parameter; 8] = [
        Parameter::KL0,
        Parameter::KL,
        Parameter::KD0,
        Parameter::KD,
        Parameter::KM0,
        Parameter::KM,
        Parameter::PitchInertia,
        Parameter::AddedMassNormal,
    ];

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// The implicit-function derivative equals central finite differences of the steady
        /// solver (step 1e-6 of max(|p|, 1)): to 1e-6 of the derivative's scale (truncation),
        /// plus the solver's rounding divided by the step, 1e-14 / 1e-6 = 1e-8 of the state's
        /// scale, which is all there is where the derivative is zero (J2 leaves a steady glide
        /// unchanged: the differences are rounding of order 1e-12).
        #[test]
        fn derivative_matches_finite_differences_of_the_solver(
            xi_deg in -60.0f64..-15.0, speed in 0.25f64..0.6,
            k in (110.0f64..150.0, 1.8f64..2.6, 20.0f64..35.0, -120.0f64..-80.0),
        ) {
            let h = drawn(k);
            let g = glider(h);
            // A draw without that steady glide inside the engines is rejected (proptest draws
            // another), not counted as a pass.
            let glide = steady_glide(&g.vehicle, &h, xi_deg.to_radians(), GlideSpec::Speed(speed));
            prop_assume!(glide.is_ok(), "no steady glide");
            let glide = glide.unwrap();
            let fills = twin_fills(&g.vehicle, &g.engines, &glide);
            prop_assume!(fills.is_ok(), "trim fills outside the engines");
            let fills = fills.unwrap();
            let params = PARAMS;
            let t = trim_at_fills(&g, fills, &params).unwrap();
            for (j, p) in params.iter().enumerate() {
                let step = 1e-6 * p.get(&g.vehicle, &g.hydro).abs().max(1.0);
                let at = |d: f64| {
                    let (mut v, mut hh) = (g.vehicle, g.hydro);
                    *p.slot(&mut v, &mut hh) += d;
                    trim_at_fills(&TwinEngineGlider { vehicle: v, engines: g.engines, hydro: hh }, fills, &[]).unwrap().state
                };
                let fd = (at(step) - at(-step)) / (2.0 * step);
                let tol = 1e-6 * fd.amax() + 1e-8 * t.state.amax();
                for i in 0..NS {
                    prop_assert!((t.d_state[j][i] - fd[i]).abs() <= tol,
                        "{p} state {i}: {} vs {}", t.d_state[j][i], fd[i]);
                }
            }
        }
        /// The glide trim's derivative (state and fills) equals central finite differences
        /// of the solver, with the tolerance of the fills test above; its state is the
        /// fills' trim.
        #[test]
        fn glide_derivative_matches_finite_differences(
            xi_deg in -60.0f64..-15.0, speed in 0.25f64..0.6,
            k in (110.0f64..150.0, 1.8f64..2.6, 20.0f64..35.0, -120.0f64..-80.0),
        ) {
            let h = drawn(k);
            let g = glider(h);
            let xi = xi_deg.to_radians();
            let params = PARAMS;
            let t = trim_at_glide(&g, xi, speed, &params);
            prop_assume!(t.is_ok());
            let t = t.unwrap();
            let back = trim_at_fills(&g, t.fills, &[]).unwrap();
            prop_assert!((back.state - t.state).amax() < 1e-10, "{:?} vs {:?}", back.state, t.state);
            for (j, p) in params.iter().enumerate() {
                let step = 1e-6 * p.get(&g.vehicle, &g.hydro).abs().max(1.0);
                let at = |d: f64| {
                    let (mut v, mut hh) = (g.vehicle, g.hydro);
                    *p.slot(&mut v, &mut hh) += d;
                    trim_at_glide(&TwinEngineGlider { vehicle: v, engines: g.engines, hydro: hh }, xi, speed, &[]).unwrap()
                };
                let (a, b) = (at(step), at(-step));
                let fd = (a.state - b.state) / (2.0 * step);
                let tol = 1e-6 * fd.amax() + 1e-8 * t.state.amax();
                for i in 0..NS {
                    prop_assert!((t.d_state[j][i] - fd[i]).abs() <= tol, "{p} state {i}: {} vs {}", t.d_state[j][i], fd[i]);
                }
                let fd_f = [(a.fills.0 - b.fills.0) / (2.0 * step), (a.fills.1 - b.fills.1) / (2.0 * step)];
                let tol_f = 1e-6 * fd_f[0].abs().max(fd_f[1].abs()) + 1e-8;
                for e in 0..2 {
                    prop_assert!((t.d_fills[j][e] - fd_f[e]).abs() <= tol_f, "{p} fill {e}: {} vs {}", t.d_fills[j][e], fd_f[e]);
                }
            }
        }
    }
}
