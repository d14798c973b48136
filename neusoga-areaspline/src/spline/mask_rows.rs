//! The rows of `{G ≥ level}` ([`AreaSpline::sample_mask`]) as steps over kept buffers: the
//! edges near a row and their crossings, the winding spans, the "near" samples the boxes
//! leave undecided, those the half-plane and separation rules still leave, and the exact
//! evaluation of the rest.

use super::edge::{Edge, RowCtx};
use super::raster::{
    ceil_index, floor_index_after, full_width, intersect_into, row_columns, union_into,
    MAX_SEPARATED,
};
use super::AreaSpline;
use crate::kernel::Bspline1;
use crate::Grid;

/// A column interval `[c0, c1)`.
type Span = (usize, usize);

/// An edge's row context with the columns it reaches: `(edge, context, first column, first
/// column of the far-left constant)`.
type Entry = (u32, RowCtx, usize, usize);

/// The state of [`AreaSpline::mask_band`]: the spline, the grid, and the buffers its rows
/// reuse (no row allocates once they have grown).
pub(super) struct MaskRows<'a> {
    spline: &'a AreaSpline,
    k: &'a Bspline1,
    grid: &'a Grid,
    /// Whether the half-plane and separation rules apply (the level is 1/2).
    half_plane: bool,
    /// `full_width(R)`: no box, crossing or kernel window reaches farther.
    full: f64,
    /// The band's edges within `full` of the row.
    row_edges: Vec<u32>,
    /// The row's crossings `(x, w)`.
    cross: Vec<(f64, i32)>,
    /// Per box, the column intervals its Minkowski sums with the edges cover, and their union.
    ivs: [Vec<Span>; 3],
    united: [Vec<Span>; 3],
    /// The intersection of the three unions: the samples looked at one by one.
    pub(super) near: Vec<Span>,
    tmp: Vec<Span>,
    /// The winding number from each column on.
    spans: Vec<(usize, i32)>,
    /// The columns each edge's support square covers, `(c0, c1, edge)`.
    squares: Vec<(usize, usize, u32)>,
    local_sq: Vec<(usize, usize, u32)>,
    hits: Vec<u32>,
    /// The near samples no rule decides, ascending.
    todo: Vec<usize>,
    ents: Vec<Entry>,
    active: Vec<Entry>,
    /// The far-left constants `(column, edge, running sum)`.
    groups: Vec<(usize, u32, f64)>,
}

impl<'a> MaskRows<'a> {
    /// Empty buffers for the rows of `spline` on `grid`.
    pub(super) fn new(spline: &'a AreaSpline, grid: &'a Grid, half_plane: bool) -> Self {
        let k = &*spline.kernel.b;
        MaskRows {
            spline,
            k,
            grid,
            half_plane,
            full: full_width(k.radius),
            row_edges: Vec::new(),
            cross: Vec::new(),
            ivs: Default::default(),
            united: Default::default(),
            near: Vec::new(),
            tmp: Vec::new(),
            spans: Vec::new(),
            squares: Vec::new(),
            local_sq: Vec::new(),
            hits: Vec::new(),
            todo: Vec::new(),
            ents: Vec::new(),
            active: Vec::new(),
            groups: Vec::new(),
        }
    }

    /// The edges of the band within `full` of row `y` (no box, crossing or kernel window of
    /// any other edge meets it), their crossings, the columns of each box, and the support
    /// squares (for the half-plane rule).
    pub(super) fn gather(&mut self, band_edges: &[u32], y: f64, boxes: &[(f64, f64); 3]) {
        let (edges, full) = (&self.spline.edges, self.full);
        self.cross.clear();
        self.squares.clear();
        self.ents.clear();
        for v in &mut self.ivs {
            v.clear();
        }
        self.row_edges.clear();
        self.row_edges
            .extend(band_edges.iter().copied().filter(|&ei| {
                let e = &edges[ei as usize];
                y + full >= e.a[1] && y - full <= e.b[1]
            }));
        for &ei in &self.row_edges {
            let e = &edges[ei as usize];
            if e.e2 > 0.0 && y >= e.a[1] && y < e.b[1] {
                self.cross.push((e.a[0] + e.m * (y - e.a[1]), e.w as i32));
            }
            for (b, &(hx, hy)) in boxes.iter().enumerate() {
                if let Some(iv) = covered(self.grid, e, y, hx, hy) {
                    self.ivs[b].push(iv);
                }
            }
            if self.half_plane {
                if let Some((c0, c1)) = covered(self.grid, e, y, full, full) {
                    self.squares.push((c0, c1, ei));
                }
            }
        }
    }

