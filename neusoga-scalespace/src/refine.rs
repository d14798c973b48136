//! Shared machinery: choose a valid base curve per ring/arc, simplify, then add vertices until no
//! simplified segment crosses or touches another one.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::fewest::{fewest_closed_mask, fewest_open_mask, Simplification};
use crate::intersect::{conflicts, Poly};
use crate::simplify::{farthest, segment_distance_sq, simplify_closed_mask, simplify_open_mask};

/// Which curve a control polygon was simplified from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CurveSource {
    /// The fused coarse/fine curve `C_hybrid` (the normal case).
    Hybrid,
    /// The fine curve `C_fine`: the hybrid curve self-intersected, crossed another ring, flipped
    /// orientation or collapsed.
    Fine,
    /// The traced pixel-edge contour itself: the fine curve failed the same checks.
    Traced,
}

/// Keeps every point of `pts` except those exactly collinear with both neighbours (cross
/// product 0: the polygon is the same point set, e.g. straight and 45° runs of a traced
/// contour's mid-edge points); the end points of open curves are kept. All points are kept when
/// fewer than three would remain.
fn collinear_free(pts: &[Point2<f64>], closed: bool) -> Vec<bool> {
    let n = pts.len();
    let mut keep = vec![true; n];
    if n < 4 {
        return keep;
    }
    for i in 0..n {
        if !closed && (i == 0 || i + 1 == n) {
            continue;
        }
        let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
        let cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
        // collinear and going on in the same direction (not a spike turning back)
        let dot = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
        keep[i] = !(cross == 0.0 && dot > 0.0);
    }
    if keep.iter().filter(|&&k| k).count() < 3 {
        return vec![true; n];
    }
    keep
}

/// How [`settle`] simplifies: the method and its tolerance, px.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Simplify {
    pub method: Simplification,
    pub tolerance: f64,
}

/// One curve to simplify, with its candidate bases in order of preference.
pub(crate) struct Curve {
    /// Candidates (hybrid, fine, traced), all of the same kind (closed or open).
    pub candidates: Vec<Vec<Point2<f64>>>,
    /// Reference curve for the deviation of each candidate (index-aligned with it).
    pub reference: Vec<usize>,
    pub closed: bool,
    /// Required sign of the shoelace area (closed curves and open loops through one point), 0 =
    /// no requirement.
    pub sign: i8,
    pub min_area: f64,
    pub level: usize,
    /// Keep every point of the base (tiny rings, [`GeometryOptions::keep_traced_area`]).
    ///
    /// [`GeometryOptions::keep_traced_area`]: crate::GeometryOptions::keep_traced_area
    pub exact: bool,
    pub keep: Vec<bool>,
    /// The factor on the method's tolerance for this curve (1 at first, halved while its
    /// control polygon collapses or flips).
    pub scale: f64,
}

/// The smallest factor [`Curve::scale`] goes down to before segments are split instead.
const MIN_TOLERANCE_SCALE: f64 = 1.0 / 16.0;

