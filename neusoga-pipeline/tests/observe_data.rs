//! The observation layer against the real files in ../shared/data (ModelNet40, COCO-MINI).
//! Skips with a printed reason when the folder is absent.

use std::path::PathBuf;

use ndarray::Array2;
use neusoga_pipeline::observe::{
    self, CocoFile, CocoSegmentation, CocoSelection, Instances, ObserveOptions, View,
};

mod common;
use common::data_dir;

fn area(m: &Array2<bool>) -> usize {
    m.iter().filter(|&&v| v).count()
}

fn iou(a: &Array2<bool>, b: &Array2<bool>) -> f64 {
    let inter = a.iter().zip(b).filter(|(x, y)| **x && **y).count();
    let union = a.iter().zip(b).filter(|(x, y)| **x || **y).count();
    inter as f64 / union.max(1) as f64
}

fn modelnet_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for class in std::fs::read_dir(dir.join("modelnet40")).unwrap() {
        for f in std::fs::read_dir(class.unwrap().path()).unwrap() {
            out.push(f.unwrap().path());
        }
    }
    out.sort();
    out
}

#[test]
fn every_modelnet_file_loads() {
    let Some(dir) = data_dir() else { return };
    let files = modelnet_files(&dir);
    assert_eq!(files.len(), 13, "{files:?}");
    let opts = ObserveOptions {
        resolution: 256,
        views: View::parse("all").unwrap(),
        ..Default::default()
    };
    for f in &files {
        let obs = observe::load(f, &opts).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(obs.len(), 3);
        let largest = obs.iter().map(|o| area(&o.mask)).max().unwrap();
        assert!(
            largest > 256 * 256 / 20,
            "{}: largest view {largest} px",
            f.display()
        );
        for o in &obs {
            assert_eq!(o.mask.dim(), (256, 256));
            let a = area(&o.mask);
            // Some objects are flat (plant_0012 is a line from above), so only require
            // something, and never the whole canvas.
            assert!(
                a > 100 && a < 256 * 256 * 3 / 4,
                "{}: {} area {a}",
                f.display(),
                o.view
            );
            // The margin stays background.
            assert!(o.mask.row(0).iter().all(|v| !v) && o.mask.column(255).iter().all(|v| !v));
            assert!(o.frame.invert().is_some());
            assert!(o.input_points > 0);
        }
        if f.extension().unwrap() == "txt" {
            assert_eq!(obs[0].input_points, 10_000, "{}", f.display());
        }
    }
}

#[test]
fn airplane_mesh_and_cloud_agree() {
    let Some(dir) = data_dir() else { return };
    let off = dir.join("modelnet40/airplane/airplane_0001.off");
    let txt = dir.join("modelnet40/airplane/airplane_0001.txt");
    // cloud (x, y, z) = mesh (x, z, y): cloud xy = mesh xz and cloud xz = mesh xy.
    for (cloud_view, mesh_view) in [(View::Xy, View::Xz), (View::Xz, View::Xy)] {
        let cloud = &observe::load(
            &txt,
            &ObserveOptions {
                views: vec![cloud_view],
                ..Default::default()
            },
        )
        .unwrap()[0];
        let mesh = &observe::load(
            &off,
            &ObserveOptions {
                views: vec![mesh_view],
                ..Default::default()
            },
        )
        .unwrap()[0];
        let j = iou(&cloud.mask, &mesh.mask);
        eprintln!("airplane cloud {cloud_view} vs mesh {mesh_view}: IoU {j:.4}");
        assert!(j >= 0.9, "IoU {j}");
    }
}

