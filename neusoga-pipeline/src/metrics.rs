//! Fidelity metrics between an observation mask and a model.
//!
//! * [`iou`]: intersection over union of two masks of the same shape (two empty masks: 1).
//! * [`boundary_segments`]: the observation's pixel boundary as unit "crack" segments between a
//!   foreground pixel and a background pixel (or the outside of the image), in pixel coordinates
//!   (DESIGN §3: pixel `(r, c)` is `[c, c+1] × [r, r+1]`).
//! * [`far_boundary`]: a boundary pixel of one mask farther than a given reach from the other
//!   mask's boundary (a discrete symmetric Hausdorff test between two masks' boundaries).
//! * [`curve_distance`]: symmetric Hausdorff and mean distance between that pixel boundary and a
//!   set of polylines (the curve F = 0). Both sets are sampled every [`SAMPLE_STEP`] px of arc
//!   length and each sample's exact distance to the other set's segments is taken, so the
//!   Hausdorff value is exact up to `SAMPLE_STEP / 2`.
//!
//! Note that a staircase pixel boundary and a smooth curve through it are about 0.5 px apart at
//! diagonal steps even for a perfect model ("the pixel staircase").

use nalgebra::Point2;
use ndarray::{Array2, ArrayView2};
use rayon::prelude::*;

/// Arc-length sampling step of [`curve_distance`], in px.
pub const SAMPLE_STEP: f64 = 0.25;

/// Intersection over union of two masks; 1 when both are empty, 0 when shapes differ.
pub fn iou(a: ArrayView2<bool>, b: ArrayView2<bool>) -> f64 {
    if a.dim() != b.dim() {
        return 0.0;
    }
    let mut inter = 0usize;
    let mut union = 0usize;
    for (&x, &y) in a.iter().zip(b.iter()) {
        inter += (x && y) as usize;
        union += (x || y) as usize;
    }
    if union == 0 {
        1.0
    } else {
        inter as f64 / union as f64
    }
}

/// A boundary pixel found by [`far_boundary`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FarPixel {
    /// `[row, col]` of the pixel.
    pub pixel: [usize; 2],
    /// Whether it is on the boundary of the first mask (`a`); else of the second.
    pub in_first: bool,
}

/// A pixel on the boundary of one mask whose centre is farther than `reach` px from the centre
/// of every boundary pixel of the other mask, if there is one: `None` exactly when the two
/// boundaries are within `reach` of each other (a discrete symmetric Hausdorff test), or when
/// the shapes differ or `reach` is not finite.
///
/// A boundary pixel is a pixel of the mask with a 4-neighbour outside the mask or outside the
/// image. Two masks whose boundary curves are within `E` of each other have no such pixel for
/// `reach = E + √2` (each boundary pixel is within about half a pixel diagonal of its curve); a
/// part one of them does not have (a spike or a slit thinner than a model's kernel, a lost
/// blob) gives one. Cost: one pass over both masks (equal stretches skipped 64 pixels at a time; row
/// bands on rayon's workers for large masks) plus, around each pixel where they differ, a disc
/// of radius `reach` (elsewhere the two boundaries coincide). The pixel reported is the first
/// found in raster order of the differing pixels it borders, so it does not depend on the
/// number of threads.
///
/// ```
/// use ndarray::Array2;
/// use neusoga_pipeline::metrics::far_boundary;
/// let mut obs = Array2::from_elem((9, 30), false);
/// for c in 2..28 {
///     obs[[4, c]] = true; // a one-pixel line
/// }
/// let mut model = obs.clone();
/// assert_eq!(far_boundary(obs.view(), model.view(), 2.0), None);
/// for c in 20..28 {
///     model[[4, c]] = false; // the model stops 8 px short
/// }
/// let far = far_boundary(obs.view(), model.view(), 2.0).unwrap();
/// assert_eq!((far.pixel, far.in_first), ([4, 22], true));
/// assert_eq!(far_boundary(obs.view(), model.view(), 8.0), None);
/// // a one-pixel slit the model fills: its sides are far from the model's boundary
/// let slit = Array2::from_shape_fn((20, 20), |(r, c)| !(c == 10 && (3..17).contains(&r)));
/// let filled = Array2::from_elem((20, 20), true);
/// assert!(far_boundary(slit.view(), filled.view(), 2.0).is_some());
/// ```
pub fn far_boundary(a: ArrayView2<bool>, b: ArrayView2<bool>, reach: f64) -> Option<FarPixel> {
    let (rows, cols) = a.dim();
    let bands = if rows * cols >= 1 << 16 {
        (2 * rayon::current_num_threads()).clamp(1, rows.max(1))
    } else {
        1
    };
    far_boundary_in(a, b, reach, bands)
}

