//! `{G ≥ 1/2}` at the pixel centres of the area spline of a mask's traced rings, by
//! convolution of the pixel region instead of per-edge evaluation ([`traced_level_mask`]; the
//! pipeline's Betti check uses it for its traced fallback).
//!
//! A traced ring (`neusoga_scalespace::trace`) joins the mid-points of the boundary pixel
//! edges, cutting every pixel corner where the boundary turns. The region the traced rings of a
//! mask bound is therefore the union of its pixel squares, less a right triangle with legs 1/2
//! in the foreground pixel at each convex corner (one foreground pixel among the four around
//! the corner), plus one in the background pixel at each concave corner (three). Where two
//! foreground pixels touch only at a corner, the two background pixels get a triangle each with
//! eight-connectivity (the foreground joined through the corner), and the two foreground pixels
//! lose one each with four-connectivity.
//!
//! The kernel is a tensor product (DESIGN §4), so the squares' part of `G` at a pixel centre is
//! a separable convolution of the mask with the pixel-integrated 1-D kernel
//! `w(t) = C(t + 1/2) − C(t − 1/2)` over the integer offsets `|t| ≤ n = ⌊R + 1/2⌋`, and each
//! triangle adds one entry of a table of its field ([`AreaSpline::sample`] of the triangle).
//! Only pixels whose window of radius `n + 1` holds both values are computed: elsewhere every
//! square of the window is full or empty and no triangle reaches the pixel, so `G` is exactly 1
//! or 0 (the mask itself). Cost: a few bit operations per pixel, about `2(2n + 1)` multiply-adds
//! per pixel near the boundary and `(2n + 2)²` additions per turning corner, against the
//! per-edge evaluation's sums over every edge of each near pixel's window.
//!
//! The sums are rounded differently from the closed form's: a pixel whose `G` lies within
//! [`TRACED_TIE`] of 1/2 is not decided here (the caller evaluates the closed form instead).

use crate::{AreaSpline, Grid, Kernel};
use nalgebra::Point2;
use ndarray::Array2;

/// The largest `n = ⌊R + 1/2⌋` handled (R < 6.5 px); larger kernels are left to the closed form.
const MAX_REACH: usize = 6;

/// A pixel with `|G − 1/2|` at most this is left undecided (far above the rounding of either
/// evaluation, ≈ 10⁻¹⁵, and far below any margin the Betti check relies on).
pub const TRACED_TIE: f64 = 1e-9;

/// Rows per parallel task.
const BAND: usize = 64;

/// Quadrants of a pixel corner: top-left, top-right, bottom-left, bottom-right pixel (y down),
/// as the signs `(sx, sy)` of the offset from the corner into that pixel.
const QUADRANTS: [(i8, i8); 4] = [(-1, -1), (1, -1), (-1, 1), (1, 1)];

/// `{G ≥ 1/2}` at the pixel centres `(c + 1/2, r + 1/2)` of the area spline (kernel `kernel`)
/// whose rings are the traced contours of `mask` (foreground connectivity eight if `eight`,
/// else four; the outside of the image is background), with every exactly collinear point
/// kept or removed alike (the same region).
///
/// `None` when a pixel's `G` is within [`TRACED_TIE`] of 1/2 or when `R ≥ 6.5` px: the caller then
/// samples the closed form.
pub fn traced_level_mask(
    mask: &Array2<bool>,
    eight: bool,
    kernel: &Kernel,
) -> Option<Array2<bool>> {
    traced_level_mask_with(mask, eight, kernel, &|_, _, _| {})
}

/// [`traced_level_mask`], calling `seen(row, col, G)` at every pixel it computes (the others
/// have `G` equal to the mask, 0 or 1).
pub fn traced_level_mask_with<F>(
    mask: &Array2<bool>,
    eight: bool,
    kernel: &Kernel,
    seen: &F,
) -> Option<Array2<bool>>
where
    F: Fn(usize, usize, f64) + Sync,
{
    let (rows, cols) = mask.dim();
    let reach = (kernel.radius() + 0.5).floor();
    if !(0.0..=MAX_REACH as f64).contains(&reach) || rows == 0 || cols == 0 {
        return None;
    }
    let n = reach as usize;
    let standard = mask.as_standard_layout();
    let src = standard.as_slice()?;
    let plan = Plan::new(src, rows, cols, n, eight, kernel)?;
    let mut out = src.to_vec();
    let band = |(b, chunk): (usize, &mut [bool])| plan.band(b * BAND, chunk, seen);
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(BAND * cols)
            .enumerate()
            .map(band)
            .collect::<Option<()>>()?;
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(BAND * cols)
        .enumerate()
        .map(band)
        .collect::<Option<()>>()?;
    Array2::from_shape_vec((rows, cols), out).ok()
}

