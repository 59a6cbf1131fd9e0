//! Adaptive Dormand-Prince 8(5,3) with error control and its seventh-order continuous
//! extension (Hairer, Norsett & Wanner, *Solving ODEs I*, sec. II.5, II.6 and II.10; the
//! coefficients of `dop853.f`). The eighth-order solution is propagated; the error estimate
//! combines the embedded fifth- and third-order differences as in `dop853`, and like
//! [`Dopri5`](super::Dopri5) it covers the derivative parts of dual-number states too.
//!
//! Stage numbering follows the code: stages 1 to 12 make the step, stage 13 is `f(t + h, y1)`
//! (the first stage of the next step), and stages 14 to 16 are only evaluated when an output
//! time falls inside the step, for the dense output.
use super::{Control, Integrator, OdeSystem, Stats, check_finite, check_span, observe_until, segments};
use crate::{ModelError, Scalar};
use nalgebra::SVector;

// The 30-digit coefficients of `dop853.f`, each written as its nearest f64. In 40-digit decimal
// arithmetic they satisfy all order conditions of the eighth-order solution (the 200 trees of
// order <= 8), of the fifth- and third-order estimates, and of the seventh-order dense output
// (at several theta), to about 1e-28; a wrong digit would break one of them.

// Nodes c_i (c_1 = 0, c_12 = c_13 = 1).
const C2: f64 = 0.05260015195876773;
const C3: f64 = 0.0789002279381516;
const C4: f64 = 0.1183503419072274;
const C5: f64 = 0.2816496580927726;
const C6: f64 = 0.3333333333333333;
const C7: f64 = 0.25;
const C8: f64 = 0.3076923076923077;
const C9: f64 = 0.6512820512820513;
const C10: f64 = 0.6;
const C11: f64 = 0.8571428571428571;
const C14: f64 = 0.1;
const C15: f64 = 0.2;
const C16: f64 = 0.7777777777777778;

// Weights of the eighth-order solution.
const B1: f64 = 0.054293734116568765;
const B6: f64 = 4.450312892752409;
const B7: f64 = 1.8915178993145003;
const B8: f64 = -5.801203960010585;
const B9: f64 = 0.3111643669578199;
const B10: f64 = -0.1521609496625161;
const B11: f64 = 0.20136540080403034;
const B12: f64 = 0.04471061572777259;

// Weights of the embedded third-order solution (on stages 1, 9 and 12).
const BHH1: f64 = 0.2440944881889764;
const BHH2: f64 = 0.7338466882816118;
const BHH3: f64 = 0.022058823529411766;

// Weights of the fifth-order error estimate.
const ER1: f64 = 0.01312004499419488;
const ER6: f64 = -1.2251564463762044;
const ER7: f64 = -0.4957589496572502;
const ER8: f64 = 1.6643771824549864;
const ER9: f64 = -0.35032884874997366;
const ER10: f64 = 0.3341791187130175;
const ER11: f64 = 0.08192320648511571;
const ER12: f64 = -0.022355307863886294;

