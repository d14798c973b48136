//! Model JSON, bad input, compositions, the level set and the SVG writer.

use nalgebra::{Point2, Vector2};
use neusoga_areaspline::{
    level_set, shoelace, to_svg, AreaSpline, Composition, Field, Frame, Grid, ImageSize, Kernel,
    Model, ModelPart, RIntersection, RUnion, SmoothDifference, SmoothIntersection, SmoothUnion,
    Smoothing, SplineError,
};
use proptest::prelude::*;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point2<f64>> {
    vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)]
}

fn sample_model() -> Model {
    let mut m = Model::new(
        Kernel::new(3, 2.0).unwrap(),
        vec![
            ModelPart {
                id: 0,
                rings: vec![rect(4.0, 4.0, 20.0, 30.0)],
            },
            ModelPart {
                id: 7,
                rings: vec![vec![p(20.0, 4.0), p(40.123456789, 4.0), p(20.0, 30.0)]],
            },
        ],
    );
    m.image = Some(ImageSize {
        width: 48,
        height: 36,
    });
    m.frame = Some(Frame {
        pixel_to_world: [0.1, 0.0, -1.0, 0.0, -0.1, 1.0],
    });
    m
}

#[test]
fn model_round_trips_and_reproduces_field() {
    let m = sample_model();
    let text = m.to_json();
    assert!(text.contains("\"format\": \"neusoga/1\""));
    let back = Model::from_json(&text).unwrap();
    assert_eq!(back, m);
    let grid = back.pixel_grid().unwrap();
    let f = back.sample(&grid).unwrap();
    let direct = AreaSpline::sum(&m.splines().unwrap())
        .unwrap()
        .sample(&grid)
        .unwrap();
    assert_eq!(f, direct);
    let field = back.field().unwrap();
    for r in (0..36).step_by(5) {
        for c in (0..48).step_by(5) {
            let v = field.value(p(c as f64 + 0.5, r as f64 + 0.5));
            assert!((v - f[[r, c]]).abs() < 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn model_json_is_exact(xs in prop::collection::vec((-1e6f64..1e6, -1e6f64..1e6), 3..10), h in 1e-3f64..100.0, d in 0usize..=7) {
        let ring: Vec<_> = xs.iter().map(|&(x, y)| p(x, y)).collect();
        prop_assume!(shoelace(&ring).abs() > 1.0);
        let m = Model::new(Kernel::new(d, h).unwrap(), vec![ModelPart { id: 3, rings: vec![ring] }]);
        let back = Model::from_json(&m.to_json()).unwrap();
        prop_assert_eq!(back, m);
    }
}

fn expect_field(text: &str, field: &str) {
    match Model::from_json(text) {
        Err(SplineError::ModelField { field: f, .. }) => assert_eq!(f, field, "{text}"),
        other => panic!("expected an error on {field}, got {other:?}"),
    }
}

#[test]
fn model_errors_name_the_field() {
    let good = sample_model().to_value();
    let with = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = good.clone();
        f(&mut v);
        v.to_string()
    };
    match Model::from_json(&with(&|v| v["format"] = "neusoga/2".into())) {
        Err(SplineError::Format { found, .. }) => assert_eq!(found, "neusoga/2"),
        other => panic!("{other:?}"),
    }
    expect_field(
        &with(&|v| {
            v.as_object_mut().unwrap().remove("format");
        }),
        "format",
    );
    expect_field(
        &with(&|v| {
            v["kernel"].as_object_mut().unwrap().remove("degree");
        }),
        "kernel.degree",
    );
    expect_field(
        &with(&|v| {
            v["kernel"].as_object_mut().unwrap().remove("h");
        }),
        "kernel.h",
    );
    expect_field(
        &with(&|v| {
            v["kernel"].as_object_mut().unwrap().remove("radius");
        }),
        "kernel.radius",
    );
    expect_field(
        &with(&|v| v["kernel"]["radius"] = 5.0.into()),
        "kernel.radius",
    );
    expect_field(
        &with(&|v| v["kernel"]["degree"] = 99.into()),
        "kernel.degree",
    );
    expect_field(&with(&|v| v["kernel"]["h"] = (-1.0).into()), "kernel.h");
    expect_field(
        &with(&|v| {
            v.as_object_mut().unwrap().remove("level");
        }),
        "level",
    );
    expect_field(&with(&|v| v["composition"] = "xor".into()), "composition");
    expect_field(
        &with(&|v| {
            v.as_object_mut().unwrap().remove("parts");
        }),
        "parts",
    );
    expect_field(
        &with(&|v| {
            v["parts"][1].as_object_mut().unwrap().remove("rings");
        }),
        "parts[1].rings",
    );
    expect_field(
        &with(&|v| {
            v["parts"][0].as_object_mut().unwrap().remove("id");
        }),
        "parts[0].id",
    );
    expect_field(
        &with(&|v| v["parts"][1]["rings"][0][2] = serde_json::json!([1.0])),
        "parts[1].rings[0][2]",
    );
    expect_field(
        &with(&|v| v["parts"][1]["rings"][0][2][1] = "x".into()),
        "parts[1].rings[0][2][1]",
    );
    expect_field(
        &with(&|v| {
            v["image"].as_object_mut().unwrap().remove("height");
        }),
        "image.height",
    );
    expect_field(
        &with(&|v| v["frame"]["pixel_to_world"] = serde_json::json!([1, 2, 3])),
        "frame.pixel_to_world",
    );
    // image and frame are optional
    let m = Model::from_json(&with(&|v| {
        v.as_object_mut().unwrap().remove("image");
        v.as_object_mut().unwrap().remove("frame");
    }))
    .unwrap();
    assert_eq!((m.image, m.frame), (None, None));
    assert!(matches!(
        Model::from_json("{ not json"),
        Err(SplineError::Json { .. })
    ));
    // degenerate rings are rejected at load
    assert!(matches!(
        Model::from_json(&with(
            &|v| v["parts"][1]["rings"][0] = serde_json::json!([[0, 0], [1, 1], [2, 2]])
        )),
        Err(SplineError::Part { part: 1, id: 7, .. })
    ));
}

#[test]
fn bad_input_gives_typed_errors() {
    let k = Kernel::new(2, 1.0).unwrap();
    let bad = |rings: Vec<Vec<Point2<f64>>>| AreaSpline::new(rings, k.clone()).unwrap_err();
    assert!(matches!(
        bad(vec![vec![p(0.0, 0.0), p(1.0, 0.0)]]),
        SplineError::TooFewVertices {
            ring: 0,
            distinct: 2
        }
    ));
    assert!(matches!(
        bad(vec![
            rect(0.0, 0.0, 1.0, 1.0),
            vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0), p(0.0, 0.0)]
        ]),
        SplineError::TooFewVertices { ring: 1, .. }
    ));
    assert!(matches!(
        bad(vec![vec![p(0.0, 0.0), p(f64::NAN, 0.0), p(1.0, 1.0)]]),
        SplineError::NonFinite {
            ring: 0,
            vertex: 1,
            ..
        }
    ));
    assert!(matches!(
        bad(vec![vec![p(0.0, 0.0), p(1.0, 1.0), p(3.0, 3.0)]]),
        SplineError::ZeroArea { ring: 0, .. }
    ));
    assert!(matches!(
        Kernel::new(11, 1.0),
        Err(SplineError::Degree { degree: 11, .. })
    ));
    assert!(matches!(
        Kernel::new(1, 0.0),
        Err(SplineError::KernelSize { name: "h", .. })
    ));
    assert!(matches!(
        Kernel::new(1, f64::INFINITY),
        Err(SplineError::KernelSize { .. })
    ));
    assert!(matches!(
        Kernel::from_li_tian(0, 0.1),
        Err(SplineError::BoxCount { n: 0, .. })
    ));
    assert!(matches!(
        Kernel::from_radius(1, -2.0),
        Err(SplineError::KernelSize { name: "radius", .. })
    ));
    let g = AreaSpline::new(vec![rect(0.0, 0.0, 4.0, 4.0)], k.clone()).unwrap();
    for grid in [
        Grid::new(0.0, 0.0, 1.0, 1.0, 0, 5),
        Grid::new(0.0, 0.0, 0.0, 1.0, 5, 5),
        Grid::new(0.0, f64::NAN, 1.0, 1.0, 5, 5),
        Grid::new(0.0, 0.0, 1.0, -1.0, 5, 5),
    ] {
        assert!(
            matches!(g.sample(&grid), Err(SplineError::Grid { .. })),
            "{grid:?}"
        );
    }
    let other =
        AreaSpline::new(vec![rect(0.0, 0.0, 4.0, 4.0)], Kernel::new(3, 1.0).unwrap()).unwrap();
    assert!(matches!(
        AreaSpline::sum(&[g, other]),
        Err(SplineError::KernelMismatch { index: 1, .. })
    ));
    assert!(matches!(
        AreaSpline::sum(&[]),
        Err(SplineError::NoParts { .. })
    ));
    assert!(Smoothing::new(0.0, 2).is_err());
    assert!(Smoothing::new(0.1, 0).is_err());
}