/// What every band shares: the mask as bit rows, the weights and the triangle tables.
struct Plan<'a> {
    src: &'a [bool],
    rows: usize,
    cols: usize,
    /// Offsets `|t| ≤ n` carry weight; windows of radius `n + 1` decide the near pixels.
    n: usize,
    /// Words per bit row, `⌊cols/64⌋ + 3`: column `c` is bit `64 + c`, so that the first word
    /// and the last are zero and windows never leave the row.
    words: usize,
    bits: Vec<u64>,
    /// A zero row (the outside of the image).
    zero: Vec<u64>,
    /// Per word: the bits of the columns `0..cols`.
    valid: Vec<u64>,
    /// Per word: the bits of the corners `X = 0..=cols`.
    corner_valid: Vec<u64>,
    /// `w(t)` for `t = −n..=n`.
    w: Vec<f64>,
    /// Per quadrant `q` and table row `j`: the triangle's `G` at the columns `X − n − 1 + k`,
    /// `k = 0..2n+2`, of a pixel row whose centre lies `j − n − 1/2` px below the corner
    /// `(X, ·)` (after the quadrant's reflection), `(2n + 2)²` values per quadrant.
    tri: Vec<f64>,
    /// Per 2×2 code (bit 0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right pixel): the
    /// triangles at the corner, as (quadrant, sign).
    corner: [[(u8, f64); 2]; 16],
}

