//! End-to-end runs of the pipeline on generated shapes, on every ModelNet40 file of the shared
//! data in four views, and on COCO chair and bicycle masks: no failure, IoU and Hausdorff within
//! measured bounds (asserted with margin), Betti numbers preserved.

use neusoga_pipeline::demo;
use neusoga_pipeline::observe::{self, CocoSelection, Observation, ObserveOptions, View};
use neusoga_pipeline::{Pipeline, PipelineOptions};

mod common;
use common::data_dir;

struct Outcome {
    name: String,
    iou: f64,
    hausdorff: f64,
    mean: f64,
    betti_ok: bool,
    points: usize,
    boundary_pixels: usize,
}

fn run(obs: &Observation, opts: PipelineOptions) -> Outcome {
    let mut p = Pipeline::new(opts);
    let a = p
        .run(obs)
        .unwrap_or_else(|e| panic!("{} ({}): {e}", obs.source, obs.view));
    let m = a.metrics.expect("metrics");
    let d = m.distance.expect("a boundary curve");
    Outcome {
        name: format!("{} [{}]", obs.source, obs.view),
        iou: m.iou,
        hausdorff: d.hausdorff,
        mean: d.mean,
        betti_ok: m.betti_observation == m.betti_model,
        points: m.control_points,
        boundary_pixels: m.boundary_pixels,
    }
}

fn print(o: &Outcome) {
    eprintln!(
        "{:<60} iou {:.4} hausdorff {:.3} mean {:.3} betti {} points {} boundary px {}",
        o.name,
        o.iou,
        o.hausdorff,
        o.mean,
        if o.betti_ok { "ok" } else { "LOST" },
        o.points,
        o.boundary_pixels
    );
}

#[test]
fn demo_shapes_are_reproduced() {
    for obs in demo::demo_observations(256).unwrap() {
        let o = run(&obs, PipelineOptions::default());
        print(&o);
        // Measured at 256² (dev profile): chair and lamp IoU 0.990–0.994, Hausdorff 1.50–2.26,
        // mean 0.16–0.25; the bicycle (2–3 px spokes) IoU 0.895, Hausdorff 4.07, mean 0.37.
        let thin = obs.source.contains("bicycle");
        let (iou, haus) = if thin { (0.86, 6.0) } else { (0.98, 3.0) };
        assert!(o.iou > iou, "{}: iou {}", o.name, o.iou);
        assert!(o.hausdorff < haus, "{}: hausdorff {}", o.name, o.hausdorff);
        assert!(o.mean < 0.6, "{}: mean {}", o.name, o.mean);
        assert!(o.betti_ok, "{}: Betti numbers differ", o.name);
        assert!(
            o.points < o.boundary_pixels,
            "{}: {} points",
            o.name,
            o.points
        );
    }
}

/// The model mask from the Betti check (`sample_mask`, G evaluated only near the polygons) is
/// exactly the thresholded field raster, and turning the raster off changes nothing else.
#[test]
fn model_mask_is_the_thresholded_field() {
    for obs in demo::demo_observations(192).unwrap() {
        let a = Pipeline::new(PipelineOptions::default()).run(&obs).unwrap();
        assert_eq!(a.field.dim(), a.model_mask.dim());
        let thresholded = a.field.mapv(|g| g >= 0.5);
        let differ = thresholded
            .iter()
            .zip(a.model_mask.iter())
            .filter(|(x, y)| x != y)
            .count();
        assert_eq!(differ, 0, "{}: {differ} pixels differ", obs.source);
        let b = Pipeline::new(PipelineOptions {
            field: false,
            ..Default::default()
        })
        .run(&obs)
        .unwrap();
        assert_eq!(b.field.dim(), (0, 0));
        assert_eq!(b.model_mask, a.model_mask);
        assert_eq!(b.kernel, a.kernel);
        assert_eq!(b.metrics, a.metrics);
    }
}