#[test]
fn kernel_parameterisations() {
    let k = Kernel::from_li_tian(2, 0.015).unwrap();
    assert_eq!(k.degree(), 1);
    assert_eq!(k.h(), 0.03);
    assert!((k.radius() - 0.03).abs() < 1e-17);
    let s = Kernel::from_sigma(3, 1.7).unwrap();
    assert!((s.sigma() - 1.7).abs() < 1e-14);
    let r = Kernel::from_radius(3, 4.0).unwrap();
    assert_eq!((r.h(), r.radius()), (2.0, 4.0));
}

fn check_derivatives<F: Field>(f: &F, q: Point2<f64>, tol_g: f64, tol_h: f64) {
    let eps = 1e-5;
    let ex = Vector2::new(eps, 0.0);
    let ey = Vector2::new(0.0, eps);
    let fd = Vector2::new(
        (f.value(q + ex) - f.value(q - ex)) / (2.0 * eps),
        (f.value(q + ey) - f.value(q - ey)) / (2.0 * eps),
    );
    assert!(
        (f.gradient(q) - fd).norm() < tol_g,
        "{q:?}: {:?} vs {fd:?}",
        f.gradient(q)
    );
    let hx = (f.gradient(q + ex) - f.gradient(q - ex)) / (2.0 * eps);
    let hy = (f.gradient(q + ey) - f.gradient(q - ey)) / (2.0 * eps);
    let h = f.hessian(q);
    assert!(
        (h[(0, 0)] - hx.x).abs() < tol_h && (h[(1, 1)] - hy.y).abs() < tol_h,
        "{q:?}"
    );
    assert!(
        (h[(0, 1)] - hy.x).abs() < tol_h && (h[(1, 0)] - hx.y).abs() < tol_h,
        "{q:?}"
    );
}

