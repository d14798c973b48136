//! The deepest pixels of a region: the largest distance of the transform over a set of pixel
//! runs, without enveloping the rows that cannot hold it.
//!
//! Every distance is at most the pixel's vertical distance `g` to the nearest background pixel
//! of its column (pass 1 of the transform), and at most its distance `h` to the background
//! pixels just outside its run (a hole's runs are bounded by them), so a row whose region
//! pixels all have `min(g, h)` below the largest distance found so far cannot hold a larger
//! one (`h` keeps out most rows across a long arm of a hole, whose `g` is the arm's length).
//! Pass 1 runs on the whole mask; the rows are then enveloped (pass 2) in decreasing order of
//! that bound until the bound falls below the best distance. Along one envelope segment the squared distance
//! `(x − s)² + g(s)²` is convex in `x`, so its largest value over an interval is at an end,
//! and the pixels that attain it lie at the ends too.

use ndarray::ArrayView2;

use crate::core::{row_pass, Params, Scratch, Segments, BIG};
use crate::EdtError;

/// The largest distance over a region of a mask and every pixel that attains it
/// ([`deepest`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Deepest {
    /// The largest distance, exactly as [`crate::distance_transform`] gives it (`f32`; `+∞`
    /// when the mask has no background pixel).
    pub distance: f32,
    /// Every pixel of the region at that distance, `[row, col]`, in raster order.
    pub pixels: Vec<[usize; 2]>,
}

/// The largest value of [`crate::distance_transform`]`(mask)` over the pixels of `runs`, and
/// every pixel of them where it is attained, without computing the transform of the rows that
/// cannot hold it (unit spacing, the outside not background, as `distance_transform`).
///
/// `runs` are `[row, start, end]`: the pixels `start..end` of row `row`, sorted by row and
/// then by start, non-empty and not overlapping (a region given as runs, such as a hole of a
/// labelling). `Ok(None)` when `runs` is empty.
///
/// This is what the deepest point of a region (the centre of its largest inscribed disc)
/// needs: for a compact region, most of its rows are never enveloped.
///
/// ```
/// use ndarray::Array2;
/// // a 7×9 background window around a 5×7 hole (the foreground frame is `false`)
/// let mask = Array2::from_shape_fn((7, 9), |(r, c)| r > 0 && r < 6 && c > 0 && c < 8);
/// let runs: Vec<[usize; 3]> = (1..6).map(|r| [r, 1, 8]).collect();
/// let d = neusoga_edt::deepest(mask.view(), &runs)?.expect("a region");
/// assert_eq!(d.distance, 3.0);
/// assert_eq!(d.pixels, vec![[3, 3], [3, 4], [3, 5]]);
/// # Ok::<(), neusoga_edt::EdtError>(())
/// ```
///
/// # Errors
/// [`EdtError::InvalidRun`] for a run that is empty, lies outside the mask, or is not after
/// the run before it.
pub fn deepest(
    mask: ArrayView2<'_, bool>,
    runs: &[[usize; 3]],
) -> Result<Option<Deepest>, EdtError> {
    let (nr, nc) = mask.dim();
    let mut prev: Option<[usize; 3]> = None;
    for &run in runs {
        let [row, start, end] = run;
        let after = prev.is_none_or(|[pr, _, pe]| row > pr || (row == pr && start >= pe));
        if !(row < nr && start < end && end <= nc && after) {
            return Err(EdtError::InvalidRun {
                row,
                start,
                end,
                rows: nr,
                cols: nc,
            });
        }
        prev = Some(run);
    }
    if runs.is_empty() {
        return Ok(None);
    }
    let owned;
    let m: &[bool] = match mask.as_slice() {
        Some(s) => s,
        None => {
            owned = mask.as_standard_layout().into_owned();
            owned.as_slice().unwrap_or(&[])
        }
    };

    // pass 1: g = rows to the nearest background pixel of the column (BIG: none)
    let mut g = vec![0u32; nr * nc];
    for r in 0..nr {
        let (done, rest) = g.split_at_mut(r * nc);
        let cur = &mut rest[..nc];
        let mrow = &m[r * nc..(r + 1) * nc];
        if r == 0 {
            for (o, &v) in cur.iter_mut().zip(mrow) {
                *o = BIG * u32::from(v);
            }
        } else {
            let above = &done[(r - 1) * nc..];
            for ((o, &a), &v) in cur.iter_mut().zip(above).zip(mrow) {
                // (branch-free, so that the loop vectorises)
                *o = (a + 1).min(BIG) * u32::from(v);
            }
        }
    }
    for r in (0..nr.saturating_sub(1)).rev() {
        let (cur, below) = g[r * nc..].split_at_mut(nc);
        for (o, &b) in cur.iter_mut().zip(&below[..nc]) {
            *o = (*o).min(b + 1);
        }
    }

    // the rows of the region, with their bound: the largest over their runs' pixels of
    // min(g, h), h the distance to the background pixels just outside the run (both are
    // distances to a background pixel, so neither is below the pixel's distance)
    let mut rows: Vec<(u32, usize, std::ops::Range<usize>)> = Vec::new();
    let mut k = 0;
    while k < runs.len() {
        let row = runs[k][0];
        let first = k;
        while k < runs.len() && runs[k][0] == row {
            k += 1;
        }
        let mrow = &m[row * nc..(row + 1) * nc];
        let grow = &g[row * nc..(row + 1) * nc];
        rows.push((row_bound(mrow, grow, &runs[first..k]), row, first..k));
    }
    // largest bound first (then raster order)
    rows.sort_by(|x, y| y.0.cmp(&x.0).then(x.1.cmp(&y.1)));

    let p = Params::new(1.0, 1.0, false).resolved(nr, nc);
    let mut sc = Scratch::for_params(nc, &p);
    let mut best = MaxRow {
        runs: &[],
        next: 0,
        row: 0,
        best: f32::NEG_INFINITY,
        pixels: Vec::new(),
    };
    for (bound, row, range) in rows {
        // no distance of the row exceeds its bound (+∞ without background in a column)
        let b = if bound >= BIG {
            f32::INFINITY
        } else {
            bound as f32
        };
        if b < best.best {
            break;
        }
        best.runs = &runs[range];
        best.next = 0;
        best.row = row;
        row_pass(&g[row * nc..(row + 1) * nc], &p, &mut sc, &mut best);
    }
    let mut pixels = best.pixels;
    pixels.sort_unstable();
    Ok(Some(Deepest {
        distance: best.best,
        pixels,
    }))
}