#[test]
fn paper_preset_is_close() {
    let obs = &demo::demo_observations(256).unwrap()[0];
    let e = run(obs, PipelineOptions::default());
    let p = run(
        obs,
        PipelineOptions {
            preset: neusoga_pipeline::Preset::Paper,
            ..Default::default()
        },
    );
    print(&e);
    print(&p);
    // Measured at 256²: paper preset IoU 0.99 with 68 points, error-bounded 0.991 with 65.
    assert!(p.iou > 0.97, "paper preset iou {}", p.iou);
    assert!(e.iou > 0.98, "error-bounded iou {}", e.iou);
    assert!(
        p.points < 3 * e.points,
        "paper {} vs error-bounded {}",
        p.points,
        e.points
    );
}

#[test]
fn every_modelnet_file_in_four_views() {
    let Some(dir) = data_dir() else {
        eprintln!("skipping: shared data folder not found (set NEUSOGA_DATA)");
        return;
    };
    let mut files = Vec::new();
    for class in std::fs::read_dir(dir.join("modelnet40")).unwrap() {
        let class = class.unwrap().path();
        for f in std::fs::read_dir(&class).unwrap() {
            let f = f.unwrap().path();
            if matches!(
                f.extension().and_then(|e| e.to_str()),
                Some("txt") | Some("off")
            ) {
                files.push(f);
            }
        }
    }
    files.sort();
    assert!(!files.is_empty());
    let opts = ObserveOptions {
        resolution: 256,
        views: vec![
            View::Xy,
            View::Xz,
            View::Yz,
            View::Direction([1.0, 1.0, 1.0]),
        ],
        ..Default::default()
    };
    let mut outcomes = Vec::new();
    for f in &files {
        let obs = observe::load(f, &opts).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert_eq!(obs.len(), 4);
        for o in &obs {
            let out = run(o, PipelineOptions::default());
            print(&out);
            outcomes.push(out);
        }
    }
    let n = outcomes.len();
    let kept = outcomes.iter().filter(|o| o.betti_ok).count();
    let mut ious: Vec<f64> = outcomes.iter().map(|o| o.iou).collect();
    ious.sort_by(f64::total_cmp);
    eprintln!(
        "{n} views: median IoU {:.4}, min {:.4}, Betti kept {kept}/{n}",
        ious[n / 2],
        ious[0]
    );
    let mut hs: Vec<f64> = outcomes.iter().map(|o| o.hausdorff).collect();
    hs.sort_by(f64::total_cmp);
    eprintln!("median Hausdorff {:.3}, max {:.3}", hs[n / 2], hs[n - 1]);
    // Measured at 256² (52 views, error-bounded E = 1 with σ_f ≤ E/2, τ = E/8): IoU median
    // 0.9958, min 0.962; Hausdorff median 1.16, max 5.26; Betti kept in 52/52 views (airplane
    // yz through the traced fallback). Asserted with margin.
    for o in &outcomes {
        assert!(o.iou > 0.9, "{}: iou {}", o.name, o.iou);
        assert!(o.hausdorff < 10.0, "{}: hausdorff {}", o.name, o.hausdorff);
    }
    assert!(ious[n / 2] > 0.99, "median IoU {}", ious[n / 2]);
    assert!(hs[n / 2] < 1.6, "median Hausdorff {}", hs[n / 2]);
    assert!(kept * 100 >= n * 98, "Betti kept in only {kept}/{n} views");
}

