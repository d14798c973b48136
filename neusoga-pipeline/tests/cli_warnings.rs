//! What the CLI says besides its results: a `warning:` line on stderr and an entry in
//! report.json's `warnings` for options that do not apply, far outliers, trimmed points and
//! changed Betti numbers; degenerate results (an empty model) and noise-like masks (more rings
//! than `--max-rings`) refused with exit 2 and one line.

use std::path::Path;

mod cli_common;

use cli_common::{neusoga, stderr};

fn report(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap()
}

fn kinds(r: &serde_json::Value) -> Vec<String> {
    r["warnings"]
        .as_array()
        .expect("warnings is a list")
        .iter()
        .map(|w| w["kind"].as_str().unwrap().to_string())
        .collect()
}

fn write_png(path: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> bool) {
    let img = image::GrayImage::from_fn(w, h, |x, y| image::Luma([if f(x, y) { 255 } else { 0 }]));
    img.save(path).unwrap();
}

/// Three unit spheres 3 apart (Fibonacci lattices), and with `outlier` one point far away.
fn write_spheres(path: &Path, outlier: bool) {
    let mut text = String::new();
    for offset in [-3.0, 0.0, 3.0] {
        let n = 1500;
        for i in 0..n {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let t = 2.399963 * i as f64;
            text += &format!("{} {} {z}\n", r * t.cos() + offset, r * t.sin());
        }
    }
    if outlier {
        text += "1000 0 0\n";
    }
    std::fs::write(path, text).unwrap();
}

/// Exit status 0, and the `warning:` lines of stderr.
fn warnings_of(args: &[&str]) -> Vec<String> {
    let o = neusoga(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    stderr(&o)
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .map(str::to_string)
        .collect()
}

#[test]
fn options_that_do_not_apply_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let mask = tmp.path().join("disc.png");
    write_png(&mask, 40, 40, |x, y| {
        (x as i32 - 20).pow(2) + (y as i32 - 20).pow(2) < 100
    });
    let out = tmp.path().join("out");
    let (m, o) = (mask.to_str().unwrap(), out.to_str().unwrap());
    let lines = warnings_of(&[
        "run",
        m,
        "--out",
        o,
        "--view",
        "xz",
        "--trim",
        "0.1",
        "--ann-id",
        "3",
        "--sam-cache",
        "cache",
    ]);
    for option in ["--view", "--trim", "--ann-id", "--sam-cache"] {
        assert!(
            lines
                .iter()
                .any(|l| l.contains(option) && l.ends_with("ignored")),
            "{option}: {lines:?}"
        );
    }
    let r = report(&out);
    let ignored: Vec<&str> = r["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w["kind"] == "option_ignored")
        .map(|w| w["option"].as_str().unwrap())
        .collect();
    assert_eq!(ignored, ["--view", "--trim", "--ann-id", "--sam-cache"]);
    // options that apply, or left at their defaults, say nothing
    let again = warnings_of(&[
        "run",
        m,
        "--out",
        o,
        "--threshold",
        "100",
        "--resolution",
        "512",
    ]);
    assert!(again.is_empty(), "{again:?}");
    assert!(kinds(&report(&out)).is_empty());
    // a cloud: mask-image options do not apply, the view does
    let cloud = tmp.path().join("spheres.xyz");
    write_spheres(&cloud, false);
    let lines = warnings_of(&[
        "run",
        cloud.to_str().unwrap(),
        "--out",
        o,
        "--invert",
        "--view",
        "xz",
        "--preset",
        "paper",
        "--max-error",
        "2",
    ]);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(lines[0].contains("--invert applies to mask images, not to this point cloud"));
    assert!(lines[1].contains("--max-error applies to the default preset"));
}

#[test]
fn a_far_outlier_is_reported_and_trim_leaves_it_out() {
    let tmp = tempfile::tempdir().unwrap();
    let cloud = tmp.path().join("spheres.xyz");
    write_spheres(&cloud, true);
    let out = tmp.path().join("out");
    let (c, o) = (cloud.to_str().unwrap(), out.to_str().unwrap());
    let lines = warnings_of(&["run", c, "--out", o]);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].contains("1 point(s) lie up to"), "{lines:?}");
    let r = report(&out);
    let w = &r["warnings"][0];
    assert_eq!(w["kind"], "outliers");
    assert_eq!(w["points"], 1);
    // the three spheres collapse on the canvas the outlier decides
    assert!(r["betti_observation"]["b0"].as_u64().unwrap() < 3, "{r}");
    let trim = w["trim"].as_f64().unwrap().to_string();
    let lines = warnings_of(&["run", c, "--out", o, "--trim", &trim]);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].contains("--trim left"), "{lines:?}");
    let r = report(&out);
    assert_eq!(kinds(&r), ["trimmed"]);
    assert_eq!(r["betti_observation"]["b0"], 3, "{r}");
    assert_eq!(r["input_points"], 4501);
    // out of range
    let o2 = neusoga(&["run", c, "--out", o, "--trim", "0.5"]);
    assert_eq!(o2.status.code(), Some(2));
    assert!(stderr(&o2).contains("[0, 0.5)"), "{}", stderr(&o2));
}

