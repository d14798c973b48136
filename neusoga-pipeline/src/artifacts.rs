//! Artifacts: atomic file writes, NumPy `.npy` files and JSON output.
//!
//! Every file the CLI writes goes through [`write_atomic`]: the bytes are written to a temporary
//! file in the destination folder, flushed and synced, and then renamed over the destination. A
//! run that fails or is interrupted therefore never leaves a partially written file behind: each
//! destination either keeps its previous content (or does not exist) or holds the complete new
//! content.
//!
//! `.npy` files (format version 1.0, little-endian `<f4` / `<f8`, C order, two-dimensional) are
//! written byte for byte as `numpy.save` writes them ([`npy_bytes`], [`write_npy`]) and read
//! through `ndarray-npy` ([`read_npy_f32`] / [`read_npy_f64`], used by the tests and by anyone
//! checking a run).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use ndarray::Array2;
use ndarray_npy::{ReadNpyExt, ReadableElement};

/// Errors while writing or reading artifacts.
#[derive(Debug, thiserror::Error)]
pub enum ArtifactError {
    /// An I/O operation on `path` failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or folder involved.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A `.npy` file could not be parsed.
    #[error("invalid .npy data: {0}")]
    Npy(String),
    /// A value could not be serialised to JSON.
    #[error("cannot serialise {what} to JSON: {source}")]
    Json {
        /// What was being serialised.
        what: String,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
    /// An output folder that a run may not replace (it exists and is a file, or a folder that
    /// holds files no run wrote).
    #[error("cannot write into {path}: {reason}")]
    NotOutputFolder {
        /// The destination.
        path: PathBuf,
        /// Why it is refused.
        reason: String,
    },
    /// Another run is writing the same output folder.
    #[error("another neusoga run is writing {path}; wait for it or choose another folder")]
    Busy {
        /// The destination.
        path: PathBuf,
    },
    /// A PNG image could not be encoded.
    #[error("cannot encode PNG {path}: {message}")]
    Image {
        /// The destination path.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
}

fn io_err(path: &Path, source: std::io::Error) -> ArtifactError {
    ArtifactError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Create `dir` and its parents if needed.
pub fn create_dir_all(dir: &Path) -> Result<(), ArtifactError> {
    fs::create_dir_all(dir).map_err(|e| io_err(dir, e))
}

/// Write `bytes` to `path` atomically: temporary file in the same folder, fsync, rename.
///
/// The parent folder must exist. On any error the temporary file is removed and `path` is left
/// untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ArtifactError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".neusoga-").suffix(".tmp");
    // the umask's usual mode (0644 by default), not the temporary file's 0600
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(&dir).map_err(|e| io_err(&dir, e))?;
    crate::outdir::stage(tmp.path());
    let staged = tmp.path().to_path_buf();
    let written = (|| {
        tmp.write_all(bytes).map_err(|e| io_err(path, e))?;
        tmp.as_file().sync_all().map_err(|e| io_err(path, e))?;
        tmp.persist(path).map_err(|e| io_err(path, e.error))
    })();
    crate::outdir::unstage(&staged);
    written.map(|_| ())
}

/// Serialise `value` as pretty JSON (trailing newline) and write it atomically.
pub fn write_json<T: serde::Serialize + ?Sized>(
    path: &Path,
    value: &T,
) -> Result<(), ArtifactError> {
    let bytes = to_json_bytes(value, &path.display().to_string())?;
    write_atomic(path, &bytes)
}

/// Serialise `value` as pretty JSON with a trailing newline.
pub fn to_json_bytes<T: serde::Serialize + ?Sized>(
    value: &T,
    what: &str,
) -> Result<Vec<u8>, ArtifactError> {
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|source| ArtifactError::Json {
        what: what.to_string(),
        source,
    })?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Element types that can be stored in a `.npy` file.
pub trait NpyElement: Copy + ReadableElement {
    /// The NumPy `descr` string (`<f4`, `<f8`).
    const DESCR: &'static str;
    /// Append the little-endian bytes of `self`.
    fn write_le(self, out: &mut Vec<u8>);
}

impl NpyElement for f32 {
    const DESCR: &'static str = "<f4";
    fn write_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl NpyElement for f64 {
    const DESCR: &'static str = "<f8";
    fn write_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

/// Encode a 2-D array as a NumPy version 1.0 `.npy` file (C order), byte for byte what
/// `numpy.save` writes: the header is NumPy's dict literal (with its trailing `, }`, which
/// `ndarray-npy`'s writer leaves out), padded with spaces and terminated by a newline so that
/// the data starts at a multiple of 64 bytes.
pub fn npy_bytes<T: NpyElement>(array: &Array2<T>) -> Vec<u8> {
    let (rows, cols) = array.dim();
    let dict = format!(
        "{{'descr': '{}', 'fortran_order': False, 'shape': ({}, {}), }}",
        T::DESCR,
        rows,
        cols
    );
    // magic (6) + version (2) + header length (2) + dict + padding + '\n'
    let unpadded = 10 + dict.len() + 1;
    let padding = (64 - unpadded % 64) % 64;
    let header_len = dict.len() + padding + 1;
    let mut out = Vec::with_capacity(10 + header_len + rows * cols * std::mem::size_of::<T>());
    out.extend_from_slice(b"\x93NUMPY");
    out.push(1);
    out.push(0);
    out.extend_from_slice(&(header_len as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.extend(std::iter::repeat_n(b' ', padding));
    out.push(b'\n');
    for v in array.iter() {
        v.write_le(&mut out);
    }
    out
}

/// Write a 2-D array as a `.npy` file, atomically.
pub fn write_npy<T: NpyElement>(path: &Path, array: &Array2<T>) -> Result<(), ArtifactError> {
    write_atomic(path, &npy_bytes(array))
}

/// Read a 2-D `.npy` file of element type `T` from bytes, through `ndarray-npy`.
fn read_npy<T: ReadableElement>(bytes: &[u8]) -> Result<Array2<T>, ArtifactError> {
    Array2::<T>::read_npy(bytes).map_err(|e| ArtifactError::Npy(e.to_string()))
}

/// Read a 2-D `<f4` `.npy` file from bytes.
pub fn read_npy_f32(bytes: &[u8]) -> Result<Array2<f32>, ArtifactError> {
    read_npy(bytes)
}

/// Read a 2-D `<f8` `.npy` file from bytes.
pub fn read_npy_f64(bytes: &[u8]) -> Result<Array2<f64>, ArtifactError> {
    read_npy(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_roundtrip_and_alignment() {
        let a = Array2::from_shape_fn((3, 5), |(r, c)| (r * 10 + c) as f64 * 0.5);
        let bytes = npy_bytes(&a);
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let offset = 10 + usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
        assert_eq!(offset % 64, 0);
        let header = std::str::from_utf8(&bytes[10..offset]).unwrap();
        assert!(
            header.contains("'descr': '<f8'") && header.contains("(3, 5)"),
            "{header}"
        );
        assert_eq!(read_npy_f64(&bytes).unwrap(), a);
        let b = a.mapv(|v| v as f32);
        assert_eq!(read_npy_f32(&npy_bytes(&b)).unwrap(), b);
        assert!(read_npy_f32(&bytes).is_err());
        assert!(read_npy_f64(&bytes[..bytes.len() - 1]).is_err());
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temp() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
        // A missing folder is an error, and nothing is created.
        let q = dir.path().join("missing").join("y.json");
        assert!(write_atomic(&q, b"x").is_err());
        assert!(!q.exists());
    }
}
