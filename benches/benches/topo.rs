//! topo benchmarks (being built).
fn main() {}
