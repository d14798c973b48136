//! areaspline benchmarks (being built).
fn main() {}
