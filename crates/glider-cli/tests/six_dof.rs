//! End-to-end tests of `glider simulate --model six-dof`.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn glider(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glider")).args(args).output().expect("run glider")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glider-cli-six-dof-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (header, rows)
}

/// The six-dof CSV is the planar one plus six columns; with no lateral input its planar
/// columns equal the planar run's to 1e-6 (both adaptive at rtol 1e-10) and the lateral
/// columns are exactly zero.
#[test]
fn six_dof_csv_extends_the_planar_one() {
    let params = root().join("params/report-glider.toml").display().to_string();
    let sched = root().join("examples/pulses.csv").display().to_string();
    let (p, s) = (tmp("planar.csv"), tmp("six.csv"));
    let common = [
        "simulate",
        "--params",
        &params,
        "--schedule",
        &sched,
        "--duration",
        "250",
        "--rtol",
        "1e-10",
        "--atol",
        "1e-12",
    ];
    let out = glider(&[&common[..], &["--out", p.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = glider(&[&common[..], &["--model", "six-dof", "--out", s.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (hp, rp) = read_csv(&p);
    let (hs, rs) = read_csv(&s);
    assert_eq!(hp.join(","), "t,x,z,theta,omega2,v1,v3,alpha,speed,fore_fill,aft_fill");
    assert_eq!(hs.join(","), format!("{},y,phi,psi,v2,omega1,omega3", hp.join(",")));
    assert_eq!(rp.len(), rs.len());
    for (a, b) in rp.iter().zip(&rs) {
        for i in 0..11 {
            assert!((a[i] - b[i]).abs() < 1e-6, "column {}: {} vs {}", hp[i], a[i], b[i]);
        }
        for v in &b[11..] {
            assert_eq!(*v, 0.0);
        }
    }
}

/// A lateral offset makes the glider roll and turn; the JSON has the lateral final state and
/// the SVG is written; planar runs refuse the six-dof flags with one line.
#[test]
fn lateral_offset_turns_and_writes_a_figure() {
    let (c, f) = (tmp("turn.csv"), tmp("turn.svg"));
    let out = glider(&[
        "simulate",
        "--model",
        "six-dof",
        "--rp2",
        "0.02",
        "--heading-deg",
        "90",
        "--duration",
        "300",
        "--out",
        c.to_str().unwrap(),
        "--svg",
        f.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let fin = &v["final"];
    assert!(fin["phi"].as_f64().unwrap() > 0.1, "{v}");
    // Heading started at 90 deg and the nose-down glide turns to port (psi decreases).
    assert!(fin["psi"].as_f64().unwrap() < 90f64.to_radians() - 0.1, "{v}");
    let svg = std::fs::read_to_string(&f).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("<polyline") && svg.contains("[m]"));
    let out = glider(&["simulate", "--duration", "10", "--rp2", "0.01"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("--rp2") && err.contains("six-dof"), "{err}");
}
