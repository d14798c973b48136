//! The field against independent references, and its analytic properties.

use nalgebra::{Point2, Vector2};
use neusoga_areaspline::{AreaSpline, Field, Grid, Kernel};
use proptest::prelude::*;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// A star-shaped (hence simple) random polygon around `(cx, cy)` with radii in
/// `[r0, r1]`, positive orientation.
fn star(cx: f64, cy: f64, r0: f64, r1: f64, radii: &[f64], jitter: &[f64]) -> Vec<Point2<f64>> {
    let n = radii.len();
    (0..n)
        .map(|i| {
            let t = (i as f64 + 0.8 * jitter[i]) / n as f64 * std::f64::consts::TAU;
            let r = r0 + (r1 - r0) * radii[i];
            p(cx + r * t.cos(), cy + r * t.sin())
        })
        .collect()
}

// ---------- independent reference: K integrated over the polygon clipped to kernel cells ----

/// Cardinal B-spline by the Cox–de Boor recursion (independent of the crate's tables).
fn cardinal(d: usize, x: f64) -> f64 {
    if d == 0 {
        return if (0.0..1.0).contains(&x) { 1.0 } else { 0.0 };
    }
    let k = d as f64;
    (x * cardinal(d - 1, x) + (k + 1.0 - x) * cardinal(d - 1, x - 1.0)) / k
}

fn b_ref(d: usize, h: f64, s: f64) -> f64 {
    let r = (d + 1) as f64 * h / 2.0;
    cardinal(d, (s + r) / h) / h
}