/// The largest `min(g(x), h(x))` over the pixels of `runs` (one row's), where `g` is the row's
/// column distances and `h(x)` the distance from `x` to the nearer of the `false` pixels of
/// `mrow` just left and just right of its run (`BIG` on a side without one; for a hole's runs
/// both are there): a bound on every distance of the runs.
fn row_bound(mrow: &[bool], g: &[u32], runs: &[[usize; 3]]) -> u32 {
    let nc = mrow.len();
    let mut bound = 0u32;
    for &[_, a, b] in runs {
        let left = a > 0 && !mrow[a - 1];
        let right = b < nc && !mrow[b];
        // h at the run's first pixel from each side, then one step per pixel
        let dl0 = if left { 1 } else { BIG };
        let dr0 = if right {
            (b - a) as u32
        } else {
            BIG + (b - a) as u32
        };
        let run_max = g[a..b]
            .iter()
            .zip(0u32..)
            .map(|(&gv, j)| gv.min(dl0.saturating_add(j)).min(dr0 - j))
            .fold(0, u32::max);
        bound = bound.max(run_max);
    }
    bound
}

/// The largest distance over the runs of the enveloped rows, and its pixels.
struct MaxRow<'a> {
    /// This row's runs, `[row, start, end]`, left to right.
    runs: &'a [[usize; 3]],
    /// The first run not left of the pieces seen so far.
    next: usize,
    row: usize,
    best: f32,
    pixels: Vec<[usize; 2]>,
}

impl MaxRow<'_> {
    /// The pixels `x0..x1` of the row have distance `value(x)`, quasi-convex in `x` (its
    /// largest values over an interval lie at the interval's ends).
    #[inline(always)]
    fn piece(&mut self, x0: usize, x1: usize, value: impl Fn(usize) -> f32) {
        let mut k = self.next;
        while k < self.runs.len() && self.runs[k][2] <= x0 {
            k += 1;
        }
        self.next = k;
        while k < self.runs.len() && self.runs[k][1] < x1 {
            let (a, b) = (self.runs[k][1].max(x0), self.runs[k][2].min(x1));
            let top = value(a).max(value(b - 1));
            if top >= self.best {
                if top > self.best {
                    self.best = top;
                    self.pixels.clear();
                }
                // the pixels at `top`: from either end inwards
                let mut x = a;
                while x < b && value(x) == top {
                    self.pixels.push([self.row, x]);
                    x += 1;
                }
                let mut y = b;
                while y > x && value(y - 1) == top {
                    y -= 1;
                    self.pixels.push([self.row, y]);
                }
            }
            if self.runs[k][2] > x1 {
                break; // the run goes on into the next piece
            }
            k += 1;
        }
    }
}

impl Segments for MaxRow<'_> {
    #[inline(always)]
    fn zeros(&mut self, x0: usize, x1: usize) {
        self.piece(x0, x1, |_| 0.0);
    }
    #[inline(always)]
    fn segment(&mut self, x0: usize, x1: usize, s: i64, f: f64) {
        // as `DistRow` rounds it: the f64 square root of the exact squared distance, to f32
        self.piece(x0, x1, |x| {
            let d = (x as i64 - s) as f64;
            (d * d + f).sqrt() as f32
        });
    }
    #[inline(always)]
    fn none(&mut self, x0: usize, x1: usize) {
        self.piece(x0, x1, |_| f32::INFINITY);
    }
}