/// [`far_boundary`] with the rows cut into `bands` bands.
fn far_boundary_in(
    a: ArrayView2<bool>,
    b: ArrayView2<bool>,
    reach: f64,
    bands: usize,
) -> Option<FarPixel> {
    with_far(a, b, reach, |far| {
        let (x, y, rows, cols) = (far.x, far.y, far.rows, far.cols);
        // the rows in bands on rayon's workers; the first band (in order) with a far pixel
        // decides
        let band = |rows_range: std::ops::Range<usize>| -> Option<FarPixel> {
            const CHUNK: usize = 64;
            let (lo, hi) = (rows_range.start * cols, rows_range.end * cols);
            let (xb, yb) = (&x[lo..hi], &y[lo..hi]);
            for (k, (cx, cy)) in xb.chunks(CHUNK).zip(yb.chunks(CHUNK)).enumerate() {
                // a branch-free fold, which vectorises (a slice comparison would call `memcmp`)
                if !cx.iter().zip(cy).fold(false, |d, (u, v)| d | (u != v)) {
                    continue;
                }
                for (j, (&u, &v)) in cx.iter().zip(cy).enumerate() {
                    if u == v {
                        continue;
                    }
                    if let Some(f) = far.around(lo + k * CHUNK + j) {
                        return Some(f);
                    }
                }
            }
            None
        };
        use rayon::prelude::*;
        let bands = bands.clamp(1, rows.max(1));
        let per = rows.div_ceil(bands);
        (0..bands)
            .into_par_iter()
            .map(|k| k * per..((k + 1) * per).min(rows))
            .find_map_first(band)
    })
}

/// [`far_boundary`] given the raster indices of the pixels where `a` and `b` differ, ascending
/// (every one of them: from [`neusoga_topo::MaskDifference`]): the same answer without
/// comparing the masks again.
pub(crate) fn far_boundary_among(
    a: ArrayView2<bool>,
    b: ArrayView2<bool>,
    reach: f64,
    differing: &[usize],
) -> Option<FarPixel> {
    with_far(a, b, reach, |far| {
        differing
            .iter()
            .filter(|&&i| i < far.x.len())
            .find_map(|&i| far.around(i))
    })
}

/// `f` applied to the search of [`far_boundary`] over `a` and `b` in standard layout; `None`
/// when their shapes differ or `reach` is not finite.
fn with_far(
    a: ArrayView2<bool>,
    b: ArrayView2<bool>,
    reach: f64,
    f: impl FnOnce(&Far<'_>) -> Option<FarPixel>,
) -> Option<FarPixel> {
    if a.dim() != b.dim() || !reach.is_finite() {
        return None;
    }
    let (rows, cols) = a.dim();
    let (a, b) = (a.as_standard_layout(), b.as_standard_layout());
    let (Some(x), Some(y)) = (a.as_slice(), b.as_slice()) else {
        return None;
    };
    f(&Far::new(x, y, rows, cols, reach))
}

/// The search of [`far_boundary`] around one differing pixel, over two row-major masks.
struct Far<'a> {
    x: &'a [bool],
    y: &'a [bool],
    rows: usize,
    cols: usize,
    /// Offsets within the reach, nearest first (the usual answer is found at once).
    offsets: Vec<(isize, isize)>,
}

impl<'a> Far<'a> {
    fn new(x: &'a [bool], y: &'a [bool], rows: usize, cols: usize, reach: f64) -> Self {
        // offsets beyond the image's extent never land in it: the table is bounded by the
        // image, whatever the reach
        let k = reach.max(0.0).floor().min(rows.max(cols) as f64) as isize;
        let (kr, kc) = (k.min(rows as isize), k.min(cols as isize));
        let mut offsets: Vec<(isize, isize)> = (-kr..=kr)
            .flat_map(|dr| (-kc..=kc).map(move |dc| (dr, dc)))
            .filter(|&(dr, dc)| ((dr * dr + dc * dc) as f64) <= reach * reach)
            .collect();
        offsets.sort_by_key(|&(dr, dc)| dr * dr + dc * dc);
        Far {
            x,
            y,
            rows,
            cols,
            offsets,
        }
    }

    fn on_boundary(&self, m: &[bool], r: usize, c: usize) -> bool {
        let (rows, cols) = (self.rows, self.cols);
        let i = r * cols + c;
        m[i] && (r == 0
            || c == 0
            || r + 1 == rows
            || c + 1 == cols
            || !m[i - cols]
            || !m[i + cols]
            || !m[i - 1]
            || !m[i + 1])
    }

    fn near(&self, m: &[bool], r: usize, c: usize) -> bool {
        self.offsets.iter().any(|&(dr, dc)| {
            let (rr, cc) = (r as isize + dr, c as isize + dc);
            rr >= 0
                && cc >= 0
                && (rr as usize) < self.rows
                && (cc as usize) < self.cols
                && self.on_boundary(m, rr as usize, cc as usize)
        })
    }

    /// A boundary pixel of one mask whose 4-neighbourhood holds no difference is a boundary
    /// pixel of the other too: only the neighbourhoods of differences need a look.
    fn far_at(&self, r: usize, c: usize) -> Option<FarPixel> {
        let (x, y) = (self.x, self.y);
        let in_first = self.on_boundary(x, r, c) && !self.near(y, r, c);
        (in_first || (self.on_boundary(y, r, c) && !self.near(x, r, c))).then_some(FarPixel {
            pixel: [r, c],
            in_first,
        })
    }