/// Sutherland–Hodgman clip of a (signed, possibly non-convex) ring to an axis-aligned box.
fn clip(ring: &[Point2<f64>], x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<Point2<f64>> {
    let mut poly = ring.to_vec();
    type Side = (fn(&Point2<f64>, f64) -> f64, f64);
    let sides: [Side; 4] = [
        (|q, v| q.x - v, x0),
        (|q, v| v - q.x, x1),
        (|q, v| q.y - v, y0),
        (|q, v| v - q.y, y1),
    ];
    for (f, v) in sides {
        if poly.is_empty() {
            break;
        }
        let mut out = Vec::new();
        for i in 0..poly.len() {
            let a = poly[i];
            let b = poly[(i + 1) % poly.len()];
            let (fa, fb) = (f(&a, v), f(&b, v));
            if fa >= 0.0 {
                out.push(a);
            }
            if (fa >= 0.0) != (fb >= 0.0) {
                let t = fa / (fa - fb);
                out.push(a + (b - a) * t);
            }
        }
        poly = out;
    }
    poly
}

/// `∫ f` over a signed triangle by a collapsed (Duffy) tensor Gauss–Legendre rule, exact for
/// polynomials of total degree ≤ 2·7 − 2.
fn tri_integral(
    a: Point2<f64>,
    b: Point2<f64>,
    c: Point2<f64>,
    f: &dyn Fn(Point2<f64>) -> f64,
) -> f64 {
    const X: [f64; 7] = [
        -0.949_107_912_342_758_5,
        -0.741_531_185_599_394_4,
        -0.405_845_151_377_397_2,
        0.0,
        0.405_845_151_377_397_2,
        0.741_531_185_599_394_4,
        0.949_107_912_342_758_5,
    ];
    const W: [f64; 7] = [
        0.129_484_966_168_869_7,
        0.279_705_391_489_276_7,
        0.381_830_050_505_118_9,
        0.417_959_183_673_469_4,
        0.381_830_050_505_118_9,
        0.279_705_391_489_276_7,
        0.129_484_966_168_869_7,
    ];
    let area2 = (b - a).x * (c - a).y - (c - a).x * (b - a).y;
    let mut s = 0.0;
    for i in 0..7 {
        let u = 0.5 * (X[i] + 1.0);
        for j in 0..7 {
            let v = 0.5 * (X[j] + 1.0);
            // (u, v) ∈ [0,1]² ↦ barycentric (u(1−v), u v), Jacobian u
            let q = a + (b - a) * (u * (1.0 - v)) + (c - a) * (u * v);
            s += 0.25 * W[i] * W[j] * u * f(q);
        }
    }
    area2 * s
}

fn reference_g(rings: &[Vec<Point2<f64>>], d: usize, h: f64, q: Point2<f64>) -> f64 {
    let r = (d + 1) as f64 * h / 2.0;
    let k = |z: Point2<f64>| b_ref(d, h, q.x - z.x) * b_ref(d, h, q.y - z.y);
    let mut total = 0.0;
    for i in 0..=d {
        for j in 0..=d {
            // kernel cell in q-space: q − z ∈ [−R + i h, −R + (i+1) h]
            let x1 = q.x + r - i as f64 * h;
            let x0 = x1 - h;
            let y1 = q.y + r - j as f64 * h;
            let y0 = y1 - h;
            for ring in rings {
                let c = clip(ring, x0, x1, y0, y1);
                for t in 1..c.len().saturating_sub(1) {
                    total += tri_integral(c[0], c[t], c[t + 1], &k);
                }
            }
        }
    }
    total
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The exact field agrees with the cell-clipped quadrature reference to 1e-12.
    #[test]
    fn agrees_with_clipped_reference(
        radii in prop::collection::vec(0.0f64..1.0, 5..14),
        jitter in prop::collection::vec(0.0f64..1.0, 14),
        hole in any::<bool>(),
        d in 0usize..=3,
        h in 0.4f64..3.0,
        qs in prop::collection::vec((-7.0f64..7.0, -7.0f64..7.0), 6),
    ) {
        let mut rings = vec![star(0.3, -0.2, 3.0, 6.0, &radii, &jitter)];
        if hole {
            let mut inner = star(0.3, -0.2, 0.6, 2.0, &radii, &jitter);
            inner.reverse();
            rings.push(inner);
        }
        let g = AreaSpline::new(rings.clone(), Kernel::new(d, h).unwrap()).unwrap();
        for (x, y) in qs {
            let q = p(x, y);
            let v = g.value(q);
            let r = reference_g(&rings, d, h, q);
            prop_assert!((v - r).abs() <= 1e-12, "d={} h={} q={:?}: {} vs {}", d, h, q, v, r);
        }
    }

    /// 0 ≤ G ≤ 1 for simple polygons; gradient and Hessian match central differences.
    #[test]
    fn bounds_and_derivatives(
        radii in prop::collection::vec(0.0f64..1.0, 5..20),
        jitter in prop::collection::vec(0.0f64..1.0, 20),
        d in 1usize..=4,
        h in 0.3f64..2.0,
        qs in prop::collection::vec((-7.0f64..7.0, -7.0f64..7.0), 8),
    ) {
        let ring = star(0.0, 0.0, 2.0, 6.0, &radii, &jitter);
        let g = AreaSpline::new(vec![ring], Kernel::new(d, h).unwrap()).unwrap();
        for (x, y) in qs {
            let q = p(x, y);
            let v = g.value(q);
            prop_assert!((-1e-14..=1.0 + 1e-14).contains(&v), "G = {}", v);
            let eps = 1e-5 * h;
            let ex = Vector2::new(eps, 0.0);
            let ey = Vector2::new(0.0, eps);
            let fd = Vector2::new(
                (g.value(q + ex) - g.value(q - ex)) / (2.0 * eps),
                (g.value(q + ey) - g.value(q - ey)) / (2.0 * eps),
            );
            let gr = g.gradient(q);
            prop_assert!((gr - fd).norm() <= 1e-6 / h, "grad {:?} fd {:?}", gr, fd);
            if d >= 2 {
                let hs = g.hessian(q);
                let hx = (g.gradient(q + ex) - g.gradient(q - ex)) / (2.0 * eps);
                let hy = (g.gradient(q + ey) - g.gradient(q - ey)) / (2.0 * eps);
                let tol = 1e-5 / (h * h);
                prop_assert!((hs[(0, 0)] - hx.x).abs() <= tol, "Hxx {} {}", hs[(0, 0)], hx.x);
                prop_assert!((hs[(0, 1)] - hy.x).abs() <= tol, "Hxy {} {}", hs[(0, 1)], hy.x);
                prop_assert!((hs[(1, 0)] - hx.y).abs() <= tol, "Hyx {} {}", hs[(1, 0)], hx.y);
                prop_assert!((hs[(1, 1)] - hy.y).abs() <= tol, "Hyy {} {}", hs[(1, 1)], hy.y);
            }
        }
    }

    /// The raster equals point evaluation (≤ 1e-12 absolute) on random grids.
    #[test]
    fn raster_equals_point_evaluation(
        radii in prop::collection::vec(0.0f64..1.0, 5..30),
        jitter in prop::collection::vec(0.0f64..1.0, 30),
        d in 0usize..=3,
        h in 0.2f64..2.0,
        x0 in -9.0f64..-5.0, y0 in -9.0f64..-5.0,
        dx in 0.1f64..0.5, dy in 0.1f64..0.5,
    ) {
        let ring = star(0.0, 0.0, 2.0, 6.0, &radii, &jitter);
        let g = AreaSpline::new(vec![ring], Kernel::new(d, h).unwrap()).unwrap();
        let grid = Grid::new(x0, y0, dx, dy, 61, 47);
        let raster = g.sample(&grid).unwrap();
        for r in 0..grid.rows {
            for c in 0..grid.cols {
                let v = g.value(grid.point(r, c));
                prop_assert!((v - raster[[r, c]]).abs() <= 1e-12);
            }
        }
    }
}

#[test]
fn kernel_matches_cox_de_boor() {
    for d in 0..=7 {
        let k = Kernel::new(d, 0.9).unwrap();
        for i in 0..500 {
            let s = -5.0 + i as f64 * 0.02 + 0.001;
            assert!((k.b(s) - b_ref(d, 0.9, s)).abs() < 1e-13, "d={d} s={s}");
        }
    }
}

/// A dense midpoint-rule convolution of χ_P with K converges to the exact value.
#[test]
fn dense_convolution_converges() {
    let ring = vec![
        p(0.0, 0.0),
        p(5.0, 1.0),
        p(3.0, 4.5),
        p(1.5, 2.0),
        p(-1.0, 3.5),
    ];
    let inside = |q: Point2<f64>| {
        let mut w = 0i32;
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            let cr = (b - a).x * (q - a).y - (b - a).y * (q - a).x;
            if a.y <= q.y && b.y > q.y && cr > 0.0 {
                w += 1;
            } else if a.y > q.y && b.y <= q.y && cr < 0.0 {
                w -= 1;
            }
        }
        w != 0
    };
    let (d, h) = (2usize, 1.2);
    let k = Kernel::new(d, h).unwrap();
    let g = AreaSpline::new(vec![ring.clone()], k.clone()).unwrap();
    let r = k.radius();
    for q in [p(1.7, 2.2), p(3.1, 1.0), p(0.2, 0.4)] {
        let exact = g.value(q);
        let mut errs = Vec::new();
        for n in [50usize, 200, 800] {
            let step = 2.0 * r / n as f64;
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let z = p(
                        q.x - r + (i as f64 + 0.5) * step,
                        q.y - r + (j as f64 + 0.5) * step,
                    );
                    if inside(z) {
                        s += k.eval(q.x - z.x, q.y - z.y);
                    }
                }
            }
            errs.push((s * step * step - exact).abs());
        }
        assert!(errs[2] < 2e-3, "{errs:?}");
        assert!(errs[2] < errs[0], "{errs:?}");
    }
}