#[test]
fn compositions() {
    let k = Kernel::new(3, 2.0).unwrap();
    let a = AreaSpline::new(vec![rect(0.0, 0.0, 20.0, 12.0)], k.clone()).unwrap();
    let b = AreaSpline::new(vec![vec![p(10.0, 4.0), p(30.0, 6.0), p(14.0, 22.0)]], k).unwrap();
    let s = Smoothing::new(0.2, 3).unwrap();
    let u = SmoothUnion::new(&a, &b, s.clone());
    let i = SmoothIntersection::new(&a, &b, s.clone());
    let d = SmoothDifference::new(&a, &b, s.clone());
    let ru = RUnion::new(&a, &b);
    let ri = RIntersection::new(&a, &b);
    for x in 0..30 {
        for y in 0..25 {
            let q = p(-2.0 + 1.13 * x as f64, -2.0 + 1.07 * y as f64);
            let (ga, gb) = (a.value(q), b.value(q));
            // exact max/min outside the blend band
            if (ga - gb).abs() >= 0.2 {
                assert!((u.value(q) - ga.max(gb)).abs() <= 1e-15);
                assert!((i.value(q) - ga.min(gb)).abs() <= 1e-15);
            }
            assert!(u.value(q) >= ga.max(gb) - 1e-15);
            // R-functions keep the sign exactly
            assert_eq!(ru.value(q) > 0.5, ga > 0.5 || gb > 0.5);
            assert_eq!(ri.value(q) > 0.5, ga > 0.5 && gb > 0.5);
            assert!(
                (d.value(q) - SmoothIntersection::new(&a, &OneMinus(&b), s.clone()).value(q)).abs()
                    < 1e-15
            );
            if (x + y) % 7 == 0 {
                check_derivatives(&u, q, 1e-7, 1e-5);
                check_derivatives(&i, q, 1e-7, 1e-5);
                check_derivatives(&d, q, 1e-7, 1e-5);
                check_derivatives(&ru, q, 1e-6, 1e-4);
            }
        }
    }
}

struct OneMinus<'a>(&'a AreaSpline);
impl Field for OneMinus<'_> {
    fn value(&self, q: Point2<f64>) -> f64 {
        1.0 - self.0.value(q)
    }
    fn gradient(&self, q: Point2<f64>) -> Vector2<f64> {
        -self.0.gradient(q)
    }
    fn hessian(&self, q: Point2<f64>) -> nalgebra::Matrix2<f64> {
        -self.0.hessian(q)
    }
}

#[test]
fn model_unions_sample_like_points() {
    let mut m = sample_model();
    m.parts[1].rings = vec![vec![p(12.0, 8.0), p(40.0, 10.0), p(16.0, 33.0)]]; // overlaps part 0
    for comp in [Composition::SmoothUnion, Composition::RUnion] {
        m.composition = comp;
        m.union_delta = Some(0.15);
        let back = Model::from_json(&m.to_json()).unwrap();
        assert_eq!(back, m);
        let grid = m.pixel_grid().unwrap();
        let raster = m.sample(&grid).unwrap();
        let field = m.field().unwrap();
        for r in 0..36 {
            for c in 0..48 {
                assert!((field.value(grid.point(r, c)) - raster[[r, c]]).abs() < 1e-12);
            }
        }
        let curves = m.boundary(&grid).unwrap();
        assert!(!curves.is_empty());
    }
}

