//! The fuzz targets of `fuzz/` on stable: every parser over bytes, driven by mutations of real
//! files (bit flips, bytes set to the parsers' delimiters, cuts, splices of another file, numbers
//! replaced by huge or invalid counts). Each case asserts what the fuzz targets assert: no panic;
//! an error that is typed, or a result that is valid (finite points, indices in range, masks of
//! the declared size); and a peak allocation proportional to the input (masks: to the declared
//! image size).
//!
//! `cargo test -p neusoga-pipeline --test fuzz_parsers` runs a fixed budget of cases (CI);
//! `NEUSOGA_FUZZ_CASES=N cargo test --release -p neusoga-pipeline --test fuzz_parsers -- --ignored`
//! runs N per seed (the long run before a release; docs/performance.md keeps its result). The
//! real files come from `../shared/data`; without it the built-in seeds alone are used.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use neusoga_areaspline::{Kernel, Model, ModelPart};
use neusoga_pipeline::observe::{
    parse_coco, parse_mask_image, parse_mesh, parse_points, Format, ObserveOptions,
};

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

#[expect(
    unsafe_code,
    reason = "a counting global allocator measures the parsers' peak allocation"
)]
// SAFETY: every call is forwarded to `System` with the same layout; the counters are plain
// atomics.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            let now = IN_USE.fetch_add(new_size, Ordering::Relaxed) + new_size;
            PEAK.fetch_max(now, Ordering::Relaxed);
            IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The peak of the bytes allocated while `f` runs, beyond those in use when it starts.
fn peak_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = IN_USE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let out = f();
    (out, PEAK.load(Ordering::Relaxed).saturating_sub(base))
}

/// Allocation allowed for parsing `len` bytes: a fixed part and a multiple of the input.
fn parse_budget(len: usize) -> usize {
    (8 << 20) + 48 * len
}

/// What is parsed: a format (or a model file) and its bytes.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Kind {
    Points(Format),
    Mesh(Format),
    Coco,
    Image,
    Model,
}

/// One case: parse, check the result, check the allocation. Returns whether it parsed.
fn check(kind: Kind, bytes: &[u8]) -> bool {
    let len = bytes.len();
    let (ok, peak) = peak_of(|| match kind {
        Kind::Points(f) => parse_points(bytes, f)
            .map(|pts| assert!(pts.iter().all(|p| p.iter().all(|v| v.is_finite()))))
            .is_ok(),
        Kind::Mesh(f) => parse_mesh(bytes, f)
            .map(|m| {
                assert!(m.vertices.iter().all(|p| p.iter().all(|v| v.is_finite())));
                assert!(m.triangles.iter().flatten().all(|&i| i < m.vertices.len()));
            })
            .is_ok(),
        Kind::Image => parse_mask_image(bytes, &ObserveOptions::default())
            .map(|m| assert!(m.nrows() <= 16384 && m.ncols() <= 16384))
            .is_ok(),
        Kind::Model => Model::from_json(&String::from_utf8_lossy(bytes))
            .map(|m| assert!(m.splines().is_ok()))
            .is_ok(),
        Kind::Coco => parse_coco(bytes).is_ok(),
    });
    if kind != Kind::Image {
        // an image's decoder may allocate its declared size, within ObserveOptions' limits
        assert!(
            peak <= parse_budget(len),
            "{kind:?}: {peak} bytes allocated for {len} bytes of input"
        );
    }
    if kind == Kind::Coco && ok {
        check_coco_masks(bytes);
    }
    ok
}

/// The first annotations' masks: of the image's size, allocating about that.
fn check_coco_masks(bytes: &[u8]) {
    let Ok(coco) = parse_coco(bytes) else {
        return;
    };
    for a in coco.annotations.iter().take(3) {
        let size = coco.image(a.image_id).map(|i| (i.height, i.width));
        let (mask, peak) = peak_of(|| coco.mask("<memory>".as_ref(), a));
        if let (Ok(m), Some((h, w))) = (mask, size) {
            assert_eq!(m.dim(), (h, w));
            assert!(
                peak <= (1 << 20) + 2 * h * w + 64 * bytes.len(),
                "mask: {peak} bytes"
            );
        }
    }
}

/// A small deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Bytes the parsers treat specially.
const DELIMITERS: &[u8] = b"\0\xff-+.e9 \n\r\t,\"[]{}:#";

/// Numbers that stress counts and sizes.
const HUGE: &[&str] = &[
    "4294967295",
    "18446744073709551615",
    "99999999999999999999999",
    "-1",
    "1e308",
    "nan",
    "0",
];

