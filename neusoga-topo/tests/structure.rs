//! Cores, voids, medial axis, invariance, determinism, serialisation and bad input.

mod common;

use common::{annulus, brute_edt, discs, pic};
use ndarray::{Array2, ArrayView2};
use neusoga_topo::{
    analyze, extract_with, local_maxima, Connectivity, DefaultExtractor, MedialNodeKind, TopoError,
    Topology, TopologyExtractor, TopologyOptions,
};
use proptest::prelude::*;

fn topo(m: &Array2<bool>, opts: &TopologyOptions) -> Topology {
    let d = brute_edt(m);
    extract_with(m.view(), d.view(), opts).unwrap()
}

/// Whether `p` has no 8-neighbour with a greater value.
fn is_local_max(d: ArrayView2<f32>, p: [usize; 2]) -> bool {
    let (rows, cols) = d.dim();
    let v = d[[p[0], p[1]]];
    for r in p[0].saturating_sub(1)..(p[0] + 2).min(rows) {
        for c in p[1].saturating_sub(1)..(p[1] + 2).min(cols) {
            if d[[r, c]] > v {
                return false;
            }
        }
    }
    true
}

/// The brute-force EDT with the pixels just outside the image as background.
fn brute_edt_outside(m: &Array2<bool>) -> Array2<f32> {
    let (rows, cols) = m.dim();
    let mut padded = Array2::from_elem((rows + 2, cols + 2), false);
    padded.slice_mut(ndarray::s![1..=rows, 1..=cols]).assign(m);
    brute_edt(&padded)
        .slice(ndarray::s![1..=rows, 1..=cols])
        .to_owned()
}

fn check_invariants(m: &Array2<bool>, opts: &TopologyOptions) -> Result<Topology, TestCaseError> {
    let d = brute_edt(m);
    let t = extract_with(m.view(), d.view(), opts).unwrap();
    // a mask without background has an infinite EDT: its cores are measured to the outside of
    // the image (crate documentation)
    let d = if d.iter().any(|v| v.is_infinite()) {
        brute_edt_outside(m)
    } else {
        d
    };
    let lab = neusoga_topo::label(m.view(), opts.connectivity);
    for c in &t.cores {
        prop_assert!(m[[c.pixel[0], c.pixel[1]]]);
        prop_assert!(
            is_local_max(d.view(), c.pixel),
            "core {:?} is not a local max",
            c
        );
        prop_assert_eq!(c.radius, d[[c.pixel[0], c.pixel[1]]] as f64);
        prop_assert_eq!(
            lab.labels[[c.pixel[0], c.pixel[1]]] as usize,
            c.component + 1
        );
        prop_assert_eq!(c.center, [c.pixel[1] as f64 + 0.5, c.pixel[0] as f64 + 0.5]);
    }
    for (i, a) in t.cores.iter().enumerate() {
        for b in &t.cores[i + 1..] {
            if a.component != b.component {
                continue;
            }
            let dist =
                ((a.center[0] - b.center[0]).powi(2) + (a.center[1] - b.center[1]).powi(2)).sqrt();
            prop_assert!(dist >= opts.min_core_distance, "{:?} {:?} too close", a, b);
            if opts.suppress_inside_discs {
                prop_assert!(dist >= a.radius.max(b.radius), "{:?} inside {:?}", a, b);
            }
        }
    }
    for k in 0..t.components.len() {
        prop_assert!(t.cores_of(k).count() >= 1, "component {} has no core", k);
    }
    prop_assert_eq!(t.voids.len(), t.holes.len());
    let inv = m.mapv(|v| !v);
    let dc = brute_edt(&inv);
    for (j, v) in t.voids.iter().enumerate() {
        prop_assert_eq!(v.hole, j);
        prop_assert_eq!(lab.hole_labels[[v.pixel[0], v.pixel[1]]] as usize, j + 1);
        prop_assert_eq!(v.component, t.holes[j].component);
        // The deepest point of the hole.
        let deepest = lab
            .hole_labels
            .indexed_iter()
            .filter(|(_, &h)| h as usize == j + 1)
            .map(|((r, c), _)| dc[[r, c]])
            .fold(0.0f32, f32::max);
        prop_assert_eq!(v.radius, deepest as f64);
    }
    prop_assert_eq!(t.betti.b0, t.components.len());
    prop_assert_eq!(t.betti.b1, t.holes.len());
    prop_assert_eq!(t.euler, t.betti.b0 as i64 - t.betti.b1 as i64);
    // Deterministic.
    let again = extract_with(m.view(), d.view(), opts).unwrap();
    prop_assert_eq!(&again, &t);
    Ok(t)
}

