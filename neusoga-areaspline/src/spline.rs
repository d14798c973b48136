//! The area spline `G_P = χ_P * K`, evaluated exactly edge by edge (Green's theorem).

use crate::kernel::{Bspline1, MAX_DEGREE};
use crate::{Field, Grid, Kernel, Rings, SplineError};
use nalgebra::{Matrix2, Point2, Vector2};
use ndarray::Array2;
use std::cmp::Ordering;

/// One undirected edge in canonical orientation (`a` before `b` in `(y, x)` order) with an
/// integer multiplicity `w` (the sum of `±1` over the directed edges that map onto it).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge {
    pub a: [f64; 2],
    pub b: [f64; 2],
    pub e1: f64,
    pub e2: f64,
    /// `e1 / e2` (0 for horizontal edges).
    pub m: f64,
    pub w: f64,
    pub xmin: f64,
    pub xmax: f64,
}

fn cmp_key(a: &([f64; 2], [f64; 2]), b: &([f64; 2], [f64; 2])) -> Ordering {
    a.0[1]
        .total_cmp(&b.0[1])
        .then(a.0[0].total_cmp(&b.0[0]))
        .then(a.1[1].total_cmp(&b.1[1]))
        .then(a.1[0].total_cmp(&b.1[0]))
}

/// Canonical orientation of a directed edge `p → q`: `(a, b, sign)` with `E(p,q) = sign·E(a,b)`.
fn canonical(p: [f64; 2], q: [f64; 2]) -> ([f64; 2], [f64; 2], i64) {
    let pq = p[1] < q[1] || (p[1] == q[1] && p[0] < q[0]);
    if pq {
        (p, q, 1)
    } else {
        (q, p, -1)
    }
}

/// Sorts directed-edge records and merges equal undirected edges, dropping those whose
/// multiplicity cancels to zero. The result depends only on the multiset, not on its order.
fn merge_edges(mut raw: Vec<([f64; 2], [f64; 2], i64)>) -> Vec<Edge> {
    raw.sort_by(|x, y| cmp_key(&(x.0, x.1), &(y.0, y.1)));
    let mut out = Vec::with_capacity(raw.len());
    let mut i = 0;
    while i < raw.len() {
        let (a, b, mut w) = raw[i];
        let mut j = i + 1;
        while j < raw.len() && cmp_key(&(a, b), &(raw[j].0, raw[j].1)) == Ordering::Equal {
            w += raw[j].2;
            j += 1;
        }
        i = j;
        if w == 0 {
            continue;
        }
        let e1 = b[0] - a[0];
        let e2 = b[1] - a[1];
        out.push(Edge {
            a,
            b,
            e1,
            e2,
            m: if e2 > 0.0 { e1 / e2 } else { 0.0 },
            w: w as f64,
            xmin: a[0].min(b[0]),
            xmax: a[0].max(b[0]),
        });
    }
    out
}

/// What one non-horizontal edge contributes along one horizontal line `y = p₂`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RowCtx {
    /// Window start in the kernel's y coordinate `s = p₂ − y`.
    sl: f64,
    /// Window end.
    sr: f64,
    /// `β − sl` (distance in `s` from the edge start to the window start).
    dl: f64,
    /// `m (sr − sl)`: the change of `x` across the window.
    dx_win: f64,
    /// Contribution when the whole windowed edge lies at `x ≤ p₁ − R` (then `C ≡ 1`):
    /// `−(C(sr) − C(sl))`.
    pub far: f64,
}

impl RowCtx {
    /// The row context of a canonical non-horizontal edge at `β = p₂ − a₂`; `None` if the
    /// edge's y-range does not meet `(p₂ − R, p₂ + R)`.
    #[inline]
    pub(crate) fn new(k: &Bspline1, e: &Edge, beta: f64) -> Option<RowCtx> {
        match k.degree {
            1 => Self::new_in::<1>(k, e, beta),
            2 => Self::new_in::<2>(k, e, beta),
            3 => Self::new_in::<3>(k, e, beta),
            4 => Self::new_in::<4>(k, e, beta),
            _ => Self::new_in::<0>(k, e, beta),
        }
    }

    /// [`RowCtx::new`] with the degree `D` as a constant (`D == 0`: any degree).
    #[inline(always)]
    fn new_in<const D: usize>(k: &Bspline1, e: &Edge, beta: f64) -> Option<RowCtx> {
        let r = k.radius;
        let sl = (beta - e.e2).max(-r);
        let sr = beta.min(r);
        if !(sl < sr) {
            return None;
        }
        Some(RowCtx {
            sl,
            sr,
            dl: beta - sl,
            dx_win: e.m * (sr - sl),
            far: -(k.c_fixed::<D>(sr) - k.c_fixed::<D>(sl)),
        })
    }

    /// Kernel x coordinates `(x(sl), x(sr))` of the windowed edge for `α = p₁ − a₁`.
    #[inline]
    pub(crate) fn xs(&self, e: &Edge, alpha: f64) -> (f64, f64) {
        let xl = alpha - e.m * self.dl;
        (xl, xl + self.dx_win)
    }

    /// True when the windowed edge lies entirely at `x ≥ R` (kernel coordinates), i.e. the
    /// exact far-left shortcut applies and the contribution is [`RowCtx::far`].
    #[inline]
    pub(crate) fn is_far_left(&self, e: &Edge, alpha: f64, r: f64) -> bool {
        let (xl, xr) = self.xs(e, alpha);
        xl.min(xr) >= r
    }

    /// True when the windowed edge lies entirely at `x ≤ −R` (contribution 0).
    #[inline]
    pub(crate) fn is_far_right(&self, e: &Edge, alpha: f64, r: f64) -> bool {
        let (xl, xr) = self.xs(e, alpha);
        xl.max(xr) <= -r
    }

    /// `E(a,b)(p)` of the canonical edge (without the multiplicity), for `α = p₁ − a₁`:
    /// `E = −∫_{sl}^{sr} C(x(s)) B(s) ds`, `x(s) = x(sl) + m (s − sl)`.
    #[inline]
    pub(crate) fn value(&self, k: &Bspline1, e: &Edge, alpha: f64) -> f64 {
        match k.degree {
            1 => self.value_in::<1>(k, e, alpha),
            2 => self.value_in::<2>(k, e, alpha),
            3 => self.value_in::<3>(k, e, alpha),
            4 => self.value_in::<4>(k, e, alpha),
            _ => self.value_in::<0>(k, e, alpha),
        }
    }

