//! Times the SAM backend: encoder, one decoder call, and a 10-core observation (one encoder run).
//!
//! `eval "$(bash scripts/fetch-sam.sh)" && cargo run --release -p neusoga-benches --features sam --example sam_timing`
//! (the ONNX work runs in the ONNX Runtime library, so the dev profile gives the same times).

#[cfg(feature = "sam")]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    use ndarray::Array2;
    use neusoga_percept::{Prompt, SamOptions, SamSegmenter, Scene, Segmenter};
    use std::time::Instant;

    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(3);
    let mut sam = SamSegmenter::from_env(SamOptions::default())?;
    // Ten discs of radius 18 in a 500×200 observation, one core each.
    let (h, w) = (200usize, 500usize);
    let cores: Vec<Prompt> = (0..10)
        .map(|k| {
            Prompt::new(
                25.0 + 50.0 * k as f64,
                if k % 2 == 0 { 60.0 } else { 140.0 },
                18.0,
            )
        })
        .collect();
    let mask = Array2::from_shape_fn((h, w), |(r, c)| {
        cores.iter().any(|p| {
            let (dx, dy) = (c as f64 + 0.5 - p.center[0], r as f64 + 0.5 - p.center[1]);
            dx * dx + dy * dy <= 18.0 * 18.0
        })
    });
    let image = neusoga_percept::sam::render_mask(mask.view());
    let scene = Scene::new(mask.view()).with_prompts(&cores, &[]);
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (mut enc, mut dec, mut seg) = (Vec::new(), Vec::new(), Vec::new());
    let mut calls = 0;
    let mut emb = sam.embed(&image)?; // warm-up
    for _ in 0..runs {
        let t = Instant::now();
        emb = sam.embed(&image)?;
        enc.push(t.elapsed().as_secs_f64());
    }
    for k in 0..runs.max(1) * 3 {
        let t = Instant::now();
        let _ = sam.decode(&emb, &[cores[k % 10].center], &[])?;
        dec.push(t.elapsed().as_secs_f64());
    }
    for _ in 0..runs {
        sam.clear_cache();
        let (e0, d0) = (sam.encoder_runs(), sam.decoder_runs());
        let t = Instant::now();
        let out = sam.segment(&scene)?;
        seg.push(t.elapsed().as_secs_f64());
        calls = sam.decoder_runs() - d0;
        assert_eq!(sam.encoder_runs(), e0 + 1, "exactly one encoder run");
        assert_eq!(out.parts.len(), 10);
    }
    let (e, d, s) = (median(enc), median(dec), median(seg));
    println!("encoder (1024² input)        median {:.3} s over {runs}", e);
    println!(
        "decoder (one core)           median {:.3} s over {}",
        d,
        runs.max(1) * 3
    );
    println!(
        "segment, 10 cores, 1 encoder median {:.3} s over {runs} ({calls} decoder runs)",
        s
    );
    println!(
        "goal: < encoder + 10 × decoder = {:.3} s -> {}",
        e + 10.0 * d,
        if s < e + 10.0 * d { "met" } else { "NOT met" }
    );
    Ok(())
}

#[cfg(not(feature = "sam"))]
fn main() {
    eprintln!("this example needs --features sam");
}