#[test]
fn inside_outside_and_half_on_lone_edges() {
    let ring = vec![p(0.0, 0.0), p(40.0, 3.0), p(35.0, 30.0), p(5.0, 25.0)];
    for d in 0..=4 {
        let k = Kernel::new(d, 1.3).unwrap();
        let r = k.radius();
        let g = AreaSpline::new(vec![ring.clone()], k).unwrap();
        assert!((g.value(p(20.0, 15.0)) - 1.0).abs() < 1e-14);
        assert_eq!(g.value(p(60.0, 15.0)), 0.0);
        assert_eq!(g.value(p(-20.0, 15.0)), 0.0);
        assert_eq!(g.value(p(20.0, -20.0)), 0.0);
        // points on each edge at least R·√2 + margin away from its ends: window meets no other edge
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            for t in [0.4, 0.5, 0.6] {
                let q = a + (b - a) * t;
                assert!((b - a).norm() * t.min(1.0 - t) > 2.0 * r);
                let v = g.value(q);
                assert!((v - 0.5).abs() < 1e-14, "d={d} edge {i} t={t}: {v}");
            }
        }
    }
}

#[test]
fn integral_equals_area() {
    let ring = vec![
        p(1.0, 1.0),
        p(12.0, 2.0),
        p(9.0, 7.0),
        p(13.0, 12.0),
        p(2.0, 10.0),
        p(5.0, 6.0),
    ];
    for d in [1usize, 2, 3] {
        let g = AreaSpline::new(vec![ring.clone()], Kernel::new(d, 1.5).unwrap()).unwrap();
        let step = 0.05;
        let grid = Grid::new(-5.0, -5.0, step, step, 500, 500);
        let s: f64 = g.sample(&grid).unwrap().sum() * step * step;
        let area = neusoga_areaspline::shoelace(&ring);
        assert!((g.area() - area).abs() < 1e-12);
        assert!((s - area).abs() < 1e-6 * area, "d={d}: {s} vs {area}");
    }
}

