//! Noiseless recovery: output error to 1e-8 relative, equation error to the
//! accuracy of its differentiator; both solver backends give the same estimates.
mod common;
use common::*;
use glider_model::QuadraticHydro;
use lsq_ident::{EquationError, FaerSvd, NalgebraSvd, ObservedData, OutputError, SavitzkyGolay, ThetaSource};

#[test]
fn output_error_recovers_the_truth_from_a_distant_start() {
    let p = problem();
    let (data, _) = clean(&p, &times(1.0));
    let start = twenty_percent_off();
    let id = OutputError::default().identify(&p.with_hydro(start), &data, &NalgebraSvd::new()).unwrap();
    assert!(id.iterations < 20, "{id:?}");
    assert_converged_to_the_truth(&id);
}

/// Converged, every coefficient within 1e-8 of max(|K|, 1) of the truth: the acceptance bound
/// (the data are simulated at rtol 1e-13 and the model at 1e-10).
fn assert_converged_to_the_truth(id: &lsq_ident::Identification) {
    assert!(id.converged, "{id:?}");
    for (x, k) in id.estimate.iter().zip(truth()) {
        assert!(scaled_error(*x, k) < 1e-8, "{x} vs {k}: {:e}", scaled_error(*x, k));
    }
}

/// The iterations are counted and capped, and none raises the cost: from a start 40-50 % off
/// (where a plain Gauss-Newton step raises it, so the damping must act), the cost after k
/// iterations (known noise, so the costs compare) never exceeds that after k - 1, and
/// `max_iterations = 0` returns the start's cost.
#[test]
fn iterations_are_capped_and_none_raises_the_cost() {
    let p = problem();
    let (data, _) = clean(&p, &times(1.0));
    let k = truth();
    let start = QuadraticHydro::from_six([1.0, k[1] * 0.5, k[2] * 1.5, k[3] * 0.6, -1.0, k[5] * 0.5]);
    let fit = |iterations: usize| {
        let method = OutputError {
            max_iterations: iterations,
            noise: lsq_ident::NoiseWeighting::Fixed(sensitivity::NoiseModel::default()),
            ..OutputError::default()
        };
        method.identify(&p.with_hydro(start), &data, &NalgebraSvd::new()).unwrap()
    };
    let none = fit(0);
    let mut last = f64::INFINITY;
    for n in 0..=4 {
        let id = fit(n);
        assert_eq!((id.iterations, id.converged), (n, false), "{n}: {id:?}");
        assert!(id.cost <= last, "iteration {n} raised the cost: {} after {last}", id.cost);
        last = id.cost;
    }
    assert_eq!(none.estimate[..6], start.six());
    // The cost reported without an iteration is the start's, at the full tolerance: by hand,
    // 0.5 sum (z - y)^2 / sigma^2 with y simulated at rtol 1e-13.
    let (y, _) = p.simulate(&start, &data.t, 1e-13, 1e-15).unwrap();
    let sigma = sensitivity::NoiseModel::default().sigma();
    let by_hand: f64 = 0.5
        * data
            .y
            .iter()
            .zip(&y)
            .map(|(z, y)| (0..3).map(|j| ((z[j] - y[j]) / sigma[j]).powi(2)).sum::<f64>())
            .sum::<f64>();
    assert!((none.cost / by_hand - 1.0).abs() < 1e-8, "{} vs {by_hand}", none.cost);
    // Once the damping has acted it is relaxed again: the fit converges to the truth.
    assert_converged_to_the_truth(&fit(50));
}