// Stage coefficients a_ij of the twelve stages and of the three dense-output stages.
const A2_1: f64 = 0.05260015195876773;
const A3_1: f64 = 0.0197250569845379;
const A3_2: f64 = 0.0591751709536137;
const A4_1: f64 = 0.02958758547680685;
const A4_3: f64 = 0.08876275643042054;
const A5_1: f64 = 0.2413651341592667;
const A5_3: f64 = -0.8845494793282861;
const A5_4: f64 = 0.924834003261792;
const A6_1: f64 = 0.037037037037037035;
const A6_4: f64 = 0.17082860872947386;
const A6_5: f64 = 0.12546768756682242;
const A7_1: f64 = 0.037109375;
const A7_4: f64 = 0.17025221101954405;
const A7_5: f64 = 0.06021653898045596;
const A7_6: f64 = -0.017578125;
const A8_1: f64 = 0.03709200011850479;
const A8_4: f64 = 0.17038392571223998;
const A8_5: f64 = 0.10726203044637328;
const A8_6: f64 = -0.015319437748624402;
const A8_7: f64 = 0.008273789163814023;
const A9_1: f64 = 0.6241109587160757;
const A9_4: f64 = -3.3608926294469414;
const A9_5: f64 = -0.868219346841726;
const A9_6: f64 = 27.59209969944671;
const A9_7: f64 = 20.154067550477894;
const A9_8: f64 = -43.48988418106996;
const A10_1: f64 = 0.47766253643826434;
const A10_4: f64 = -2.4881146199716677;
const A10_5: f64 = -0.590290826836843;
const A10_6: f64 = 21.230051448181193;
const A10_7: f64 = 15.279233632882423;
const A10_8: f64 = -33.28821096898486;
const A10_9: f64 = -0.020331201708508627;
const A11_1: f64 = -0.9371424300859873;
const A11_4: f64 = 5.186372428844064;
const A11_5: f64 = 1.0914373489967295;
const A11_6: f64 = -8.149787010746927;
const A11_7: f64 = -18.52006565999696;
const A11_8: f64 = 22.739487099350505;
const A11_9: f64 = 2.4936055526796523;
const A11_10: f64 = -3.0467644718982196;
const A12_1: f64 = 2.273310147516538;
const A12_4: f64 = -10.53449546673725;
const A12_5: f64 = -2.0008720582248625;
const A12_6: f64 = -17.9589318631188;
const A12_7: f64 = 27.94888452941996;
const A12_8: f64 = -2.8589982771350235;
const A12_9: f64 = -8.87285693353063;
const A12_10: f64 = 12.360567175794303;
const A12_11: f64 = 0.6433927460157636;
const A14_1: f64 = 0.056167502283047954;
const A14_7: f64 = 0.25350021021662483;
const A14_8: f64 = -0.2462390374708025;
const A14_9: f64 = -0.12419142326381637;
const A14_10: f64 = 0.15329179827876568;
const A14_11: f64 = 0.00820105229563469;
const A14_12: f64 = 0.007567897660545699;
const A14_13: f64 = -0.008298;
const A15_1: f64 = 0.03183464816350214;
const A15_6: f64 = 0.028300909672366776;
const A15_7: f64 = 0.053541988307438566;
const A15_8: f64 = -0.05492374857139099;
const A15_11: f64 = -0.00010834732869724932;
const A15_12: f64 = 0.0003825710908356584;
const A15_13: f64 = -0.00034046500868740456;
const A15_14: f64 = 0.1413124436746325;
const A16_1: f64 = -0.42889630158379194;
const A16_6: f64 = -4.697621415361164;
const A16_7: f64 = 7.683421196062599;
const A16_8: f64 = 4.06898981839711;
const A16_9: f64 = 0.3567271874552811;
const A16_13: f64 = -0.0013990241651590145;
const A16_14: f64 = 2.9475147891527724;
const A16_15: f64 = -9.15095847217987;

// Coefficients of the dense output (d4x to d7x of `dop853.f`).
const D4_1: f64 = -8.428938276109013;
const D4_6: f64 = 0.5667149535193777;
const D4_7: f64 = -3.0689499459498917;
const D4_8: f64 = 2.38466765651207;
const D4_9: f64 = 2.117034582445028;
const D4_10: f64 = -0.871391583777973;
const D4_11: f64 = 2.2404374302607883;
const D4_12: f64 = 0.6315787787694688;
const D4_13: f64 = -0.08899033645133331;
const D4_14: f64 = 18.148505520854727;
const D4_15: f64 = -9.194632392478356;
const D4_16: f64 = -4.436036387594894;
const D5_1: f64 = 10.427508642579134;
const D5_6: f64 = 242.28349177525817;
const D5_7: f64 = 165.20045171727028;
const D5_8: f64 = -374.5467547226902;
const D5_9: f64 = -22.113666853125306;
const D5_10: f64 = 7.733432668472264;
const D5_11: f64 = -30.674084731089398;
const D5_12: f64 = -9.332130526430229;
const D5_13: f64 = 15.697238121770845;
const D5_14: f64 = -31.139403219565178;
const D5_15: f64 = -9.35292435884448;
const D5_16: f64 = 35.81684148639408;
const D6_1: f64 = 19.985053242002433;
const D6_6: f64 = -387.0373087493518;
const D6_7: f64 = -189.17813819516758;
const D6_8: f64 = 527.8081592054236;
const D6_9: f64 = -11.57390253995963;
const D6_10: f64 = 6.8812326946963;
const D6_11: f64 = -1.0006050966910838;
const D6_12: f64 = 0.7777137798053443;
const D6_13: f64 = -2.778205752353508;
const D6_14: f64 = -60.19669523126412;
const D6_15: f64 = 84.32040550667716;
const D6_16: f64 = 11.99229113618279;
const D7_1: f64 = -25.69393346270375;
const D7_6: f64 = -154.18974869023643;
const D7_7: f64 = -231.5293791760455;
const D7_8: f64 = 357.6391179106141;
const D7_9: f64 = 93.40532418362432;
const D7_10: f64 = -37.45832313645163;
const D7_11: f64 = 104.0996495089623;
const D7_12: f64 = 29.8402934266605;
const D7_13: f64 = -43.53345659001114;
const D7_14: f64 = 96.32455395918828;
const D7_15: f64 = -39.17726167561544;
const D7_16: f64 = -149.72683625798564;

