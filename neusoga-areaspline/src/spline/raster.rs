//! Rasters of an area spline: the field and `{G ≥ level}` on a grid, row band by row band,
//! each edge evaluated only within its R-grown band.

use super::edge::{Edge, RowCtx};
use super::mask_rows::MaskRows;
use super::AreaSpline;
use crate::kernel::Bspline1;
use crate::{Field, Grid, SplineError};
use ndarray::Array2;

/// Counters of one raster evaluation ([`AreaSpline::sample_with_stats`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RasterStats {
    /// Number of samples in the grid.
    pub pixels: usize,
    /// Number of exact per-edge evaluations (pixels inside an edge's R-grown band).
    pub direct_evaluations: usize,
    /// Number of per-row constants added to the carry arrays (far-left shortcut).
    pub row_carries: usize,
}

impl RasterStats {
    /// Average number of edges evaluated exactly per pixel.
    pub fn edges_per_pixel(&self) -> f64 {
        if self.pixels == 0 {
            0.0
        } else {
            self.direct_evaluations as f64 / self.pixels as f64
        }
    }
}

impl AreaSpline {
    /// Samples `G` on `grid`, exactly: for each non-horizontal edge only the samples inside
    /// its R-grown band are evaluated; samples further right on those rows receive the
    /// edge's exact far-left constant through a per-row carry and prefix sum (DESIGN §4).
    ///
    /// The result, indexed `[row, col]`, equals point evaluation at
    /// [`Grid::point`]`(row, col)` up to floating-point summation order: each term is
    /// bit-identical, and the sums agree to a few ulps of the number of edges (tested
    /// ≤ 10⁻¹² absolute). Parallel over row bands with the `parallel` feature; the output does
    /// not depend on the number of threads.
    pub fn sample(&self, grid: &Grid) -> Result<Array2<f64>, SplineError> {
        self.sample_with_stats(grid).map(|(a, _)| a)
    }

    /// The super-level set `{G ≥ level}` on `grid`, as a mask indexed `[row, col]`: equal to
    /// `self.sample(grid)?.mapv(|g| g >= level)`, but `G` is evaluated only at the samples that
    /// no edge-free box decides. With `m(t)` the kernel's 1-D mass in `[−t, t]` and
    /// `τ = max(level, 1 − level)`, three boxes are tried around each sample: a square of
    /// half-width δ (`m(δ)² > τ`), a tall rectangle of half-widths `(a, R)` and a wide one of
    /// `(R, a)` (`m(a) > τ`). If one of them meets no edge, the winding number `w` of the rings
    /// is constant on it, and the kernel mass inside it (the tensor kernel's product of 1-D
    /// masses) exceeds τ: `w = 1` gives `G > level`, `w = 0` gives `G < level`. For the cubic
    /// kernel at level 1/2, δ ≈ 0.3 R and a ≈ 0.2 R, so along straight axis-parallel runs even
    /// the samples half a pixel from the boundary are decided (for R < 2.5 px).
    ///
    /// At `level = 1/2` a fourth rule applies (the half-plane rule): if exactly one edge `e`
    /// (of multiplicity ±1) meets the kernel's support square around a sample, the rings
    /// coincide with a half-plane there (edges form closed chains, so `e` crosses the square),
    /// and since the kernel is point-symmetric, the half-plane containing the sample carries
    /// more than half of the mass: `G ≥ 1/2` iff the winding number at the sample is 1. So
    /// along every straight edge only the samples near its ends and near other edges are
    /// evaluated. Samples within `10⁻⁷ R` of the edge's line (ties, `G = 1/2` exactly) are
    /// evaluated.
    ///
    /// At `level = 1/2`, when two to eight edges meet the support square, a fifth rule (the
    /// separation rule) generalises the fourth: if a line at a distance of more than `10⁻⁷ R`
    /// from the sample leaves the sample on one side and every edge's part inside the square
    /// on the other (the candidate line is perpendicular to the direction to the nearest such
    /// part), the winding number is constant on the sample's side, and the other side is a
    /// half-plane not containing the sample, which carries less than half of the mass: again
    /// `G ≥ 1/2` iff the winding number at the sample is 1. Near a polygonal approximation of a
    /// smooth curve only the samples on the concave side within the sagitta of the arc in the
    /// square, and those near sharp corners, remain to be evaluated.
    ///
    /// The work is done row by row on sorted interval lists (winding spans, the unions of the
    /// boxes' Minkowski sums with the edges): no per-sample scratch array and no `f64`
    /// raster; the cost is `O(Σ_e (|Δy| + 2R))` list entries plus the evaluations.
    ///
    /// Precondition for the shortcut: the winding number is 0 or 1 everywhere, as for simple,
    /// pairwise non-crossing rings with holes inside their outer ring (the output of
    /// `neusoga-scalespace`). If a sample has another winding number, or `level` is not in
    /// (0, 1), the mask is computed by thresholding [`AreaSpline::sample`] instead, so the
    /// result is exact in every case where the winding is 0 or 1 at every point within R of
    /// a decided sample.
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use neusoga_areaspline::{AreaSpline, Grid, Kernel};
    /// let square = vec![Point2::new(4.0, 4.0), Point2::new(28.0, 4.0),
    ///                   Point2::new(28.0, 28.0), Point2::new(4.0, 28.0)];
    /// let s = AreaSpline::new(vec![square], Kernel::new(3, 1.0).unwrap()).unwrap();
    /// let grid = Grid::pixel_centers(32, 32);
    /// let mask = s.sample_mask(&grid, 0.5).unwrap();
    /// assert_eq!(mask, s.sample(&grid).unwrap().mapv(|g| g >= 0.5));
    /// ```
    pub fn sample_mask(&self, grid: &Grid, level: f64) -> Result<Array2<bool>, SplineError> {
        self.sample_mask_with_stats(grid, level).map(|(m, _)| m)
    }

