//! Helpers shared by the tests that run the `neusoga` binary.

use std::process::{Command, Output};

/// Runs the `neusoga` binary built for the tests with `args`.
pub(crate) fn neusoga(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_neusoga"))
        .args(args)
        .output()
        .expect("run neusoga")
}

/// A run's stderr as text.
pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
