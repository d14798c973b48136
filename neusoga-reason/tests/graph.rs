//! The structure graph: boundaries, holes, parts in holes, shared seams, mirrored parts and
//! motifs.

use nalgebra::Point2;
use neusoga_areaspline::{Kernel, Model, ModelPart};
use neusoga_reason::{analyze, AnalysisOptions, Graph};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn has(g: &Graph, a: &str, b: &str, relation: &str) -> Option<f64> {
    g.edges
        .iter()
        .find(|e| e.a == a && e.b == b && e.relation == relation)
        .map(|e| e.value)
}

#[test]
fn a_partition_with_a_hole_and_an_island() {
    // two squares sharing the edge x = 100 (a partition), the left one with a square hole that
    // holds a small island part
    let left = vec![
        p(20.0, 20.0),
        p(100.0, 20.0),
        p(100.0, 180.0),
        p(20.0, 180.0),
    ];
    let right = vec![
        p(100.0, 20.0),
        p(180.0, 20.0),
        p(180.0, 180.0),
        p(100.0, 180.0),
    ];
    let hole = vec![p(40.0, 60.0), p(40.0, 140.0), p(80.0, 140.0), p(80.0, 60.0)];
    let island = vec![p(50.0, 90.0), p(70.0, 90.0), p(70.0, 110.0), p(50.0, 110.0)];
    let model = Model::new(
        Kernel::new(3, 1.0).unwrap(),
        vec![
            ModelPart {
                id: 0,
                rings: vec![left, hole],
            },
            ModelPart {
                id: 1,
                rings: vec![right],
            },
            ModelPart {
                id: 2,
                rings: vec![island],
            },
        ],
    );
    let a = analyze(&model, &AnalysisOptions::DEFAULT).unwrap();
    let g = &a.graph;
    assert_eq!(g.nodes.len(), 3 + 4);
    assert_eq!(has(g, "p0", "p1", "adjacent"), Some(160.0));
    assert_eq!(has(g, "p0", "p0r1", "contains"), Some(3200.0));
    assert_eq!(has(g, "p0r1", "p2", "contains"), Some(400.0));
    assert_eq!(has(g, "p1r0", "p1", "boundary"), Some(480.0));
    assert!(has(g, "p0", "p2", "adjacent").is_none());
}

#[test]
fn mirrored_parts_and_motifs_are_linked() {
    // two triangles mirrored about x = 100, apart: the whole has the vertical axis
    let t1 = vec![p(20.0, 40.0), p(80.0, 60.0), p(30.0, 150.0)];
    let t2: Vec<Point2<f64>> = t1.iter().rev().map(|q| p(200.0 - q.x, q.y)).collect();
    let model = Model::new(
        Kernel::new(3, 1.0).unwrap(),
        vec![
            ModelPart {
                id: 0,
                rings: vec![t1],
            },
            ModelPart {
                id: 1,
                rings: vec![t2],
            },
        ],
    );
    let a = analyze(&model, &AnalysisOptions::DEFAULT).unwrap();
    assert_eq!(a.symmetry.reflections.len(), 1, "{:?}", a.symmetry);
    let axis = has(&a.graph, "p0", "p1", "mirror").expect("the mirror edge");
    assert!((axis - 90.0).abs() < 0.1, "{axis}");
    assert_eq!(a.motifs.len(), 1);
    assert!(a.motifs[0].members[1].reflected);
    let r = has(&a.graph, "p0r0", "p1r0", "same_motif")
        .or_else(|| has(&a.graph, "p1r0", "p0r0", "same_motif"))
        .expect("the motif edge");
    assert!(r < 0.5, "{r}");
}

#[test]
fn the_svg_draws_the_axes_the_centre_and_the_motifs() {
    let sq = |x: f64, y: f64| {
        vec![
            p(x, y),
            p(x + 30.0, y),
            p(x + 30.0, y + 30.0),
            p(x, y + 30.0),
        ]
    };
    let model = Model::new(
        Kernel::new(3, 1.0).unwrap(),
        vec![
            ModelPart {
                id: 0,
                rings: vec![sq(10.0, 10.0)],
            },
            ModelPart {
                id: 1,
                rings: vec![sq(60.0, 10.0)],
            },
        ],
    );
    let a = analyze(&model, &AnalysisOptions::DEFAULT).unwrap();
    let svg = neusoga_reason::svg::to_svg(&a, &model);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    let dashed = svg.matches("stroke-dasharray").count();
    assert_eq!(dashed, a.symmetry.reflections.len());
    assert_eq!(a.symmetry.rotation.order, Some(2), "{:?}", a.symmetry);
    assert_eq!(svg.matches("<polygon").count(), 2);
    assert_eq!(
        svg.matches("fill=\"#e6194b\"").count(),
        2,
        "both squares in the first motif"
    );
    assert!(svg.contains(">2</text>"));
}