fn disc_mask() -> impl Strategy<Value = Array2<bool>> {
    (
        10usize..40,
        10usize..40,
        proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, 1.0f64..9.0, any::<bool>()), 1..7),
    )
        .prop_map(|(rows, cols, ds)| {
            let mut m = Array2::from_elem((rows, cols), false);
            for (fx, fy, r, add) in ds {
                let one = discs(rows, cols, &[(fx * cols as f64, fy * rows as f64, r)]);
                m.zip_mut_with(&one, |a, &b| {
                    if b {
                        *a = add;
                    }
                });
            }
            m
        })
}

fn options() -> impl Strategy<Value = TopologyOptions> {
    (0.0f64..12.0, 0.0f64..0.5, any::<bool>(), any::<bool>()).prop_map(|(d, t, s, eight)| {
        TopologyOptions {
            min_core_distance: d,
            core_threshold: t,
            suppress_inside_discs: s,
            connectivity: if eight {
                Connectivity::Eight
            } else {
                Connectivity::Four
            },
            ..TopologyOptions::default()
        }
    })
}

/// Sorted (radius, component-area) signature of the cores: invariant under the symmetries of
/// the grid when no two candidates tie.
fn signature(t: &Topology) -> Vec<(u64, usize)> {
    let mut s: Vec<(u64, usize)> = t
        .cores
        .iter()
        .map(|c| (c.radius.to_bits(), t.components[c.component].area))
        .collect();
    s.sort_unstable();
    s
}

