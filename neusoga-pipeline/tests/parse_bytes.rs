//! The parsers of bytes never panic: arbitrary bytes, and valid files with bytes flipped,
//! cut short or spliced, give an observation or a typed error.

use neusoga_pipeline::observe::{
    parse_coco, parse_mask_image, parse_mesh, parse_points, Format, ObserveOptions,
};
use proptest::prelude::*;

/// Small valid inputs of every format, for mutation.
fn seeds() -> Vec<(Format, Vec<u8>)> {
    vec![
        (Format::ModelNetTxt, b"0,0,0\n1,2,3,0,0,1\n-1.5e2,3,4\n".to_vec()),
        (Format::Xyz, b"0 0 0\n1 2 3\n4 5 6 7\n".to_vec()),
        (
            Format::Off,
            b"OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n4 0 1 3 2\n".to_vec(),
        ),
        (Format::Obj, b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -1 -2 -3\n".to_vec()),
        (
            Format::Ply,
            b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
                .to_vec(),
        ),
        (
            Format::Coco,
            br#"{"images": [{"id": 1, "width": 8, "height": 6}], "categories": [{"id": 1, "name": "a"}],
"annotations": [{"id": 7, "image_id": 1, "category_id": 1, "segmentation": [[0, 0, 8, 0, 8, 6]]},
{"id": 8, "image_id": 1, "category_id": 1, "segmentation": {"counts": [3, 4, 41], "size": [6, 8]}}]}"#
                .to_vec(),
        ),
    ]
}

/// Every parser of `format` on `bytes`; a COCO file's masks too.
fn parse_all(format: Format, bytes: &[u8]) {
    match format {
        Format::Coco => {
            if let Ok(coco) = parse_coco(bytes) {
                for a in &coco.annotations {
                    let _ = coco.mask("<memory>".as_ref(), a);
                }
            }
        }
        Format::Off | Format::Obj => {
            let _ = parse_mesh(bytes, format);
        }
        Format::Ply => {
            let _ = parse_mesh(bytes, format);
            let _ = parse_points(bytes, format);
        }
        _ => {
            let _ = parse_points(bytes, format);
        }
    }
}

#[test]
fn the_seeds_parse() {
    for (format, bytes) in seeds() {
        match format {
            Format::Coco => assert_eq!(parse_coco(&bytes).unwrap().annotations.len(), 2),
            Format::Off | Format::Obj => {
                assert!(!parse_mesh(&bytes, format).unwrap().triangles.is_empty())
            }
            Format::Ply => assert_eq!(parse_mesh(&bytes, format).unwrap().vertices.len(), 3),
            _ => assert_eq!(parse_points(&bytes, format).unwrap().len(), 3),
        }
    }
    // a 2×2 PNG: one white pixel is the object
    let mut png = Vec::new();
    let img = image::GrayImage::from_fn(2, 2, |x, y| image::Luma([if x == y { 255 } else { 0 }]));
    image::DynamicImage::ImageLuma8(img)
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let mask = parse_mask_image(&png, &ObserveOptions::default()).unwrap();
    assert_eq!(mask.iter().filter(|&&b| b).count(), 2);
    assert!(parse_mask_image(&png[..png.len() / 2], &ObserveOptions::default()).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]
    /// Arbitrary bytes, for every format.
    #[test]
    fn arbitrary_bytes_do_not_panic(bytes in prop::collection::vec(any::<u8>(), 0..300), k in 0usize..6) {
        let (format, _) = seeds()[k].clone();
        parse_all(format, &bytes);
        let _ = parse_mask_image(&bytes, &ObserveOptions::default());
    }

    /// Valid files with bytes replaced, a cut and a splice of another format's bytes.
    #[test]
    fn mutated_files_do_not_panic(
        k in 0usize..6,
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..8),
        cut in any::<prop::sample::Index>(),
        splice in any::<bool>(),
    ) {
        let seeds = seeds();
        let (format, mut bytes) = seeds[k].clone();
        for (at, b) in edits {
            let i = at.index(bytes.len());
            bytes[i] = b;
        }
        if splice {
            let other = &seeds[(k + 1) % seeds.len()].1;
            let i = cut.index(bytes.len());
            bytes.splice(i..i, other.iter().copied());
        } else {
            bytes.truncate(cut.index(bytes.len() + 1));
        }
        parse_all(format, &bytes);
    }
}
