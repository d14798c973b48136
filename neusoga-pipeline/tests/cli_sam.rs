//! `neusoga run --segmenter sam` end to end with the real MobileSAM pair through ONNX Runtime.
//!
//! The runtime and models come from ORT_DYLIB_PATH / NEUSOGA_SAM_ENCODER / NEUSOGA_SAM_DECODER
//! (as printed by `scripts/fetch-sam.sh`), else from `<repo>/.cache/sam/`. When they are missing
//! the test says so and skips, unless NEUSOGA_REQUIRE_SAM=1 (CI), where that is a failure.
#![cfg(feature = "sam")]

use std::path::PathBuf;
use std::process::Command;

fn sam_files() -> Option<[PathBuf; 3]> {
    let cache = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.cache/sam"));
    let pick = |var: &str, name: &str| {
        std::env::var_os(var)
            .map(PathBuf::from)
            .unwrap_or_else(|| cache.join(name))
    };
    let f = [
        pick("ORT_DYLIB_PATH", "libonnxruntime.so"),
        pick("NEUSOGA_SAM_ENCODER", "encoder.onnx"),
        pick("NEUSOGA_SAM_DECODER", "sam.onnx"),
    ];
    let missing: Vec<String> = f
        .iter()
        .filter(|p| !p.is_file())
        .map(|p| p.display().to_string())
        .collect();
    if missing.is_empty() {
        return Some(f);
    }
    let msg = format!("SAM runtime/weights missing: {}", missing.join(", "));
    if std::env::var("NEUSOGA_REQUIRE_SAM").as_deref() == Ok("1") {
        panic!("NEUSOGA_REQUIRE_SAM=1 but {msg}");
    }
    eprintln!("skipping: {msg} (run `eval \"$(bash scripts/fetch-sam.sh)\"`)");
    None
}

#[test]
fn run_with_sam_writes_a_sam_model() {
    let Some([runtime, encoder, decoder]) = sam_files() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // a disc with a hole, as a mask and as the RGB image SAM sees
    let inside = |x: u32, y: u32| {
        let d = ((x as f64 - 63.5).powi(2) + (y as f64 - 63.5).powi(2)).sqrt();
        d < 44.0 && d > 14.0
    };
    let mask = image::GrayImage::from_fn(128, 128, |x, y| {
        image::Luma([if inside(x, y) { 255 } else { 0 }])
    });
    let rgb = image::RgbImage::from_fn(128, 128, |x, y| {
        if inside(x, y) {
            image::Rgb([230, 200, 40])
        } else {
            image::Rgb([20, 30, 90])
        }
    });
    let mask_path = dir.path().join("ring.png");
    let image_path = dir.path().join("ring_rgb.png");
    mask.save(&mask_path).unwrap();
    rgb.save(&image_path).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_neusoga"))
        .env("ORT_DYLIB_PATH", &runtime)
        .args(["run", mask_path.to_str().unwrap(), "--image"])
        .arg(&image_path)
        .args(["--segmenter", "sam", "--sam-encoder"])
        .arg(&encoder)
        .arg("--sam-decoder")
        .arg(&decoder)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run neusoga");
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    for f in [
        "model.json",
        "model.svg",
        "stages.png",
        "field.npy",
        "report.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["segmenter"], "sam", "{report}");
    let iou = report["iou"].as_f64().unwrap();
    eprintln!(
        "SAM through the CLI: iou {iou}, betti {}",
        report["betti_model"]
    );
    // Measured: IoU 0.973 with the hole kept (SAM's mask of the ring, then stages G and S).
    assert!(iou > 0.9, "iou {iou}");
    assert_eq!(
        report["betti_model"], report["betti_observation"],
        "{report}"
    );
}

/// A mask SAM's decoder cannot take (its shorter side scales to no pixel), and one with more
/// cores than `--sam-max-prompts`: exit 2 with one line, no ONNX Runtime log on stderr.
#[test]
fn inputs_sam_cannot_take_are_one_line_and_exit_2() {
    let Some([runtime, encoder, decoder]) = sam_files() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let line = dir.path().join("line.png");
    image::GrayImage::from_fn(8192, 2, |x, _| {
        image::Luma([if (100..8000).contains(&x) { 255 } else { 0 }])
    })
    .save(&line)
    .unwrap();
    let dots = dir.path().join("dots.png");
    image::GrayImage::from_fn(64, 64, |x, y| {
        image::Luma([if x % 8 < 3 && y % 8 < 3 { 255 } else { 0 }])
    })
    .save(&dots)
    .unwrap();
    let cases = [
        (&line, "100", "too elongated for SAM"),
        (&dots, "10", "more than max_prompts = 10"),
    ];
    for (input, max_prompts, expected) in cases {
        let o = Command::new(env!("CARGO_BIN_EXE_neusoga"))
            .env("ORT_DYLIB_PATH", &runtime)
            .arg("run")
            .arg(input)
            .args(["--segmenter", "sam", "--sam-max-prompts", max_prompts])
            .arg("--sam-encoder")
            .arg(&encoder)
            .arg("--sam-decoder")
            .arg(&decoder)
            .arg("--out")
            .arg(dir.path().join("out"))
            .output()
            .expect("run neusoga");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(expected), "{err}");
    }
}