/// One mutation of `bytes`; `other` is another seed to splice from.
fn mutate(rng: &mut Rng, bytes: &mut Vec<u8>, other: &[u8]) {
    if bytes.is_empty() {
        bytes.extend_from_slice(&other[..other.len().min(64)]);
        return;
    }
    let at = rng.below(bytes.len());
    match rng.below(6) {
        0 => bytes[at] ^= 1 << rng.below(8),
        1 => bytes[at] = DELIMITERS[rng.below(DELIMITERS.len())],
        2 => bytes.truncate(at),
        3 => {
            let from = rng.below(other.len());
            let n = rng.below(256).min(other.len() - from);
            bytes.splice(at..at, other[from..from + n].iter().copied());
        }
        4 => {
            // a run of the file's own bytes repeated (long lines, repeated elements)
            let n = rng.below(64).min(bytes.len() - at);
            let run: Vec<u8> = bytes[at..at + n].to_vec();
            for _ in 0..rng.below(8) {
                bytes.splice(at..at, run.iter().copied());
            }
        }
        _ => {
            // the next number replaced by a huge or invalid one
            if let Some(start) = (at..bytes.len()).find(|&i| bytes[i].is_ascii_digit()) {
                let end = (start..bytes.len())
                    .find(|&i| !bytes[i].is_ascii_digit())
                    .unwrap_or(bytes.len());
                let n = HUGE[rng.below(HUGE.len())].bytes();
                bytes.splice(start..end, n);
            }
        }
    }
}

/// A binary little-endian PLY of `mesh`'s vertices and faces.
fn binary_ply(mesh: &neusoga_pipeline::observe::Mesh) -> Vec<u8> {
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.vertices.len(),
        mesh.triangles.len()
    )
    .into_bytes();
    for p in &mesh.vertices {
        for v in p.iter() {
            out.extend_from_slice(&(*v as f32).to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        out.push(3);
        for &i in t {
            out.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    out
}

/// A model.json of two parts.
fn model_json() -> Vec<u8> {
    let p = |x: f64, y: f64| nalgebra::Point2::new(x, y);
    let parts = vec![
        ModelPart {
            id: 0,
            rings: vec![vec![p(1.0, 1.0), p(9.0, 1.5), p(8.0, 9.0), p(1.5, 8.0)]],
        },
        ModelPart {
            id: 3,
            rings: vec![vec![p(12.0, 2.0), p(20.0, 2.0), p(16.0, 10.0)]],
        },
    ];
    Model::new(Kernel::new(3, 1.0).unwrap(), parts)
        .to_json()
        .into_bytes()
}

/// The seeds: small built-in files of every kind, and real files where the data folder is.
fn seeds() -> Vec<(Kind, Vec<u8>)> {
    let mut out = vec![
        (Kind::Points(Format::Xyz), b"0 0 0\n1 2 3\n4 5 6\n".to_vec()),
        (
            Kind::Mesh(Format::Obj),
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
        ),
        (Kind::Model, model_json()),
    ];
    let Some(dir) = common::data_dir() else {
        return out;
    };
    let read = |p: &str| std::fs::read(dir.join(p)).ok();
    if let Some(txt) = read("modelnet40/chair/chair_0001.txt") {
        // a real file's first lines: the parse stays quick
        let cut = txt
            .iter()
            .take(6000)
            .rposition(|&b| b == b'\n')
            .unwrap_or(0);
        out.push((Kind::Points(Format::ModelNetTxt), txt[..=cut].to_vec()));
    }
    if let Some(off) = read("modelnet40/stool/stool_0002.off") {
        if let Ok(mesh) = parse_mesh(&off, Format::Off) {
            out.push((Kind::Mesh(Format::Ply), binary_ply(&mesh)));
        }
        out.push((Kind::Mesh(Format::Off), off));
    }
    if let Some(coco) = read("coco/COCO-MINI/instances_val2017.json") {
        out.push((Kind::Coco, coco));
    }
    let images = dir.join("coco/images/val2017");
    if let Some(first) = std::fs::read_dir(images).ok().and_then(|d| {
        let mut v: Vec<_> = d.flatten().map(|e| e.path()).collect();
        v.sort();
        v.into_iter().next()
    }) {
        if let Ok(jpg) = std::fs::read(first) {
            out.push((Kind::Image, jpg));
        }
    }
    out
}

/// `cases` mutated cases per seed; prints how many parsed.
fn run(cases: usize) {
    let seeds = seeds();
    for (k, (kind, seed)) in seeds.iter().enumerate() {
        assert!(check(*kind, seed), "the seed {kind:?} does not parse");
        let other = &seeds[(k + 1) % seeds.len()].1;
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ (k as u64 + 1));
        // the large real files get fewer cases (their parse costs milliseconds)
        let n = if seed.len() > 100_000 {
            cases / 8
        } else {
            cases
        }
        .max(1);
        let mut parsed = 0;
        for _ in 0..n {
            let mut bytes = seed.clone();
            for _ in 0..1 + rng.below(4) {
                mutate(&mut rng, &mut bytes, other);
            }
            parsed += usize::from(check(*kind, &bytes));
        }
        println!(
            "{kind:?} ({} bytes): {n} mutations, {parsed} parsed",
            seed.len()
        );
    }
}

#[test]
fn mutated_real_files_give_typed_errors_or_valid_results() {
    run(160);
}

#[test]
#[ignore = "the long run before a release: NEUSOGA_FUZZ_CASES per seed"]
fn long_run() {
    let cases = std::env::var("NEUSOGA_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    run(cases);
}