#[test]
fn chair_cloud_keeps_real_gaps() {
    // The closing must not fill the space between the legs of a chair seen from the front.
    let Some(dir) = data_dir() else { return };
    let txt = dir.join("modelnet40/chair/chair_0001.txt");
    let o = &observe::load(&txt, &ObserveOptions::default()).unwrap()[0];
    let (h, w) = o.mask.dim();
    // Background components that do not touch the border, or background reaching between the
    // legs from below: count background pixels in the lower half inside the object's bbox.
    let rows: Vec<usize> = (0..h)
        .filter(|&r| o.mask.row(r).iter().any(|&v| v))
        .collect();
    let cols: Vec<usize> = (0..w)
        .filter(|&c| o.mask.column(c).iter().any(|&v| v))
        .collect();
    let (r0, r1) = (rows[0], *rows.last().unwrap());
    let (c0, c1) = (cols[0], *cols.last().unwrap());
    let lower = (r0 + (r1 - r0) * 3 / 4)..=r1;
    let mut bg = 0;
    let mut tot = 0;
    for r in lower {
        for c in c0..=c1 {
            tot += 1;
            bg += usize::from(!o.mask[(r, c)]);
        }
    }
    eprintln!("chair lower quarter: {bg} of {tot} pixels background");
    assert!(bg * 2 > tot, "legs merged: {bg} of {tot} background");
}

