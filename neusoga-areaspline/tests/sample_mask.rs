//! `AreaSpline::sample_mask` against thresholding the full raster.

use nalgebra::Point2;
use neusoga_areaspline::{AreaSpline, Grid, Kernel};
use proptest::prelude::*;

/// A star-shaped simple ring around (cx, cy), counter-clockwise in y-down pixel coordinates
/// when `outer` (positive shoelace area), clockwise otherwise.
fn star(cx: f64, cy: f64, radii: &[f64], outer: bool) -> Vec<Point2<f64>> {
    let n = radii.len();
    let mut v: Vec<Point2<f64>> = radii
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            Point2::new(cx + r * t.cos(), cy + r * t.sin())
        })
        .collect();
    if !outer {
        v.reverse();
    }
    v
}

fn check(rings: Vec<Vec<Point2<f64>>>, d: usize, h: f64, grid: &Grid, level: f64) {
    let s = AreaSpline::new(rings, Kernel::new(d, h).unwrap()).unwrap();
    let fast = s.sample_mask(grid, level).unwrap();
    let slow = s.sample(grid).unwrap().mapv(|g| g >= level);
    let diff = fast.iter().zip(slow.iter()).filter(|(a, b)| a != b).count();
    assert_eq!(diff, 0, "d={d} h={h} level={level}: {diff} samples differ");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    /// Outer stars with a hole, thin necks included (radii down to 2 px, kernels up to 3 px),
    /// on unit and non-unit grids, every degree, levels around 1/2.
    #[test]
    fn equals_thresholded_raster(
        outer in prop::collection::vec(6.0f64..30.0, 5..40),
        hole in prop::collection::vec(0.5f64..4.0, 3..12),
        d in 0usize..=4,
        h in 0.2f64..3.0,
        level in 0.2f64..0.8,
        dx in 0.4f64..1.5,
        with_hole in any::<bool>(),
    ) {
        let mut rings = vec![star(32.0, 32.0, &outer, true)];
        if with_hole {
            rings.push(star(32.0, 32.0, &hole, false));
        }
        let n = (64.0 / dx) as usize;
        let grid = Grid::new(0.3, 0.1, dx, dx * 0.9, n, n);
        check(rings, d, h, &grid, level);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Level 1/2, where the half-plane rule decides samples whose support square meets one
    /// edge: smooth stars, and stars with vertices on the half-pixel lattice, whose edges pass
    /// exactly through pixel centres (ties, G = 1/2 exactly: evaluated, not decided).
    #[test]
    fn equals_thresholded_raster_at_one_half(
        outer in prop::collection::vec(6.0f64..30.0, 5..40),
        hole in prop::collection::vec(1.0f64..4.0, 3..12),
        d in 0usize..=4,
        h in 0.2f64..3.0,
        lattice in any::<bool>(),
        with_hole in any::<bool>(),
    ) {
        let snap = |ring: Vec<Point2<f64>>| -> Vec<Point2<f64>> {
            if !lattice {
                return ring;
            }
            let mut v: Vec<Point2<f64>> = ring
                .into_iter()
                .map(|p| Point2::new((2.0 * p.x).round() / 2.0, (2.0 * p.y).round() / 2.0))
                .collect();
            v.dedup();
            v
        };
        let mut rings = vec![snap(star(32.0, 32.0, &outer, true))];
        if with_hole {
            rings.push(snap(star(32.0, 32.0, &hole, false)));
        }
        rings.retain(|r| r.len() >= 3);
        prop_assume!(!rings.is_empty());
        check(rings, d, h, &Grid::pixel_centers(64, 64), 0.5);
    }
}

#[test]
fn the_half_plane_rule_saves_most_evaluations_on_long_edges() {
    // a large tilted square: away from its four corners every support square meets one edge
    let (c, s) = (0.5f64.cos(), 0.5f64.sin());
    let ring: Vec<Point2<f64>> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(x, y)| Point2::new(64.0 + 40.0 * (c * x - s * y), 64.0 + 40.0 * (s * x + c * y)))
        .collect();
    let spline = AreaSpline::new(vec![ring], Kernel::from_radius(3, 2.0).unwrap()).unwrap();
    let grid = Grid::pixel_centers(128, 128);
    let (at_half, half) = spline.sample_mask_with_stats(&grid, 0.5).unwrap();
    let (_, near_half) = spline.sample_mask_with_stats(&grid, 0.5 + 1e-9).unwrap();
    let (raster, full) = spline.sample_with_stats(&grid).unwrap();
    assert_eq!(at_half, raster.mapv(|g| g >= 0.5));
    // the boxes alone already skip most of the raster's evaluations; the rule skips most of
    // the rest (only the corners remain)
    assert!(near_half.direct_evaluations < full.direct_evaluations / 2);
    assert!(
        half.direct_evaluations * 5 < near_half.direct_evaluations,
        "{} vs {}",
        half.direct_evaluations,
        near_half.direct_evaluations
    );
}

#[test]
fn thin_strokes_and_touching_squares() {
    // 1-px gaps and 1-px bars: everything near the boundary, the winding shortcut elsewhere
    let mut rings = Vec::new();
    for i in 0..8 {
        let x = 4.0 + i as f64 * 3.0;
        rings.push(vec![
            Point2::new(x, 4.0),
            Point2::new(x + 1.0 + 0.25 * i as f64, 4.0),
            Point2::new(x + 1.0, 40.0),
            Point2::new(x, 40.0),
        ]);
    }
    let grid = Grid::pixel_centers(48, 48);
    for d in [0, 1, 3] {
        for h in [0.25, 0.5, 1.0] {
            check(rings.clone(), d, h, &grid, 0.5);
        }
    }
}

#[test]
fn overlapping_rings_fall_back_to_the_raster() {
    // two overlapping squares: winding 2 in the overlap, where the shortcut does not hold
    let sq = |x: f64, y: f64| {
        vec![
            Point2::new(x, y),
            Point2::new(x + 20.0, y),
            Point2::new(x + 20.0, y + 20.0),
            Point2::new(x, y + 20.0),
        ]
    };
    let grid = Grid::pixel_centers(48, 48);
    for level in [0.5, 1.5] {
        check(vec![sq(4.0, 4.0), sq(14.0, 14.0)], 3, 1.0, &grid, level);
    }
}

#[test]
fn the_separation_rule_decides_samples_near_vertices() {
    // a 96-gon disc and a 96-gon hole: every support square near the boundary meets two or
    // three short edges, so the half-plane rule rarely applies; a line separates each sample
    // from those edges except within the arcs' sagitta on their concave side
    let disc = |cx: f64, cy: f64, r: f64, outer: bool| {
        let radii = vec![r; 96];
        star(cx, cy, &radii, outer)
    };
    let rings = vec![disc(64.0, 64.0, 48.0, true), disc(64.0, 64.0, 20.0, false)];
    let spline = AreaSpline::new(rings, Kernel::from_radius(3, 2.0).unwrap()).unwrap();
    let grid = Grid::pixel_centers(128, 128);
    let (at_half, half) = spline.sample_mask_with_stats(&grid, 0.5).unwrap();
    let (_, near_half) = spline.sample_mask_with_stats(&grid, 0.5 + 1e-9).unwrap();
    let raster = spline.sample(&grid).unwrap();
    assert_eq!(at_half, raster.mapv(|g| g >= 0.5));
    assert!(
        half.direct_evaluations * 4 < near_half.direct_evaluations,
        "{} vs {}",
        half.direct_evaluations,
        near_half.direct_evaluations
    );
}
