//! The area spline `G_P = χ_P * K`, evaluated exactly edge by edge (Green's theorem).

use crate::{Field, Kernel, Rings, SplineError};
use nalgebra::{Matrix2, Point2, Vector2};

mod edge;
mod index;
mod mask_rows;
mod raster;

use edge::{
    canonical, edge_derivative_integrals, edge_gradient_integral, merge_edges, Edge, RowCtx,
};
use index::{crossing_y, with_scratch, PointIndex};
pub use raster::{sample_field, RasterStats};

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

#[cfg(test)]
mod tests {
    use super::raster::{ceil_index, floor_index_after, TWO_52};
    use super::*;
    use crate::kernel::Bspline1;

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