/// airplane_0001.off seen along x at 512²: the fitted control polygons split a one-pixel
/// bridge at every kernel radius down to the floor, and so do Douglas–Peucker's; the
/// polygons of a finer bound keep it with fewer points than the traced contours (389 at
/// E = 1/√2 against 1 064 when measured), the topology is kept, and the report says why.
#[test]
fn polygon_fallbacks_keep_the_topology() {
    let Some(dir) = data_dir() else {
        eprintln!("skipping: shared data folder not found (set NEUSOGA_DATA)");
        return;
    };
    let opts = ObserveOptions {
        resolution: 512,
        views: vec![View::Yz],
        ..Default::default()
    };
    let obs = observe::load(&dir.join("modelnet40/airplane/airplane_0001.off"), &opts).unwrap();
    let a = Pipeline::new(PipelineOptions::default())
        .run(&obs[0])
        .unwrap();
    let m = a.metrics.as_ref().unwrap();
    assert_eq!(m.betti_model, m.betti_observation);
    use neusoga_pipeline::pipeline::PolygonFallback;
    let finer = match a.kernel.reason.polygons {
        Some(PolygonFallback::FinerBound(e)) => e,
        other => panic!("{other:?}: {}", a.kernel.reason),
    };
    assert!(finer < 1.0, "{finer}");
    assert!(a.kernel.reason.traced.is_none());
    assert_eq!(a.parameters.geometry.dp_tolerance, finer / 2.0);
    assert!(m.iou > 0.995, "iou {}", m.iou);
    // the traced contours (the last fallback) keep a vertex per boundary pixel run
    let traced = neusoga_scalespace::abstract_mask(
        obs[0].mask.view(),
        &neusoga_scalespace::GeometryOptions {
            keep_traced_area: f64::MAX,
            ..a.parameters.geometry
        },
    )
    .unwrap();
    assert!(
        m.control_points < traced.control_vertices(),
        "{} points, traced {}",
        m.control_points,
        traced.control_vertices()
    );
}

#[test]
fn coco_chair_and_bicycle() {
    let Some(dir) = data_dir() else {
        eprintln!("skipping: shared data folder not found (set NEUSOGA_DATA)");
        return;
    };
    let ann = dir.join("coco/COCO-MINI/instances_val2017.json");
    // 125303: the bicycle of image 370208; 381710 and 103487: chairs.
    for id in [125303u64, 381710, 103487] {
        let opts = ObserveOptions {
            coco: CocoSelection::Annotation(id),
            ..Default::default()
        };
        let obs = observe::load(&ann, &opts).unwrap_or_else(|e| panic!("annotation {id}: {e}"));
        assert_eq!(obs.len(), 1);
        let o = run(&obs[0], PipelineOptions::default());
        print(&o);
        // Measured: IoU 0.959–0.993, Hausdorff 1.67–2.41 px.
        assert!(o.iou > 0.94, "{}: iou {}", o.name, o.iou);
        assert!(o.hausdorff < 3.2, "{}: hausdorff {}", o.name, o.hausdorff);
        assert!(o.betti_ok, "{}: Betti numbers differ", o.name);
    }
}

#[test]
fn a_mask_without_background_is_the_whole_canvas() {
    // the object fills the canvas: its boundary is the image border (distances to the outside,
    // as stage G closes shapes at the border), one component, no hole, one finite core
    for (rows, cols) in [(1, 1), (2, 2), (8, 8), (64, 64), (40, 90)] {
        let obs = Observation {
            mask: ndarray::Array2::from_elem((rows, cols), true),
            image: None,
            frame: observe::Frame::identity(),
            source: "full".into(),
            view: "image".into(),
            input_points: 0,
            warnings: Vec::new(),
        };
        let a = Pipeline::new(PipelineOptions::default())
            .run(&obs)
            .unwrap_or_else(|e| panic!("{rows}x{cols}: {e}"));
        assert!(
            a.edt.iter().all(|d| d.is_finite() && *d >= 1.0),
            "{rows}x{cols}"
        );
        assert_eq!(a.edt[[0, 0]], 1.0);
        assert_eq!((a.topology.betti.b0, a.topology.betti.b1), (1, 0));
        assert!(!a.topology.cores.is_empty());
        assert!(a.topology.cores.iter().all(|c| c.radius.is_finite()));
        let m = a.metrics.expect("metrics");
        assert_eq!(m.betti_model, m.betti_observation, "{rows}x{cols}");
        // measured: 1.0 (1², 2²), 0.9375 (8², the four corner pixels), 0.9990 (64²)
        if rows >= 8 {
            assert!(m.iou > 0.92, "{rows}x{cols}: IoU {}", m.iou);
        }
    }
}

