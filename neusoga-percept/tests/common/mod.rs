//! Test helpers: brute-force EDT, synthetic shapes, IoU.
#![allow(
    dead_code,
    reason = "each test binary uses only some of the shared references"
)]

use ndarray::Array2;

/// Exact EDT by brute force: distance from each inside pixel centre to the nearest outside pixel
/// centre (pixels beyond the array are not background), 0 outside. Only outside pixels with an
/// inside 4-neighbour can be nearest, so only those are scanned.
pub(crate) fn brute_edt(mask: &Array2<bool>) -> Array2<f32> {
    let (rows, cols) = mask.dim();
    let mut border = Vec::new();
    for ((r, c), &m) in mask.indexed_iter() {
        if m {
            continue;
        }
        let adj = [(0i64, 1i64), (0, -1), (1, 0), (-1, 0)]
            .iter()
            .any(|&(dr, dc)| {
                let (nr, nc) = (r as i64 + dr, c as i64 + dc);
                nr >= 0
                    && nc >= 0
                    && (nr as usize) < rows
                    && (nc as usize) < cols
                    && mask[[nr as usize, nc as usize]]
            });
        if adj {
            border.push((r as f32, c as f32));
        }
    }
    Array2::from_shape_fn((rows, cols), |(r, c)| {
        if !mask[[r, c]] {
            return 0.0;
        }
        let (rf, cf) = (r as f32, c as f32);
        let mut best = f32::INFINITY;
        for &(br, bc) in &border {
            let d = (br - rf) * (br - rf) + (bc - cf) * (bc - cf);
            if d < best {
                best = d;
            }
        }
        if best.is_finite() {
            best.sqrt()
        } else {
            (rows.max(cols) * 2) as f32
        }
    })
}

/// Pixels whose centre lies within `r` of `(x, y)`.
pub(crate) fn disc(rows: usize, cols: usize, x: f64, y: f64, r: f64) -> Array2<bool> {
    Array2::from_shape_fn((rows, cols), |(i, j)| {
        let (dx, dy) = (j as f64 + 0.5 - x, i as f64 + 0.5 - y);
        dx * dx + dy * dy <= r * r
    })
}

/// Axis-aligned rectangle of pixels with rows r0..r1, cols c0..c1.
pub(crate) fn rect(
    rows: usize,
    cols: usize,
    r0: usize,
    r1: usize,
    c0: usize,
    c1: usize,
) -> Array2<bool> {
    Array2::from_shape_fn((rows, cols), |(i, j)| {
        (r0..r1).contains(&i) && (c0..c1).contains(&j)
    })
}

pub(crate) fn or(a: &Array2<bool>, b: &Array2<bool>) -> Array2<bool> {
    let mut o = a.clone();
    o.zip_mut_with(b, |x, &y| *x |= y);
    o
}

pub(crate) fn iou(a: &Array2<bool>, b: &Array2<bool>) -> f64 {
    let (mut i, mut u) = (0usize, 0usize);
    for (&x, &y) in a.iter().zip(b.iter()) {
        i += usize::from(x && y);
        u += usize::from(x || y);
    }
    if u == 0 {
        1.0
    } else {
        i as f64 / u as f64
    }
}

pub(crate) fn count(a: &Array2<bool>) -> usize {
    a.iter().filter(|&&b| b).count()
}
