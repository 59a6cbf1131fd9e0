//! The variational (tangent-linear) equations of the twin-engine glider in closed form.
//!
//! Sensitivities `S = dy/dp` obey `S' = (df/dy) S + df/dp`. The hydrodynamic coefficients
//! enter `f` only through the forces `F = (L, D, M)`, and the forces enter the balance
//! `A [Omega2', v1', v3'] = b` only through `b`, linearly; `A` depends on the fills alone.
//! Differentiating at fixed fills,
//!
//! ```text
//! A d[Omega2', v1', v3'] = (db/dy) dy + (db/dF) dF,    dF = (dF/dy) dy + (dF/dK) dK
//! dx' =  z' dtheta + cos(theta) dv1 + sin(theta) dv3
//! dz' = -x' dtheta - sin(theta) dv1 + cos(theta) dv3
//! dtheta' = dOmega2
//! ```
//!
//! so one [`Linearization`] per evaluation serves every parameter direction with a few
//! multiply-adds each, instead of carrying every direction through every operation of the
//! right-hand side as dual numbers do. The partials of `b` (docs/model.md, "The report's glider", with
//! `P_P1 = mbar (v1 + r_P3 Omega2)`, `P_P3 = mbar (v3 - r_P1 Omega2)`) are, at fixed forces,
//!
//! ```text
//! db1/dtheta = mbar g (r_P1 sin(theta) - r_P3 cos(theta))
//! db1/dOmega2 = -(r_P1 P_P1 + r_P3 P_P3)
//! db1/dv1 = (m3 - m1) v3 - mbar r_P1 Omega2      db1/dv3 = (m3 - m1) v1 - mbar r_P3 Omega2
//! db2/dtheta = -m0 g cos(theta)                  db3/dtheta = -m0 g sin(theta)
//! db2/dOmega2 = -m3 v3 - P_P3 + mbar r_P1 Omega2 db3/dOmega2 = m1 v1 + P_P1 + mbar r_P3 Omega2
//! db2/dv1 = L dsa/dv1 - D dca/dv1                db3/dv1 = (m1 + mbar) Omega2 - L dca/dv1 - D dsa/dv1
//! db2/dv3 = -(m3 + mbar) Omega2 + L dsa/dv3 - D dca/dv3
//! db3/dv3 = -L dca/dv3 - D dsa/dv3
//! ```
//!
//! with `sa = sin(alpha) = v3 / V`, `ca = cos(alpha) = v1 / V`, `dsa/dv1 = dca/dv3 = -sa ca / V`,
//! `dsa/dv3 = ca^2 / V`, `dca/dv1 = sa^2 / V`; the forces depend on the state through
//! `alpha = atan2(v3, v1)` (`dalpha/dv1 = -sa / V`, `dalpha/dv3 = ca / V`), `V^2` and `Omega2`.
//! The tests check every entry against dual numbers through [`TwinEngineGlider::rhs`].
use crate::hydro::HydroPartials;
use crate::twin::{Balance, NS, Schur, TwinEngineGlider};
use crate::{HydroForces, Scalar};
use nalgebra::SVector;

/// The right-hand side at one state and its linearisation there.
#[derive(Debug, Clone, Copy)]
pub struct Linearization<T> {
    /// `f(y)`.
    pub rhs: SVector<T, NS>,
    /// Angle of attack (rad), squared speed [m^2/s^2] and pitch rate [rad/s] at the state: the
    /// arguments of the hydrodynamic model, for its coefficient partials.
    pub alpha: T,
    /// See `alpha`.
    pub speed_sq: T,
    /// See `alpha`.
    pub omega2: T,
    /// `db/d(theta, Omega2, v1, v3)`, the forces' dependence on the state included.
    jb: [[T; 4]; 3],
    balance: Balance<T>,
    schur: Schur<T>,
}

impl<T: Scalar> Linearization<T> {
    /// The derivative of the right-hand side along a perturbation `dy` of the state and a
    /// perturbation `d_forces` of the hydrodynamic forces at fixed state (for a parameter
    /// direction: the partial of the forces with respect to that coefficient).
    #[inline]
    pub fn tangent(&self, dy: &[T; NS], d_forces: &HydroForces<T>) -> [T; NS] {
        self.tangents::<1>(&dy.map(|d| [d]), &[*d_forces]).map(|[d]| d)
    }

