//! Bad input for the observation layer: each case gives a typed, one-line error naming the
//! file, the line/field and what was expected; nothing panics.

use std::path::{Path, PathBuf};

use neusoga_pipeline::observe::{self, CocoSelection, ObserveError, ObserveOptions};

fn write(dir: &tempfile::TempDir, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn load_err(path: &Path, opts: &ObserveOptions) -> ObserveError {
    match observe::load(path, opts) {
        Ok(o) => panic!(
            "{} loaded ({} observations), expected an error",
            path.display(),
            o.len()
        ),
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.contains('\n'), "multi-line message: {msg}");
            assert!(
                msg.contains(&path.file_name().unwrap().to_string_lossy().to_string()),
                "message does not name the file: {msg}"
            );
            e
        }
    }
}

fn coco_opts(sel: CocoSelection) -> ObserveOptions {
    ObserveOptions {
        coco: sel,
        ..Default::default()
    }
}

#[test]
fn empty_files_of_every_format() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "a.txt", "a.xyz", "a.off", "a.obj", "a.ply", "a.png", "a.json",
    ] {
        let p = write(&dir, name, b"");
        let opts = coco_opts(CocoSelection::Annotation(1));
        let e = load_err(&p, &opts);
        assert!(matches!(e, ObserveError::Empty { .. }), "{name}: {e}");
        assert!(e.to_string().contains("empty"), "{e}");
    }
    // Whitespace and comments only.
    let p = write(&dir, "blank.txt", b"\n  \n# nothing\n");
    assert!(matches!(
        load_err(&p, &Default::default()),
        ObserveError::Empty { .. }
    ));
}

fn small_png() -> Vec<u8> {
    let img = image::GrayImage::from_fn(64, 48, |x, y| {
        image::Luma([if (x + y) % 3 == 0 { 255 } else { 0 }])
    });
    let mut buf = std::io::Cursor::new(Vec::new());
    img.write_to(&mut buf, image::ImageFormat::Png).unwrap();
    buf.into_inner()
}

#[test]
fn truncated_image() {
    let dir = tempfile::tempdir().unwrap();
    let png = small_png();
    let p = write(&dir, "cut.png", &png[..png.len() / 2]);
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Image { .. }), "{e}");
}

#[test]
fn corrupt_image() {
    let dir = tempfile::tempdir().unwrap();
    let mut png = small_png();
    // Keep the signature and IHDR, then scribble over the compressed data.
    for b in png.iter_mut().skip(40).take(60) {
        *b ^= 0x5a;
    }
    let p = write(&dir, "bad.png", &png);
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Image { .. }), "{e}");
    // a wrong checksum names the chunk, not the decoder's debug struct
    let mut png = small_png();
    png[29] ^= 0xff; // IHDR's CRC
    let p = write(&dir, "crc.png", &png);
    let e = load_err(&p, &Default::default()).to_string();
    assert!(e.contains("CRC error") && e.contains("IHDR"), "{e}");
    assert!(!e.contains('{') && !e.contains("critical"), "{e}");
    let p = write(&dir, "noise.png", b"this is not an image at all");
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Image { .. }), "{e}");
}

#[test]
fn image_header_claims_enormous_dimensions() {
    let dir = tempfile::tempdir().unwrap();
    // A PGM header for 100000 x 100000 pixels (10 GB) with no body.
    let p = write(&dir, "huge.pgm", b"P5\n100000 100000\n255\n\x00\x00");
    let e = load_err(&p, &Default::default());
    match &e {
        ObserveError::ImageTooLarge { limit, .. } => assert!(limit.contains("16384"), "{e}"),
        other => panic!("expected ImageTooLarge, got {other}"),
    }
    // Within the side limit but over the pixel limit.
    let p = write(&dir, "wide.pgm", b"P5\n16000 16000\n255\n\x00");
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::ImageTooLarge { .. }), "{e}");
    assert!(e.to_string().contains("max_pixels"), "{e}");
    // A small real image with a small configured limit.
    let p = write(&dir, "small.png", &small_png());
    let opts = ObserveOptions {
        max_image_side: 32,
        ..Default::default()
    };
    let e = load_err(&p, &opts);
    assert!(e.to_string().contains("64x48"), "{e}");
}

