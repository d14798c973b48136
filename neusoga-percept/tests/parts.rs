//! Identity, part decomposition and fallback tests (no model needed).

mod common;

use common::{brute_edt, disc, iou, or, rect};
use ndarray::Array2;
use neusoga_percept::{
    is_partition, Fallback, IdentitySegmenter, PartOptions, PartSegmenter, PerceptError, Prompt,
    Scene, Segmenter, SegmenterExt,
};
use proptest::prelude::*;

fn parts_of(mask: &Array2<bool>, prompts: &[Prompt]) -> neusoga_percept::Segmentation {
    let edt = brute_edt(mask);
    let scene = Scene::new(mask.view())
        .with_prompts(prompts, &[])
        .with_distance(edt.view());
    PartSegmenter::default().segment(&scene).expect("segment")
}

#[test]
fn identity_returns_the_mask_bit_for_bit() {
    let mask = or(&disc(40, 50, 20.0, 20.0, 12.0), &rect(40, 50, 5, 9, 30, 48));
    let prompts = [Prompt::new(20.0, 20.0, 12.0), Prompt::new(40.0, 7.0, 2.0)];
    let scene = Scene::new(mask.view()).with_prompts(&prompts, &[]);
    let seg = IdentitySegmenter.segment(&scene).unwrap();
    assert_eq!(seg.parts.len(), 1);
    assert_eq!(seg.parts[0].mask, mask);
    assert_eq!(seg.parts[0].prompts, vec![0, 1]);
    assert_eq!(seg.backend, "identity");
    assert!(seg.partition);
    let empty = Array2::from_elem((4, 4), false);
    assert!(IdentitySegmenter
        .segment(&Scene::new(empty.view()))
        .unwrap()
        .parts
        .is_empty());
}

#[test]
fn a_disc_is_one_part_however_many_prompts() {
    let mask = disc(80, 80, 40.0, 40.0, 30.0);
    for prompts in [
        vec![Prompt::new(40.0, 40.0, 30.0)],
        vec![
            Prompt::new(40.0, 40.0, 30.0),
            Prompt::new(30.0, 45.0, 20.0),
            Prompt::new(52.0, 33.0, 18.0),
        ],
    ] {
        let seg = parts_of(&mask, &prompts);
        assert_eq!(seg.parts.len(), 1, "prompts {prompts:?}");
        assert_eq!(seg.parts[0].mask, mask);
        assert_eq!(seg.parts[0].prompts, (0..prompts.len()).collect::<Vec<_>>());
        assert!(seg.partition);
    }
}

fn dumbbell() -> Array2<bool> {
    // Two discs of radius 16 joined by a bridge 3 px thick.
    let a = disc(60, 120, 25.0, 30.0, 16.0);
    let b = disc(60, 120, 95.0, 30.0, 16.0);
    or(&or(&a, &b), &rect(60, 120, 29, 32, 25, 95))
}

#[test]
fn two_discs_joined_by_a_thin_bridge_are_two_parts() {
    let mask = dumbbell();
    let prompts = [Prompt::new(25.0, 30.0, 16.0), Prompt::new(95.0, 30.0, 16.0)];
    let seg = parts_of(&mask, &prompts);
    assert!(seg.partition);
    assert_eq!(seg.parts.len(), 2);
    assert_eq!(seg.parts[0].prompts, vec![0]);
    assert_eq!(seg.parts[1].prompts, vec![1]);
    assert!(seg.parts[0].mask[[30, 25]] && seg.parts[1].mask[[30, 95]]);
    // Each part holds its disc.
    let a = disc(60, 120, 25.0, 30.0, 16.0);
    assert_eq!(
        iou(&or(&seg.parts[0].mask, &a), &seg.parts[0].mask),
        1.0,
        "part 0 holds disc 0"
    );
    // ... and the border falls on the bridge, between the discs.
    assert!(seg.parts[0]
        .mask
        .indexed_iter()
        .all(|((_, c), &b)| !b || c < 80));
    assert!(seg.parts[1]
        .mask
        .indexed_iter()
        .all(|((_, c), &b)| !b || c >= 40));
    // A thin bridge is a clear neck.
    assert!(
        seg.parts.iter().all(|p| p.score > 0.5),
        "{:?}",
        seg.parts.iter().map(|p| p.score).collect::<Vec<_>>()
    );
    // With neck_fraction 0 every touching pair merges.
    let edt = brute_edt(&mask);
    let scene = Scene::new(mask.view())
        .with_prompts(&prompts, &[])
        .with_distance(edt.view());
    let one = PartSegmenter::new(PartOptions {
        neck_fraction: 0.0,
        ..Default::default()
    })
    .segment(&scene)
    .unwrap();
    assert_eq!(one.parts.len(), 1);
    assert_eq!(one.parts[0].mask, mask);
}

