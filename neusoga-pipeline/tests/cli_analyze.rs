//! `neusoga analyze MODEL.json --out DIR`: the analysis.json that `neusoga run` writes, and
//! bad models refused with one line and exit 2.

mod cli_common;

use cli_common::{neusoga, stderr};

#[test]
fn analyze_reproduces_the_runs_analysis_json() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let o = neusoga(&["demo", "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = run.join("demo-bicycle");
    let written = std::fs::read_to_string(dir.join("analysis.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&written).unwrap();
    assert_eq!(v["format"], "neusoga-analysis/1");
    assert_eq!(v["invariants"]["betti"]["b1"], 15, "the bicycle's holes");
    // the congruent gaps between the spokes: one motif of holes
    let gaps = v["motifs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["holes"] == true)
        .map(|m| m["members"].as_array().unwrap().len())
        .max();
    assert!(gaps >= Some(7), "{}", v["motifs"]);
    let out = tmp.path().join("again");
    let model = dir.join("model.json");
    let o = neusoga(&[
        "analyze",
        model.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let again = std::fs::read_to_string(out.join("analysis.json")).unwrap();
    assert_eq!(again, written, "analyze and run agree to the byte");
    let svg = std::fs::read_to_string(out.join("analysis.svg")).unwrap();
    assert_eq!(
        svg,
        std::fs::read_to_string(dir.join("analysis.svg")).unwrap()
    );
    assert!(
        svg.starts_with("<svg") && svg.matches("<polygon").count() == 16,
        "the bicycle's rings"
    );
}

#[test]
fn bad_models_are_one_line_and_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        ("not json", "model JSON syntax error"),
        (
            r#"{"format": "neusoga/1", "kernel": {"degree": 3, "h": 1.0, "radius": 2.0}, "level": 0.5, "composition": "sum", "parts": []}"#,
            "the model has no parts",
        ),
    ];
    for (i, (text, expect)) in cases.iter().enumerate() {
        let path = tmp.path().join(format!("m{i}.json"));
        std::fs::write(&path, text).unwrap();
        let out = tmp.path().join(format!("o{i}"));
        let o = neusoga(&[
            "analyze",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(expect), "{err}");
        assert!(!out.join("analysis.json").exists());
    }
}

#[test]
fn compare_and_index_a_collection() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("demo");
    let o = neusoga(&["demo", "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let chair = run.join("demo-chair-xz/model.json");
    let same = neusoga(&["compare", chair.to_str().unwrap(), chair.to_str().unwrap()]);
    assert!(same.status.success(), "{}", stderr(&same));
    let v: serde_json::Value = serde_json::from_slice(&same.stdout).unwrap();
    assert!(v["iou"].as_f64().unwrap() > 0.999, "{v}");
    assert!(v["descriptor_distance"].as_f64().unwrap() < 1e-9, "{v}");
    let out = tmp.path().join("index");
    let o = neusoga(&[
        "index",
        run.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--k",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let idx: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("index.json")).unwrap()).unwrap();
    assert_eq!(idx["format"], "neusoga-index/1");
    let models = idx["models"].as_array().unwrap();
    assert_eq!(models.len(), 4, "the four demos");
    for m in models {
        assert_eq!(m["neighbours"].as_array().unwrap().len(), 2);
        assert_ne!(m["neighbours"][0]["path"], m["path"]);
    }
    let lone = neusoga(&[
        "index",
        chair.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(lone.status.code(), Some(2));
    assert!(stderr(&lone).contains("at least 2"), "{}", stderr(&lone));
}