    /// The far pixel among the differing pixel `i` and its 4-neighbours, in that order.
    fn around(&self, i: usize) -> Option<FarPixel> {
        let (rows, cols) = (self.rows, self.cols);
        let (r, c) = (i / cols, i % cols);
        let around = [
            Some((r, c)),
            r.checked_sub(1).map(|r| (r, c)),
            (r + 1 < rows).then_some((r + 1, c)),
            c.checked_sub(1).map(|c| (r, c)),
            (c + 1 < cols).then_some((r, c + 1)),
        ];
        around
            .into_iter()
            .flatten()
            .find_map(|(pr, pc)| self.far_at(pr, pc))
    }
}

pub use neusoga_areaspline::rings_mask;

/// `{field ≥ level}` as a mask.
pub fn threshold(field: &Array2<f64>, level: f64) -> Array2<bool> {
    field.mapv(|g| g >= level)
}

/// Number of foreground pixels that touch the background (or the image border) through one of
/// their four sides: the usual "boundary pixel" count used for compression ratios, and the
/// `input_points` of a mask observation. Rows are counted in parallel, branch-free and
/// vectorised.
///
/// ```
/// let square = ndarray::Array2::from_shape_fn((32, 32), |(r, c)| (8..24).contains(&r) && (8..24).contains(&c));
/// assert_eq!(neusoga_pipeline::metrics::boundary_pixel_count(square.view()), 60);
/// ```
pub fn boundary_pixel_count(mask: ArrayView2<bool>) -> usize {
    let (rows, cols) = mask.dim();
    if rows == 0 || cols == 0 {
        return 0;
    }
    let mask = mask.as_standard_layout();
    let Some(data) = mask.as_slice() else {
        return 0; // a standard-layout array always has its slice
    };
    let row = |r: usize| &data[r * cols..(r + 1) * cols];
    let count_row = |r: usize| -> usize {
        let cur = row(r);
        if r == 0 || r + 1 == rows || cols < 3 {
            // every object pixel of the first and last rows (and of 1 or 2 columns) touches the border
            return cur.iter().filter(|&&b| b).count();
        }
        interior_boundary(row(r - 1), cur, row(r + 1))
            + usize::from(cur[0])
            + usize::from(cur[cols - 1])
    };
    (0..rows)
        .into_par_iter()
        .with_min_len(256)
        .map(count_row)
        .sum()
}

/// The boundary pixels of row `cur` between its first and last column, given the rows above
/// and below: counted in blocks of 240 columns in `u8` (no overflow), so that it vectorises.
fn interior_boundary(up: &[bool], cur: &[bool], down: &[bool]) -> usize {
    let n = cur.len() - 2;
    let (up, down) = (&up[1..=n], &down[1..=n]);
    let (left, mid, right) = (&cur[..n], &cur[1..=n], &cur[2..]);
    let mut total = 0;
    for start in (0..n).step_by(240) {
        let end = (start + 240).min(n);
        let block = mid[start..end]
            .iter()
            .zip(&up[start..end])
            .zip(&down[start..end])
            .zip(&left[start..end])
            .zip(&right[start..end]);
        let count = block.fold(0u8, |a, ((((&m, &u), &d), &l), &r)| {
            a + u8::from(m & !(u & d & l & r))
        });
        total += usize::from(count);
    }
    total
}

/// A line segment.
pub type Segment = (Point2<f64>, Point2<f64>);

/// The pixel boundary of `mask`: every unit edge between a foreground pixel and a background
/// pixel or the outside of the image.
pub fn boundary_segments(mask: ArrayView2<bool>) -> Vec<Segment> {
    let (rows, cols) = mask.dim();
    let at = |r: isize, c: isize| -> bool {
        r >= 0
            && c >= 0
            && (r as usize) < rows
            && (c as usize) < cols
            && mask[[r as usize, c as usize]]
    };
    let mut segs = Vec::new();
    for r in 0..rows as isize {
        for c in 0..cols as isize {
            if !at(r, c) {
                continue;
            }
            let (x, y) = (c as f64, r as f64);
            if !at(r - 1, c) {
                segs.push((Point2::new(x, y), Point2::new(x + 1.0, y)));
            }
            if !at(r + 1, c) {
                segs.push((Point2::new(x, y + 1.0), Point2::new(x + 1.0, y + 1.0)));
            }
            if !at(r, c - 1) {
                segs.push((Point2::new(x, y), Point2::new(x, y + 1.0)));
            }
            if !at(r, c + 1) {
                segs.push((Point2::new(x + 1.0, y), Point2::new(x + 1.0, y + 1.0)));
            }
        }
    }
    segs
}

/// Segments of closed rings (each ring joined back to its first point).
pub fn ring_segments(rings: &[Vec<Point2<f64>>]) -> Vec<Segment> {
    let mut segs = Vec::new();
    for ring in rings {
        let n = ring.len();
        if n < 2 {
            continue;
        }
        for i in 0..n {
            segs.push((ring[i], ring[(i + 1) % n]));
        }
    }
    segs
}

