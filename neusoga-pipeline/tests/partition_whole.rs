//! With a segmenter of several parts, the model keeps what the one-part model keeps: on real
//! observations, the part decomposition's composed model has the identity path's Betti numbers
//! and fits the observation within 0.002 IoU and 0.5 px Hausdorff of it (issue: topology with
//! many parts; better is allowed: a partition that cannot keep the one-part polygons falls
//! back to its own, which may pass where they did not). Needs `../shared/data` (skips with a message without it).

use neusoga_pipeline::observe::{self, CocoSelection, Instances, ObserveOptions, View};
use neusoga_pipeline::{Abstraction, Pipeline, PipelineOptions};

mod common;
use common::data_dir;

fn compare(name: &str, one: &Abstraction, many: &Abstraction) {
    let (a, b) = (
        one.metrics.as_ref().unwrap(),
        many.metrics.as_ref().unwrap(),
    );
    // kept wherever the one-part model keeps them
    if a.betti_model == a.betti_observation {
        assert_eq!(
            b.betti_model,
            b.betti_observation,
            "{name}: the {} parts lose the Betti numbers that one part keeps",
            many.part_rings.len()
        );
    }
    assert!(
        b.iou >= a.iou - 0.002,
        "{name}: IoU {} with {} parts vs {} with one",
        b.iou,
        many.part_rings.len(),
        a.iou
    );
    let h = |m: &neusoga_pipeline::pipeline::Metrics| m.distance.map_or(0.0, |d| d.hausdorff);
    assert!(
        h(b) <= h(a) + 0.5,
        "{name}: Hausdorff {} with {} parts vs {} with one",
        h(b),
        many.part_rings.len(),
        h(a)
    );
}

#[test]
fn the_part_decomposition_keeps_what_one_part_keeps_on_real_views() {
    let Some(dir) = data_dir() else { return };
    let options = PipelineOptions::default();
    let mut one = Pipeline::new(options.clone());
    let mut many =
        Pipeline::new(options).with_segmenter(Box::new(neusoga_percept::PartSegmenter::default()));
    let mut several = 0;
    // ModelNet40: every file, two views at 256²
    let mut files: Vec<_> = std::fs::read_dir(dir.join("modelnet40"))
        .unwrap()
        .flatten()
        .flat_map(|c| std::fs::read_dir(c.path()).unwrap().flatten())
        .map(|e| e.path())
        .collect();
    files.sort();
    let opts = ObserveOptions {
        resolution: 256,
        views: vec![View::Xy, View::Xz],
        ..ObserveOptions::default()
    };
    let mut observations = Vec::new();
    for f in &files {
        observations.extend(observe::load(f, &opts).unwrap());
    }
    // COCO-MINI: the union of the instances of the first twelve images
    let ann = dir.join("coco/COCO-MINI/instances_val2017.json");
    let coco = observe::CocoFile::open(&ann).unwrap();
    let mut ids: Vec<u64> = coco.images.iter().map(|i| i.id).collect();
    ids.sort_unstable();
    for id in ids.into_iter().take(12) {
        let opts = ObserveOptions {
            coco: CocoSelection::Image {
                image_id: id,
                category: None,
                instances: Instances::All,
            },
            ..ObserveOptions::default()
        };
        if let Ok(o) = observe::load(&ann, &opts) {
            observations.extend(o);
        }
    }
    for o in &observations {
        let name = format!("{} {}", o.source, o.view);
        let a = one.run(o).unwrap();
        let b = many.run(o).unwrap();
        several += usize::from(b.part_rings.len() > 1);
        compare(&name, &a, &b);
    }
    eprintln!(
        "{} observations, {several} with several parts",
        observations.len()
    );
    assert!(
        several * 2 >= observations.len(),
        "{several} of {}",
        observations.len()
    );
}
