//! A run's output folder, published whole: the files are written into a staging folder beside
//! the destination, which replaces the destination in one step once every file is complete.
//!
//! - **Whole or not at all.** [`OutputDir::begin`] creates `.NAME.neusoga-PID-N.tmp` next to
//!   `NAME`; [`OutputDir::publish`] syncs it and renames it over `NAME` (a previous `NAME` is
//!   moved aside first and removed after). A failed, interrupted or killed run leaves `NAME` as it
//!   was; the folder afterwards holds exactly one run's files, never a mix.
//! - **Only our folders are replaced.** A destination that exists must be empty or hold the
//!   marker file [`MARKER`] that every published folder holds; any other folder is refused
//!   ([`ArtifactError::NotOutputFolder`]), so `--out .` never replaces a folder of one's own files.
//! - **One writer.** An advisory lock on `.NAME.neusoga.lock` (released by the system when the
//!   process ends, however it ends) serialises runs into one destination; a second run while one
//!   writes is refused ([`ArtifactError::Busy`]).
//! - **Nothing left behind.** Staging folders are removed when a run fails, on SIGINT, SIGTERM
//!   and SIGHUP ([`remove_staged`], installed by the `neusoga` binary), and — for a run killed
//!   outright — by the next run into the same destination, which holds the lock.

use std::fs::{self, File};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use crate::artifacts::ArtifactError;

/// The file every published output folder holds (one line naming the writer).
pub const MARKER: &str = ".neusoga-output";

/// Staging folders and temporary files of this process not yet published or removed.
static STAGED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Registers a path that [`remove_staged`] removes.
pub(crate) fn stage(path: &Path) {
    if let Ok(mut v) = STAGED.lock() {
        v.push(path.to_path_buf());
    }
}

/// Forgets a staged path (published, or removed by its owner).
pub(crate) fn unstage(path: &Path) {
    if let Ok(mut v) = STAGED.lock() {
        v.retain(|p| p != path);
    }
}

/// Removes every staging folder and temporary file of this process (for a signal handler:
/// the process exits right after).
pub fn remove_staged() {
    let paths = match STAGED.lock() {
        Ok(mut v) => std::mem::take(&mut *v),
        Err(_) => return,
    };
    for p in paths {
        let _ = if p.is_dir() {
            fs::remove_dir_all(&p)
        } else {
            fs::remove_file(&p)
        };
    }
}

/// An output folder being written; see the module documentation.
#[derive(Debug)]
pub struct OutputDir {
    dest: PathBuf,
    staging: PathBuf,
    _lock: File,
}

fn io_err(path: &Path, source: std::io::Error) -> ArtifactError {
    ArtifactError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// `dest` as an absolute path whose last component is a name (`.` and `..` resolved through
/// the existing parent).
fn resolve(dest: &Path) -> Result<(PathBuf, String), ArtifactError> {
    let abs = std::path::absolute(dest).map_err(|e| io_err(dest, e))?;
    let abs = match fs::canonicalize(&abs) {
        Ok(p) => p,
        Err(_) => abs,
    };
    let name = abs
        .file_name()
        .and_then(|n| n.to_str())
        .filter(|n| *n != "." && *n != "..")
        .map(str::to_string)
        .ok_or_else(|| ArtifactError::NotOutputFolder {
            path: dest.to_path_buf(),
            reason: "it names no folder (give the output folder's name)".into(),
        })?;
    Ok((abs, name))
}

/// Refuses a destination that exists and is not empty, a file, or not one of ours.
fn check_replaceable(dest: &Path) -> Result<(), ArtifactError> {
    let meta = match fs::symlink_metadata(dest) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(io_err(dest, e)),
    };
    let refuse = |reason: &str| ArtifactError::NotOutputFolder {
        path: dest.to_path_buf(),
        reason: reason.into(),
    };
    if !meta.is_dir() {
        return Err(refuse("it exists and is not a folder"));
    }
    if dest.join(MARKER).is_file() {
        return Ok(());
    }
    let mut entries = fs::read_dir(dest).map_err(|e| io_err(dest, e))?;
    if entries.next().is_some() {
        return Err(refuse(&format!(
            "it holds files that no neusoga run wrote (no {MARKER}); choose a new or empty folder"
        )));
    }
    Ok(())
}

/// Removes what runs killed outright left beside `name` in `parent` (the caller holds the lock).
fn remove_stale(parent: &Path, name: &str) {
    let prefix = format!(".{name}.neusoga-");
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let file = e.file_name();
        let Some(f) = file.to_str() else {
            continue;
        };
        if f.starts_with(&prefix) && (f.ends_with(".tmp") || f.ends_with(".old")) {
            let _ = fs::remove_dir_all(e.path());
        }
    }
}

/// Takes the lock of `name` in `parent`.
fn lock(parent: &Path, name: &str, dest: &Path) -> Result<File, ArtifactError> {
    let path = parent.join(format!(".{name}.neusoga.lock"));
    let file = fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| io_err(&path, e))?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(fs::TryLockError::WouldBlock) => Err(ArtifactError::Busy {
            path: dest.to_path_buf(),
        }),
        Err(fs::TryLockError::Error(e)) => Err(io_err(&path, e)),
    }
}

/// A fresh staging folder beside `name` (the umask's usual mode).
fn staging_dir(parent: &Path, name: &str) -> Result<PathBuf, ArtifactError> {
    static SEQ: AtomicU64 = AtomicU64::new(0);
    loop {
        let n = SEQ.fetch_add(1, Ordering::Relaxed);
        let path = parent.join(format!(".{name}.neusoga-{}-{n}.tmp", std::process::id()));
        match fs::create_dir(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(io_err(&path, e)),
        }
    }
}

