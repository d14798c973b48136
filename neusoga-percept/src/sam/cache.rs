//! The on-disk embedding cache of [`SamSegmenter`](super::SamSegmenter)
//! ([`SamOptions::cache`](super::SamOptions::cache)).
//!
//! One file per embedding, `<key>.samemb` in the cache folder, where the key is the SHA-256 of
//! the encoder's and the decoder's file hashes, the encoder input size, and the image's width,
//! height and RGB bytes: the same image under the same models finds its entry from any process,
//! view or rerun. The file holds a magic line, the key, the geometry (image size, resized size,
//! input size, tensor shape), the tensor as little-endian `f32`, and the SHA-256 of everything
//! before it. A file that does not parse, has another key or fails its checksum is ignored
//! (and rewritten by the next encoder run). Writes go to a temporary file in the folder,
//! renamed into place, so a reader never sees half an entry.

use std::io::Write;
use std::path::{Path, PathBuf};

use image::RgbImage;
use ndarray::Array4;
use sha2::{Digest, Sha256};

use super::Embedding;
use crate::PerceptError;

const MAGIC: &[u8; 16] = b"neusoga-samemb/1";

/// A cache key: 32 bytes of SHA-256.
pub(crate) type Key = [u8; 32];

/// The SHA-256 of a file's bytes.
pub(crate) fn file_hash(path: &Path) -> Result<Key, PerceptError> {
    let mut f = std::fs::File::open(path).map_err(|e| io_error("reading", path, &e))?;
    let mut h = Sha256::new();
    std::io::copy(&mut f, &mut h).map_err(|e| io_error("reading", path, &e))?;
    Ok(h.finalize().into())
}

/// The key of `image` under the models of hashes `models` and the encoder input size `size`.
pub(crate) fn key(models: &[Key; 2], size: usize, image: &RgbImage) -> Key {
    let mut h = Sha256::new();
    h.update(models[0]);
    h.update(models[1]);
    h.update((size as u64).to_le_bytes());
    h.update(u64::from(image.width()).to_le_bytes());
    h.update(u64::from(image.height()).to_le_bytes());
    h.update(image.as_raw());
    h.finalize().into()
}

fn io_error(doing: &str, path: &Path, e: &std::io::Error) -> PerceptError {
    PerceptError::Cache {
        path: path.to_path_buf(),
        message: format!("{doing}: {e}"),
    }
}

fn hex(key: &Key) -> String {
    key.iter().map(|b| format!("{b:02x}")).collect()
}

/// The entry file of `key` in `dir`.
pub(crate) fn entry_path(dir: &Path, key: &Key) -> PathBuf {
    dir.join(format!("{}.samemb", hex(key)))
}

/// The cached embedding of `key`, `None` when there is none or the entry is not valid.
pub(crate) fn read(dir: &Path, key: &Key) -> Option<Embedding> {
    let bytes = std::fs::read(entry_path(dir, key)).ok()?;
    parse(&bytes, key)
}

fn parse(bytes: &[u8], key: &Key) -> Option<Embedding> {
    let body_len = bytes.len().checked_sub(32)?;
    let (body, sum) = bytes.split_at(body_len);
    if Sha256::digest(body).as_slice() != sum {
        return None;
    }
    let rest = body.strip_prefix(MAGIC.as_slice())?;
    let (stored, rest) = rest.split_at_checked(32)?;
    if stored != key {
        return None;
    }
    let mut words = rest.chunks_exact(8).map(|c| {
        let mut w = [0u8; 8];
        w.copy_from_slice(c);
        u64::from_le_bytes(w) as usize
    });
    let mut next = || words.next();
    let (width, height, rw, rh, input_size) = (next()?, next()?, next()?, next()?, next()?);
    let shape = [next()?, next()?, next()?, next()?];
    let n = shape.iter().try_fold(1usize, |a, &d| a.checked_mul(d))?;
    let data = rest.get(9 * 8..)?;
    if data.len() != n.checked_mul(4)? {
        return None;
    }
    let values: Vec<f32> = data
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    let data = Array4::from_shape_vec(shape, values).ok()?;
    Some(Embedding {
        data,
        width,
        height,
        resized: (rw, rh),
        input_size,
    })
}

