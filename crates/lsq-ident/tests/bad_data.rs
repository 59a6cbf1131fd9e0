//! Malformed or inconsistent measurement files are errors naming the file and the line.
mod common;
use common::*;
use lsq_ident::{EquationError, FaerSvd, Measurements, OutputError};

fn err(text: &str) -> String {
    Measurements::from_csv_str(text, "meas.csv").unwrap_err().to_string()
}

#[test]
fn malformed_files_name_the_line() {
    let ok = "t,omega2,v1,v3\n0,0,0.4,0.01\n1,0.001,0.4,0.01\n2,0.002,0.4,0.01\n";
    assert!(Measurements::from_csv_str(ok, "meas.csv").is_ok());
    let cases = [
        ("t,omega2,v3\n1,0,0\n", "line 1", "`v1`"),
        ("t,omega2,v1,v3\n1,0,0.4,0\n0.5,0,0.4,0\n", "line 3", "does not increase"),
        ("t,omega2,v1,v3\n1,0,0.4,0\n2,0,0.4,0\n2,0,0.4,0\n", "line 4", "does not increase"),
        ("t,omega2,v1,v3\n1,0,0.4,0\n2,NaN,0.4,0\n", "line 3", "omega2"),
        ("t,omega2,v1,v3\n1,0,0.4,inf\n", "line 2", "v3"),
        ("t,omega2,v1,v3\n1,0,0.4,\n", "line 2", "v3"),
        ("t,omega2,v1,v3\n-0.5,0,0.4,0\n", "line 2", "before the start"),
        ("t,omega2,v1,v3,theta\n1,0,0.4,0,x\n", "line 2", "theta"),
    ];
    for (text, line, what) in cases {
        let e = err(text);
        assert!(e.contains("meas.csv") && e.contains(line) && e.contains(what), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}

#[test]
fn samples_after_the_end_of_the_schedule_name_the_line() {
    let p = problem();
    let (clean, _) = clean(&p, &times(1.0));
    let mut text = String::from("t,omega2,v1,v3\n");
    for (t, y) in clean.t.iter().zip(&clean.y) {
        text.push_str(&format!("{t},{},{},{}\n", y[0], y[1], y[2]));
    }
    text.push_str(&format!("251,{},{},{}\n", clean.y[0][0], clean.y[0][1], clean.y[0][2]));
    let data = Measurements::from_csv_str(&text, "meas.csv").unwrap();
    // 250 samples on lines 2..=251, the extra one on line 252.
    for e in [
        EquationError::default().identify(&p, &data, &FaerSvd::new()).unwrap_err().to_string(),
        OutputError::default().identify(&p, &data, &FaerSvd::new()).unwrap_err().to_string(),
    ] {
        assert!(e.contains("meas.csv: line 252") && e.contains("after the end"), "{e}");
    }
}

/// Fits that cannot work are errors naming the field (no experiment, experiments measuring
/// different outputs, the report's fixed noise for other outputs, too few samples), and their
/// limits work: one depth sample determines one coefficient (from the truth the fit stays
/// there), and fixed noise fits the report's outputs.
#[test]
fn fits_that_cannot_work_name_the_field() {
    use glider_model::integrate::Dop853;
    use glider_model::{OutputSet, Parameter, QuadraticHydro};
    use lsq_ident::{NoiseWeighting, ObservedData};
    use sensitivity::{Experiment, NoiseModel, Sensors};
    let p = problem();
    let observed = |outputs: &str, t: Vec<f64>| {
        let outputs: OutputSet = outputs.parse().unwrap();
        let sigma = vec![0.02; outputs.outputs().len()];
        let exp = Experiment::new(p.vehicle, QuadraticHydro::report(), p.engines)
            .with_sensors(Sensors::new(outputs.clone(), &sigma).unwrap())
            .unwrap()
            .with_integrator(Dop853::new(1e-13, 1e-15).unwrap());
        let hist = exp.history(&p.schedule, &p.y0, p.fills0, p.t_end, &t).unwrap();
        ObservedData::new(outputs, t, hist.into_iter().map(|h| h.outputs).collect()).unwrap()
    };
    let method = |parameters: Vec<Parameter>, noise: NoiseWeighting| OutputError {
        parameters,
        noise,
        depth0_known: true,
        ..OutputError::default()
    };
    let solver = FaerSvd::new();
    let sigma = NoiseWeighting::Sigma(vec![0.02]);
    let one = [(p.clone(), observed("depth", vec![200.0]))];
    let fit = method(vec![Parameter::KD0], sigma.clone()).identify_observed(&one, &solver).unwrap();
    assert!((fit.estimate[0] - 2.15).abs() < 1e-9, "{:?}", fit.estimate);
    let e = method(vec![Parameter::KD0, Parameter::KD], sigma.clone())
        .identify_observed(&one, &solver)
        .unwrap_err()
        .to_string();
    assert!(e.contains("samples") && e.contains("2 unknowns need at least 2 samples of 1 outputs"), "{e}");
    let e = method(vec![Parameter::KD0], NoiseWeighting::Fixed(NoiseModel::default()))
        .identify_observed(&one, &solver)
        .unwrap_err()
        .to_string();
    assert!(e.contains("noise") && e.contains("give one standard deviation per output"), "{e}");
    let e = method(vec![Parameter::KD0], sigma.clone()).identify_observed(&[], &solver).unwrap_err().to_string();
    assert!(e.contains("experiments") && e.contains("at least one"), "{e}");
    let two = [one[0].clone(), (p.clone(), observed("depth,theta", vec![100.0, 200.0]))];
    let e = method(vec![Parameter::KD0], sigma).identify_observed(&two, &solver).unwrap_err().to_string();
    assert!(e.contains("outputs") && e.contains("the same outputs"), "{e}");
    let (report, _) = clean(&p, &[100.0, 200.0]);
    let fit = method(vec![Parameter::KD0], NoiseWeighting::Fixed(NoiseModel::default()))
        .identify(&p, &report, &solver)
        .unwrap();
    assert!((fit.estimate[0] - 2.15).abs() < 1e-9, "{:?}", fit.estimate);
}
