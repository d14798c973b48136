//! Structural cores: plateau-aware local maxima of the EDT with threshold and suppression.

use std::collections::HashMap;

use ndarray::{ArrayView2, CowArray, Ix2};
use serde::{Deserialize, Serialize};

/// A local maximum of a distance raster: one per plateau of equal maxima.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// `[row, col]` of the plateau's most central pixel (closest to the plateau's centroid,
    /// raster-first on ties).
    pub pixel: [usize; 2],
    /// The maximum value.
    pub value: f32,
    /// Number of pixels in the plateau (1 for a strict maximum).
    pub plateau: usize,
}

/// A structural core: the centre of a maximal inscribed disc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Core {
    /// Centre `[x, y]` in pixel coordinates (the pixel centre, `(col + 0.5, row + 0.5)`).
    pub center: [f64; 2],
    /// `[row, col]` of the core pixel.
    pub pixel: [usize; 2],
    /// Radius of the inscribed disc: the EDT value at the core, in pixels.
    pub radius: f64,
    /// Component the core belongs to.
    pub component: usize,
}

/// The centre `[x, y]` of pixel `[row, col]`.
pub fn pixel_center(pixel: [usize; 2]) -> [f64; 2] {
    [pixel[1] as f64 + 0.5, pixel[0] as f64 + 0.5]
}

/// Plateau-aware local maxima of `values` under 8-neighbourhood: every pixel `p` with
/// `values[p] > 0`, `values[p] >= min_value` and no 8-neighbour greater than `values[p]`, where
/// a connected (8-neighbour) plateau of equal values counts once, and only if no pixel of the
/// plateau has a greater neighbour. Pixels outside the raster never block a maximum; NaN is
/// never a maximum and never blocks one.
///
/// Output in raster order of the plateaus' first pixels.
///
/// ```
/// use ndarray::array;
/// use neusoga_topo::local_maxima;
/// let d = array![[1.0f32, 2.0, 2.0, 1.0, 0.0], [1.0, 1.0, 1.0, 0.0, 3.0]];
/// let p = local_maxima(d.view(), 0.0);
/// assert_eq!(p.len(), 2); // the plateau {2, 2} and the 3
/// assert_eq!((p[0].pixel, p[0].plateau), ([0, 1], 2));
/// assert_eq!(p[1].pixel, [1, 4]);
/// ```
pub fn local_maxima(values: ArrayView2<f32>, min_value: f32) -> Vec<Peak> {
    local_maxima_in_bands(values, min_value, 64)
}

/// [`local_maxima`] with the rows scanned in bands of `band` rows (scanned independently, in
/// parallel for large rasters).
fn local_maxima_in_bands(values: ArrayView2<f32>, min_value: f32, band: usize) -> Vec<Peak> {
    let std: CowArray<f32, Ix2> = values.as_standard_layout();
    let (rows, cols) = std.dim();
    let Some(data) = std.as_slice() else {
        return Vec::new();
    };
    let thr = if min_value > 0.0 { min_value } else { 0.0 };
    if rows == 0 || cols == 0 {
        return Vec::new();
    }
    // Row bands scanned independently (each reads one row beyond its ends), concatenated in
    // order: the same raster order as one scan.
    let band = band.max(1);
    let scan = |b: usize| scan_rows(data, rows, cols, thr, b * band, ((b + 1) * band).min(rows));
    let bands = rows.div_ceil(band);
    #[cfg(feature = "parallel")]
    let found: Vec<(Vec<Peak>, Vec<usize>)> = {
        use rayon::prelude::*;
        if rows * cols >= 1 << 16 {
            (0..bands).into_par_iter().map(scan).collect()
        } else {
            (0..bands).map(scan).collect()
        }
    };
    #[cfg(not(feature = "parallel"))]
    let found: Vec<(Vec<Peak>, Vec<usize>)> = (0..bands).map(scan).collect();
    let mut peaks = Vec::new();
    let mut flat: Vec<usize> = Vec::new();
    for (p, f) in found {
        peaks.extend(p);
        flat.extend(f);
    }
    if !flat.is_empty() {
        resolve_plateaus(data, rows, cols, &flat, &mut peaks);
        peaks.sort_by_key(|p| (p.pixel[0], p.pixel[1]));
    }
    peaks
}