#[test]
fn off_counts_do_not_match_the_body() {
    let dir = tempfile::tempdir().unwrap();
    // Header says 4 vertices, the body has 3 vertex lines then faces.
    let p = write(
        &dir,
        "short.off",
        b"OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
    );
    let e = load_err(&p, &Default::default());
    // The face line is read as a 4th vertex ("3 0 1 2" has >= 3 numbers) and then the face is
    // missing.
    assert!(matches!(e, ObserveError::Count { .. }), "{e}");
    assert!(e.to_string().contains("expected 1 faces"), "{e}");
    // Too few vertices for the header.
    let p = write(&dir, "few.off", b"OFF\n10 0 0\n0 0 0\n1 0 0\n");
    let e = load_err(&p, &Default::default());
    assert!(e.to_string().contains("expected 10 vertices"), "{e}");
    // More content than the header declares.
    let p = write(
        &dir,
        "long.off",
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n",
    );
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Count { .. }), "{e}");
    assert!(e.to_string().contains("line 7"), "{e}");
    // A face with fewer indices than it says.
    let p = write(
        &dir,
        "face.off",
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n",
    );
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Syntax { line: 6, .. }), "{e}");
    // A header that is not OFF.
    let p = write(&dir, "ply.off", b"PLY\n3 1 0\n");
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Syntax { line: 1, .. }), "{e}");
}

#[test]
fn off_face_index_out_of_range() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        &dir,
        "idx.off",
        b"OFF\r\n3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 3\r\n",
    );
    let e = load_err(&p, &Default::default());
    match e {
        ObserveError::IndexOutOfRange {
            line,
            index,
            vertices,
            ..
        } => assert_eq!((line, index, vertices), (6, 3, 3)),
        other => panic!("{other}"),
    }
    let p = write(
        &dir,
        "neg.off",
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
    );
    assert!(matches!(
        load_err(&p, &Default::default()),
        ObserveError::IndexOutOfRange { .. }
    ));
    let p = write(&dir, "idx.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    assert!(matches!(
        load_err(&p, &Default::default()),
        ObserveError::IndexOutOfRange { line: 4, .. }
    ));
    let p = write(&dir, "rel.obj", b"v 0 0 0\nf -1 -2 -3\n");
    assert!(matches!(
        load_err(&p, &Default::default()),
        ObserveError::IndexOutOfRange { line: 2, .. }
    ));
}

#[test]
fn nan_or_infinite_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[u8], &str); 6] = [
        ("nan.txt", b"0,0,0,0,0,1\n1,NaN,0,0,0,1\n", "line 2"),
        ("inf.xyz", b"0 0 0\n1 1 inf\n", "line 2"),
        ("inf.off", b"OFF\n3 1 0\n0 0 0\n1 0 -inf\n0 1 0\n3 0 1 2\n", "line 4"),
        ("nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2"),
        (
            "nan.ply",
            b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 nan 2\n",
            "line 9",
        ),
        ("big.txt", b"0,0,0\n1e999,0,0\n", "line 2"),
    ];
    for (name, body, loc) in cases {
        let p = write(&dir, name, body);
        let e = load_err(&p, &Default::default());
        assert!(matches!(e, ObserveError::NonFinite { .. }), "{name}: {e}");
        assert!(e.to_string().contains(loc), "{name}: {e}");
    }
    // Binary PLY with an infinite double.
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nend_header\n".to_vec();
    for v in [0.0f64, f64::INFINITY, 1.0] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    let p = write(&dir, "inf.ply", &b);
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::NonFinite { .. }), "{e}");
}

#[test]
fn ply_with_an_unsupported_format() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        &dir,
        "mid.ply",
        b"ply\nformat binary_middle_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
    );
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Unsupported { .. }), "{e}");
    assert!(
        e.to_string().contains("binary_middle_endian") && e.to_string().contains("line 2"),
        "{e}"
    );
    let p = write(
        &dir,
        "type.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n0\n",
    );
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Unsupported { .. }), "{e}");
    let p = write(
        &dir,
        "noz.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
    );
    let e = load_err(&p, &Default::default());
    assert!(e.to_string().contains("`z`"), "{e}");
    let p = write(&dir, "magic.ply", b"plyx\nformat ascii 1.0\nend_header\n");
    assert!(matches!(
        load_err(&p, &Default::default()),
        ObserveError::Syntax { .. }
    ));
}

