//! The `neusoga` binary: --help, exit codes (0 ok, 1 runtime failure, 2 bad input), one-line
//! errors for bad inputs, no partial files on failure, and a small end-to-end run + eval.

use std::path::{Path, PathBuf};

mod cli_common;

use cli_common::{neusoga, stderr};

/// Exit code 2 and exactly one line on stderr starting with `error:`; returns the line.
fn bad_input(args: &[&str]) -> String {
    let o = neusoga(args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?}: status {:?}, stderr {err}",
        o.status
    );
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{args:?}: expected one line, got {err:?}");
    assert!(lines[0].starts_with("error: "), "{err}");
    lines[0].to_string()
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_in(&p));
            } else {
                out.push(p);
            }
        }
    }
    out
}

fn write_png(path: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> bool) {
    let img = image::GrayImage::from_fn(w, h, |x, y| image::Luma([if f(x, y) { 255 } else { 0 }]));
    img.save(path).unwrap();
}

#[test]
fn help_lists_every_subcommand_and_option() {
    let o = neusoga(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    for s in ["run", "eval", "batch", "demo", "Usage: neusoga"] {
        assert!(out.contains(s), "--help lacks {s}:\n{out}");
    }
    let o = neusoga(&["run", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    for s in [
        "--out",
        "--view",
        "--resolution",
        "--segmenter",
        "--sam-encoder",
        "--sam-decoder",
        "--sam-cache",
        "--degree",
        "--radius",
        "--max-error",
        "--preset",
        "--composition",
        "--world",
        "--ann-id",
        "identity",
        "parts",
        "sam",
    ] {
        assert!(out.contains(s), "run --help lacks {s}:\n{out}");
    }
    for sub in ["eval", "batch", "demo"] {
        let o = neusoga(&[sub, "--help"]);
        assert_eq!(o.status.code(), Some(0), "{sub} --help");
        assert!(String::from_utf8_lossy(&o.stdout).contains("--out"));
    }
    let o = neusoga(&["--version"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("neusoga "));
}

#[test]
fn usage_errors_exit_2_with_one_line() {
    bad_input(&[]);
    bad_input(&["frobnicate"]);
    bad_input(&["run"]);
    bad_input(&["run", "x.png"]); // no --out
    bad_input(&["run", "x.png", "--out", "o", "--segmenter", "magic"]);
    bad_input(&["run", "x.png", "--out", "o", "--degree", "three"]);
}

#[test]
fn bad_inputs_exit_2_with_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("out");
    let out_s = out.to_str().unwrap();
    let w = |name: &str, bytes: &[u8]| {
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        p.to_str().unwrap().to_string()
    };
    let mask = d.join("mask.png");
    write_png(&mask, 40, 30, |x, y| {
        (8..30).contains(&x) && (5..25).contains(&y)
    });
    let mask_s = mask.to_str().unwrap().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["run".into(), "/nonexistent/a.png".into()], "a.png"),
        (vec!["run".into(), w("a.unknown", b"abc")], "a.unknown"),
        (vec!["run".into(), w("empty.txt", b"")], "empty.txt"),
        (
            vec!["run".into(), w("bad.txt", b"1,2,3\n4,five,6\n")],
            "bad.txt",
        ),
        (
            vec!["run".into(), w("nan.xyz", b"1 2 3\nnan 1 2\n")],
            "nan.xyz",
        ),
        (
            vec!["run".into(), w("short.off", b"OFF\n4 1 0\n0 0 0\n1 0 0\n")],
            "short.off",
        ),
        (
            vec![
                "run".into(),
                w("idx.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
            ],
            "idx.off",
        ),
        (
            vec![
                "run".into(),
                w("broken.png", b"\x89PNG\r\n\x1a\nnot really"),
            ],
            "broken.png",
        ),
        (
            vec!["run".into(), w("notcoco.json", b"{\"hello\": 1}")],
            "notcoco.json",
        ),
        (vec!["run".into(), w("black.png", &black_png())], "black"),
        (
            vec![
                "run".into(),
                mask_s.clone(),
                "--view".into(),
                "sideways".into(),
            ],
            "view",
        ),
        (
            vec![
                "run".into(),
                mask_s.clone(),
                "--resolution".into(),
                "0".into(),
            ],
            "resolution",
        ),
        (
            vec!["run".into(), mask_s.clone(), "--max-error=-1".into()],
            "max_error",
        ),
        (
            vec![
                "run".into(),
                mask_s.clone(),
                "--max-error".into(),
                "-1".into(),
            ],
            "max_error = -1:",
        ),
        (
            vec![
                "run".into(),
                mask_s.clone(),
                "--max-error".into(),
                "-1e-300".into(),
            ],
            "max_error = -1e-300:",
        ),
        (
            // a bound wider than the observation is refused before anything grows with it
            vec![
                "run".into(),
                mask_s.clone(),
                "--max-error".into(),
                "1e9".into(),
            ],
            "at most the observation's larger side, 40 px",
        ),
        (
            vec!["run".into(), d.to_str().unwrap().into()],
            "is a directory",
        ),
        (
            vec!["run".into(), mask_s.clone(), "--radius".into(), "0".into()],
            "radius",
        ),
        (
            vec!["run".into(), mask_s.clone(), "--degree".into(), "99".into()],
            "degree",
        ),
        (
            vec![
                "run".into(),
                mask_s.clone(),
                "--format".into(),
                "bogus".into(),
            ],
            "format",
        ),
    ];
    for (mut args, needle) in cases {
        args.push("--out".into());
        args.push(out_s.into());
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let line = bad_input(&refs);
        assert!(line.contains(needle), "{refs:?}: {line}");
        assert!(
            files_in(&out).is_empty(),
            "{refs:?} left files: {:?}",
            files_in(&out)
        );
    }
    #[cfg(not(feature = "sam"))]
    {
        let line = bad_input(&["run", &mask_s, "--out", out_s, "--segmenter", "sam"]);
        assert!(line.contains("sam"), "{line}");
    }
    // eval.
    let line = bad_input(&[
        "eval",
        &w("m.json", b"{\"format\": \"other\"}"),
        "--out",
        "f.npy",
    ]);
    assert!(line.contains("m.json"), "{line}");
    // every way to a grid size meets the same cap
    let model = d.join("model.json");
    let o = neusoga(&["run", &mask_s, "--out", d.join("ok").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::copy(d.join("ok").join("model.json"), &model).unwrap();
    let model_s = model.to_str().unwrap();
    let npy = d.join("f.npy");
    let npy_s = npy.to_str().unwrap();
    for (args, needle) in [
        (vec!["--scale", "1000"], "each side must be 1 to 16384"),
        (vec!["--scale", "-2"], "--scale -2"),
        (vec!["--size", "20000x10"], "each side must be 1 to 16384"),
    ] {
        let mut all = vec!["eval", model_s, "--out", npy_s];
        all.extend(args);
        let line = bad_input(&all);
        assert!(line.contains(needle), "{all:?}: {line}");
        assert!(!npy.exists());
    }
    let line = bad_input(&["eval", "/nonexistent/model.json", "--out", "f.npy"]);
    assert!(line.contains("model.json"), "{line}");
    // a binary file (an image given as the model)
    let line = bad_input(&["eval", &w("mask.png", &black_png()), "--out", "f.npy"]);
    assert!(
        line.contains("mask.png") && line.contains("not UTF-8") && line.contains("model.json"),
        "{line}"
    );
}

fn black_png() -> Vec<u8> {
    let img = image::GrayImage::new(16, 16);
    let mut buf = std::io::Cursor::new(Vec::new());
    img.write_to(&mut buf, image::ImageFormat::Png).unwrap();
    buf.into_inner()
}

#[test]
fn run_writes_every_file_and_eval_reproduces_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mask = d.join("ring.png");
    // An annulus (one hole) and a separate square.
    write_png(&mask, 96, 64, |x, y| {
        let (dx, dy) = (x as f64 + 0.5 - 32.0, y as f64 + 0.5 - 32.0);
        let r = (dx * dx + dy * dy).sqrt();
        (10.0..24.0).contains(&r) || ((64..88).contains(&x) && (20..44).contains(&y))
    });
    let out = d.join("out");
    let o = neusoga(&[
        "run",
        mask.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut names: Vec<String> = files_in(&out)
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ".neusoga-output",
            "analysis.json",
            "analysis.svg",
            "edt.npy",
            "field.npy",
            "model.json",
            "model.svg",
            "report.json",
            "stages.png",
            "topology.json"
        ]
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["betti_observation"]["b0"], 2);
    assert_eq!(report["betti_observation"]["b1"], 1);
    assert_eq!(report["betti_model"], report["betti_observation"]);
    assert!(report["iou"].as_f64().unwrap() > 0.95);
    // eval at the model's own size reproduces field.npy; at scale 2 it has twice the size.
    let f2 = d.join("again.npy");
    let o = neusoga(&[
        "eval",
        out.join("model.json").to_str().unwrap(),
        "--out",
        f2.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let a =
        neusoga_pipeline::artifacts::read_npy_f64(&std::fs::read(out.join("field.npy")).unwrap())
            .unwrap();
    let b = neusoga_pipeline::artifacts::read_npy_f64(&std::fs::read(&f2).unwrap()).unwrap();
    assert_eq!(a.dim(), (64, 96));
    let diff = a
        .iter()
        .zip(b.iter())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(diff <= 1e-12, "{diff}");
    let f3 = d.join("big.png");
    let o = neusoga(&[
        "eval",
        out.join("model.json").to_str().unwrap(),
        "--scale",
        "2",
        "--out",
        f3.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let img = image::open(&f3).unwrap();
    assert_eq!((img.width(), img.height()), (192, 128));
    let o = neusoga(&[
        "eval",
        out.join("model.json").to_str().unwrap(),
        "--size",
        "30x20",
        "--out",
        f3.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    bad_input(&[
        "eval",
        out.join("model.json").to_str().unwrap(),
        "--size",
        "30by20",
        "--out",
        f3.to_str().unwrap(),
    ]);
    bad_input(&[
        "eval",
        out.join("model.json").to_str().unwrap(),
        "--out",
        "x.txt",
    ]);
}

#[test]
fn unwritable_output_is_a_runtime_failure() {
    let dir = tempfile::tempdir().unwrap();
    let mask = dir.path().join("m.png");
    write_png(&mask, 32, 32, |x, y| {
        (4..28).contains(&x) && (4..28).contains(&y)
    });
    // The output "folder" is an existing file.
    let blocker = dir.path().join("blocker");
    std::fs::write(&blocker, b"x").unwrap();
    let o = neusoga(&[
        "run",
        mask.to_str().unwrap(),
        "--out",
        blocker.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
}

#[test]
fn demo_and_batch() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("demo");
    let o = neusoga(&["demo", "--out", out.to_str().unwrap(), "--resolution", "96"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for sub in [
        "demo-chair-xz",
        "demo-chair-yz",
        "demo-lamp-xz",
        "demo-bicycle",
    ] {
        assert!(out.join(sub).join("model.json").is_file(), "{sub} missing");
        assert!(out.join(sub).join("stages.png").is_file(), "{sub} missing");
    }
    // batch: two good inputs (one in two views), one bad; failures do not stop the batch.
    let m1 = d.join("a.png");
    write_png(&m1, 40, 40, |x, y| {
        (5..35).contains(&x) && (10..30).contains(&y)
    });
    let cloud = d.join("c.xyz");
    let mut txt = String::new();
    for i in 0..40 {
        for j in 0..40 {
            txt.push_str(&format!(
                "{} {} {}\n",
                i as f64 / 40.0,
                j as f64 / 40.0,
                ((i + j) % 3) as f64 / 40.0
            ));
        }
    }
    std::fs::write(&cloud, txt).unwrap();
    let bad = d.join("bad.txt");
    std::fs::write(&bad, b"not numbers\n").unwrap();
    let bout = d.join("batch");
    let o = neusoga(&[
        "batch",
        m1.to_str().unwrap(),
        cloud.to_str().unwrap(),
        bad.to_str().unwrap(),
        "--out",
        bout.to_str().unwrap(),
        "--view",
        "xy;xz",
        "--resolution",
        "64",
        "--jobs",
        "2",
    ]);
    // every job ran; the only failures are bad input: exit 2, the folder published
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("2 of 5 job(s) failed"),
        "{}",
        stderr(&o)
    );
    let jsonl = std::fs::read_to_string(bout.join("reports.jsonl")).unwrap();
    assert_eq!(jsonl.lines().count(), 3, "{jsonl}");
    for l in jsonl.lines() {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        assert!(v["iou"].as_f64().unwrap() > 0.8);
    }
    let summary = std::fs::read_to_string(bout.join("summary.txt")).unwrap();
    assert!(
        summary.contains("FAILED") && summary.contains("bad.txt"),
        "{summary}"
    );
    // The bad point cloud fails once per view; the others are not affected.
    assert!(summary.contains("2 failure(s)"), "{summary}");
    assert!(stderr(&o).contains("bad.txt"));
}

/// A dumbbell (two discs joined by a bar) with a hole in one disc: the part decomposition's
/// report lists the parts, their seam and the partition step, and the model keeps the hole.
fn dumbbell(path: &Path) {
    write_png(path, 160, 80, |x, y| {
        let d = |cx: f64, r: f64| ((x as f64 - cx).powi(2) + (y as f64 - 40.0).powi(2)).sqrt() < r;
        let hole = ((x as f64 - 40.0).powi(2) + (y as f64 - 40.0).powi(2)).sqrt() < 8.0;
        (d(40.0, 30.0) && !hole)
            || d(120.0, 30.0)
            || ((40..120).contains(&x) && (34..46).contains(&y))
    });
}

fn report(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap()
}

#[test]
fn report_lists_the_parts_of_a_partition_and_the_model_keeps_the_hole() {
    let tmp = tempfile::tempdir().unwrap();
    let mask = tmp.path().join("dumbbell.png");
    dumbbell(&mask);
    let out = tmp.path().join("out");
    let (mask_s, out_s) = (mask.to_str().unwrap(), out.to_str().unwrap());
    let o = neusoga(&["run", mask_s, "--out", out_s, "--segmenter", "parts"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r = report(&out);
    let seg = &r["segmentation"];
    assert_eq!(seg["backend"], "parts");
    assert_eq!(seg["partition"], true);
    let parts = seg["parts"].as_array().unwrap();
    assert!(parts.len() >= 2, "{seg}");
    let area: u64 = parts.iter().map(|p| p["area"].as_u64().unwrap()).sum();
    assert!(seg["seam_length"].as_f64().unwrap() > 5.0, "{seg}");
    assert!(seg["resolution"].is_object(), "{seg}");
    assert_eq!(
        seg["resolution"]["parts"].as_u64().unwrap() as usize,
        parts.len()
    );
    assert!(seg["steps"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| s["name"] == "partition_check"));
    assert_eq!(r["betti_observation"], r["betti_model"]);
    assert_eq!(r["betti_model"]["b1"], 1);
    // the parts' areas add up to the observation's
    let identity = tmp.path().join("identity");
    let o = neusoga(&["run", mask_s, "--out", identity.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let one = report(&identity);
    assert_eq!(
        one["segmentation"]["parts"][0]["area"].as_u64().unwrap(),
        area
    );
    assert!(one["segmentation"]["resolution"].is_null());
    // the composed model fits the observation as the one-part model does
    let (a, b) = (r["iou"].as_f64().unwrap(), one["iou"].as_f64().unwrap());
    assert!((a - b).abs() <= 0.002, "IoU {a} vs one part {b}");
}

#[cfg(feature = "sam")]
#[test]
fn sam_reuses_its_embedding_cache_across_runs() {
    let env = |v: &str| {
        std::env::var_os(v)
            .map(PathBuf::from)
            .filter(|p| p.is_file())
    };
    let (Some(_), Some(enc), Some(dec)) = (
        env("ORT_DYLIB_PATH"),
        env("NEUSOGA_SAM_ENCODER"),
        env("NEUSOGA_SAM_DECODER"),
    ) else {
        assert!(
            std::env::var_os("NEUSOGA_REQUIRE_SAM").is_none(),
            "NEUSOGA_REQUIRE_SAM is set but the SAM files are not"
        );
        eprintln!("skipped: no SAM runtime and models (eval \"$(bash scripts/fetch-sam.sh)\")");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let mask = tmp.path().join("dumbbell.png");
    dumbbell(&mask);
    let cache = tmp.path().join("cache");
    let mut steps = Vec::new();
    for k in 0..2 {
        let out = tmp.path().join(format!("out{k}"));
        let o = neusoga(&[
            "run",
            mask.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--segmenter",
            "sam",
            "--sam-encoder",
            enc.to_str().unwrap(),
            "--sam-decoder",
            dec.to_str().unwrap(),
            "--sam-cache",
            cache.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let r = report(&out);
        assert_eq!(r["segmentation"]["partition"], true);
        assert_eq!(r["betti_observation"], r["betti_model"]);
        let names: Vec<String> = r["segmentation"]["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["name"].as_str().unwrap().to_string())
            .collect();
        steps.push(names);
    }
    assert!(steps[0].contains(&"encoder".to_string()), "{steps:?}");
    assert!(steps[1].contains(&"cache_read".to_string()), "{steps:?}");
    assert!(!steps[1].contains(&"encoder".to_string()), "{steps:?}");
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 1);
}
