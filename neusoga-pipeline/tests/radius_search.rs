//! The Betti check's radius search on real views whose first radius fails (one-pixel holes,
//! polygons that lose a part): the pipeline's answer is checked against the search it
//! replaces, redone here by hand on the fitted control polygons (R₀, R₁, the floor, then
//! bisection over the ladder R₀·step^k), and it may not need more syntheses than that search.
//! Needs `../shared/data` (skips with a message without it).

use nalgebra::Point2;
use neusoga_areaspline::Composition;
use neusoga_areaspline::{Grid, Kernel};
use neusoga_pipeline::observe::{self, ObserveOptions, View};
use neusoga_pipeline::pipeline::build_model;
use neusoga_pipeline::{metrics, Pipeline, PipelineOptions};
use neusoga_topo::betti_numbers;

mod common;
use common::data_dir;

type Rings = Vec<Vec<Vec<Point2<f64>>>>;

/// Whether `{G ≥ 1/2}` of `rings` at radius `r` keeps the observation's Betti numbers and lies
/// within the boundary check's reach 2E + √2 of the observation's boundary.
fn passes(mask: &ndarray::Array2<bool>, rings: &Rings, r: f64, opts: &PipelineOptions) -> bool {
    let (rows, cols) = mask.dim();
    let kernel = Kernel::from_radius(opts.degree, r).unwrap();
    let model = build_model(rings, &kernel, Composition::Sum, cols, rows, None);
    let g = model.field().unwrap();
    let m = g
        .sample_mask(&Grid::pixel_centers(cols, rows), 0.5)
        .unwrap();
    let conn = neusoga_topo::Connectivity::Eight;
    betti_numbers(m.view(), conn) == betti_numbers(mask.view(), conn)
        && metrics::far_boundary(mask.view(), m.view(), 2.0 * opts.max_error + 2f64.sqrt())
            .is_none()
}

/// The ladder R₀·step^k down to the floor.
fn ladder(r0: f64, opts: &PipelineOptions) -> Vec<f64> {
    let mut radii = vec![r0];
    while let Some(&last) = radii
        .last()
        .filter(|&&r| r > opts.min_radius * (1.0 + 1e-12))
    {
        radii.push((last * opts.radius_step).max(opts.min_radius));
    }
    radii
}

