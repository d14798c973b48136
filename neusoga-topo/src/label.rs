//! Connected components of the foreground and of the background in one raster scan.
//!
//! The scan assigns provisional labels to foreground and background pixels at the same time
//! (union–find with union by smallest label, so every set's root is the label created at its
//! raster-first pixel) and accumulates per-label statistics (area, bounding box, border contact,
//! the label just above the first pixel). Components, holes, parents and Betti numbers are then
//! resolved over the labels, not over the pixels: one linear pass over the mask in all.

use ndarray::{Array2, ArrayView2};
use serde::{Deserialize, Serialize};

use crate::Connectivity;

mod betti;
pub use betti::{betti_numbers, euler_number};

/// Inclusive pixel bounding box, `[row, col]` indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct BoundingBox {
    /// Smallest row index.
    pub row_min: usize,
    /// Smallest column index.
    pub col_min: usize,
    /// Largest row index (inclusive).
    pub row_max: usize,
    /// Largest column index (inclusive).
    pub col_max: usize,
}

impl BoundingBox {
    fn point(r: usize, c: usize) -> Self {
        Self {
            row_min: r,
            col_min: c,
            row_max: r,
            col_max: c,
        }
    }

    fn merge(&mut self, o: &BoundingBox) {
        self.row_min = self.row_min.min(o.row_min);
        self.col_min = self.col_min.min(o.col_min);
        self.row_max = self.row_max.max(o.row_max);
        self.col_max = self.col_max.max(o.col_max);
    }

    /// Number of rows spanned.
    pub fn height(&self) -> usize {
        self.row_max - self.row_min + 1
    }

    /// Number of columns spanned.
    pub fn width(&self) -> usize {
        self.col_max - self.col_min + 1
    }

    /// Whether pixel `(row, col)` lies inside the box.
    pub fn contains(&self, row: usize, col: usize) -> bool {
        (self.row_min..=self.row_max).contains(&row) && (self.col_min..=self.col_max).contains(&col)
    }
}

/// A connected component of the foreground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Component {
    /// Index of the component (raster order of its first pixel).
    pub id: usize,
    /// Number of pixels.
    pub area: usize,
    /// Bounding box.
    pub bbox: BoundingBox,
    /// Raster-first pixel `[row, col]`.
    pub first_pixel: [usize; 2],
    /// Ids of the holes whose parent is this component (raster order).
    pub holes: Vec<usize>,
    /// Whether the component touches the image border.
    pub touches_border: bool,
    /// The hole this component lies in (a ring inside the hole of a ring), if any.
    pub enclosing_hole: Option<usize>,
}

/// A hole: a background component (dual connectivity) that does not touch the image border.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hole {
    /// Index of the hole (raster order of its first pixel).
    pub id: usize,
    /// Number of pixels.
    pub area: usize,
    /// Bounding box.
    pub bbox: BoundingBox,
    /// Raster-first pixel `[row, col]`.
    pub first_pixel: [usize; 2],
    /// The foreground component that encloses the hole.
    pub component: usize,
}

/// Betti numbers of a binary mask under a connectivity pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct Betti {
    /// Number of foreground components.
    pub b0: usize,
    /// Number of holes (bounded background components under the dual connectivity).
    pub b1: usize,
}

impl Betti {
    /// Euler number `b0 − b1`.
    pub fn euler(&self) -> i64 {
        self.b0 as i64 - self.b1 as i64
    }
}

/// Label images and component lists of a mask.
#[derive(Debug, Clone, PartialEq)]
pub struct Labelling {
    /// `labels[[r, c]] = k + 1` for a pixel of component `k`, 0 on background.
    pub labels: Array2<u32>,
    /// `hole_labels[[r, c]] = j + 1` for a pixel of hole `j`, 0 elsewhere.
    pub hole_labels: Array2<u32>,
    /// Foreground components, in raster order of their first pixel.
    pub components: Vec<Component>,
    /// Holes, in raster order of their first pixel.
    pub holes: Vec<Hole>,
}