    /// [`RowCtx::value`] with the degree `D` as a constant (`D == 0`: any degree, read from
    /// the kernel), so that the per-node polynomial loops unroll.
    #[inline(always)]
    fn value_in<const D: usize>(&self, k: &Bspline1, e: &Edge, alpha: f64) -> f64 {
        let r = k.radius;
        let (xl, xr) = self.xs(e, alpha);
        let (xmin, xmax) = if xl <= xr { (xl, xr) } else { (xr, xl) };
        if xmin >= r {
            return self.far;
        }
        if xmax <= -r {
            return 0.0;
        }
        let m = e.m;
        let (sl, sr) = (self.sl, self.sr);
        // Split [sl, sr] at x = ±R into: C ≡ 1 part (closed form), C ≡ 0 part, middle part.
        let (lo, hi, closed) = if m == 0.0 {
            (sl, sr, 0.0)
        } else {
            let s_at = |x: f64| (sl + (x - xl) / m).clamp(sl, sr);
            let s_r = s_at(r);
            let s_l = s_at(-r);
            if m > 0.0 {
                (s_l, s_r, -(k.c_fixed::<D>(sr) - k.c_fixed::<D>(s_r)))
            } else {
                (s_r, s_l, -(k.c_fixed::<D>(s_r) - k.c_fixed::<D>(sl)))
            }
        };
        if !(lo < hi) {
            return closed;
        }
        // Breakpoints: interior y knots and interior x-knot crossings inside (lo, hi).
        let d = if D == 0 { k.degree } else { D };
        let mut bp = [0.0f64; 2 * MAX_DEGREE + 4];
        let mut n = 0;
        bp[n] = lo;
        n += 1;
        for j in 1..=d {
            let kj = k.knot(j);
            if kj > lo && kj < hi {
                bp[n] = kj;
                n += 1;
            }
            if m != 0.0 {
                let s = sl + (kj - xl) / m;
                if s > lo && s < hi {
                    bp[n] = s;
                    n += 1;
                }
            }
        }
        bp[n] = hi;
        n += 1;
        let pts = &mut bp[..n];
        // insertion sort (n ≤ 2d + 2)
        for i in 1..pts.len() {
            let v = pts[i];
            let mut j = i;
            while j > 0 && pts[j - 1] > v {
                pts[j] = pts[j - 1];
                j -= 1;
            }
            pts[j] = v;
        }
        let mut total = 0.0;
        for w in pts.windows(2) {
            let (u0, u1) = (w[0], w[1]);
            if !(u1 > u0) {
                continue;
            }
            let mid = 0.5 * (u0 + u1);
            let half = 0.5 * (u1 - u0);
            let jy = k.piece(mid);
            let jx = k.piece(xl + m * (mid - sl));
            let mut acc = 0.0;
            if D == 0 {
                for (xi, wi) in k.gl_nodes.iter().zip(&k.gl_weights) {
                    let s = mid + half * xi;
                    let x = xl + m * (s - sl);
                    acc += wi * k.c_in(jx, x) * k.b_in(jy, s);
                }
            } else {
                for &(xi, wi) in &k.gl_f[..=D] {
                    let s = mid + half * xi;
                    let x = xl + m * (s - sl);
                    acc += wi * k.c_in_fixed::<D>(jx, x) * k.b_in_fixed::<D>(jy, s);
                }
            }
            total += half * acc;
        }
        closed - total
    }
}

/// `(∫B(x)B(y), ∫B'(x)B(y), ∫B(x)B'(y))` over `t ∈ [0, 1]` for a canonical edge,
/// `x = α − t e₁`, `y = β − t e₂`.
fn edge_derivative_integrals(k: &Bspline1, e: &Edge, alpha: f64, beta: f64) -> [f64; 3] {
    edge_integrals_in::<0, true>(k, e, alpha, beta)
}

/// `∫B(x)B(y)` over `t ∈ [0, 1]` (the gradient's integral), the first entry of
/// [`edge_derivative_integrals`] with the same arithmetic, without the derivatives' and with
/// the degree's loops unrolled.
#[inline]
fn edge_gradient_integral(k: &Bspline1, e: &Edge, alpha: f64, beta: f64) -> f64 {
    let [bb, _, _] = match k.degree {
        1 => edge_integrals_in::<1, false>(k, e, alpha, beta),
        2 => edge_integrals_in::<2, false>(k, e, alpha, beta),
        3 => edge_integrals_in::<3, false>(k, e, alpha, beta),
        4 => edge_integrals_in::<4, false>(k, e, alpha, beta),
        _ => edge_integrals_in::<0, false>(k, e, alpha, beta),
    };
    bb
}

