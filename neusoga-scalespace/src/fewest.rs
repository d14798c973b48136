//! Fewest-vertex simplification of closed rings and open arcs (the min-# problem of Imai and
//! Iri, on the curve's own samples).
//!
//! A segment between two samples is *admissible* when every sample between them lies within
//! the tolerance of it (the guarantee of Douglas–Peucker). The simplification is a path of
//! admissible segments with the fewest segments and, among those, the least sum of squared
//! distances of the dropped samples to the lines that replace them (the tie-break of potrace's
//! optimal polygon).
//!
//! A closed ring is searched from one anchor (the one Douglas–Peucker starts from), so the
//! result is the fewest vertices among the polygons through it; with the scan limit below, the
//! fewest among those whose segments span at most [`SCAN_LIMIT`] samples before the merge.
//! Whatever the search gives, Douglas–Peucker's polygon at the same tolerance is taken when it
//! has fewer vertices, so the result never has more.
//!
//! The admissible segments from `i` are found in one forward scan: every sample `k` farther
//! than the tolerance from `i` admits the directions within `asin(tol / |p_k − p_i|)` of its
//! own, so the directions that pass within the tolerance of all samples seen so far are an
//! interval of angles that only shrinks; the scan stops when it is empty. A direction inside the
//! interval is a segment that passes every sample within the tolerance as a ray; it is a segment
//! doing so as well when it reaches at least as far from `i` as every sample before it, and the
//! rare backtracking segments are checked sample by sample. A scan looks at most
//! [`SCAN_LIMIT`] samples ahead, so the search costs `O(n · SCAN_LIMIT)`; where a scan was cut
//! (straight sides), a last pass drops every vertex whose two segments one admissible segment
//! replaces.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::{check_nonneg, check_points, GeomError};
use crate::simplify::{
    closed_anchors, collect, farthest, farthest_of_two, segment_distance_sq, simplify_closed_mask,
    simplify_open_mask, Simplified,
};

/// How a control polygon is simplified from its base curve; both keep every dropped sample
/// within the tolerance of the segment that replaces it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Simplification {
    /// Douglas–Peucker ([`simplify_closed`](crate::simplify_closed)): the paper's method.
    #[default]
    DouglasPeucker,
    /// The fewest vertices under the tolerance ([`fewest_closed`], [`fewest_open`]).
    FewestVertices,
}

/// The most samples a scan for admissible segments looks ahead (module docs).
pub const SCAN_LIMIT: usize = 48;

/// Relative slack of the admissibility tests, so that a sample exactly at the tolerance (a
/// staircase of pixel mid-edge points at 0.5 px) is admitted whatever the rounding.
const SLACK: f64 = 1e-9;

/// The fewest-vertex simplification of a closed ring, independent of the start vertex.
///
/// The search starts from the first anchor of [`closed_anchors`], which depends on the ring,
/// not on where it starts (module docs). At least 3 points are kept whenever the ring has 3
/// distinct points.
///
/// Errors: fewer than 3 points, non-finite coordinates, negative or non-finite tolerance.
pub fn fewest_closed(ring: &[Point2<f64>], tolerance: f64) -> Result<Simplified, GeomError> {
    check_points(ring, "ring", 3)?;
    check_nonneg("dp_tolerance", tolerance)?;
    Ok(collect(ring, &fewest_closed_mask(ring, tolerance)))
}

/// The fewest-vertex simplification of an open arc with both end points kept (an arc whose
/// ends coincide, a loop through one point, keeps at least a triangle).
///
/// Errors: fewer than 2 points, non-finite coordinates, negative or non-finite tolerance.
pub fn fewest_open(arc: &[Point2<f64>], tolerance: f64) -> Result<Simplified, GeomError> {
    check_points(arc, "arc", 2)?;
    check_nonneg("dp_tolerance", tolerance)?;
    Ok(collect(arc, &fewest_open_mask(arc, tolerance)))
}

pub(crate) fn fewest_closed_mask(ring: &[Point2<f64>], tolerance: f64) -> Vec<bool> {
    fewer(
        search_closed(ring, tolerance),
        simplify_closed_mask(ring, tolerance),
    )
}

