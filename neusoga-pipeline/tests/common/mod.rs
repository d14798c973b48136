//! Helpers shared by the integration tests that read the real data in `../shared/data`.

use std::path::PathBuf;

/// The shared data folder: `$NEUSOGA_DATA`, else `../shared/data` beside the repository.
/// `None`, with the reason printed, when it is absent (the tests that need it then skip).
pub(crate) fn data_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("NEUSOGA_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/data"))
        });
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipping: data folder {} not found (set NEUSOGA_DATA)",
            dir.display()
        );
        None
    }
}