/// The cost test ends a fit at the first Gauss-Newton step that lowers the cost by less than
/// `cost_tol` of it: the costs after 0, 1, 2, ... iterations (noisy data, known noise, so
/// the costs compare; integration at rtol 1e-7, where the method has no looser phase; the
/// step test off) give for each tolerance the iteration the fit must stop at. From a start 5 %
/// off every step is a Gauss-Newton step (the costs fall by 0.35, 0.012, 1.7e-6, 7e-10 of
/// themselves: the fits stop after 2, 3, 3, 4 and 4 iterations). The cost is about 370 here,
/// so a test on the absolute change, or one scaled by the cost twice, stops elsewhere. (From
/// the usual 20 % start one step raises the cost, and the damped steps after it are exempt.)
#[test]
fn the_cost_test_stops_at_the_first_small_gauss_newton_step() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let noisy = clean.with_outputs(lsq_ident::add_noise(&clean.y, &sensitivity::NoiseModel::default(), 11));
    let start = p.with_hydro(off_by(0.05, 0.05));
    let fit = |max_iterations: usize, cost_tol: f64| {
        let method = OutputError {
            rtol: 1e-7,
            atol: 1e-9,
            max_iterations,
            step_tol: 0.0,
            cost_tol,
            noise: lsq_ident::NoiseWeighting::Fixed(sensitivity::NoiseModel::default()),
            ..OutputError::default()
        };
        method.identify(&start, &noisy, &NalgebraSvd::new()).unwrap()
    };
    let costs: Vec<f64> = (0..=8).map(|k| fit(k, 0.0).cost).collect();
    let falls: Vec<f64> = costs.windows(2).map(|c| (c[0] - c[1]) / c[0]).collect();
    for tol in [1e-1, 1e-2, 1e-3, 1e-6, 1e-9] {
        let stop = 1 + falls.iter().position(|f| *f < tol).expect("the costs settle within 8 iterations");
        let id = fit(50, tol);
        assert!(id.converged && id.iterations == stop, "cost_tol {tol}: {} iterations, expected {stop}", id.iterations);
        assert_eq!(id.cost, costs[stop], "cost_tol {tol}");
    }
}

/// A converged fit of noisy data is a fixed point: fitting again from its estimate moves it by
/// less than 1e-7 of max(|K|, 1). Convergence needs a last step below the step tolerance 1e-6,
/// and Gauss-Newton contracts by about 1e-2 per iteration on noisy data, so about 1e-8 is left
/// (1.5e-8 observed); declaring convergence one step early leaves 7e-7.
#[test]
fn a_converged_fit_is_a_fixed_point() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let noisy = clean.with_outputs(lsq_ident::add_noise(&clean.y, &sensitivity::NoiseModel::default(), 5));
    let start = twenty_percent_off();
    let first = OutputError::default().identify(&p.with_hydro(start), &noisy, &NalgebraSvd::new()).unwrap();
    assert!(first.converged, "{first:?}");
    let six: [f64; 6] = first.estimate[..6].try_into().unwrap();
    let again = OutputError::default()
        .identify(&p.with_hydro(QuadraticHydro::from_six(six)), &noisy, &NalgebraSvd::new())
        .unwrap();
    for j in 0..6 {
        let moved = scaled_error(again.estimate[j], first.estimate[j]);
        assert!(moved < 1e-7, "{j}: {} then {} ({moved:e})", first.estimate[j], again.estimate[j]);
    }
}

/// The initial state estimated with the coefficients, alone and in a joint fit of two
/// experiments (each with its own initial unknowns, named by experiment): from a wrong state
/// and coefficients, noiseless data give back the truth.
#[test]
fn output_error_estimates_the_initial_state_alone_and_jointly() {
    let p = problem();
    let (data, _) = clean(&p, &times(1.0));
    let k = truth();
    let mut guess = p.with_hydro(off_by(0.1, 0.2));
    let y0 = p.y0;
    guess.y0[2] += 0.05;
    guess.y0[3] = 0.002;
    guess.y0[4] *= 1.05;
    guess.y0[5] *= 0.9;
    let method = OutputError { initial: sensitivity::InitialState::Estimate, ..OutputError::default() };
    let state = [y0[3], y0[4], y0[5], y0[2]];
    let one = method.identify(&guess, &data, &NalgebraSvd::new()).unwrap();
    let joint = method
        .identify_observed(
            &[(guess.clone(), ObservedData::from(&data)), (guess.clone(), ObservedData::from(&data))],
            &NalgebraSvd::new(),
        )
        .unwrap();
    for (id, experiments) in [(&one, 1), (&joint, 2)] {
        assert!(id.converged, "{id:?}");
        assert_eq!(id.names.len(), 6 + 4 * experiments, "{:?}", id.names);
        let mut want: Vec<f64> = k.to_vec();
        for _ in 0..experiments {
            want.extend(state);
        }
        for (j, (x, w)) in id.estimate.iter().zip(&want).enumerate() {
            assert!(scaled_error(*x, *w) < 1e-7, "{}: {x} vs {w}", id.names[j]);
        }
    }
    assert_eq!(one.names[6..], ["omega2_0", "v1_0", "v3_0", "theta_0"]);
    assert_eq!(joint.names[6], "omega2_0[1]");
    assert_eq!(joint.names[13], "theta_0[2]");
}

