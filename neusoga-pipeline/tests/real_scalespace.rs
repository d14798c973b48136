//! neusoga-scalespace on the real observations in ../shared/data: ModelNet40 projections and
//! COCO masks, loaded through `neusoga_pipeline::observe`. Skips with a printed reason when the
//! data folder is absent.

use ndarray::Array2;
use neusoga_pipeline::observe::{self, CocoSelection, ObserveOptions, View};
use neusoga_scalespace::{
    abstract_mask, abstract_partition, rings_conflict, signed_area, GeometryOptions, MaskGeometry,
};

mod common;
use common::data_dir;

/// The documented error bound of the default abstraction, px: samples of the fine contour lie
/// within `dp_tolerance` of the hybrid polygon's segments, and the hybrid curve lies within
/// `(1 − W) ε` of the fine one, which is `≤ τ` off the detail regions and shrinks with W on them.
fn bound(o: &GeometryOptions) -> f64 {
    2.0 * o.fusion.tau + o.dp_tolerance
}

fn check(name: &str, mask: &Array2<bool>, opts: &GeometryOptions) -> MaskGeometry {
    let g = abstract_mask(mask.view(), opts).unwrap_or_else(|e| panic!("{name}: {e}"));
    let contour_points: usize = g.reports.iter().map(|r| r.contour_points).sum();
    eprintln!(
        "{name}: {} rings ({} dropped), {} contour points -> {} control vertices, max deviation {:.3} px",
        g.rings.len(),
        g.dropped.len(),
        contour_points,
        g.control_vertices(),
        g.max_deviation()
    );
    assert!(!g.rings.is_empty(), "{name}: no rings");
    assert!(
        !rings_conflict(&g.rings),
        "{name}: rings must be simple and disjoint"
    );
    for (r, rep) in g.rings.iter().zip(&g.reports) {
        assert_eq!(signed_area(r) > 0.0, !rep.is_hole, "{name}: orientation");
        assert!(
            rep.max_deviation <= bound(opts),
            "{name}: ring {rep:?} exceeds the bound {}",
            bound(opts)
        );
    }
    assert!(
        g.control_vertices() * 5 < contour_points,
        "{name}: control polygon not compact"
    );
    g
}

/// Splits the mask into left / right halves and checks that the partition adds up exactly.
fn check_partition(name: &str, mask: &Array2<bool>, opts: &GeometryOptions) {
    let mid = mask.ncols() / 2;
    let labels = Array2::from_shape_fn(mask.dim(), |(r, c)| {
        if mask[[r, c]] {
            1 + u32::from(c >= mid)
        } else {
            0
        }
    });
    let g = abstract_partition(labels.view(), opts).unwrap_or_else(|e| panic!("{name}: {e}"));
    let parts: f64 = g.parts.iter().flatten().map(|r| signed_area(r)).sum();
    let union: f64 = g.union.iter().map(|r| signed_area(r)).sum();
    assert!(
        (parts - union).abs() < 1e-6 * union.abs().max(1.0),
        "{name}: {parts} vs {union}"
    );
    for p in &g.parts {
        assert!(!rings_conflict(p), "{name}: part rings conflict");
    }
    assert!(!rings_conflict(&g.union), "{name}: union rings conflict");
}

#[test]
fn modelnet_projections() {
    let Some(dir) = data_dir() else { return };
    let opts = GeometryOptions::default();
    let obs_opts = ObserveOptions {
        resolution: 512,
        views: View::parse("all").unwrap_or_default(),
        ..Default::default()
    };
    for file in [
        "airplane/airplane_0001.txt",
        "chair/chair_0001.txt",
        "lamp/lamp_0001.off",
        "guitar/guitar_0084.txt",
    ] {
        let path = dir.join("modelnet40").join(file);
        let obs = observe::load(&path, &obs_opts).unwrap_or_else(|e| panic!("{file}: {e}"));
        for o in &obs {
            let name = format!("{file} {}", o.view);
            let g = check(&name, &o.mask, &opts);
            if file.starts_with("airplane") {
                // the paper reports 97–132 control points for airplane views
                assert!(
                    (40..=400).contains(&g.control_vertices()),
                    "{name}: {} control vertices",
                    g.control_vertices()
                );
            }
            check_partition(&name, &o.mask, &opts);
        }
    }
}

#[test]
fn coco_masks() {
    let Some(dir) = data_dir() else { return };
    let path = dir.join("coco/COCO-MINI/instances_val2017.json");
    let opts = GeometryOptions::default();
    for cat in ["chair", "bicycle", "person"] {
        let obs_opts = ObserveOptions {
            coco: CocoSelection::Category {
                name: cat.into(),
                limit: Some(6),
            },
            ..Default::default()
        };
        let obs = observe::load(&path, &obs_opts).unwrap_or_else(|e| panic!("{cat}: {e}"));
        assert!(!obs.is_empty(), "{cat}: no instances");
        for o in &obs {
            if o.mask.iter().filter(|&&v| v).count() < 200 {
                continue; // too small to say anything about compactness
            }
            check(&o.source, &o.mask, &opts);
            check_partition(&o.source, &o.mask, &opts);
        }
    }
}