impl<'a> Plan<'a> {
    fn new(
        src: &'a [bool],
        rows: usize,
        cols: usize,
        n: usize,
        eight: bool,
        kernel: &Kernel,
    ) -> Option<Plan<'a>> {
        let words = cols / 64 + 3;
        let mut bits = vec![0u64; rows * words];
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            bits.par_chunks_mut(words)
                .zip(src.par_chunks(cols))
                .for_each(|(dst, row)| pack_row(row, dst));
        }
        #[cfg(not(feature = "parallel"))]
        bits.chunks_mut(words)
            .zip(src.chunks(cols))
            .for_each(|(dst, row)| pack_row(row, dst));
        let w = (0..=2 * n)
            .map(|k| {
                let t = k as f64 - n as f64;
                kernel.cdf(t + 0.5) - kernel.cdf(t - 0.5)
            })
            .collect();
        // G of the bottom-right quadrant's triangle (0,0), (1/2,0), (0,1/2) at the points
        // (i, j) − (n + 1/2, n + 1/2) from its corner; the other quadrants are its reflections
        let side = 2 * n + 2;
        let half = n as f64 + 0.5;
        let triangle = vec![vec![
            Point2::new(0.0, 0.0),
            Point2::new(0.5, 0.0),
            Point2::new(0.0, 0.5),
        ]];
        let table = AreaSpline::new(triangle, kernel.clone())
            .ok()?
            .sample(&Grid::new(-half, -half, 1.0, 1.0, side, side))
            .ok()?;
        let mut tri = vec![0.0; 4 * side * side];
        for (q, &(sx, _)) in QUADRANTS.iter().enumerate() {
            for j in 0..side {
                for k in 0..side {
                    let i = if sx > 0 { k } else { side - 1 - k };
                    tri[(q * side + j) * side + k] = table[[j, i]];
                }
            }
        }
        let mut corner = [[(0u8, 0.0f64); 2]; 16];
        for (code, slot) in corner.iter_mut().enumerate() {
            let fg: Vec<u8> = (0..4u8).filter(|&q| code >> q & 1 == 1).collect();
            let bg: Vec<u8> = (0..4u8).filter(|&q| code >> q & 1 == 0).collect();
            let list: Vec<(u8, f64)> = match (fg.len(), code) {
                (1, _) => vec![(fg[0], -1.0)],
                (3, _) => vec![(bg[0], 1.0)],
                // the diagonal pairs: top-left + bottom-right, top-right + bottom-left
                (2, 0b1001 | 0b0110) if eight => bg.iter().map(|&q| (q, 1.0)).collect(),
                (2, 0b1001 | 0b0110) => fg.iter().map(|&q| (q, -1.0)).collect(),
                _ => Vec::new(),
            };
            for (s, t) in slot.iter_mut().zip(list) {
                *s = t;
            }
        }
        // bits lo..hi of each word
        let span = |lo: usize, hi: usize| -> Vec<u64> {
            (0..words)
                .map(|i| {
                    let (b0, b1) = (lo.clamp(i * 64, i * 64 + 64), hi.clamp(i * 64, i * 64 + 64));
                    match b1 - b0 {
                        0 => 0,
                        64 => !0,
                        w => ((1u64 << w) - 1) << (b0 - i * 64),
                    }
                })
                .collect()
        };
        Some(Plan {
            src,
            rows,
            cols,
            n,
            words,
            bits,
            zero: vec![0; words],
            valid: span(64, 64 + cols),
            corner_valid: span(64, 64 + cols + 1),
            w,
            tri,
            corner,
        })
    }

    /// The output rows `r0..` that `out` holds (the mask's rows on entry); `None` at a tie.
    fn band<F>(&self, r0: usize, out: &mut [bool], seen: &F) -> Option<()>
    where
        F: Fn(usize, usize, f64) + Sync,
    {
        let (rows, cols, n, words) = (self.rows, self.cols, self.n, self.words);
        let m = n + 1;
        let r1 = r0 + out.len() / cols;
        // horizontal dilation and erosion (radius m) of the rows lo..hi
        let lo = r0.saturating_sub(m);
        let hi = (r1 + m).min(rows);
        let mut dil = vec![0u64; (hi - lo) * words];
        let mut ero = vec![0u64; (hi - lo) * words];
        for r in lo..hi {
            let k = (r - lo) * words;
            dilate_erode(
                &self.bits[r * words..][..words],
                m as u32,
                &mut dil[k..k + words],
                &mut ero[k..k + words],
            );
        }
        // turning corners of the corner rows ylo..=yhi, as (X, code)
        let ylo = r0.saturating_sub(n);
        let yhi = (r1 + n).min(rows);
        let mut corners: Vec<(u32, u8)> = Vec::new();
        let mut starts = Vec::with_capacity(yhi - ylo + 2);
        for y in ylo..=yhi {
            starts.push(corners.len());
            self.turning_corners(y, &mut corners);
        }
        starts.push(corners.len());

        let side = 2 * n + 2;
        // near runs this close are decided as one
        let gap = 2 * n + 2;
        // triangle sums, zero again after each near run (every column a triangle reaches is
        // near: the window of radius n + 1 holds the corner's four pixels)
        let mut acc = vec![0.0f64; cols];
        // vertical sums at columns −n..cols+n (zero outside the image)
        let mut v = vec![0.0f64; cols + 2 * n];
        let mut near = vec![0u64; words];
        for r in r0..r1 {
            let orow = &mut out[(r - r0) * cols..][..cols];
            // near: the window holds foreground and is not all foreground (rows outside the
            // image are background, so erosion is empty near the top and bottom)
            let (a, b) = (r.saturating_sub(m) - lo, (r + m + 1).min(rows) - lo);
            // erosion needs every row of the window inside the image
            let inside = r >= m && r + m < rows;
            let mut any_near = false;
            for (i, x) in near.iter_mut().enumerate() {
                let (mut or, mut and) = (0u64, !0u64);
                for k in a..b {
                    or |= dil[k * words + i];
                    and &= ero[k * words + i];
                }
                if !inside {
                    and = 0;
                }
                *x = or & !and & self.valid[i];
                any_near |= *x != 0;
            }
            if !any_near {
                continue;
            }
            // the triangles of the corner rows r − n ..= r + n + 1
            for y in r.saturating_sub(n)..=(r + n + 1).min(rows) {
                let vy = r + n + 1 - y; // (pixel centre − corner) + n + 1/2
                let list = &corners[starts[y - ylo]..starts[y - ylo + 1]];
                for &(x, code) in list {
                    // both slots, the unused one with sign 0 (branch-free: one or two
                    // triangles per corner is unpredictable)
                    for &(q, sign) in &self.corner[code as usize] {
                        let (_, sy) = QUADRANTS[q as usize];
                        let j = if sy > 0 { vy } else { side - 1 - vy };
                        let t = &self.tri[(q as usize * side + j) * side..][..side];
                        // columns x − n − 1 + k, clipped to the image
                        let first = x as isize - n as isize - 1;
                        let k0 = (-first).max(0) as usize;
                        let k1 = (cols as isize - first).clamp(0, side as isize) as usize;
                        let dst = &mut acc[(first + k0 as isize) as usize..][..k1 - k0];
                        for (d, &tv) in dst.iter_mut().zip(&t[k0..k1]) {
                            *d += sign * tv;
                        }
                    }
                }
            }
            // the near runs, merged across words and across gaps of at most `gap` pixels
            // (fewer, longer loops; a far pixel decided on the way gets the mask's value,
            // its G being 0 or 1 to rounding)
            let mut span: Option<(usize, usize)> = None;
            for (i, &word) in near.iter().enumerate() {
                let mut rest = word;
                while rest != 0 {
                    let tz = rest.trailing_zeros() as usize;
                    let ones = (!(rest >> tz)).trailing_zeros() as usize;
                    rest = if tz + ones >= 64 {
                        0
                    } else {
                        rest & (!0u64 << (tz + ones))
                    };
                    let start = i * 64 + tz - 64; // near bits are ≥ 64 (valid)
                    let end = start + ones;
                    span = match span {
                        Some((s0, e0)) if start <= e0 + gap => Some((s0, end)),
                        Some((s0, e0)) => {
                            self.decide(r, s0, e0, &mut acc, &mut v, orow, seen)?;
                            Some((start, end))
                        }
                        None => Some((start, end)),
                    };
                }
            }
            if let Some((s0, e0)) = span {
                self.decide(r, s0, e0, &mut acc, &mut v, orow, seen)?;
            }
        }
        Some(())
    }

    /// Decides the pixels `c0..c1` of row `r` (near pixels) into `orow`.
    fn decide<F>(
        &self,
        r: usize,
        c0: usize,
        c1: usize,
        acc: &mut [f64],
        v: &mut [f64],
        orow: &mut [bool],
        seen: &F,
    ) -> Option<()>
    where
        F: Fn(usize, usize, f64) + Sync,
    {
        let (rows, cols, n) = (self.rows, self.cols, self.n);
        // vertical sums over the columns a..b (v is offset by n)
        let a = c0.saturating_sub(n);
        let b = (c1 + n).min(cols);
        v[a + n..b + n].fill(0.0);
        for (i, &wi) in self.w.iter().enumerate() {
            let rr = r + i;
            if rr < n || rr - n >= rows {
                continue;
            }
            let srow = &self.src[(rr - n) * cols..][a..b];
            // branch-free: near the boundary the mask's pixels are unpredictable
            for (vv, &s) in v[a + n..b + n].iter_mut().zip(srow) {
                *vv += wi * f64::from(u8::from(s));
            }
        }
        for c in c0..c1 {
            // v[c + n + (j − n)] for j = 0..=2n: the columns c − n ..= c + n
            let win = &v[c..c + 2 * n + 1];
            let mut g = acc[c];
            for (&wj, &vj) in self.w.iter().zip(win) {
                g += wj * vj;
            }
            seen(r, c, g);
            if (g - 0.5).abs() <= TRACED_TIE {
                return None;
            }
            orow[c] = g >= 0.5;
        }
        acc[c0..c1].fill(0.0);
        Some(())
    }

    /// Appends the turning corners `(X, code)` of corner row `y` (`0..=rows`, between pixel
    /// rows `y − 1` and `y`), `X = 0..=cols`: corners where the four pixels around are neither
    /// all alike nor split by a straight line.
    fn turning_corners(&self, y: usize, out: &mut Vec<(u32, u8)>) {
        let words = self.words;
        let zero = &self.zero[..];
        let above = if y > 0 { self.row(y - 1) } else { zero };
        let below = if y < self.rows { self.row(y) } else { zero };
        // bit b of word i ↔ corner X = 64·i + b − 64, whose right pixels are bit b and left
        // pixels bit b − 1 of the rows
        for i in 1..words - 1 {
            let (tr, br) = (above[i], below[i]);
            let (pa, pb) = (above[i - 1] >> 63, below[i - 1] >> 63);
            if tr | br | pa | pb == 0 || (tr & br == !0 && pa & pb == 1) {
                continue; // four alike pixels at every corner of the word
            }
            let tl = (tr << 1) | (above[i - 1] >> 63);
            let bl = (br << 1) | (below[i - 1] >> 63);
            let (x1, x2, y1) = (tl ^ tr, bl ^ br, tl ^ bl);
            let mut turn = ((x1 ^ x2) | (x1 & x2 & y1)) & self.corner_valid[i];
            while turn != 0 {
                let b = turn.trailing_zeros();
                turn &= turn - 1;
                let code =
                    (tl >> b & 1) | (tr >> b & 1) << 1 | (bl >> b & 1) << 2 | (br >> b & 1) << 3;
                out.push(((i * 64 + b as usize - 64) as u32, code as u8));
            }
        }
    }

    /// Bit row `r` (inside the image).
    fn row(&self, r: usize) -> &[u64] {
        &self.bits[r * self.words..][..self.words]
    }
}