pub(crate) fn fewest_open_mask(arc: &[Point2<f64>], tolerance: f64) -> Vec<bool> {
    fewer(
        search_open(arc, tolerance),
        simplify_open_mask(arc, tolerance),
    )
}

/// `a` unless `b` keeps fewer points.
fn fewer(a: Vec<bool>, b: Vec<bool>) -> Vec<bool> {
    let count = |k: &[bool]| k.iter().filter(|&&x| x).count();
    if count(&b) < count(&a) {
        b
    } else {
        a
    }
}

/// The search of [`fewest_closed`] over the candidates.
fn search_closed(ring: &[Point2<f64>], tolerance: f64) -> Vec<bool> {
    let n = ring.len();
    let (a, b) = closed_anchors(ring);
    let best = Paths::new(ring, tolerance).shortest(a, a + n);
    let mut keep = vec![false; n];
    for p in best.0 {
        keep[p % n] = true;
    }
    // at least a triangle
    if keep.iter().filter(|&&k| k).count() < 3 {
        let bb = if b >= a { b } else { b + n };
        keep[a] = true;
        keep[b] = true;
        if let Some(i) = farthest_of_two(ring, a, bb, a + n) {
            keep[i % n] = true;
        }
    }
    keep
}

/// The search of [`fewest_open`] over the candidates.
fn search_open(arc: &[Point2<f64>], tolerance: f64) -> Vec<bool> {
    let n = arc.len();
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut paths = Paths::new(arc, tolerance);
    if n > 2 && arc[0] == arc[n - 1] {
        // a loop through one point: split at the farthest point, and keep at least a triangle
        if let Some((f, _)) = farthest(arc, 0, n - 1) {
            for p in paths
                .shortest(0, f)
                .0
                .into_iter()
                .chain(paths.shortest(f, n - 1).0)
            {
                keep[p] = true;
            }
            if keep.iter().filter(|&&k| k).count() < 4 {
                if let Some(i) = farthest_of_two(arc, 0, f, n - 1) {
                    keep[i] = true;
                }
            }
        }
        return keep;
    }
    for p in paths.shortest(0, n - 1).0 {
        keep[p] = true;
    }
    keep
}

/// Shortest admissible paths over the samples of one curve (positions taken modulo `n`), with
/// the buffers of the search.
struct Paths {
    /// The samples twice over, so that a position indexes them without a modulo.
    pts: Vec<Point2<f64>>,
    tol: f64,
    /// Prefix sums over positions `0..2n` of x, y, x², xy, y² relative to `pts[0]`.
    sums: Vec<[f64; 5]>,
    /// Per position of the current search: (segments, squared error, predecessor).
    best: Vec<(usize, f64, usize)>,
}

impl Paths {
    fn new(pts: &[Point2<f64>], tol: f64) -> Self {
        let n = pts.len();
        let o = pts[0];
        let mut sums = Vec::with_capacity(2 * n + 1);
        let mut acc = [0.0; 5];
        sums.push(acc);
        for k in 0..2 * n {
            let d = pts[k % n] - o;
            acc[0] += d.x;
            acc[1] += d.y;
            acc[2] += d.x * d.x;
            acc[3] += d.x * d.y;
            acc[4] += d.y * d.y;
            sums.push(acc);
        }
        Paths {
            pts: pts.iter().chain(pts).copied().collect(),
            tol,
            sums,
            best: Vec::new(),
        }
    }

    fn at(&self, pos: usize) -> Point2<f64> {
        self.pts[pos]
    }

    /// Sum of the squared distances of the samples strictly between positions `i` and `j` to
    /// the line through them (to the point, if they coincide).
    fn error(&self, i: usize, j: usize) -> f64 {
        if j <= i + 1 {
            return 0.0;
        }
        let (lo, hi) = (&self.sums[i + 1], &self.sums[j]);
        let cnt = (j - i - 1) as f64;
        let a = self.at(i) - self.pts[0];
        // second moments about `a`
        let sxx = hi[2] - lo[2] - 2.0 * a.x * (hi[0] - lo[0]) + cnt * a.x * a.x;
        let sxy = hi[3] - lo[3] - a.x * (hi[1] - lo[1]) - a.y * (hi[0] - lo[0]) + cnt * a.x * a.y;
        let syy = hi[4] - lo[4] - 2.0 * a.y * (hi[1] - lo[1]) + cnt * a.y * a.y;
        let d = self.at(j) - self.at(i);
        let l2 = d.norm_squared();
        if l2 == 0.0 {
            return (sxx + syy).max(0.0);
        }
        // normal (−dy, dx) / |d|
        let (nx, ny) = (-d.y, d.x);
        ((nx * nx * sxx + 2.0 * nx * ny * sxy + ny * ny * syy) / l2).max(0.0)
    }