#[test]
fn ply_with_a_short_binary_body() {
    let dir = tempfile::tempdir().unwrap();
    let mut b = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n".to_vec();
    let header = b.len();
    for v in [0.0f32, 1.0, 2.0, 3.0, 4.0] {
        b.extend_from_slice(&v.to_be_bytes());
    }
    let p = write(&dir, "short.ply", &b);
    let e = load_err(&p, &Default::default());
    match &e {
        ObserveError::Truncated {
            offset,
            expected,
            found,
            ..
        } => assert_eq!((*offset, *expected, *found), (header + 20, 4, 0)),
        other => panic!("{other}"),
    }
    // A face list that claims more items than there are bytes.
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.push(200);
    b.extend_from_slice(&0i32.to_le_bytes());
    let p = write(&dir, "list.ply", &b);
    let e = load_err(&p, &Default::default());
    assert!(
        matches!(e, ObserveError::Truncated { expected: 800, .. }),
        "{e}"
    );
    // ASCII body with fewer lines than declared.
    let p = write(
        &dir,
        "ascii.ply",
        b"ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n",
    );
    let e = load_err(&p, &Default::default());
    assert!(e.to_string().contains("expected 5 `vertex` lines"), "{e}");
}

#[test]
fn coco_json_that_is_not_coco() {
    let dir = tempfile::tempdir().unwrap();
    let opts = coco_opts(CocoSelection::Annotation(1));
    let p = write(
        &dir,
        "other.json",
        br#"{"type": "FeatureCollection", "features": []}"#,
    );
    let e = load_err(&p, &opts);
    assert!(matches!(e, ObserveError::Field { .. }), "{e}");
    assert!(e.to_string().contains("images"), "{e}");
    let p = write(&dir, "array.json", b"[1, 2, 3]");
    let e = load_err(&p, &opts);
    assert!(matches!(e, ObserveError::Json { line: 1, .. }), "{e}");
    let p = write(&dir, "syntax.json", b"{\"images\": [\n{\"id\": 1,,}\n]}");
    let e = load_err(&p, &opts);
    assert!(matches!(e, ObserveError::Json { line: 2, .. }), "{e}");
    let p = write(&dir, "cut.json", b"{\"images\": [{\"id\": 1");
    let e = load_err(&p, &opts);
    assert!(e.to_string().contains("ends early"), "{e}");
    let p = write(
        &dir,
        "ann.json",
        br#"{"images": [{"id": 1, "width": 4, "height": 4}], "annotations": [{"id": "x", "image_id": 1, "category_id": 1}], "categories": []}"#,
    );
    let e = load_err(&p, &opts);
    assert!(e.to_string().contains("annotations[0].id"), "{e}");
    let p = write(
        &dir,
        "seg.json",
        br#"{"images": [{"id": 1, "width": 4, "height": 4}], "annotations": [{"id": 1, "image_id": 1, "category_id": 1, "segmentation": [[1, 2, 3]]}], "categories": []}"#,
    );
    let e = load_err(&p, &opts);
    assert!(
        e.to_string().contains("annotations[0].segmentation[0]")
            && e.to_string().contains("3 number(s)"),
        "{e}"
    );
    // Polygons of one or two points enclose no area: alone they leave the mask empty (which
    // the pipeline rejects), beside a proper polygon they are skipped.
    let p = write(
        &dir,
        "line.json",
        br#"{"images": [{"id": 1, "width": 4, "height": 4}], "annotations": [{"id": 1, "image_id": 1, "category_id": 1, "segmentation": [[1, 1, 3, 1]]}], "categories": []}"#,
    );
    let obs = observe::load(&p, &opts).unwrap();
    assert!(obs[0].mask.iter().all(|&b| !b));
    let p = write(
        &dir,
        "mixed.json",
        br#"{"images": [{"id": 1, "width": 4, "height": 4}], "annotations": [{"id": 1, "image_id": 1, "category_id": 1, "segmentation": [[0, 0, 4, 0, 4, 2, 0, 2], [1, 3], []]}], "categories": []}"#,
    );
    let obs = observe::load(&p, &opts).unwrap();
    assert_eq!(obs.len(), 1);
    assert_eq!(obs[0].mask.iter().filter(|&&b| b).count(), 8);
}