/// [`edge_derivative_integrals`] with the degree `D` as a constant (`D == 0`: any degree, read
/// from the kernel); without `DERIV` only the first integral is computed (the others are 0).
/// Either way the first integral has the same value, bit for bit (the unrolled polynomials
/// keep Horner's order, and `gl_f` holds the same Gauss–Legendre nodes as `gl_nodes`).
#[inline(always)]
fn edge_integrals_in<const D: usize, const DERIV: bool>(
    k: &Bspline1,
    e: &Edge,
    alpha: f64,
    beta: f64,
) -> [f64; 3] {
    let r = k.radius;
    let window = |c: f64, v: f64| -> Option<(f64, f64)> {
        if v == 0.0 {
            if c > -r && c < r {
                Some((0.0, 1.0))
            } else {
                None
            }
        } else {
            let t0 = (c - r) / v;
            let t1 = (c + r) / v;
            let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
            Some((lo.max(0.0), hi.min(1.0)))
        }
    };
    let Some((xl, xh)) = window(alpha, e.e1) else {
        return [0.0; 3];
    };
    let Some((yl, yh)) = window(beta, e.e2) else {
        return [0.0; 3];
    };
    let lo = xl.max(yl);
    let hi = xh.min(yh);
    if !(lo < hi) {
        return [0.0; 3];
    }
    let d = if D == 0 { k.degree } else { D };
    let mut bp = [0.0f64; 2 * MAX_DEGREE + 4];
    let mut n = 0;
    bp[n] = lo;
    n += 1;
    for j in 1..=d {
        let kj = k.knot(j);
        if e.e1 != 0.0 {
            let t = (alpha - kj) / e.e1;
            if t > lo && t < hi {
                bp[n] = t;
                n += 1;
            }
        }
        if e.e2 != 0.0 {
            let t = (beta - kj) / e.e2;
            if t > lo && t < hi {
                bp[n] = t;
                n += 1;
            }
        }
    }
    bp[n] = hi;
    n += 1;
    let pts = &mut bp[..n];
    pts.sort_by(f64::total_cmp);
    let b = |j: usize, s: f64| {
        if D == 0 {
            k.b_in(j, s)
        } else {
            k.b_in_fixed::<D>(j, s)
        }
    };
    let mut out = [0.0; 3];
    for w in pts.windows(2) {
        let (u0, u1) = (w[0], w[1]);
        if !(u1 > u0) {
            continue;
        }
        let mid = 0.5 * (u0 + u1);
        let half = 0.5 * (u1 - u0);
        let jx = k.piece(alpha - mid * e.e1);
        let jy = k.piece(beta - mid * e.e2);
        let mut acc = [0.0; 3];
        for &(xi, wi) in &k.gl_f[..=d] {
            let t = mid + half * xi;
            let x = alpha - t * e.e1;
            let y = beta - t * e.e2;
            let bx = b(jx, x);
            let by = b(jy, y);
            acc[0] += wi * bx * by;
            if DERIV {
                acc[1] += wi * k.db_in(jx, x) * by;
                acc[2] += wi * bx * k.db_in(jy, y);
            }
        }
        for i in 0..3 {
            out[i] += half * acc[i];
        }
    }
    out
}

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
struct PointIndex {
    /// Lattice columns `X_i` (`nx + 1` of them; bin `i` spans `X_i .. X_{i+1}`).
    xs: Vec<f64>,
    /// Lattice rows `Y_j` (`ny + 1`).
    ys: Vec<f64>,
    /// `1 / s`.
    inv_s: f64,
    /// Bins, row-major `ny × nx`, as offsets into `ids` (`nx·ny + 1` entries).
    start: Vec<u32>,
    /// Entries per bin: the edge's index `<< 3` with three flags (see the registration in
    /// `PointIndex::build`).
    ids: Vec<u32>,
    /// `up[i·(ny + 1) + j]`: `Σ ±w` over the edges crossing `x = X_i` at `y_c < Y_j` (`+` for
    /// an edge `a → b` that goes from `x < X_i` to `x ≥ X_i`).
    up: Vec<f64>,
    /// The extent could not be binned (not finite): every query scans every edge.
    all: bool,
}

thread_local! {
    /// The candidate list of the point queries on this thread (kept, so that a query does not
    /// allocate).
    static SCRATCH: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Runs `f` with this thread's candidate buffer (a fresh one if it is in use).
#[inline]
fn with_scratch<T>(f: impl FnOnce(&mut Vec<u32>) -> T) -> T {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut ids) => f(&mut ids),
        Err(_) => f(&mut Vec::new()),
    })
}

/// The ordinate at which the canonical edge `e` meets the vertical line `x` (`e` must have
/// `a₁ < x ≤ b₁` or `b₁ < x ≤ a₁`): one formula for the lattice counts and the queries.
#[inline]
fn crossing_y(e: &Edge, x: f64) -> f64 {
    e.a[1] + (x - e.a[0]) * (e.e2 / e.e1)
}