    /// Whether every sample strictly between positions `i` and `j` lies within the tolerance
    /// of the segment between them, checked sample by sample.
    fn admissible_exactly(&self, i: usize, j: usize) -> bool {
        let (a, b) = (self.at(i), self.at(j));
        let t2 = self.tol * self.tol * (1.0 + SLACK);
        (i + 1..j).all(|k| segment_distance_sq(self.at(k), a, b) <= t2)
    }

    /// The admissible segments from position `i` up to position `end`, in increasing order of
    /// their end, passed to `visit`; returns whether the scan was cut by [`SCAN_LIMIT`].
    fn scan(&self, i: usize, end: usize, mut visit: impl FnMut(usize)) -> bool {
        let t2 = self.tol * self.tol;
        let p = self.at(i);
        let last = end.min(i + SCAN_LIMIT);
        // the directions that pass within the tolerance of every sample so far; None = all
        let mut wedge: Option<Wedge> = None;
        let mut rmax2 = 0.0f64;
        for j in i + 1..=last {
            let d: Vector2<f64> = self.at(j) - p;
            let r2 = d.norm_squared();
            let in_wedge = match &wedge {
                None => true,
                // a segment of zero length passes within the tolerance only of samples that
                // are within it of its point: then there is no wedge yet
                Some(w) => r2 > 0.0 && w.contains(d, d.x.abs() + d.y.abs()),
            };
            if j == i + 1
                || (in_wedge && (r2 >= rmax2 * (1.0 - SLACK) || self.admissible_exactly(i, j)))
            {
                visit(j);
            }
            if r2 > t2 {
                let w = Wedge::around(d, r2, self.tol);
                wedge = match wedge {
                    None => Some(w),
                    Some(v) => match v.intersect(&w) {
                        Some(x) => Some(x),
                        None => return false,
                    },
                };
            }
            rmax2 = rmax2.max(r2);
        }
        last < end
    }

    /// The admissible path from position `from` to position `to` (`from < to`, positions
    /// modulo `n`) with the fewest segments, then the least squared error: its positions,
    /// `from` and `to` included, and the error.
    fn shortest(&mut self, from: usize, to: usize) -> (Vec<usize>, f64) {
        let len = to - from;
        let mut best = std::mem::take(&mut self.best);
        best.clear();
        best.resize(len + 1, (usize::MAX, f64::INFINITY, 0));
        best[0] = (0, 0.0, 0);
        let mut cut = false;
        for s in 0..len {
            let (count, err, _) = best[s];
            if count == usize::MAX {
                continue;
            }
            let i = from + s;
            cut |= self.scan(i, to, |j| {
                let cur = &mut best[j - from];
                if count + 1 > cur.0 {
                    return;
                }
                let e = err + self.error(i, j);
                if count + 1 < cur.0 || e < cur.1 {
                    *cur = (count + 1, e, s);
                }
            });
        }
        let mut path = vec![to];
        let mut t = len;
        while t > 0 {
            t = best[t].2;
            path.push(from + t);
        }
        path.reverse();
        let err = best[len].1;
        self.best = best;
        if cut {
            self.merge(&mut path);
        }
        (path, err)
    }

    /// Drops every inner vertex of `path` whose two segments one admissible segment replaces.
    fn merge(&self, path: &mut Vec<usize>) {
        let mut k = 1;
        while k + 1 < path.len() {
            if self.admissible_exactly(path[k - 1], path[k + 1]) {
                path.remove(k);
            } else {
                k += 1;
            }
        }
    }
}

