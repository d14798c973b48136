//! Placeholder until the crates land.
fn main() {}