/// Every element of a COCO file names its field on a value of the wrong shape, from a file
/// and from bytes alike; a rejected annotation's segmentation is never read.
#[test]
fn coco_shape_errors_name_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let opts = coco_opts(CocoSelection::Annotation(1));
    let image = r#"{"id": 1, "width": 4, "height": 4}"#;
    let ann = r#"{"id": 1, "image_id": 1, "category_id": 1, "segmentation": [[0, 0, 4, 0, 4, 4]]}"#;
    let cases = [
        (format!(r#"[{image}, {{"id": 2, "width": -4, "height": 4}}]"#), format!("[{ann}]"), "[]".to_string(), "images[1].width", "-4"),
        (format!("[{image}]"), r#"[{"image_id": 1, "category_id": 1}]"#.into(), "[]".into(), "annotations[0].id", "missing field"),
        (format!("[{image}]"), format!("[{ann}]"), r#"[{"id": 1}]"#.into(), "categories[0].name", "missing field"),
        (format!("[{image}]"), r#"[{"id": 1, "image_id": 1, "category_id": 1, "segmentation": {"counts": [1, "a"], "size": [4, 4]}}]"#.into(), "[]".into(), "annotations[0].segmentation.counts[1]", "non-negative"),
        (format!("[{image}]"), r#"[{"id": 1, "image_id": 1, "category_id": 1, "segmentation": {"counts": [16], "size": [4]}}]"#.into(), "[]".into(), "annotations[0].segmentation.size", "length 2"),
        (format!("[{image}]"), r#"[{"id": 1, "image_id": 1, "category_id": 1, "segmentation": [[0, 0, "x", 0, 4, 4]]}]"#.into(), "[]".into(), "annotations[0].segmentation[0][2]", "\"x\""),
        (format!("[{image}]"), format!(r#"[{ann}, {{"id": 2.5, "image_id": 1, "category_id": 1}}]"#), "[]".into(), "annotations[1].id", "2.5"),
    ];
    for (i, (images, anns, cats, field, found)) in cases.iter().enumerate() {
        let text =
            format!(r#"{{"images": {images}, "annotations": {anns}, "categories": {cats}}}"#);
        let p = write(&dir, &format!("shape{i}.json"), text.as_bytes());
        let streamed =
            observe::CocoFile::from_reader(&p, text.as_bytes(), &mut |_| true).unwrap_err();
        for e in [
            load_err(&p, &opts),
            observe::parse_coco(text.as_bytes()).unwrap_err(),
            streamed,
        ] {
            match &e {
                ObserveError::Field {
                    field: f, message, ..
                } => {
                    assert_eq!(f, field, "{text}: {e}");
                    assert!(message.contains(found), "{text}: {e}");
                }
                other => panic!("{text}: expected a field error, got {other}"),
            }
        }
    }
    // Ids written as integral floats and iscrowd as a boolean are read; the segmentation of an
    // annotation the selection rejects is not looked at.
    let text = format!(
        r#"{{"images": [{image}], "annotations": [{{"id": 2.0, "image_id": 1, "category_id": 1, "iscrowd": true, "segmentation": 5}}, {ann}], "categories": []}}"#
    );
    let p = write(&dir, "lenient.json", text.as_bytes());
    let obs = observe::load(&p, &opts).unwrap();
    assert_eq!(obs.len(), 1);
    let coco = observe::CocoFile::open_filtered(&p, |(id, _, _)| id == 2).unwrap_err();
    assert!(
        coco.to_string().contains("annotations[0].segmentation"),
        "{coco}"
    );
}

fn tiny_coco(counts: &str) -> String {
    format!(
        r#"{{"images": [{{"id": 7, "width": 3, "height": 2, "file_name": "x.jpg"}}],
 "annotations": [
  {{"id": 11, "image_id": 7, "category_id": 1, "iscrowd": 0, "area": 2, "segmentation": [[0, 0, 2, 0, 2, 1, 0, 1]]}},
  {{"id": 12, "image_id": 7, "category_id": 2, "iscrowd": 1, "area": 2, "segmentation": {{"size": [2, 3], "counts": {counts}}}}}
 ],
 "categories": [{{"id": 1, "name": "cat"}}, {{"id": 2, "name": "dog"}}]}}"#
    )
}

#[test]
fn coco_ids_that_do_not_exist() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "tiny.json", tiny_coco("[1, 2, 3]").as_bytes());
    let e = load_err(&p, &coco_opts(CocoSelection::Annotation(99)));
    assert!(matches!(e, ObserveError::NotFound { .. }), "{e}");
    assert!(
        e.to_string().contains("annotation id 99") && e.to_string().contains("11 to 12"),
        "{e}"
    );
    let e = load_err(
        &p,
        &coco_opts(CocoSelection::Image {
            image_id: 8,
            category: None,
            instances: Default::default(),
        }),
    );
    assert!(e.to_string().contains("image id 8"), "{e}");
    let e = load_err(
        &p,
        &coco_opts(CocoSelection::Image {
            image_id: 7,
            category: Some("zebra".into()),
            instances: Default::default(),
        }),
    );
    assert!(
        e.to_string().contains("\"zebra\"") && e.to_string().contains("cat, dog"),
        "{e}"
    );
    let e = load_err(
        &p,
        &coco_opts(CocoSelection::Category {
            name: "bird".into(),
            limit: None,
        }),
    );
    assert!(matches!(e, ObserveError::NotFound { .. }), "{e}");
    // No selection at all.
    let e = observe::load(&p, &ObserveOptions::default()).unwrap_err();
    assert!(matches!(e, ObserveError::InvalidOption { .. }), "{e}");
    assert!(e.to_string().contains("tiny.json"), "{e}");
}

#[test]
fn coco_rle_counts_that_do_not_sum_to_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "rle.json", tiny_coco("[1, 2, 4]").as_bytes());
    let e = load_err(&p, &coco_opts(CocoSelection::Annotation(12)));
    assert!(matches!(e, ObserveError::Field { .. }), "{e}");
    let s = e.to_string();
    assert!(
        s.contains("annotations[1].segmentation.counts")
            && s.contains("sum to 7")
            && s.contains("= 6"),
        "{s}"
    );
    // Compressed form with the same fault ("124" = counts 1, 2, 4).
    let p = write(&dir, "crle.json", tiny_coco("\"124\"").as_bytes());
    let e = load_err(&p, &coco_opts(CocoSelection::Annotation(12)));
    assert!(e.to_string().contains("sum to 7"), "{e}");
    // A character outside the alphabet.
    let p = write(&dir, "char.json", tiny_coco("\"1~3\"").as_bytes());
    let e = load_err(&p, &coco_opts(CocoSelection::Annotation(12)));
    assert!(e.to_string().contains("outside the RLE alphabet"), "{e}");
    // Size that disagrees with the image.
    let bad = tiny_coco("[1, 2, 3]").replace("\"size\": [2, 3]", "\"size\": [3, 2]");
    let p = write(&dir, "size.json", bad.as_bytes());
    let e = load_err(&p, &coco_opts(CocoSelection::Annotation(12)));
    assert!(
        e.to_string()
            .contains("expected the image's [height, width] = [2, 3]"),
        "{e}"
    );
}

#[test]
fn unknown_extension() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["mesh.stl", "noext"] {
        let p = write(&dir, name, b"solid x\nendsolid\n");
        let e = load_err(&p, &Default::default());
        assert!(matches!(e, ObserveError::UnknownFormat { .. }), "{e}");
        assert!(e.to_string().contains("off, obj"), "{e}");
    }
}

#[test]
fn missing_file() {
    let e =
        observe::load(Path::new("/nonexistent/dir/cloud.txt"), &Default::default()).unwrap_err();
    assert!(matches!(e, ObserveError::Io { .. }), "{e}");
    assert!(e.to_string().contains("cloud.txt"));
}

/// A folder, and a FIFO that no one writes to (its read would wait forever), are refused
/// before they are opened.
#[test]
fn what_is_not_a_regular_file() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("views.png");
    std::fs::create_dir(&folder).unwrap();
    let e = load_err(&folder, &Default::default());
    assert!(
        matches!(
            e,
            ObserveError::NotAFile {
                kind: "a directory",
                ..
            }
        ),
        "{e}"
    );
    #[cfg(unix)]
    {
        let fifo = dir.path().join("pipe.txt");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = load_err(&fifo, &Default::default());
            assert!(
                matches!(e, ObserveError::NotAFile { kind: "a FIFO", .. }),
                "{e}"
            );
            let e = observe::load_points(&fifo).unwrap_err();
            assert!(matches!(e, ObserveError::NotAFile { .. }), "{e}");
        } else {
            println!("skipped the FIFO case: mkfifo is not available");
        }
    }
}

