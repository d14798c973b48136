//! The edges of an area spline: merged into a multiset in canonical orientation, and their
//! exact contributions along a row (Green's theorem).

use std::cmp::Ordering;

use crate::kernel::{Bspline1, MAX_DEGREE};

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

pub(super) fn cmp_key(a: &([f64; 2], [f64; 2]), b: &([f64; 2], [f64; 2])) -> Ordering {
    a.0[1]
        .total_cmp(&b.0[1])
        .then(a.0[0].total_cmp(&b.0[0]))
        .then(a.1[1].total_cmp(&b.1[1]))
        .then(a.1[0].total_cmp(&b.1[0]))
}

/// Canonical orientation of a directed edge `p → q`: `(a, b, sign)` with `E(p,q) = sign·E(a,b)`.
pub(super) fn canonical(p: [f64; 2], q: [f64; 2]) -> ([f64; 2], [f64; 2], i64) {
    let pq = p[1] < q[1] || (p[1] == q[1] && p[0] < q[0]);
    if pq {
        (p, q, 1)
    } else {
        (q, p, -1)
    }
}

/// Sorts directed-edge records and merges equal undirected edges, dropping those whose
/// multiplicity cancels to zero. The result depends only on the multiset, not on its order.
pub(super) fn merge_edges(mut raw: Vec<([f64; 2], [f64; 2], i64)>) -> Vec<Edge> {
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
    pub(super) fn new_in<const D: usize>(k: &Bspline1, e: &Edge, beta: f64) -> Option<RowCtx> {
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
    pub(super) fn value_in<const D: usize>(&self, k: &Bspline1, e: &Edge, alpha: f64) -> f64 {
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
pub(super) fn edge_derivative_integrals(k: &Bspline1, e: &Edge, alpha: f64, beta: f64) -> [f64; 3] {
    edge_integrals_in::<0, true>(k, e, alpha, beta)
}

/// `∫B(x)B(y)` over `t ∈ [0, 1]` (the gradient's integral), the first entry of
/// [`edge_derivative_integrals`] with the same arithmetic, without the derivatives' and with
/// the degree's loops unrolled.
#[inline]
pub(super) fn edge_gradient_integral(k: &Bspline1, e: &Edge, alpha: f64, beta: f64) -> f64 {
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
pub(super) fn edge_integrals_in<const D: usize, const DERIV: bool>(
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