// The rows of the dense output over the stages 1, 6, 7, ..., 16 (the stages it uses).
const D4: [f64; 12] = [D4_1, D4_6, D4_7, D4_8, D4_9, D4_10, D4_11, D4_12, D4_13, D4_14, D4_15, D4_16];
const D5: [f64; 12] = [D5_1, D5_6, D5_7, D5_8, D5_9, D5_10, D5_11, D5_12, D5_13, D5_14, D5_15, D5_16];
const D6: [f64; 12] = [D6_1, D6_6, D6_7, D6_8, D6_9, D6_10, D6_11, D6_12, D6_13, D6_14, D6_15, D6_16];
const D7: [f64; 12] = [D7_1, D7_6, D7_7, D7_8, D7_9, D7_10, D7_11, D7_12, D7_13, D7_14, D7_15, D7_16];

/// Exponent of the step-size controller, 1/(q + 1) with q = 7 the order of the estimate.
const EXPO: f64 = 1.0 / 8.0;
/// Safety factor of the step-size controller.
const SAFE: f64 = 0.9;
/// Smallest step-size ratio h_new / h.
const FAC_MIN: f64 = 0.333;
/// Largest step-size ratio h_new / h.
const FAC_MAX: f64 = 6.0;

/// Adaptive Dormand-Prince 8(5,3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dop853 {
    c: Control,
}

/// `sum_i w_i k_i` over the given (weight, stage) pairs, component by component with
/// scalar-by-f64 products (for dual numbers these scale the parts, no dual-by-dual products).
#[inline]
fn comb<T: Scalar, const N: usize>(terms: &[(f64, &SVector<T, N>)]) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let (w0, k0) = terms[0];
        let mut acc = k0[i] * w0;
        for &(w, k) in &terms[1..] {
            acc += k[i] * w;
        }
        acc
    })
}

/// The stage argument `y + h sum_i w_i k_i`.
#[inline]
fn stage<T: Scalar, const N: usize>(y: &SVector<T, N>, h: f64, terms: &[(f64, &SVector<T, N>)]) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        let (w0, k0) = terms[0];
        let mut acc = k0[i] * w0;
        for &(w, k) in &terms[1..] {
            acc += k[i] * w;
        }
        y[i] + acc * h
    })
}

impl Dop853 {
    /// Relative and absolute tolerances per component (derivative parts included).
    pub fn new(rtol: f64, atol: f64) -> Result<Self, ModelError> {
        Ok(Self { c: Control::new(rtol, atol)? })
    }

    /// The largest step allowed (s).
    pub fn with_max_step(mut self, h_max: f64) -> Result<Self, ModelError> {
        self.c = self.c.with_max_step(h_max)?;
        Ok(self)
    }

    /// The maximum number of steps before giving up.
    pub fn with_max_steps(mut self, n: usize) -> Self {
        self.c = self.c.with_max_steps(n);
        self
    }

    /// The error scale `atol + rtol max(|a|, |b|)` of one component or derivative part.
    #[inline]
    fn scale(&self, a: f64, b: f64) -> f64 {
        self.c.atol + self.c.rtol * a.abs().max(b.abs())
    }

    /// Weighted RMS norm of `e` with the scales of `y0` and `y1`, derivative parts included.
    fn norm<T: Scalar, const N: usize>(&self, e: &SVector<T, N>, y0: &SVector<T, N>, y1: &SVector<T, N>) -> f64 {
        let mut sum = 0.0;
        let parts = T::n_parts();
        for i in 0..N {
            sum += (e[i].value() / self.scale(y0[i].value(), y1[i].value())).powi(2);
            for j in 0..parts {
                sum += (e[i].part(j) / self.scale(y0[i].part(j), y1[i].part(j))).powi(2);
            }
        }
        (sum / (N * (1 + parts)) as f64).sqrt()
    }

    /// The `dop853` error of a step of size `h`: with `s5` and `s3` the weighted sums of squares
    /// of the fifth- and third-order estimates `e5`, `e3` (per unit step) over the `n`
    /// components and derivative parts, `h s5 / sqrt(n (s5 + 0.01 s3))`, i.e. the RMS norm of
    /// `h e5` times `sqrt(s5 / (s5 + 0.01 s3))`.
    fn error<T: Scalar, const N: usize>(
        &self,
        h: f64,
        e5: &SVector<T, N>,
        e3: &SVector<T, N>,
        y0: &SVector<T, N>,
        y1: &SVector<T, N>,
    ) -> f64 {
        let (mut s5, mut s3) = (0.0, 0.0);
        let parts = T::n_parts();
        for i in 0..N {
            let sc = self.scale(y0[i].value(), y1[i].value());
            s5 += (e5[i].value() / sc).powi(2);
            s3 += (e3[i].value() / sc).powi(2);
            for j in 0..parts {
                let sc = self.scale(y0[i].part(j), y1[i].part(j));
                s5 += (e5[i].part(j) / sc).powi(2);
                s3 += (e3[i].part(j) / sc).powi(2);
            }
        }
        let deno = s5 + 0.01 * s3;
        let deno = if deno > 0.0 { deno } else { 1.0 };
        h.abs() * s5 / (deno * (N * (1 + parts)) as f64).sqrt()
    }

