//! Douglas–Peucker simplification of closed rings and open arcs.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::error::{check_nonneg, check_points, GeomError};

/// Result of [`simplify_closed`] / [`simplify_open`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Simplified {
    /// Kept indices into the input, strictly increasing.
    pub indices: Vec<usize>,
    /// The kept points, `points[k] = input[indices[k]]`.
    pub points: Vec<Point2<f64>>,
}

/// Squared distance from `p` to the segment `a`–`b` (to `a` if the segment is a point).
pub fn segment_distance_sq(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let ab = b - a;
    let ap = p - a;
    let l2 = ab.norm_squared();
    if l2 <= 0.0 {
        return ap.norm_squared();
    }
    let t = (ap.dot(&ab) / l2).clamp(0.0, 1.0);
    (ap - ab * t).norm_squared()
}

/// Index (in `lo+1..hi`, positions taken modulo `n`) of the point farthest from the chord
/// `pts[lo % n]`–`pts[hi % n]`, with its squared distance; the first one on ties.
pub(crate) fn farthest(pts: &[Point2<f64>], lo: usize, hi: usize) -> Option<(usize, f64)> {
    let n = pts.len();
    if hi <= lo + 1 || n == 0 {
        return None;
    }
    let a = pts[lo % n];
    let b = pts[hi % n];
    let ab = b - a;
    let l2 = ab.norm_squared();
    let inv = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
    let dist = |p: Point2<f64>| {
        let ap = p - a;
        let t = (ap.dot(&ab) * inv).clamp(0.0, 1.0);
        (ap - ab * t).norm_squared()
    };
    let mut best = (lo + 1, -1.0f64);
    // positions lo+1..hi, as at most two contiguous runs of the slice (no modulo per point)
    let mut pos = lo + 1;
    while pos < hi {
        let start = pos % n;
        let len = (hi - pos).min(n - start);
        for (k, p) in pts[start..start + len].iter().enumerate() {
            let d = dist(*p);
            if d > best.1 {
                best = (pos + k, d);
            }
        }
        pos += len;
    }
    Some(best)
}

/// Of the farthest point of `lo..mid` from its chord and that of `mid..hi` from its chord
/// (positions modulo `n`, as [`farthest`]), the farther one's position (the first on ties).
pub(crate) fn farthest_of_two(
    pts: &[Point2<f64>],
    lo: usize,
    mid: usize,
    hi: usize,
) -> Option<usize> {
    match (farthest(pts, lo, mid), farthest(pts, mid, hi)) {
        (Some(x), Some(y)) => Some(if y.1 > x.1 { y.0 } else { x.0 }),
        (x, y) => x.or(y).map(|(i, _)| i),
    }
}

/// Classic DP on positions `lo..=hi` (modulo `n`) marking kept positions in `keep` (indexed by
/// position modulo `n`).
fn dp(pts: &[Point2<f64>], lo: usize, hi: usize, tol2: f64, keep: &mut [bool]) {
    let n = pts.len();
    let mut stack = vec![(lo, hi)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        if let Some((i, d)) = farthest(pts, a, b) {
            if d > tol2 {
                keep[i % n] = true;
                stack.push((a, i));
                stack.push((i, b));
            }
        }
    }
}

/// The two anchors of a closed ring: `A` = the lexicographically smallest point (x, then y),
/// `B` = the point farthest from `A` (lexicographically smallest on ties). Both are independent of
/// where the ring starts (for rings without repeated points).
pub fn closed_anchors(ring: &[Point2<f64>]) -> (usize, usize) {
    let lex_less = |p: &Point2<f64>, q: &Point2<f64>| p.x < q.x || (p.x == q.x && p.y < q.y);
    let mut a = 0;
    for (i, p) in ring.iter().enumerate() {
        if lex_less(p, &ring[a]) {
            a = i;
        }
    }
    let pa = ring[a];
    let mut b = a;
    let mut bd = -1.0;
    for (i, p) in ring.iter().enumerate() {
        let d = (p - pa).norm_squared();
        if d > bd || (d == bd && lex_less(p, &ring[b])) {
            b = i;
            bd = d;
        }
    }
    (a, b)
}

/// Douglas–Peucker on a closed ring, independent of the start vertex.
///
/// The ring is split at two far-apart anchors ([`closed_anchors`]) and each of the two chains is
/// simplified with the point-to-segment distance and `tolerance` (px, default in
/// [`GeometryOptions`](crate::GeometryOptions) 0.8): every dropped point lies within `tolerance`
/// of the segment that replaces it. Rotating the input's start index rotates the output. At
/// least 3 points are kept whenever the ring has 3 distinct points. This function treats each
/// ring on its own; [`abstract_mask`](crate::abstract_mask) adds vertices where simplified rings
/// would self-intersect or cross.
///
/// Errors: fewer than 3 points, non-finite coordinates, negative or non-finite tolerance.
pub fn simplify_closed(ring: &[Point2<f64>], tolerance: f64) -> Result<Simplified, GeomError> {
    check_points(ring, "ring", 3)?;
    check_nonneg("dp_tolerance", tolerance)?;
    let keep = simplify_closed_mask(ring, tolerance);
    Ok(collect(ring, &keep))
}

pub(crate) fn simplify_closed_mask(ring: &[Point2<f64>], tolerance: f64) -> Vec<bool> {
    let n = ring.len();
    let (a, b) = closed_anchors(ring);
    let mut keep = vec![false; n];
    keep[a] = true;
    keep[b] = true;
    let tol2 = tolerance * tolerance;
    let bb = if b >= a { b } else { b + n };
    dp(ring, a, bb, tol2, &mut keep);
    dp(ring, bb, a + n, tol2, &mut keep);
    // at least a triangle
    if keep.iter().filter(|&&k| k).count() < 3 {
        if let Some(i) = farthest_of_two(ring, a, bb, a + n) {
            keep[i % n] = true;
        }
    }
    keep
}

/// Douglas–Peucker on an open arc with both end points kept.
pub fn simplify_open(arc: &[Point2<f64>], tolerance: f64) -> Result<Simplified, GeomError> {
    check_points(arc, "arc", 2)?;
    check_nonneg("dp_tolerance", tolerance)?;
    let keep = simplify_open_mask(arc, tolerance);
    Ok(collect(arc, &keep))
}

pub(crate) fn simplify_open_mask(arc: &[Point2<f64>], tolerance: f64) -> Vec<bool> {
    let n = arc.len();
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let tol2 = tolerance * tolerance;
    if n > 2 && arc[0] == arc[n - 1] {
        // a loop through one point: split at the farthest point, and keep at least a triangle
        if let Some((f, _)) = farthest(arc, 0, n - 1) {
            keep[f] = true;
            dp(arc, 0, f, tol2, &mut keep);
            dp(arc, f, n - 1, tol2, &mut keep);
            if keep.iter().filter(|&&k| k).count() < 4 {
                if let Some(i) = farthest_of_two(arc, 0, f, n - 1) {
                    keep[i] = true;
                }
            }
        }
        return keep;
    }
    dp(arc, 0, n - 1, tol2, &mut keep);
    keep
}

pub(crate) fn collect(pts: &[Point2<f64>], keep: &[bool]) -> Simplified {
    let indices: Vec<usize> = keep
        .iter()
        .enumerate()
        .filter(|(_, k)| **k)
        .map(|(i, _)| i)
        .collect();
    let points = indices.iter().map(|&i| pts[i]).collect();
    Simplified { indices, points }
}