impl PointIndex {
    fn build(edges: &[Edge], r: f64) -> PointIndex {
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
    fn lattice(lines: &[f64], inv_s: f64, v: f64) -> usize {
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
    fn edges_in(&self, x0: f64, x1: f64, y0: f64, y1: f64, out: &mut Vec<u32>) {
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

/// The Implicit Area Spline of a set of oriented rings: `G_P = χ_P * K ∈ [0, 1]`,
/// boundary `F = G − 1/2 = 0`.
///
/// Rings are closed implicitly (no repeated first vertex); a ring with positive shoelace area
/// `A = ½ Σ (x_i y_{i+1} − x_{i+1} y_i)` adds its region, a negative one (a hole) subtracts
/// it. Self-intersecting or overlapping rings are allowed: the field is then the kernel
/// smoothing of the winding number (which may leave `[0, 1]`).
///
/// The edges of all rings are merged into a multiset of undirected edges in canonical
/// orientation with integer multiplicities, sorted; an edge traversed in both directions
/// cancels before any evaluation. Two splines with the same edge multiset therefore evaluate
/// bit for bit the same, which makes [`AreaSpline::sum`] of a partition identical to the
/// whole.
///
/// ```
/// use nalgebra::Point2;
/// use neusoga_areaspline::{AreaSpline, Field, Kernel};
/// let square = vec![
///     Point2::new(0.0, 0.0), Point2::new(10.0, 0.0),
///     Point2::new(10.0, 10.0), Point2::new(0.0, 10.0),
/// ];
/// let g = AreaSpline::new(vec![square], Kernel::new(3, 1.0).unwrap()).unwrap();
/// assert!((g.value(Point2::new(5.0, 5.0)) - 1.0).abs() < 1e-15);   // deep inside
/// assert!((g.value(Point2::new(10.0, 5.0)) - 0.5).abs() < 1e-15);  // on a straight edge
/// assert_eq!(g.value(Point2::new(20.0, 5.0)), 0.0);                // far outside
/// assert!((g.area() - 100.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct AreaSpline {
    kernel: Kernel,
    rings: Rings,
    edges: Vec<Edge>,
    /// Built on the first point evaluation (rasters and masks do not need it).
    index: std::sync::OnceLock<PointIndex>,
    area: f64,
    centroid: Option<Point2<f64>>,
}

/// Checks and cleans one ring: finite coordinates, consecutive repeats dropped (also a repeated
/// first vertex at the end), at least three distinct vertices and a non-zero area.
fn clean_ring(i: usize, ring: &[Point2<f64>]) -> Result<Vec<Point2<f64>>, SplineError> {
    for (v, p) in ring.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(SplineError::NonFinite {
                ring: i,
                vertex: v,
                x: p.x,
                y: p.y,
            });
        }
    }
    let mut out: Vec<Point2<f64>> = Vec::with_capacity(ring.len());
    for p in ring {
        if out.last() != Some(p) {
            out.push(*p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    let mut distinct = out.clone();
    distinct.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    distinct.dedup();
    if distinct.len() < 3 {
        return Err(SplineError::TooFewVertices {
            ring: i,
            distinct: distinct.len(),
        });
    }
    let area = shoelace(&out);
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in &out {
        x0 = x0.min(p.x);
        y0 = y0.min(p.y);
        x1 = x1.max(p.x);
        y1 = y1.max(p.y);
    }
    let diagonal = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
    if !(area.abs() > 1e-12 * diagonal * diagonal) || !area.is_finite() {
        return Err(SplineError::ZeroArea {
            ring: i,
            area,
            diagonal,
        });
    }
    Ok(out)
}

/// The signed shoelace area `½ Σ (x_i y_{i+1} − x_{i+1} y_i)` of a closed ring (computed
/// relative to its first vertex for accuracy). Positive for outer rings in this crate's
/// convention.
pub fn shoelace(ring: &[Point2<f64>]) -> f64 {
    if ring.len() < 3 {
        return 0.0;
    }
    let o = ring[0];
    let mut s = 0.0;
    for i in 1..ring.len() - 1 {
        let p = ring[i] - o;
        let q = ring[i + 1] - o;
        s += p.x * q.y - q.x * p.y;
    }
    0.5 * s
}

impl AreaSpline {
    /// The area spline of `rings` (outer rings positive, holes negative shoelace area) with
    /// kernel `kernel`.
    ///
    /// Consecutive repeated vertices (and a repeated first vertex at the end) are dropped.
    /// Errors: a ring with fewer than three distinct vertices, a non-finite coordinate, or a
    /// zero area (`|A| ≤ 10⁻¹² · diagonal²`). An empty ring list gives `G ≡ 0`.
    pub fn new(rings: Rings, kernel: Kernel) -> Result<AreaSpline, SplineError> {
        let mut clean = Vec::with_capacity(rings.len());
        for (i, r) in rings.iter().enumerate() {
            clean.push(clean_ring(i, r)?);
        }
        let mut raw = Vec::new();
        for r in &clean {
            for i in 0..r.len() {
                let p = r[i];
                let q = r[(i + 1) % r.len()];
                raw.push(canonical([p.x, p.y], [q.x, q.y]));
            }
        }
        Ok(AreaSpline::from_parts(kernel, clean, merge_edges(raw)))
    }

    fn from_parts(kernel: Kernel, rings: Rings, edges: Vec<Edge>) -> AreaSpline {
        // Area and centroid from the merged edge multiset, relative to a reference point.
        let (area, centroid) = if edges.is_empty() {
            (0.0, None)
        } else {
            let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
            for e in &edges {
                x0 = x0.min(e.xmin);
                x1 = x1.max(e.xmax);
                y0 = y0.min(e.a[1]);
                y1 = y1.max(e.b[1]);
            }
            let o = [0.5 * (x0 + x1), 0.5 * (y0 + y1)];
            let (mut a2, mut mx, mut my) = (0.0, 0.0, 0.0);
            for e in &edges {
                let (ax, ay) = (e.a[0] - o[0], e.a[1] - o[1]);
                let (bx, by) = (e.b[0] - o[0], e.b[1] - o[1]);
                let cr = e.w * (ax * by - bx * ay);
                a2 += cr;
                mx += (ax + bx) * cr;
                my += (ay + by) * cr;
            }
            let area = 0.5 * a2;
            let c = if area != 0.0 {
                Some(Point2::new(
                    o[0] + mx / (6.0 * area),
                    o[1] + my / (6.0 * area),
                ))
            } else {
                None
            };
            (area, c)
        };
        AreaSpline {
            kernel,
            rings,
            edges,
            index: std::sync::OnceLock::new(),
            area,
            centroid,
        }
    }

    /// The exact sum `Σ G_i` of splines with the same kernel, as one spline whose edge
    /// multiset is the merged multiset of the parts: boundaries shared by two parts in
    /// opposite directions cancel exactly before any evaluation, so the sum of a partition
    /// equals the whole's spline bit for bit (when the parts' outer edges are the whole's
    /// edges). The rings are concatenated.
    pub fn sum(parts: &[AreaSpline]) -> Result<AreaSpline, SplineError> {
        let first = parts.first().ok_or(SplineError::NoParts {
            operation: "AreaSpline::sum",
        })?;
        let mut raw = Vec::new();
        let mut rings = Vec::new();
        for (i, p) in parts.iter().enumerate() {
            if p.kernel != first.kernel {
                return Err(SplineError::KernelMismatch {
                    index: i,
                    degree: p.kernel.degree(),
                    h: p.kernel.h(),
                    expected_degree: first.kernel.degree(),
                    expected_h: first.kernel.h(),
                });
            }
            for e in &p.edges {
                let w = e.w as i64;
                raw.push((e.a, e.b, w));
            }
            rings.extend(p.rings.iter().cloned());
        }
        Ok(AreaSpline::from_parts(
            first.kernel.clone(),
            rings,
            merge_edges(raw),
        ))
    }

    /// The kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// The (cleaned) rings, in input order.
    pub fn rings(&self) -> &[Vec<Point2<f64>>] {
        &self.rings
    }

    /// Number of distinct undirected edges after merging (cancelled edges removed).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The merged edges as `(a, b, multiplicity)` in canonical orientation (`a` before `b`
    /// in `(y, x)` order): `G = Σ multiplicity · E(a, b)`.
    pub fn edges(&self) -> Vec<(Point2<f64>, Point2<f64>, i64)> {
        self.edges
            .iter()
            .map(|e| {
                (
                    Point2::new(e.a[0], e.a[1]),
                    Point2::new(e.b[0], e.b[1]),
                    e.w as i64,
                )
            })
            .collect()
    }

    /// `∫G` over the plane, which equals the (winding-number weighted) area of the rings:
    /// the sum of their shoelace areas.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The centroid of the region (which is also the centroid of `G`, the kernel being
    /// symmetric); `None` when the total area is zero.
    pub fn centroid(&self) -> Option<Point2<f64>> {
        self.centroid
    }

    /// The support of `G`: the bounding box of the edges grown by `R`, as `(min, max)`;
    /// `None` without edges.
    pub fn support(&self) -> Option<(Point2<f64>, Point2<f64>)> {
        if self.edges.is_empty() {
            return None;
        }
        let r = self.kernel.radius();
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for e in &self.edges {
            x0 = x0.min(e.xmin);
            x1 = x1.max(e.xmax);
            y0 = y0.min(e.a[1]);
            y1 = y1.max(e.b[1]);
        }
        Some((Point2::new(x0 - r, y0 - r), Point2::new(x1 + r, y1 + r)))
    }

    /// `E(a,b)(p) = −e₂ ∫₀¹ C(α − t e₁) B(β − t e₂) dt` of one directed edge `a → b`, exact
    /// (the building block of `G = Σ_edges E`). `E(b,a) = −E(a,b)` bit for bit.
    pub fn edge_value(kernel: &Kernel, a: Point2<f64>, b: Point2<f64>, p: Point2<f64>) -> f64 {
        let (ca, cb, sign) = canonical([a.x, a.y], [b.x, b.y]);
        let e = merge_edges(vec![(ca, cb, 1)]);
        let Some(e) = e.first() else { return 0.0 };
        if !(e.e2 > 0.0) {
            return 0.0;
        }
        let k = &kernel.b;
        match RowCtx::new(k, e, p.y - e.a[1]) {
            Some(ctx) => sign as f64 * ctx.value(k, e, p.x - e.a[0]),
            None => 0.0,
        }
    }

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
        let k = &*self.kernel.b;
        let r = k.radius;
        let full = full_width(r);
        let cols = grid.cols;
        let col_range = |x_lo: f64, x_hi: f64| -> (usize, usize) {
            let c0 = ceil_index((x_lo - grid.x0) / grid.dx, cols);
            let c1 = floor_index_after((x_hi - grid.x0) / grid.dx, cols);
            (c0.min(c1), c1)
        };
        // the columns whose box of half-widths (hx, hy) at row y meets edge e (closed:
        // conservative), or None
        let covered = |e: &Edge, y: f64, hx: f64, hy: f64| -> Option<(usize, usize)> {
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
            let (c0, c1) = col_range(x_lo - hx, x_hi + hx);
            (c0 < c1).then_some((c0, c1))
        };
        let mut cross: Vec<(f64, i32)> = Vec::new();
        let mut ivs: [Vec<(usize, usize)>; 3] = Default::default();
        let mut united: [Vec<(usize, usize)>; 3] = Default::default();
        let mut near: Vec<(usize, usize)> = Vec::new();
        let mut tmp: Vec<(usize, usize)> = Vec::new();
        let mut squares: Vec<(usize, usize, u32)> = Vec::new();
        let mut ents: Vec<(u32, RowCtx, usize, usize)> = Vec::new();
        let mut groups: Vec<(usize, u32, f64)> = Vec::new();
        let mut spans: Vec<(usize, i32)> = Vec::new();
        let mut local_sq: Vec<(usize, usize, u32)> = Vec::new();
        let mut active: Vec<(u32, RowCtx, usize, usize)> = Vec::new();
        let mut todo: Vec<usize> = Vec::new();
        let mut hits: Vec<u32> = Vec::new();
        let mut row_edges: Vec<u32> = Vec::new();
        let mut evaluations = 0usize;
        for (i, orow) in out.chunks_exact_mut(cols).enumerate() {
            let row = r0 + i;
            let y = grid.y(row);
            cross.clear();
            squares.clear();
            ents.clear();
            for v in &mut ivs {
                v.clear();
            }
            // the band's edges within `full` of the row (no box, crossing or kernel window of
            // any other edge meets it)
            row_edges.clear();
            row_edges.extend(band_edges.iter().copied().filter(|&ei| {
                let e = &self.edges[ei as usize];
                y + full >= e.a[1] && y - full <= e.b[1]
            }));
            for &ei in &row_edges {
                let e = &self.edges[ei as usize];
                if e.e2 > 0.0 && y >= e.a[1] && y < e.b[1] {
                    cross.push((e.a[0] + e.m * (y - e.a[1]), e.w as i32));
                }
                for (b, &(hx, hy)) in boxes.iter().enumerate() {
                    if let Some(iv) = covered(e, y, hx, hy) {
                        ivs[b].push(iv);
                    }
                }
                if half_plane {
                    if let Some((c0, c1)) = covered(e, y, full, full) {
                        squares.push((c0, c1, ei));
                    }
                }
            }
            // winding spans: from column c on (the first sample strictly right of the crossing)
            cross.sort_by(|a, b| a.0.total_cmp(&b.0));
            spans.clear();
            spans.push((0, 0));
            let mut w = 0i32;
            for &(xc, wi) in &cross {
                let mut c = floor_index_after((xc - grid.x0) / grid.dx, cols);
                while c > 0 && grid.x(c - 1) > xc {
                    c -= 1;
                }
                while c < cols && grid.x(c) <= xc {
                    c += 1;
                }
                w -= wi;
                spans.push((c, w));
            }
            spans.push((cols, 0));
            // (`out` starts false: only the spans inside need writing)
            for s in spans.windows(2) {
                let ((c0, w), (c1, _)) = (s[0], s[1]);
                if w == 1 {
                    orow[c0.min(c1)..c1].fill(true);
                }
            }
            // near: the intersection of the three unions
            for (b, v) in ivs.iter_mut().enumerate() {
                union_into(v, &mut united[b]);
            }
            intersect_into(&united[0], &united[1], &mut tmp);
            intersect_into(&tmp, &united[2], &mut near);
            // a decided sample (outside `near`) must have winding 0 or 1
            let mut ni = 0;
            for s in spans.windows(2) {
                let ((c0, w), (c1, _)) = (s[0], s[1]);
                if c0 >= c1 || w as u32 <= 1 {
                    continue;
                }
                // is [c0, c1) inside one near interval?
                while ni < near.len() && near[ni].1 <= c0 {
                    ni += 1;
                }
                if !(ni < near.len() && near[ni].0 <= c0 && near[ni].1 >= c1) {
                    return None;
                }
            }
            if near.is_empty() {
                continue;
            }
            // the near samples the half-plane and separation rules do not decide (the squares
            // sorted by start column, a sweep over the disjoint ascending near intervals with
            // the set of squares covering the column)
            squares.sort_unstable_by_key(|q| q.0);
            todo.clear();
            {
                local_sq.clear();
                let (mut qi, mut si) = (0usize, 0usize);
                // the smallest end column in `local_sq`
                let mut next_end = usize::MAX;
                for &(n0, n1) in &near {
                    for c in n0..n1 {
                        if next_end <= c {
                            local_sq.retain(|q| q.1 > c);
                            next_end = local_sq.iter().map(|q| q.1).min().unwrap_or(usize::MAX);
                        }
                        while qi < squares.len() && squares[qi].0 <= c {
                            let q = squares[qi];
                            if q.1 > c {
                                local_sq.push(q);
                                next_end = next_end.min(q.1);
                            }
                            qi += 1;
                        }
                        while si + 1 < spans.len() && spans[si + 1].0 <= c {
                            si += 1;
                        }
                        let wc = spans[si].1;
                        if half_plane && wc as u32 <= 1 {
                            hits.clear();
                            hits.extend(local_sq.iter().map(|q| q.2).take(MAX_SEPARATED + 1));
                            if let [ei] = hits[..] {
                                // exactly one edge meets the support square: the half-plane rule
                                let e = &self.edges[ei as usize];
                                let (px, py) = (grid.x(c) - e.a[0], y - e.a[1]);
                                let cross = e.e1 * py - e.e2 * px;
                                // |cross| > 1e-7·R·|e|, squared (no libm call)
                                let tol = 1e-14 * r * r * (e.e1 * e.e1 + e.e2 * e.e2);
                                if e.w.abs() == 1.0 && cross * cross > tol {
                                    continue; // `orow[c]` already holds `wc == 1`
                                }
                            } else if hits.len() <= MAX_SEPARATED
                                && self.separated(&hits, grid.x(c), y, full, 1e-7 * r)
                            {
                                // a line separates the sample from every edge in its support
                                // square: the separation rule
                                continue;
                            }
                        }
                        todo.push(c);
                    }
                }
            }
            if todo.is_empty() {
                continue;
            }
            // the row contexts of the edges (only on rows with samples to evaluate, and not for
            // the edges at least R right of the last one: they add nothing to any of them)
            let (c_min, c_max) = (todo[0], todo[todo.len() - 1]);
            let x_right = grid.x(c_max) + full;
            ents.clear();
            for &ei in &row_edges {
                let e = &self.edges[ei as usize];
                if e.e2 > 0.0 && e.xmin <= x_right {
                    if let Some(ctx) = RowCtx::new(k, e, y - e.a[1]) {
                        let (c_lo, c_far) = row_columns(k, e, grid, &ctx);
                        ents.push((ei, ctx, c_lo, c_far));
                    }
                }
            }
            // the far-left constants in column order, summed as `sample_band` sums them
            groups.clear();
            for &(ei, ctx, _, c_far) in &ents {
                if c_far < cols && ctx.far != 0.0 {
                    groups.push((c_far, ei, self.edges[ei as usize].w * ctx.far));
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
            for g in &mut groups {
                acc += g.2;
                g.2 = acc;
            }
            // the samples to evaluate, left to right, with the edge contexts that overlap them
            // (a sweep: contexts sorted by their first column, samples ascending)
            // (only the contexts that overlap a sample to evaluate)
            ents.retain(|t| t.2 < t.3 && t.2 <= c_max && t.3 > c_min);
            ents.sort_by_key(|t| t.2);
            active.clear();
            let (mut ti, mut gi) = (0usize, 0usize);
            let mut changed = true;
            for &c in &todo {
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
                for (ei, ctx, _, _) in &active {
                    let e = &self.edges[*ei as usize];
                    value += e.w * ctx.value(k, e, grid.x(c) - e.a[0]);
                    evaluations += 1;
                }
                while gi < groups.len() && groups[gi].0 <= c {
                    gi += 1;
                }
                let acc = if gi == 0 { 0.0 } else { groups[gi - 1].2 };
                orow[c] = value + acc >= level;
            }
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
    fn separated(&self, hits: &[u32], px: f64, py: f64, half: f64, tol: f64) -> bool {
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

    /// The point-evaluation index, built on first use.
    #[inline]
    fn point_index(&self) -> &PointIndex {
        self.index
            .get_or_init(|| PointIndex::build(&self.edges, self.kernel.radius()))
    }

    /// Calls `f(edge, α, β)` for every edge that may meet the kernel's support
    /// `[p₁ − R, p₁ + R] × [p₂ − R, p₂ + R]` (each edge once).
    #[inline]
    fn for_candidates(&self, p: Point2<f64>, mut f: impl FnMut(&Edge, f64, f64)) {
        let index = self.point_index();
        if index.all {
            for e in &self.edges {
                f(e, p.x - e.a[0], p.y - e.a[1]);
            }
            return;
        }
        if index.xs.is_empty() {
            return;
        }
        let r = self.kernel.radius();
        with_scratch(|ids| {
            index.edges_in(p.x - r, p.x + r, p.y - r, p.y + r, ids);
            for &i in ids.iter() {
                let e = &self.edges[i as usize];
                f(e, p.x - e.a[0], p.y - e.a[1]);
            }
        })
    }

    /// `G(p)` as the plain sum over every edge (no index): the reference of the indexed
    /// evaluation, and its fallback for extents that cannot be binned.
    fn value_by_all_edges(&self, p: Point2<f64>) -> f64 {
        let k = &*self.kernel.b;
        let mut sum = 0.0;
        for e in &self.edges {
            if e.e2 > 0.0 {
                if let Some(ctx) = RowCtx::new(k, e, p.y - e.a[1]) {
                    sum += e.w * ctx.value(k, e, p.x - e.a[0]);
                }
            }
        }
        sum
    }
}

/// 2⁵²: from here on every `f64` is an integer.
const TWO_52: f64 = 4_503_599_627_370_496.0;

/// `⌈v⌉` clamped to `0..=hi` (NaN: 0), without a libm call (the baseline x86-64 target has
/// no rounding instruction; `floor` and `ceil` are function calls there).
#[inline(always)]
fn ceil_index(v: f64, hi: usize) -> usize {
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
fn floor_index_after(v: f64, hi: usize) -> usize {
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
const MAX_SEPARATED: usize = 8;

/// `r` with the safety margin of the decided-box test (so that rounding cannot shrink a box).
#[inline]
fn full_width(r: f64) -> f64 {
    r * (1.0 + 1e-9) + 1e-12 * r
}

/// For every row of the band `r0 .. r0 + nr` where the non-horizontal edge `e` meets the kernel
/// window: `f(row, context, c_lo, c_far)`, where columns `c_lo .. c_far` need the direct
/// evaluation and columns from `c_far` on receive the exact far-left constant `context.far`.
#[inline]
fn edge_rows(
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
fn row_columns(k: &Bspline1, e: &Edge, grid: &Grid, ctx: &RowCtx) -> (usize, usize) {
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
fn union_into(v: &mut [(usize, usize)], out: &mut Vec<(usize, usize)>) {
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
fn intersect_into(x: &[(usize, usize)], y: &[(usize, usize)], out: &mut Vec<(usize, usize)>) {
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
fn first_col(cols: usize, est: f64, pred: impl Fn(usize) -> bool) -> usize {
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

impl Field for AreaSpline {
    /// `G(p)`, exact (closed form). Only the edges near `p` are evaluated (those that may meet
    /// `[X, p₁ + R] × [Y, p₂ + R]`, with `X`, `Y` the index's lattice lines just left of and
    /// above the kernel window); the far-left constants of all the edges left of `X` come from
    /// the rings' crossings of the line `x = X`, counted once when the index is built. The cost
    /// therefore depends on the edges near `p`, not on how many lie in its row.
    fn value(&self, p: Point2<f64>) -> f64 {
        let index = self.point_index();
        if index.all {
            return self.value_by_all_edges(p);
        }
        if index.xs.is_empty() {
            return 0.0;
        }
        let k = &*self.kernel.b;
        let r = k.radius;
        let i = PointIndex::lattice(&index.xs, index.inv_s, p.x - r);
        let j = PointIndex::lattice(&index.ys, index.inv_s, p.y - r);
        let (xl, yl) = (index.xs[i], index.ys[j]);
        let phi = |y: f64| k.c(p.y - y);
        with_scratch(|ids| {
            index.edges_in(xl, p.x + r, yl, p.y + r, ids);
            let mut sum = index.up[i * index.ys.len() + j];
            for &id in ids.iter() {
                let e = &self.edges[id as usize];
                let mut t = 0.0;
                if e.e2 > 0.0 {
                    if let Some(ctx) = RowCtx::new(k, e, p.y - e.a[1]) {
                        t = ctx.value(k, e, p.x - e.a[0]);
                    }
                }
                // Minus what the crossing counts and the telescoped far-left constants already
                // hold for this edge (its part at x < X and its crossing of x = X).
                match (e.a[0] < xl, e.b[0] < xl) {
                    (true, true) => t -= phi(e.b[1]) - phi(e.a[1]),
                    (true, false) => {
                        t += phi(e.a[1]);
                        if crossing_y(e, xl) < yl {
                            t -= 1.0;
                        }
                    }
                    (false, true) => {
                        t -= phi(e.b[1]);
                        if crossing_y(e, xl) < yl {
                            t += 1.0;
                        }
                    }
                    (false, false) => {}
                }
                sum += e.w * t;
            }
            sum
        })
    }

    /// `∇G = Σ (−e₂, e₁) ∫₀¹ B(α − t e₁) B(β − t e₂) dt`, exact.
    fn gradient(&self, p: Point2<f64>) -> Vector2<f64> {
        let k = &*self.kernel.b;
        let r = k.radius;
        let mut g = Vector2::zeros();
        self.for_candidates(p, |e, alpha, beta| {
            if alpha - e.xmax + e.a[0] >= r || alpha - e.xmin + e.a[0] <= -r {
                return;
            }
            let bb = edge_gradient_integral(k, e, alpha, beta);
            g.x += e.w * (-e.e2) * bb;
            g.y += e.w * e.e1 * bb;
        });
        g
    }

    /// `H₁₁ = Σ −e₂ ∫B′(x)B(y)`, `H₁₂ = Σ −e₂ ∫B(x)B′(y)`, `H₂₂ = Σ e₁ ∫B(x)B′(y)`, exact.
    /// For degree 0 this is the pointwise (almost everywhere) Hessian, identically 0.
    fn hessian(&self, p: Point2<f64>) -> Matrix2<f64> {
        let k = &*self.kernel.b;
        let r = k.radius;
        let (mut h11, mut h12, mut h22) = (0.0, 0.0, 0.0);
        if k.degree == 0 {
            return Matrix2::zeros();
        }
        self.for_candidates(p, |e, alpha, beta| {
            if alpha - e.xmax + e.a[0] >= r || alpha - e.xmin + e.a[0] <= -r {
                return;
            }
            let [_, dbb, bdb] = edge_derivative_integrals(k, e, alpha, beta);
            h11 += e.w * (-e.e2) * dbb;
            h12 += e.w * (-e.e2) * bdb;
            h22 += e.w * e.e1 * bdb;
        });
        Matrix2::new(h11, h12, h12, h22)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Values around every kind of boundary: integers, their neighbours, ±0, ±∞, NaN, huge.
    fn awkward_values() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            1e300,
            -1e300,
        ];
        for i in -3..=12 {
            let x = i as f64;
            v.extend([x, x + 0.5, x + 1e-12, x - 1e-12, x.next_up(), x.next_down()]);
        }
        v
    }

    /// The libm-free roundings are the libm expressions they replace, for every kind of value.
    #[test]
    fn index_roundings_equal_libm() {
        for hi in [0usize, 1, 2, 7, 10, 1 << 60] {
            let mut values = awkward_values();
            values.extend([TWO_52, TWO_52 + 1.0, TWO_52 - 0.5, 2.0 * TWO_52 + 2.0, 1e17]);
            for v in values {
                let reference = if v.is_nan() {
                    0
                } else {
                    v.ceil().clamp(0.0, hi as f64) as usize
                };
                assert_eq!(ceil_index(v, hi), reference, "ceil {v} {hi}");
                let reference = (v.floor() + 1.0).clamp(0.0, hi as f64) as usize;
                assert_eq!(floor_index_after(v, hi), reference, "floor {v} {hi}");
            }
        }
    }

    /// The libm-free knot interval is the floor-based one.
    #[test]
    fn piece_equals_the_floor_definition() {
        for d in 0..=4usize {
            for h in [0.3, 1.0, 1.7] {
                let k = Bspline1::new(d, h);
                let r = k.radius;
                let mut values = awkward_values();
                values.extend((-40..=40).map(|i| i as f64 * 0.1 * r));
                values.extend((0..=d + 1).flat_map(|j| {
                    let kj = -r + j as f64 * h;
                    [kj, kj.next_up(), kj.next_down()]
                }));
                for s in values {
                    let j = ((s + r) * k.inv_h).floor();
                    let reference = if j <= 0.0 {
                        0
                    } else if j >= d as f64 {
                        d
                    } else {
                        j as usize
                    };
                    assert_eq!(k.piece(s), reference, "d={d} h={h} s={s}");
                }
            }
        }
    }

    /// The same spline evaluated without the point index (every edge, band formulation).
    fn unindexed(g: &AreaSpline) -> AreaSpline {
        let mut brute = g.clone();
        brute.index = std::sync::OnceLock::from(PointIndex {
            all: true,
            ..PointIndex::default()
        });
        brute
    }

    /// Rings on an integer grid (vertices on the index's lattice lines, vertical and
    /// horizontal edges along them, shared and reversed edges), from a seed.
    fn lattice_rings(seed: u64, n: usize, span: i64) -> Vec<Vec<Point2<f64>>> {
        let mut st = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = |m: i64| {
            st = st
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((st >> 33) % m as u64) as i64
        };
        let mut rings = Vec::new();
        for _ in 0..n {
            let (x, y) = (next(span), next(span));
            let (w, h) = (1 + next(span / 2), 1 + next(span / 2));
            let p = |a: i64, b: i64| Point2::new(a as f64, b as f64);
            let ring = match next(4) {
                // rectangles, either orientation (holes and overlaps)
                0 => vec![p(x, y), p(x + w, y), p(x + w, y + h), p(x, y + h)],
                1 => vec![p(x, y), p(x, y + h), p(x + w, y + h), p(x + w, y)],
                // triangles with long diagonal edges
                2 => vec![p(x, y), p(x + 3 * w, y + h), p(x + w, y + 3 * h)],
                // a random polygon (may self-intersect)
                _ => (0..3 + next(6))
                    .map(|_| p(next(span * 2), next(span * 2)))
                    .collect(),
            };
            if shoelace(&ring).abs() > 0.0 {
                rings.push(ring);
            }
        }
        rings
    }

    /// The indexed point evaluation (value, gradient, Hessian) equals the plain sum over
    /// every edge, for lattice-aligned rings, points on and beside lattice lines and kernel
    /// windows, points outside the rings' extent, and every degree.
    #[test]
    fn indexed_point_evaluation_equals_the_sum_over_every_edge() {
        let mut checked = 0;
        for seed in 0..24u64 {
            let rings = lattice_rings(seed, 1 + (seed as usize % 7) * 5, 40);
            if rings.is_empty() {
                continue;
            }
            for (d, h) in [(3, 1.0), (3, 0.5), (1, 1.0), (0, 2.0), (2, 0.75), (4, 3.0)] {
                let Ok(g) = AreaSpline::new(rings.clone(), Kernel::new(d, h).unwrap()) else {
                    continue;
                };
                let brute = unindexed(&g);
                let r = g.kernel.radius();
                let mut pts = Vec::new();
                for i in -6..=90 {
                    for j in [-7.0, -0.5, 0.0, 3.0, 17.25, 40.0, 41.0 + r, 79.5] {
                        let x = i as f64 * 0.5;
                        pts.push(Point2::new(x, j));
                        pts.push(Point2::new(j, x));
                        pts.push(Point2::new(x + r, j - r));
                        pts.push(Point2::new(x + 1e-9, j.next_up()));
                    }
                }
                for q in pts {
                    let (a, b) = (g.value(q), brute.value(q));
                    assert!(
                        (a - b).abs() <= 1e-12,
                        "seed {seed} d {d} h {h} at {q}: {a} vs {b}"
                    );
                    let (ga, gb) = (g.gradient(q), brute.gradient(q));
                    assert!((ga - gb).norm() <= 1e-12, "gradient at {q}: {ga} vs {gb}");
                    let (ha, hb) = (g.hessian(q), brute.hessian(q));
                    assert!((ha - hb).norm() <= 1e-11, "hessian at {q}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 100_000, "{checked}");
    }

    /// The degree-specialised edge evaluation (the value's windowed integral and the
    /// gradient's) is the dynamic one, bit for bit.
    #[test]
    fn specialised_degrees_equal_the_generic_evaluation() {
        let mut checked = 0;
        for d in 1..=4usize {
            for h in [0.3, 0.5, 1.0, 1.7] {
                let k = Bspline1::new(d, h);
                let r = k.radius;
                for (a, b) in [
                    ([0.0, 0.0], [3.0, 2.0]),
                    ([1.0, -1.0], [0.2, 4.0]),
                    ([0.0, 0.0], [0.0, 5.0]),
                    ([2.0, 0.0], [-7.0, 0.5]),
                ] {
                    let e = merge_edges(vec![(a, b, 1)]).remove(0);
                    for i in 0..40 {
                        let beta = -r + (e.e2 + 2.0 * r) * (i as f64 + 0.37) / 40.0;
                        let Some(ctx) = RowCtx::new(&k, &e, beta) else {
                            continue;
                        };
                        let generic = RowCtx::new_in::<0>(&k, &e, beta).unwrap();
                        assert_eq!(ctx.far.to_bits(), generic.far.to_bits(), "d={d} h={h}");
                        for j in 0..40 {
                            let alpha =
                                -2.0 * r - 8.0 + (12.0 + 4.0 * r) * (j as f64 + 0.21) / 40.0;
                            let fast = ctx.value(&k, &e, alpha);
                            let slow = ctx.value_in::<0>(&k, &e, alpha);
                            assert_eq!(fast.to_bits(), slow.to_bits(), "d={d} h={h}");
                            let fast = edge_gradient_integral(&k, &e, alpha, beta);
                            let [slow, _, _] = edge_derivative_integrals(&k, &e, alpha, beta);
                            assert_eq!(fast.to_bits(), slow.to_bits(), "d={d} h={h}");
                            checked += usize::from(fast != 0.0);
                        }
                    }
                }
            }
        }
        assert!(checked > 1000, "{checked}");
    }
}