/// Distances between an observation's pixel boundary and a curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CurveDistance {
    /// Symmetric Hausdorff distance (px): the larger of the two directed maxima.
    pub hausdorff: f64,
    /// Symmetric mean distance (px): the average of the two directed arc-length means.
    pub mean: f64,
    /// Largest distance from a point of the observation boundary to the curve.
    pub observation_to_curve: f64,
    /// Largest distance from a point of the curve to the observation boundary.
    pub curve_to_observation: f64,
}

fn seg_dist(p: Point2<f64>, s: &Segment) -> f64 {
    let e = s.1 - s.0;
    let ee = e.norm_squared();
    let t = if ee > 0.0 {
        ((p - s.0).dot(&e) / ee).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (s.0 + e * t)).norm()
}

fn samples(segs: &[Segment], step: f64) -> Vec<(Point2<f64>, f64)> {
    // (point, arc-length weight)
    let mut out = Vec::new();
    for s in segs {
        let len = (s.1 - s.0).norm();
        if !len.is_finite() {
            continue;
        }
        let n = ((len / step).ceil() as usize).max(1);
        let w = len / n as f64;
        for k in 0..n {
            let t = (k as f64 + 0.5) / n as f64;
            out.push((s.0 + (s.1 - s.0) * t, w));
        }
        // The vertices themselves (zero weight) so that corners are measured exactly.
        out.push((s.0, 0.0));
    }
    out
}

/// A uniform bucket grid over segments for nearest-segment queries.
struct SegmentIndex<'a> {
    segs: &'a [Segment],
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Cell `i` holds `ids[start[i]..start[i + 1]]` (row-major cells).
    start: Vec<usize>,
    /// The segments of every cell, cell after cell.
    ids: Vec<u32>,
}