#[test]
fn a_chair_splits_into_seat_back_and_legs() {
    let (h, w) = (120, 100);
    let back = rect(h, w, 5, 60, 15, 27); // 12 px thick, vertical
    let seat = rect(h, w, 50, 70, 15, 85); // 20 px thick
    let leg1 = rect(h, w, 70, 115, 18, 24); // 6 px thick
    let leg2 = rect(h, w, 70, 115, 76, 82);
    let mask = or(&or(&back, &seat), &or(&leg1, &leg2));
    let prompts = [
        Prompt::new(50.0, 60.0, 10.0), // seat
        Prompt::new(21.0, 25.0, 6.0),  // back
        Prompt::new(21.0, 100.0, 3.0), // leg 1
        Prompt::new(79.0, 100.0, 3.0), // leg 2
    ];
    let seg = parts_of(&mask, &prompts);
    assert!(seg.partition);
    assert_eq!(
        seg.parts.len(),
        4,
        "{:?}",
        seg.parts
            .iter()
            .map(|p| (p.prompts.clone(), p.area()))
            .collect::<Vec<_>>()
    );
    for (k, p) in seg.parts.iter().enumerate() {
        assert_eq!(p.prompts, vec![k]);
    }
    assert!(seg.parts[2].mask[[110, 20]] && seg.parts[3].mask[[110, 79]]);
    assert!(seg.parts[1].mask[[10, 20]]);
    assert!(seg.parts[0].mask[[60, 70]]);
}

#[test]
fn unprompted_components_become_parts_without_prompts() {
    let mask = or(
        &disc(40, 80, 20.0, 20.0, 10.0),
        &disc(40, 80, 60.0, 20.0, 10.0),
    );
    let seg = parts_of(&mask, &[Prompt::new(60.0, 20.0, 10.0)]);
    assert!(seg.partition);
    assert_eq!(seg.parts.len(), 2);
    assert_eq!(seg.parts[0].prompts, vec![0]);
    assert!(seg.parts[1].prompts.is_empty());
    assert!(seg.parts[0].mask[[20, 60]] && seg.parts[1].mask[[20, 20]]);
    // No prompt at all: one part per component.
    assert_eq!(parts_of(&mask, &[]).parts.len(), 2);
}

#[test]
fn a_prompt_just_outside_snaps_into_the_mask() {
    let mask = disc(40, 40, 20.0, 20.0, 10.0);
    // Centre at pixel (row 20, col 30.7) lies outside the disc's rightmost column.
    let seg = parts_of(&mask, &[Prompt::new(31.2, 20.5, 3.0)]);
    assert_eq!(seg.parts.len(), 1);
    assert_eq!(seg.parts[0].prompts, vec![0]);
    // A prompt with no inside pixel within its radius answers nothing.
    let seg = parts_of(&mask, &[Prompt::new(2.0, 2.0, 1.0)]);
    assert_eq!(seg.parts.len(), 1);
    assert!(seg.parts[0].prompts.is_empty());
}