/// The candidates of rows `r0..r1` (`r0 < r1 <= rows`): strict maxima as peaks, pixels with
/// an equal neighbour (possible plateaus) as flat indices, both in raster order. Only the
/// columns that hold a positive value in these rows are scanned (a candidate is positive), so
/// the empty canvas around an object costs one vectorised test per 32 pixels of its margins.
fn scan_rows(
    data: &[f32],
    rows: usize,
    cols: usize,
    thr: f32,
    r0: usize,
    r1: usize,
) -> (Vec<Peak>, Vec<usize>) {
    let mut peaks = Vec::new();
    let mut flat: Vec<usize> = Vec::new();
    let row = |r: usize| &data[r * cols..(r + 1) * cols];
    let Some((lo, hi)) = positive_span(data, cols, r0, r1) else {
        return (peaks, flat);
    };
    // Separable 3×3 maximum: horizontal maxima of the rows above, at and below `r`, rolled,
    // over the window of the candidate columns and one more on each side (within the raster;
    // a window's end column is never a candidate unless it is the raster's).
    let (w0, w1) = (lo.saturating_sub(1), (hi + 1).min(cols));
    let win = |r: usize| &row(r)[w0..w1];
    let wn = w1 - w0;
    let mut hu = vec![f32::NEG_INFINITY; wn];
    let mut hc = vec![f32::NEG_INFINITY; wn];
    let mut hd = vec![f32::NEG_INFINITY; wn];
    if r0 > 0 {
        hmax3(win(r0 - 1), &mut hu);
    }
    hmax3(win(r0), &mut hc);
    if r0 + 1 < rows {
        hmax3(win(r0 + 1), &mut hd);
    }
    const BLOCK: usize = 32;
    // the candidate test; false for NaN (f32::max ignores NaN neighbours)
    let keep =
        |v: f32, h: f32, u: f32, d: f32| (v >= h) & (v >= u) & (v >= d) & (v > 0.0) & (v >= thr);
    // the candidate columns, as window indices a..b
    let (a, b) = (lo - w0, hi - w0);
    let whole = a + (b - a) / BLOCK * BLOCK;
    for r in r0..r1 {
        let cur = win(r);
        let mut found = |j0: usize, j1: usize| {
            for j in j0..j1 {
                if !keep(cur[j], hc[j], hu[j], hd[j]) {
                    continue;
                }
                let (c, v) = (w0 + j, cur[j]);
                if has_equal_neighbour(data, rows, cols, r, c, v) {
                    flat.push(r * cols + c);
                } else {
                    peaks.push(Peak {
                        pixel: [r, c],
                        value: v,
                        plateau: 1,
                    });
                }
            }
        };
        // Most blocks hold no candidate: one branch-free test per block (fixed-size chunks,
        // so that it unrolls and vectorises).
        let blocks = cur[a..whole]
            .chunks_exact(BLOCK)
            .zip(hc[a..whole].chunks_exact(BLOCK))
            .zip(
                hu[a..whole]
                    .chunks_exact(BLOCK)
                    .zip(hd[a..whole].chunks_exact(BLOCK)),
            );
        for (k, ((v, h), (u, d))) in blocks.enumerate() {
            let mut any = false;
            for j in 0..BLOCK {
                any |= keep(v[j], h[j], u[j], d[j]);
            }
            if any {
                found(a + k * BLOCK, a + (k + 1) * BLOCK);
            }
        }
        found(whole, b);
        std::mem::swap(&mut hu, &mut hc);
        std::mem::swap(&mut hc, &mut hd);
        if r + 2 < rows {
            hmax3(win(r + 2), &mut hd);
        } else {
            hd.fill(f32::NEG_INFINITY);
        }
    }
    (peaks, flat)
}