/// Writes the entry of `key` (a temporary file in `dir`, renamed into place).
pub(crate) fn write(dir: &Path, key: &Key, e: &Embedding) -> Result<(), PerceptError> {
    std::fs::create_dir_all(dir).map_err(|err| io_error("creating the folder", dir, &err))?;
    let mut body = Vec::with_capacity(16 + 32 + 72 + 4 * e.data.len());
    body.extend_from_slice(MAGIC);
    body.extend_from_slice(key);
    let shape = e.data.shape();
    for w in [e.width, e.height, e.resized.0, e.resized.1, e.input_size]
        .into_iter()
        .chain(shape.iter().copied())
    {
        body.extend_from_slice(&(w as u64).to_le_bytes());
    }
    for v in e.data.iter() {
        body.extend_from_slice(&v.to_le_bytes());
    }
    let sum = Sha256::digest(&body);
    let path = entry_path(dir, key);
    let mut builder = tempfile::Builder::new();
    builder.prefix(".samemb-");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // readable by all, as the other files the project writes
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|err| io_error("creating a temporary file", dir, &err))?;
    tmp.write_all(&body)
        .and_then(|_| tmp.write_all(&sum))
        .and_then(|_| tmp.flush())
        .map_err(|err| io_error("writing", tmp.path(), &err))?;
    tmp.persist(&path)
        .map_err(|err| io_error("renaming into place", &path, &err.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn embedding() -> Embedding {
        Embedding {
            data: Array4::from_shape_fn((1, 3, 4, 5), |(_, c, h, w)| (c * 100 + h * 10 + w) as f32),
            width: 40,
            height: 30,
            resized: (1024, 768),
            input_size: 1024,
        }
    }

    #[test]
    fn an_entry_reads_back_and_a_damaged_or_foreign_one_is_ignored() {
        let dir = tempfile::tempdir().unwrap();
        let (k1, k2) = ([1u8; 32], [2u8; 32]);
        let e = embedding();
        write(dir.path(), &k1, &e).unwrap();
        let back = read(dir.path(), &k1).unwrap();
        assert_eq!(back.data, e.data);
        assert_eq!(
            (back.width, back.height, back.resized, back.input_size),
            (40, 30, (1024, 768), 1024)
        );
        // another key finds nothing; the same bytes under another key's name are refused
        assert!(read(dir.path(), &k2).is_none());
        std::fs::copy(entry_path(dir.path(), &k1), entry_path(dir.path(), &k2)).unwrap();
        assert!(read(dir.path(), &k2).is_none());
        // a flipped byte, a truncated file, garbage: ignored
        let p = entry_path(dir.path(), &k1);
        let mut bytes = std::fs::read(&p).unwrap();
        bytes[100] ^= 1;
        std::fs::write(&p, &bytes).unwrap();
        assert!(read(dir.path(), &k1).is_none());
        std::fs::write(&p, &bytes[..50]).unwrap();
        assert!(read(dir.path(), &k1).is_none());
        std::fs::write(&p, b"").unwrap();
        assert!(read(dir.path(), &k1).is_none());
        // rewritten, it reads again; no temporary file is left
        write(dir.path(), &k1, &e).unwrap();
        assert!(read(dir.path(), &k1).is_some());
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|d| d.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(names.iter().all(|n| n.ends_with(".samemb")), "{names:?}");
    }

    #[test]
    fn the_key_depends_on_the_image_and_the_models() {
        let a = RgbImage::from_pixel(4, 3, image::Rgb([1, 2, 3]));
        let mut b = a.clone();
        b.put_pixel(3, 2, image::Rgb([1, 2, 4]));
        let m = [[0u8; 32], [1u8; 32]];
        assert_ne!(key(&m, 1024, &a), key(&m, 1024, &b));
        assert_ne!(key(&m, 1024, &a), key(&[[0u8; 32], [2u8; 32]], 1024, &a));
        assert_ne!(key(&m, 1024, &a), key(&m, 512, &a));
        assert_eq!(key(&m, 1024, &a), key(&m, 1024, &a.clone()));
    }
}