/// Found by `cores_and_voids_invariants`: a mask with no background pixel at all.
#[test]
fn invariants_without_background() {
    let m = Array2::from_elem((10, 10), true);
    for connectivity in [Connectivity::Four, Connectivity::Eight] {
        let opts = TopologyOptions {
            connectivity,
            min_core_distance: 0.0,
            core_threshold: 0.0,
            suppress_inside_discs: false,
            ..TopologyOptions::default()
        };
        let t = check_invariants(&m, &opts).unwrap();
        assert!(t.cores.iter().all(|c| c.radius == 5.0), "{:?}", t.cores);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]
    #[test]
    fn cores_and_voids_invariants(m in disc_mask(), opts in options()) {
        check_invariants(&m, &opts)?;
    }

    #[test]
    fn invariants_on_noise(v in proptest::collection::vec(proptest::bool::weighted(0.6), 144)) {
        let m = Array2::from_shape_vec((12, 12), v).unwrap();
        check_invariants(&m, &TopologyOptions::default())?;
    }

    #[test]
    fn transposition_and_rotation(m in disc_mask()) {
        let opts = TopologyOptions::default();
        let t = topo(&m, &opts);
        let tt = topo(&m.t().to_owned(), &opts);
        // rot90 (clockwise): new[r][c] = old[rows-1-c][r]
        let (rows, cols) = m.dim();
        let rot = Array2::from_shape_fn((cols, rows), |(r, c)| m[[rows - 1 - c, r]]);
        let tr = topo(&rot, &opts);
        for other in [&tt, &tr] {
            prop_assert_eq!(other.betti, t.betti);
            let mut a: Vec<usize> = t.components.iter().map(|c| c.area).collect();
            let mut b: Vec<usize> = other.components.iter().map(|c| c.area).collect();
            a.sort_unstable();
            b.sort_unstable();
            prop_assert_eq!(a, b);
            let mut va: Vec<u64> = t.voids.iter().map(|v| v.radius.to_bits()).collect();
            let mut vb: Vec<u64> = other.voids.iter().map(|v| v.radius.to_bits()).collect();
            va.sort_unstable();
            vb.sort_unstable();
            prop_assert_eq!(va, vb);
        }
        // Exact core positions are invariant when the maxima are strict and radii distinct
        // (otherwise raster-order tie-breaking is, by necessity, not symmetric).
        let d = brute_edt(&m);
        let peaks = local_maxima(d.view(), 0.0);
        let mut radii: Vec<u32> = peaks.iter().map(|p| p.value.to_bits()).collect();
        radii.sort_unstable();
        let distinct = radii.windows(2).all(|w| w[0] != w[1]);
        if distinct && peaks.iter().all(|p| p.plateau == 1) {
            prop_assert_eq!(signature(&tt), signature(&t));
            prop_assert_eq!(signature(&tr), signature(&t));
            let mut pa: Vec<[usize; 2]> = t.cores.iter().map(|c| [c.pixel[1], c.pixel[0]]).collect();
            let mut pb: Vec<[usize; 2]> = tt.cores.iter().map(|c| c.pixel).collect();
            pa.sort_unstable();
            pb.sort_unstable();
            prop_assert_eq!(pa, pb);
            let mut pa: Vec<[usize; 2]> =
                t.cores.iter().map(|c| [c.pixel[1], rows - 1 - c.pixel[0]]).collect();
            let mut pc: Vec<[usize; 2]> = tr.cores.iter().map(|c| c.pixel).collect();
            pa.sort_unstable();
            pc.sort_unstable();
            prop_assert_eq!(pa, pc);
        }
    }
}

#[test]
fn disc_has_one_core_at_its_centre() {
    let m = discs(41, 41, &[(20.5, 20.5, 15.0)]);
    let t = topo(&m, &TopologyOptions::default());
    assert_eq!(t.cores.len(), 1);
    assert_eq!(t.cores[0].pixel, [20, 20]);
    assert_eq!(t.cores[0].center, [20.5, 20.5]);
    assert!((t.cores[0].radius - 16.0).abs() < 1.01);
}

#[test]
fn plateau_yields_one_central_core() {
    // A 5-wide horizontal bar: the centre row is a plateau of equal maxima.
    let mut m = Array2::from_elem((9, 31), false);
    for r in 2..7 {
        for c in 2..29 {
            m[[r, c]] = true;
        }
    }
    let d = brute_edt(&m);
    let peaks = local_maxima(d.view(), 0.0);
    assert_eq!(peaks.len(), 1, "{peaks:?}");
    assert_eq!(peaks[0].pixel, [4, 15]);
    assert_eq!(peaks[0].value, 3.0);
    let opts = TopologyOptions {
        min_core_distance: 0.0,
        suppress_inside_discs: false,
        ..TopologyOptions::default()
    };
    let t = topo(&m, &opts);
    assert_eq!(t.cores.len(), 1);
    assert_eq!(t.cores[0].pixel, [4, 15]);
}

