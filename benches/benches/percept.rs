//! percept benchmarks (being built).
fn main() {}