#[test]
fn distance_errors_are_typed() {
    let mask = disc(20, 20, 10.0, 10.0, 6.0);
    let scene = Scene::new(mask.view());
    match PartSegmenter::default().segment(&scene) {
        Err(PerceptError::MissingDistance { backend }) => assert_eq!(backend, "parts"),
        other => panic!("expected MissingDistance, got {other:?}"),
    }
    let wrong = Array2::<f32>::zeros((20, 21));
    let scene = Scene::new(mask.view()).with_distance(wrong.view());
    assert!(matches!(
        PartSegmenter::default().segment(&scene),
        Err(PerceptError::DistanceShape {
            rows: 20,
            cols: 20,
            found_rows: 20,
            found_cols: 21
        })
    ));
    // every kind of bad value is caught, at its pixel; −0.0 is a valid distance
    for v in [
        f32::NAN,
        -f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        -1.0,
        -f32::MIN_POSITIVE,
        -1e-45,
    ] {
        let mut bad = brute_edt(&mask);
        bad[[3, 4]] = v;
        let scene = Scene::new(mask.view()).with_distance(bad.view());
        assert!(
            matches!(
                PartSegmenter::default().segment(&scene),
                Err(PerceptError::InvalidDistance { row: 3, col: 4, .. })
            ),
            "{v}"
        );
    }
    let mut ok = brute_edt(&mask);
    ok[[0, 0]] = -0.0;
    ok[[0, 1]] = f32::MAX;
    let scene = Scene::new(mask.view()).with_distance(ok.view());
    assert!(IdentitySegmenter.segment(&scene).is_ok());
    let edt = brute_edt(&mask);
    let scene = Scene::new(mask.view()).with_distance(edt.view());
    assert!(matches!(
        PartSegmenter::new(PartOptions {
            neck_fraction: 1.5,
            ..Default::default()
        })
        .segment(&scene),
        Err(PerceptError::InvalidOption { .. })
    ));
}

#[test]
fn scene_validation_reports_the_offending_values() {
    let mask = disc(20, 30, 10.0, 10.0, 6.0);
    let p = [Prompt::new(31.0, 5.0, 1.0)];
    let e = IdentitySegmenter
        .segment(&Scene::new(mask.view()).with_prompts(&p, &[]))
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("positive prompt 0") && msg.contains("31") && msg.contains("30×20"),
        "{msg}"
    );
    let n = [Prompt::new(1.0, f64::NAN, 1.0)];
    assert!(matches!(
        IdentitySegmenter.segment(&Scene::new(mask.view()).with_prompts(&[], &n)),
        Err(PerceptError::InvalidPrompt {
            kind: "negative",
            index: 0,
            ..
        })
    ));
    let img = image::RgbImage::new(20, 30);
    assert!(matches!(
        IdentitySegmenter.segment(&Scene::new(mask.view()).with_image(&img)),
        Err(PerceptError::ImageShape {
            image_width: 20,
            image_height: 30,
            mask_width: 30,
            mask_height: 20
        })
    ));
    let empty = Array2::from_elem((0, 5), false);
    assert!(matches!(
        IdentitySegmenter.segment(&Scene::new(empty.view())),
        Err(PerceptError::EmptyMask { rows: 0, cols: 5 })
    ));
}

#[test]
fn fallback_engages_on_error_and_on_no_part() {
    let mask = dumbbell();
    let prompts = [Prompt::new(25.0, 30.0, 16.0)];
    let scene = Scene::new(mask.view()).with_prompts(&prompts, &[]);
    // The part segmenter has no distance here: error, so identity answers.
    let mut chain = PartSegmenter::default().or_else(IdentitySegmenter);
    assert_eq!(chain.name(), "parts or identity");
    let seg = chain.segment(&scene).unwrap();
    assert!(chain.engaged());
    assert!(matches!(
        chain.last_error(),
        Some(PerceptError::MissingDistance { .. })
    ));
    assert_eq!(seg.backend, "identity");
    assert_eq!(seg.parts[0].mask, mask);
    // With the distance, the first one answers.
    let edt = brute_edt(&mask);
    let scene = scene.with_distance(edt.view());
    let seg = chain.segment(&scene).unwrap();
    assert!(!chain.engaged() && chain.last_error().is_none());
    assert_eq!(seg.backend, "parts");
    // No part (empty mask) → fallback; an unavailable segmenter → fallback.
    let empty = Array2::from_elem((5, 5), false);
    let mut c2 = Fallback::new(IdentitySegmenter, PartSegmenter::default());
    let e = c2.segment(&Scene::new(empty.view())).unwrap_err();
    assert!(c2.engaged());
    assert!(matches!(e, PerceptError::MissingDistance { .. }), "{e}");
    let unavailable: Result<IdentitySegmenter, PerceptError> = Err(PerceptError::MissingDistance {
        backend: "x".into(),
    });
    let mut c3 = Fallback::new(unavailable, IdentitySegmenter);
    assert_eq!(c3.segment(&scene).unwrap().backend, "identity");
    // Both failing: both errors named.
    let mut c4 = PartSegmenter::default().or_else(PartSegmenter::default());
    let e = c4.segment(&Scene::new(mask.view())).unwrap_err();
    assert!(matches!(e, PerceptError::FallbackFailed { .. }), "{e}");
}

