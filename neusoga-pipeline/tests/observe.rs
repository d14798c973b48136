//! Observation layer: parsers on hand-made good files, projection, rasterisation, RLE.

use std::path::PathBuf;

use nalgebra::{Point2, Point3};
use ndarray::Array2;
use neusoga_pipeline::observe::{
    self, close_mask, decode_rle, encode_rle, project_mesh, project_points_with_radii,
    rasterize_polygons, rasterize_triangles, rle_from_string, rle_to_string, Fit, Frame, Mesh,
    ObserveOptions, View,
};
use proptest::prelude::*;

fn write(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn area(m: &Array2<bool>) -> usize {
    m.iter().filter(|&&v| v).count()
}

fn unit_cube() -> Mesh {
    let mut m = Mesh::default();
    for i in 0..8 {
        m.vertices.push(Point3::new(
            (i & 1) as f64,
            ((i >> 1) & 1) as f64,
            ((i >> 2) & 1) as f64,
        ));
    }
    // Six quads, fan-triangulated.
    for q in [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ] {
        m.push_polygon(&q);
    }
    m
}

#[test]
fn frames_invert_exactly() {
    let f = Frame {
        pixel_to_world: [0.25, 0.0, -3.0, 0.0, -0.25, 7.5],
    };
    let inv = f.invert().unwrap();
    for p in [
        Point2::new(0.0, 0.0),
        Point2::new(511.0, 3.0),
        Point2::new(-2.5, 1e3),
    ] {
        assert_eq!(
            inv.apply(f.apply(p)),
            p,
            "power-of-two scales invert exactly"
        );
    }
    assert_eq!(f.then(&inv), Frame::identity());
    let g = Frame {
        pixel_to_world: [0.3, 0.1, 2.0, -0.2, 0.7, -1.0],
    };
    let q = Point2::new(12.3, -4.5);
    assert!((g.invert().unwrap().apply(g.apply(q)) - q).norm() < 1e-12);
    assert!(Frame {
        pixel_to_world: [1.0, 2.0, 0.0, 2.0, 4.0, 0.0]
    }
    .invert()
    .is_none());
}

#[test]
fn view_bases_are_right_handed_and_consistent() {
    for v in View::parse("all;1,1,1;0,0,1;-1,2,0.5;0,0,-3").unwrap() {
        let [u, vv, w] = v.basis().unwrap();
        assert!((u.norm() - 1.0).abs() < 1e-12 && (vv.norm() - 1.0).abs() < 1e-12);
        assert!(u.dot(&vv).abs() < 1e-12 && u.dot(&w).abs() < 1e-12);
        assert!((u.cross(&vv) - w).norm() < 1e-12, "{v}");
    }
    assert_eq!(
        View::Direction([0.0, 0.0, 2.0]).basis().unwrap(),
        View::Xy.basis().unwrap()
    );
    assert_eq!(
        View::Direction([1.0, 0.0, 0.0]).basis().unwrap(),
        View::Yz.basis().unwrap()
    );
    assert_eq!(
        View::Direction([0.0, -1.0, 0.0]).basis().unwrap(),
        View::Xz.basis().unwrap()
    );
    assert_eq!(View::parse("XY").unwrap(), vec![View::Xy]);
    assert_eq!(View::Direction([1.0, 1.0, 1.0]).name(), "d1,1,1");
}

#[test]
fn unit_cube_views_give_squares_and_a_hexagon() {
    let cube = unit_cube();
    let opts = ObserveOptions {
        resolution: 400,
        ..Default::default()
    };
    for view in View::parse("xy;xz;yz;1,1,1").unwrap() {
        let o = project_mesh(&cube, &view, &opts, "cube").unwrap();
        let det = o.frame.determinant().abs();
        let world_area = area(&o.mask) as f64 * det;
        let expected = if matches!(view, View::Direction(_)) {
            3f64.sqrt()
        } else {
            1.0
        };
        assert!(
            (world_area - expected).abs() / expected < 0.01,
            "{view}: area {world_area}, expected {expected}"
        );
        assert!(o.frame.flips_orientation());
        let (h, w) = o.mask.dim();
        let rows: Vec<usize> = (0..h)
            .filter(|&r| o.mask.row(r).iter().any(|&v| v))
            .collect();
        let cols: Vec<usize> = (0..w)
            .filter(|&c| o.mask.column(c).iter().any(|&v| v))
            .collect();
        let bbox = rows.len() * cols.len();
        if expected == 1.0 {
            // A square fills its bounding box and spans 90 % of the canvas.
            assert_eq!(area(&o.mask), bbox, "{view}");
            assert_eq!(rows.len(), 360);
            assert_eq!(cols.len(), 360);
        } else {
            // A regular hexagon fills 3/4 of its bounding box.
            let fill = area(&o.mask) as f64 / bbox as f64;
            assert!((fill - 0.75).abs() < 0.01, "hexagon fill {fill}");
            assert!(o.mask[(h / 2, w / 2)]);
        }
        // Vertices land where the frame says: world = (p·u, p·v).
        let [u, v, _] = view.basis().unwrap();
        let inv = o.frame.invert().unwrap();
        for p in &cube.vertices {
            let world = Point2::new(p.coords.dot(&u), p.coords.dot(&v));
            let px = inv.apply(world);
            assert!(
                px.x > 19.9 && px.x < 380.1 && px.y > 19.9 && px.y < 380.1,
                "{px}"
            );
        }
    }
}

/// Finite coordinates near either end of the `f64` range project like ordinary ones: the
/// normalisation neither overflows (1e300² is infinite) nor underflows (1e-300² is 0).
#[test]
fn extreme_coordinates_project_like_ordinary_ones() {
    let cube = unit_cube();
    let opts = ObserveOptions {
        resolution: 64,
        ..Default::default()
    };
    let view = View::parse("1,1,1").unwrap().remove(0);
    let reference = project_mesh(&cube, &view, &opts, "cube").unwrap().mask;
    for s in [1e300, -1e300, 1e-300, 5e-324] {
        let mut scaled = cube.clone();
        for v in &mut scaled.vertices {
            v.coords *= s;
        }
        let o = project_mesh(&scaled, &view, &opts, "scaled").unwrap();
        let differ = o
            .mask
            .iter()
            .zip(&reference)
            .filter(|(a, b)| a != b)
            .count();
        assert!(differ <= 2 * 64, "scale {s}: {differ} pixels differ");
    }
}

#[test]
fn unit_sphere_fit_uses_the_same_scale_in_every_view() {
    let cube = unit_cube();
    let opts = ObserveOptions {
        resolution: 200,
        fit: Fit::UnitSphere,
        margin: 0.0,
        ..Default::default()
    };
    let dets: Vec<f64> = View::parse("all;1,1,1")
        .unwrap()
        .iter()
        .map(|v| {
            project_mesh(&cube, v, &opts, "cube")
                .unwrap()
                .frame
                .determinant()
        })
        .collect();
    for d in &dets {
        assert!((d - dets[0]).abs() < 1e-15);
    }
    // The unit ball spans the canvas: a pixel is (2 · √3/2 / 200) world units wide.
    assert!((dets[0].abs().sqrt() - 3f64.sqrt() / 200.0).abs() < 1e-12);
}

fn brute_triangle(t: &[Point2<f64>; 3], h: usize, w: usize) -> Array2<bool> {
    Array2::from_shape_fn((h, w), |(r, c)| {
        let p = Point2::new(c as f64 + 0.5, r as f64 + 0.5);
        let d = |a: Point2<f64>, b: Point2<f64>| (b - a).perp(&(p - a));
        let (d0, d1, d2) = (d(t[0], t[1]), d(t[1], t[2]), d(t[2], t[0]));
        let area = (t[1] - t[0]).perp(&(t[2] - t[0]));
        area != 0.0
            && ((d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0))
    })
}

fn min_edge_distance(t: &[Point2<f64>; 3], p: Point2<f64>) -> f64 {
    (0..3)
        .map(|i| {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            let e = b - a;
            let s = ((p - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
            (a + e * s - p).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn triangles_match_brute_force(coords in prop::array::uniform6(-5.0f64..37.0)) {
        let t = [
            Point2::new(coords[0], coords[1]),
            Point2::new(coords[2], coords[3]),
            Point2::new(coords[4], coords[5]),
        ];
        let fast = rasterize_triangles(&[t], 32, 30);
        let slow = brute_triangle(&t, 30, 32);
        for ((r, c), &v) in fast.indexed_iter() {
            if v != slow[(r, c)] {
                let d = min_edge_distance(&t, Point2::new(c as f64 + 0.5, r as f64 + 0.5));
                prop_assert!(d < 1e-7, "pixel ({}, {}) differs, {} from an edge", r, c, d);
            }
        }
    }

    #[test]
    fn polygons_match_the_coco_walk(pts in prop::collection::vec((-3.0f64..45.0, -3.0f64..34.0), 3..12)) {
        let poly: Vec<f64> = pts.iter().flat_map(|&(x, y)| [x, y]).collect();
        let fast = rasterize_polygons(std::slice::from_ref(&poly), 30, 40);
        prop_assert_eq!(fast, coco_walk(&poly, 30, 40));
    }

    #[test]
    fn polygons_differ_from_the_centre_rule_only_at_the_edges(pts in prop::collection::vec((0.0f64..40.0, 0.0f64..30.0), 3..12)) {
        let poly: Vec<f64> = pts.iter().flat_map(|&(x, y)| [x, y]).collect();
        let fast = rasterize_polygons(std::slice::from_ref(&poly), 30, 40);
        let n = pts.len();
        for ((r, c), &v) in fast.indexed_iter() {
            let (px, py) = (c as f64 + 0.5, r as f64 + 0.5);
            let mut inside = false;
            let mut near = f64::INFINITY;
            for i in 0..n {
                let (xi, yi) = pts[i];
                let (xj, yj) = pts[(i + n - 1) % n];
                if (yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi {
                    inside = !inside;
                }
                let e = (xj - xi, yj - yi);
                let l2 = e.0 * e.0 + e.1 * e.1;
                let s = if l2 > 0.0 { (((px - xi) * e.0 + (py - yi) * e.1) / l2).clamp(0.0, 1.0) } else { 0.0 };
                near = near.min(((xi + e.0 * s - px).powi(2) + (yi + e.1 * s - py).powi(2)).sqrt());
            }
            // the COCO rule tests the centres against a boundary quantised to 1/5 px
            if v != inside {
                prop_assert!(near < 0.5, "pixel ({}, {}) differs, {} from an edge", r, c, near);
            }
        }
    }

    #[test]
    fn rle_round_trips(bits in prop::collection::vec(prop::bool::weighted(0.3), 1..400), h in 1usize..20) {
        let w = bits.len().div_ceil(h);
        let mask = Array2::from_shape_fn((h, w), |(r, c)| bits.get(c * h + r).copied().unwrap_or(false));
        let counts = encode_rle(mask.view());
        prop_assert_eq!(counts.iter().sum::<u64>(), (h * w) as u64);
        prop_assert_eq!(&decode_rle(&counts, h, w).unwrap(), &mask);
        let s = rle_to_string(&counts);
        prop_assert!(s.bytes().all(|b| (48..112).contains(&b)));
        prop_assert_eq!(rle_from_string(&s).unwrap(), counts);
    }

    #[test]
    fn closing_is_extensive(bits in prop::collection::vec(prop::bool::weighted(0.2), 144), r in 0.5f64..4.0) {
        let m = Array2::from_shape_vec((12, 12), bits).unwrap();
        let c = close_mask(m.view(), r);
        for (a, b) in m.iter().zip(&c) {
            prop_assert!(!a || *b);
        }
    }
}

#[test]
fn hand_encoded_rle() {
    // Column-major: a 3x4 mask whose counts are 3 zeros, 2 ones, 7 zeros.
    let m = decode_rle(&[3, 2, 7], 3, 4).unwrap();
    let set: Vec<(usize, usize)> = m
        .indexed_iter()
        .filter(|(_, &v)| v)
        .map(|(i, _)| i)
        .collect();
    assert_eq!(set, vec![(0, 1), (1, 1)]);
    assert_eq!(encode_rle(m.view()), vec![3, 2, 7]);
    // A mask starting with ones has a leading zero run.
    let full = Array2::from_elem((2, 2), true);
    assert_eq!(encode_rle(full.view()), vec![0, 4]);
    // Compressed string, encoded by hand: 3 -> '3', 2 -> '2', 40 -> 8|0x20 then 1 -> 'X1',
    // and the fourth count is stored relative to the second (5 - 2 = 3 -> '3').
    assert_eq!(rle_to_string(&[3, 2, 40]), "32X1");
    assert_eq!(rle_from_string("32X1").unwrap(), vec![3, 2, 40]);
    assert_eq!(rle_to_string(&[3, 2, 40, 5]), "32X13");
    assert_eq!(rle_from_string("32X13").unwrap(), vec![3, 2, 40, 5]);
    // A negative difference: 1 after 9 is stored as -8 = 0b11000 (sign bit set) -> 24 + 48.
    assert_eq!(
        rle_to_string(&[0, 9, 4, 1]),
        "0941".replace('1', &((24u8 + 48) as char).to_string())
    );
    assert_eq!(
        rle_from_string(&rle_to_string(&[0, 9, 4, 1])).unwrap(),
        vec![0, 9, 4, 1]
    );
}

#[test]
fn good_off_with_modelnet_quirks() {
    let dir = tempfile::tempdir().unwrap();
    // Header glued to the counts, CRLF, comments, a quad, a duplicated vertex.
    let body = b"OFF5 2 0\r\n# a comment\r\n0 0 0\r\n1 0 0  \r\n1 1 0\r\n0 1 0 # trailing\r\n0 0 0\r\n\r\n4 0 1 2 3\r\n3 4 1 2\r\n";
    let p = write(&dir, "q.off", body);
    let m = observe::load_mesh(&p).unwrap();
    assert_eq!(m.vertices.len(), 5);
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [4, 1, 2]]);
    let o = observe::load(
        &p,
        &ObserveOptions {
            resolution: 100,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(area(&o[0].mask), 90 * 90);
    // Header and counts on separate lines, COFF with colours.
    let p = write(
        &dir,
        "c.off",
        b"COFF\n3 1 3\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2 9 9 9\n",
    );
    assert_eq!(observe::load_mesh(&p).unwrap().triangles.len(), 1);
}

#[test]
fn good_obj() {
    let dir = tempfile::tempdir().unwrap();
    let body = b"# cube side\nmtllib x.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\nvt 0 0\nvn 0 0 1\ng side\nf 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -1//1\nf 1/1 3/1 4/1\n";
    let p = write(&dir, "s.obj", body);
    let m = observe::load_mesh(&p).unwrap();
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]);
}

#[test]
fn good_point_clouds() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "a.txt", b"0,0,0,0,0,1\r\n1, 0, 0, 0, 0, 1\n0,1,0\n\n");
    assert_eq!(observe::load_points(&p).unwrap().len(), 3);
    let p = write(
        &dir,
        "a.xyz",
        b"# x y z r g b\n0 0 0 1 2 3\n1\t0 0\n  0 1 0\n",
    );
    let pts = observe::load_points(&p).unwrap();
    assert_eq!(pts[1], Point3::new(1.0, 0.0, 0.0));
}

fn ply_header(format: &str, xyz: &str, faces: bool, n: usize) -> Vec<u8> {
    let mut h = format!(
        "ply\nformat {format} 1.0\ncomment made by hand\nelement vertex {n}\nproperty {xyz} x\nproperty uchar red\nproperty {xyz} y\nproperty {xyz} z\n"
    );
    if faces {
        h.push_str("element face 1\nproperty list uchar int vertex_indices\n");
    }
    h.push_str("element extra 1\nproperty float w\nend_header\n");
    h.into_bytes()
}

#[test]
fn good_ply_ascii_and_binary() {
    let dir = tempfile::tempdir().unwrap();
    let square = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    // ASCII with a face.
    let mut a = ply_header("ascii", "float", true, 4);
    for v in square {
        a.extend_from_slice(format!("{} 7 {} {}\n", v[0], v[1], v[2]).as_bytes());
    }
    a.extend_from_slice(b"4 0 1 2 3\n1.5\n");
    let p = write(&dir, "a.ply", &a);
    let m = observe::load_mesh(&p).unwrap();
    assert_eq!((m.vertices.len(), m.triangles.len()), (4, 2));
    // Binary little- and big-endian, doubles and shorts, with and without faces.
    for (fmt, le) in [("binary_little_endian", true), ("binary_big_endian", false)] {
        for ty in ["double", "short", "float", "int", "uchar"] {
            let mut b = ply_header(fmt, ty, true, 4);
            for v in square {
                for (k, c) in [v[0], f64::NAN, v[1], v[2]].into_iter().enumerate() {
                    if k == 1 {
                        b.push(7);
                        continue;
                    }
                    let bytes: Vec<u8> = match (ty, le) {
                        ("double", true) => c.to_le_bytes().to_vec(),
                        ("double", false) => c.to_be_bytes().to_vec(),
                        ("float", true) => (c as f32).to_le_bytes().to_vec(),
                        ("float", false) => (c as f32).to_be_bytes().to_vec(),
                        ("int", true) => (c as i32).to_le_bytes().to_vec(),
                        ("int", false) => (c as i32).to_be_bytes().to_vec(),
                        ("short", true) => (c as i16).to_le_bytes().to_vec(),
                        ("short", false) => (c as i16).to_be_bytes().to_vec(),
                        _ => vec![c as u8],
                    };
                    b.extend_from_slice(&bytes);
                }
            }
            b.push(4);
            for i in 0..4i32 {
                b.extend_from_slice(&if le { i.to_le_bytes() } else { i.to_be_bytes() });
            }
            b.extend_from_slice(&1.5f32.to_le_bytes());
            let p = write(&dir, &format!("{fmt}-{ty}.ply"), &b);
            let m = observe::load_mesh(&p).unwrap_or_else(|e| panic!("{e}"));
            let got: Vec<[f64; 3]> = m.vertices.iter().map(|v| [v.x, v.y, v.z]).collect();
            assert_eq!(got, square.to_vec(), "{fmt} {ty}");
            assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
            let o = observe::load(
                &p,
                &ObserveOptions {
                    resolution: 50,
                    ..Default::default()
                },
            )
            .unwrap();
            // The square spans [2.5, 47.5]: centres 2.5 .. 47.5 are inside (closed triangles).
            assert_eq!(area(&o[0].mask), 46 * 46);
        }
    }
}

#[test]
fn mask_images_threshold_alpha_and_invert() {
    let dir = tempfile::tempdir().unwrap();
    let gray = image::GrayImage::from_fn(20, 10, |x, _| image::Luma([(x * 13) as u8]));
    let p = dir.path().join("g.png");
    gray.save(&p).unwrap();
    let o = observe::load(&p, &Default::default()).unwrap();
    // x * 13 > 127 for x >= 10.
    assert_eq!(area(&o[0].mask), 10 * 10);
    assert!(o[0].mask[(0, 10)] && !o[0].mask[(0, 9)]);
    assert_eq!(o[0].frame, Frame::identity());
    let inv = observe::load(
        &p,
        &ObserveOptions {
            invert: true,
            threshold: 200,
            ..Default::default()
        },
    )
    .unwrap();
    // x * 13 > 200 for x >= 16; inverted: 16 columns.
    assert_eq!(area(&inv[0].mask), 16 * 10);
    // Alpha: opaque pixels are the object even where they are black.
    let rgba = image::RgbaImage::from_fn(8, 8, |x, y| {
        image::Rgba([0, 0, 0, if x < 3 && y < 2 { 255 } else { 0 }])
    });
    let p = dir.path().join("a.png");
    rgba.save(&p).unwrap();
    assert_eq!(
        area(&observe::load(&p, &Default::default()).unwrap()[0].mask),
        6
    );
    // Uniformly opaque alpha falls back to luma.
    let opaque = image::RgbaImage::from_fn(8, 8, |x, _| {
        image::Rgba([if x < 2 { 255 } else { 0 }, 255, 255, 255])
    });
    let p = dir.path().join("o.png");
    opaque.save(&p).unwrap();
    // Luma of (255,255,255) is 255 and of (0,255,255) ~ 200: both > 127.
    assert_eq!(
        area(&observe::load(&p, &Default::default()).unwrap()[0].mask),
        64
    );
    // An RGB image attached to a mask.
    let rgb = image::RgbImage::from_pixel(20, 10, image::Rgb([1, 2, 3]));
    let rp = dir.path().join("photo.png");
    rgb.save(&rp).unwrap();
    let mp = dir.path().join("g.png");
    let o = observe::load(
        &mp,
        &ObserveOptions {
            image: Some(rp.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(o[0].image.as_ref().unwrap().get_pixel(3, 3).0, [1, 2, 3]);
    let small = dir.path().join("a.png");
    assert!(observe::load(
        &small,
        &ObserveOptions {
            image: Some(rp),
            ..Default::default()
        }
    )
    .is_err());
}

/// Points on the surface of a unit sphere (Fibonacci lattice).
fn sphere_points(n: usize) -> Vec<Point3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let t = golden * i as f64;
            Point3::new(r * t.cos(), r * t.sin(), z)
        })
        .collect()
}

#[test]
fn sampled_sphere_becomes_a_solid_disc() {
    let pts = sphere_points(4000);
    let opts = ObserveOptions {
        resolution: 256,
        ..Default::default()
    };
    let (o, radii) = project_points_with_radii(&pts, &View::Xy, &opts, "sphere").unwrap();
    assert!(
        radii.spacing > 1.0 && radii.closing >= radii.spacing * 0.99,
        "{radii:?}"
    );
    let inv = o.frame;
    let mut wrong = 0;
    let mut inside = 0;
    for ((r, c), &v) in o.mask.indexed_iter() {
        let w = inv.apply(Point2::new(c as f64 + 0.5, r as f64 + 0.5));
        let rr = w.coords.norm();
        let truth = rr < 1.0;
        inside += usize::from(truth);
        // Allow the outermost ring of pixels to differ.
        if v != truth && (rr - 1.0).abs() > 2.5 * inv.determinant().abs().sqrt() {
            wrong += 1;
        }
    }
    // A handful of pixels along the rim may differ by a little more.
    assert!(wrong * 2000 < inside, "{wrong} pixels wrong of {inside}");
}

/// A cloud scaled towards either end of the `f64` range is splatted like the unscaled one: the
/// point spacing is found in a rescaled frame (squared distances of 1e160 overflow, of 1e-200
/// underflow), so three separate spheres stay three solid discs.
#[test]
fn extreme_cloud_scales_keep_the_spacing() {
    let mut pts = Vec::new();
    for (k, offset) in [-3.0, 0.0, 3.0].into_iter().enumerate() {
        pts.extend(
            sphere_points(1500 + 100 * k)
                .into_iter()
                .map(|p| Point3::new(p.x + offset, p.y, p.z)),
        );
    }
    let opts = ObserveOptions {
        resolution: 256,
        ..Default::default()
    };
    let (reference, radii) = project_points_with_radii(&pts, &View::Xy, &opts, "one").unwrap();
    assert_eq!(components(&reference.mask), 3);
    for s in [1e160, 1e-200, 1e307, -1e-300] {
        let scaled: Vec<Point3<f64>> = pts.iter().map(|p| p * s).collect();
        let (o, r) = project_points_with_radii(&scaled, &View::Xy, &opts, "scaled").unwrap();
        assert!(
            (r.spacing - radii.spacing).abs() < 1e-6 * radii.spacing,
            "scale {s}: spacing {} px, unscaled {} px",
            r.spacing,
            radii.spacing
        );
        let differ = o
            .mask
            .iter()
            .zip(&reference.mask)
            .filter(|(a, b)| a != b)
            .count();
        assert!(differ <= 2 * 256, "scale {s}: {differ} pixels differ");
        assert_eq!(components(&o.mask), 3, "scale {s}");
    }
    // Coordinates whose distances from the centre exceed f64::MAX are refused by name.
    let far = [
        Point3::new(-1.7e308, -1.7e308, 0.0),
        Point3::new(1.7e308, 1.7e308, 1.0),
    ];
    let message = project_points_with_radii(&far, &View::Xy, &opts, "far")
        .unwrap_err()
        .to_string();
    assert!(message.contains("spread too far"), "{message}");
}

/// 8-connected components of a mask, by flood fill.
fn components(mask: &Array2<bool>) -> usize {
    let (h, w) = mask.dim();
    let mut seen = Array2::from_elem((h, w), false);
    let mut count = 0;
    for start in (0..h).flat_map(|r| (0..w).map(move |c| (r, c))) {
        if !mask[start] || seen[start] {
            continue;
        }
        count += 1;
        seen[start] = true;
        let mut stack = vec![start];
        while let Some((r, c)) = stack.pop() {
            for (dr, dc) in (-1isize..=1).flat_map(|a| (-1isize..=1).map(move |b| (a, b))) {
                let (rr, cc) = (r as isize + dr, c as isize + dc);
                if rr < 0 || cc < 0 || rr >= h as isize || cc >= w as isize {
                    continue;
                }
                let q = (rr as usize, cc as usize);
                if mask[q] && !seen[q] {
                    seen[q] = true;
                    stack.push(q);
                }
            }
        }
    }
    count
}

#[test]
fn closing_keeps_real_gaps_open() {
    // Two parallel sampled plates 0.3 apart (like the slats of a chair back), seen edge-on from
    // the front: the gap between them must stay open.
    let mut pts = Vec::new();
    for i in 0..60 {
        for j in 0..30 {
            let (x, z) = (i as f64 / 59.0, j as f64 / 29.0);
            pts.push(Point3::new(x, 0.0, z));
            pts.push(Point3::new(x, 0.0, z + 1.3));
        }
    }
    // Viewed along y: plates are two filled rectangles with a 0.3-high gap.
    let opts = ObserveOptions {
        resolution: 256,
        ..Default::default()
    };
    let o = &observe::project_points(&pts, &View::Xz, &opts, "plates").unwrap();
    let (h, w) = o.mask.dim();
    let inv = o.frame.invert().unwrap();
    let gap = inv.apply(Point2::new(0.5, 1.15));
    let solid = inv.apply(Point2::new(0.5, 0.5));
    assert!(!o.mask[(gap.y as usize, gap.x as usize)], "gap closed");
    assert!(
        o.mask[(solid.y as usize, solid.x as usize)],
        "plate not solid"
    );
    assert!(gap.y > 0.0 && (gap.y as usize) < h && (gap.x as usize) < w);
}

/// The COCO API's polygon rule transcribed step by step (every upsampled point of every edge
/// walked, as `rleFrPoly` does): the reference the direct crossings must equal.
fn coco_walk(xy: &[f64], h: usize, w: usize) -> Array2<bool> {
    let k = xy.len() / 2;
    let up = |v: f64| (5.0 * v + 0.5) as i64;
    let x: Vec<i64> = (0..=k).map(|j| up(xy[2 * (j % k)])).collect();
    let y: Vec<i64> = (0..=k).map(|j| up(xy[2 * (j % k) + 1])).collect();
    let (mut u, mut v) = (Vec::new(), Vec::new());
    for j in 0..k {
        let (mut xs, mut xe, mut ys, mut ye) = (x[j], x[j + 1], y[j], y[j + 1]);
        let (dx, dy) = ((xe - xs).abs(), (ys - ye).abs());
        let flip = (dx >= dy && xs > xe) || (dx < dy && ys > ye);
        if flip {
            std::mem::swap(&mut xs, &mut xe);
            std::mem::swap(&mut ys, &mut ye);
        }
        if dx >= dy {
            let s = (ye - ys) as f64 / dx as f64;
            for d in 0..=dx {
                let t = if flip { dx - d } else { d };
                u.push(t + xs);
                v.push((ys as f64 + s * t as f64 + 0.5) as i64);
            }
        } else {
            let s = (xe - xs) as f64 / dy as f64;
            for d in 0..=dy {
                let t = if flip { dy - d } else { d };
                v.push(t + ys);
                u.push((xs as f64 + s * t as f64 + 0.5) as i64);
            }
        }
    }
    let mut a: Vec<u64> = Vec::new();
    for j in 1..u.len() {
        if u[j] == u[j - 1] {
            continue;
        }
        let xd = (u[j].min(u[j - 1]) as f64 + 0.5) / 5.0 - 0.5;
        if xd.floor() != xd || xd < 0.0 || xd > (w - 1) as f64 {
            continue;
        }
        let yd = ((v[j].min(v[j - 1]) as f64 + 0.5) / 5.0 - 0.5)
            .clamp(0.0, h as f64)
            .ceil();
        a.push(xd as u64 * h as u64 + yd as u64);
    }
    a.sort_unstable();
    let mut mask = Array2::from_elem((h, w), false);
    let (mut on, mut from) = (false, 0u64);
    for t in a.into_iter().chain(std::iter::once((h * w) as u64)) {
        for i in from..t.min((h * w) as u64) {
            if on {
                mask[[(i % h as u64) as usize, (i / h as u64) as usize]] = true;
            }
        }
        on = !on;
        from = t;
    }
    mask
}

/// Masks from polygons equal pycocotools' (`frPyObjects` + `merge` + `decode`, as
/// `COCO.annToMask`) on the cases `scripts/pycocotools-polygons.py` generated with it.
#[test]
fn polygons_equal_pycocotools() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/pycocotools_polygons.json");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    let cases = v["cases"].as_array().unwrap();
    assert!(cases.len() >= 60);
    for (i, c) in cases.iter().enumerate() {
        let (h, w) = (
            c["height"].as_u64().unwrap() as usize,
            c["width"].as_u64().unwrap() as usize,
        );
        let polys: Vec<Vec<f64>> = serde_json::from_value(c["polygons"].clone()).unwrap();
        let expected: Vec<u64> = serde_json::from_value(c["counts"].clone()).unwrap();
        let mask = rasterize_polygons(&polys, h, w);
        assert_eq!(
            decode_rle(&expected, h, w).unwrap(),
            mask,
            "case {i}: {polys:?} on {h}x{w}"
        );
    }
}