/// A disc with a one-pixel spike: G smooths the spike away at the error budget's radius without
/// changing the Betti numbers, so only the boundary check sees it and reduces R.
#[test]
fn a_thin_spike_is_kept_by_the_boundary_check() {
    let mask = ndarray::Array2::from_shape_fn((96, 128), |(r, c)| {
        let (y, x) = (r as f64 - 47.5, c as f64 - 40.5);
        x * x + y * y < 25.0 * 25.0 || (r == 48 && (60..100).contains(&c))
    });
    let obs = Observation::from_mask(mask, "spike");
    let with = Pipeline::new(PipelineOptions::default()).run(&obs).unwrap();
    let without = Pipeline::new(PipelineOptions {
        betti_check: false,
        ..Default::default()
    })
    .run(&obs)
    .unwrap();
    let (m, m0) = (with.metrics.unwrap(), without.metrics.unwrap());
    let (h, h0) = (
        m.distance.unwrap().hausdorff,
        m0.distance.unwrap().hausdorff,
    );
    eprintln!(
        "spike: with the check R {:.3} hausdorff {h:.2} iou {:.4} points {}; without R {:.3} hausdorff {h0:.2}",
        with.kernel.radius, m.iou, m.control_points, without.kernel.radius
    );
    // Measured: without the check R = 2.174 and the spike's end is 10.4 px from F = 0; with it
    // R = 1.630, Hausdorff 3.34 px (the fewest-vertex polygon of the one-pixel spike lies up to
    // E/2 inside it), within the check's reach 2E + √2, and the whole spike is inside
    // {G ≥ 1/2}.
    assert!(
        h0 > 10.0,
        "without the check the spike should be lost: {h0}"
    );
    assert!(h <= 2.0 + std::f64::consts::SQRT_2, "hausdorff {h}");
    assert!(with.kernel.radius < without.kernel.radius);
    assert!(
        with.kernel
            .reason
            .search
            .as_ref()
            .is_some_and(|s| s.boundary_reach.is_some()),
        "{}",
        with.kernel.reason
    );
    assert!(m.lost.is_empty(), "{:?}", m.lost);
    assert_eq!(
        neusoga_pipeline::metrics::far_boundary(
            obs.mask.view(),
            with.model_mask.view(),
            2.0 + std::f64::consts::SQRT_2
        ),
        None
    );
    // a floor above the radius the spike needs: the losses are reported
    let floor = Pipeline::new(PipelineOptions {
        min_radius: 2.5,
        ..Default::default()
    })
    .run(&obs)
    .unwrap();
    let lost = floor.metrics.unwrap().lost;
    assert!(
        lost.iter().any(|l| matches!(
            l,
            neusoga_pipeline::pipeline::LostFeature::FarBoundary {
                on_observation: true,
                ..
            }
        ) && l.to_string().contains("on the observation's boundary")),
        "{lost:?}"
    );
}

/// A given radius that loses the topology is reduced by the Betti check like a derived one,
/// and the report's reason says both.
#[test]
fn a_given_radius_too_large_is_reduced_and_the_reason_says_so() {
    // a ring: a disc of radius 20 with a hole of radius 6
    let mask = ndarray::Array2::from_shape_fn((64, 64), |(r, c)| {
        let (y, x) = (r as f64 - 31.5, c as f64 - 31.5);
        let d2 = x * x + y * y;
        d2 < 400.0 && d2 > 36.0
    });
    let obs = Observation::from_mask(mask, "ring");
    let a = Pipeline::new(PipelineOptions {
        radius: Some(40.0),
        ..Default::default()
    })
    .run(&obs)
    .unwrap();
    let k = &a.kernel;
    assert!(k.radius < 40.0 && k.tried.len() > 1, "{k:?}");
    let reason = k.reason.to_string();
    assert!(
        reason.starts_with("given: R = 40;")
            && reason.contains("tried")
            && reason.contains("chose R"),
        "{reason}"
    );
    assert_eq!(a.metrics.unwrap().betti_model, a.topology.betti);
}

