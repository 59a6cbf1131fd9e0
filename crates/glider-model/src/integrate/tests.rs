//! Integrator tests against analytic solutions and each other.
use super::*;
use approx::assert_relative_eq;
use nalgebra::SVector;

/// Harmonic oscillator forced by a ramp that starts at t = 1.3 (a kink, like the engine
/// fills): y'' = -y + max(0, t - 1.3).
fn oscillator(t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
    SVector::<f64, 2>::new(y[1], -y[0] + (t - 1.3).max(0.0))
}

/// y(0) = 1, y'(0) = 0: cos t, plus s - sin s with s = t - 1.3 once the ramp has started.
fn exact(t: f64) -> f64 {
    let s = (t - 1.3).max(0.0);
    t.cos() + s - s.sin()
}

#[test]
fn dopri5_hits_analytic_solution_and_dense_output() {
    let outs: Vec<f64> = (0..=100).map(|k| k as f64 * 0.05).collect();
    let mut got = vec![0.0; outs.len()];
    let y0 = SVector::<f64, 2>::new(1.0, 0.0);
    let (_, stats) = Dopri5::new(1e-10, 1e-12)
        .unwrap()
        .integrate(&oscillator, 0.0, &y0, 5.0, &[1.3], &outs, |k, _, y| got[k] = y[0])
        .unwrap();
    for (t, g) in outs.iter().zip(&got) {
        assert_relative_eq!(*g, exact(*t), epsilon = 1e-8);
    }
    assert!(stats.rejected < stats.steps);
}

#[test]
fn rk4_converges_at_fourth_order() {
    let y0 = SVector::<f64, 2>::new(1.0, 0.0);
    let err = |h: f64| {
        let (y, _) = Rk4::new(h).unwrap().integrate(&oscillator, 0.0, &y0, 5.0, &[1.3], &[], |_, _, _| {}).unwrap();
        (y[0] - exact(5.0)).abs()
    };
    let (e1, e2) = (err(0.1), err(0.05));
    let order = (e1 / e2).log2();
    assert!((3.8..4.2).contains(&order), "observed order {order}");
}

#[test]
fn bad_output_times_are_errors() {
    let y0 = SVector::<f64, 2>::new(1.0, 0.0);
    let d = Dopri5::new(1e-8, 1e-10).unwrap();
    assert!(d.integrate(&oscillator, 0.0, &y0, 1.0, &[], &[0.5, 0.2], |_, _, _| {}).is_err());
    assert!(d.integrate(&oscillator, 0.0, &y0, 1.0, &[], &[2.0], |_, _, _| {}).is_err());
    assert!(Dopri5::new(0.0, 1e-10).is_err());
    assert!(Rk4::new(-1.0).is_err());
}

#[test]
fn divergence_is_an_error_not_a_nan() {
    let blow = |_t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(y[0] * y[0]);
    let y0 = SVector::<f64, 1>::new(1.0);
    let e = Dopri5::new(1e-8, 1e-10).unwrap().with_max_steps(10_000).integrate(
        &blow,
        0.0,
        &y0,
        2.0,
        &[],
        &[],
        |_, _, _| {},
    );
    assert!(e.is_err());
}

/// RK4 keeps the adaptive integrators' step budget: `simulate --integrator rk4 --dt 1e-12`
/// over 250 s (2.5e14 steps) is refused before the first step, naming the step and the limit;
/// the budget itself is allowed.
#[test]
fn rk4_refuses_more_steps_than_the_budget() {
    let y0 = SVector::<f64, 2>::new(1.0, 0.0);
    let start = std::time::Instant::now();
    let e = Rk4::new(1e-12).unwrap().integrate(&oscillator, 0.0, &y0, 250.0, &[1.3], &[], |_, _, _| {}).unwrap_err();
    assert!(start.elapsed().as_secs_f64() < 1.0);
    let text = e.to_string();
    assert!(text.starts_with("dt = ") && text.contains("2.5e14 steps") && text.contains("1000000"), "{text}");
    let (_, stats) = Rk4::new(1e-6).unwrap().integrate(&oscillator, 0.0, &y0, 1.0, &[], &[], |_, _, _| {}).unwrap();
    assert_eq!(stats.steps, MAX_STEPS);
    assert!(Rk4::new(1e-6).unwrap().integrate(&oscillator, 0.0, &y0, 1.0 + 2e-6, &[], &[], |_, _, _| {}).is_err());
}

/// Tolerances below what a double resolves are refused by name (`--atol 1e-200` gave
/// "state became non-finite at t = NaN").
#[test]
fn tolerances_below_the_rounding_are_refused() {
    let e = Dop853::new(1e-8, 1e-200).unwrap_err().to_string();
    assert!(e.starts_with("atol = 1e-200: tolerance must be at least 1e-30"), "{e}");
    let e = Dopri5::new(1e-300, 1e-9).unwrap_err().to_string();
    assert!(e.starts_with("rtol = 1e-300: tolerance must be at least 1e-14"), "{e}");
    assert!(Dop853::new(MIN_RTOL, MIN_ATOL).is_ok());
}
