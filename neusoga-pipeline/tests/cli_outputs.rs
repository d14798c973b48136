//! The output folders of `neusoga run`, `batch` and `demo`: published whole, holding exactly one
//! run's files; a folder of other files refused; inputs of one name in separate folders; the
//! umask's file modes; the job count bounded; SIGTERM leaves no staging folder.

use std::path::{Path, PathBuf};
use std::process::Command;

mod cli_common;

use cli_common::{neusoga, stderr};

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn square_png(path: &Path) {
    let img = image::GrayImage::from_fn(40, 40, |x, y| {
        image::Luma([if (8..32).contains(&x) && (10..30).contains(&y) {
            255
        } else {
            0
        }])
    });
    img.save(path).unwrap();
}

fn cloud(path: &Path) {
    let mut txt = String::new();
    for i in 0..30 {
        for j in 0..30 {
            txt.push_str(&format!(
                "{} {} {}\n",
                i as f64 / 30.0,
                j as f64 / 30.0,
                0.1
            ));
        }
    }
    std::fs::write(path, txt).unwrap();
}

#[test]
fn a_rerun_replaces_the_folder_whole_and_foreign_folders_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let c = d.join("chair.xyz");
    cloud(&c);
    let out = d.join("out");
    let run = |views: &str| {
        neusoga(&[
            "run",
            c.to_str().unwrap(),
            "--view",
            views,
            "--resolution",
            "64",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let o = run("xy;xz;yz");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(names(&out), [".neusoga-output", "xy", "xz", "yz"]);
    // one view now: the folder holds this run's files only, no stale view folders
    let o = run("xy");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(names(&out).contains(&"model.json".to_string()));
    assert!(!out.join("xz").exists() && !out.join("yz").exists());
    // nothing but the output folder and its lock beside it: no staging folders left
    let beside: Vec<String> = names(d)
        .into_iter()
        .filter(|n| n.contains("neusoga"))
        .collect();
    assert_eq!(beside, [".out.neusoga.lock"]);
    // a folder of one's own files is never replaced
    let mine = d.join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "keep").unwrap();
    let o = neusoga(&["run", c.to_str().unwrap(), "--out", mine.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no neusoga run wrote"),
        "{}",
        stderr(&o)
    );
    assert_eq!(names(&mine), ["notes.txt"]);
}

#[test]
fn batch_inputs_of_one_name_get_folders_of_their_own() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let inputs: Vec<PathBuf> = ["a", "b"]
        .iter()
        .map(|sub| {
            std::fs::create_dir(d.join(sub)).unwrap();
            let p = d.join(sub).join("chair.png");
            square_png(&p);
            p
        })
        .collect();
    let out = d.join("batch");
    let o = neusoga(&[
        "batch",
        inputs[0].to_str().unwrap(),
        inputs[1].to_str().unwrap(),
        inputs[1].to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        names(&out),
        [
            ".neusoga-output",
            "a_chair-image",
            "b_chair-1-image",
            "b_chair-image",
            "reports.jsonl",
            "summary.txt"
        ]
    );
    let jsonl = std::fs::read_to_string(out.join("reports.jsonl")).unwrap();
    assert_eq!(jsonl.lines().count(), 3);
    for bad in ["0", "100000"] {
        let o = neusoga(&[
            "batch",
            inputs[0].to_str().unwrap(),
            "--out",
            d.join("jobs").to_str().unwrap(),
            "--jobs",
            bad,
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("expected 1 to 256"), "{}", stderr(&o));
    }
}

#[test]
fn batch_shards_together_run_every_job_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let inputs: Vec<String> = (0..5)
        .map(|i| {
            let p = d.join(format!("m{i}.png"));
            square_png(&p);
            p.to_str().unwrap().to_string()
        })
        .collect();
    let folders = |out: &std::path::Path| -> Vec<String> {
        names(out)
            .into_iter()
            .filter(|n| n.ends_with("-image"))
            .collect()
    };
    let mut all = Vec::new();
    for i in 0..2 {
        let out = d.join(format!("shard-{i}"));
        let shard = format!("{i}/2");
        let mut args = vec!["batch"];
        args.extend(inputs.iter().map(String::as_str));
        args.extend(["--shard", &shard, "--out", out.to_str().unwrap()]);
        let o = neusoga(&args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        all.extend(folders(&out));
    }
    all.sort();
    let want: Vec<String> = (0..5).map(|i| format!("m{i}-image")).collect();
    assert_eq!(all, want);
    for bad in ["2/2", "1", "a/3", "0/0"] {
        let o = neusoga(&[
            "batch",
            &inputs[0],
            "--shard",
            bad,
            "--out",
            d.join("x").to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("invalid --shard"), "{}", stderr(&o));
    }
}

#[cfg(unix)]
#[test]
fn files_get_the_umask_mode_of_any_new_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mask = d.join("m.png");
    square_png(&mask);
    let out = d.join("out");
    let o = neusoga(&[
        "run",
        mask.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let f = d.join("g.npy");
    let o = neusoga(&[
        "eval",
        out.join("model.json").to_str().unwrap(),
        "--out",
        f.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // the mode a file and a folder created the usual way get under this process's umask
    let reference = d.join("reference");
    std::fs::write(&reference, "x").unwrap();
    let file_mode = std::fs::metadata(&reference).unwrap().permissions().mode() & 0o777;
    std::fs::create_dir(d.join("refdir")).unwrap();
    let dir_mode = std::fs::metadata(d.join("refdir"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    for p in [out.join("model.json"), out.join("field.npy"), f] {
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, file_mode, "{}", p.display());
    }
    let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, dir_mode);
}

#[cfg(unix)]
#[test]
fn sigterm_leaves_no_staging_folder() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // large enough that the run is still going when the signal comes
    let img = image::GrayImage::from_fn(2048, 2048, |x, y| {
        image::Luma([if (x / 7 + y / 5) % 3 == 0 { 255 } else { 0 }])
    });
    let mask = d.join("big.png");
    img.save(&mask).unwrap();
    let out = d.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_neusoga"))
        .args([
            "run",
            mask.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .spawn()
        .unwrap();
    let staging = || {
        names(d)
            .into_iter()
            .filter(|n| n.starts_with(".out.neusoga-") && n.ends_with(".tmp"))
            .count()
    };
    let t = std::time::Instant::now();
    while staging() == 0 && t.elapsed().as_secs() < 30 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    if status.success() {
        // the run finished before the signal: then it published, and left nothing either
        assert!(out.join("model.json").is_file());
    } else {
        assert_eq!(status.code(), Some(130), "{status:?}");
        assert!(!out.exists());
    }
    assert_eq!(staging(), 0, "{:?}", names(d));
}