/// The distance from `(px, py)` to the nearest edge of `polys`.
fn edge_distance(polys: &[Vec<f64>], px: f64, py: f64) -> f64 {
    let mut near = f64::INFINITY;
    for p in polys {
        let n = p.len() / 2;
        for i in 0..n {
            let j = (i + 1) % n;
            let (xi, yi, xj, yj) = (p[2 * i], p[2 * i + 1], p[2 * j], p[2 * j + 1]);
            let (ex, ey) = (xj - xi, yj - yi);
            let l2 = ex * ex + ey * ey;
            let s = if l2 > 0.0 {
                (((px - xi) * ex + (py - yi) * ey) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            near = near.min((xi + ex * s - px).hypot(yi + ey * s - py));
        }
    }
    near
}

fn brute_polygon(poly: &[f64], h: usize, w: usize) -> Array2<bool> {
    // Even-odd ray casting at pixel centres, written independently of the scanline rasteriser.
    let n = poly.len() / 2;
    Array2::from_shape_fn((h, w), |(r, c)| {
        let (px, py) = (c as f64 + 0.5, r as f64 + 0.5);
        let mut inside = false;
        for i in 0..n {
            let j = (i + n - 1) % n;
            let (xi, yi, xj, yj) = (poly[2 * i], poly[2 * i + 1], poly[2 * j], poly[2 * j + 1]);
            if (yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi {
                inside = !inside;
            }
        }
        inside
    })
}

#[test]
fn coco_mini_annotations_decode() {
    let Some(dir) = data_dir() else { return };
    let path = dir.join("coco/COCO-MINI/instances_val2017.json");
    let file = CocoFile::open(&path).unwrap();
    assert_eq!(file.annotations.len(), file.annotation_count);
    assert!(file.annotations.len() > 600);
    let mut rle = 0;
    let mut checked_polys = 0;
    for a in &file.annotations {
        let m = file.mask(&path, a).unwrap();
        let img = file.image(a.image_id).unwrap();
        assert_eq!(m.dim(), (img.height, img.width));
        let ours = area(&m) as f64;
        match &a.segmentation {
            CocoSegmentation::Rle { counts, .. } => {
                rle += 1;
                // Independent reference: the set pixels are the odd runs (the file's `area`
                // of crowd regions is not always that sum, so it is only an upper bound here).
                let odd: u64 = counts.iter().skip(1).step_by(2).sum();
                assert_eq!(ours, odd as f64, "annotation {}", a.id);
                assert!(ours <= a.area, "annotation {}", a.id);
                assert_eq!(&observe::encode_rle(m.view()), counts);
                // Compressed form round trip.
                let s = observe::rle_to_string(counts);
                assert_eq!(&observe::rle_from_string(&s).unwrap(), counts);
            }
            CocoSegmentation::Polygons(polys) => {
                // Independent reference: brute-force point-in-polygon per pixel centre. The COCO
                // API's rule (which the decoder follows, `tests/observe.rs` checks it against
                // pycocotools) tests the centres against a boundary quantised to 1/5 px: the
                // two differ only at centres within half a pixel of an edge.
                if checked_polys < 40 {
                    let mut reference = Array2::from_elem(m.dim(), false);
                    for p in polys {
                        let b = brute_polygon(p, img.height, img.width);
                        ndarray::Zip::from(&mut reference)
                            .and(&b)
                            .for_each(|x, &y| *x |= y);
                    }
                    for (((r, c), x), y) in m.indexed_iter().zip(&reference) {
                        if x != y {
                            let d = edge_distance(polys, c as f64 + 0.5, r as f64 + 0.5);
                            assert!(
                                d < 0.5,
                                "annotation {}: pixel ({r}, {c}) {d} px from an edge",
                                a.id
                            );
                        }
                    }
                    checked_polys += 1;
                }
                // The file's area is the reference decoder's polygon area; large objects agree
                // within a few percent (the decoders differ only along the boundary).
                if a.area > 2000.0 {
                    let rel = (ours - a.area).abs() / a.area;
                    assert!(rel < 0.05, "annotation {}: area {ours} vs {}", a.id, a.area);
                }
            }
            CocoSegmentation::CompressedRle { .. } => {}
        }
    }
    assert_eq!(rle, 5);
}

#[test]
fn coco_selection_modes() {
    let Some(dir) = data_dir() else { return };
    let path = dir.join("coco/COCO-MINI/instances_val2017.json");
    let file = CocoFile::open(&path).unwrap();
    let person = file.category_by_name("person").unwrap().id;
    // Image 139 (its photograph is in the data folder).
    let anns: Vec<_> = file
        .annotations
        .iter()
        .filter(|a| a.image_id == 139 && a.category_id == person)
        .collect();
    assert!(!anns.is_empty());
    let sel = |instances| ObserveOptions {
        coco: CocoSelection::Image {
            image_id: 139,
            category: Some("person".into()),
            instances,
        },
        image: Some(dir.join("coco/images/val2017")),
        ..Default::default()
    };
    let all = observe::load(&path, &sel(Instances::All)).unwrap();
    let largest = observe::load(&path, &sel(Instances::Largest)).unwrap();
    assert_eq!((all.len(), largest.len()), (1, 1));
    let img = all[0].image.as_ref().expect("RGB image attached");
    assert_eq!(
        (img.height() as usize, img.width() as usize),
        all[0].mask.dim()
    );
    let masks: Vec<Array2<bool>> = anns.iter().map(|a| file.mask(&path, a).unwrap()).collect();
    let max_area = masks.iter().map(area).max().unwrap();
    assert_eq!(area(&largest[0].mask), max_area);
    let mut union = Array2::from_elem(all[0].mask.dim(), false);
    for m in &masks {
        ndarray::Zip::from(&mut union)
            .and(m)
            .for_each(|x, &y| *x |= y);
    }
    assert_eq!(all[0].mask, union);
    // By annotation id.
    let one = observe::load(
        &path,
        &ObserveOptions {
            coco: CocoSelection::Annotation(anns[0].id),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(one[0].mask, masks[0]);
    assert!(one[0].source.ends_with(&format!("#ann={}", anns[0].id)));
    // Every instance of a category.
    let n_person = file
        .annotations
        .iter()
        .filter(|a| a.category_id == person)
        .count();
    let every = observe::load(
        &path,
        &ObserveOptions {
            coco: CocoSelection::Category {
                name: "person".into(),
                limit: None,
            },
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(every.len(), n_person);
    // The crowd (RLE) annotations load through the same path.
    for a in file.annotations.iter().filter(|a| a.iscrowd) {
        let o = observe::load(
            &path,
            &ObserveOptions {
                coco: CocoSelection::Annotation(a.id),
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(o[0].mask, file.mask(&path, a).unwrap());
        assert_eq!(o[0].view, "coco");
    }
}