impl Curve {
    pub(crate) fn base(&self) -> &[Point2<f64>] {
        &self.candidates[self.level]
    }
    fn last_level(&self) -> bool {
        self.level + 1 >= self.candidates.len()
    }
    fn area_ok(&self, pts: &[Point2<f64>]) -> bool {
        if self.sign == 0 {
            return true;
        }
        let a = crate::signed_area(pts);
        a * self.sign as f64 > 0.0 && a.abs() >= self.min_area
    }
    /// The simplification of the current base, at `scale` times the method's tolerance.
    fn simplify(&mut self, method: Simplify) {
        let (b, tol) = (self.base(), method.tolerance * self.scale);
        self.keep = match (self.exact, self.closed, method.method) {
            (true, _, _) => collinear_free(b, self.closed),
            (false, true, Simplification::DouglasPeucker) => simplify_closed_mask(b, tol),
            (false, false, Simplification::DouglasPeucker) => simplify_open_mask(b, tol),
            (false, true, Simplification::FewestVertices) => fewest_closed_mask(b, tol),
            (false, false, Simplification::FewestVertices) => fewest_open_mask(b, tol),
        };
    }
    pub(crate) fn kept(&self) -> Vec<usize> {
        self.keep
            .iter()
            .enumerate()
            .filter(|(_, k)| **k)
            .map(|(i, _)| i)
            .collect()
    }
    pub(crate) fn control(&self) -> Vec<Point2<f64>> {
        let b = self.base();
        self.kept().into_iter().map(|i| b[i]).collect()
    }
    /// Keeps the farthest interior point of control segment `s`; false if it has none.
    fn split(&mut self, s: usize) -> bool {
        let kept = self.kept();
        let n = self.base().len();
        if kept.is_empty() {
            return false;
        }
        let lo = kept[s % kept.len()];
        let hi = if s + 1 < kept.len() {
            kept[s + 1]
        } else if self.closed {
            kept[0] + n
        } else {
            return false;
        };
        match farthest(self.base(), lo, hi) {
            Some((i, _)) => {
                self.keep[i % n] = true;
                true
            }
            None => false,
        }
    }
    /// Upper bound of the largest distance from `pts` to the control polygon, where `pos[j]` is
    /// the (fractional) base index that `pts[j]` corresponds to: the distance to the nearest of
    /// the control segment spanning `pos[j]` and its two neighbours.
    pub(crate) fn deviation_of(&self, pts: &[Point2<f64>], pos: &[f64]) -> f64 {
        let b = self.base();
        let n = b.len();
        let kept = self.kept();
        let m = kept.len();
        if m < 2 || n == 0 {
            return 0.0;
        }
        let spans = if self.closed { m } else { m - 1 };
        let seg = |s: usize| {
            let s = s % spans;
            let lo = kept[s];
            let hi = if s + 1 < m { kept[s + 1] } else { kept[0] };
            (b[lo], b[hi])
        };
        // control segments as (start, direction, 1/|direction|²)
        let segs: Vec<(Point2<f64>, nalgebra::Vector2<f64>, f64)> = (0..spans)
            .map(|s| {
                let (a, c) = seg(s);
                let d = c - a;
                let l2 = d.norm_squared();
                (a, d, if l2 > 0.0 { 1.0 / l2 } else { 0.0 })
            })
            .collect();
        let dist = |p: Point2<f64>, s: usize| {
            let (a, d, inv) = segs[s];
            let ap = p - a;
            let t = (ap.dot(&d) * inv).clamp(0.0, 1.0);
            (ap - d * t).norm_squared()
        };
        let span_of = |i: usize| match kept.binary_search(&i) {
            Ok(s) => s,
            Err(0) => spans - 1,
            Err(s) => s - 1,
        };
        let mut worst = 0.0f64;
        // positions mostly increase, so the span of the previous point is tried first
        let mut cached = (usize::MAX, 0usize, 0usize); // (span, lo, hi): valid for lo <= i < hi
        for (p, &t) in pts.iter().zip(pos) {
            let i = (t as usize).min(n - 1); // saturating: negative and NaN give 0
            let s = if cached.0 != usize::MAX && i >= cached.1 && i < cached.2 {
                cached.0
            } else {
                let s = span_of(i);
                let hi = if s + 1 < m { kept[s + 1] } else { usize::MAX };
                cached = (s, kept[s.min(m - 1)], hi);
                s
            };
            let best = dist(*p, (s + spans - 1) % spans)
                .min(dist(*p, s % spans))
                .min(dist(*p, (s + 1) % spans));
            worst = worst.max(best);
        }
        worst.sqrt()
    }

    /// Maximum distance of the reference samples to the control segment spanning them.
    pub(crate) fn max_deviation(&self) -> f64 {
        let reference = &self.candidates[self.reference[self.level]];
        let b = self.base();
        let n = b.len();
        let kept = self.kept();
        let mut worst = 0.0f64;
        let m = kept.len();
        if m == 0 {
            return 0.0;
        }
        let spans = if self.closed { m } else { m - 1 };
        for s in 0..spans {
            let lo = kept[s];
            let hi = if s + 1 < m { kept[s + 1] } else { kept[0] + n };
            let a = b[lo % n];
            let c = b[hi % n];
            for i in lo..=hi {
                worst = worst.max(segment_distance_sq(reference[i % n], a, c));
            }
        }
        worst.sqrt()
    }
}

