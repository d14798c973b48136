//! `neusoga export MODEL.json --lang …`: the evaluator on stdout or in a file; a union model
//! or an unknown language refused with one line and exit 2.

mod cli_common;

use cli_common::{neusoga, stderr};

#[test]
fn export_writes_each_language_and_refuses_unions() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("demo");
    let o = neusoga(&["demo", "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let model = run.join("demo-lamp-xz/model.json");
    let m = model.to_str().unwrap();
    let o = neusoga(&["export", m, "--lang", "c"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("double neusoga_value(double x, double y)"));
    for (lang, needle) in [
        ("python", "def value(x, y):"),
        ("js", "export function value(x, y)"),
        ("glsl", "float neusoga_value(vec2 p)"),
        ("wgsl", "fn neusoga_value(p: vec2<f32>) -> f32"),
    ] {
        let file = tmp.path().join(format!("model.{lang}"));
        let o = neusoga(&["export", m, "--lang", lang, "--out", file.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            std::fs::read_to_string(&file).unwrap().contains(needle),
            "{lang}"
        );
    }
    let text = std::fs::read_to_string(&model).unwrap();
    let union = tmp.path().join("union.json");
    std::fs::write(
        &union,
        text.replace(
            "\"composition\": \"sum\"",
            "\"composition\": \"smooth_union\"",
        ),
    )
    .unwrap();
    let o = neusoga(&["export", union.to_str().unwrap(), "--lang", "c"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("only sum is exported"),
        "{}",
        stderr(&o)
    );
    assert_eq!(stderr(&o).trim().lines().count(), 1);
}
