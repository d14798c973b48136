//! Stage G of the mask runs concurrently with stages E, T and the segmentation, and the first
//! synthesis of the Betti check is rendered right after it (checked beside the segmentation),
//! when the segmenter keeps the mask: the result must be the one the sequential order gives,
//! and a segmenter that claims to keep the mask but does not must still be honoured.

use neusoga_percept::{IdentitySegmenter, Part, PerceptError, Scene, Segmentation, Segmenter};
use neusoga_pipeline::pipeline::RadiusOrigin;
use neusoga_pipeline::{demo, Pipeline, PipelineOptions};

/// The identity, without the claim (so the pipeline runs the stages in order).
struct Sequential;

impl Segmenter for Sequential {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        IdentitySegmenter.segment(scene)
    }
    fn name(&self) -> &str {
        "identity"
    }
}

/// Claims to keep the mask, returns its left half.
struct LeftHalf;

impl Segmenter for LeftHalf {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        let mut mask = scene.mask.to_owned();
        let cols = mask.ncols();
        mask.columns_mut()
            .into_iter()
            .skip(cols / 2)
            .for_each(|mut c| c.fill(false));
        let part = Part {
            mask,
            prompts: Vec::new(),
            score: 1.0,
            backend: "left-half".into(),
        };
        Ok(Segmentation::new(vec![part], "left-half", scene.mask))
    }
    fn name(&self) -> &str {
        "left-half"
    }
    fn keeps_mask(&self) -> bool {
        true
    }
}

#[test]
fn early_geometry_equals_the_sequential_one() {
    assert!(IdentitySegmenter.keeps_mask());
    assert!(!Sequential.keeps_mask());
    // R₀ chosen both ways: by the error budget and by a smaller core
    let mut reasons = Vec::new();
    let mut observations = demo::demo_observations(192).unwrap();
    // a disc with a one-pixel hole: R₀ loses the hole, so the Betti check goes on from the
    // synthesis that ran beside the segmentation (five radii)
    let mut holed = observations[0].clone();
    holed.mask = ndarray::Array2::from_shape_fn((96, 96), |(r, c)| {
        let (x, y) = (c as f64 - 47.5, r as f64 - 47.5);
        x * x + y * y < 900.0 && (r, c) != (47, 47)
    });
    holed.source = "disc with a one-pixel hole".into();
    observations.push(holed);
    let mut longest_search = 0;
    for o in &observations {
        let early = Pipeline::new(PipelineOptions::default()).run(o).unwrap();
        let seq = Pipeline::new(PipelineOptions::default())
            .with_segmenter(Box::new(Sequential))
            .run(o)
            .unwrap();
        assert_eq!(early.part_rings, seq.part_rings, "{}", o.source);
        assert_eq!(early.model_mask, seq.model_mask, "{}", o.source);
        assert_eq!(early.kernel, seq.kernel, "{}", o.source);
        assert_eq!(early.model.to_json(), seq.model.to_json(), "{}", o.source);
        reasons.push(early.kernel.reason.clone());
        longest_search = longest_search.max(early.kernel.tried.len());
        assert!(early.timings.total > 0.0 && early.timings.geometry > 0.0);
        // the splines handed out (taken from the field of the chosen synthesis) are the model's
        let from_model = early.model.splines().unwrap();
        assert_eq!(early.splines.len(), from_model.len());
        for (a, b) in early.splines.iter().zip(&from_model) {
            assert_eq!(a.edges(), b.edges());
            assert_eq!(a.rings(), b.rings());
        }
    }
    assert!(
        reasons
            .iter()
            .any(|r| matches!(r.origin, RadiusOrigin::ErrorBudget { .. })),
        "{reasons:?}"
    );
    assert!(
        reasons
            .iter()
            .any(|r| matches!(r.origin, RadiusOrigin::FeatureSize { .. })),
        "{reasons:?}"
    );
    assert!(longest_search > 2, "{longest_search}");
}