/// An arc of directions narrower than π, from `lo` counter-clockwise to `hi` (vectors of the
/// lengths `lo_len` and `hi_len`, kept unnormalised: no division in the scan).
#[derive(Clone, Copy, Debug)]
struct Wedge {
    lo: Vector2<f64>,
    hi: Vector2<f64>,
    lo_len: f64,
    hi_len: f64,
}

impl Wedge {
    /// The directions of the rays from the origin that pass within `t` of `q` (`|q|² = r2 >
    /// t²`): the angle of `q` ± `asin(t / |q|)`.
    fn around(q: Vector2<f64>, r2: f64, t: f64) -> Wedge {
        // |lo| = |hi| = |q|·√(c² + t²) = r2
        let c = (r2 - t * t).sqrt();
        Wedge {
            lo: Vector2::new(q.x * c + q.y * t, q.y * c - q.x * t),
            hi: Vector2::new(q.x * c - q.y * t, q.y * c + q.x * t),
            lo_len: r2,
            hi_len: r2,
        }
    }

    /// Whether direction `d`, of length at most `len`, lies in the arc (with a relative slack of
    /// [`SLACK`]).
    fn contains(&self, d: Vector2<f64>, len: f64) -> bool {
        self.lo.perp(&d) >= -SLACK * self.lo_len * len
            && d.perp(&self.hi) >= -SLACK * self.hi_len * len
    }

