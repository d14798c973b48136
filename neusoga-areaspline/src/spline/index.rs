//! The point index of an area spline: the edges binned on a lattice, with the crossing counts
//! that let a point query sum only the edges near it.

use super::edge::Edge;

/// The index behind point evaluation ([`Field`] for [`AreaSpline`]): the edges binned in 2-D
/// (square bins of side `s ≥ R`) and, on the lattice of bin corners, signed crossing counts.
///
/// A point query touches only the edges near `p` (the box `[X, p₁ + R] × [Y, p₂ + R]` with
/// `X ≤ p₁ − R`, `Y ≤ p₂ − R` the lattice lines just left of and above the kernel window). The
/// edges far to the left, which in the band formulation each add their far-left constant
/// `φ(b₂) − φ(a₂)` with `φ(y) = C(p₂ − y)`, are summed through the rings' closedness instead:
/// along every ring those constants telescope, so over all edges at `x < X` they reduce to a
/// sum over the ring's crossings of the vertical line `x = X`, `± φ(y_c)`. Crossings at
/// `y_c < Y` have `φ = 1` and are counted in advance per lattice node (`up`); the others lie in
/// the query box and are corrected edge by edge. The identity is exact (the same crossing
/// ordinate `y_c` and lattice values decide both sides), so the value equals the sum over all
/// edges up to rounding.
#[derive(Debug, Clone, Default)]
pub(super) struct PointIndex {
    /// Lattice columns `X_i` (`nx + 1` of them; bin `i` spans `X_i .. X_{i+1}`).
    pub(super) xs: Vec<f64>,
    /// Lattice rows `Y_j` (`ny + 1`).
    pub(super) ys: Vec<f64>,
    /// `1 / s`.
    pub(super) inv_s: f64,
    /// Bins, row-major `ny × nx`, as offsets into `ids` (`nx·ny + 1` entries).
    pub(super) start: Vec<u32>,
    /// Entries per bin: the edge's index `<< 3` with three flags (see the registration in
    /// `PointIndex::build`).
    pub(super) ids: Vec<u32>,
    /// `up[i·(ny + 1) + j]`: `Σ ±w` over the edges crossing `x = X_i` at `y_c < Y_j` (`+` for
    /// an edge `a → b` that goes from `x < X_i` to `x ≥ X_i`).
    pub(super) up: Vec<f64>,
    /// The extent could not be binned (not finite): every query scans every edge.
    pub(super) all: bool,
}

thread_local! {
    /// The candidate list of the point queries on this thread (kept, so that a query does not
    /// allocate).
    static SCRATCH: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Runs `f` with this thread's candidate buffer (a fresh one if it is in use).
#[inline]
pub(super) fn with_scratch<T>(f: impl FnOnce(&mut Vec<u32>) -> T) -> T {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut ids) => f(&mut ids),
        Err(_) => f(&mut Vec::new()),
    })
}

/// The ordinate at which the canonical edge `e` meets the vertical line `x` (`e` must have
/// `a₁ < x ≤ b₁` or `b₁ < x ≤ a₁`): one formula for the lattice counts and the queries.
#[inline]
pub(super) fn crossing_y(e: &Edge, x: f64) -> f64 {
    e.a[1] + (x - e.a[0]) * (e.e2 / e.e1)
}

