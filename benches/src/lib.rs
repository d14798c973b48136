//! Criterion benchmarks of the NeuSOGA crates live in `benches/`; this library is empty.