    /// The winding spans (from column c on: the first sample strictly right of the
    /// crossing), with the samples of winding 1 set in `orow` (which starts false).
    pub(super) fn fill_winding(&mut self, orow: &mut [bool]) {
        let (grid, cols) = (self.grid, self.grid.cols);
        self.cross.sort_by(|a, b| a.0.total_cmp(&b.0));
        self.spans.clear();
        self.spans.push((0, 0));
        let mut w = 0i32;
        for &(xc, wi) in &self.cross {
            let mut c = floor_index_after((xc - grid.x0) / grid.dx, cols);
            while c > 0 && grid.x(c - 1) > xc {
                c -= 1;
            }
            while c < cols && grid.x(c) <= xc {
                c += 1;
            }
            w -= wi;
            self.spans.push((c, w));
        }
        self.spans.push((cols, 0));
        for s in self.spans.windows(2) {
            let ((c0, w), (c1, _)) = (s[0], s[1]);
            if w == 1 {
                orow[c0.min(c1)..c1].fill(true);
            }
        }
    }

    /// The near samples (the intersection of the three boxes' unions), and whether every
    /// sample outside them, decided by its winding number, has winding 0 or 1.
    pub(super) fn near_is_decided(&mut self) -> bool {
        for (b, v) in self.ivs.iter_mut().enumerate() {
            union_into(v, &mut self.united[b]);
        }
        intersect_into(&self.united[0], &self.united[1], &mut self.tmp);
        intersect_into(&self.tmp, &self.united[2], &mut self.near);
        let near = &self.near;
        let mut ni = 0;
        for s in self.spans.windows(2) {
            let ((c0, w), (c1, _)) = (s[0], s[1]);
            if c0 >= c1 || w as u32 <= 1 {
                continue;
            }
            // is [c0, c1) inside one near interval?
            while ni < near.len() && near[ni].1 <= c0 {
                ni += 1;
            }
            if !(ni < near.len() && near[ni].0 <= c0 && near[ni].1 >= c1) {
                return false;
            }
        }
        true
    }

    /// The near samples of row `y` that the half-plane and separation rules do not decide
    /// (the squares sorted by start column, a sweep over the disjoint ascending near
    /// intervals with the set of squares covering the column); whether there is one.
    pub(super) fn undecided(&mut self, y: f64) -> bool {
        let (grid, r, full) = (self.grid, self.k.radius, self.full);
        self.squares.sort_unstable_by_key(|q| q.0);
        self.todo.clear();
        self.local_sq.clear();
        let (mut qi, mut si) = (0usize, 0usize);
        // the smallest end column in `local_sq`
        let mut next_end = usize::MAX;
        for ni in 0..self.near.len() {
            let (n0, n1) = self.near[ni];
            for c in n0..n1 {
                if next_end <= c {
                    self.local_sq.retain(|q| q.1 > c);
                    next_end = self
                        .local_sq
                        .iter()
                        .map(|q| q.1)
                        .min()
                        .unwrap_or(usize::MAX);
                }
                while qi < self.squares.len() && self.squares[qi].0 <= c {
                    let q = self.squares[qi];
                    if q.1 > c {
                        self.local_sq.push(q);
                        next_end = next_end.min(q.1);
                    }
                    qi += 1;
                }
                while si + 1 < self.spans.len() && self.spans[si + 1].0 <= c {
                    si += 1;
                }
                let wc = self.spans[si].1;
                if self.half_plane && wc as u32 <= 1 && self.rule_decides(grid.x(c), y, r, full) {
                    continue; // `orow[c]` already holds `wc == 1`
                }
                self.todo.push(c);
            }
        }
        !self.todo.is_empty()
    }

    /// Whether the half-plane rule (exactly one edge of multiplicity ±1 meets the support
    /// square, clearly on one side) or the separation rule (a line separates the sample from
    /// every edge in its square) decides the sample at `(x, y)`: its winding number is then
    /// its value.
    fn rule_decides(&mut self, x: f64, y: f64, r: f64, full: f64) -> bool {
        self.hits.clear();
        self.hits
            .extend(self.local_sq.iter().map(|q| q.2).take(MAX_SEPARATED + 1));
        if let [ei] = self.hits[..] {
            let e = &self.spline.edges[ei as usize];
            let (px, py) = (x - e.a[0], y - e.a[1]);
            let cross = e.e1 * py - e.e2 * px;
            // |cross| > 1e-7·R·|e|, squared (no libm call)
            let tol = 1e-14 * r * r * (e.e1 * e.e1 + e.e2 * e.e2);
            e.w.abs() == 1.0 && cross * cross > tol
        } else {
            self.hits.len() <= MAX_SEPARATED
                && self.spline.separated(&self.hits, x, y, full, 1e-7 * r)
        }
    }