    /// [`tangent`](Self::tangent) along `P` directions at once: `dy[i][j]` is component `i` of
    /// direction `j`.
    #[inline]
    pub fn tangents<const P: usize>(&self, dy: &[[T; P]; NS], d_forces: &[HydroForces<T>; P]) -> [[T; P]; NS] {
        let q = &self.balance;
        let (s, c) = q.sin_cos_theta;
        let [x_dot, z_dot, _] = q.kinematics;
        let mut out = [[T::from(0.0); P]; NS];
        for j in 0..P {
            let [d_theta, d_om, d_v1, d_v3] = [dy[2][j], dy[3][j], dy[4][j], dy[5][j]];
            let h = q.hydro_terms(&d_forces[j]);
            let db: [T; 3] = std::array::from_fn(|r| {
                let jr = &self.jb[r];
                jr[0] * d_theta + jr[1] * d_om + jr[2] * d_v1 + jr[3] * d_v3 + h[r]
            });
            let [d_om_dot, d_v1_dot, d_v3_dot] = self.schur.solve(db);
            out[0][j] = z_dot * d_theta + c * d_v1 + s * d_v3;
            out[1][j] = -x_dot * d_theta - s * d_v1 + c * d_v3;
            out[2][j] = d_om;
            out[3][j] = d_om_dot;
            out[4][j] = d_v1_dot;
            out[5][j] = d_v3_dot;
        }
        out
    }
}

