//! The closed-form moments against dense numerical integration of the exact raster, and Hu's
//! invariants under similarity transforms.

mod common;

use common::{blob, radial, regular, Rng};
use nalgebra::{Point2, Rotation2, Vector2};
use neusoga_areaspline::{Grid, Kernel, Model, ModelPart};
use neusoga_reason::{analyze, AnalysisOptions, Invariants};
use proptest::prelude::*;

fn invariants(model: &Model) -> Invariants {
    analyze(model, &AnalysisOptions::DEFAULT)
        .unwrap()
        .invariants
}

/// `∫∫ (x − cx)^p (y − cy)^q G` by the midpoint rule on a grid of step `step` over the support.
fn integrated(model: &Model, c: [f64; 2], p: i32, q: i32, step: f64) -> f64 {
    let f = model.field().unwrap();
    let (mut lo, mut hi) = (
        Point2::new(f64::MAX, f64::MAX),
        Point2::new(f64::MIN, f64::MIN),
    );
    for s in f.parts() {
        let (a, b) = s.support().unwrap();
        lo = Point2::new(lo.x.min(a.x), lo.y.min(a.y));
        hi = Point2::new(hi.x.max(b.x), hi.y.max(b.y));
    }
    let cols = ((hi.x - lo.x) / step).ceil() as usize + 1;
    let rows = ((hi.y - lo.y) / step).ceil() as usize + 1;
    let grid = Grid::new(lo.x + step / 2.0, lo.y + step / 2.0, step, step, cols, rows);
    let raster = f.sample(&grid).unwrap();
    let mut sum = 0.0;
    for ((r, col), &g) in raster.indexed_iter() {
        let pt = grid.point(r, col);
        sum += g * (pt.x - c[0]).powi(p) * (pt.y - c[1]).powi(q);
    }
    sum * step * step
}

/// A part with a hole and a second part sharing nothing with it, degree-`d` kernel.
fn two_parts(d: usize, h: f64) -> Model {
    let mut rng = Rng(0x1234_5678);
    let outer = blob(&mut rng, Point2::new(40.0, 45.0), 25.0);
    let mut hole = regular(Point2::new(42.0, 44.0), 5, 8.0, 0.2);
    hole.reverse();
    let tri = vec![
        Point2::new(80.0, 10.0),
        Point2::new(110.0, 18.0),
        Point2::new(92.0, 40.0),
    ];
    Model::new(
        Kernel::new(d, h).unwrap(),
        vec![
            ModelPart {
                id: 0,
                rings: vec![outer, hole],
            },
            ModelPart {
                id: 1,
                rings: vec![tri],
            },
        ],
    )
}

#[test]
fn moments_equal_dense_integration_of_the_raster() {
    for (d, h) in [(0, 1.5), (1, 1.2), (3, 1.0), (3, 2.5), (5, 0.8)] {
        let model = two_parts(d, h);
        let inv = invariants(&model);
        let c = inv.centroid;
        let step = 0.125;
        let area = integrated(&model, [0.0, 0.0], 0, 0, step);
        assert!(
            (inv.area - area).abs() <= 1e-6 * area,
            "d {d}: {} {area}",
            inv.area
        );
        let cx = integrated(&model, [0.0, 0.0], 1, 0, step) / area;
        let cy = integrated(&model, [0.0, 0.0], 0, 1, step) / area;
        assert!(
            (c[0] - cx).abs() < 1e-6 * cx && (c[1] - cy).abs() < 1e-6 * cy,
            "d {d}: {c:?} vs {cx} {cy}"
        );
        let m = &inv.moments;
        for p in 0..=4 {
            for q in 0..=4 - p {
                if p + q < 2 {
                    continue;
                }
                let num = integrated(&model, c, p as i32, q as i32, step);
                // scale of the order: ∫ r^{p+q} G, so that a moment near 0 compares absolutely
                let scale = integrated(&model, c, (p + q) as i32, 0, step).abs()
                    + integrated(&model, c, 0, (p + q) as i32, step).abs();
                let got = m.get(p, q);
                assert!(
                    (got - num).abs() <= 1e-6 * scale,
                    "d {d} h {h} μ{p}{q}: closed form {got}, integrated {num}"
                );
            }
        }
    }
}

#[test]
fn second_moments_are_the_polygons_plus_the_kernel_variance() {
    // a square of side a: μ20(χ) = a⁴/12; G adds area·σ²
    let a = 30.0;
    let sq = vec![
        Point2::new(0.0, 0.0),
        Point2::new(a, 0.0),
        Point2::new(a, a),
        Point2::new(0.0, a),
    ];
    let model = Model::new(
        Kernel::new(3, 2.0).unwrap(),
        vec![ModelPart {
            id: 0,
            rings: vec![sq],
        }],
    );
    let inv = invariants(&model);
    let sigma2 = model.kernel.sigma().powi(2);
    let want = a.powi(4) / 12.0 + a * a * sigma2;
    assert!((inv.central_moments.mu20 - want).abs() < 1e-9 * want);
    assert!(inv.central_moments.mu11.abs() < 1e-9);
    assert_eq!((inv.betti.b0, inv.betti.b1), (1, 0));
    // the boundary cuts the corners: a bit shorter than 4a
    assert!(
        inv.perimeter < 4.0 * a && inv.perimeter > 4.0 * a - 8.0,
        "{}",
        inv.perimeter
    );
}