#[test]
fn an_empty_model_is_an_error_and_a_changed_topology_a_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let dot = tmp.path().join("dot.png");
    write_png(&dot, 3, 3, |x, y| x == 1 && y == 1);
    let out = tmp.path().join("out");
    let (d, o) = (dot.to_str().unwrap(), out.to_str().unwrap());
    // a kernel far wider than the dot, without the Betti check: {G ≥ 1/2} is empty
    let wide = ["--no-betti-check", "--radius", "4"];
    let run = neusoga(&[&["run", d, "--out", o][..], &wide].concat());
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    let err = stderr(&run);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("the model is empty"), "{err}");
    assert!(!out.exists());
    // the default preset keeps the dot, and so does the paper preset (rings down to a pixel)
    assert!(warnings_of(&["run", d, "--out", o]).is_empty());
    assert!(warnings_of(&["run", d, "--out", o, "--preset", "paper"]).is_empty());
    // the wide kernel fills a one-pixel hole: the model is not empty, the topology changed
    let ring = tmp.path().join("ring.png");
    write_png(&ring, 30, 30, |x, y| {
        (5..25).contains(&x) && (5..25).contains(&y) && !(x == 15 && y == 15)
    });
    let lines = warnings_of(&[&["run", ring.to_str().unwrap(), "--out", o][..], &wide].concat());
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].contains("Betti numbers (b0 1, b1 0)"), "{lines:?}");
    let r = report(&out);
    assert_eq!(kinds(&r), ["topology_changed"]);
    assert_eq!(r["warnings"][0]["observed"], serde_json::json!([1, 1]));
}

#[test]
fn noise_is_refused_by_its_ring_count() {
    let tmp = tempfile::tempdir().unwrap();
    let noise = tmp.path().join("noise.png");
    // 2×2 blocks 2 px apart: 256 components
    write_png(&noise, 64, 64, |x, y| {
        (x / 2 + y / 2) % 2 == 0 && (x / 2) % 2 == 0
    });
    let out = tmp.path().join("out");
    let (n, o) = (noise.to_str().unwrap(), out.to_str().unwrap());
    for segmenter in ["identity", "parts"] {
        let run = neusoga(&[
            "run",
            n,
            "--out",
            o,
            "--max-rings",
            "100",
            "--segmenter",
            segmenter,
        ]);
        assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
        let err = stderr(&run);
        assert!(
            err.contains("rings (components and holes), more than max_rings = 100"),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    // under the default limit it runs
    assert!(warnings_of(&["run", n, "--out", o]).is_empty());
    let run = neusoga(&["run", n, "--out", o, "--max-rings", "0"]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
}
