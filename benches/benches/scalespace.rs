//! scalespace benchmarks (being built).
fn main() {}