    /// The intersection of two arcs narrower than π: one arc or none.
    fn intersect(&self, other: &Wedge) -> Option<Wedge> {
        let (lo, lo_len) = if self.contains(other.lo, other.lo_len) {
            (other.lo, other.lo_len)
        } else if other.contains(self.lo, self.lo_len) {
            (self.lo, self.lo_len)
        } else {
            return None;
        };
        let (hi, hi_len) = if self.contains(other.hi, other.hi_len) {
            (other.hi, other.hi_len)
        } else if other.contains(self.hi, self.hi_len) {
            (self.hi, self.hi_len)
        } else {
            return None;
        };
        Some(Wedge {
            lo,
            hi,
            lo_len,
            hi_len,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::{simplify_closed, simplify_open};
    use proptest::prelude::*;

    fn p(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    /// Every sample between consecutive kept positions lies within `tol` of their segment.
    fn within(pts: &[Point2<f64>], kept: &[usize], closed: bool, tol: f64) -> bool {
        let n = pts.len();
        let m = kept.len();
        let spans = if closed { m } else { m - 1 };
        (0..spans).all(|s| {
            let lo = kept[s];
            let hi = if s + 1 < m { kept[s + 1] } else { kept[0] + n };
            let (a, b) = (pts[lo % n], pts[hi % n]);
            (lo + 1..hi).all(|k| segment_distance_sq(pts[k % n], a, b) <= tol * tol * (1.0 + 1e-6))
        })
    }

    /// The fewest vertices of an open path by brute force: breadth-first over all segments
    /// checked sample by sample.
    fn brute_open(pts: &[Point2<f64>], tol: f64) -> usize {
        let n = pts.len();
        let mut dist = vec![usize::MAX; n];
        dist[0] = 1;
        for i in 0..n {
            if dist[i] == usize::MAX {
                continue;
            }
            for j in i + 1..n {
                let ok = (i + 1..j).all(|k| {
                    segment_distance_sq(pts[k], pts[i], pts[j]) <= tol * tol * (1.0 + 1e-9)
                });
                if ok {
                    dist[j] = dist[j].min(dist[i] + 1);
                }
            }
        }
        dist[n - 1]
    }

    fn wobbly(n: usize, seed: u64, amp: f64) -> Vec<Point2<f64>> {
        let mut s = seed | 1;
        (0..n)
            .map(|k| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                let t = k as f64 / n as f64 * std::f64::consts::TAU;
                let r = 20.0 + 4.0 * (3.0 * t).sin() + amp * ((s % 1000) as f64 / 1000.0 - 0.5);
                p(r * t.cos(), r * t.sin())
            })
            .collect()
    }

    #[test]
    fn a_square_keeps_its_corners() {
        let mut ring = Vec::new();
        for k in 0..10 {
            ring.push(p(k as f64, 0.0));
        }
        for k in 0..10 {
            ring.push(p(10.0, k as f64));
        }
        for k in 0..10 {
            ring.push(p(10.0 - k as f64, 10.0));
        }
        for k in 0..10 {
            ring.push(p(0.0, 10.0 - k as f64));
        }
        let s = fewest_closed(&ring, 0.1).unwrap();
        assert_eq!(
            s.points,
            vec![p(0.0, 0.0), p(10.0, 0.0), p(10.0, 10.0), p(0.0, 10.0)]
        );
    }

    #[test]
    fn a_long_straight_side_beyond_the_scan_limit_is_one_segment() {
        let n = 3 * SCAN_LIMIT;
        let arc: Vec<_> = (0..n).map(|k| p(k as f64, 0.0)).collect();
        let s = fewest_open(&arc, 0.5).unwrap();
        assert_eq!(s.indices, vec![0, n - 1]);
    }

    #[test]
    fn rotating_the_start_rotates_the_output() {
        let ring = wobbly(200, 7, 1.0);
        let s = fewest_closed(&ring, 0.6).unwrap();
        for shift in [1, 37, 199] {
            let mut r = ring.clone();
            r.rotate_left(shift);
            let t = fewest_closed(&r, 0.6).unwrap();
            let mut a = s.points.clone();
            let mut b = t.points.clone();
            let key = |q: &Point2<f64>| (q.x, q.y);
            a.sort_by(|u, v| key(u).partial_cmp(&key(v)).unwrap());
            b.sort_by(|u, v| key(u).partial_cmp(&key(v)).unwrap());
            assert_eq!(a, b, "shift {shift}");
        }
    }

    #[test]
    fn a_loop_through_one_point_keeps_a_triangle() {
        let arc = vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 0.0)];
        let s = fewest_open(&arc, 5.0).unwrap();
        assert!(s.indices.len() >= 4, "{:?}", s.indices);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(fewest_closed(&[p(0.0, 0.0), p(1.0, 0.0)], 1.0).is_err());
        assert!(fewest_open(&[p(0.0, 0.0), p(1.0, 0.0)], -1.0).is_err());
        assert!(fewest_open(&[p(0.0, f64::NAN), p(1.0, 0.0)], 1.0).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Within the tolerance, optimal against brute force, and never more vertices than
        /// Douglas–Peucker on open arcs.
        #[test]
        fn open_arcs_are_optimal(
            n in 2usize..48, seed in any::<u64>(), amp in 0.0f64..6.0, tol in 0.05f64..3.0,
        ) {
            let mut arc = wobbly(n.max(3), seed, amp);
            arc.truncate(n);
            prop_assume!(arc[0] != arc[n - 1]);
            let s = fewest_open(&arc, tol).unwrap();
            prop_assert!(within(&arc, &s.indices, false, tol));
            // optimal (the arcs are shorter than the scan limit)
            prop_assert_eq!(s.indices.len(), brute_open(&arc, tol));
            let dp = simplify_open(&arc, tol).unwrap();
            prop_assert!(s.indices.len() <= dp.indices.len());
        }

        /// Closed rings: within the tolerance, at least a triangle, never more vertices than
        /// Douglas–Peucker, and (rings within the scan limit) no more as the tolerance grows.
        #[test]
        fn closed_rings_are_bounded_and_monotone(
            n in 3usize..300, seed in any::<u64>(), amp in 0.0f64..6.0, tol in 0.05f64..3.0,
        ) {
            let ring = wobbly(n, seed, amp);
            let s = fewest_closed(&ring, tol).unwrap();
            prop_assert!(within(&ring, &s.indices, true, tol));
            prop_assert!(s.indices.len() >= 3);
            let dp = simplify_closed(&ring, tol).unwrap();
            prop_assert!(s.indices.len() <= dp.indices.len());
            // exact below the scan limit, hence monotone there (beyond it the merge is greedy)
            if n <= SCAN_LIMIT {
                let coarser = fewest_closed(&ring, 2.0 * tol).unwrap();
                prop_assert!(coarser.indices.len() <= s.indices.len());
            }
        }
    }
}