/// Simplifies every curve (its base, by `method`) and, with `prevent_crossings`, makes the
/// control polygons simple, correctly oriented and pairwise non-crossing.
///
/// The work is lazy: a base (hybrid, then fine, then traced curve) is only checked against other
/// bases once its control polygon is involved in a conflict, so the dense curves of rings that
/// never come close to each other are never compared.
/// 1. Every curve whose base has the wrong orientation or collapsed falls back a level (O(n)).
/// 2. `method` on every base.
/// 3. Repeat until no conflict is left: collapsed or flipped control polygons are simplified
///    again at half the tolerance (down to 1/16 of it, then every segment is split); otherwise the conflicting control segments are found; curves involved for the
///    first time have their bases checked against the bases of every curve checked so far, and
///    a base that conflicts falls back a level (and is simplified again); the remaining
///    conflicting segments keep the farthest point of their span.
///
/// Terminates: every round either falls back a level or keeps a new vertex, both bounded. The
/// last level (the traced curve) is simple and disjoint from the other traced curves, so the
/// splitting converges to a conflict-free result.
pub(crate) fn settle(curves: &mut [Curve], method: Simplify, prevent_crossings: bool) {
    if prevent_crossings {
        for c in curves.iter_mut() {
            while !c.last_level() && !c.area_ok(c.base()) {
                c.level += 1;
            }
        }
    }
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        curves.par_iter_mut().for_each(|c| c.simplify(method));
    }
    #[cfg(not(feature = "parallel"))]
    for c in curves.iter_mut() {
        c.simplify(method);
    }
    // Traced contours (mid-edge rings, [`crate::trace`]) never touch or cross, also without
    // their collinear points: when every curve is one, nothing can conflict.
    if !prevent_crossings || curves.iter().all(|c| c.exact) {
        return;
    }
    let mut checked = vec![false; curves.len()];
    let mut checked_list: Vec<usize> = Vec::new();
    loop {
        let controls: Vec<Vec<Point2<f64>>> = curves.iter().map(|c| c.control()).collect();
        let mut progress = false;
        let mut any = false;
        // collapsed or flipped rings: simplified again at half the tolerance (the polygon
        // follows its base more closely, as a smaller error bound would give), and once the
        // tolerance is down to `MIN_TOLERANCE_SCALE` of the method's, every segment split
        for (i, c) in curves.iter_mut().enumerate() {
            if !c.area_ok(&controls[i]) && c.area_ok(c.base()) {
                any = true;
                if c.scale > MIN_TOLERANCE_SCALE {
                    c.scale *= 0.5;
                    let before = std::mem::take(&mut c.keep);
                    c.simplify(method);
                    if c.keep != before {
                        progress = true;
                        continue;
                    }
                }
                let m = controls[i].len();
                for s in (0..m).rev() {
                    progress |= c.split(s);
                }
            }
        }
        if !any {
            let views: Vec<Poly<'_>> = controls
                .iter()
                .zip(curves.iter())
                .map(|(p, c)| Poly {
                    pts: p,
                    closed: c.closed,
                })
                .collect();
            let found = conflicts(&views);
            if found.is_empty() {
                return;
            }
            let before = checked_list.len();
            for &((p, _), (q, _)) in &found {
                for i in [p, q] {
                    if !checked[i] {
                        checked[i] = true;
                        checked_list.push(i);
                    }
                }
            }
            if checked_list.len() > before && check_bases(curves, &checked_list, method) {
                // some base fell back: recompute the control polygons first
                continue;
            }
            // split from the highest segment index down so earlier indices stay valid
            let mut segs: Vec<(usize, usize)> = found.iter().flat_map(|&(a, b)| [a, b]).collect();
            segs.sort_unstable();
            segs.dedup();
            for &(p, s) in segs.iter().rev() {
                progress |= curves[p].split(s);
            }
        }
        if !progress {
            return;
        }
    }
}