    /// [`AreaSpline::sample_mask`] plus counters of the work done: `direct_evaluations` counts
    /// the exact per-edge evaluations (only at the samples that neither a box nor, at level
    /// 1/2, the half-plane rule decides).
    pub fn sample_mask_with_stats(
        &self,
        grid: &Grid,
        level: f64,
    ) -> Result<(Array2<bool>, RasterStats), SplineError> {
        grid.validate()?;
        let k = &*self.kernel.b;
        let (rows, cols) = (grid.rows, grid.cols);
        let target = level.max(1.0 - level);
        let thresholded = |s: &Self| -> Result<(Array2<bool>, RasterStats), SplineError> {
            let (g, stats) = s.sample_with_stats(grid)?;
            Ok((g.mapv(|g| g >= level), stats))
        };
        // kernel mass in [−t, t] (1-D); the 2-D mass of a box is the product (tensor kernel)
        let m1 = |t: f64| k.c(t) - k.c(-t);
        if !(level > 0.0 && level < 1.0 && m1(k.radius) * m1(k.radius) > target) {
            return thresholded(self);
        }
        // smallest t with f(t) > target, by bisection on [0, R], then a safety margin
        let smallest = |f: &dyn Fn(f64) -> f64| {
            let (mut lo, mut hi) = (0.0f64, k.radius);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if f(mid) > target {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            hi * (1.0 + 1e-9) + 1e-12 * k.radius
        };
        // the three edge-free boxes that decide a sample: a square of half-width δ, and a tall
        // and a wide rectangle of half-widths (a, R) and (R, a) (mass m1(a)·1)
        let delta = smallest(&|t| m1(t) * m1(t));
        let a = smallest(&|t| m1(t));
        let full = full_width(k.radius);
        let boxes = [(delta, delta), (a, full), (full, a)];
        let half_plane = level == 0.5;
        let mut out = vec![false; rows * cols];
        const BAND: usize = 32;
        let band_len = BAND * cols;
        let lists = self.band_edges(grid, BAND, full.max(boxes[0].1) * 2.0 + grid.dy, true);
        let work = |(bi, chunk): (usize, &mut [bool])| -> Option<usize> {
            let r0 = bi * BAND;
            self.mask_band(grid, r0, level, &boxes, half_plane, &lists[bi], chunk)
        };
        #[cfg(feature = "parallel")]
        let evaluations: Option<Vec<usize>> = {
            use rayon::prelude::*;
            out.par_chunks_mut(band_len).enumerate().map(work).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let evaluations: Option<Vec<usize>> =
            out.chunks_mut(band_len).enumerate().map(work).collect();
        let Some(evaluations) = evaluations else {
            // a winding number other than 0 or 1: no shortcut
            return thresholded(self);
        };
        let stats = RasterStats {
            pixels: rows * cols,
            direct_evaluations: evaluations.iter().sum(),
            row_carries: 0,
        };
        let mask = Array2::from_shape_vec((rows, cols), out)
            .map_err(|_| grid.error("the grid is too large"))?;
        Ok((mask, stats))
    }

    /// For every band of `band` rows of `grid`, the edges whose y-range grown by `reach` meets
    /// the band's rows: `b.y + reach ≥ y(first row)` and `a.y − reach ≤ y(last row)`, in the
    /// order of their left ends (`xmin`, then index) if `by_x`, so that a row's crossings and
    /// intervals come almost sorted, else in index order. Each edge visits only the bands it
    /// meets (from an estimate of the first, corrected by the same comparisons), not every
    /// band.
    fn band_edges(&self, grid: &Grid, band: usize, reach: f64, by_x: bool) -> Vec<Vec<u32>> {
        let nb = grid.rows.div_ceil(band);
        let ys = |b: usize| {
            (
                grid.y(b * band),
                grid.y(((b + 1) * band).min(grid.rows) - 1),
            )
        };
        let mut lists = vec![Vec::new(); nb];
        let per_band = grid.dy * band as f64;
        for (i, e) in self.edges.iter().enumerate() {
            let (lo, hi) = (e.a[1] - reach, e.b[1] + reach);
            // an estimate of the first band whose last row is at or above `lo`, then corrected
            let t = (lo - grid.y0) / per_band;
            let mut b = if t > 0.0 {
                (t as usize).min(nb - 1) // saturating; NaN was excluded by `t > 0`
            } else {
                0
            };
            while b > 0 && ys(b - 1).1 >= lo {
                b -= 1;
            }
            while b < nb && ys(b).1 < lo {
                b += 1;
            }
            while b < nb {
                let (yb0, yb1) = ys(b);
                if !(hi >= yb0) {
                    break; // every later band starts further up
                }
                if lo <= yb1 {
                    lists[b].push(i as u32);
                }
                b += 1;
            }
        }
        for l in lists.iter_mut().filter(|_| by_x) {
            l.sort_unstable_by(|&i, &j| {
                let (ei, ej) = (&self.edges[i as usize], &self.edges[j as usize]);
                ei.xmin.total_cmp(&ej.xmin).then(i.cmp(&j))
            });
        }
        lists
    }

    /// The rows of [`AreaSpline::sample_mask`] that `out` holds, from row `r0` on: the number of
    /// exact per-edge evaluations, or `None` if a decided sample has a winding number other
    /// than 0 or 1. `band_edges`: the edges that can matter to these rows
    /// ([`AreaSpline::band_edges`]).
    ///
    /// Works row by row on sorted lists, never on per-sample arrays: the crossings of the row
    /// give the winding number as spans (filled into `out`), each box gives the union of the
    /// column intervals its Minkowski sums with the edges cover, and only the samples in the
    /// intersection of the three unions ("near") are looked at one by one.
    fn mask_band(
        &self,
        grid: &Grid,
        r0: usize,
        level: f64,
        boxes: &[(f64, f64); 3],
        half_plane: bool,
        band_edges: &[u32],
        out: &mut [bool],
    ) -> Option<usize> {
        let mut rows = MaskRows::new(self, grid, half_plane);
        let mut evaluations = 0usize;
        for (i, orow) in out.chunks_exact_mut(grid.cols).enumerate() {
            let y = grid.y(r0 + i);
            rows.gather(band_edges, y, boxes);
            rows.fill_winding(orow);
            if !rows.near_is_decided() {
                return None;
            }
            if rows.near.is_empty() || !rows.undecided(y) {
                continue;
            }
            rows.row_contexts(y);
            evaluations += rows.evaluate(orow, level);
        }
        Some(evaluations)
    }

    /// Whether the parts inside the closed square of half-width `half` around `(px, py)` of
    /// the edges `hits` (each of multiplicity ±1) lie in a closed half-plane at a distance of
    /// more than `tol` from the point: the separation rule of [`AreaSpline::sample_mask`].
    ///
    /// The edges are clipped to the square; the candidate line is perpendicular to the
    /// direction from the point to the nearest clipped point, and every clipped end point must
    /// lie beyond it (the clipped segments are convex combinations of their ends).
    pub(super) fn separated(&self, hits: &[u32], px: f64, py: f64, half: f64, tol: f64) -> bool {
        let mut ends = [(0.0f64, 0.0f64); 2 * MAX_SEPARATED];
        let mut n = 0;
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for &ei in hits {
            let e = &self.edges[ei as usize];
            if e.w.abs() != 1.0 {
                return false;
            }
            // Liang–Barsky: a + t (b − a), t ∈ [t0, t1], relative to the point
            let (ax, ay) = (e.a[0] - px, e.a[1] - py);
            let (t0, t1) = {
                let (mut t0, mut t1) = (0.0f64, 1.0f64);
                for (pk, qk) in [
                    (-e.e1, ax + half),
                    (e.e1, half - ax),
                    (-e.e2, ay + half),
                    (e.e2, half - ay),
                ] {
                    if pk == 0.0 {
                        if qk < 0.0 {
                            t1 = -1.0; // parallel to this side and outside it
                        }
                    } else {
                        let t = qk / pk;
                        if pk < 0.0 {
                            t0 = t0.max(t);
                        } else {
                            t1 = t1.min(t);
                        }
                    }
                }
                (t0, t1)
            };
            if !(t0 <= t1) {
                continue; // the coverage was conservative: this edge misses the square
            }
            let (x0, y0) = (ax + t0 * e.e1, ay + t0 * e.e2);
            let (x1, y1) = (ax + t1 * e.e1, ay + t1 * e.e2);
            ends[n] = (x0, y0);
            ends[n + 1] = (x1, y1);
            n += 2;
            // the nearest point of the clipped segment to the sample (the origin)
            let (dx, dy) = (x1 - x0, y1 - y0);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (-(x0 * dx + y0 * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (qx, qy) = (x0 + t * dx, y0 + t * dy);
            let d2 = qx * qx + qy * qy;
            if d2 < best.0 {
                best = (d2, qx, qy);
            }
        }
        if n == 0 {
            return false;
        }
        let d = best.0.sqrt();
        if !(d > tol) {
            return false; // on or next to an edge: a tie is possible
        }
        let (ux, uy) = (best.1 / d, best.2 / d);
        ends[..n].iter().all(|&(x, y)| x * ux + y * uy > tol)
    }

    /// [`AreaSpline::sample`] plus counters of the work done.
    pub fn sample_with_stats(
        &self,
        grid: &Grid,
    ) -> Result<(Array2<f64>, RasterStats), SplineError> {
        grid.validate()?;
        let (rows, cols) = (grid.rows, grid.cols);
        let mut buf = vec![0.0f64; rows * cols];
        const BAND: usize = 16;
        let band_len = BAND * cols;
        // each band's edges in index order (the order of the sums), found once per edge
        let lists = self.band_edges(grid, BAND, self.kernel.radius(), false);
        let work = |(bi, chunk): (usize, &mut [f64])| -> RasterStats {
            let r0 = bi * BAND;
            let nr = chunk.len() / cols;
            self.sample_band(grid, r0, nr, &lists[bi], chunk)
        };
        #[cfg(feature = "parallel")]
        let stats: Vec<RasterStats> = {
            use rayon::prelude::*;
            buf.par_chunks_mut(band_len).enumerate().map(work).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let stats: Vec<RasterStats> = buf.chunks_mut(band_len).enumerate().map(work).collect();
        let mut total = RasterStats {
            pixels: rows * cols,
            ..RasterStats::default()
        };
        for s in stats {
            total.direct_evaluations += s.direct_evaluations;
            total.row_carries += s.row_carries;
        }
        let arr = Array2::from_shape_vec((rows, cols), buf)
            .map_err(|_| grid.error("the grid is too large"))?;
        Ok((arr, total))
    }

    /// Evaluates rows `r0 .. r0 + nr` into `out` (row-major, `nr × cols`). `band_edges`: the
    /// edges whose rows `(a.y − R, b.y + R)` meet these (a generous range, [`RowCtx`] decides),
    /// in index order ([`AreaSpline::band_edges`]).
    fn sample_band(
        &self,
        grid: &Grid,
        r0: usize,
        nr: usize,
        band_edges: &[u32],
        out: &mut [f64],
    ) -> RasterStats {
        let k = &*self.kernel.b;
        let cols = grid.cols;
        let mut carry = vec![0.0f64; nr * cols];
        let mut stats = RasterStats::default();
        for &ei in band_edges {
            let e = &self.edges[ei as usize];
            if !(e.e2 > 0.0) {
                continue;
            }
            edge_rows(k, e, grid, r0, nr, |row, ctx, c_lo, c_far| {
                let base = (row - r0) * cols;
                let orow = &mut out[base..base + cols];
                for c in c_lo..c_far {
                    orow[c] += e.w * ctx.value(k, e, grid.x(c) - e.a[0]);
                }
                stats.direct_evaluations += c_far - c_lo;
                if c_far < cols && ctx.far != 0.0 {
                    carry[base + c_far] += e.w * ctx.far;
                    stats.row_carries += 1;
                }
            });
        }
        for i in 0..nr {
            let base = i * cols;
            let mut acc = 0.0;
            for c in 0..cols {
                acc += carry[base + c];
                out[base + c] += acc;
            }
        }
        stats
    }
}

/// 2⁵²: from here on every `f64` is an integer.
pub(super) const TWO_52: f64 = 4_503_599_627_370_496.0;

/// `⌈v⌉` clamped to `0..=hi` (NaN: 0), without a libm call (the baseline x86-64 target has
/// no rounding instruction; `floor` and `ceil` are function calls there).
#[inline(always)]
pub(super) fn ceil_index(v: f64, hi: usize) -> usize {
    if !(v > 0.0) {
        0
    } else if v >= hi as f64 {
        hi
    } else if v < TWO_52 {
        // 0 < v < 2⁵²: the truncating cast through i64 (one instruction each way) is ⌊v⌋
        let t = v as i64;
        (t + i64::from((t as f64) < v)) as usize
    } else {
        v as usize // an integer already
    }
}

/// `⌊v⌋ + 1` clamped to `0..=hi` (NaN: 0), without a libm call: the first column strictly
/// right of `v` in column units.
#[inline(always)]
pub(super) fn floor_index_after(v: f64, hi: usize) -> usize {
    if !(v >= 0.0) {
        0
    } else if v >= hi as f64 - 1.0 {
        hi
    } else if v < TWO_52 {
        v as i64 as usize + 1
    } else {
        (v + 1.0) as usize // an integer already; the sum rounded as `⌊v⌋ + 1.0` rounds
    }
}

/// The most edges the separation rule of [`AreaSpline::sample_mask`] looks at around one
/// sample (more: the sample is evaluated).
pub(super) const MAX_SEPARATED: usize = 8;

/// `r` with the safety margin of the decided-box test (so that rounding cannot shrink a box).
#[inline]
pub(super) fn full_width(r: f64) -> f64 {
    r * (1.0 + 1e-9) + 1e-12 * r
}

/// For every row of the band `r0 .. r0 + nr` where the non-horizontal edge `e` meets the kernel
/// window: `f(row, context, c_lo, c_far)`, where columns `c_lo .. c_far` need the direct
/// evaluation and columns from `c_far` on receive the exact far-left constant `context.far`.
#[inline]
pub(super) fn edge_rows(
    k: &Bspline1,
    e: &Edge,
    grid: &Grid,
    r0: usize,
    nr: usize,
    mut f: impl FnMut(usize, &RowCtx, usize, usize),
) {
    let r = k.radius;
    let lo = (((e.a[1] - r - grid.y0) / grid.dy).floor() - 1.0).max(r0 as f64);
    let hi = (((e.b[1] + r - grid.y0) / grid.dy).ceil() + 1.0).min((r0 + nr - 1) as f64);
    if !(lo <= hi) {
        return;
    }
    for row in lo as usize..=hi as usize {
        let beta = grid.y(row) - e.a[1];
        let Some(ctx) = RowCtx::new(k, e, beta) else {
            continue;
        };
        let (c_lo, c_far) = row_columns(k, e, grid, &ctx);
        f(row, &ctx, c_lo, c_far);
    }
}

/// For the row context `ctx` of edge `e`: `(c_lo, c_far)`, the first column that is not
/// far-right and the first column that is far-left (at least `c_lo`).
#[inline]
pub(super) fn row_columns(k: &Bspline1, e: &Edge, grid: &Grid, ctx: &RowCtx) -> (usize, usize) {
    let r = k.radius;
    let cols = grid.cols;
    let alpha_of = |c: usize| grid.x(c) - e.a[0];
    let (ox0, ox1) = ctx.xs(e, 0.0);
    let off_min = ox0.min(ox1);
    let off_max = ox0.max(ox1);
    let c_lo = first_col(cols, (e.a[0] - r - off_max - grid.x0) / grid.dx, |c| {
        !ctx.is_far_right(e, alpha_of(c), r)
    });
    let c_far = first_col(cols, (e.a[0] + r - off_min - grid.x0) / grid.dx, |c| {
        ctx.is_far_left(e, alpha_of(c), r)
    })
    .max(c_lo);
    (c_lo, c_far)
}

/// Sorts `v` (half-open column intervals) and writes their union to `out`, merging
/// overlapping and touching intervals.
pub(super) fn union_into(v: &mut [(usize, usize)], out: &mut Vec<(usize, usize)>) {
    out.clear();
    v.sort_unstable();
    for &(a, b) in v.iter() {
        match out.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
}

/// The intersection of two sorted lists of disjoint half-open intervals, into `out`.
pub(super) fn intersect_into(
    x: &[(usize, usize)],
    y: &[(usize, usize)],
    out: &mut Vec<(usize, usize)>,
) {
    out.clear();
    let (mut i, mut j) = (0, 0);
    while i < x.len() && j < y.len() {
        let a = x[i].0.max(y[j].0);
        let b = x[i].1.min(y[j].1);
        if a < b {
            out.push((a, b));
        }
        if x[i].1 < y[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
}

/// The first column `c ∈ [0, cols]` where the monotone predicate `pred` (false … false
/// true … true) holds, starting the search from the estimate `est`; `cols` if none.
#[inline]
pub(super) fn first_col(cols: usize, est: f64, pred: impl Fn(usize) -> bool) -> usize {
    let mut c = ceil_index(est, cols);
    // the estimate is almost always right: check it before searching (the search loops are
    // vectorised by the compiler, with a high start-up cost)
    if c < cols && pred(c) && (c == 0 || !pred(c - 1)) {
        return c;
    }
    while c > 0 && pred(c - 1) {
        c -= 1;
    }
    while c < cols && !pred(c) {
        c += 1;
    }
    c
}

/// Samples any [`Field`] on `grid` point by point (parallel with the `parallel` feature),
/// indexed `[row, col]`. For an [`AreaSpline`] prefer [`AreaSpline::sample`], which is much
/// faster.
pub fn sample_field<F: Field + Sync + ?Sized>(
    field: &F,
    grid: &Grid,
) -> Result<Array2<f64>, SplineError> {
    grid.validate()?;
    let (rows, cols) = (grid.rows, grid.cols);
    let mut buf = vec![0.0f64; rows * cols];
    let work = |(r, row): (usize, &mut [f64])| {
        for (c, v) in row.iter_mut().enumerate() {
            *v = field.value(grid.point(r, c));
        }
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        buf.par_chunks_mut(cols).enumerate().for_each(work);
    }
    #[cfg(not(feature = "parallel"))]
    buf.chunks_mut(cols).enumerate().for_each(work);
    Array2::from_shape_vec((rows, cols), buf).map_err(|_| SplineError::Grid {
        reason: "the grid is too large",
        x0: grid.x0,
        y0: grid.y0,
        dx: grid.dx,
        dy: grid.dy,
        cols,
        rows,
    })
}