impl<'a> SegmentIndex<'a> {
    fn new(segs: &'a [Segment], bounds: [f64; 4], cell: f64) -> Self {
        let [x0, y0, x1, y1] = bounds;
        let nx = (((x1 - x0) / cell).ceil() as usize).clamp(1, 4096);
        let ny = (((y1 - y0) / cell).ceil() as usize).clamp(1, 4096);
        let cell = ((x1 - x0) / nx as f64).max((y1 - y0) / ny as f64).max(cell);
        let mut start = vec![0usize; nx * ny + 1];
        let mut idx = SegmentIndex {
            segs,
            x0,
            y0,
            cell,
            nx,
            ny,
            start: Vec::new(),
            ids: Vec::new(),
        };
        // two passes over the segments' cell boxes: the counts, then the entries in place
        let boxes: Vec<(usize, usize, usize, usize)> = segs
            .iter()
            .map(|s| {
                let (ca, ra) = idx.cell_of(Point2::new(s.0.x.min(s.1.x), s.0.y.min(s.1.y)));
                let (cb, rb) = idx.cell_of(Point2::new(s.0.x.max(s.1.x), s.0.y.max(s.1.y)));
                (ca, ra, cb, rb)
            })
            .collect();
        for &(ca, ra, cb, rb) in &boxes {
            for r in ra..=rb {
                for c in ca..=cb {
                    start[r * nx + c + 1] += 1;
                }
            }
        }
        for i in 0..nx * ny {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut ids = vec![0u32; start[nx * ny]];
        for (i, &(ca, ra, cb, rb)) in boxes.iter().enumerate() {
            for r in ra..=rb {
                for c in ca..=cb {
                    let slot = &mut fill[r * nx + c];
                    ids[*slot] = i as u32;
                    *slot += 1;
                }
            }
        }
        idx.start = start;
        idx.ids = ids;
        idx
    }

    fn cell_of(&self, p: Point2<f64>) -> (usize, usize) {
        let c = ((p.x - self.x0) / self.cell).floor();
        let r = ((p.y - self.y0) / self.cell).floor();
        let c = if c.is_finite() {
            c.clamp(0.0, (self.nx - 1) as f64)
        } else {
            0.0
        };
        let r = if r.is_finite() {
            r.clamp(0.0, (self.ny - 1) as f64)
        } else {
            0.0
        };
        (c as usize, r as usize)
    }

    /// The distance from `p` (in cell `(pc, pr)`) to the nearest wall of the block of cells
    /// `pc ± k`, `pr ± k` that has cells beyond it (`+∞` when the block is the whole grid).
    fn wall(&self, p: Point2<f64>, pc: usize, pr: usize, k: usize) -> f64 {
        let mut d = f64::INFINITY;
        if pc > k {
            d = d.min(p.x - (self.x0 + (pc - k) as f64 * self.cell));
        }
        if pc + k + 1 < self.nx {
            d = d.min(self.x0 + (pc + k + 1) as f64 * self.cell - p.x);
        }
        if pr > k {
            d = d.min(p.y - (self.y0 + (pr - k) as f64 * self.cell));
        }
        if pr + k + 1 < self.ny {
            d = d.min(self.y0 + (pr + k + 1) as f64 * self.cell - p.y);
        }
        d
    }

    /// Whether cell `(c, r)` may hold a part of a segment nearer to `p` than `best`: its
    /// rectangle `[x0 + c·cell, x0 + (c + 1)·cell] × …` is within `best` of `p` (with the
    /// margin of [`SegmentIndex::wall`]). A segment's parts nearer than `best` lie in cells
    /// that pass this test, and it is registered in all of them.
    fn may_beat(&self, p: Point2<f64>, c: isize, r: isize, best: f64) -> bool {
        let gap = |v: f64, lo: f64| (lo - v).max(v - (lo + self.cell)).max(0.0);
        let dx = gap(p.x, self.x0 + c as f64 * self.cell);
        let dy = gap(p.y, self.y0 + r as f64 * self.cell);
        let reach = best + 1e-9 * self.cell;
        dx * dx + dy * dy <= reach * reach
    }

    fn nearest(&self, p: Point2<f64>) -> f64 {
        let (pc, pr) = self.cell_of(p);
        let mut best = f64::INFINITY;
        let max_ring = self.nx.max(self.ny);
        for k in 0..=max_ring {
            let (k_i, pc_i, pr_i) = (k as isize, pc as isize, pr as isize);
            for r in (pr_i - k_i)..=(pr_i + k_i) {
                if r < 0 || r >= self.ny as isize {
                    continue;
                }
                let on_edge_row = r == pr_i - k_i || r == pr_i + k_i;
                let step = if on_edge_row { 1 } else { (2 * k_i).max(1) };
                let mut c = pc_i - k_i;
                while c <= pc_i + k_i {
                    if c >= 0 && c < self.nx as isize && (k == 0 || self.may_beat(p, c, r, best)) {
                        let cell = r as usize * self.nx + c as usize;
                        let range = self.start[cell]..self.start[cell + 1];
                        for &i in &self.ids[range] {
                            best = best.min(seg_dist(p, &self.segs[i as usize]));
                        }
                    }
                    c += step;
                }
            }
            // Every cell of ring k+1 is at least k cells away from p's cell; more precisely,
            // every segment registered only outside the (2k + 1)² block around p's cell is
            // farther from p than the block's nearest wall (no wall on a side where the block
            // reaches the grid's border: every segment lies inside the grid). A margin of
            // 1e-9 cells covers the rounding of the cell indices.
            if best <= k as f64 * self.cell || best + 1e-9 * self.cell <= self.wall(p, pc, pr, k) {
                break;
            }
        }
        best
    }
}

fn directed(from: &[Segment], to: &[Segment], bounds: [f64; 4]) -> (f64, f64) {
    let pts = samples(from, SAMPLE_STEP);
    // cells of 4 px, smaller where the segments are dense (about two per cell; at least 1 px,
    // and at most 2²⁰ cells): the nearest distance does not depend on the cell size
    let area = ((bounds[2] - bounds[0]) * (bounds[3] - bounds[1])).max(1.0);
    let dense = 2.0 * (area / to.len().max(1) as f64).sqrt();
    let cell = dense
        .clamp(1.0, 4.0)
        .max((area / (1u64 << 20) as f64).sqrt());
    let idx = SegmentIndex::new(to, bounds, cell);
    // the distances on rayon's workers, summed in order (the same sums for any thread count)
    let nearest = |&(p, _): &(Point2<f64>, f64)| idx.nearest(p);
    let ds: Vec<f64> = {
        use rayon::prelude::*;
        pts.par_iter().map(nearest).collect()
    };
    let mut max = 0.0f64;
    let mut sum = 0.0;
    let mut wsum = 0.0;
    for (&(_, w), d) in pts.iter().zip(ds) {
        max = max.max(d);
        sum += d * w;
        wsum += w;
    }
    (max, if wsum > 0.0 { sum / wsum } else { 0.0 })
}

fn bounds_of(a: &[Segment], b: &[Segment]) -> [f64; 4] {
    let mut bb = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for s in a.iter().chain(b.iter()) {
        for p in [s.0, s.1] {
            if p.x.is_finite() && p.y.is_finite() {
                bb[0] = bb[0].min(p.x);
                bb[1] = bb[1].min(p.y);
                bb[2] = bb[2].max(p.x);
                bb[3] = bb[3].max(p.y);
            }
        }
    }
    if !bb[0].is_finite() {
        return [0.0, 0.0, 1.0, 1.0];
    }
    bb
}

/// Symmetric distances between two segment sets (`observation` first). When both are empty all
/// distances are 0; when exactly one is empty they are infinite.
pub fn segment_distance(observation: &[Segment], curve: &[Segment]) -> CurveDistance {
    match (observation.is_empty(), curve.is_empty()) {
        (true, true) => {
            return CurveDistance {
                hausdorff: 0.0,
                mean: 0.0,
                observation_to_curve: 0.0,
                curve_to_observation: 0.0,
            }
        }
        (true, false) | (false, true) => {
            return CurveDistance {
                hausdorff: f64::INFINITY,
                mean: f64::INFINITY,
                observation_to_curve: f64::INFINITY,
                curve_to_observation: f64::INFINITY,
            }
        }
        _ => {}
    }
    let bounds = bounds_of(observation, curve);
    let (f_max, f_mean) = directed(observation, curve, bounds);
    let (b_max, b_mean) = directed(curve, observation, bounds);
    CurveDistance {
        hausdorff: f_max.max(b_max),
        mean: 0.5 * (f_mean + b_mean),
        observation_to_curve: f_max,
        curve_to_observation: b_max,
    }
}

/// Symmetric Hausdorff and mean distance between the pixel boundary of `mask` and the closed
/// rings `curve` (e.g. the level set F = 0).
pub fn curve_distance(mask: ArrayView2<bool>, curve: &[Vec<Point2<f64>>]) -> CurveDistance {
    segment_distance(&boundary_segments(mask), &ring_segments(curve))
}

/// Compression ratio: `input` items (input points, or boundary pixels) per control point;
/// 0 when there are no control points.
pub fn compression(input: usize, control_points: usize) -> f64 {
    if control_points == 0 {
        0.0
    } else {
        input as f64 / control_points as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    fn square(n: usize, a: usize, b: usize) -> Array2<bool> {
        Array2::from_shape_fn((n, n), |(r, c)| r >= a && r < b && c >= a && c < b)
    }

    /// The definition behind [`far_boundary`]: every boundary pixel of each mask, and whether
    /// one is farther than `reach` from all boundary pixels of the other.
    fn far_brute(a: &Array2<bool>, b: &Array2<bool>, reach: f64) -> Vec<FarPixel> {
        let (rows, cols) = a.dim();
        let boundary = |m: &Array2<bool>| -> Vec<(usize, usize)> {
            m.indexed_iter()
                .filter(|&((r, c), &v)| {
                    let out = |dr: isize, dc: isize| {
                        let (rr, cc) = (r as isize + dr, c as isize + dc);
                        rr < 0
                            || cc < 0
                            || rr >= rows as isize
                            || cc >= cols as isize
                            || !m[[rr as usize, cc as usize]]
                    };
                    v && (out(-1, 0) || out(1, 0) || out(0, -1) || out(0, 1))
                })
                .map(|(p, _)| p)
                .collect()
        };
        let (ba, bb) = (boundary(a), boundary(b));
        let far = |from: &[(usize, usize)], to: &[(usize, usize)], in_first: bool| {
            from.iter()
                .filter(|&&(r, c)| {
                    !to.iter().any(|&(rr, cc)| {
                        (rr as f64 - r as f64).powi(2) + (cc as f64 - c as f64).powi(2)
                            <= reach * reach
                    })
                })
                .map(|&(r, c)| FarPixel {
                    pixel: [r, c],
                    in_first,
                })
                .collect::<Vec<_>>()
        };
        let mut v = far(&ba, &bb, true);
        v.extend(far(&bb, &ba, false));
        v
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]
        /// The row-sliced count equals the definition pixel by pixel, for any size (1 × N and
        /// N × 1 included), density and memory layout.
        #[test]
        fn boundary_pixel_count_is_the_definition(
            rows in 1usize..40, cols in 1usize..90, seed in proptest::prelude::any::<u64>(),
            density in 0u64..4,
        ) {
            let mut st = seed | 1;
            let mask = Array2::from_shape_fn((rows, cols), |_| {
                st ^= st << 13; st ^= st >> 7; st ^= st << 17;
                st % 4 <= density
            });
            let on = |r: isize, c: isize| {
                r >= 0 && c >= 0 && (r as usize) < rows && (c as usize) < cols && mask[[r as usize, c as usize]]
            };
            let want = (0..rows as isize)
                .flat_map(|r| (0..cols as isize).map(move |c| (r, c)))
                .filter(|&(r, c)| on(r, c) && !(on(r - 1, c) && on(r + 1, c) && on(r, c - 1) && on(r, c + 1)))
                .count();
            proptest::prop_assert_eq!(boundary_pixel_count(mask.view()), want);
            let t = mask.t().to_owned();
            proptest::prop_assert_eq!(boundary_pixel_count(t.t()), want);
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(600))]
        /// Masks made of rectangles, the second with a few one-pixel lines toggled (spikes,
        /// slits, cut-off ends, as a model loses them), integer and fractional reaches.
        #[test]
        fn far_boundary_matches_the_definition(
            rows in 1usize..24, cols in 1usize..70, seed in proptest::prelude::any::<u64>(),
            rects in 0usize..4, lines in 0usize..4, reach_k in 0u32..10, fractional in proptest::prelude::any::<bool>(),
        ) {
            let mut st = seed | 1;
            let mut next = move |n: usize| {
                st ^= st << 13; st ^= st >> 7; st ^= st << 17;
                (st % n.max(1) as u64) as usize
            };
            let mut a = Array2::from_elem((rows, cols), false);
            for _ in 0..rects {
                let (r0, c0) = (next(rows), next(cols));
                let (h, w) = (1 + next(rows - r0), 1 + next(cols - c0));
                a.slice_mut(ndarray::s![r0..r0 + h, c0..c0 + w]).fill(true);
            }
            let mut b = a.clone();
            for _ in 0..lines {
                let (r, c, len, down) = (next(rows), next(cols), 1 + next(10), next(2) == 0);
                for k in 0..len {
                    let (rr, cc) = if down { (r + k, c) } else { (r, c + k) };
                    if rr < rows && cc < cols {
                        b[[rr, cc]] = !b[[rr, cc]];
                    }
                }
            }
            let reach = if fractional { reach_k as f64 * 0.45 } else { (reach_k / 2) as f64 };
            let want = far_brute(&a, &b, reach);
            let got = far_boundary(a.view(), b.view(), reach);
            proptest::prop_assert_eq!(got.is_some(), !want.is_empty(), "{:?} {:?}", got, want);
            if let Some(p) = got {
                proptest::prop_assert!(want.contains(&p), "{:?} not in {:?}", p, want);
            }
            // the other way round, and any memory layout
            let swapped = far_boundary(b.view(), a.view(), reach);
            proptest::prop_assert_eq!(swapped.is_some(), got.is_some());
            let (at, bt) = (a.t().to_owned(), b.t().to_owned());
            proptest::prop_assert_eq!(far_boundary(at.t(), bt.t(), reach), got);
            // given the differing pixels: the same pixel
            let d = neusoga_topo::MaskDifference::new(a.view(), b.view(), usize::MAX).unwrap();
            proptest::prop_assert_eq!(far_boundary_among(a.view(), b.view(), reach, d.differing()), got);
        }
    }