impl Labelling {
    /// Betti numbers of the labelled mask.
    pub fn betti(&self) -> Betti {
        Betti {
            b0: self.components.len(),
            b1: self.holes.len(),
        }
    }
}

/// Per-provisional-label statistics.
struct Stat {
    fg: bool,
    area: usize,
    bbox: BoundingBox,
    border: bool,
    /// Provisional label of the pixel above the first pixel (NONE at row 0).
    above: u32,
    /// Pixel where the label was created (the raster-first pixel of a root's set).
    first: [usize; 2],
}

const NONE: u32 = u32::MAX;

/// A run of equal pixels in one row: columns `start..end`.
#[derive(Debug, Clone, Copy)]
struct Run {
    start: u32,
    end: u32,
    label: u32,
}

struct Scan {
    rows: usize,
    cols: usize,
    /// All runs, row by row (each row's runs cover the row, values alternating).
    runs: Vec<Run>,
    /// `row_start[r]..row_start[r + 1]` are the runs of row `r`.
    row_start: Vec<usize>,
    parent: Vec<u32>,
    stats: Vec<Stat>,
}

#[inline]
fn find(parent: &mut [u32], mut x: u32) -> u32 {
    let mut root = x;
    while parent[root as usize] != root {
        root = parent[root as usize];
    }
    while parent[x as usize] != root {
        let next = parent[x as usize];
        parent[x as usize] = root;
        x = next;
    }
    root
}

#[inline]
fn union(parent: &mut [u32], a: u32, b: u32) -> u32 {
    let ra = find(parent, a);
    let rb = find(parent, b);
    if ra < rb {
        parent[rb as usize] = ra;
        ra
    } else {
        parent[ra as usize] = rb;
        rb
    }
}

/// The first index at or after `e` whose value differs from `v` (`row.len()` if none): whole
/// 16-pixel blocks are compared at once.
#[inline]
fn run_end(row: &[bool], mut e: usize, v: bool) -> usize {
    const W: usize = 16;
    let block = [v; W];
    while e + W <= row.len() && row[e..e + W] == block {
        e += W;
    }
    while e < row.len() && row[e] == v {
        e += 1;
    }
    e
}

/// One raster scan over runs: provisional labels for foreground runs (connectivity `conn`) and
/// background runs (the dual connectivity), with per-label statistics. Rows alternate runs of
/// `true` and `false`; a run's value is known from the row's first value and its parity.
fn scan(mask: ArrayView2<bool>, conn: Connectivity) -> Scan {
    scan_band(mask, conn, [true, true])
}