/// The columns `lo..hi` that span every positive value of the rows `r0..r1` of the row-major
/// raster `data` of `cols` columns (`None` without one). Each row is searched only outside
/// the span found so far, 32 values per vectorised test.
fn positive_span(data: &[f32], cols: usize, r0: usize, r1: usize) -> Option<(usize, usize)> {
    const BLOCK: usize = 32;
    let positive = |b: &[f32]| b.iter().fold(false, |a, &v| a | (v > 0.0));
    let (mut lo, mut hi) = (cols, 0);
    for r in r0..r1 {
        let x = &data[r * cols..(r + 1) * cols];
        let head = &x[..lo];
        if let Some((k, b)) = head.chunks(BLOCK).enumerate().find(|(_, b)| positive(b)) {
            lo = k * BLOCK + b.iter().position(|&v| v > 0.0).unwrap_or(0);
        }
        let from = hi.max(lo);
        let tail = &x[from..];
        if let Some((k, b)) = tail
            .chunks(BLOCK)
            .enumerate()
            .rev()
            .find(|(_, b)| positive(b))
        {
            hi = from + k * BLOCK + b.iter().rposition(|&v| v > 0.0).unwrap_or(0) + 1;
        }
    }
    (lo < hi).then_some((lo, hi))
}

/// `out[c] = max(row[c-1], row[c], row[c+1])` (existing neighbours only, NaN ignored: a
/// window of NaN only gives −∞, so that NaN never blocks a maximum).
fn hmax3(row: &[f32], out: &mut [f32]) {
    let n = row.len();
    if n == 1 {
        out[0] = if row[0].is_nan() {
            f32::NEG_INFINITY
        } else {
            row[0]
        };
        return;
    }
    // NaN compares false: `m` starts at −∞ and only takes greater values
    let mx = |a: f32, b: f32| if b > a { b } else { a };
    let ninf = f32::NEG_INFINITY;
    out[0] = mx(mx(ninf, row[0]), row[1]);
    for (o, ((&a, &b), &c)) in out[1..n - 1]
        .iter_mut()
        .zip(row.iter().zip(&row[1..]).zip(&row[2..]))
    {
        *o = mx(mx(mx(ninf, a), b), c);
    }
    out[n - 1] = mx(mx(ninf, row[n - 2]), row[n - 1]);
}

/// Whether an 8-neighbour of `(r, c)` equals `v`.
fn has_equal_neighbour(data: &[f32], rows: usize, cols: usize, r: usize, c: usize, v: f32) -> bool {
    for rr in r.saturating_sub(1)..(r + 2).min(rows) {
        for cc in c.saturating_sub(1)..(c + 2).min(cols) {
            if (rr, cc) != (r, c) && data[rr * cols + cc] == v {
                return true;
            }
        }
    }
    false
}