#[test]
fn text_cloud_syntax_errors() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "cols.txt", b"0,0,0\n1,2\n");
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Syntax { line: 2, .. }), "{e}");
    let p = write(&dir, "word.xyz", b"0 0 0\n1 two 3\n");
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Syntax { line: 2, .. }), "{e}");
    assert!(e.to_string().contains("\"two\""), "{e}");
    // All points equal: nothing to project.
    let p = write(&dir, "same.txt", b"1,1,1\n1,1,1\n");
    let e = load_err(&p, &Default::default());
    assert!(matches!(e, ObserveError::Degenerate { .. }), "{e}");
    // A mesh with no faces.
    let p = write(&dir, "nofaces.off", b"OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
    assert!(matches!(
        load_err(&p, &Default::default()),
        ObserveError::Degenerate { .. }
    ));
}

#[test]
fn invalid_options() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "c.xyz", b"0 0 0\n1 0 0\n0 1 0\n");
    for opts in [
        ObserveOptions {
            resolution: 0,
            ..Default::default()
        },
        ObserveOptions {
            margin: 0.5,
            ..Default::default()
        },
        ObserveOptions {
            views: vec![observe::View::Direction([0.0, 0.0, 0.0])],
            ..Default::default()
        },
    ] {
        let e = observe::load(&p, &opts).unwrap_err();
        assert!(matches!(e, ObserveError::InvalidOption { .. }), "{e}");
    }
    assert!(observe::View::parse("xw").is_err());
    assert!(observe::View::parse("1,2").is_err());
}

