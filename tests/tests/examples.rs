//! The shipped example files stay what their comments say they are.
use dp_optimizer::DesignConfig;
use std::path::Path;

#[test]
fn the_example_design_toml_lists_the_defaults() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/design.toml");
    let mut read = DesignConfig::from_path(&path).expect("examples/design.toml parses");
    read.source = String::new();
    assert_eq!(read, DesignConfig::default(), "examples/design.toml must hold the built-in defaults");
    let text = std::fs::read_to_string(&path).unwrap();
    for key in ["min_depth_m", "max_depth_m", "max_duration_s"] {
        assert!(text.contains(&format!("# {key} = ")), "{key} (optional, no default) is shown commented out");
    }
}

#[test]
fn the_guess_file_is_the_report_glider_with_other_coefficients() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let guess = glider_model::VehicleFile::from_path(&dir.join("examples/guess-glider.toml")).unwrap();
    let truth = glider_model::VehicleFile::from_path(&dir.join("params/report-glider.toml")).unwrap();
    assert_eq!(guess.vehicle, truth.vehicle);
    assert_eq!(guess.ballast, truth.ballast);
    let (g, t) = (guess.hydrodynamics.six(), truth.hydrodynamics.six());
    assert_eq!(g, [t[0], 110.0, 2.6, 35.0, t[4], -80.0]);
}