#[test]
fn dumbbell_has_two_cores_and_suppression_works() {
    // Two discs joined by a thin neck: a core in each disc.
    let mut m = discs(40, 80, &[(18.5, 20.5, 12.0), (61.5, 20.5, 12.0)]);
    for r in 19..22 {
        for c in 18..62 {
            m[[r, c]] = true;
        }
    }
    let t = topo(&m, &TopologyOptions::default());
    let big: Vec<_> = t.cores.iter().filter(|c| c.radius > 10.0).collect();
    assert_eq!(big.len(), 2, "{:?}", t.cores);
    assert_eq!(big[0].pixel, [20, 18]);
    assert_eq!(big[1].pixel, [20, 61]);
    // A huge threshold keeps only the deepest point of the component.
    let t1 = topo(
        &m,
        &TopologyOptions {
            core_threshold: 1.0,
            ..TopologyOptions::default()
        },
    );
    assert_eq!(t1.cores.len(), 2); // both discs have the same radius
    let t2 = topo(
        &m,
        &TopologyOptions {
            min_core_distance: 100.0,
            ..TopologyOptions::default()
        },
    );
    assert_eq!(t2.cores.len(), 1);
}

#[test]
fn every_component_keeps_a_core_even_tiny_ones() {
    let mut m = discs(50, 50, &[(25.5, 25.5, 18.0)]);
    m[[0, 0]] = true; // a single pixel far from the big disc
    m[[49, 48]] = true;
    m[[49, 49]] = true;
    let t = topo(&m, &TopologyOptions::default());
    assert_eq!(t.betti.b0, 3);
    for k in 0..3 {
        assert_eq!(t.cores_of(k).count(), 1, "{:?}", t.cores);
    }
    let single = t.cores.iter().find(|c| c.pixel == [0, 0]).unwrap();
    assert_eq!(single.radius, 1.0);
}

#[test]
fn annulus_void_at_centre_and_figure_eight_voids() {
    let a = annulus(41, 41, 20.5, 20.5, 7.0, 15.0);
    let t = topo(&a, &TopologyOptions::default());
    assert_eq!(t.voids.len(), 1);
    assert_eq!(t.voids[0].pixel, [20, 20]);
    assert_eq!(t.voids[0].hole, 0);
    assert_eq!(t.voids[0].component, 0);
    assert!((t.voids[0].radius - 7.0).abs() < 1.01);
    let m = pic(&[
        "...........",
        ".#########.",
        ".#...#...#.",
        ".#...#...#.",
        ".#...#...#.",
        ".#########.",
        "...........",
    ]);
    let t = topo(&m, &TopologyOptions::default());
    assert_eq!(t.voids.len(), 2);
    assert_eq!(t.voids[0].pixel, [3, 3]);
    assert_eq!(t.voids[1].pixel, [3, 7]);
    assert_eq!(t.voids[0].radius, 2.0);
}

#[test]
fn nested_rings_voids_have_their_parents() {
    let mut m = annulus(61, 61, 30.5, 30.5, 22.0, 28.0);
    m.zip_mut_with(&annulus(61, 61, 30.5, 30.5, 6.0, 12.0), |a, &b| *a |= b);
    let t = topo(&m, &TopologyOptions::default());
    assert_eq!(t.voids.len(), 2);
    assert_eq!(t.voids[0].component, 0);
    assert_eq!(t.voids[1].component, 1);
    assert_eq!(t.voids[1].pixel, [30, 30]);
    // The outer hole's void lies between the rings.
    let v = t.voids[0];
    let r = ((v.center[0] - 30.5).powi(2) + (v.center[1] - 30.5).powi(2)).sqrt();
    assert!((12.0..22.0).contains(&r), "{v:?}");
}

#[test]
fn all_background_is_an_empty_topology() {
    let m = Array2::from_elem((7, 9), false);
    let t = topo(&m, &TopologyOptions::default());
    assert_eq!(t.betti.b0, 0);
    assert!(t.components.is_empty() && t.holes.is_empty());
    assert!(t.cores.is_empty() && t.voids.is_empty());
    assert_eq!((t.width, t.height), (9, 7));
}

