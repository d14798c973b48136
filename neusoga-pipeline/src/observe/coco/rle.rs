//! COCO run-length encodings (plain and the COCO API's compressed strings).

use ndarray::{Array2, ArrayView2};

use std::path::Path;

use super::json::field_err;
use crate::observe::error::ObserveError;

pub(super) fn decode_inner(
    counts: &[u64],
    height: usize,
    width: usize,
) -> Result<Array2<bool>, String> {
    let total = height as u128 * width as u128;
    let sum: u128 = counts.iter().map(|&c| c as u128).sum();
    if sum != total {
        return Err(format!(
            "run lengths sum to {sum}, expected height*width = {height}*{width} = {total}"
        ));
    }
    let mut mask = Array2::from_elem((height, width), false);
    let mut pos = 0usize;
    for (i, &c) in counts.iter().enumerate() {
        let c = c as usize;
        if i % 2 == 1 {
            for k in pos..pos + c {
                mask[(k % height, k / height)] = true;
            }
        }
        pos += c;
    }
    Ok(mask)
}

/// Decodes uncompressed RLE counts (column-major, starting with a run of zeros) into a
/// `height × width` mask; an error when the counts do not sum to `height · width`.
///
/// ```
/// use neusoga_pipeline::observe::{decode_rle, encode_rle};
/// let m = decode_rle(&[1, 2, 3], 2, 3).unwrap();
/// assert_eq!(m.iter().filter(|&&v| v).count(), 2);
/// assert!(m[(1, 0)] && m[(0, 1)]);
/// assert_eq!(encode_rle(m.view()), vec![1, 2, 3]);
/// assert!(decode_rle(&[1, 2], 2, 3).is_err());
/// ```
pub fn decode_rle(
    counts: &[u64],
    height: usize,
    width: usize,
) -> Result<Array2<bool>, ObserveError> {
    decode_inner(counts, height, width)
        .map_err(|m| field_err(Path::new("<rle>"), "counts".into(), m))
}

/// Encodes a mask as uncompressed RLE counts (column-major, first run = zeros, possibly 0).
pub fn encode_rle(mask: ArrayView2<bool>) -> Vec<u64> {
    let (h, w) = mask.dim();
    let mut out = Vec::new();
    let mut cur = false;
    let mut run = 0u64;
    for c in 0..w {
        for r in 0..h {
            let v = mask[(r, c)];
            if v != cur {
                out.push(run);
                run = 0;
                cur = v;
            }
            run += 1;
        }
    }
    out.push(run);
    out
}

/// Encodes RLE counts as the COCO API's compressed string.
pub fn rle_to_string(counts: &[u64]) -> String {
    let mut s = String::new();
    for i in 0..counts.len() {
        let mut x = counts[i] as i64;
        if i > 2 {
            x -= counts[i - 2] as i64;
        }
        loop {
            let mut c = (x & 0x1f) as u8;
            x >>= 5;
            let more = if c & 0x10 != 0 { x != -1 } else { x != 0 };
            if more {
                c |= 0x20;
            }
            s.push((c + 48) as char);
            if !more {
                break;
            }
        }
    }
    s
}

/// Decodes the COCO API's compressed RLE string into run lengths.
pub fn rle_from_string(s: &str) -> Result<Vec<u64>, ObserveError> {
    let err = |m: String| field_err(Path::new("<rle>"), "counts".into(), m);
    let b = s.as_bytes();
    let mut counts: Vec<u64> = Vec::new();
    let mut p = 0usize;
    while p < b.len() {
        let mut x: i64 = 0;
        let mut k = 0u32;
        loop {
            let Some(&ch) = b.get(p) else {
                return Err(err(format!(
                    "compressed RLE string ends inside a count at character {p}; expected a final character below 'P'"
                )));
            };
            if !(48..48 + 64).contains(&ch) {
                return Err(err(format!(
                    "character {:?} at position {p} is outside the RLE alphabet '0'..='o'",
                    ch as char
                )));
            }
            if k >= 12 {
                return Err(err(format!(
                    "count at position {p} is too long (more than 60 bits)"
                )));
            }
            let c = (ch - 48) as i64;
            x |= (c & 0x1f) << (5 * k);
            p += 1;
            k += 1;
            if c & 0x20 == 0 {
                if c & 0x10 != 0 {
                    x |= -1i64 << (5 * k);
                }
                break;
            }
        }
        let m = counts.len();
        if m > 2 {
            x += counts[m - 2] as i64;
        }
        if x < 0 {
            return Err(err(format!(
                "count {m} decodes to {x}; expected a non-negative run length"
            )));
        }
        counts.push(x as u64);
    }
    Ok(counts)
}