/// [`scan`] of a band of rows: `borders` says whether the band's first and last rows lie on
/// the image's border (the left and right columns always do).
fn scan_band(mask: ArrayView2<bool>, conn: Connectivity, borders: [bool; 2]) -> Scan {
    let std = mask.as_standard_layout();
    let (rows, cols) = std.dim();
    let data: &[bool] = std.as_slice().unwrap_or(&[]);
    let mut runs: Vec<Run> = Vec::new();
    let mut row_start = Vec::with_capacity(rows + 1);
    let mut parent: Vec<u32> = Vec::new();
    let mut stats: Vec<Stat> = Vec::new();
    let fg_eight = conn == Connectivity::Eight;
    // Value of run `k` of a row = first value of the row xor parity of k.
    let mut prev_first = false;
    for r in 0..rows {
        let row = &data[r * cols..(r + 1) * cols];
        let begin = runs.len();
        row_start.push(begin);
        // Runs of this row.
        let mut c = 0;
        while c < cols {
            let v = row[c];
            let e = run_end(row, c + 1, v);
            runs.push(Run {
                start: c as u32,
                end: e as u32,
                label: NONE,
            });
            c = e;
        }
        let row_first = cols > 0 && row[0];
        let end = runs.len();
        let (pbegin, pend) = if r > 0 {
            (row_start[r - 1], begin)
        } else {
            (0, 0)
        };
        let border_row = (r == 0 && borders[0]) || (r + 1 == rows && borders[1]);
        let mut j = pbegin;
        for k in begin..end {
            let v = row_first ^ ((k - begin) % 2 == 1);
            let eight = if v { fg_eight } else { !fg_eight };
            let (s, e) = (runs[k].start, runs[k].end);
            let mut label = NONE;
            let mut above = NONE;
            if pend > pbegin {
                while j < pend && runs[j].end <= s {
                    j += 1;
                }
                // `j` is the previous-row run containing column `s`: the pixel above the run's
                // first pixel (it matters only when it has the other value).
                if j < pend {
                    above = runs[j].label;
                }
                let mut q = if eight && j > pbegin && runs[j].start == s && s > 0 {
                    j - 1
                } else {
                    j
                };
                while q < pend {
                    let (ps, pe) = (runs[q].start, runs[q].end);
                    if ps > e || (!eight && ps == e) {
                        break;
                    }
                    let touches = if eight { pe >= s } else { pe > s };
                    let pv = prev_first ^ ((q - pbegin) % 2 == 1);
                    if touches && pv == v {
                        let pl = runs[q].label;
                        label = if label == NONE {
                            pl
                        } else if label == pl {
                            label
                        } else {
                            union(&mut parent, label, pl)
                        };
                    }
                    q += 1;
                }
            }
            if label == NONE {
                let l = parent.len() as u32;
                parent.push(l);
                stats.push(Stat {
                    fg: v,
                    area: 0,
                    bbox: BoundingBox::point(r, s as usize),
                    border: false,
                    above,
                    first: [r, s as usize],
                });
                label = l;
            }
            runs[k].label = label;
            let st = &mut stats[label as usize];
            st.area += (e - s) as usize;
            st.border |= border_row || s == 0 || e as usize == cols;
            st.bbox.row_max = r;
            st.bbox.col_min = st.bbox.col_min.min(s as usize);
            st.bbox.col_max = st.bbox.col_max.max(e as usize - 1);
        }
        prev_first = row_first;
    }
    row_start.push(runs.len());
    Scan {
        rows,
        cols,
        runs,
        row_start,
        parent,
        stats,
    }
}

/// Resolved sets: for every provisional label its root, and per root the merged statistics.
struct Resolved {
    /// Compact index per provisional label: component id for foreground, hole id for holes,
    /// `NONE` for background touching the border.
    index: Vec<u32>,
    components: Vec<Component>,
    holes: Vec<Hole>,
}

