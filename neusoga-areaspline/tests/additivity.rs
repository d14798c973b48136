//! Additivity, the headline property: a polygon split into pieces by a constrained Delaunay
//! triangulation (spade) has Σ G_pieces = G_P.

use nalgebra::Point2;
use neusoga_areaspline::{AreaSpline, Field, Grid, Kernel};
use proptest::prelude::*;
use spade::{ConstrainedDelaunayTriangulation, Triangulation};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn star(r0: f64, r1: f64, radii: &[f64], jitter: &[f64]) -> Vec<Point2<f64>> {
    let n = radii.len();
    (0..n)
        .map(|i| {
            let t = (i as f64 + 0.8 * jitter[i]) / n as f64 * std::f64::consts::TAU;
            let r = r0 + (r1 - r0) * radii[i];
            p(r * t.cos(), r * t.sin())
        })
        .collect()
}

fn winding(rings: &[Vec<Point2<f64>>], q: Point2<f64>) -> i32 {
    let mut w = 0;
    for ring in rings {
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            let cr = (b - a).x * (q - a).y - (b - a).y * (q - a).x;
            if a.y <= q.y && b.y > q.y && cr > 0.0 {
                w += 1;
            } else if a.y > q.y && b.y <= q.y && cr < 0.0 {
                w -= 1;
            }
        }
    }
    w
}

/// Triangles (positively oriented) of a CDT of the rings, restricted to the region.
fn triangulate(rings: &[Vec<Point2<f64>>]) -> Vec<Vec<Point2<f64>>> {
    let mut cdt = ConstrainedDelaunayTriangulation::<spade::Point2<f64>>::new();
    for ring in rings {
        let hs: Vec<_> = ring
            .iter()
            .map(|q| cdt.insert(spade::Point2::new(q.x, q.y)).unwrap())
            .collect();
        for i in 0..hs.len() {
            cdt.add_constraint(hs[i], hs[(i + 1) % hs.len()]);
        }
    }
    let mut tris = Vec::new();
    for f in cdt.inner_faces() {
        let [a, b, c] = f.positions();
        let (a, b, c) = (p(a.x, a.y), p(b.x, b.y), p(c.x, c.y));
        let centre = p((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        if winding(rings, centre) == 0 {
            continue;
        }
        let area = (b - a).x * (c - a).y - (c - a).x * (b - a).y;
        tris.push(if area > 0.0 {
            vec![a, b, c]
        } else {
            vec![a, c, b]
        });
    }
    tris
}

/// A star of radius 3–7, with (if `hole`) a reversed star of radius 0.5–2.5 inside.
fn star_with_hole(
    radii: &[f64],
    jitter: &[f64],
    hole_radii: &[f64],
    hole: bool,
) -> Vec<Vec<Point2<f64>>> {
    let mut rings = vec![star(3.0, 7.0, radii, jitter)];
    if hole {
        let mut inner = star(0.5, 2.5, hole_radii, jitter);
        inner.reverse();
        rings.push(inner);
    }
    rings
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn triangulated_pieces_add_up(
        radii in prop::collection::vec(0.0f64..1.0, 6..24),
        jitter in prop::collection::vec(0.0f64..1.0, 24),
        hole_radii in prop::collection::vec(0.0f64..1.0, 3..9),
        hole in any::<bool>(),
        d in 0usize..=3,
        h in 0.3f64..2.5,
        qs in prop::collection::vec((-8.0f64..8.0, -8.0f64..8.0), 12),
    ) {
        let rings = star_with_hole(&radii, &jitter, &hole_radii, hole);
        let k = Kernel::new(d, h).unwrap();
        let whole = AreaSpline::new(rings.clone(), k.clone()).unwrap();
        let tris = triangulate(&rings);
        let pieces: Vec<AreaSpline> = tris
            .iter()
            .map(|t| AreaSpline::new(vec![t.clone()], k.clone()).unwrap())
            .collect();
        let merged = AreaSpline::sum(&pieces).unwrap();
        prop_assert_eq!(merged.edge_count(), whole.edge_count());
        let area_sum: f64 = pieces.iter().map(|g| g.area()).sum();
        prop_assert!((area_sum - whole.area()).abs() < 1e-10);
        for (x, y) in qs {
            let q = p(x, y);
            let sum: f64 = pieces.iter().map(|g| g.value(q)).sum();
            let w = whole.value(q);
            prop_assert!((sum - w).abs() <= 1e-12, "Σ pieces {} vs whole {}", sum, w);
            // merged edge multiset: bit for bit
            prop_assert_eq!(merged.value(q).to_bits(), w.to_bits());
            prop_assert_eq!(merged.gradient(q), whole.gradient(q));
            prop_assert_eq!(merged.hessian(q), whole.hessian(q));
        }
        let grid = Grid::new(-8.0, -8.0, 0.4, 0.4, 41, 41);
        prop_assert_eq!(merged.sample(&grid).unwrap(), whole.sample(&grid).unwrap());
    }

    /// The sum of one spline is that spline, bit for bit (what lets `Model::field` skip the
    /// merge for a one-part sum).
    #[test]
    fn sum_of_one_is_itself(
        radii in prop::collection::vec(0.0f64..1.0, 3..24),
        jitter in prop::collection::vec(0.0f64..1.0, 24),
        hole_radii in prop::collection::vec(0.0f64..1.0, 3..9),
        hole in any::<bool>(),
        d in 0usize..=3,
        h in 0.3f64..2.5,
    ) {
        let rings = star_with_hole(&radii, &jitter, &hole_radii, hole);
        let one = AreaSpline::new(rings, Kernel::new(d, h).unwrap()).unwrap();
        let sum = AreaSpline::sum(std::slice::from_ref(&one)).unwrap();
        prop_assert_eq!(sum.edges(), one.edges());
        prop_assert_eq!(sum.rings(), one.rings());
        prop_assert_eq!(sum.area().to_bits(), one.area().to_bits());
        prop_assert_eq!(sum.centroid(), one.centroid());
        let grid = Grid::new(-8.0, -8.0, 0.4, 0.4, 41, 41);
        prop_assert_eq!(sum.sample(&grid).unwrap(), one.sample(&grid).unwrap());
    }

    #[test]
    fn reversed_edge_cancels_exactly(
        ax in -5.0f64..5.0, ay in -5.0f64..5.0, bx in -5.0f64..5.0, by in -5.0f64..5.0,
        qx in -6.0f64..6.0, qy in -6.0f64..6.0, d in 0usize..=4, h in 0.2f64..3.0,
    ) {
        let k = Kernel::new(d, h).unwrap();
        let (a, b, q) = (p(ax, ay), p(bx, by), p(qx, qy));
        let e1 = AreaSpline::edge_value(&k, a, b, q);
        let e2 = AreaSpline::edge_value(&k, b, a, q);
        prop_assert_eq!(e1 + e2, 0.0);
    }
}

#[test]
fn a_ring_and_its_reverse_cancel() {
    let ring = vec![p(0.0, 0.0), p(5.0, 1.0), p(2.0, 4.0)];
    let mut rev = ring.clone();
    rev.reverse();
    let k = Kernel::new(2, 1.0).unwrap();
    let g = AreaSpline::new(vec![ring, rev], k).unwrap();
    assert_eq!(g.edge_count(), 0);
    assert_eq!(g.value(p(2.0, 1.5)), 0.0);
    assert_eq!(g.area(), 0.0);
    assert_eq!(g.centroid(), None);
}