impl PointIndex {
    pub(super) fn build(edges: &[Edge], r: f64) -> PointIndex {
        if edges.is_empty() {
            return PointIndex::default();
        }
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for e in edges {
            x0 = x0.min(e.xmin);
            x1 = x1.max(e.xmax);
            y0 = y0.min(e.a[1]);
            y1 = y1.max(e.b[1]);
        }
        // Bins of the kernel's radius where the edges allow: at most 16 bins per edge (sparse
        // rings in a large box get larger bins), 4·10⁶ bins in all and 4000 a side.
        let (w, h) = (x1 - x0, y1 - y0);
        let bins = (16.0 * edges.len() as f64 + 4096.0).min(4e6);
        let s = r.max((w * h / bins).sqrt()).max(w / 4000.0).max(h / 4000.0);
        let all = PointIndex {
            all: true,
            ..PointIndex::default()
        };
        if !(s > 0.0 && s.is_finite() && w.is_finite() && h.is_finite()) || edges.len() >= 1 << 29 {
            return all;
        }
        // One bin of margin on every side: no edge point lies at or left of X₀ (or above Y₀),
        // and X_nx, Y_ny lie beyond every edge.
        let nx = (w / s).ceil() as usize + 2;
        let ny = (h / s).ceil() as usize + 2;
        let (ox, oy) = (x0 - s, y0 - s);
        let xs: Vec<f64> = (0..=nx).map(|i| ox + i as f64 * s).collect();
        let ys: Vec<f64> = (0..=ny).map(|j| oy + j as f64 * s).collect();
        if !(xs[0] < x0 && xs[nx] > x1 && ys[0] < y0 && ys[ny] > y1) {
            return all;
        }
        let inv_s = 1.0 / s;
        let margin = s * 1e-6;
        let col = |x: f64| (((x - ox) * inv_s).floor().max(0.0) as usize).min(nx - 1);
        let row = |y: f64| (((y - oy) * inv_s).floor().max(0.0) as usize).min(ny - 1);
        // Each edge in every bin that its bounding box touches (with a margin); an edge longer
        // than a bin is cut into pieces of at most a bin, each registered so. An entry holds
        // `k << 3` and three flags: bit 2 for an edge of several pieces (a query removes its
        // repeats by sorting), bits 1 and 0 (edges of one piece) for "also in the bin to the
        // left" and "also in the bin above", by which a query keeps only the first bin of the
        // box in which it meets the edge.
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(edges.len() * 2);
        for (k, e) in edges.iter().enumerate() {
            let pieces = ((e.e1.abs().max(e.e2.abs()) * inv_s).ceil() as usize).max(1);
            let tag = (k as u32) << 3;
            let mut last = usize::MAX;
            for q in 0..pieces {
                let (t0, t1) = (q as f64 / pieces as f64, (q + 1) as f64 / pieces as f64);
                let (xa, xb) = (e.a[0] + t0 * e.e1, e.a[0] + t1 * e.e1);
                let (ya, yb) = (e.a[1] + t0 * e.e2, e.a[1] + t1 * e.e2);
                let (c0, c1) = (col(xa.min(xb) - margin), col(xa.max(xb) + margin));
                let (r0, r1) = (row(ya.min(yb) - margin), row(ya.max(yb) + margin));
                for rr in r0..=r1 {
                    for cc in c0..=c1 {
                        let b = rr * nx + cc;
                        let flags = if pieces > 1 {
                            4
                        } else {
                            (u32::from(cc > c0) << 1) | u32::from(rr > r0)
                        };
                        if b != last {
                            pairs.push((b as u32, tag | flags));
                        }
                        last = b;
                    }
                }
            }
        }
        if pairs.len() >= u32::MAX as usize {
            return all;
        }
        pairs.sort_unstable();
        pairs.dedup_by_key(|&mut (b, t)| (b, t >> 3));
        let mut start = vec![0u32; nx * ny + 1];
        for &(b, _) in &pairs {
            start[b as usize + 1] += 1;
        }
        for b in 0..nx * ny {
            start[b + 1] += start[b];
        }
        let ids: Vec<u32> = pairs.iter().map(|&(_, k)| k).collect();
        // Crossing counts: per lattice column, each crossing added at the first row below it,
        // then summed down the column.
        let mut up = vec![0.0f64; (nx + 1) * (ny + 1)];
        for e in edges {
            if e.e1 == 0.0 {
                continue;
            }
            let (lo, hi) = (e.xmin, e.xmax);
            // the columns X_i with lo < X_i ≤ hi, i.e. exactly one endpoint at x < X_i
            let first = xs.partition_point(|&x| x <= lo);
            let sign = if e.a[0] < e.b[0] { e.w } else { -e.w };
            for (i, &x) in xs.iter().enumerate().skip(first) {
                if x > hi {
                    break;
                }
                let yc = crossing_y(e, x);
                let j = ys.partition_point(|&y| y <= yc);
                if j <= ny {
                    up[i * (ny + 1) + j] += sign;
                }
            }
        }
        for i in 0..=nx {
            let column = &mut up[i * (ny + 1)..(i + 1) * (ny + 1)];
            for j in 1..=ny {
                column[j] += column[j - 1];
            }
        }
        PointIndex {
            xs,
            ys,
            inv_s,
            start,
            ids,
            up,
            all: false,
        }
    }

    /// The lattice index `i` with `X_i ≤ x < X_{i+1}`, clamped to `0 ..= n`.
    #[inline]
    pub(super) fn lattice(lines: &[f64], inv_s: f64, v: f64) -> usize {
        let n = lines.len() - 1;
        // for t ≥ 0 the truncating (saturating) cast is ⌊t⌋, without a libm call
        let t = (v - lines[0]) * inv_s;
        let mut i = if t >= 0.0 { (t as usize).min(n) } else { 0 };
        // the product may be off by one near a line: settle it on the stored values
        while i > 0 && lines[i] > v {
            i -= 1;
        }
        while i < n && lines[i + 1] <= v {
            i += 1;
        }
        i
    }

    /// The distinct edges registered in the bins that meet `[x0, x1] × [y0, y1]` (with a
    /// margin), into `out`.
    pub(super) fn edges_in(&self, x0: f64, x1: f64, y0: f64, y1: f64, out: &mut Vec<u32>) {
        out.clear();
        let (nx, ny) = (self.xs.len() - 1, self.ys.len() - 1);
        let margin = 1e-6 / self.inv_s;
        let c0 = Self::lattice(&self.xs, self.inv_s, x0 - margin).min(nx - 1);
        let c1 = Self::lattice(&self.xs, self.inv_s, x1 + margin).min(nx - 1);
        let r0 = Self::lattice(&self.ys, self.inv_s, y0 - margin).min(ny - 1);
        let r1 = Self::lattice(&self.ys, self.inv_s, y1 + margin).min(ny - 1);
        let mut pieces = 0;
        for rr in r0..=r1 {
            for cc in c0..=c1 {
                let b = rr * nx + cc;
                // an edge of one piece also in the bin to the left (or above) inside the box
                // was taken there
                let seen = (u32::from(cc > c0) << 1) | u32::from(rr > r0);
                for &t in &self.ids[self.start[b] as usize..self.start[b + 1] as usize] {
                    if t & seen == 0 {
                        pieces |= t & 4;
                        out.push(t >> 3);
                    }
                }
            }
        }
        if pieces != 0 {
            out.sort_unstable();
            out.dedup();
        }
    }
}