/// Checks the bases of the curves in `set` against each other (and themselves); every curve
/// whose base conflicts falls back a level and is simplified again, until the bases of `set` are
/// conflict-free or at their last level. Returns whether any curve fell back.
fn check_bases(curves: &mut [Curve], set: &[usize], method: Simplify) -> bool {
    let mut fell_back = false;
    loop {
        let views: Vec<Poly<'_>> = set
            .iter()
            .map(|&i| Poly {
                pts: curves[i].base(),
                closed: curves[i].closed,
            })
            .collect();
        let mut bump = vec![false; set.len()];
        for ((p, _), (q, _)) in conflicts(&views) {
            bump[p] = true;
            bump[q] = true;
        }
        let mut changed = false;
        for (k, b) in bump.iter().enumerate() {
            let c = &mut curves[set[k]];
            if *b && !c.last_level() {
                c.level += 1;
                c.simplify(method);
                changed = true;
            }
        }
        if !changed {
            return fell_back;
        }
        fell_back = true;
    }
}

#[cfg(test)]
mod tests {
    use super::collinear_free;
    use crate::intersect::{conflicts, Poly};
    use crate::{trace, Connectivity, TraceOptions};
    use nalgebra::Point2;

    /// What `settle` relies on to skip the crossing checks of traced contours: on random masks
    /// (noise at several densities: saddles, one-pixel holes, specks and slits everywhere), in
    /// both connectivities, the traced rings, with and without their collinear points, have no
    /// conflict (self-intersection, crossing or touching).
    #[test]
    fn traced_contours_never_conflict() {
        let mut st = 0x2545_f491_4f6c_dd1du64;
        let mut next = move |n: u64| {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            st % n
        };
        for case in 0..120u64 {
            let (rows, cols) = (4 + next(40) as usize, 4 + next(40) as usize);
            let density = 1 + case % 9;
            let mask = ndarray::Array2::from_shape_fn((rows, cols), |_| next(10) < density);
            for connectivity in [Connectivity::Eight, Connectivity::Four] {
                let contours = trace(mask.view(), &TraceOptions { connectivity });
                let reduced: Vec<Vec<Point2<f64>>> = contours
                    .iter()
                    .map(|c| {
                        let keep = collinear_free(&c.points, true);
                        c.points
                            .iter()
                            .zip(keep)
                            .filter(|(_, k)| *k)
                            .map(|(p, _)| *p)
                            .collect()
                    })
                    .collect();
                for rings in [
                    contours
                        .iter()
                        .map(|c| c.points.clone())
                        .collect::<Vec<_>>(),
                    reduced,
                ] {
                    let views: Vec<Poly<'_>> = rings
                        .iter()
                        .map(|r| Poly {
                            pts: r,
                            closed: true,
                        })
                        .collect();
                    let found = conflicts(&views);
                    assert!(found.is_empty(), "case {case} {connectivity:?}: {found:?}");
                }
            }
        }
    }

    #[test]
    fn collinear_points_are_dropped_and_the_shape_kept() {
        // a traced 3×2 rectangle's mid-edge points plus a 45° run: straight and diagonal runs
        let p = |x: f64, y: f64| Point2::new(x, y);
        let ring = [
            p(0.0, 0.5),
            p(0.5, 0.0),
            p(1.5, 0.0),
            p(2.5, 0.0),
            p(3.0, 0.5),
            p(3.0, 1.5),
            p(2.5, 2.0),
            p(1.5, 2.0),
            p(0.5, 2.0),
            p(0.0, 1.5),
        ];
        let keep = collinear_free(&ring, true);
        assert_eq!(
            keep,
            [true, true, false, true, true, true, true, false, true, true]
        );
        // a spike that turns back is not collinear "going on"
        let spike = [p(0.0, 0.0), p(2.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)];
        assert_eq!(collinear_free(&spike, true), [true; 4]);
        // open curves keep their end points
        let open = [p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(2.0, 1.0)];
        assert_eq!(collinear_free(&open, false), [true, false, true, true]);
    }
}
