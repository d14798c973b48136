//! NeuSOGA pipeline: observations (layer O), the O→T→G→S composition and the `neusoga` CLI.
//!
//! (Being built: the observation layer lives in [`observe`].)

pub mod observe;