    /// Initial step (Hairer's `hinit` with order 8).
    fn initial_step<T: Scalar, const N: usize, S: OdeSystem<T, N>>(
        &self,
        sys: &S,
        t: f64,
        y: &SVector<T, N>,
        f0: &SVector<T, N>,
        span: f64,
    ) -> f64 {
        let d0 = self.norm(y, y, y);
        let d1 = self.norm(f0, y, y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        let h0 = h0.min(span);
        let y1 = y + f0 * T::from(h0);
        let f1 = sys.rhs(t + h0, &y1);
        let d2 = self.norm(&(f1 - f0), y, y) / h0;
        let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(EXPO) };
        (100.0 * h0).min(h1).min(span).min(self.c.h_max)
    }
}

impl Integrator for Dop853 {
    fn integrate<T: Scalar, const N: usize, S: OdeSystem<T, N>>(
        &self,
        sys: &S,
        t0: f64,
        y0: &SVector<T, N>,
        t_end: f64,
        breakpoints: &[f64],
        outputs: &[f64],
        mut observe: impl FnMut(usize, f64, &SVector<T, N>),
    ) -> Result<(SVector<T, N>, Stats), ModelError> {
        check_span(t0, t_end, outputs)?;
        let mut stats = Stats::default();
        let mut y = *y0;
        let mut next_out = observe_until(outputs, 0, t0, &y, &mut observe);
        let mut h_prev: Option<f64> = None;
        // f(b, y(b)) when the last step of the previous segment already evaluated it.
        let mut f_carry: Option<SVector<T, N>> = None;
        for (a, b) in segments(t0, t_end, breakpoints) {
            let span = b - a;
            if span <= 0.0 {
                continue;
            }
            let mut t = a;
            let mut k1 = match f_carry.take() {
                Some(f) => f,
                None => {
                    stats.rhs_evals += 1;
                    sys.rhs(t, &y)
                }
            };
            let mut h = self.c.first_step(h_prev, span, || {
                stats.rhs_evals += 1;
                self.initial_step(sys, t, &y, &k1, span)
            });
            let mut last_rejected = false;
            loop {
                let (h_step, last) = self.c.step(&stats, t, b, h)?;
                let t1 = if last { b } else { t + h_step };
                let k2 = sys.rhs(t + C2 * h_step, &stage(&y, h_step, &[(A2_1, &k1)]));
                let k3 = sys.rhs(t + C3 * h_step, &stage(&y, h_step, &[(A3_1, &k1), (A3_2, &k2)]));
                let k4 = sys.rhs(t + C4 * h_step, &stage(&y, h_step, &[(A4_1, &k1), (A4_3, &k3)]));
                let k5 = sys.rhs(t + C5 * h_step, &stage(&y, h_step, &[(A5_1, &k1), (A5_3, &k3), (A5_4, &k4)]));
                let k6 = sys.rhs(t + C6 * h_step, &stage(&y, h_step, &[(A6_1, &k1), (A6_4, &k4), (A6_5, &k5)]));
                let k7 =
                    sys.rhs(t + C7 * h_step, &stage(&y, h_step, &[(A7_1, &k1), (A7_4, &k4), (A7_5, &k5), (A7_6, &k6)]));
                let k8 = sys.rhs(
                    t + C8 * h_step,
                    &stage(&y, h_step, &[(A8_1, &k1), (A8_4, &k4), (A8_5, &k5), (A8_6, &k6), (A8_7, &k7)]),
                );
                let k9 = sys.rhs(
                    t + C9 * h_step,
                    &stage(&y, h_step, &[(A9_1, &k1), (A9_4, &k4), (A9_5, &k5), (A9_6, &k6), (A9_7, &k7), (A9_8, &k8)]),
                );
                let k10 = sys.rhs(
                    t + C10 * h_step,
                    &stage(
                        &y,
                        h_step,
                        &[
                            (A10_1, &k1),
                            (A10_4, &k4),
                            (A10_5, &k5),
                            (A10_6, &k6),
                            (A10_7, &k7),
                            (A10_8, &k8),
                            (A10_9, &k9),
                        ],
                    ),
                );
                let k11 = sys.rhs(
                    t + C11 * h_step,
                    &stage(
                        &y,
                        h_step,
                        &[
                            (A11_1, &k1),
                            (A11_4, &k4),
                            (A11_5, &k5),
                            (A11_6, &k6),
                            (A11_7, &k7),
                            (A11_8, &k8),
                            (A11_9, &k9),
                            (A11_10, &k10),
                        ],
                    ),
                );
                let k12 = sys.rhs(
                    t1,
                    &stage(
                        &y,
                        h_step,
                        &[
                            (A12_1, &k1),
                            (A12_4, &k4),
                            (A12_5, &k5),
                            (A12_6, &k6),
                            (A12_7, &k7),
                            (A12_8, &k8),
                            (A12_9, &k9),
                            (A12_10, &k10),
                            (A12_11, &k11),
                        ],
                    ),
                );
                stats.rhs_evals += 11;
                // The eighth-order increment per unit step, and the two embedded estimates.
                let inc = comb(&[
                    (B1, &k1),
                    (B6, &k6),
                    (B7, &k7),
                    (B8, &k8),
                    (B9, &k9),
                    (B10, &k10),
                    (B11, &k11),
                    (B12, &k12),
                ]);
                let y1 = stage(&y, h_step, &[(1.0, &inc)]);
                let e3 = inc - comb(&[(BHH1, &k1), (BHH2, &k9), (BHH3, &k12)]);
                let e5 = comb(&[
                    (ER1, &k1),
                    (ER6, &k6),
                    (ER7, &k7),
                    (ER8, &k8),
                    (ER9, &k9),
                    (ER10, &k10),
                    (ER11, &k11),
                    (ER12, &k12),
                ]);
                let err = self.error(h_step, &e5, &e3, &y, &y1);
                if !err.is_finite() {
                    check_finite(t1, &y1)?;
                }
                if err <= 1.0 {
                    check_finite(t1, &y1)?;
                    stats.steps += 1;
                    let dense = next_out < outputs.len() && outputs[next_out] <= t1;
                    // Stage 13, f(t1, y1): the first stage of the next step and part of the dense
                    // output. The last step of a segment needs it only for the dense output (the
                    // next segment restarts from f(b, y(b)), which is the same value).
                    let k13 = if !last || dense {
                        stats.rhs_evals += 1;
                        Some(sys.rhs(t1, &y1))
                    } else {
                        None
                    };
                    if dense {
                        let k13 = k13.as_ref().expect("stage 13 is evaluated for dense output");
                        let k14 = sys.rhs(
                            t + C14 * h_step,
                            &stage(
                                &y,
                                h_step,
                                &[
                                    (A14_1, &k1),
                                    (A14_7, &k7),
                                    (A14_8, &k8),
                                    (A14_9, &k9),
                                    (A14_10, &k10),
                                    (A14_11, &k11),
                                    (A14_12, &k12),
                                    (A14_13, k13),
                                ],
                            ),
                        );
                        let k15 = sys.rhs(
                            t + C15 * h_step,
                            &stage(
                                &y,
                                h_step,
                                &[
                                    (A15_1, &k1),
                                    (A15_6, &k6),
                                    (A15_7, &k7),
                                    (A15_8, &k8),
                                    (A15_11, &k11),
                                    (A15_12, &k12),
                                    (A15_13, k13),
                                    (A15_14, &k14),
                                ],
                            ),
                        );
                        let k16 = sys.rhs(
                            t + C16 * h_step,
                            &stage(
                                &y,
                                h_step,
                                &[
                                    (A16_1, &k1),
                                    (A16_6, &k6),
                                    (A16_7, &k7),
                                    (A16_8, &k8),
                                    (A16_9, &k9),
                                    (A16_13, k13),
                                    (A16_14, &k14),
                                    (A16_15, &k15),
                                ],
                            ),
                        );
                        stats.rhs_evals += 3;
                        let ydiff = y1 - y;
                        let bspl = comb(&[(h_step, &k1), (-1.0, &ydiff)]);
                        let r4 = comb(&[(1.0, &ydiff), (-h_step, k13), (-1.0, &bspl)]);
                        let stages = [&k1, &k6, &k7, &k8, &k9, &k10, &k11, &k12, k13, &k14, &k15, &k16];
                        let dense_row = |d: [f64; 12]| {
                            let terms: [(f64, &SVector<T, N>); 12] =
                                std::array::from_fn(|i| (d[i] * h_step, stages[i]));
                            comb(&terms)
                        };
                        let r5 = dense_row(D4);
                        let r6 = dense_row(D5);
                        let r7 = dense_row(D6);
                        let r8 = dense_row(D7);
                        while next_out < outputs.len() && outputs[next_out] <= t1 {
                            let to = outputs[next_out];
                            if to >= t1 {
                                observe(next_out, to, &y1);
                            } else {
                                let th = ((to - t) / h_step).clamp(0.0, 1.0);
                                let th1 = 1.0 - th;
                                let yo = SVector::<T, N>::from_fn(|i, _| {
                                    let p = r4[i] + (r5[i] + (r6[i] + (r7[i] + r8[i] * th) * th1) * th) * th1;
                                    y[i] + (ydiff[i] + (bspl[i] + p * th) * th1) * th
                                });
                                observe(next_out, to, &yo);
                            }
                            next_out += 1;
                        }
                    }
                    let fac = if err == 0.0 { FAC_MAX } else { (SAFE * err.powf(-EXPO)).clamp(FAC_MIN, FAC_MAX) };
                    let fac = if last_rejected { fac.min(1.0) } else { fac };
                    let h_new = (h_step * fac).min(self.c.h_max);
                    y = y1;
                    t = t1;
                    last_rejected = false;
                    if last {
                        f_carry = k13;
                        // Keep the step the controller wanted, not the one cut to reach b.
                        h_prev = Some(if h_step < h { h } else { h_new });
                        break;
                    }
                    k1 = k13.expect("stage 13 is evaluated inside a segment");
                    h = h_new;
                } else {
                    stats.rejected += 1;
                    last_rejected = true;
                    h = h_step * (SAFE * err.powf(-EXPO)).clamp(FAC_MIN, 1.0);
                    if h < 1e-14 * t.abs().max(1.0) {
                        return Err(ModelError::Integration { t, reason: "step size underflow".into() });
                    }
                }
            }
        }
        observe_until(outputs, next_out, f64::INFINITY, &y, &mut observe);
        Ok((y, stats))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Dopri5;
    use num_dual::DualSVec64;

    /// Harmonic oscillator forced by a ramp that starts at t = 1.3 (a kink, like the engine
    /// fills): y'' = -y + max(0, t - 1.3).
    fn oscillator(t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(y[1], -y[0] + (t - 1.3).max(0.0))
    }

    /// y(0) = 1, y'(0) = 0: cos t, plus s - sin s with s = t - 1.3 once the ramp has started.
    fn exact(t: f64) -> SVector<f64, 2> {
        let s = (t - 1.3).max(0.0);
        SVector::<f64, 2>::new(t.cos() + s - s.sin(), -t.sin() + if t > 1.3 { 1.0 - s.cos() } else { 0.0 })
    }

    /// Damped pendulum under a torque ramped from 0 to 0.3 between t = 2 and t = 3 (two kinks).
    fn pendulum(t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        let torque = 0.3 * (t - 2.0).clamp(0.0, 1.0);
        SVector::<f64, 2>::new(y[1], -y[0].sin() - 0.1 * y[1] + torque)
    }

    /// Worst error at `outputs` and at the end, and the work, of a run on the oscillator.
    fn oscillator_run<I: Integrator>(integ: &I, t_end: f64, outputs: &[f64]) -> (f64, f64, Stats) {
        let y0 = SVector::<f64, 2>::new(1.0, 0.0);
        let mut dense_err: f64 = 0.0;
        let (y, stats) = integ
            .integrate(&oscillator, 0.0, &y0, t_end, &[1.3], outputs, |_, t, y| {
                dense_err = dense_err.max((y - exact(t)).amax());
            })
            .unwrap();
        ((y - exact(t_end)).amax(), dense_err, stats)
    }

    #[test]
    fn hits_analytic_solution_and_dense_output() {
        // Arbitrary times that fall inside steps, plus the start, the kink and the end exactly.
        let mut outs: Vec<f64> = (0..97).map(|k| 0.0173 + k as f64 * 0.0511).collect();
        outs.extend([0.0, 1.3, 5.0]);
        outs.sort_by(f64::total_cmp);
        let mut got = vec![None; outs.len()];
        let y0 = SVector::<f64, 2>::new(1.0, 0.0);
        let (y, stats) = Dop853::new(1e-12, 1e-12)
            .unwrap()
            .integrate(&oscillator, 0.0, &y0, 5.0, &[1.3], &outs, |k, t, y| {
                assert!(got[k].is_none(), "output {k} observed twice");
                assert_eq!(t, outs[k]);
                got[k] = Some(*y);
            })
            .unwrap();
        // At rtol = atol = 1e-12 the observed errors are ~4e-12 (dense) and ~1e-12 (end);
        // 1e-10 leaves a margin of 25 for other platforms' rounding.
        for (t, g) in outs.iter().zip(&got) {
            let e = (g.expect("every output time is observed") - exact(*t)).amax();
            assert!(e < 1e-10, "t = {t}: error {e:e}");
        }
        assert!((y - exact(5.0)).amax() < 1e-10);
        assert!(stats.rejected < stats.steps);
    }

    #[test]
    fn fixed_steps_converge_at_eighth_order() {
        // With a loose tolerance the controller always wants more than h_max, so the steps are
        // h_max (only the very first one, from the starting-step heuristic, is 0.5 when
        // h_max = 0.65); the segments [0, 1.3] and [1.3, 5.2] are multiples of every h used.
        // Global error ~ C h^8: halving h gives a ratio near 256 both at the end and at the
        // dense outputs (the 7th-order extension has a local error O(h^8), not accumulated).
        // Observed: end 1.6e-8, 6.4e-11, 2.3e-13 and dense 7.8e-8, 3.1e-10, 1.2e-12, i.e.
        // orders 8.00-8.09; accept [7.5, 8.6]. (At h = 0.08125 round-off, ~1e-14, takes over.)
        let outs: Vec<f64> = (0..200).map(|k| 0.0123 + k as f64 * 0.0259).collect();
        let run = |h: f64| {
            let integ = Dop853::new(0.5, 0.5).unwrap().with_max_step(h).unwrap();
            let (e_end, e_dense, stats) = oscillator_run(&integ, 5.2, &outs);
            let n = (5.2 / h).round() as usize;
            assert!(stats.rejected == 0 && (n..=n + 1).contains(&stats.steps), "h = {h}: {stats:?}");
            (e_end, e_dense)
        };
        let (e1, d1) = run(0.65);
        let (e2, d2) = run(0.325);
        let (e3, d3) = run(0.1625);
        for (a, b) in [(e1, e2), (e2, e3), (d1, d2), (d2, d3)] {
            let order = (a / b).log2();
            assert!((7.5..8.6).contains(&order), "observed order {order} ({a:e} -> {b:e})");
        }
        // The finest run is still ten times above round-off, so the orders are meaningful.
        assert!(e3 > 2e-14 && d3 > 2e-14, "{e3:e} {d3:e}");
    }

    #[test]
    fn adaptive_work_grows_like_tol_to_minus_one_eighth() {
        // Over 30 s (about 5 periods) at rtol = atol = 1e-6, 1e-8, 1e-10: the errors follow the
        // tolerance (observed ~8e-6, 1.1e-7, 1.1e-9 at the end), and each 100-fold tightening
        // multiplies the accepted steps by ~100^(1/8) = 1.78 (observed 30 -> 50 -> 86, ratios
        // 1.67 and 1.72), against ~100^(1/5) = 2.51 for Dopri5 (observed 2.48, 2.51).
        let outs: Vec<f64> = (0..300).map(|k| 0.0123 + k as f64 * 0.0997).collect();
        let tols = [1e-6, 1e-8, 1e-10];
        let runs853: Vec<_> =
            tols.iter().map(|&tol| oscillator_run(&Dop853::new(tol, tol).unwrap(), 30.0, &outs)).collect();
        let runs5: Vec<_> =
            tols.iter().map(|&tol| oscillator_run(&Dopri5::new(tol, tol).unwrap(), 30.0, &outs)).collect();
        for (tol, (e_end, e_dense, _)) in tols.iter().zip(&runs853) {
            // Observed error / tol (max over both components) is 8-11 at the end and 19-27 at
            // the dense outputs.
            assert!(*e_end < 50.0 * tol && *e_dense < 50.0 * tol, "tol {tol:e}: {e_end:e} {e_dense:e}");
        }
        for w in runs853.windows(2) {
            let (e_ratio, d_ratio) = (w[0].0 / w[1].0, w[0].1 / w[1].1);
            assert!(e_ratio > 20.0 && d_ratio > 20.0, "errors fall by {e_ratio}, {d_ratio} only");
        }
        for k in 0..2 {
            let r853 = runs853[k + 1].2.steps as f64 / runs853[k].2.steps as f64;
            let r5 = runs5[k + 1].2.steps as f64 / runs5[k].2.steps as f64;
            assert!((1.4..2.1).contains(&r853), "dop853 step ratio {r853}");
            assert!((2.2..2.8).contains(&r5), "dopri5 step ratio {r5}");
        }
        // The order seen through the work: dense error ~ steps^(-p), observed p = 8.7.
        let p = (runs853[0].1 / runs853[2].1).ln() / (runs853[2].2.steps as f64 / runs853[0].2.steps as f64).ln();
        assert!((6.5..10.0).contains(&p), "order from work {p}");
    }

    #[test]
    fn agrees_with_dopri5_at_tight_tolerances() {
        // Nonlinear, with two kinks; both methods at rtol = atol = 1e-12 have global errors of
        // order 1e-11 here (observed difference 7.6e-12), so 1e-9 is a loose but honest bound.
        let outs: Vec<f64> = (0..=40).map(|k| k as f64 * 0.25).collect();
        let y0 = SVector::<f64, 2>::new(1.0, 0.0);
        let mut a = vec![SVector::<f64, 2>::zeros(); outs.len()];
        let mut b = a.clone();
        let (ya, _) = Dop853::new(1e-12, 1e-12)
            .unwrap()
            .integrate(&pendulum, 0.0, &y0, 10.0, &[2.0, 3.0], &outs, |k, _, y| a[k] = *y)
            .unwrap();
        let (yb, _) = Dopri5::new(1e-12, 1e-12)
            .unwrap()
            .integrate(&pendulum, 0.0, &y0, 10.0, &[2.0, 3.0], &outs, |k, _, y| b[k] = *y)
            .unwrap();
        let worst = a.iter().zip(&b).map(|(p, q)| (p - q).amax()).fold((ya - yb).amax(), f64::max);
        assert!(worst < 1e-9, "Dop853 and Dopri5 differ by {worst:e}");
    }

    #[test]
    fn derivative_parts_are_integrated_and_controlled() {
        // y' = -k y with k a dual number seeded with dk/dk = 1: y = y0 exp(-k t) and
        // dy/dk = -t y0 exp(-k t). At rtol 1e-10, atol 1e-12 the observed worst error over both
        // parts is 7e-11; the bound is 1e-9.
        type D1 = DualSVec64<1>;
        let (k_re, y0_re) = (0.7, 2.0);
        let k = D1::from_re(k_re).derivative(0);
        let decay = move |_t: f64, y: &SVector<D1, 1>| SVector::<D1, 1>::new(-k * y[0]);
        let y0 = SVector::<D1, 1>::new(D1::from_re(y0_re));
        let outs: Vec<f64> = (0..=13).map(|i| i as f64 * 0.37).collect();
        let mut worst: f64 = 0.0;
        let integ = Dop853::new(1e-10, 1e-12).unwrap();
        let (y, stats) = integ
            .integrate(&decay, 0.0, &y0, 5.0, &[1.0, 2.5], &outs, |_, t, y| {
                let e = y0_re * (-k_re * t).exp();
                worst = worst.max((y[0].value() - e).abs()).max((y[0].part(0) + t * e).abs());
            })
            .unwrap();
        let e = y0_re * (-k_re * 5.0).exp();
        assert!(worst < 1e-9, "worst error {worst:e}");
        assert!((y[0].value() - e).abs() < 1e-9 && (y[0].part(0) + 5.0 * e).abs() < 1e-9);
        // The derivative part grows where the value decays, so controlling it costs steps: the
        // same run without the seed (all parts zero) takes fewer (observed 18 against 14).
        let k0 = D1::from_re(k_re);
        let plain = move |_t: f64, y: &SVector<D1, 1>| SVector::<D1, 1>::new(-k0 * y[0]);
        let (_, plain_stats) = integ.integrate(&plain, 0.0, &y0, 5.0, &[1.0, 2.5], &[], |_, _, _| {}).unwrap();
        assert!(stats.steps > plain_stats.steps, "{stats:?} vs {plain_stats:?}");
    }

    #[test]
    fn bad_arguments_are_errors() {
        let y0 = SVector::<f64, 2>::new(1.0, 0.0);
        let d = Dop853::new(1e-8, 1e-10).unwrap();
        assert!(d.integrate(&oscillator, 0.0, &y0, 1.0, &[], &[0.5, 0.2], |_, _, _| {}).is_err());
        assert!(d.integrate(&oscillator, 0.0, &y0, 1.0, &[], &[2.0], |_, _, _| {}).is_err());
        assert!(d.integrate(&oscillator, 0.0, &y0, 1.0, &[], &[-0.5], |_, _, _| {}).is_err());
        assert!(d.integrate(&oscillator, 1.0, &y0, 0.0, &[], &[], |_, _, _| {}).is_err());
        assert!(d.integrate(&oscillator, 0.0, &y0, f64::NAN, &[], &[], |_, _, _| {}).is_err());
        for (rtol, atol) in
            [(0.0, 1e-10), (1e-8, 0.0), (1.0, 1e-10), (1e-8, -1.0), (f64::NAN, 1e-10), (1e-8, f64::INFINITY)]
        {
            assert!(Dop853::new(rtol, atol).is_err(), "rtol {rtol}, atol {atol}");
        }
        assert!(d.with_max_step(0.0).is_err());
        assert!(d.with_max_step(-1.0).is_err());
        assert!(d.with_max_step(f64::NAN).is_err());
        // Too few steps allowed, and a solution that blows up, are errors, not NaNs.
        assert!(d.with_max_steps(3).integrate(&oscillator, 0.0, &y0, 50.0, &[], &[], |_, _, _| {}).is_err());
        let blow = |_t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(y[0] * y[0]);
        let y1 = SVector::<f64, 1>::new(1.0);
        assert!(d.with_max_steps(10_000).integrate(&blow, 0.0, &y1, 2.0, &[], &[], |_, _, _| {}).is_err());
        // An empty span is fine: the outputs at t0 are observed with the initial state.
        let mut seen = 0;
        let (y, stats) = d
            .integrate(&oscillator, 0.0, &y0, 0.0, &[], &[0.0], |_, _, y| {
                assert_eq!(*y, y0);
                seen += 1;
            })
            .unwrap();
        assert_eq!((y, stats.steps, seen), (y0, 0, 1));
    }
}