/// The horizontal dilation (`d`, OR) and erosion (`e`, AND) of the bit row `row` over the
/// offsets `−m..=m`, `1 ≤ m < 64`, for the words `1..len − 1` (the first and last words of a
/// row hold no column, and bits beyond the row's ends are zero).
fn dilate_erode(row: &[u64], m: u32, d: &mut [u64], e: &mut [u64]) {
    let len = row.len();
    d[0] = 0;
    e[0] = 0;
    d[len - 1] = 0;
    e[len - 1] = 0;
    for i in 1..len - 1 {
        let (p, x, q) = (row[i - 1], row[i], row[i + 1]);
        if p | x | q == 0 || p & x & q == !0 {
            // background or foreground around the whole word
            d[i] = x;
            e[i] = x;
            continue;
        }
        let (mut or, mut and) = (x, x);
        for s in 1..=m {
            let l = (x << s) | (p >> (64 - s));
            let r = (x >> s) | (q << (64 - s));
            or |= l | r;
            and &= l & r;
        }
        d[i] = or;
        e[i] = and;
    }
}

/// Packs one mask row into `dst`: column `c` at bit `64 + c`, the rest zero.
fn pack_row(row: &[bool], dst: &mut [u64]) {
    dst.fill(0);
    // eight booleans (bytes 0 or 1) at a time into one byte: the multiplication gathers byte
    // k's low bit into bit 56 + k without carries
    let byte = |eight: &[bool]| -> u64 {
        let mut bytes = [0u8; 8];
        for (b, &v) in bytes.iter_mut().zip(eight) {
            *b = u8::from(v);
        }
        u64::from_le_bytes(bytes).wrapping_mul(0x0102_0408_1020_4080) >> 56
    };
    let mut chunks = row.chunks_exact(64);
    for (k, chunk) in chunks.by_ref().enumerate() {
        let mut word = 0u64;
        for (j, eight) in chunk.chunks_exact(8).enumerate() {
            let e: [bool; 8] = eight.try_into().unwrap_or([false; 8]);
            let x = u64::from_le_bytes(e.map(u8::from));
            word |= (x.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * j);
        }
        dst[1 + k] = word;
    }
    let rest = chunks.remainder();
    if !rest.is_empty() {
        let mut word = 0u64;
        for (j, eight) in rest.chunks(8).enumerate() {
            word |= byte(eight) << (8 * j);
        }
        dst[1 + row.len() / 64] = word;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use neusoga_scalespace::{trace, Connectivity, TraceOptions};
    use proptest::prelude::*;
    use std::sync::Mutex;

    /// The closed form at the pixel centres: the area spline of the traced rings of `mask`.
    fn closed_form(mask: &Array2<bool>, eight: bool, kernel: &Kernel) -> Array2<f64> {
        let (rows, cols) = mask.dim();
        let connectivity = if eight {
            Connectivity::Eight
        } else {
            Connectivity::Four
        };
        let rings: Vec<Vec<Point2<f64>>> = trace(mask.view(), &TraceOptions { connectivity })
            .into_iter()
            .map(|c| c.points)
            .collect();
        if rings.is_empty() {
            return Array2::zeros((rows, cols));
        }
        AreaSpline::new(rings, kernel.clone())
            .unwrap()
            .sample(&Grid::pixel_centers(cols, rows))
            .unwrap()
    }

    fn masks() -> impl Strategy<Value = Array2<bool>> {
        (1usize..18, 1usize..80, 0.05f64..0.95).prop_flat_map(|(rows, cols, p)| {
            prop::collection::vec(prop::bool::weighted(p), rows * cols)
                .prop_map(move |v| Array2::from_shape_vec((rows, cols), v).unwrap())
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(160))]
        /// Every computed G equals the closed form's to 1e-12, every other pixel has the
        /// closed form's G at 0 or 1 and equal to the mask, and the mask is `{G ≥ 1/2}`;
        /// `None` only at a tie.
        #[test]
        fn equals_the_closed_form(
            mask in masks(),
            eight in any::<bool>(),
            radius in prop::sample::select(vec![0.3, 0.5, 0.75, 0.917, 1.0, 1.2228, 1.5, 1.6304, 2.1739, 3.0, 4.4, 6.2]),
            degree in prop::sample::select(vec![1usize, 2, 3]),
        ) {
            let kernel = Kernel::from_radius(degree, radius).unwrap();
            let g = closed_form(&mask, eight, &kernel);
            let computed = Mutex::new(Array2::from_elem(mask.dim(), f64::NAN));
            let fast = traced_level_mask_with(&mask, eight, &kernel, &|r, c, v| {
                computed.lock().unwrap()[[r, c]] = v;
            });
            let computed = computed.into_inner().unwrap();
            for ((idx, &gv), &cv) in g.indexed_iter().zip(computed.iter()) {
                if cv.is_nan() {
                    if fast.is_some() {
                        prop_assert!((gv - f64::from(u8::from(mask[idx]))).abs() < 1e-12,
                            "pixel {idx:?} skipped with G = {gv}, mask {}", mask[idx]);
                    }
                } else {
                    prop_assert!((gv - cv).abs() < 1e-12, "pixel {idx:?}: closed {gv}, fast {cv}");
                }
            }
            match fast {
                Some(m) => {
                    for (idx, &gv) in g.indexed_iter() {
                        prop_assert_eq!(m[idx], gv >= 0.5, "pixel {:?}: G = {}", idx, gv);
                    }
                }
                None => prop_assert!(g.iter().any(|&v| (v - 0.5).abs() <= 2.0 * TRACED_TIE)),
            }
        }
    }

    #[test]
    fn wide_masks_cross_words_and_bands() {
        // 150 rows (three bands) × 200 columns (four words): a disc, a ring, a diagonal pair
        let (rows, cols) = (150, 200);
        let mut mask = Array2::from_shape_fn((rows, cols), |(r, c)| {
            let (y, x) = (r as f64 - 70.0, c as f64 - 100.0);
            let d = (x * x + y * y).sqrt();
            d < 60.0 && !(20.0..24.0).contains(&d)
        });
        mask[[140, 10]] = true;
        mask[[141, 11]] = true;
        mask[[0, 199]] = true;
        for eight in [false, true] {
            for radius in [0.9171, 2.1739, 5.0] {
                let kernel = Kernel::from_radius(3, radius).unwrap();
                let g = closed_form(&mask, eight, &kernel);
                let fast = traced_level_mask(&mask, eight, &kernel).expect("no tie here");
                let wrong = g
                    .indexed_iter()
                    .filter(|&(idx, &v)| fast[idx] != (v >= 0.5))
                    .count();
                assert_eq!(wrong, 0, "eight {eight}, R {radius}");
            }
        }
    }

    #[test]
    fn large_kernels_are_left_to_the_closed_form_and_any_layout_is_read() {
        let mask = Array2::from_shape_fn((9, 7), |(r, c)| (r * 7 + c) % 5 != 0);
        let kernel = Kernel::from_radius(3, 6.6).unwrap();
        assert!(traced_level_mask(&mask, true, &kernel).is_none());
        let kernel = Kernel::from_radius(3, 2.0).unwrap();
        let t = mask.t().to_owned();
        assert!(t.as_slice().is_none(), "a column-major mask");
        let g = closed_form(&t.as_standard_layout().into_owned(), true, &kernel);
        assert_eq!(
            traced_level_mask(&t, true, &kernel),
            Some(g.mapv(|v| v >= 0.5))
        );
    }
}