/// One pixel budget for every input path (`ObserveOptions::max_pixels`): mask images, COCO
/// canvases and 3-D canvases are refused by it before anything of their size is allocated.
#[test]
fn every_input_path_keeps_the_pixel_budget() {
    let dir = tempfile::tempdir().unwrap();
    let budget = |max_pixels: u64| ObserveOptions {
        max_pixels,
        ..Default::default()
    };
    // a COCO image entry of 3×2 pixels: within a budget of 6, not of 5
    let coco = write(&dir, "tiny.json", tiny_coco("[1, 2, 3]").as_bytes());
    let sel = ObserveOptions {
        coco: CocoSelection::Annotation(11),
        ..budget(6)
    };
    assert!(observe::load(&coco, &sel).is_ok());
    let e = load_err(
        &coco,
        &ObserveOptions {
            max_pixels: 5,
            ..sel
        },
    );
    assert!(e.to_string().contains("at most 5 pixels"), "{e}");
    // a 3-D canvas of resolution²
    let cloud = write(&dir, "c.xyz", b"0 0 0\n1 0 0\n0 1 0\n1 1 1\n");
    let res = |r: usize, max_pixels: u64| ObserveOptions {
        resolution: r,
        ..budget(max_pixels)
    };
    assert!(observe::load(&cloud, &res(64, 4096)).is_ok());
    // (an option's error, which names the option rather than the file)
    let e = observe::load(&cloud, &res(65, 4096)).unwrap_err();
    assert!(matches!(e, ObserveError::InvalidOption { .. }), "{e}");
    assert!(
        e.to_string().contains("more than the budget of 4096"),
        "{e}"
    );
    assert!(res(65, 4096).validate().is_err());
    // the default budget: 8192² canvases, not 8193²
    assert_eq!(observe::MAX_PIXELS, 8192 * 8192);
    assert!(res(8192, observe::MAX_PIXELS).validate().is_ok());
    assert!(res(8193, observe::MAX_PIXELS).validate().is_err());
    // a mask image
    let e = load_err(&write(&dir, "m.png", &small_png()), &budget(10));
    assert!(e.to_string().contains("max_pixels"), "{e}");
}
