//! observe benchmarks (being built).
fn main() {}
