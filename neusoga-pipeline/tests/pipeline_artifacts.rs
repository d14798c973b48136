//! The files of a run: model.json reproduces field.npy, .npy headers are valid, model.svg is
//! well-formed XML, and with the part decomposition the parts' fields sum to the union's field.

use neusoga_areaspline::Composition;
use neusoga_areaspline::Model;
use neusoga_areaspline::{AreaSpline, Grid};
use neusoga_pipeline::artifacts::{read_npy_f32, read_npy_f64};
use neusoga_pipeline::demo;
use neusoga_pipeline::output::{world_model, OutputOptions, RunFiles};
use neusoga_pipeline::pipeline::PartsGeometry;
use neusoga_pipeline::{Pipeline, PipelineOptions};

/// A minimal XML well-formedness check: balanced, properly nested tags, quoted attributes, one
/// root element.
fn check_xml(s: &str) -> Result<(), String> {
    let mut stack: Vec<String> = Vec::new();
    let mut roots = 0;
    let mut rest = s;
    while let Some(i) = rest.find('<') {
        let text = &rest[..i];
        if stack.is_empty() && !text.trim().is_empty() {
            return Err(format!("text outside the root: {text:?}"));
        }
        if text.contains('&')
            && !(text.contains("&amp;") || text.contains("&lt;") || text.contains("&gt;"))
        {
            return Err("bare &".into());
        }
        rest = &rest[i..];
        let end = rest.find('>').ok_or("unterminated tag")?;
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or("close without open")?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name = body
            .split_whitespace()
            .next()
            .ok_or("empty tag")?
            .to_string();
        if !body.matches('"').count().is_multiple_of(2) {
            return Err(format!("unbalanced quotes in <{name}>"));
        }
        if stack.is_empty() {
            roots += 1;
        }
        if !self_closing {
            stack.push(name);
        }
    }
    if !stack.is_empty() {
        return Err(format!("unclosed {stack:?}"));
    }
    if roots != 1 {
        return Err(format!("{roots} root elements"));
    }
    Ok(())
}

#[test]
fn xml_checker_rejects_broken_documents() {
    assert!(check_xml("<a><b/></a>").is_ok());
    assert!(check_xml("<a><b></a>").is_err());
    assert!(check_xml("<a x=\"1></a>").is_err());
    assert!(check_xml("<a></a><b></b>").is_err());
}

#[test]
fn files_are_valid_and_model_reproduces_field() {
    let obs = demo::demo_observations(192).unwrap();
    for o in obs.iter().take(4) {
        let mut p = Pipeline::new(PipelineOptions::default());
        let a = p.run(o).unwrap();
        let files = RunFiles::build(
            o,
            &a,
            OutputOptions {
                world: false,
                reports_only: false,
            },
        )
        .unwrap();
        let get = |n: &str| {
            files
                .files
                .iter()
                .find(|(name, _)| name == n)
                .map(|(_, b)| b.clone())
                .unwrap_or_else(|| panic!("{n} missing"))
        };
        for n in [
            "model.json",
            "model.svg",
            "stages.png",
            "edt.npy",
            "field.npy",
            "topology.json",
            "report.json",
        ] {
            assert!(!get(n).is_empty(), "{n} empty");
        }
        // .npy headers.
        let (rows, cols) = o.mask.dim();
        for (n, descr) in [("edt.npy", "<f4"), ("field.npy", "<f8")] {
            let bytes = get(n);
            assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00", "{n}");
            let offset = 10 + usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
            assert_eq!(offset % 64, 0, "{n}");
            let header = std::str::from_utf8(&bytes[10..offset]).unwrap();
            for part in [
                format!("'descr': '{descr}'"),
                "'fortran_order': False".to_string(),
                format!("'shape': ({rows}, {cols})"),
            ] {
                assert!(header.contains(&part), "{n}: {header}");
            }
        }
        let field = read_npy_f64(&get("field.npy")).unwrap();
        assert_eq!(field, a.field);
        assert_eq!(read_npy_f32(&get("edt.npy")).unwrap(), a.edt);
        // model.json → field.
        let model = Model::from_json(std::str::from_utf8(&get("model.json")).unwrap()).unwrap();
        assert_eq!(model, a.model);
        let again = model.sample(&Grid::pixel_centers(cols, rows)).unwrap();
        let diff = again
            .iter()
            .zip(field.iter())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            diff <= 1e-12,
            "{}: model.json field differs by {diff}",
            o.source
        );
        // SVG.
        let svg = String::from_utf8(get("model.svg")).unwrap();
        check_xml(&svg).unwrap_or_else(|e| panic!("model.svg: {e}"));
        // PNG.
        let img = image::load_from_memory(&get("stages.png")).unwrap();
        assert!(img.width() >= 4 * cols as u32 && img.height() >= 2 * rows as u32);
        // JSON files parse and carry the DESIGN §5 keys.
        let report: serde_json::Value = serde_json::from_slice(&get("report.json")).unwrap();
        for k in [
            "input",
            "view",
            "width",
            "height",
            "segmenter",
            "betti_observation",
            "betti_model",
            "iou",
            "hausdorff",
            "mean_distance",
            "parts",
            "rings",
            "control_points",
            "compression",
            "kernel",
            "timings_ms",
        ] {
            assert!(report.get(k).is_some(), "report.json lacks {k}");
        }
        let topo: serde_json::Value = serde_json::from_slice(&get("topology.json")).unwrap();
        for k in ["betti", "euler", "components", "holes", "cores", "voids"] {
            assert!(topo.get(k).is_some(), "topology.json lacks {k}");
        }
    }
}

