//! Observations, the Pipeline and the neusoga CLI. Will compose the stage crates; not built yet.