impl OutputDir {
    /// Starts writing the output folder `dest`: checks that it may be replaced, takes its lock,
    /// removes what killed runs left, and creates the staging folder (with the marker).
    pub fn begin(dest: &Path) -> Result<OutputDir, ArtifactError> {
        let (abs, name) = resolve(dest)?;
        let parent = abs.parent().unwrap_or(Path::new("/")).to_path_buf();
        fs::create_dir_all(&parent).map_err(|e| io_err(&parent, e))?;
        let lock = lock(&parent, &name, dest)?;
        check_replaceable(&abs)?;
        remove_stale(&parent, &name);
        let staging = staging_dir(&parent, &name)?;
        stage(&staging);
        let out = OutputDir {
            dest: abs,
            staging,
            _lock: lock,
        };
        let marker = format!("written by neusoga {}\n", env!("CARGO_PKG_VERSION"));
        fs::write(out.staging.join(MARKER), marker)
            .map_err(|e| io_err(&out.staging.join(MARKER), e))?;
        Ok(out)
    }

    /// Where the run writes its files now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Syncs the staging folder and puts it in the destination's place.
    pub fn publish(self) -> Result<(), ArtifactError> {
        sync_tree(&self.staging)?;
        let parent = self.dest.parent().unwrap_or(Path::new("/"));
        let old = self.staging.with_extension("old");
        let moved_aside = match fs::rename(&self.dest, &old) {
            Ok(()) => true,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => false,
            Err(e) => return Err(io_err(&self.dest, e)),
        };
        if let Err(e) = fs::rename(&self.staging, &self.dest) {
            if moved_aside {
                let _ = fs::rename(&old, &self.dest);
            }
            return Err(io_err(&self.dest, e));
        }
        unstage(&self.staging);
        if moved_aside {
            let _ = fs::remove_dir_all(&old);
        }
        if let Ok(dir) = File::open(parent) {
            let _ = dir.sync_all();
        }
        Ok(())
    }
}

impl Drop for OutputDir {
    /// A folder not published is removed.
    fn drop(&mut self) {
        if self.staging.exists() {
            let _ = fs::remove_dir_all(&self.staging);
        }
        unstage(&self.staging);
    }
}

/// Syncs every folder of `root` (the files were synced as they were written).
fn sync_tree(root: &Path) -> Result<(), ArtifactError> {
    let entries = fs::read_dir(root).map_err(|e| io_err(root, e))?;
    for e in entries.flatten() {
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            sync_tree(&e.path())?;
        }
    }
    File::open(root)
        .and_then(|d| d.sync_all())
        .map_err(|e| io_err(root, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_folder_is_published_whole_and_replaces_the_previous_one() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("out");
        for (k, name) in ["a.txt", "b.txt"].iter().enumerate() {
            let out = OutputDir::begin(&dest).unwrap();
            fs::write(out.path().join(name), format!("{k}")).unwrap();
            assert!(!dest.join(name).exists(), "visible before publish");
            out.publish().unwrap();
            assert_eq!(files(&dest), vec![MARKER.to_string(), name.to_string()]);
        }
        // only the destination and its lock remain beside it
        assert_eq!(files(root.path()), vec![".out.neusoga.lock", "out"]);
    }

    #[test]
    fn a_run_that_is_not_published_leaves_the_destination_as_it_was() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("out");
        let out = OutputDir::begin(&dest).unwrap();
        fs::write(out.path().join("a.txt"), "first").unwrap();
        out.publish().unwrap();
        {
            let out = OutputDir::begin(&dest).unwrap();
            fs::write(out.path().join("b.txt"), "half").unwrap();
        }
        assert_eq!(files(&dest), vec![MARKER.to_string(), "a.txt".into()]);
        assert_eq!(files(root.path()), vec![".out.neusoga.lock", "out"]);
    }

    #[test]
    fn foreign_folders_files_and_busy_destinations_are_refused() {
        let root = tempfile::tempdir().unwrap();
        let mine = root.path().join("mine");
        fs::create_dir(&mine).unwrap();
        fs::write(mine.join("thesis.tex"), "x").unwrap();
        let e = OutputDir::begin(&mine).unwrap_err();
        assert!(matches!(e, ArtifactError::NotOutputFolder { .. }), "{e}");
        assert_eq!(files(&mine), vec!["thesis.tex"]);
        let file = root.path().join("file");
        fs::write(&file, "x").unwrap();
        assert!(matches!(
            OutputDir::begin(&file),
            Err(ArtifactError::NotOutputFolder { .. })
        ));
        let empty = root.path().join("empty");
        fs::create_dir(&empty).unwrap();
        let first = OutputDir::begin(&empty).unwrap();
        let e = OutputDir::begin(&empty).unwrap_err();
        assert!(matches!(e, ArtifactError::Busy { .. }), "{e}");
        drop(first);
        OutputDir::begin(&empty).unwrap().publish().unwrap();
    }

    #[test]
    fn what_a_killed_run_left_is_removed_by_the_next() {
        let root = tempfile::tempdir().unwrap();
        let stale = root.path().join(".out.neusoga-1-0.tmp");
        fs::create_dir(&stale).unwrap();
        fs::write(stale.join("field.npy"), vec![0u8; 1000]).unwrap();
        let other = root.path().join(".other.neusoga-1-0.tmp");
        fs::create_dir(&other).unwrap();
        OutputDir::begin(&root.path().join("out"))
            .unwrap()
            .publish()
            .unwrap();
        assert!(!stale.exists());
        assert!(
            other.exists(),
            "another destination's staging is not ours to remove"
        );
    }
}