#[test]
fn labels_number_the_parts() {
    let mask = dumbbell();
    let prompts = [Prompt::new(25.0, 30.0, 16.0), Prompt::new(95.0, 30.0, 16.0)];
    let seg = parts_of(&mask, &prompts);
    let labels = seg.labels(60, 120);
    assert_eq!(labels[[30, 25]], 1);
    assert_eq!(labels[[30, 95]], 2);
    assert_eq!(labels[[0, 0]], 0);
    assert_eq!(
        labels.iter().filter(|&&l| l > 0).count(),
        common::count(&mask)
    );
}

fn blob_mask() -> impl Strategy<Value = Array2<bool>> {
    (
        8usize..40,
        8usize..40,
        prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, 1.0f64..9.0), 1..5),
    )
        .prop_map(|(h, w, discs)| {
            let mut m = Array2::from_elem((h, w), false);
            for (x, y, r) in discs {
                m = or(&m, &disc(h, w, x * w as f64, y * h as f64, r));
            }
            m
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn parts_partition_the_mask_deterministically(
        mask in blob_mask(),
        seeds in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..6.0), 0..6),
        frac in 0.0f64..=1.0,
        merge in any::<bool>(),
    ) {
        let (h, w) = mask.dim();
        let prompts: Vec<Prompt> = seeds.iter().map(|&(x, y, r)| Prompt::new(x * w as f64, y * h as f64, r)).collect();
        let edt = brute_edt(&mask);
        let scene = Scene::new(mask.view()).with_prompts(&prompts, &[]).with_distance(edt.view());
        let mut seg = PartSegmenter::new(PartOptions { neck_fraction: frac, merge });
        let a = seg.segment(&scene).unwrap();
        prop_assert!(a.partition);
        prop_assert!(is_partition(&a.parts, mask.view()));
        prop_assert!(a.parts.iter().all(|p| p.area() > 0 && (0.0..=1.0).contains(&p.score)));
        // Every prompt is answered at most once.
        let mut seen: Vec<usize> = a.parts.iter().flat_map(|p| p.prompts.clone()).collect();
        seen.sort_unstable();
        let n = seen.len();
        seen.dedup();
        prop_assert_eq!(seen.len(), n);
        let b = seg.segment(&scene).unwrap();
        prop_assert_eq!(a, b);
    }

    #[test]
    fn identity_is_bit_exact(mask in blob_mask()) {
        let seg = IdentitySegmenter.segment(&Scene::new(mask.view())).unwrap();
        if mask.iter().any(|&b| b) {
            prop_assert_eq!(&seg.parts[0].mask, &mask);
        } else {
            prop_assert!(seg.parts.is_empty());
        }
    }
}

/// Only segmenters that always return the scene's mask say they keep it; compositions keep it
/// only when every member does.
#[test]
fn keeps_mask_through_compositions() {
    assert!(IdentitySegmenter.keeps_mask());
    assert!(!PartSegmenter::default().keeps_mask());
    let boxed: Box<dyn Segmenter> = Box::new(IdentitySegmenter);
    assert!(boxed.keeps_mask());
    assert!(IdentitySegmenter.or_else(IdentitySegmenter).keeps_mask());
    assert!(!IdentitySegmenter
        .or_else(PartSegmenter::default())
        .keeps_mask());
    assert!(!PartSegmenter::default()
        .or_else(IdentitySegmenter)
        .keeps_mask());
    let ok: Result<IdentitySegmenter, PerceptError> = Ok(IdentitySegmenter);
    assert!(ok.keeps_mask());
    let unavailable: Result<IdentitySegmenter, PerceptError> = Err(PerceptError::MissingDistance {
        backend: "x".into(),
    });
    assert!(!unavailable.keeps_mask());
}