fn resolve(scan: &mut Scan) -> Resolved {
    let n = scan.parent.len();
    // Flatten: parents always have smaller labels, so one increasing sweep suffices.
    for l in 0..n {
        let p = scan.parent[l] as usize;
        scan.parent[l] = scan.parent[p];
    }
    // Merge statistics into roots (roots come first in increasing order, children after).
    for l in 0..n {
        let root = scan.parent[l] as usize;
        if root != l {
            let (head, tail) = scan.stats.split_at_mut(l);
            let child = &tail[0];
            let rs = &mut head[root];
            rs.area += child.area;
            rs.border |= child.border;
            rs.bbox.merge(&child.bbox);
        }
    }
    let mut index = vec![NONE; n];
    let mut components = Vec::new();
    let mut holes = Vec::new();
    for l in 0..n {
        if scan.parent[l] as usize != l {
            continue;
        }
        let s = &scan.stats[l];
        let first = s.first;
        if s.fg {
            index[l] = components.len() as u32;
            components.push(Component {
                id: components.len(),
                area: s.area,
                bbox: s.bbox,
                first_pixel: first,
                holes: Vec::new(),
                touches_border: s.border,
                enclosing_hole: None,
            });
        } else if !s.border {
            index[l] = holes.len() as u32;
            holes.push(Hole {
                id: holes.len(),
                area: s.area,
                bbox: s.bbox,
                first_pixel: first,
                component: 0,
            });
        }
    }
    for l in 0..n {
        let root = scan.parent[l] as usize;
        if root != l {
            index[l] = index[root];
        }
    }
    // Parents: the pixel above a set's raster-first pixel belongs to the enclosing set.
    for l in 0..n {
        if scan.parent[l] as usize != l {
            continue;
        }
        let s = &scan.stats[l];
        if s.above == NONE {
            continue;
        }
        let above_root = scan.parent[s.above as usize] as usize;
        let above_index = index[above_root];
        if s.fg {
            if above_index != NONE && !scan.stats[above_root].fg {
                components[index[l] as usize].enclosing_hole = Some(above_index as usize);
            }
        } else if !s.border && above_index != NONE {
            let h = index[l] as usize;
            holes[h].component = above_index as usize;
        }
    }
    for h in &holes {
        if let Some(c) = components.get_mut(h.component) {
            c.holes.push(h.id);
        }
    }
    Resolved {
        index,
        components,
        holes,
    }
}

/// What a run of a resolved labelling belongs to: `0` exterior background, `k + 1` component
/// `k`, `HOLE | (j + 1)` hole `j`.
pub(crate) const HOLE: u32 = 1 << 31;

/// A labelling kept as runs (no label images): the components and holes of [`label`], with
/// pixel membership answered from the row runs. It costs one scan of the mask and a few bytes
/// per run, so a caller can compute it beside the EDT and hand it to
/// [`extract_labelled`](crate::extract_labelled).
///
/// ```
/// use ndarray::array;
/// use neusoga_topo::{Connectivity, RunLabels};
/// let ring = array![[true, true, true], [true, false, true], [true, true, true]];
/// let l = RunLabels::new(ring.view(), Connectivity::Eight);
/// assert_eq!((l.components().len(), l.holes().len()), (1, 1));
/// assert_eq!(l.component_at(0, 0), Some(0));
/// assert_eq!(l.component_at(1, 1), None);
/// ```
#[derive(Debug, Clone)]
pub struct RunLabels {
    rows: usize,
    cols: usize,
    conn: Connectivity,
    /// Runs row by row; `label` holds the run's code (see [`HOLE`]).
    runs: Vec<Run>,
    row_start: Vec<usize>,
    pub(crate) components: Vec<Component>,
    pub(crate) holes: Vec<Hole>,
}

impl RunLabels {
    /// Labels `mask`: foreground under `conn`, background under the dual connectivity.
    pub fn new(mask: ArrayView2<bool>, conn: Connectivity) -> Self {
        let mut s = scan(mask, conn);
        let res = resolve(&mut s);
        let mut runs = s.runs;
        for run in &mut runs {
            let l = run.label as usize;
            let k = res.index[l];
            run.label = if k == NONE {
                0
            } else if s.stats[s.parent[l] as usize].fg {
                k + 1
            } else {
                HOLE | (k + 1)
            };
        }
        Self {
            rows: s.rows,
            cols: s.cols,
            conn,
            runs,
            row_start: s.row_start,
            components: res.components,
            holes: res.holes,
        }
    }

    fn row(&self, r: usize) -> &[Run] {
        &self.runs[self.row_start[r]..self.row_start[r + 1]]
    }

    /// The foreground components, in raster order of their first pixel.
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// The holes, in raster order of their first pixel.
    pub fn holes(&self) -> &[Hole] {
        &self.holes
    }