    /// The row contexts of the edges (not for the edges at least R right of the last sample
    /// to evaluate: they add nothing to any of them), and the far-left constants in column
    /// order, summed as `sample_band` sums them.
    pub(super) fn row_contexts(&mut self, y: f64) {
        let (k, grid, edges) = (self.k, self.grid, &self.spline.edges);
        let cols = grid.cols;
        let c_max = self.todo[self.todo.len() - 1];
        let x_right = grid.x(c_max) + self.full;
        self.ents.clear();
        for &ei in &self.row_edges {
            let e = &edges[ei as usize];
            if e.e2 > 0.0 && e.xmin <= x_right {
                if let Some(ctx) = RowCtx::new(k, e, y - e.a[1]) {
                    let (c_lo, c_far) = row_columns(k, e, grid, &ctx);
                    self.ents.push((ei, ctx, c_lo, c_far));
                }
            }
        }
        let groups = &mut self.groups;
        groups.clear();
        for &(ei, ctx, _, c_far) in &self.ents {
            if c_far < cols && ctx.far != 0.0 {
                groups.push((c_far, ei, edges[ei as usize].w * ctx.far));
            }
        }
        // edge order within a column (the edges come in the band's x order)
        groups.sort_unstable_by_key(|g| (g.0, g.1));
        let mut merged = 0;
        for j in 0..groups.len() {
            if merged > 0 && groups[merged - 1].0 == groups[j].0 {
                groups[merged - 1].2 += groups[j].2;
            } else {
                groups[merged] = groups[j];
                merged += 1;
            }
        }
        groups.truncate(merged);
        let mut acc = 0.0;
        for g in groups.iter_mut() {
            acc += g.2;
            g.2 = acc;
        }
    }

    /// The samples to evaluate, left to right, with the edge contexts that overlap them (a
    /// sweep: contexts sorted by their first column, samples ascending), set in `orow` by
    /// `value ≥ level`; the number of exact per-edge evaluations.
    pub(super) fn evaluate(&mut self, orow: &mut [bool], level: f64) -> usize {
        let (k, grid, edges) = (self.k, self.grid, &self.spline.edges);
        let (c_min, c_max) = (self.todo[0], self.todo[self.todo.len() - 1]);
        let ents = &mut self.ents;
        // (only the contexts that overlap a sample to evaluate)
        ents.retain(|t| t.2 < t.3 && t.2 <= c_max && t.3 > c_min);
        ents.sort_by_key(|t| t.2);
        let active = &mut self.active;
        active.clear();
        let (mut ti, mut gi) = (0usize, 0usize);
        let mut changed = true;
        let mut evaluations = 0;
        for &c in &self.todo {
            let before = active.len();
            active.retain(|t| t.3 > c);
            changed |= active.len() != before;
            while ti < ents.len() && ents[ti].2 <= c {
                if ents[ti].3 > c {
                    active.push(ents[ti]);
                    changed = true;
                }
                ti += 1;
            }
            if changed {
                // summed in edge order, as `sample_band` sums
                active.sort_unstable_by_key(|t| t.0);
                changed = false;
            }
            let mut value = 0.0;
            for (ei, ctx, _, _) in active.iter() {
                let e = &edges[*ei as usize];
                value += e.w * ctx.value(k, e, grid.x(c) - e.a[0]);
                evaluations += 1;
            }
            while gi < self.groups.len() && self.groups[gi].0 <= c {
                gi += 1;
            }
            let acc = if gi == 0 { 0.0 } else { self.groups[gi - 1].2 };
            orow[c] = value + acc >= level;
        }
        evaluations
    }
}

/// The columns whose box of half-widths `(hx, hy)` at row `y` meets edge `e` (closed:
/// conservative), or `None`.
fn covered(grid: &Grid, e: &Edge, y: f64, hx: f64, hy: f64) -> Option<Span> {
    let (ya, yb) = (e.a[1], e.b[1]);
    if !(y + hy >= ya && y - hy <= yb) {
        return None;
    }
    let (x_lo, x_hi) = if e.e2 > 0.0 {
        let t0 = (y - hy).max(ya);
        let t1 = (y + hy).min(yb);
        let xa = e.a[0] + e.m * (t0 - ya);
        let xb = e.a[0] + e.m * (t1 - ya);
        (xa.min(xb), xa.max(xb))
    } else {
        (e.xmin, e.xmax)
    };
    let cols = grid.cols;
    let c0 = ceil_index((x_lo - hx - grid.x0) / grid.dx, cols);
    let c1 = floor_index_after((x_hi + hx - grid.x0) / grid.dx, cols);
    let (c0, c1) = (c0.min(c1), c1);
    (c0 < c1).then_some((c0, c1))
}