#[test]
fn level_set_is_on_the_curve_and_oriented() {
    let k = Kernel::new(3, 1.5).unwrap();
    let outer = vec![p(5.0, 5.0), p(45.0, 7.0), p(40.0, 40.0), p(8.0, 35.0)];
    let mut hole = vec![p(18.0, 15.0), p(30.0, 17.0), p(24.0, 28.0)];
    hole.reverse();
    let g = AreaSpline::new(vec![outer, hole], k).unwrap();
    let grid = Grid::pixel_centers(50, 48);
    let raster = g.sample(&grid).unwrap();
    let curves = level_set(&g, &raster, &grid, 0.5).unwrap();
    assert_eq!(curves.len(), 2);
    let areas: Vec<f64> = curves.iter().map(|c| shoelace(c)).collect();
    assert!(areas.iter().any(|&a| a > 1000.0), "{areas:?}");
    assert!(areas.iter().any(|&a| a < -10.0), "{areas:?}");
    for c in &curves {
        for &q in c {
            assert!((g.value(q) - 0.5).abs() < 1e-10, "{q:?}: {}", g.value(q));
        }
    }
    // straight parts of an axis-parallel edge are reproduced exactly
    let sq = AreaSpline::new(
        vec![rect(10.0, 10.0, 40.0, 30.0)],
        Kernel::new(2, 2.0).unwrap(),
    )
    .unwrap();
    let raster = sq.sample(&grid).unwrap();
    let curves = level_set(&sq, &raster, &grid, 0.5).unwrap();
    assert_eq!(curves.len(), 1);
    assert!(shoelace(&curves[0]) > 0.0);
    for q in &curves[0] {
        if q.y > 15.0 && q.y < 25.0 && q.x < 25.0 {
            assert!((q.x - 10.0).abs() < 1e-9, "{q:?}");
        }
    }
    // a shape cut by the grid border closes along the border
    let big = AreaSpline::new(
        vec![rect(-10.0, -10.0, 20.0, 20.0)],
        Kernel::new(1, 1.0).unwrap(),
    )
    .unwrap();
    let small = Grid::pixel_centers(30, 30);
    let curves = level_set(&big, &big.sample(&small).unwrap(), &small, 0.5).unwrap();
    assert_eq!(curves.len(), 1);
    assert!(shoelace(&curves[0]) > 0.0);
}

#[test]
fn svg_has_boundary_and_control() {
    let k = Kernel::new(3, 1.5).unwrap();
    let ring = vec![p(5.0, 5.0), p(45.0, 7.0), p(40.0, 40.0)];
    let g = AreaSpline::new(vec![ring.clone()], k).unwrap();
    let grid = Grid::pixel_centers(50, 50);
    let curves = level_set(&g, &g.sample(&grid).unwrap(), &grid, 0.5).unwrap();
    let svg = to_svg(g.rings(), &curves, 50.0, 50.0);
    assert!(svg.starts_with("<svg"));
    assert!(svg.contains("id=\"boundary\"") && svg.contains("id=\"control\""));
    assert_eq!(svg.matches("<circle").count(), 3);
    assert!(svg.trim_end().ends_with("</svg>"));
}

#[test]
fn centroid_from_rings() {
    let k = Kernel::new(1, 1.0).unwrap();
    let g = AreaSpline::new(vec![rect(2.0, 4.0, 10.0, 8.0)], k.clone()).unwrap();
    let c = g.centroid().unwrap();
    assert!((c.x - 6.0).abs() < 1e-12 && (c.y - 6.0).abs() < 1e-12);
    // centroid of G from a raster equals the polygon centroid
    let tri = AreaSpline::new(
        vec![vec![p(1.0, 1.0), p(13.0, 3.0), p(4.0, 11.0)]],
        Kernel::new(2, 1.0).unwrap(),
    )
    .unwrap();
    let grid = Grid::new(-3.0, -3.0, 0.05, 0.05, 400, 400);
    let r = tri.sample(&grid).unwrap();
    let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for ((row, col), v) in r.indexed_iter() {
        let q = grid.point(row, col);
        s += v;
        sx += v * q.x;
        sy += v * q.y;
    }
    let c = tri.centroid().unwrap();
    assert!((sx / s - c.x).abs() < 1e-6 && (sy / s - c.y).abs() < 1e-6);
}
