//! The exported evaluators agree with the Rust evaluation: C compiled with the system `cc`, the
//! Python module under `python3` and the ES module under `node`, at 10 000 random points, value
//! and gradient to 1e-12. A test whose tool is missing says so and passes.

mod export_common;

use export_common::{model, points};
use nalgebra::Point2;
use neusoga_areaspline::{export, Field, Language, Model};
use std::io::Write;
use std::process::{Command, Stdio};

/// Runs `cmd` with the points on stdin (`n` then `x y` lines) and reads `value gx gy` lines.
fn run(mut cmd: Command, pts: &[(f64, f64)]) -> Vec<[f64; 3]> {
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the evaluator");
    let mut input = format!("{}\n", pts.len());
    for (x, y) in pts {
        input.push_str(&format!("{x:?} {y:?}\n"));
    }
    // written from a thread: the evaluator's answers fill its stdout pipe meanwhile
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

fn check(model: &Model, got: &[[f64; 3]], pts: &[(f64, f64)], what: &str) {
    let f = model.field().unwrap();
    assert_eq!(got.len(), pts.len(), "{what}");
    let mut worst = 0.0f64;
    for (g, &(x, y)) in got.iter().zip(pts) {
        let p = Point2::new(x, y);
        let (v, d) = (f.value(p), f.gradient(p));
        for (a, b) in [(g[0], v), (g[1], d.x), (g[2], d.y)] {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst <= 1e-12, "{what}: largest difference {worst:e}");
}

fn have(tool: &str) -> bool {
    let ok = Command::new(tool)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!("skipped: `{tool}` is not installed");
    }
    ok
}

#[test]
fn c_agrees_with_rust() {
    if !have("cc") {
        return;
    }
    let pts = points();
    for d in [1, 3] {
        let m = model(d);
        let dir = tempfile::tempdir().unwrap();
        let src = dir.path().join("model.c");
        std::fs::write(&src, export(&m, Language::C).unwrap()).unwrap();
        let main = dir.path().join("main.c");
        std::fs::write(
            &main,
            "#include <stdio.h>\n#include \"model.c\"\nint main(void) { int n; if (scanf(\"%d\", &n) != 1) return 1;\n  for (int i = 0; i < n; i++) { double x, y, g[2]; if (scanf(\"%lf %lf\", &x, &y) != 2) return 1;\n    neusoga_gradient(x, y, g); printf(\"%.17g %.17g %.17g\\n\", neusoga_value(x, y), g[0], g[1]); }\n  return 0; }\n",
        )
        .unwrap();
        let exe = dir.path().join("eval");
        let o = Command::new("cc")
            .args(["-std=c99", "-O2", "-Wall", "-Werror", "-o"])
            .arg(&exe)
            .arg(&main)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "cc: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        check(
            &m,
            &run(Command::new(&exe), &pts),
            &pts,
            &format!("C, degree {d}"),
        );
    }
}

#[test]
fn python_agrees_with_rust() {
    if !have("python3") {
        return;
    }
    let pts = points();
    let m = model(3);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("neusoga_model.py"),
        export(&m, Language::Python).unwrap(),
    )
    .unwrap();
    let mut cmd = Command::new("python3");
    cmd.current_dir(dir.path()).args([
        "-c",
        "import sys, neusoga_model as m\nlines = sys.stdin.read().split('\\n')\nfor l in lines[1:int(lines[0]) + 1]:\n    x, y = map(float, l.split())\n    gx, gy = m.gradient(x, y)\n    print(repr(m.value(x, y)), repr(gx), repr(gy))\n",
    ]);
    check(&m, &run(cmd, &pts), &pts, "Python");
}

#[test]
fn javascript_agrees_with_rust() {
    if !have("node") {
        return;
    }
    let pts = points();
    let m = model(3);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("model.mjs"),
        export(&m, Language::Js).unwrap(),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("main.mjs"),
        "import { value, gradient } from './model.mjs';\nimport { readFileSync } from 'node:fs';\nconst lines = readFileSync(0, 'utf8').split('\\n');\nconst n = Number(lines[0]);\nconst out = [];\nfor (let i = 1; i <= n; i++) { const [x, y] = lines[i].split(' ').map(Number); const [gx, gy] = gradient(x, y); out.push(`${value(x, y)} ${gx} ${gy}`); }\nconsole.log(out.join('\\n'));\n",
    )
    .unwrap();
    let mut cmd = Command::new("node");
    cmd.arg(dir.path().join("main.mjs"));
    check(&m, &run(cmd, &pts), &pts, "JavaScript");
}

#[test]
fn unions_are_refused_by_name() {
    let mut m = model(3);
    m.composition = neusoga_areaspline::Composition::SmoothUnion;
    let e = export(&m, Language::C).unwrap_err();
    assert!(e.to_string().contains("smooth_union"), "{e}");
}
