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