#[test]
fn world_units_keep_positive_outer_rings() {
    let obs = demo::demo_observations(128).unwrap();
    let o = &obs[0]; // chair mesh: a y-flipping frame
    assert!(o.frame.flips_orientation());
    let mut p = Pipeline::new(PipelineOptions::default());
    let a = p.run(o).unwrap();
    let m = world_model(&a.model, &o.frame).unwrap();
    assert!(m.image.is_none() && m.frame.is_none());
    let area: f64 = m
        .parts
        .iter()
        .flat_map(|p| &p.rings)
        .map(|r| neusoga_areaspline::shoelace(r))
        .sum();
    // The world model's field at a mapped point equals the pixel model's field there.
    let wf = m.field().unwrap();
    let pf = a.model.field().unwrap();
    use neusoga_areaspline::Field;
    for r in a.part_rings.iter().flatten().take(3) {
        let p = r[0] + (r[1] - r[0]) * 0.3;
        let (v1, v2) = (pf.value(p), wf.value(o.frame.apply(p)));
        assert!((v1 - v2).abs() < 1e-9, "{v1} vs {v2}");
    }
    let px_area: f64 = a
        .part_rings
        .iter()
        .flatten()
        .map(|r| neusoga_areaspline::shoelace(r))
        .sum();
    let det = o.frame.determinant().abs();
    assert!(area > 0.0);
    assert!(
        (area - px_area * det).abs() < 1e-9 * px_area * det,
        "{area} vs {}",
        px_area * det
    );
}

#[test]
fn partition_fields_sum_to_the_union_field() {
    let obs = demo::demo_observations(256).unwrap();
    let mut checked = 0;
    for o in &obs {
        let mut p = Pipeline::new(PipelineOptions::default())
            .with_segmenter(Box::new(neusoga_percept::PartSegmenter::default()));
        let a = p.run(o).unwrap();
        let PartsGeometry::Partition(pg) = &a.geometry else {
            eprintln!("{}: one part only", o.source);
            continue;
        };
        assert_eq!(a.composition, Composition::Sum);
        assert!(a.part_rings.len() >= 2);
        let (rows, cols) = o.mask.dim();
        let grid = Grid::pixel_centers(cols, rows);
        let kernel = a.splines[0].kernel().clone();
        let mut sum = ndarray::Array2::<f64>::zeros((rows, cols));
        for s in &a.splines {
            sum += &s.sample(&grid).unwrap();
        }
        let union = AreaSpline::new(pg.union.clone(), kernel)
            .unwrap()
            .sample(&grid)
            .unwrap();
        let diff = sum
            .iter()
            .zip(union.iter())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{}: {} parts, max |Σ parts − union| = {diff:e}",
            o.source,
            a.part_rings.len()
        );
        assert!(diff <= 1e-12, "{}: {diff}", o.source);
        let m = a.metrics.unwrap();
        eprintln!("{}: partition iou {:.4}", o.source, m.iou);
        // Measured at 256²: 0.989–0.994 (chair, lamp), 0.890 (bicycle, thin spokes).
        assert!(m.iou > 0.85, "{}: partition iou {}", o.source, m.iou);
        checked += 1;
    }
    assert!(
        checked >= 2,
        "only {checked} observations were split into parts"
    );
}

/// Panel 1 of `stages.png` shows the observation's RGB image when it has one, the mask otherwise.
#[test]
fn first_panel_shows_the_rgb_image() {
    let mut obs = demo::demo_observations(128).unwrap().remove(0);
    let (rows, cols) = obs.mask.dim();
    let img = image::RgbImage::from_fn(cols as u32, rows as u32, |x, y| {
        image::Rgb([(x * 2) as u8, (y * 2) as u8, 77])
    });
    obs.image = Some(img.clone());
    let a = Pipeline::new(PipelineOptions::default()).run(&obs).unwrap();
    let cv = neusoga_pipeline::render::stages(&a);
    // a pixel below the panel label, inside panel 1 (top-left, drawn at scale 1 for 128²,
    // `GAP` px from the canvas edge)
    let (x, y) = (100usize, 60usize);
    let g = neusoga_pipeline::render::GAP;
    assert_eq!(
        cv.get(x + g, y + g),
        Some(img.get_pixel(x as u32, y as u32).0)
    );
    // without the image the same pixel shows the mask (white or black)
    obs.image = None;
    let b = Pipeline::new(PipelineOptions::default()).run(&obs).unwrap();
    let px = neusoga_pipeline::render::stages(&b)
        .get(x + g, y + g)
        .unwrap();
    assert!(px == [255, 255, 255] || px == [0, 0, 0], "{px:?}");
}
