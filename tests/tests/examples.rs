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