#[test]
fn scaling_invariance() {
    let ring = vec![p(1.0, 1.0), p(12.0, 2.0), p(9.0, 7.0), p(2.0, 10.0)];
    let s = 3.7;
    let scaled: Vec<_> = ring.iter().map(|q| p(q.x * s, q.y * s)).collect();
    for d in 0..=3 {
        let g = AreaSpline::new(vec![ring.clone()], Kernel::new(d, 1.1).unwrap()).unwrap();
        let gs = AreaSpline::new(vec![scaled.clone()], Kernel::new(d, 1.1 * s).unwrap()).unwrap();
        for i in 0..50 {
            let q = p(-1.0 + 0.29 * i as f64, 12.0 - 0.27 * i as f64);
            let a = g.value(q);
            let b = gs.value(p(q.x * s, q.y * s));
            assert!((a - b).abs() < 1e-12, "d={d}: {a} {b}");
        }
    }
}

#[test]
fn annulus_is_outer_minus_inner() {
    let outer = vec![p(0.0, 0.0), p(20.0, 0.0), p(20.0, 18.0), p(0.0, 18.0)];
    let inner = vec![p(6.0, 5.0), p(13.0, 6.0), p(11.0, 12.0)];
    let mut hole = inner.clone();
    hole.reverse();
    let k = Kernel::new(3, 1.5).unwrap();
    let ann = AreaSpline::new(vec![outer.clone(), hole], k.clone()).unwrap();
    let go = AreaSpline::new(vec![outer], k.clone()).unwrap();
    let gi = AreaSpline::new(vec![inner], k).unwrap();
    for i in 0..40 {
        for j in 0..40 {
            let q = p(-2.0 + 0.6 * i as f64, -2.0 + 0.55 * j as f64);
            let diff = go.value(q) - gi.value(q);
            assert!((ann.value(q) - diff).abs() < 1e-13);
            let gd = go.gradient(q) - gi.gradient(q);
            assert!((ann.gradient(q) - gd).norm() < 1e-13);
        }
    }
    assert!((ann.area() - (360.0 - neusoga_areaspline::shoelace(&gi.rings()[0]))).abs() < 1e-12);
}

/// Solves the Vandermonde system for the polynomial through `(x_i, y_i)`; returns its
/// derivatives of order `0..n` at 0.
fn derivatives_at_zero(xs: &[f64], ys: &[f64]) -> Vec<f64> {
    let n = xs.len();
    let mut a = vec![vec![0.0; n + 1]; n];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = xs[i].powi(j as i32);
        }
        a[i][n] = ys[i];
    }
    for c in 0..n {
        let piv = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, piv);
        for r in 0..n {
            if r != c {
                let f = a[r][c] / a[c][c];
                for k in c..=n {
                    a[r][k] -= f * a[c][k];
                }
            }
        }
    }
    let mut fact = 1.0;
    (0..n)
        .map(|j| {
            if j > 0 {
                fact *= j as f64;
            }
            a[j][n] / a[j][j] * fact
        })
        .collect()
}

/// C^d: across the breaklines of an axis-parallel edge, derivatives up to order d are
/// continuous and the order d+1 jumps.
#[test]
fn smoothness_across_breaklines() {
    let sq = vec![p(0.0, 0.0), p(50.0, 0.0), p(50.0, 50.0), p(0.0, 50.0)];
    for d in 1..=4usize {
        let h = 1.0;
        let k = Kernel::new(d, h).unwrap();
        let r = k.radius();
        let g = AreaSpline::new(vec![sq.clone()], k).unwrap();
        for j in 0..=d + 1 {
            let x_break = 50.0 - r + j as f64 * h; // knots of the right edge's profile
            let eps = h / (2.0 * (d + 2) as f64);
            let xs_l: Vec<f64> = (1..=d + 2).map(|i| -(i as f64) * eps).collect();
            let xs_r: Vec<f64> = (1..=d + 2).map(|i| i as f64 * eps).collect();
            let f = |x: f64| g.value(p(x_break + x, 25.0));
            let yl: Vec<f64> = xs_l.iter().map(|&x| f(x)).collect();
            let yr: Vec<f64> = xs_r.iter().map(|&x| f(x)).collect();
            let dl = derivatives_at_zero(&xs_l, &yl);
            let dr = derivatives_at_zero(&xs_r, &yr);
            for o in 0..=d {
                let scale = 1.0 / h.powi(o as i32);
                assert!(
                    (dl[o] - dr[o]).abs() < 1e-6 * scale.max(1.0),
                    "d={d} knot {j} order {o}: {} vs {}",
                    dl[o],
                    dr[o]
                );
            }
            let jump = (dl[d + 1] - dr[d + 1]).abs();
            assert!(
                jump > 1e-3,
                "d={d} knot {j}: order {} does not jump ({jump})",
                d + 1
            );
        }
    }
}
