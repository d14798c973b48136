//! Basic properties of the area spline.

use nalgebra::Point2;
use neusoga_areaspline::{AreaSpline, Field, Grid, Kernel};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn square(x0: f64, y0: f64, s: f64) -> Vec<Point2<f64>> {
    vec![p(x0, y0), p(x0 + s, y0), p(x0 + s, y0 + s), p(x0, y0 + s)]
}

/// Brute-force reference: G of an axis-aligned rectangle is a product of CDF differences.
#[test]
fn rectangle_is_product_of_cdfs() {
    for d in 0..=5 {
        let k = Kernel::new(d, 0.8).unwrap();
        let g = AreaSpline::new(vec![square(1.0, 2.0, 3.0)], k.clone()).unwrap();
        for i in 0..40 {
            for j in 0..40 {
                let q = p(-0.5 + i as f64 * 0.16, 0.5 + j as f64 * 0.16);
                let exact =
                    (k.cdf(q.x - 1.0) - k.cdf(q.x - 4.0)) * (k.cdf(q.y - 2.0) - k.cdf(q.y - 5.0));
                let v = g.value(q);
                assert!((v - exact).abs() < 1e-13, "d={d} q={q:?} {v} {exact}");
            }
        }
    }
}

#[test]
fn raster_equals_points() {
    let ring = vec![
        p(3.2, 1.1),
        p(25.7, 5.3),
        p(18.1, 12.0),
        p(28.0, 27.9),
        p(4.4, 20.2),
        p(9.9, 11.0),
    ];
    for d in 0..=3 {
        let g = AreaSpline::new(vec![ring.clone()], Kernel::from_radius(d, 2.7).unwrap()).unwrap();
        let grid = Grid::new(-1.3, -0.7, 0.37, 0.41, 90, 80);
        let r = g.sample(&grid).unwrap();
        let mut maxd: f64 = 0.0;
        for row in 0..grid.rows {
            for col in 0..grid.cols {
                let v = g.value(grid.point(row, col));
                maxd = maxd.max((v - r[[row, col]]).abs());
            }
        }
        assert!(maxd <= 1e-12, "d={d} maxd={maxd}");
    }
}
