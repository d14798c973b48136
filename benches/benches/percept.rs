//! neusoga-percept benchmarks: the part decomposition, and (with `--features sam`) the SAM
//! encoder, one decoder call, and a whole 10-core observation (exactly one encoder run).
//!
//! `cargo bench -p neusoga-benches --bench percept` (part decomposition only);
//! `eval "$(bash scripts/fetch-sam.sh)" && cargo bench -p neusoga-benches --bench percept --features sam`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use ndarray::Array2;
use neusoga_benches::masks;
use neusoga_percept::{PartSegmenter, Prompt, Scene, Segmenter};

/// Up to `max` cores: EDT maxima, greedily, each farther than the sum of radii from the others.
fn cores(edt: &Array2<f32>, max: usize) -> Vec<Prompt> {
    let mut px: Vec<((usize, usize), f32)> = edt
        .indexed_iter()
        .filter(|(_, &d)| d >= 3.0)
        .map(|(i, &d)| (i, d))
        .collect();
    px.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut out: Vec<Prompt> = Vec::new();
    for ((r, c), d) in px {
        let p = Prompt::at_pixel(r, c, f64::from(d));
        let far = out.iter().all(|q| {
            let (dx, dy) = (q.center[0] - p.center[0], q.center[1] - p.center[1]);
            (dx * dx + dy * dy).sqrt() > q.radius + p.radius
        });
        if far {
            out.push(p);
            if out.len() == max {
                break;
            }
        }
    }
    out
}

fn parts(c: &mut Criterion) {
    let mut g = c.benchmark_group("percept/parts");
    for n in [256usize, 512, 1024] {
        let mask = masks::blob(n, n, 7);
        let edt = neusoga_edt::distance_transform(mask.view());
        let prompts = cores(&edt, 10);
        let scene = Scene::new(mask.view())
            .with_prompts(&prompts, &[])
            .with_distance(edt.view());
        let mut seg = PartSegmenter::default();
        g.bench_function(format!("blob_{n}x{n}_10_cores"), |b| {
            b.iter(|| black_box(seg.segment(black_box(&scene)).expect("segment")))
        });
    }
    g.finish();
}

#[cfg(feature = "sam")]
fn sam(c: &mut Criterion) {
    use neusoga_percept::{SamOptions, SamSegmenter};
    use std::path::PathBuf;
    let cache = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.cache/sam"));
    let pick = |var: &str, name: &str| {
        std::env::var_os(var)
            .map(PathBuf::from)
            .unwrap_or_else(|| cache.join(name))
    };
    let (rt, enc, dec) = (
        pick("ORT_DYLIB_PATH", "libonnxruntime.so"),
        pick("NEUSOGA_SAM_ENCODER", "encoder.onnx"),
        pick("NEUSOGA_SAM_DECODER", "sam.onnx"),
    );
    let opts = SamOptions {
        runtime: Some(rt),
        ..SamOptions::default()
    };
    let mut sam = match SamSegmenter::from_files(&enc, &dec, opts) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("skipping the SAM benchmarks: {e}");
            return;
        }
    };
    let mask = masks::blob(512, 512, 7);
    let edt = neusoga_edt::distance_transform(mask.view());
    let prompts = cores(&edt, 10);
    assert_eq!(prompts.len(), 10, "the benchmark mask has 10 cores");
    let image = neusoga_percept::sam::render_mask(mask.view());
    let scene = Scene::new(mask.view()).with_prompts(&prompts, &[]);
    let mut g = c.benchmark_group("percept/sam");
    g.sample_size(10);
    g.bench_function("encoder_512x512", |b| {
        b.iter(|| black_box(sam.embed(black_box(&image)).expect("embed")))
    });
    let emb = sam.embed(&image).expect("embed");
    g.bench_function("decoder_one_core", |b| {
        b.iter(|| black_box(sam.decode(&emb, &[prompts[0].center], &[]).expect("decode")))
    });
    g.bench_function("segment_10_cores", |b| {
        b.iter(|| {
            sam.clear_cache();
            let before = sam.encoder_runs();
            let seg = sam.segment(black_box(&scene)).expect("segment");
            assert_eq!(sam.encoder_runs(), before + 1, "exactly one encoder run");
            black_box(seg)
        })
    });
    g.finish();
}

#[cfg(not(feature = "sam"))]
fn sam(_: &mut Criterion) {
    eprintln!("SAM benchmarks need `--features sam`");
}

criterion_group!(benches, parts, sam);
criterion_main!(benches);