    #[test]
    fn far_boundary_bands_do_not_change_the_answer() {
        let mut st = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move |n: usize| {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            (st % n as u64) as usize
        };
        for case in 0..40 {
            let (rows, cols) = (40 + next(200), 40 + next(200));
            let a = Array2::from_shape_fn((rows, cols), |(r, c)| {
                let (y, x) = (r as f64 - rows as f64 / 2.0, c as f64 - cols as f64 / 2.0);
                x * x + y * y < (rows.min(cols) as f64 / 3.0).powi(2)
            });
            let mut b = a.clone();
            for _ in 0..case % 6 {
                let (r, c, len, down) = (next(rows), next(cols), 1 + next(30), next(2) == 0);
                for k in 0..len {
                    let (rr, cc) = if down { (r + k, c) } else { (r, c + k) };
                    if rr < rows && cc < cols {
                        b[[rr, cc]] = !b[[rr, cc]];
                    }
                }
            }
            let reach = [0.0, 1.0, 2.0, 3.41][case % 4];
            let one = far_boundary_in(a.view(), b.view(), reach, 1);
            for bands in [2, 3, 7, rows] {
                assert_eq!(
                    far_boundary_in(a.view(), b.view(), reach, bands),
                    one,
                    "case {case}"
                );
            }
            assert_eq!(
                one.is_some(),
                !far_brute(&a, &b, reach).is_empty(),
                "case {case}"
            );
        }
    }