/// A thick square with a 3 × 3 px blob on a one-pixel neck: the blob's core (radius 2 px) sets
/// R₀ below the error budget's 2.17 px, while the mask is thick enough for the first synthesis
/// to be rendered at the error budget's radius when stage G ends before the cores are known.
/// That rendering must be discarded. Repeated on two threads: which stage ends first varies.
#[test]
fn a_first_synthesis_rendered_at_another_radius_is_discarded() {
    let mask = ndarray::Array2::from_shape_fn((160, 160), |(r, c)| {
        let square = (40..100).contains(&r) && (40..100).contains(&c);
        let neck = (100..103).contains(&r) && c == 70;
        let blob = (103..106).contains(&r) && (69..72).contains(&c);
        square || neck || blob
    });
    let o = neusoga_pipeline::observe::Observation::from_mask(mask, "square, neck and blob");
    let seq = Pipeline::new(PipelineOptions::default())
        .with_segmenter(Box::new(Sequential))
        .run(&o)
        .unwrap();
    assert_eq!(seq.kernel.initial_radius, 2.0, "{}", seq.kernel.reason);
    assert!(seq.kernel.radius_from_error.unwrap() > 2.1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    for _ in 0..20 {
        let early = pool.install(|| Pipeline::new(PipelineOptions::default()).run(&o).unwrap());
        assert_eq!(early.kernel, seq.kernel);
        assert_eq!(early.model_mask, seq.model_mask);
        assert_eq!(early.model.to_json(), seq.model.to_json());
    }
}

#[test]
fn a_false_claim_is_caught() {
    let o = &demo::demo_observations(192).unwrap()[0];
    // the parts as the segmenter gives them (the default would complete them to a partition)
    let options = PipelineOptions {
        overlap: neusoga_pipeline::Overlap::SmoothUnion,
        ..PipelineOptions::default()
    };
    let a = Pipeline::new(options)
        .with_segmenter(Box::new(LeftHalf))
        .run(o)
        .unwrap();
    let cols = o.mask.ncols() as f64;
    // every control point of the model lies in the left half (plus the smoothing margin)
    let max_x = a
        .part_rings
        .iter()
        .flatten()
        .flatten()
        .map(|p| p.x)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(max_x <= cols / 2.0 + 2.0, "max x {max_x} of {cols}");
}

/// The overlapping stages run inside a caller's own rayon pools too (one thread: every task runs
/// on the caller's worker; two threads), with the same result as outside.
#[test]
fn runs_inside_a_callers_pool() {
    let o = &demo::demo_observations(128).unwrap()[0];
    let outside = Pipeline::new(PipelineOptions::default()).run(o).unwrap();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let inside = pool.install(|| Pipeline::new(PipelineOptions::default()).run(o).unwrap());
        assert_eq!(inside.model.to_json(), outside.model.to_json(), "{threads}");
        assert_eq!(inside.model_mask, outside.model_mask, "{threads}");
    }
}

/// Called from outside rayon's pool, a run moves onto one of its workers (so that no hand-over
/// between the stages waits for a sleeping thread); a pipeline is `Send`, so it can also be
/// moved to another thread and run there, with the same result.
#[test]
fn runs_on_a_pool_worker_and_moves_between_threads() {
    use std::sync::{Arc, Mutex};
    /// The identity, recording the rayon worker index of the thread it runs on.
    struct WhereAmI(Arc<Mutex<Vec<Option<usize>>>>);
    impl Segmenter for WhereAmI {
        fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
            self.0.lock().unwrap().push(rayon::current_thread_index());
            IdentitySegmenter.segment(scene)
        }
        fn name(&self) -> &str {
            "where-am-i"
        }
    }
    let o = demo::demo_observations(128).unwrap()[0].clone();
    let seen = Arc::new(Mutex::new(Vec::new()));
    let mut p = Pipeline::new(PipelineOptions::default())
        .with_segmenter(Box::new(WhereAmI(Arc::clone(&seen))));
    assert_eq!(
        rayon::current_thread_index(),
        None,
        "the test thread is no worker"
    );
    let here = p.run(&o).unwrap();
    let there = std::thread::spawn(move || p.run(&o).unwrap())
        .join()
        .unwrap();
    assert_eq!(here.model.to_json(), there.model.to_json());
    assert_eq!(here.model_mask, there.model_mask);
    let seen = seen.lock().unwrap();
    assert_eq!(seen.len(), 2);
    assert!(seen.iter().all(Option::is_some), "{seen:?}");
}
