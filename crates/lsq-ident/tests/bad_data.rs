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