#[test]
fn bad_input_is_a_typed_error() {
    let m = Array2::from_elem((4, 5), true);
    let d = Array2::<f32>::zeros((5, 4));
    let e = extract_with(m.view(), d.view(), &TopologyOptions::default()).unwrap_err();
    assert!(matches!(e, TopoError::ShapeMismatch { .. }));
    assert!(
        e.to_string().contains("4×5") && e.to_string().contains("5×4"),
        "{e}"
    );
    let empty = Array2::from_elem((0, 3), true);
    let e = analyze(empty.view(), &TopologyOptions::default()).unwrap_err();
    assert!(e.to_string().contains("0×3"), "{e}");
    let bad = TopologyOptions {
        core_threshold: 1.5,
        ..TopologyOptions::default()
    };
    let e = analyze(m.view(), &bad).unwrap_err();
    assert!(e.to_string().contains("core_threshold") && e.to_string().contains("1.5"));
    let bad = TopologyOptions {
        min_core_distance: f64::NAN,
        ..TopologyOptions::default()
    };
    assert!(analyze(m.view(), &bad).is_err());
    let mut bad = TopologyOptions {
        medial_axis: true,
        ..TopologyOptions::default()
    };
    bad.medial.prune = -1.0;
    let e = analyze(m.view(), &bad).unwrap_err();
    assert!(e.to_string().contains("medial.prune"), "{e}");
}

#[test]
fn analyze_uses_the_edt_crate_and_matches_brute_force() {
    let mut m = annulus(50, 60, 30.5, 25.5, 6.0, 18.0);
    m.zip_mut_with(&discs(50, 60, &[(5.0, 5.0, 3.0)]), |a, &b| *a |= b);
    let opts = TopologyOptions::default();
    let a = analyze(m.view(), &opts).unwrap();
    let b = DefaultExtractor::new(opts)
        .extract(m.view(), brute_edt(&m).view())
        .unwrap();
    assert_eq!(a, b);
}

#[test]
fn json_has_the_design_fields() {
    let a = annulus(41, 41, 20.5, 20.5, 7.0, 15.0);
    let t = topo(&a, &TopologyOptions::default());
    let v: serde_json::Value = serde_json::from_str(&t.to_json().unwrap()).unwrap();
    assert_eq!(v["betti"]["b0"], 1);
    assert_eq!(v["betti"]["b1"], 1);
    assert_eq!(v["euler"], 0);
    assert_eq!(v["voids"][0]["center"][0], 20.5);
    assert_eq!(v["voids"][0]["hole"], 0);
    assert!(v["cores"][0]["radius"].as_f64().unwrap() > 3.0);
    assert_eq!(v["cores"][0]["component"], 0);
    assert!(v["components"][0]["area"].as_u64().unwrap() > 100);
    assert_eq!(v["holes"][0]["component"], 0);
    let back: Topology = serde_json::from_value(v).unwrap();
    assert_eq!(back, t);
}

fn medial(m: &Array2<bool>) -> neusoga_topo::MedialAxis {
    let opts = TopologyOptions {
        medial_axis: true,
        ..TopologyOptions::default()
    };
    topo(m, &opts).medial_axis.unwrap()
}

#[test]
fn medial_axis_of_a_bar_is_its_centre_line() {
    let mut m = Array2::from_elem((11, 40), false);
    for r in 2..9 {
        for c in 2..38 {
            m[[r, c]] = true;
        }
    }
    let ax = medial(&m);
    assert!(!ax.pixels.is_empty());
    assert!(ax.pixels.iter().all(|p| m[[p[0], p[1]]]));
    // The long horizontal branch runs along row 5.
    let on_row = ax.pixels.iter().filter(|p| p[0] == 5).count();
    assert!(
        on_row >= 25,
        "{on_row} pixels on the centre row: {:?}",
        ax.pixels
    );
    assert!(ax.nodes.iter().any(|n| n.kind == MedialNodeKind::End));
    let total: f64 = ax.edges.iter().map(|e| e.length).sum();
    assert!(total >= 25.0, "{total}");
}

