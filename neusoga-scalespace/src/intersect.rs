//! Segment conflict detection (crossings, touching, collinear overlaps) among polylines, with a
//! uniform grid.

use nalgebra::Point2;

/// A polyline to check: `closed` adds the segment from the last point to the first.
pub(crate) struct Poly<'a> {
    pub pts: &'a [Point2<f64>],
    pub closed: bool,
}

impl Poly<'_> {
    fn nseg(&self) -> usize {
        let n = self.pts.len();
        if n < 2 {
            0
        } else if self.closed {
            n
        } else {
            n - 1
        }
    }
    fn seg(&self, s: usize) -> (Point2<f64>, Point2<f64>) {
        let n = self.pts.len();
        (self.pts[s], self.pts[(s + 1) % n])
    }
}

/// The orientation of `o`, `a`, `b` with an exact sign (Shewchuk's adaptive predicate, from
/// `robust`): positive when counter-clockwise in a y-up frame, zero exactly when collinear.
fn cross(o: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let c = |p: Point2<f64>| robust::Coord { x: p.x, y: p.y };
    robust::orient2d(c(o), c(a), c(b))
}

fn on_segment(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>, eps2: f64) -> bool {
    crate::simplify::segment_distance_sq(p, a, b) <= eps2
}

/// Do segments `a`–`b` and `c`–`d` meet anywhere except at one exactly shared end point?
/// Sharing an end point is allowed unless the two segments then overlap along a line.
pub(crate) fn conflict(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: Point2<f64>) -> bool {
    let scale =
        a.x.abs()
            .max(a.y.abs())
            .max(b.x.abs())
            .max(b.y.abs())
            .max(1.0);
    let eps = 1e-12 * scale;
    let eps2 = eps * eps;
    let shared = if a == c {
        Some((a, b, d))
    } else if a == d {
        Some((a, b, c))
    } else if b == c {
        Some((b, a, d))
    } else if b == d {
        Some((b, a, c))
    } else {
        None
    };
    if let Some((p, q1, q2)) = shared {
        if (a == c && b == d) || (a == d && b == c) {
            return true;
        }
        // overlap iff collinear and pointing the same way from p
        let u = q1 - p;
        let v = q2 - p;
        let cr = u.x * v.y - u.y * v.x;
        return cr.abs() <= 1e-12 * u.norm() * v.norm() && u.dot(&v) > 0.0;
    }
    let d1 = cross(c, d, a);
    let d2 = cross(c, d, b);
    let d3 = cross(a, b, c);
    let d4 = cross(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    on_segment(a, c, d, eps2)
        || on_segment(b, c, d, eps2)
        || on_segment(c, a, b, eps2)
        || on_segment(d, a, b, eps2)
}

/// All conflicting segment pairs: `((poly, seg), (poly, seg))`. Consecutive segments of one
/// polyline may share their common vertex (but must not fold back onto each other).
pub(crate) fn conflicts(polys: &[Poly<'_>]) -> Vec<((usize, usize), (usize, usize))> {
    let mut total = 0usize;
    let mut lensum = 0.0;
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in polys {
        for s in 0..p.nseg() {
            let (a, b) = p.seg(s);
            lensum += (b - a).norm();
            total += 1;
            x0 = x0.min(a.x).min(b.x);
            y0 = y0.min(a.y).min(b.y);
            x1 = x1.max(a.x).max(b.x);
            y1 = y1.max(a.y).max(b.y);
        }
    }
    if total < 2 {
        return Vec::new();
    }
    let area = ((x1 - x0) * (y1 - y0)).max(1e-300);
    let cell = (2.0 * lensum / total as f64)
        .max((area / total as f64).sqrt())
        .max(1e-9);
    let gx = (((x1 - x0) / cell).floor() as u64 + 1).min(1 << 31);
    let key = |x: f64, y: f64| -> u64 {
        // `as` truncates and saturates: the floor of the non-negative values, 0 below
        let cx = (((x - x0) / cell) as u64).min(gx - 1);
        let cy = ((y - y0) / cell) as u64;
        cy * gx + cx
    };
    // (cell, poly, seg)
    let mut entries: Vec<(u64, u32, u32)> = Vec::with_capacity(total * 2);
    let pad = 1e-9 * cell;
    for (pi, p) in polys.iter().enumerate() {
        for s in 0..p.nseg() {
            let (a, b) = p.seg(s);
            let len = (b - a).norm();
            let pieces = ((len / cell).ceil() as usize).max(1);
            let mut prev: Option<u64> = None;
            for k in 0..pieces {
                let t0 = k as f64 / pieces as f64;
                let t1 = (k + 1) as f64 / pieces as f64;
                let u = a + (b - a) * t0;
                let v = a + (b - a) * t1;
                let (lx, hx) = (u.x.min(v.x) - pad, u.x.max(v.x) + pad);
                let (ly, hy) = (u.y.min(v.y) - pad, u.y.max(v.y) + pad);
                let k00 = key(lx, ly);
                let k11 = key(hx, hy);
                let (cx0, cy0) = (k00 % gx, k00 / gx);
                let (cx1, cy1) = (k11 % gx, k11 / gx);
                for cy in cy0..=cy1 {
                    for cx in cx0..=cx1 {
                        let kk = cy * gx + cx;
                        if prev != Some(kk) {
                            entries.push((kk, pi as u32, s as u32));
                        }
                        prev = Some(kk);
                    }
                }
            }
        }
    }
    entries.sort_unstable();
    entries.dedup();
    let mut out = Vec::new();
    let mut i = 0;
    while i < entries.len() {
        let mut j = i + 1;
        while j < entries.len() && entries[j].0 == entries[i].0 {
            j += 1;
        }
        for u in i..j {
            for v in u + 1..j {
                let (_, pu, su) = entries[u];
                let (_, pv, sv) = entries[v];
                let (pu, su, pv, sv) = (pu as usize, su as usize, pv as usize, sv as usize);
                if pu == pv && su == sv {
                    continue;
                }
                let (a, b) = polys[pu].seg(su);
                let (c, d) = polys[pv].seg(sv);
                if pu == pv {
                    let ns = polys[pu].nseg();
                    let adjacent = su + 1 == sv
                        || sv + 1 == su
                        || (polys[pu].closed
                            && ns > 2
                            && ((su == 0 && sv == ns - 1) || (sv == 0 && su == ns - 1)));
                    let adjacent = adjacent || (polys[pu].closed && ns == 2);
                    if adjacent {
                        // they share a vertex; conflict only if folding back onto each other
                        if shared_fold(a, b, c, d) {
                            out.push(((pu, su), (pv, sv)));
                        }
                        continue;
                    }
                }
                if conflict(a, b, c, d) {
                    out.push(((pu, su), (pv, sv)));
                }
            }
        }
        i = j;
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// For two segments with a common vertex: do they fold back onto each other?
fn shared_fold(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: Point2<f64>) -> bool {
    let (p, q1, q2) = if b == c {
        (b, a, d)
    } else if a == d {
        (a, b, c)
    } else if a == c {
        (a, b, d)
    } else if b == d {
        (b, a, c)
    } else {
        // consecutive segments always share a vertex; anything else is a real conflict
        return true;
    };
    let u = q1 - p;
    let v = q2 - p;
    let cr = u.x * v.y - u.y * v.x;
    cr.abs() <= 1e-12 * u.norm() * v.norm() && u.dot(&v) > 0.0
}
