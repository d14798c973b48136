//! The pixel-centre rasteriser of control polygons: [`rings_mask`], the `R → 0` limit of
//! `{G ≥ 1/2}`.

use crate::Ring;
use ndarray::Array2;

/// The pixels of a `rows × cols` mask whose centre `(c + ½, r + ½)` lies inside `rings`, by
/// the even-odd rule over all rings together (a hole ring inside its outer ring is outside;
/// for simple, pairwise non-crossing rings this is the winding number ≠ 0), with the
/// pixel-centre rule: a centre exactly on a left edge is
/// inside, on a right edge outside, and each vertex is counted once (edges are half-open in y).
/// Rings of fewer than three points and non-finite coordinates are ignored.
///
/// This is the `R → 0` limit of `{G ≥ 1/2}` at the pixel centres off the rings: what any area
/// spline of these control polygons tends to as its kernel shrinks. Cost `O(Σ rows crossed +
/// pixels)`.
///
/// ```
/// use nalgebra::Point2;
/// use neusoga_areaspline::rings_mask;
/// let p = |x: f64, y: f64| Point2::new(x, y);
/// let outer = vec![p(1.0, 1.0), p(9.0, 1.0), p(9.0, 9.0), p(1.0, 9.0)];
/// let hole = vec![p(4.0, 4.0), p(4.0, 6.0), p(6.0, 6.0), p(6.0, 4.0)];
/// let m = rings_mask(&[outer, hole], 10, 10);
/// assert!(m[[1, 1]] && m[[8, 8]] && !m[[0, 0]] && !m[[9, 9]]);
/// assert!(!m[[4, 4]] && !m[[5, 5]] && m[[3, 4]]);
/// assert_eq!(m.iter().filter(|&&v| v).count(), 64 - 4);
/// ```
pub fn rings_mask(rings: &[Ring], rows: usize, cols: usize) -> Array2<bool> {
    let mut out = vec![false; rows * cols];
    let usable = |r: &&Ring| r.len() >= 3 && r.iter().all(|p| p[0].is_finite() && p[1].is_finite());
    // The rows whose centre y = r + ½ satisfies lo ≤ y < hi (half-open: each vertex once).
    let row_span = |lo: f64, hi: f64| -> Option<(usize, usize)> {
        let r0 = (lo - 0.5).ceil().max(0.0);
        let r1 = ((hi - 0.5).ceil() - 1.0).min(rows as f64 - 1.0);
        (r0 <= r1).then_some((r0 as usize, r1 as usize))
    };
    let edges = || {
        rings.iter().filter(usable).flat_map(|ring| {
            let n = ring.len();
            (0..n).map(move |i| (ring[i], ring[(i + 1) % n]))
        })
    };
    // every edge's crossings, bucketed by row (counting sort: one count, one fill)
    let mut start = vec![0usize; rows + 1];
    for (a, b) in edges() {
        if let Some((r0, r1)) = (a[1] != b[1])
            .then(|| row_span(a[1].min(b[1]), a[1].max(b[1])))
            .flatten()
        {
            for s in &mut start[r0..=r1] {
                *s += 1;
            }
        }
    }
    let mut acc = 0;
    for s in start.iter_mut() {
        let n = *s;
        *s = acc;
        acc += n;
    }
    let mut xs = vec![0.0f64; acc];
    let mut fill = start.clone();
    for (a, b) in edges() {
        if let Some((r0, r1)) = (a[1] != b[1])
            .then(|| row_span(a[1].min(b[1]), a[1].max(b[1])))
            .flatten()
        {
            for (r, f) in fill[r0..=r1].iter_mut().enumerate() {
                let y = (r0 + r) as f64 + 0.5;
                xs[*f] = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                *f += 1;
            }
        }
    }
    for (r, row) in out.chunks_exact_mut(cols.max(1)).enumerate().take(rows) {
        let x = &mut xs[start[r]..start[r + 1]];
        x.sort_unstable_by(f64::total_cmp);
        for pair in x.chunks_exact(2) {
            // the columns with x0 ≤ c + ½ < x1
            let c0 = (pair[0] - 0.5).ceil().max(0.0);
            let c1 = ((pair[1] - 0.5).ceil()).min(cols as f64);
            if c0 < c1 {
                row[c0 as usize..c1 as usize].fill(true);
            }
        }
    }
    Array2::from_shape_vec((rows, cols), out)
        .unwrap_or_else(|_| Array2::from_elem((rows, cols), false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    /// The definition behind [`rings_mask`]: a centre is inside when an odd number of edges
    /// (half-open in y) cross its row at or left of it.
    fn rings_mask_brute(rings: &[Vec<Point2<f64>>], rows: usize, cols: usize) -> Array2<bool> {
        Array2::from_shape_fn((rows, cols), |(r, c)| {
            let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
            let mut n = 0usize;
            for ring in rings.iter().filter(|r| r.len() >= 3) {
                for i in 0..ring.len() {
                    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                    if a[1] != b[1] && a[1].min(b[1]) <= y && y < a[1].max(b[1]) {
                        let xe = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                        n += usize::from(xe <= x);
                    }
                }
            }
            n % 2 == 1
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]
        /// Random rings (self-crossing, nested, overlapping, partly outside the mask, with
        /// vertices on pixel centres and on pixel corners) against the definition,
        #[test]
        fn rings_mask_matches_the_definition(
            rows in 0usize..20, cols in 0usize..30, seed in proptest::prelude::any::<u64>(),
            n_rings in 0usize..4,
        ) {
            let mut st = seed | 1;
            let mut next = move |n: usize| {
                st ^= st << 13; st ^= st >> 7; st ^= st << 17;
                (st % n.max(1) as u64) as usize
            };
            let mut rings = Vec::new();
            for _ in 0..n_rings {
                let len = next(9);
                let ring: Vec<Point2<f64>> = (0..len)
                    .map(|_| {
                        // quarter-pixel coordinates: centres, corners and in between, and a
                        // margin outside the mask
                        let q = |k: usize| (k as f64 - 8.0) * 0.25;
                        Point2::new(q(next(4 * cols + 17)), q(next(4 * rows + 17)))
                    })
                    .collect();
                rings.push(ring);
            }
            let got = rings_mask(&rings, rows, cols);
            proptest::prop_assert_eq!(&got, &rings_mask_brute(&rings, rows, cols));
        }
    }
}
