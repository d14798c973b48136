//! Runnable examples of the NeuSOGA crates live in `examples/examples/`; this library only
//! compiles and tests the code of the workspace README (below) so that it stays true.
#![doc = include_str!("../../README.md")]