/// Flood every plateau that contains a candidate (a pixel with no greater neighbour and an equal
/// one); keep it when none of its pixels has a greater neighbour.
fn resolve_plateaus(data: &[f32], rows: usize, cols: usize, flat: &[usize], out: &mut Vec<Peak>) {
    let mut seen = vec![false; rows * cols];
    let mut stack = Vec::new();
    let mut members = Vec::new();
    for &start in flat {
        if seen[start] {
            continue;
        }
        let v = data[start];
        let mut is_max = true;
        members.clear();
        stack.clear();
        stack.push(start);
        seen[start] = true;
        while let Some(i) = stack.pop() {
            members.push(i);
            let (r, c) = (i / cols, i % cols);
            for rr in r.saturating_sub(1)..(r + 2).min(rows) {
                for cc in c.saturating_sub(1)..(c + 2).min(cols) {
                    let j = rr * cols + cc;
                    let w = data[j];
                    if w > v {
                        is_max = false;
                    } else if w == v && !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        if !is_max {
            continue;
        }
        let n = members.len() as f64;
        let (mut sr, mut sc) = (0.0, 0.0);
        for &i in &members {
            sr += (i / cols) as f64;
            sc += (i % cols) as f64;
        }
        let (mr, mc) = (sr / n, sc / n);
        let mut best = usize::MAX;
        let mut best_d = f64::INFINITY;
        for &i in &members {
            let dr = (i / cols) as f64 - mr;
            let dc = (i % cols) as f64 - mc;
            let d = dr * dr + dc * dc;
            if d < best_d || (d == best_d && i < best) {
                best_d = d;
                best = i;
            }
        }
        out.push(Peak {
            pixel: [best / cols, best % cols],
            value: v,
            plateau: members.len(),
        });
    }
}

/// Multi-level grid of kept cores for the suppression queries: a kept core with reach `e`
/// (`max(min_distance, radius)`) lives on level `k` with `base·2^k <= e < base·2^(k+1)`, in a grid
/// of cell size `base·2^(k+1)`, so a query inspects 3×3 cells per level.
struct Suppressor {
    base: f64,
    levels: Vec<HashMap<(i64, i64), Vec<usize>>>,
}

impl Suppressor {
    fn new(base: f64) -> Self {
        Self {
            base: base.max(1.0),
            levels: Vec::new(),
        }
    }

    fn level_of(&self, reach: f64) -> usize {
        let q = (reach / self.base).max(1.0);
        (q.log2().floor() as usize).min(60)
    }

    fn cell(&self, level: usize, p: [f64; 2]) -> (i64, i64) {
        let size = self.base * (1u64 << (level + 1)) as f64;
        ((p[0] / size).floor() as i64, (p[1] / size).floor() as i64)
    }

    fn insert(&mut self, idx: usize, p: [f64; 2], reach: f64) {
        let l = self.level_of(reach);
        while self.levels.len() <= l {
            self.levels.push(HashMap::new());
        }
        let key = self.cell(l, p);
        self.levels[l].entry(key).or_default().push(idx);
    }

    /// Whether some kept core (same component) has `p` strictly within its reach.
    fn covered(&self, p: [f64; 2], component: usize, kept: &[(Core, f64)]) -> bool {
        for (l, grid) in self.levels.iter().enumerate() {
            let (cx, cy) = self.cell(l, p);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if let Some(v) = grid.get(&(cx + dx, cy + dy)) {
                        for &i in v {
                            let (k, reach) = &kept[i];
                            if k.component != component {
                                continue;
                            }
                            let ex = k.center[0] - p[0];
                            let ey = k.center[1] - p[1];
                            if ex * ex + ey * ey < reach * reach {
                                return true;
                            }
                        }
                    }
                }
            }
        }
        false
    }
}

/// Parameters of [`select_cores`] (a subset of [`crate::TopologyOptions`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CoreParams {
    pub min_distance: f64,
    pub threshold: f64,
    pub suppress_inside: bool,
}

