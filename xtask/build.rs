//! Empty: the crate's build dependencies only align features of the host build with the
//! workspace's test build (see Cargo.toml).
fn main() {}