/// A mass property estimated with coefficients: the pitch inertia from 20 % off, with K_D0
/// and K_M, comes back from noiseless data (the model must use the iterate's vehicle).
#[test]
fn output_error_estimates_a_mass_property() {
    use glider_model::Parameter;
    let p = problem();
    let (data, _) = clean(&p, &times(1.0));
    let mut guess = p.clone();
    let inertia = guess.vehicle.pitch_inertia;
    guess.vehicle.pitch_inertia *= 1.2;
    guess.hydro.k_d0 *= 0.9;
    guess.hydro.k_m *= 1.1;
    let method = OutputError {
        parameters: vec![Parameter::KD0, Parameter::KM, Parameter::PitchInertia],
        ..OutputError::default()
    };
    let id = method.identify(&guess, &data, &NalgebraSvd::new()).unwrap();
    assert!(id.converged, "{id:?}");
    for (x, w) in id.estimate.iter().zip([p.hydro.k_d0, p.hydro.k_m, inertia]) {
        assert!(scaled_error(*x, w) < 1e-8, "{x} vs {w}");
    }
}

/// A joint fit of two experiments does not depend on their order: the estimates, the
/// standard errors and the colored-residual correction (computed within each experiment,
/// never across the two) agree when the experiments are swapped.
#[test]
fn a_joint_fit_does_not_depend_on_the_order_of_its_experiments() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let noisy = |seed| {
        ObservedData::from(&clean.with_outputs(lsq_ident::add_noise(
            &clean.y,
            &sensitivity::NoiseModel::default(),
            seed,
        )))
    };
    let (a, b) = (noisy(5), noisy(6));
    let fit = |first: &ObservedData, second: &ObservedData| {
        OutputError::default()
            .identify_observed(&[(p.clone(), first.clone()), (p.clone(), second.clone())], &NalgebraSvd::new())
            .unwrap()
    };
    let (ab, ba) = (fit(&a, &b), fit(&b, &a));
    for j in 0..6 {
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-300);
        assert!(scaled_error(ab.estimate[j], ba.estimate[j]) < 1e-8, "{j}: {} vs {}", ab.estimate[j], ba.estimate[j]);
        assert!(rel(ab.std_error[j], ba.std_error[j]) < 1e-6, "{j}");
        assert!(
            rel(ab.std_error_corrected[j], ba.std_error_corrected[j]) < 1e-6,
            "{j}: {} vs {}",
            ab.std_error_corrected[j],
            ba.std_error_corrected[j]
        );
    }
}

/// Known noise given per output (`Sigma`) weighs as the report's fixed noise model with the
/// same standard deviations: the same estimates and standard errors.
#[test]
fn sigma_per_output_weighs_as_the_fixed_noise_model() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let noise = sensitivity::NoiseModel::default();
    let noisy = clean.with_outputs(lsq_ident::add_noise(&clean.y, &noise, 7));
    let fit = |w| OutputError { noise: w, ..OutputError::default() }.identify(&p, &noisy, &NalgebraSvd::new()).unwrap();
    let (fixed, sigma) =
        (fit(lsq_ident::NoiseWeighting::Fixed(noise)), fit(lsq_ident::NoiseWeighting::Sigma(noise.sigma().to_vec())));
    assert_eq!(fixed.noise_sd, noise.sigma().to_vec());
    assert_eq!((&fixed.estimate, &fixed.std_error), (&sigma.estimate, &sigma.std_error));
    assert_eq!(sigma.noise_sd, noise.sigma().to_vec());
}

#[test]
fn both_backends_give_the_same_output_error_estimates() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let noisy = clean.with_outputs(lsq_ident::add_noise(&clean.y, &sensitivity::NoiseModel::default(), 5));
    let a = OutputError::default().identify(&p, &noisy, &NalgebraSvd::new()).unwrap();
    let b = OutputError::default().identify(&p, &noisy, &FaerSvd::new()).unwrap();
    for j in 0..6 {
        // The two backends' solves agree to ~1e-12, so both take the same steps and stop at the
        // same iteration: the estimates agree far inside 1e-8 of max(|K|, 1).
        assert!(scaled_error(a.estimate[j], b.estimate[j]) < 1e-8, "{j}: {} vs {}", a.estimate[j], b.estimate[j]);
        assert!((a.std_error[j] / b.std_error[j] - 1.0).abs() < 1e-8);
    }
    let (ea, eb) = (
        EquationError::default().identify(&p, &noisy, &NalgebraSvd::new()).unwrap(),
        EquationError::default().identify(&p, &noisy, &FaerSvd::new()).unwrap(),
    );
    for j in 0..6 {
        // One linear solve each: the backends agree to 1e-10 (their own test tolerance).
        assert!(scaled_error(ea.estimate[j], eb.estimate[j]) < 1e-10);
        assert!((ea.std_error_corrected[j] / eb.std_error_corrected[j] - 1.0).abs() < 1e-10);
    }
}

