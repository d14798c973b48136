//! Runnable examples of the NeuSOGA crates live in `examples/`; this library is empty.
