//! Every publishable crate carries what crates.io requires and what a user of a single crate
//! needs: a description, a README, the licence text, and keywords and categories that the
//! registry accepts (at most five keywords of at most 20 ASCII characters, each starting with
//! a letter; categories from the registry's list). `cargo package` in CI builds the archives;
//! this test checks the rules `cargo package` leaves to the registry.
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ sits in the workspace root").to_path_buf()
}

fn read_toml(path: &Path) -> toml::Table {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.parse().unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The workspace members, as the root manifest lists them.
fn members() -> Vec<PathBuf> {
    let manifest = read_toml(&root().join("Cargo.toml"));
    manifest["workspace"]["members"]
        .as_array()
        .expect("workspace.members is an array")
        .iter()
        .map(|m| root().join(m.as_str().expect("member paths are strings")))
        .collect()
}

/// A package field, or the workspace's value when the package inherits it (`field.workspace = true`).
fn field(package: &toml::Table, name: &str) -> Option<toml::Value> {
    let value = package.get(name)?;
    match value.get("workspace").and_then(toml::Value::as_bool) {
        Some(true) => read_toml(&root().join("Cargo.toml"))["workspace"]["package"].get(name).cloned(),
        _ => Some(value.clone()),
    }
}

fn strings(value: Option<toml::Value>) -> Vec<String> {
    value
        .and_then(|v| v.as_array().cloned())
        .unwrap_or_default()
        .iter()
        .map(|s| s.as_str().expect("a string").to_string())
        .collect()
}

/// crates.io's category slugs that these crates may use (a subset of the registry's list).
const CATEGORIES: [&str; 6] =
    ["science", "simulation", "mathematics", "command-line-utilities", "parser-implementations", "encoding"];

#[test]
fn every_publishable_crate_meets_the_registry_rules() {
    let licence = std::fs::read_to_string(root().join("LICENSE")).expect("LICENSE at the root");
    let mut checked = 0;
    for dir in members() {
        let manifest = read_toml(&dir.join("Cargo.toml"));
        let package = manifest["package"].as_table().expect("[package]");
        let name = package["name"].as_str().expect("package.name");
        if package.get("publish").and_then(toml::Value::as_bool) == Some(false) {
            continue;
        }
        checked += 1;
        let description = field(package, "description").and_then(|d| d.as_str().map(str::to_string));
        assert!(description.is_some_and(|d| !d.trim().is_empty()), "{name}: no description");
        let readme = field(package, "readme").and_then(|r| r.as_str().map(str::to_string));
        let readme = readme.unwrap_or_else(|| panic!("{name}: no readme"));
        assert!(dir.join(&readme).is_file(), "{name}: readme {readme} missing");
        assert_eq!(
            field(package, "license").and_then(|l| l.as_str().map(str::to_string)).as_deref(),
            Some("MIT"),
            "{name}: licence"
        );
        let own =
            std::fs::read_to_string(dir.join("LICENSE")).unwrap_or_else(|_| panic!("{name}: no LICENSE in the crate"));
        assert_eq!(own, licence, "{name}: LICENSE differs from the workspace's");
        let keywords = strings(field(package, "keywords"));
        assert!(keywords.len() <= 5, "{name}: {} keywords, crates.io takes at most 5", keywords.len());
        for k in &keywords {
            assert!(k.len() <= 20, "{name}: keyword {k:?} has {} characters, crates.io takes at most 20", k.len());
            assert!(k.starts_with(|c: char| c.is_ascii_alphabetic()), "{name}: keyword {k:?} must start with a letter");
            assert!(
                k.chars().all(|c| c.is_ascii_alphanumeric() || "-_+".contains(c)),
                "{name}: keyword {k:?} has a character crates.io rejects"
            );
        }
        for c in strings(field(package, "categories")) {
            assert!(CATEGORIES.contains(&c.as_str()), "{name}: category {c:?} is not one of {CATEGORIES:?}");
        }
    }
    assert!(checked >= 7, "only {checked} publishable crates found");
}