    #[test]
    fn far_boundary_edge_cases() {
        let a = square(6, 1, 4);
        assert_eq!(far_boundary(a.view(), square(7, 1, 4).view(), 1.0), None);
        assert_eq!(far_boundary(a.view(), a.view(), f64::NAN), None);
        let e = Array2::from_elem((6, 6), false);
        // no boundary within any reach in an empty mask
        assert!(far_boundary(a.view(), e.view(), 100.0).is_some());
        assert_eq!(far_boundary(e.view(), e.view(), 0.0), None);
        // a cut one pixel from the image border: the far pixels lie on one side of it only, and
        // are found from the cut's pixels in each of the four directions
        let (rows, cols) = (8, 12);
        let full = Array2::from_elem((rows, cols), true);
        // (cut row or column, its index, the far pixel expected)
        let cuts = [
            (true, rows - 2, [rows - 3, 2]),
            (true, 1, [2, 2]),
            (false, cols - 2, [2, cols - 3]),
            (false, 1, [2, 2]),
        ];
        for (is_row, at, want) in cuts {
            let a =
                Array2::from_shape_fn((rows, cols), |(r, c)| (if is_row { r } else { c }) != at);
            let f = far_boundary(a.view(), full.view(), 1.0).unwrap();
            assert_eq!((f.pixel, f.in_first), (want, true));
            assert_eq!(far_boundary(a.view(), full.view(), 2.0), None);
        }
    }

    #[test]
    fn iou_basics() {
        let a = square(10, 2, 6);
        let b = square(10, 2, 8);
        assert!((iou(a.view(), b.view()) - 16.0 / 36.0).abs() < 1e-12);
        assert_eq!(iou(a.view(), a.view()), 1.0);
        let e = Array2::from_elem((3, 3), false);
        assert_eq!(iou(e.view(), e.view()), 1.0);
    }

    #[test]
    fn boundary_of_square_and_distance_to_its_outline() {
        let m = square(12, 3, 7);
        assert_eq!(boundary_segments(m.view()).len(), 16);
        assert_eq!(boundary_pixel_count(m.view()), 12);
        let exact = vec![vec![
            Point2::new(3.0, 3.0),
            Point2::new(7.0, 3.0),
            Point2::new(7.0, 7.0),
            Point2::new(3.0, 7.0),
        ]];
        let d = curve_distance(m.view(), &exact);
        assert!(d.hausdorff < 1e-12, "{d:?}");
        let shifted: Vec<Vec<Point2<f64>>> = vec![exact[0]
            .iter()
            .map(|p| Point2::new(p.x + 0.5, p.y))
            .collect()];
        let d = curve_distance(m.view(), &shifted);
        assert!((d.hausdorff - 0.5).abs() < 1e-12, "{d:?}");
    }

