//! COCO polygons to masks by the rule of the COCO API (pycocotools' `annToMask`, `rleFrPoly`),
//! so that a polygon gives the very mask every COCO user compares against.
//!
//! The rule: the vertices are scaled by 5 and rounded (`(int)(5·v + 0.5)`, truncating); each
//! edge is walked one step at a time along its longer axis, the other coordinate rounded the same
//! way. Wherever the walk's x crosses from `5c + 2` to `5c + 3` (the centre of column `c`), column
//! `c` toggles at row `⌈clamp((y + 0.5)/5 − 0.5, 0, h)⌉`, `y` the lower of the two steps' y.
//! The toggles, in column-major order, start and end the runs of the mask.
//!
//! The walk is not taken step by step: the crossings of an edge are found directly (one per
//! column for an edge walked along x, a binary search over the steps for one walked along y), with
//! the walk's own arithmetic at the steps that matter, so the result is the walk's bit for bit
//! while the cost is bounded by the columns an edge spans, whatever its length.

use ndarray::Array2;

/// The COCO API's upsampling factor.
const SCALE: f64 = 5.0;

/// Vertex coordinates are held within C's `int` range, as the COCO API's arithmetic is.
const LIMIT: f64 = 2_147_483_647.0;

/// `(int)(v)` in C for a finite `v` within `int`: truncation toward zero.
fn trunc(v: f64) -> i64 {
    v as i64
}

/// One upsampled vertex coordinate.
fn upsampled(v: f64) -> i64 {
    trunc((SCALE * v + 0.5).clamp(-LIMIT, LIMIT))
}

/// One edge of the walk, oriented so that the walk along its longer axis goes up.
struct Edge {
    /// Start on the walked axis, and the other coordinate's start.
    start: i64,
    other: i64,
    /// Steps along the walked axis.
    steps: i64,
    /// The other coordinate's change per step.
    slope: f64,
}

impl Edge {
    /// The other coordinate at step `t`: `(int)(other + slope·t + 0.5)`.
    fn other_at(&self, t: i64) -> i64 {
        trunc(self.other as f64 + self.slope * t as f64 + 0.5)
    }

    /// The walk from `(xs, ys)` to `(xe, ye)` along its longer axis (x on a tie) and whether
    /// that axis is x; `None` for a single point.
    fn new(xs: i64, ys: i64, xe: i64, ye: i64) -> Option<(Edge, bool)> {
        let (dx, dy) = ((xe - xs).abs(), (ye - ys).abs());
        if dx == 0 && dy == 0 {
            return None;
        }
        let along_x = dx >= dy;
        let flip = if along_x { xs > xe } else { ys > ye };
        let (xs, ys, xe, ye) = if flip {
            (xe, ye, xs, ys)
        } else {
            (xs, ys, xe, ye)
        };
        Some(if along_x {
            let slope = (ye - ys) as f64 / dx as f64;
            (
                Edge {
                    start: xs,
                    other: ys,
                    steps: dx,
                    slope,
                },
                true,
            )
        } else {
            let slope = (xe - xs) as f64 / dy as f64;
            (
                Edge {
                    start: ys,
                    other: xs,
                    steps: dy,
                    slope,
                },
                false,
            )
        })
    }
}

/// The row at which column `c` toggles for a crossing whose lower upsampled y is `v`.
fn toggle_row(v: i64, h: usize) -> u64 {
    let y = ((v as f64 + 0.5) / SCALE - 0.5).clamp(0.0, h as f64);
    y.ceil() as u64
}

/// The columns `c` in `0..w` whose crossing `5c + 2 → 5c + 3` lies within upsampled x from
/// `lo` to `hi` (both crossing values inside).
fn columns(lo: i64, hi: i64, w: usize) -> std::ops::RangeInclusive<i64> {
    let first = (lo - 2).div_euclid(5) + i64::from((lo - 2).rem_euclid(5) != 0);
    let last = (hi - 3).div_euclid(5);
    first.max(0)..=last.min(w as i64 - 1)
}

/// The toggles (column-major indices `c·h + row`) of one edge.
fn edge_toggles(xs: i64, ys: i64, xe: i64, ye: i64, h: usize, w: usize, out: &mut Vec<u64>) {
    let Some((e, along_x)) = Edge::new(xs, ys, xe, ye) else {
        return;
    };
    let hh = h as u64;
    if along_x {
        // x goes up by one each step: column c is crossed between steps t and t + 1, where
        // start + t = 5c + 2.
        for c in columns(e.start, e.start + e.steps, w) {
            let t = 5 * c + 2 - e.start;
            let v = e.other_at(t).min(e.other_at(t + 1));
            out.push(c as u64 * hh + toggle_row(v, h));
        }
        return;
    }
    // y goes up by one each step, x = other_at(t) moves by at most one, monotonically.
    let (x0, x1) = (e.other_at(0), e.other_at(e.steps));
    let rising = x1 >= x0;
    for c in columns(x0.min(x1), x0.max(x1), w) {
        let q = 5 * c + 2;
        // the first step at which x has passed the crossing
        let passed = |t: i64| {
            if rising {
                e.other_at(t) > q
            } else {
                e.other_at(t) <= q
            }
        };
        let (mut lo, mut hi) = (0i64, e.steps);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if passed(mid) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        if lo == 0 {
            continue;
        }
        // steps lo − 1 and lo: y = start + t, the lower is start + lo − 1
        out.push(c as u64 * hh + toggle_row(e.start + lo - 1, h));
    }
}

/// One polygon's mask by the COCO API's rule (see the module documentation), OR-ed into
/// `mask` (`h × w`, row-major).
fn add_polygon(xy: &[f64], mask: &mut Array2<bool>) {
    let (h, w) = mask.dim();
    let pts: Vec<(i64, i64)> = xy
        .chunks_exact(2)
        .map(|p| (upsampled(p[0]), upsampled(p[1])))
        .collect();
    let mut toggles = Vec::new();
    for (i, &(xs, ys)) in pts.iter().enumerate() {
        let (xe, ye) = pts[(i + 1) % pts.len()];
        edge_toggles(xs, ys, xe, ye, h, w, &mut toggles);
    }
    toggles.sort_unstable();
    let total = (h * w) as u64;
    let (mut on, mut from) = (false, 0u64);
    for &t in toggles.iter().chain(std::iter::once(&total)) {
        if on {
            for i in from..t.min(total) {
                let (c, r) = ((i / h as u64) as usize, (i % h as u64) as usize);
                mask[[r, c]] = true;
            }
        }
        on = !on;
        from = t;
    }
}

/// Rasterises COCO polygons `[x0, y0, x1, y1, ...]` onto a `height × width` mask exactly as the
/// COCO API (`pycocotools.mask.frPyObjects` then `decode`, the rule of [`self`]) does, the
/// polygons united. Polygons with fewer than three points, odd length or a non-finite
/// coordinate are ignored.
pub fn rasterize_polygons(polygons: &[Vec<f64>], height: usize, width: usize) -> Array2<bool> {
    let mut mask = Array2::from_elem((height, width), false);
    if height == 0 || width == 0 {
        return mask;
    }
    for poly in polygons {
        if poly.len() < 6 || poly.len() % 2 != 0 || poly.iter().any(|v| !v.is_finite()) {
            continue;
        }
        add_polygon(poly, &mut mask);
    }
    mask
}