    /// `(rows, cols)` of the labelled mask.
    pub fn dim(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// The foreground connectivity it was labelled with.
    pub fn connectivity(&self) -> Connectivity {
        self.conn
    }

    /// The component of pixel `(row, col)`, `None` on background or outside the mask.
    pub fn component_at(&self, row: usize, col: usize) -> Option<usize> {
        let code = self.code_at(row, col);
        (code != 0 && code & HOLE == 0).then(|| code as usize - 1)
    }

    /// The hole of pixel `(row, col)`, `None` elsewhere.
    pub fn hole_at(&self, row: usize, col: usize) -> Option<usize> {
        let code = self.code_at(row, col);
        (code & HOLE != 0).then(|| (code & !HOLE) as usize - 1)
    }

    /// The code of pixel `(r, c)`.
    pub(crate) fn code_at(&self, r: usize, c: usize) -> u32 {
        if r >= self.rows || c >= self.cols {
            return 0;
        }
        let row = self.row(r);
        let i = row.partition_point(|run| run.end as usize <= c);
        row.get(i).map_or(0, |run| run.label)
    }

    /// Calls `f(r, c)` for every pixel with code `code` in rows `r0..=r1`, in raster order.
    pub(crate) fn for_each_pixel(
        &self,
        code: u32,
        r0: usize,
        r1: usize,
        mut f: impl FnMut(usize, usize),
    ) {
        for r in r0..=r1.min(self.rows.saturating_sub(1)) {
            for run in self.row(r) {
                if run.label == code {
                    for c in run.start as usize..run.end as usize {
                        f(r, c);
                    }
                }
            }
        }
    }

    /// `true` exactly on the pixels of holes.
    pub(crate) fn hole_mask(&self) -> Array2<bool> {
        let mut m = Array2::from_elem((self.rows, self.cols), false);
        if let Some(d) = m.as_slice_mut() {
            for r in 0..self.rows {
                let base = r * self.cols;
                for run in self.row(r) {
                    if run.label & HOLE != 0 {
                        d[base + run.start as usize..base + run.end as usize].fill(true);
                    }
                }
            }
        }
        m
    }

    /// The label images ([`label`]'s result).
    pub fn into_labelling(self) -> Labelling {
        let (rows, cols) = (self.rows, self.cols);
        let mut labels = Array2::<u32>::zeros((rows, cols));
        let mut hole_labels = Array2::<u32>::zeros((rows, cols));
        if let (Some(lab), Some(hl)) = (labels.as_slice_mut(), hole_labels.as_slice_mut()) {
            for r in 0..rows {
                let base = r * cols;
                for run in self.row(r) {
                    let range = base + run.start as usize..base + run.end as usize;
                    if run.label & HOLE != 0 {
                        hl[range].fill(run.label & !HOLE);
                    } else if run.label != 0 {
                        lab[range].fill(run.label);
                    }
                }
            }
        }
        Labelling {
            labels,
            hole_labels,
            components: self.components,
            holes: self.holes,
        }
    }
}

/// Components of the foreground (connectivity `conn`) and holes (dual connectivity), with label
/// images, in one raster scan plus one relabelling sweep.
///
/// ```
/// use ndarray::array;
/// use neusoga_topo::{label, Connectivity};
/// let ring = array![
///     [true, true, true],
///     [true, false, true],
///     [true, true, true],
/// ];
/// let l = label(ring.view(), Connectivity::Eight);
/// assert_eq!((l.components.len(), l.holes.len()), (1, 1));
/// assert_eq!(l.holes[0].component, 0);
/// assert_eq!(l.hole_labels[[1, 1]], 1);
/// ```
pub fn label(mask: ArrayView2<bool>, conn: Connectivity) -> Labelling {
    RunLabels::new(mask, conn).into_labelling()
}

/// Pixel membership of a labelling, as the cores and voids need it (label images or runs).
pub(crate) trait Members {
    /// The component of pixel `(r, c)`, if it is foreground.
    fn component_at(&self, r: usize, c: usize) -> Option<usize>;
    /// Calls `f(r, c)` for the pixels of `comp`, in raster order.
    fn component_pixels(&self, comp: &Component, f: &mut dyn FnMut(usize, usize));
    /// Calls `f(r, c0, c1)` for the runs `c0..c1` of row `r` that make up `hole`, in raster
    /// order (maximal within each row).
    fn hole_runs_of(&self, hole: &Hole, f: &mut dyn FnMut(usize, usize, usize));
    /// `true` exactly on the pixels of holes.
    fn hole_mask(&self) -> Array2<bool>;
    /// Calls `f(hole, r, c0, c1)` for every run `c0..c1` of row `r` that lies in hole number
    /// `hole`, rows in order and each row's runs left to right (so every hole's pixels come in
    /// raster order).
    fn hole_runs(&self, f: &mut dyn FnMut(usize, usize, usize, usize));
    /// `true` on the background pixels inside `bbox` (a window of the mask's complement).
    fn background_in(&self, bbox: &BoundingBox) -> Array2<bool>;
}

/// Calls `f(r, c)` for the pixels of `bbox` where `image` holds `id`, in raster order.
fn pixels_with(image: &Array2<u32>, bbox: &BoundingBox, id: u32, f: &mut dyn FnMut(usize, usize)) {
    for r in bbox.row_min..=bbox.row_max {
        for c in bbox.col_min..=bbox.col_max {
            if image[[r, c]] == id {
                f(r, c);
            }
        }
    }
}

impl Members for Labelling {
    fn component_at(&self, r: usize, c: usize) -> Option<usize> {
        let k = self.labels.get((r, c)).copied().unwrap_or(0);
        (k > 0).then(|| k as usize - 1)
    }
    fn component_pixels(&self, comp: &Component, f: &mut dyn FnMut(usize, usize)) {
        pixels_with(&self.labels, &comp.bbox, comp.id as u32 + 1, f);
    }
    fn hole_runs_of(&self, hole: &Hole, f: &mut dyn FnMut(usize, usize, usize)) {
        let (b, id) = (&hole.bbox, hole.id as u32 + 1);
        for r in b.row_min..=b.row_max {
            let mut c = b.col_min;
            while c <= b.col_max {
                if self.hole_labels[[r, c]] == id {
                    let c0 = c;
                    while c <= b.col_max && self.hole_labels[[r, c]] == id {
                        c += 1;
                    }
                    f(r, c0, c);
                } else {
                    c += 1;
                }
            }
        }
    }
    fn hole_mask(&self) -> Array2<bool> {
        self.hole_labels.mapv(|h| h != 0)
    }
    fn hole_runs(&self, f: &mut dyn FnMut(usize, usize, usize, usize)) {
        for (r, row) in self.hole_labels.rows().into_iter().enumerate() {
            let mut c = 0;
            while c < row.len() {
                let h = row[c];
                let c0 = c;
                while c < row.len() && row[c] == h {
                    c += 1;
                }
                if h != 0 {
                    f(h as usize - 1, r, c0, c);
                }
            }
        }
    }
    fn background_in(&self, b: &BoundingBox) -> Array2<bool> {
        self.labels
            .slice(ndarray::s![b.row_min..=b.row_max, b.col_min..=b.col_max])
            .mapv(|k| k == 0)
    }
}

impl Members for RunLabels {
    fn component_at(&self, r: usize, c: usize) -> Option<usize> {
        RunLabels::component_at(self, r, c)
    }
    fn component_pixels(&self, comp: &Component, f: &mut dyn FnMut(usize, usize)) {
        let b = &comp.bbox;
        self.for_each_pixel(comp.id as u32 + 1, b.row_min, b.row_max, f);
    }
    fn hole_runs_of(&self, hole: &Hole, f: &mut dyn FnMut(usize, usize, usize)) {
        let (b, code) = (&hole.bbox, HOLE | (hole.id as u32 + 1));
        for r in b.row_min..=b.row_max.min(self.rows.saturating_sub(1)) {
            // runs of one label are maximal: a neighbouring run has another label
            for run in self.row(r).iter().filter(|run| run.label == code) {
                f(r, run.start as usize, run.end as usize);
            }
        }
    }
    fn hole_mask(&self) -> Array2<bool> {
        RunLabels::hole_mask(self)
    }
    fn hole_runs(&self, f: &mut dyn FnMut(usize, usize, usize, usize)) {
        for r in 0..self.rows {
            for run in self.row(r) {
                if run.label & HOLE != 0 {
                    let h = (run.label & !HOLE) as usize - 1;
                    f(h, r, run.start as usize, run.end as usize);
                }
            }
        }
    }
    fn background_in(&self, b: &BoundingBox) -> Array2<bool> {
        let mut m = Array2::from_elem((b.height(), b.width()), false);
        for r in b.row_min..=b.row_max.min(self.rows.saturating_sub(1)) {
            let mut out = m.row_mut(r - b.row_min);
            for run in self.row(r) {
                let fg = run.label != 0 && run.label & HOLE == 0;
                let (c0, c1) = (
                    (run.start as usize).max(b.col_min),
                    (run.end as usize).min(b.col_max + 1),
                );
                if !fg && c0 < c1 {
                    for c in c0..c1 {
                        out[c - b.col_min] = true;
                    }
                }
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::betti::{betti_banded, betti_serial};
    use super::*;
    use crate::tests::random_mask;
    use proptest::prelude::*;

    /// Sets that meet only diagonally across a seam: one component under 8-connectivity (and
    /// its background two sets under 4), two under 4-connectivity.
    #[test]
    fn a_diagonal_step_across_a_seam() {
        let mut m = Array2::from_elem((8, 6), false);
        m[[3, 2]] = true;
        m[[4, 3]] = true;
        for bands in 1..=8 {
            let eight = betti_banded(m.view(), Connectivity::Eight, bands);
            let four = betti_banded(m.view(), Connectivity::Four, bands);
            assert_eq!((eight.b0, eight.b1), (1, 0), "{bands} bands");
            assert_eq!((four.b0, four.b1), (2, 0), "{bands} bands");
        }
        // a ring cut by every seam keeps its hole
        let ring = Array2::from_shape_fn((9, 9), |(r, c)| {
            let d = (r as i64 - 4).abs().max((c as i64 - 4).abs());
            d == 2 || d == 3
        });
        for bands in 1..=9 {
            let b = betti_banded(ring.view(), Connectivity::Eight, bands);
            assert_eq!((b.b0, b.b1), (1, 1), "{bands} bands");
        }
    }

    proptest! {
        /// Banded counts equal the one-scan counts, for any number of bands.
        #[test]
        fn bands_do_not_change_the_betti_numbers(
            rows in 1usize..40, cols in 1usize..40, seed in any::<u64>(),
            density in 5u32..95, bands in 1usize..9, eight in any::<bool>(),
        ) {
            let m = random_mask(rows, cols, density as f64 / 100.0, seed);
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            prop_assert_eq!(betti_banded(m.view(), conn, bands), betti_serial(m.view(), conn));
        }

        /// Scanning only the rows of the object gives the numbers of the whole mask, with empty
        /// rows above and below or none (the object on the edge), also for a mask without any
        /// object.
        #[test]
        fn rows_beyond_the_object_do_not_change_the_betti_numbers(
            rows in 1usize..40, cols in 1usize..40, seed in any::<u64>(), density in 5u32..95,
            top in 0usize..6, bottom in 0usize..6, eight in any::<bool>(),
        ) {
            let mut m = random_mask(rows, cols, density as f64 / 100.0, seed);
            for r in (0..rows).filter(|&r| r < top || r + bottom >= rows) {
                m.row_mut(r).fill(false);
            }
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            prop_assert_eq!(betti_numbers(m.view(), conn), betti_serial(m.view(), conn));
        }
    }
}