/// Greedy selection from plateau-aware maxima: candidates sorted by radius (descending, then
/// raster order); a candidate is dropped when a kept core of its component lies closer than
/// `min_distance`, or (with `suppress_inside`) when its centre lies inside a kept core's disc
/// (kept cores are never smaller); candidates below `threshold × largest radius` are dropped
/// except the deepest of each component, so every component keeps one core.
pub(crate) fn select_cores(
    peaks: &[Peak],
    n_components: usize,
    component_of: impl Fn([usize; 2]) -> Option<usize>,
    params: CoreParams,
) -> Vec<Core> {
    let mut cand: Vec<Core> = peaks
        .iter()
        .filter_map(|p| {
            component_of(p.pixel).map(|component| Core {
                center: pixel_center(p.pixel),
                pixel: p.pixel,
                radius: p.value as f64,
                component,
            })
        })
        .collect();
    cand.sort_by(|a, b| {
        b.radius
            .total_cmp(&a.radius)
            .then(a.pixel[0].cmp(&b.pixel[0]))
            .then(a.pixel[1].cmp(&b.pixel[1]))
    });
    let largest = cand.first().map_or(0.0, |c| c.radius);
    let thr = params.threshold * largest;
    let mut kept: Vec<(Core, f64)> = Vec::new();
    let mut has_core = vec![false; n_components];
    let mut grid = Suppressor::new(params.min_distance);
    for c in cand {
        let first_of_component = !has_core.get(c.component).copied().unwrap_or(true);
        if !first_of_component {
            if c.radius < thr {
                continue;
            }
            if grid.covered(c.center, c.component, &kept) {
                continue;
            }
        }
        let reach = if params.suppress_inside {
            params.min_distance.max(c.radius)
        } else {
            params.min_distance
        };
        if let Some(h) = has_core.get_mut(c.component) {
            *h = true;
        }
        if reach > 0.0 {
            grid.insert(kept.len(), c.center, reach);
        }
        kept.push((c, reach));
    }
    let mut out: Vec<Core> = kept.into_iter().map(|(c, _)| c).collect();
    out.sort_by(|a, b| {
        a.component
            .cmp(&b.component)
            .then(b.radius.total_cmp(&a.radius))
            .then(a.pixel[0].cmp(&b.pixel[0]))
            .then(a.pixel[1].cmp(&b.pixel[1]))
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;
    use proptest::prelude::*;

    /// Local maxima by definition: flood every pixel's plateau.
    fn brute(d: &Array2<f32>, thr: f32) -> Vec<(usize, usize, u32, usize)> {
        let (rows, cols) = d.dim();
        let data = d.as_slice().unwrap();
        let mut out = Vec::new();
        let mut done = vec![false; rows * cols];
        for start in 0..rows * cols {
            let v = data[start];
            if done[start] || v.is_nan() || !(v > 0.0 && v >= thr) {
                continue;
            }
            let (mut members, mut stack, mut is_max) = (vec![], vec![start], true);
            done[start] = true;
            while let Some(i) = stack.pop() {
                members.push(i);
                let (r, c) = ((i / cols) as isize, (i % cols) as isize);
                for dr in -1..=1isize {
                    for dc in -1..=1isize {
                        let (rr, cc) = (r + dr, c + dc);
                        if rr < 0 || cc < 0 || rr >= rows as isize || cc >= cols as isize {
                            continue;
                        }
                        let j = rr as usize * cols + cc as usize;
                        if data[j] > v {
                            is_max = false;
                        } else if data[j] == v && !done[j] {
                            done[j] = true;
                            stack.push(j);
                        }
                    }
                }
            }
            if is_max {
                let mut one = Vec::new();
                resolve_plateaus(data, rows, cols, &[members[0]], &mut one);
                let p = one[0];
                out.push((p.pixel[0], p.pixel[1], v.to_bits(), members.len()));
            }
        }
        out.sort_unstable();
        out
    }

    fn levels_array(rows: usize, cols: usize, seed: u64, levels: u32, nan: bool) -> Array2<f32> {
        let mut st = seed | 1;
        Array2::from_shape_fn((rows, cols), |_| {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            let k = (st >> 40) as u32 % (levels + 1);
            if nan && k == levels {
                f32::NAN
            } else {
                k as f32
            }
        })
    }

    fn found(d: &Array2<f32>, thr: f32) -> Vec<(usize, usize, u32, usize)> {
        let mut got: Vec<_> = local_maxima(d.view(), thr)
            .iter()
            .map(|p| (p.pixel[0], p.pixel[1], p.value.to_bits(), p.plateau))
            .collect();
        got.sort_unstable();
        got
    }

    /// Large enough for the parallel row bands (plateaus cross the band boundaries).
    #[test]
    fn banded_scan_matches_the_definition() {
        for (seed, levels) in [(7u64, 2u32), (8, 3), (9, 6)] {
            let d = levels_array(301, 233, seed, levels, seed == 8);
            assert_eq!(found(&d, 0.0), brute(&d, 0.0), "seed {seed}");
        }
    }

    /// A lone maximum at every column (and so at every position of a block and of the tail
    /// after the last whole block) is found.
    #[test]
    fn a_lone_maximum_is_found_at_every_column() {
        for cols in [1usize, 31, 32, 33, 64, 97] {
            for peak in 0..cols {
                let d = Array2::from_shape_fn((3, cols), |(r, c)| {
                    1000.0 - (r.abs_diff(1) + c.abs_diff(peak)) as f32
                });
                let p = local_maxima(d.view(), 0.0);
                assert_eq!(p.len(), 1, "cols {cols}, peak {peak}");
                assert_eq!((p[0].pixel, p[0].plateau), ([1, peak], 1));
            }
        }
    }

    proptest! {
        /// Tall arrays: several row bands.
        #[test]
        fn tall_arrays_match_the_definition(
            rows in 60usize..200, cols in 1usize..20, seed in any::<u64>(), levels in 1u32..4,
        ) {
            let d = levels_array(rows, cols, seed, levels, false);
            prop_assert_eq!(found(&d, 0.0), brute(&d, 0.0));
        }

        /// The blocked scan finds exactly the plateaus the definition gives (values from a small
        /// set, so that plateaus and ties are common; widths across several 32-pixel blocks).
        #[test]
        fn local_maxima_match_the_definition(
            rows in 1usize..12, cols in 1usize..140, seed in any::<u64>(), levels in 1u32..6,
            thr in 0.0f32..3.0, nan in any::<bool>(),
        ) {
            let mut st = seed | 1;
            let d = Array2::from_shape_fn((rows, cols), |_| {
                st ^= st << 13;
                st ^= st >> 7;
                st ^= st << 17;
                let k = (st >> 40) as u32 % (levels + 1);
                if nan && k == levels { f32::NAN } else { k as f32 }
            });
            let mut got: Vec<_> = local_maxima(d.view(), thr)
                .iter()
                .map(|p| (p.pixel[0], p.pixel[1], p.value.to_bits(), p.plateau))
                .collect();
            got.sort_unstable();
            prop_assert_eq!(got, brute(&d, thr));
        }

        /// The same on rasters whose positive values lie within a different span of columns
        /// in every row, with zeros or negative values around (an EDT on a canvas, or a
        /// signed distance), in bands of any height: each band scans only the columns holding
        /// its positive values, which must not change the answer.
        #[test]
        fn local_maxima_within_margins_match_the_definition(
            rows in 1usize..70, cols in 1usize..140, seed in any::<u64>(), levels in 1u32..5,
            negative in any::<bool>(), band in 1usize..9,
        ) {
            let mut st = seed | 1;
            let mut next = move || {
                st ^= st << 13;
                st ^= st >> 7;
                st ^= st << 17;
                st >> 11
            };
            let spans: Vec<(usize, usize)> = (0..rows)
                .map(|_| {
                    let a = next() as usize % (cols + 1);
                    (a, a + next() as usize % (cols + 1 - a))
                })
                .collect();
            let d = Array2::from_shape_fn((rows, cols), |(r, c)| {
                let k = next() as u32 % (levels + 1);
                if c >= spans[r].0 && c < spans[r].1 {
                    k as f32
                } else if negative {
                    -(k as f32)
                } else {
                    0.0
                }
            });
            let mut got: Vec<_> = local_maxima_in_bands(d.view(), 0.0, band)
                .iter()
                .map(|p| (p.pixel[0], p.pixel[1], p.value.to_bits(), p.plateau))
                .collect();
            got.sort_unstable();
            prop_assert_eq!(got, brute(&d, 0.0));
        }
    }
}