impl<T: Scalar, H: HydroPartials<T>> TwinEngineGlider<T, H> {
    /// The right-hand side at `y` for the fills `(m_bf, m_ba)` (kg), with its linearisation.
    pub fn linearize(&self, y: &SVector<T, NS>, fills: (T, T)) -> Linearization<T> {
        let q = self.balance(y, fills);
        let (om, v1, v3) = (y[3], y[4], y[5]);
        let alpha = v3.atan2(v1);
        let [f, f_alpha, f_vsq, f_om] = self.hydro.partials(alpha, q.v_sq, om);
        let schur = q.schur();
        let [om_dot, v1_dot, v3_dot] = schur.solve(q.b_with(&f));
        let [x_dot, z_dot, theta_dot] = q.kinematics;
        let rhs = SVector::<T, NS>::from([x_dot, z_dot, theta_dot, om_dot, v1_dot, v3_dot]);

        let Balance { sa, ca, inv_v, sin_cos_theta: (s, c), .. } = q;
        let m = &q.masses;
        let two = T::from(2.0);
        // The forces along the state: dF/dOmega2, dF/dv1, dF/dv3, as terms of b.
        let along = |da: T, dvsq: T, dom: T| {
            q.hydro_terms(&HydroForces {
                lift: f_alpha.lift * da + f_vsq.lift * dvsq + f_om.lift * dom,
                drag: f_alpha.drag * da + f_vsq.drag * dvsq + f_om.drag * dom,
                moment: f_alpha.moment * da + f_vsq.moment * dvsq + f_om.moment * dom,
            })
        };
        let zero = T::from(0.0);
        let h_om = along(zero, zero, T::from(1.0));
        let h_v1 = along(-sa * inv_v, two * v1, zero);
        let h_v3 = along(ca * inv_v, two * v3, zero);
        let (dsa_v1, dsa_v3, dca_v1) = (-sa * ca * inv_v, ca * ca * inv_v, sa * sa * inv_v);
        let dca_v3 = dsa_v1;
        let (lift, drag) = (f.lift, f.drag);
        let jb = [
            [
                m.mbar * m.g * (m.rp1 * s - m.rp3 * c),
                -(m.rp1 * m.pp1 + m.rp3 * m.pp3) + h_om[0],
                (m.m3 - m.m1) * v3 - m.mbar * m.rp1 * om + h_v1[0],
                (m.m3 - m.m1) * v1 - m.mbar * m.rp3 * om + h_v3[0],
            ],
            [
                -m.m0 * m.g * c,
                -m.m3 * v3 - m.pp3 + m.mbar * m.rp1 * om + h_om[1],
                lift * dsa_v1 - drag * dca_v1 + h_v1[1],
                -(m.m3 + m.mbar) * om + lift * dsa_v3 - drag * dca_v3 + h_v3[1],
            ],
            [
                -m.m0 * m.g * s,
                m.m1 * v1 + m.pp1 + m.mbar * m.rp3 * om + h_om[2],
                (m.m1 + m.mbar) * om - lift * dca_v1 - drag * dsa_v1 + h_v1[2],
                -lift * dca_v3 - drag * dsa_v3 + h_v3[2],
            ],
        ];
        Linearization { rhs, alpha, speed_sq: q.v_sq, omega2: om, jb, schur, balance: q }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{HydrodynamicModel, Parameter, QuadraticHydro, Vehicle};
    use num_dual::{Derivative, DualSVec64};
    use proptest::prelude::*;

    type D1 = DualSVec64<1>;

    fn seeded(x: f64) -> D1 {
        DualSVec64::new(x, Derivative::some(SVector::from([1.0])))
    }

    /// Whether a column of the linearisation equals the derivative parts of `exact`, to 1e-11
    /// of the column's largest entry (both are exact; the difference is rounding in sums of
    /// O(100) terms).
    fn column_matches(ours: [f64; NS], exact: SVector<D1, NS>) -> bool {
        let col: Vec<f64> = exact.iter().map(|d| d.eps.0.map_or(0.0, |e| e[0])).collect();
        let scale = col.iter().fold(1e-300f64, |a, b| a.max(b.abs()));
        col.iter().zip(ours).all(|(e, o)| (e - o).abs() <= 1e-11 * scale)
    }

    /// The first state direction whose column of `lin` differs from dual numbers through the
    /// right-hand side of `dual` at `y` and `fills`, if any.
    fn state_column_mismatch<H: HydrodynamicModel<D1>>(
        lin: &Linearization<f64>,
        dual: &TwinEngineGlider<D1, H>,
        y: &SVector<f64, NS>,
        fills: (f64, f64),
    ) -> Option<usize> {
        let fills = (D1::from(fills.0), D1::from(fills.1));
        let no_force = HydroForces { lift: 0.0, drag: 0.0, moment: 0.0 };
        (0..NS).find(|&i| {
            let yd = SVector::<D1, NS>::from_fn(|r, _| if r == i { seeded(y[r]) } else { D1::from(y[r]) });
            let mut dy = [0.0; NS];
            dy[i] = 1.0;
            !column_matches(lin.tangent(&dy, &no_force), dual.rhs(&yd, fills))
        })
    }

    /// A model whose lift and drag also depend on the pitch rate (the quadratic model's do
    /// not): `L += l_q Omega2 V`, `D += d_qq Omega2^2`, `M += m_q Omega2 V`, so that every
    /// entry of the forces' dependence on the state reaches the linearisation.
    #[derive(Debug, Clone, Copy)]
    struct PitchRateHydro<T> {
        quad: QuadraticHydro<T>,
        l_q: T,
        d_qq: T,
        m_q: T,
    }

    impl<T: Scalar> HydrodynamicModel<T> for PitchRateHydro<T> {
        fn forces(&self, alpha: T, speed_sq: T, omega2: T) -> HydroForces<T> {
            let f = self.quad.forces(alpha, speed_sq, omega2);
            let v = speed_sq.sqrt();
            HydroForces {
                lift: f.lift + self.l_q * omega2 * v,
                drag: f.drag + self.d_qq * omega2 * omega2,
                moment: f.moment + self.m_q * omega2 * v,
            }
        }
    }

    impl<T: Scalar> HydroPartials<T> for PitchRateHydro<T> {
        fn partials(&self, alpha: T, speed_sq: T, omega2: T) -> [HydroForces<T>; 4] {
            let [_, f_alpha, f_vsq, f_om] = self.quad.partials(alpha, speed_sq, omega2);
            let v = speed_sq.sqrt();
            let half_over_v = T::from(0.5) / v;
            [
                self.forces(alpha, speed_sq, omega2),
                f_alpha,
                HydroForces {
                    lift: f_vsq.lift + self.l_q * omega2 * half_over_v,
                    drag: f_vsq.drag,
                    moment: f_vsq.moment + self.m_q * omega2 * half_over_v,
                },
                HydroForces {
                    lift: f_om.lift + self.l_q * v,
                    drag: f_om.drag + self.d_qq * omega2 * T::from(2.0),
                    moment: f_om.moment + self.m_q * v,
                },
            ]
        }

        fn coefficient_partial(&self, _: Parameter, _: T, _: T, _: T) -> Option<HydroForces<T>> {
            None
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The state columns of the linearisation equal dual numbers through the right-hand
        /// side also for forces that depend on the pitch rate in every component (the
        /// linearisation is generic over the model; the quadratic one leaves the lift's and
        /// drag's Omega2 terms at zero).
        #[test]
        fn linearization_holds_for_pitch_rate_dependent_forces(
            (glider, y, fills) in crate::twin::strategies::glider_state(),
            extra in (-20.0f64..20.0, 0.0f64..50.0, -20.0f64..20.0),
        ) {
            let model = |quad: QuadraticHydro<D1>| PitchRateHydro { quad, l_q: D1::from(extra.0), d_qq: D1::from(extra.1), m_q: D1::from(extra.2) };
            let plain = PitchRateHydro { quad: glider.hydro, l_q: extra.0, d_qq: extra.1, m_q: extra.2 };
            let g = TwinEngineGlider { vehicle: glider.vehicle, engines: glider.engines, hydro: plain };
            let lin = g.linearize(&y, fills);
            let dual = TwinEngineGlider { vehicle: Vehicle::report().cast::<D1>(), engines: glider.engines, hydro: model(glider.hydro.cast::<D1>()) };
            let bad = state_column_mismatch(&lin, &dual, &y, fills);
            prop_assert!(bad.is_none(), "state direction {bad:?}");
        }

        /// Every column of the linearisation (the six state directions and the seven
        /// coefficient directions) equals the derivative of the right-hand side by dual
        /// numbers (`column_matches`).
        #[test]
        fn linearization_matches_dual_numbers((glider, y, (fore, aft)) in crate::twin::strategies::glider_state()) {
            let (hydro, engines) = (glider.hydro, glider.engines);
            let lin = glider.linearize(&y, (fore, aft));
            let f = glider.rhs(&y, (fore, aft));
            for i in 0..NS {
                prop_assert!((lin.rhs[i] - f[i]).abs() <= 1e-14 * f.amax().max(1.0));
            }
            let dual = TwinEngineGlider { vehicle: Vehicle::report().cast::<D1>(), engines, hydro: hydro.cast::<D1>() };
            let bad = state_column_mismatch(&lin, &dual, &y, (fore, aft));
            prop_assert!(bad.is_none(), "state direction {bad:?}");
            let fills = (D1::from(fore), D1::from(aft));
            let yd = y.map(D1::from);
            for p in Parameter::ALL.into_iter().filter(|p| p.is_hydrodynamic()) {
                let mut h = hydro.cast::<D1>();
                let mut v = Vehicle::report().cast::<D1>();
                let slot = p.slot(&mut v, &mut h);
                *slot = seeded(slot.re);
                let g = TwinEngineGlider { vehicle: v, engines, hydro: h };
                let dk = hydro.coefficient_partial(p, lin.alpha, lin.speed_sq, lin.omega2).unwrap();
                prop_assert!(column_matches(lin.tangent(&[0.0; NS], &dk), g.rhs(&yd, fills)), "coefficient {p}");
            }
        }

        /// The closed-form partials of the quadratic model equal its derivatives by dual numbers.
        #[test]
        fn hydro_partials_match_dual_numbers(
            alpha in -0.4f64..0.4, vsq in 0.01f64..1.0, om in -0.3f64..0.3,
            k in (-5.0f64..5.0, 50.0f64..200.0, 0.5f64..5.0, 0.0f64..50.0, -5.0f64..5.0, -200.0f64..0.0, -5.0f64..5.0),
        ) {
            let hydro = QuadraticHydro { k_l0: k.0, k_l: k.1, k_d0: k.2, k_d: k.3, k_m0: k.4, k_m: k.5, k_omega2: k.6 };
            let p = hydro.partials(alpha, vsq, om);
            let h = hydro.cast::<D1>();
            let args = |i: usize| {
                let a = [alpha, vsq, om].map(D1::from);
                let mut a = a;
                a[i] = seeded(a[i].re);
                h.forces(a[0], a[1], a[2])
            };
            let d = |x: D1| x.eps.0.map_or(0.0, |e| e[0]);
            for i in 0..3 {
                let e = args(i);
                let ours = p[i + 1];
                let scale = 1e-12 * (1.0 + d(e.lift).abs() + d(e.drag).abs() + d(e.moment).abs());
                prop_assert!((ours.lift - d(e.lift)).abs() <= scale && (ours.drag - d(e.drag)).abs() <= scale
                    && (ours.moment - d(e.moment)).abs() <= scale, "argument {i}");
            }
            let f = hydro.forces(alpha, vsq, om);
            prop_assert!((p[0].lift - f.lift).abs() + (p[0].drag - f.drag).abs() + (p[0].moment - f.moment).abs() <= 1e-12);
            prop_assert!(hydro.coefficient_partial(Parameter::PitchInertia, alpha, vsq, om).is_none());
        }
    }
}