#[test]
fn betti_numbers_and_axes_of_an_ellipse_with_two_holes() {
    let c = Point2::new(100.0, 70.0);
    let t: f64 = 0.5;
    let ellipse: Vec<Point2<f64>> = (0..360)
        .map(|k| {
            let u = std::f64::consts::TAU * k as f64 / 360.0;
            let (x, y) = (60.0 * u.cos(), 25.0 * u.sin());
            Point2::new(
                c.x + x * t.cos() - y * t.sin(),
                c.y + x * t.sin() + y * t.cos(),
            )
        })
        .collect();
    let hole = |dx: f64| {
        let mut h = radial(
            Point2::new(c.x + dx * t.cos(), c.y + dx * t.sin()),
            60,
            |_| 6.0,
        );
        h.reverse();
        h
    };
    let model = common::model(vec![ellipse, hole(-30.0), hole(30.0)], 1.5);
    let inv = invariants(&model);
    assert_eq!((inv.betti.b0, inv.betti.b1), (1, 2));
    let major = inv.principal_axes[0];
    assert!((major.angle_deg - t.to_degrees()).abs() < 1e-6, "{major:?}");
    assert!((major.extent - 120.0).abs() < 1.0, "{major:?}");
    assert!((inv.principal_axes[1].extent - 50.0).abs() < 1.0);
}

/// A random star-shaped polygon of `m` vertices about the origin.
fn polygon(radii: &[f64]) -> Vec<Point2<f64>> {
    radial(Point2::new(0.0, 0.0), radii.len(), |t| {
        let k = (t / std::f64::consts::TAU * radii.len() as f64).round() as usize;
        radii[k % radii.len()]
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Hu's invariants are those of the transformed model with its kernel scaled alike
    /// (`G` of the image is then `G ∘ T⁻¹`); the seventh changes sign under a reflection.
    #[test]
    fn hu_invariants_survive_similarities(
        radii in proptest::collection::vec(8.0..30.0f64, 5..24),
        angle in 0.0..std::f64::consts::TAU,
        scale in 0.3..4.0f64,
        tx in -500.0..500.0f64,
        ty in -500.0..500.0f64,
        h in 0.5..3.0f64,
    ) {
        let ring = polygon(&radii);
        let rot = Rotation2::new(angle);
        let t = Vector2::new(tx, ty);
        let moved: Vec<Point2<f64>> = ring.iter().map(|p| rot * (p * scale) + t).collect();
        let mirrored: Vec<Point2<f64>> = ring.iter().rev().map(|p| Point2::new(-p.x, p.y)).collect();
        let part = |rings| vec![ModelPart { id: 0, rings }];
        let a = invariants(&Model::new(Kernel::new(2, h).unwrap(), part(vec![ring])));
        let b = invariants(&Model::new(Kernel::new(2, h * scale).unwrap(), part(vec![moved])));
        let m = invariants(&Model::new(Kernel::new(2, h).unwrap(), part(vec![mirrored])));
        for k in 0..7 {
            let tol = 1e-9 * a.hu[0].powi(if k < 2 { k as i32 + 1 } else { 3 }) + 1e-18;
            prop_assert!((a.hu[k] - b.hu[k]).abs() <= tol.max(1e-9 * a.hu[k].abs()), "hu{k}: {} {}", a.hu[k], b.hu[k]);
            let want = if k == 6 { -a.hu[k] } else { a.hu[k] };
            prop_assert!((m.hu[k] - want).abs() <= tol.max(1e-9 * a.hu[k].abs()), "mirror hu{k}: {} {}", m.hu[k], want);
        }
    }
}

#[test]
fn a_union_model_gets_the_moments_of_its_region() {
    let mut model = two_parts(3, 1.0);
    let exact = invariants(&model);
    model.composition = neusoga_areaspline::Composition::SmoothUnion;
    let region = invariants(&model);
    assert!(exact.exact && !region.exact);
    // the parts are apart: the region's area is the polygons' area up to the cut corners
    assert!(
        (region.area - exact.area).abs() < 0.01 * exact.area,
        "{} {}",
        region.area,
        exact.area
    );
    assert!((region.centroid[0] - exact.centroid[0]).abs() < 0.5);
    assert_eq!((region.betti.b0, region.betti.b1), (2, 1));
}

#[test]
fn bad_models_are_typed_errors() {
    use neusoga_reason::ReasonError;
    let empty = Model::new(Kernel::new(3, 1.0).unwrap(), vec![]);
    assert_eq!(
        analyze(&empty, &AnalysisOptions::DEFAULT),
        Err(ReasonError::NoParts)
    );
    let mut nan = two_parts(3, 1.0);
    nan.parts[1].rings[0][2].y = f64::NAN;
    let e = analyze(&nan, &AnalysisOptions::DEFAULT).unwrap_err();
    assert!(
        matches!(
            e,
            ReasonError::NonFinite {
                part: 1,
                ring: 0,
                vertex: 2,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("part 1 ring 0 vertex 2"), "{e}");
    let mut inverted = two_parts(3, 1.0);
    inverted.parts.remove(1);
    inverted.parts[0].rings.remove(0); // the hole alone: negative area
    let e = analyze(&inverted, &AnalysisOptions::DEFAULT).unwrap_err();
    assert!(matches!(e, ReasonError::NoArea { .. }), "{e}");
    let opts = AnalysisOptions::DEFAULT
        .with_symmetry(neusoga_reason::SymmetryOptions::DEFAULT.with_tolerance(f64::NAN));
    let e = analyze(&two_parts(3, 1.0), &opts).unwrap_err();
    assert!(e.to_string().contains("tolerance = NaN"), "{e}");
}