/// Every hole of the model mask gets its curve F = 0, however small: the tracing grid contains
/// the pixel centres. One-pixel holes that the model keeps used to slip between the nodes of a
/// grid of R/2 px, and the Hausdorff distance then measured the gap to the next curve.
#[test]
fn one_pixel_holes_kept_by_the_model_have_their_curves() {
    let holes = [(20, 20), (20, 41), (31, 30), (43, 22), (44, 45)];
    let mask = ndarray::Array2::from_shape_fn((64, 64), |(r, c)| {
        (8..56).contains(&r) && (8..56).contains(&c) && !holes.contains(&(r, c))
    });
    let obs = Observation::from_mask(mask, "pinholes");
    for radius in [0.6, 0.75, 0.9, 1.1] {
        let a = Pipeline::new(PipelineOptions {
            radius: Some(radius),
            betti_check: false,
            ..Default::default()
        })
        .run(&obs)
        .unwrap();
        let kept: Vec<_> = holes
            .iter()
            .filter(|&&(r, c)| !a.model_mask[[r, c]])
            .collect();
        for &&(r, c) in &kept {
            let centre = nalgebra::Point2::new(c as f64 + 0.5, r as f64 + 0.5);
            let around = a
                .boundary
                .iter()
                .any(|ring| ring.len() >= 3 && ring.iter().all(|p| (p - centre).norm() < 1.0));
            assert!(around, "R {radius}: no curve around the hole at {centre}");
        }
        let h = a.metrics.unwrap().distance.unwrap().hausdorff;
        eprintln!(
            "R {radius}: {} of 5 holes kept, Hausdorff {h:.3}",
            kept.len()
        );
        assert!(h < 1.5, "R {radius}: Hausdorff {h}");
    }
}

/// The report's filled holes agree with the model's own raster: a hole is reported filled
/// exactly when no hole of `{G ≥ 1/2}` overlaps it, so with the Betti numbers kept none is,
/// and every filled one is missing from the model's b1. Discs with holes of radius 1–6 px
/// (some shrink to a few pixels at the larger bounds), and the paper preset.
#[test]
fn filled_holes_agree_with_the_model_raster() {
    use neusoga_pipeline::pipeline::LostFeature;
    use neusoga_pipeline::Preset;
    let mask = ndarray::Array2::from_shape_fn((120, 200), |(r, c)| {
        let (y, x) = (r as f64 - 59.5, c as f64 - 99.5);
        let inside = (x / 90.0).powi(2) + (y / 50.0).powi(2) < 1.0;
        let hole = (0..6).any(|k| {
            let (hx, hy) = (-70.0 + 28.0 * k as f64, 0.0);
            let rad = 1.0 + k as f64;
            (x - hx).powi(2) + (y - hy).powi(2) < rad * rad
        });
        inside && !hole
    });
    let obs = Observation::from_mask(mask, "holes");
    let mut options: Vec<PipelineOptions> = [1.0, 2.0, 4.0, 8.0]
        .into_iter()
        .map(|e| PipelineOptions::default().with_max_error(e))
        .collect();
    options.push(PipelineOptions::default().with_preset(Preset::Paper));
    options.push(PipelineOptions {
        betti_check: false,
        ..PipelineOptions::default().with_max_error(8.0)
    });
    let mut some_filled = false;
    for o in options {
        let a = Pipeline::new(o.clone()).run(&obs).unwrap();
        let m = a.metrics.unwrap();
        let filled = m
            .lost
            .iter()
            .filter(|l| matches!(l, LostFeature::FilledHole { .. }))
            .count();
        some_filled |= filled > 0;
        let (b_obs, b_model) = (m.betti_observation, m.betti_model);
        if b_obs == b_model {
            assert_eq!(filled, 0, "{o:?}: {:?}", m.lost);
        }
        assert!(
            b_model.b1 + filled >= b_obs.b1 && filled <= b_obs.b1,
            "{o:?}: b1 {} -> {}, {filled} filled",
            b_obs.b1,
            b_model.b1
        );
    }
    // without the check at E = 8 the small holes fill, and are reported
    assert!(some_filled);
}