#[test]
fn medial_axis_of_an_annulus_is_a_loop() {
    let a = annulus(41, 41, 20.5, 20.5, 8.0, 16.0);
    let ax = medial(&a);
    // A closed curve around the hole: no end points after pruning, radius ~ 4 everywhere.
    assert!(
        ax.nodes.iter().all(|n| n.kind != MedialNodeKind::End),
        "{:?}",
        ax.nodes
    );
    assert!(ax.pixels.len() > 50);
    for p in &ax.pixels {
        let r = ((p[1] as f64 + 0.5 - 20.5).powi(2) + (p[0] as f64 + 0.5 - 20.5).powi(2)).sqrt();
        assert!((10.0..=14.0).contains(&r), "{p:?} at {r}");
    }
    // Its skeleton encloses the hole: one hole left in the axis mask.
    let am = ax.mask(41, 41);
    assert_eq!(
        neusoga_topo::betti_numbers(am.view(), Connectivity::Eight).b1,
        1
    );
}

#[test]
fn medial_axis_of_a_one_pixel_stroke_is_the_stroke() {
    let m = pic(&["..........", ".########.", ".........."]);
    let ax = medial(&m);
    assert_eq!(ax.pixels.len(), 8, "{:?}", ax.pixels);
    assert_eq!(
        ax.nodes
            .iter()
            .filter(|n| n.kind == MedialNodeKind::End)
            .count(),
        2
    );
    assert_eq!(ax.edges.len(), 1);
}

#[test]
fn all_foreground_has_finite_cores_and_empty_axis() {
    let m = Array2::from_elem((9, 13), true);
    let opts = TopologyOptions {
        medial_axis: true,
        ..TopologyOptions::default()
    };
    let t = analyze(m.view(), &opts).unwrap();
    assert_eq!((t.betti.b0, t.betti.b1), (1, 0));
    assert_eq!(t.cores.len(), 1);
    // Measured to the outside of the image: the centre pixel, 5 px from the top and bottom.
    assert_eq!(t.cores[0].pixel, [4, 6]);
    assert_eq!(t.cores[0].radius, 5.0);
    assert!(t.medial_axis.as_ref().unwrap().pixels.is_empty());
    assert!(t.to_json().unwrap().contains("\"radius\": 5.0"));
}

#[test]
fn cores_with_labels_matches_extract() {
    let m = discs(40, 50, &[(12.0, 12.0, 8.0), (35.0, 25.0, 10.0)]);
    let d = brute_edt(&m);
    let opts = TopologyOptions::default();
    let lab = neusoga_topo::label(m.view(), opts.connectivity);
    let c = neusoga_topo::cores_with_labels(m.view(), d.view(), &lab, &opts).unwrap();
    assert_eq!(c, topo(&m, &opts).cores);
    let (c2, _) = neusoga_topo::cores(m.view(), d.view(), &opts).unwrap();
    assert_eq!(c, c2);
    let small = neusoga_topo::label(m.slice(ndarray::s![..10, ..]), opts.connectivity);
    assert!(neusoga_topo::cores_with_labels(m.view(), d.view(), &small, &opts).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]
    #[test]
    fn medial_axis_is_consistent(m in disc_mask()) {
        let ax = medial(&m);
        let set = ax.mask(m.nrows(), m.ncols());
        for p in &ax.pixels {
            prop_assert!(m[[p[0], p[1]]], "axis pixel {:?} off the mask", p);
        }
        for n in &ax.nodes {
            prop_assert!(!n.pixels.is_empty());
            for p in &n.pixels {
                prop_assert!(set[[p[0], p[1]]]);
            }
            prop_assert!(n.pixels.contains(&n.pixel));
        }
        for e in &ax.edges {
            prop_assert!(e.nodes[0] < ax.nodes.len() && e.nodes[1] < ax.nodes.len());
            prop_assert!(e.length >= 1.0);
            for p in &e.pixels {
                prop_assert!(set[[p[0], p[1]]]);
            }
        }
    }
}