/// Equation error with the exact accelerations of the model at the true states: only the
/// inverse dynamics and the linear regressions remain, exact up to rounding.
#[test]
fn equation_error_is_exact_with_exact_derivatives() {
    let p = problem();
    let (data, theta) = clean(&p, &times(1.0));
    let glider =
        glider_model::TwinEngineGlider { vehicle: p.vehicle, engines: p.engines, hydro: QuadraticHydro::report() };
    let fills = p.fills().unwrap();
    let accel: Vec<[f64; 3]> = (0..data.len())
        .map(|k| {
            let [om, v1, v3] = data.y[k];
            let y = nalgebra::SVector::<f64, 6>::from([0.0, 0.0, theta[k], om, v1, v3]);
            let f = glider.rhs(&y, fills.fills(data.t[k]));
            [f[3], f[4], f[5]]
        })
        .collect();
    let id = EquationError::default().identify_with_accelerations(&p, &data, &theta, &accel, &FaerSvd::new()).unwrap();
    for (x, k) in id.estimate.iter().zip(truth()) {
        // Rounding of O(10) forces through 2-column regressions with condition ~1e3.
        assert!(scaled_error(*x, k) < 1e-9, "{x} vs {k}");
    }
}

fn max_error(dt: f64, theta: ThetaSource) -> f64 {
    let p = problem();
    let (mut data, th) = clean(&p, &times(dt));
    data.theta = Some(th);
    let ee = EquationError { differentiator: SavitzkyGolay::default(), theta, ..Default::default() };
    let id = ee.identify(&p, &data, &FaerSvd::new()).unwrap();
    id.estimate.iter().zip(truth()).map(|(x, k)| scaled_error(*x, k)).fold(0.0, f64::max)
}

/// On noiseless data the equation-error estimates are off by what the differentiator gets
/// wrong, and that shrinks with the sample interval: the default cubic 11-point fit is
/// fourth-order accurate on smooth stretches, but the fill rates jump at the schedule's kinks
/// (the accelerations have corners there), which limits the whole to about second order. So
/// with the measured theta, halving the interval must at least halve the error; with the
/// integrated theta the trapezoid rule's own error adds to it, and the error must still
/// decrease. At the 0.1-s rate of `glider simulate` the scaled error is below 1e-4 either way.
#[test]
fn equation_error_recovers_the_truth_to_the_accuracy_of_the_differentiator() {
    let e: Vec<f64> = [1.0, 0.5, 0.25].into_iter().map(|dt| max_error(dt, ThetaSource::Measured)).collect();
    assert!(e[1] < 0.5 * e[0] && e[2] < 0.5 * e[1], "measured theta: {e:?}");
    let e: Vec<f64> = [1.0, 0.5, 0.25].into_iter().map(|dt| max_error(dt, ThetaSource::Integrated)).collect();
    assert!(e[1] < e[0] && e[2] < e[1], "integrated theta: {e:?}");
    for theta in [ThetaSource::Measured, ThetaSource::Integrated] {
        assert!(max_error(0.1, theta) < 1e-4, "{theta:?}");
    }
}

#[test]
fn output_error_started_from_the_equation_error_estimate_recovers_the_truth() {
    let p = problem();
    let (data, _) = clean(&p, &times(1.0));
    let ee = EquationError::default().identify(&p, &data, &FaerSvd::new()).unwrap();
    let start = p.with_hydro(ee.hydro(&p.hydro));
    let id = OutputError::default().identify(&start, &data, &FaerSvd::new()).unwrap();
    assert!(id.converged);
    for (x, k) in id.estimate.iter().zip(truth()) {
        assert!(scaled_error(*x, k) < 1e-8, "{x} vs {k}");
    }
}
