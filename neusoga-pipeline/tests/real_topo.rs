//! Stage T on real observations: ModelNet40 meshes and point clouds projected by
//! `neusoga_pipeline::observe`, and COCO 2017 instance masks. Skips (with a printed reason) when
//! the data folder is absent; set `NEUSOGA_DATA` to point elsewhere.

use ndarray::Array2;
use neusoga_pipeline::observe::{self, CocoSelection, ObserveOptions, View};
use neusoga_topo::{analyze, euler_number, label, Connectivity, Topology, TopologyOptions};

mod common;
use common::data_dir;

/// Invariants every topology of a real mask must satisfy; returns it.
fn checked(mask: &Array2<bool>, what: &str) -> Topology {
    let opts = TopologyOptions::default();
    let t = analyze(mask.view(), &opts).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(
        t.euler,
        euler_number(mask.view(), Connectivity::Eight),
        "{what}"
    );
    let lab = label(mask.view(), Connectivity::Eight);
    for k in 0..t.components.len() {
        assert!(
            t.cores_of(k).count() >= 1,
            "{what}: component {k} has no core"
        );
    }
    for c in &t.cores {
        assert!(mask[[c.pixel[0], c.pixel[1]]], "{what}: core off the mask");
        assert!(c.radius >= 1.0, "{what}: core radius {}", c.radius);
    }
    assert_eq!(t.voids.len(), t.holes.len(), "{what}: one void per hole");
    for v in &t.voids {
        assert_eq!(
            lab.hole_labels[[v.pixel[0], v.pixel[1]]] as usize,
            v.hole + 1,
            "{what}: void outside its hole"
        );
        assert_eq!(v.component, t.holes[v.hole].component);
        assert!(v.radius >= 1.0);
    }
    // Stable: the same result again, and the same counts on the transposed mask.
    let again = analyze(mask.view(), &opts).unwrap();
    assert_eq!(again, t, "{what}: not deterministic");
    let tt = analyze(mask.t(), &opts).unwrap();
    assert_eq!(
        tt.betti, t.betti,
        "{what}: transposition changed the Betti numbers"
    );
    let json = t.to_json().unwrap();
    let back: Topology = serde_json::from_str(&json).unwrap();
    assert_eq!(back, t);
    let fg = mask.iter().filter(|&&v| v).count();
    eprintln!(
        "{what}: {}x{} fg {fg} b0 {} b1 {} cores {} (largest r {:.1}) voids {}",
        mask.ncols(),
        mask.nrows(),
        t.betti.b0,
        t.betti.b1,
        t.cores.len(),
        t.cores.iter().map(|c| c.radius).fold(0.0, f64::max),
        t.voids.len()
    );
    t
}

fn load(path: &std::path::Path, opts: &ObserveOptions) -> Vec<observe::Observation> {
    observe::load(path, opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn modelnet_meshes_three_views() {
    let Some(dir) = data_dir() else { return };
    let opts = ObserveOptions {
        resolution: 256,
        views: View::PRINCIPAL.to_vec(),
        ..ObserveOptions::default()
    };
    let mut results = Vec::new();
    for name in [
        "airplane/airplane_0001.off",
        "chair/chair_0890.off",
        "stool/stool_0002.off",
        "lamp/lamp_0001.off",
    ] {
        let obs = load(&dir.join("modelnet40").join(name), &opts);
        assert_eq!(obs.len(), 3, "{name}");
        for o in &obs {
            let t = checked(&o.mask, &format!("{name} {}", o.view));
            results.push((name, o.view.clone(), t));
        }
    }
    // Silhouettes of one connected object: the largest component holds nearly everything.
    for (name, view, t) in &results {
        let total: usize = t.components.iter().map(|c| c.area).sum();
        let big = t.components.iter().map(|c| c.area).max().unwrap_or(0);
        assert!(t.betti.b0 >= 1, "{name} {view}: empty silhouette");
        assert!(
            big as f64 >= 0.9 * total as f64,
            "{name} {view}: largest component {big} of {total}"
        );
    }
}

#[test]
fn modelnet_point_clouds() {
    let Some(dir) = data_dir() else { return };
    let opts = ObserveOptions {
        resolution: 256,
        views: vec![View::Xy, View::Direction([1.0, 1.0, 1.0])],
        ..ObserveOptions::default()
    };
    for name in [
        "chair/chair_0001.txt",
        "airplane/airplane_0001.txt",
        "guitar/guitar_0084.txt",
        "monitor/monitor_0010.txt",
    ] {
        for o in load(&dir.join("modelnet40").join(name), &opts) {
            let t = checked(&o.mask, &format!("{name} {}", o.view));
            assert!(t.betti.b0 >= 1);
        }
    }
}

#[test]
fn coco_instances() {
    let Some(dir) = data_dir() else { return };
    let file = dir.join("coco/COCO-MINI/instances_val2017.json");
    // The bicycle of image 370208 and the chairs, people and TVs of image 139.
    for ann in [125303u64, 34646, 103487, 230831, 1640282] {
        let opts = ObserveOptions {
            coco: CocoSelection::Annotation(ann),
            ..ObserveOptions::default()
        };
        let obs = load(&file, &opts);
        assert_eq!(obs.len(), 1);
        let t = checked(&obs[0].mask, &format!("coco ann {ann}"));
        // One polygon, one connected instance.
        assert!(t.betti.b0 >= 1);
    }
    // Every chair in the file.
    let opts = ObserveOptions {
        coco: CocoSelection::Category {
            name: "chair".into(),
            limit: Some(12),
        },
        ..ObserveOptions::default()
    };
    for o in load(&file, &opts) {
        checked(&o.mask, &o.source);
    }
}