/// The search as it was: R₀, R₁, the floor, then bisection. Returns the chosen index (if one
/// passes) and the number of syntheses.
fn old_search(pass: &mut dyn FnMut(usize) -> bool, n: usize) -> (Option<usize>, usize) {
    let mut count = 1;
    if pass(0) || n == 1 {
        return (pass(0).then_some(0), count);
    }
    count += 1;
    if pass(1) {
        return (Some(1), count);
    }
    if n == 2 {
        return (None, count);
    }
    count += 1;
    if !pass(n - 1) {
        return (None, count);
    }
    let (mut lo, mut hi) = (1, n - 1);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        count += 1;
        if pass(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (Some(hi), count)
}

#[test]
fn the_search_agrees_with_the_plain_ladder_in_fewer_syntheses() {
    let Some(dir) = data_dir() else {
        return;
    };
    let cases = [
        ("modelnet40/airplane/airplane_0001.off", View::Xy, 512),
        ("modelnet40/airplane/airplane_0001.off", View::Xz, 512),
        ("modelnet40/airplane/airplane_0001.off", View::Yz, 512),
        ("modelnet40/airplane/airplane_0001.txt", View::Xy, 512),
        ("modelnet40/lamp/lamp_0001.off", View::Xy, 512),
        ("modelnet40/plant/plant_0012.txt", View::Yz, 512),
        ("modelnet40/airplane/airplane_0001.off", View::Xz, 1024),
        ("modelnet40/airplane/airplane_0001.txt", View::Xy, 1024),
        ("modelnet40/lamp/lamp_0001.off", View::Xy, 1024),
    ];
    let opts = PipelineOptions {
        metrics: false,
        ..PipelineOptions::default()
    };
    let mut fallbacks = 0;
    for (file, view, resolution) in cases {
        let o = ObserveOptions {
            resolution,
            views: vec![view],
            ..Default::default()
        };
        let obs = observe::load(&dir.join(file), &o).unwrap().remove(0);
        let mask = &obs.mask;
        let (rows, cols) = mask.dim();
        let mut p = Pipeline::new(opts.clone());
        let a = p.run(&obs).unwrap();
        let name = format!("{file} {} {resolution}²", obs.view);
        let k = &a.kernel;
        assert!(k.tried.len() > 1, "{name}: R₀ passes, not a search case");

        // the fitted polygons, searched as before
        let fitted =
            neusoga_scalespace::abstract_mask(mask.view(), &p.parameters(rows, cols).geometry)
                .unwrap();
        assert!(fitted.dropped.is_empty(), "{name}");
        let fitted: Rings = vec![fitted.rings];
        let radii = ladder(k.initial_radius, &opts);
        let mut memo = vec![None; radii.len()];
        let mut pass =
            |i: usize| *memo[i].get_or_insert_with(|| passes(mask, &fitted, radii[i], &opts));
        let (chosen, old_count) = old_search(&mut pass, radii.len());
        let traced = k.reason.traced.is_some();
        eprintln!(
            "{name}: tried {:?}, chose {} (traced: {traced}); the plain search: {:?} in {old_count}",
            k.tried,
            k.radius,
            chosen.map(|i| radii[i])
        );
        match chosen {
            Some(i) => {
                assert!(!traced, "{name}: the fitted polygons pass at {}", radii[i]);
                assert_eq!(k.radius, radii[i], "{name}");
                assert!(k.tried.len() <= old_count, "{name}: {:?}", k.tried);
            }
            None if k.reason.polygons.is_some() => {
                // other polygons replaced the fitted ones (Douglas–Peucker's, or those of a
                // finer bound): their answer passes
                fallbacks += 1;
                assert!(!traced, "{name}: {}", k.reason);
                let rings: Rings = a.part_rings.clone();
                assert!(passes(mask, &rings, k.radius, &opts), "{name}");
            }
            None => {
                // the fallback, as before: its answer passes, and no larger radius of its ladder
                fallbacks += 1;
                assert!(traced, "{name}: {}", k.reason);
                let rings: Rings = a.part_rings.clone();
                assert!(passes(mask, &rings, k.radius, &opts), "{name}");
                let above = k.radius / opts.radius_step;
                if above <= k.initial_radius {
                    assert!(
                        !passes(mask, &rings, above, &opts),
                        "{name}: {above} passes"
                    );
                }
                // the plain search of the traced polygons from R₀: this answer is not smaller,
                // and both searches together took at least as many syntheses
                let mut memo = vec![None; radii.len()];
                let mut pass = |i: usize| {
                    *memo[i].get_or_insert_with(|| passes(mask, &rings, radii[i], &opts))
                };
                let (old_traced, old_traced_count) = old_search(&mut pass, radii.len());
                let old_traced = old_traced.map(|i| radii[i]).unwrap_or(0.0);
                eprintln!("  the plain traced search: {old_traced} in {old_traced_count}");
                assert!(
                    k.radius >= old_traced,
                    "{name}: {} < {old_traced}",
                    k.radius
                );
                assert!(
                    k.tried.len() <= old_count + old_traced_count,
                    "{name}: {:?}",
                    k.tried
                );
            }
        }
        assert_eq!(
            a.topology.betti,
            betti_numbers(a.model_mask.view(), a.topology.connectivity)
        );
        // {G ≥ 1/2} as reported (for traced contours a convolution of the mask) is the closed
        // form's
        assert!(
            a.model_mask == closed_form_mask(&a),
            "{name}: the model's mask"
        );
    }
    assert!(fallbacks >= 3, "the cases include traced fallbacks");
}

/// `{G ≥ 1/2}` of the reported model at the observation's pixel centres, by the closed form.
fn closed_form_mask(a: &neusoga_pipeline::Abstraction) -> ndarray::Array2<bool> {
    let (rows, cols) = a.model_mask.dim();
    a.model
        .field()
        .unwrap()
        .sample_mask(&Grid::pixel_centers(cols, rows), 0.5)
        .unwrap()
}

mod noise {
    use super::closed_form_mask;
    use neusoga_pipeline::observe::Observation;
    use neusoga_pipeline::{Pipeline, PipelineOptions};
    use proptest::prelude::*;

    fn masks() -> impl Strategy<Value = ndarray::Array2<bool>> {
        (2usize..40, 2usize..70, 0.2f64..0.8).prop_flat_map(|(rows, cols, p)| {
            prop::collection::vec(prop::bool::weighted(p), rows * cols)
                .prop_map(move |v| ndarray::Array2::from_shape_vec((rows, cols), v).unwrap())
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// Noise masks (many one-pixel holes, specks and diagonal touches: the traced
        /// fallback with `{G ≥ 1/2}` by convolution, at the image border too): the reported
        /// mask is the closed form's.
        #[test]
        fn the_reported_mask_is_the_closed_forms(mask in masks()) {
            prop_assume!(mask.iter().any(|&b| b));
            let obs = Observation::from_mask(mask, "noise");
            let opts = PipelineOptions { metrics: false, ..PipelineOptions::default() };
            let a = Pipeline::new(opts).run(&obs).unwrap();
            prop_assert!(a.model_mask == closed_form_mask(&a), "{}", a.kernel.reason);
        }
    }
}
