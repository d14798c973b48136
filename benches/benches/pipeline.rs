//! pipeline benchmarks (being built).
fn main() {}