    /// The directed (max, mean) distance by the exhaustive search over `to`.
    fn brute_directed(from: &[Segment], to: &[Segment]) -> (f64, f64) {
        let (mut max, mut sum, mut wsum) = (0.0f64, 0.0, 0.0);
        for (p, w) in samples(from, SAMPLE_STEP) {
            let d = to
                .iter()
                .map(|s| seg_dist(p, s))
                .fold(f64::INFINITY, f64::min);
            max = max.max(d);
            sum += d * w;
            wsum += w;
        }
        (max, sum / wsum)
    }

    #[test]
    fn dense_segments_agree_with_brute_force() {
        // Noise: thousands of boundary segments on a small canvas, so the index uses cells of
        // about 1 px; the distances must be those of the exhaustive search.
        let mut st = 7u64;
        let m = Array2::from_shape_fn((48, 48), |_| {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            (st >> 33) & 1 == 0
        });
        let ring = vec![vec![
            Point2::new(3.3, 4.1),
            Point2::new(44.2, 6.7),
            Point2::new(40.5, 43.9),
            Point2::new(5.2, 41.4),
        ]];
        let (obs, cur) = (boundary_segments(m.view()), ring_segments(&ring));
        assert!(obs.len() > 1000, "{}", obs.len());
        let (f, b) = (brute_directed(&obs, &cur), brute_directed(&cur, &obs));
        let d = segment_distance(&obs, &cur);
        assert_eq!(d.observation_to_curve, f.0);
        assert_eq!(d.curve_to_observation, b.0);
        assert_eq!(d.mean, 0.5 * (f.1 + b.1));
    }

    /// The indexed distances equal the exhaustive search bit for bit at every cell size the
    /// index picks (sparse to dense segment sets), with segments on and across cell walls.
    #[test]
    fn indexed_distances_equal_brute_force_at_every_density() {
        let mut st = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            (st >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..12 {
            let n = 40 + case * 6;
            // a mask of a few random discs, and closed curves of 3 to 400 vertices around it
            let discs: Vec<(f64, f64, f64)> = (0..1 + case % 4)
                .map(|_| (n as f64 * next(), n as f64 * next(), 2.0 + 10.0 * next()))
                .collect();
            let m = Array2::from_shape_fn((n, n), |(r, c)| {
                let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
                discs
                    .iter()
                    .any(|&(cx, cy, rad)| (x - cx).hypot(y - cy) < rad)
            });
            let rings: Vec<Vec<Point2<f64>>> = (0..1 + case % 3)
                .map(|k| {
                    let v = [3usize, 17, 400][(case + k) % 3];
                    let (cx, cy) = (n as f64 * next(), n as f64 * next());
                    let rad = 1.0 + 0.4 * n as f64 * next();
                    (0..v)
                        .map(|i| {
                            let t = i as f64 / v as f64 * std::f64::consts::TAU;
                            let jitter = 1.0 + 0.3 * (next() - 0.5);
                            Point2::new(cx + rad * jitter * t.cos(), cy + rad * jitter * t.sin())
                        })
                        .collect()
                })
                .collect();
            let (obs, cur) = (boundary_segments(m.view()), ring_segments(&rings));
            if obs.is_empty() {
                continue;
            }
            let (f, b) = (brute_directed(&obs, &cur), brute_directed(&cur, &obs));
            let d = segment_distance(&obs, &cur);
            assert_eq!(d.observation_to_curve, f.0, "case {case}");
            assert_eq!(d.curve_to_observation, b.0, "case {case}");
            assert_eq!(d.mean, 0.5 * (f.1 + b.1), "case {case}");
        }
    }

    #[test]
    fn brute_force_agrees_with_index() {
        // A ring far from a small mask: the index must search outward.
        let m = square(40, 1, 3);
        let ring = vec![vec![
            Point2::new(30.0, 30.0),
            Point2::new(35.0, 30.0),
            Point2::new(35.0, 39.0),
        ]];
        let obs = boundary_segments(m.view());
        let cur = ring_segments(&ring);
        let d = segment_distance(&obs, &cur);
        let mut brute = 0.0f64;
        for (p, _) in samples(&obs, SAMPLE_STEP) {
            let best = cur
                .iter()
                .map(|s| seg_dist(p, s))
                .fold(f64::INFINITY, f64::min);
            brute = brute.max(best);
        }
        for (p, _) in samples(&cur, SAMPLE_STEP) {
            let best = obs
                .iter()
                .map(|s| seg_dist(p, s))
                .fold(f64::INFINITY, f64::min);
            brute = brute.max(best);
        }
        assert!(
            (d.hausdorff - brute).abs() < 1e-12,
            "{} vs {}",
            d.hausdorff,
            brute
        );
    }
}
