//! Shared machinery: choose a valid base curve per ring/arc, simplify, then add vertices until no
//! simplified segment crosses or touches another one.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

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
    pub keep: Vec<bool>,
}

impl Curve {
    pub fn base(&self) -> &[Point2<f64>] {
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
    pub fn kept(&self) -> Vec<usize> {
        self.keep
            .iter()
            .enumerate()
            .filter(|(_, k)| **k)
            .map(|(i, _)| i)
            .collect()
    }
    pub fn control(&self) -> Vec<Point2<f64>> {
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
    pub fn deviation_of(&self, pts: &[Point2<f64>], pos: &[f64]) -> f64 {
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
        let mut worst = 0.0f64;
        for (p, &t) in pts.iter().zip(pos) {
            let i = (t.floor().max(0.0) as usize).min(n - 1);
            // span s with kept[s] <= i < kept[s + 1] (wrapping before kept[0])
            let s = match kept.binary_search(&i) {
                Ok(s) => s,
                Err(0) => spans - 1,
                Err(s) => s - 1,
            };
            let mut best = f64::INFINITY;
            for ds in [spans - 1, 0, 1] {
                let (a, c) = seg(s + ds);
                best = best.min(segment_distance_sq(*p, a, c));
            }
            worst = worst.max(best);
        }
        worst.sqrt()
    }

    /// Maximum distance of the reference samples to the control segment spanning them.
    pub fn max_deviation(&self) -> f64 {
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

/// Picks for every curve the first candidate that is simple, correctly oriented and crosses no
/// other chosen base (falling back level by level).
pub(crate) fn choose_bases(curves: &mut [Curve]) {
    loop {
        let mut bump = vec![false; curves.len()];
        for (i, c) in curves.iter().enumerate() {
            if !c.last_level() && !c.area_ok(c.base()) {
                bump[i] = true;
            }
        }
        let views: Vec<Poly<'_>> = curves
            .iter()
            .map(|c| Poly {
                pts: c.base(),
                closed: c.closed,
            })
            .collect();
        for ((p, _), (q, _)) in conflicts(&views) {
            bump[p] = true;
            bump[q] = true;
        }
        let mut changed = false;
        for (c, b) in curves.iter_mut().zip(&bump) {
            if *b && !c.last_level() {
                c.level += 1;
                changed = true;
            }
        }
        if !changed {
            return;
        }
    }
}

/// DP on every base, then splits conflicting or collapsed control segments until none is left.
pub(crate) fn simplify_all(curves: &mut [Curve], tolerance: f64, prevent_crossings: bool) {
    for c in curves.iter_mut() {
        c.keep = if c.closed {
            simplify_closed_mask(c.base(), tolerance)
        } else {
            simplify_open_mask(c.base(), tolerance)
        };
    }
    if !prevent_crossings {
        return;
    }
    loop {
        let controls: Vec<Vec<Point2<f64>>> = curves.iter().map(|c| c.control()).collect();
        let mut progress = false;
        let mut any = false;
        // collapsed or flipped rings: split every segment
        for (i, c) in curves.iter_mut().enumerate() {
            if !c.area_ok(&controls[i]) && c.area_ok(c.base()) {
                any = true;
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
