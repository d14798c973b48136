//! Partitions: shared arcs, exact additivity, simple non-crossing rings.

use std::collections::HashMap;

use nalgebra::Point2;
use ndarray::Array2;
use neusoga_scalespace::{
    abstract_mask, abstract_partition, abstract_partition_within, rings_conflict, signed_area,
    trace_partition, GeometryOptions, PartitionGeometry,
};
use proptest::prelude::*;

type Edge = ((u64, u64), (u64, u64));

fn key(p: Point2<f64>) -> (u64, u64) {
    (p.x.to_bits(), p.y.to_bits())
}

/// Directed edge multiset of a set of rings.
fn edges<'a>(rings: impl IntoIterator<Item = &'a Vec<Point2<f64>>>) -> HashMap<Edge, i64> {
    let mut m = HashMap::new();
    for r in rings {
        let n = r.len();
        for i in 0..n {
            *m.entry((key(r[i]), key(r[(i + 1) % n]))).or_insert(0) += 1;
        }
    }
    m
}

/// Net edge count: forward minus reverse occurrences, normalised per undirected edge.
fn net(m: &HashMap<Edge, i64>) -> HashMap<Edge, i64> {
    let mut out = HashMap::new();
    for (&(a, b), &c) in m {
        let (k, s) = if a <= b { ((a, b), 1) } else { ((b, a), -1) };
        *out.entry(k).or_insert(0) += s * c;
    }
    out.retain(|_, v| *v != 0);
    out
}

fn check(labels: &Array2<u32>, opts: &GeometryOptions) -> PartitionGeometry {
    let g = abstract_partition(labels.view(), opts).unwrap();
    let k = labels.iter().copied().max().unwrap_or(0) as usize;
    assert_eq!(g.parts.len(), k);
    // exact additivity of the edge multisets: sum over parts == union
    let parts_net = net(&edges(g.parts.iter().flatten()));
    let union_net = net(&edges(g.union.iter()));
    assert_eq!(
        parts_net, union_net,
        "parts' edges minus shared pairs must equal the union's edges"
    );
    let sum: f64 = g.parts.iter().flatten().map(|r| signed_area(r)).sum();
    let uni: f64 = g.union.iter().map(|r| signed_area(r)).sum();
    assert!(
        (sum - uni).abs() <= 1e-9 * uni.abs().max(1.0),
        "areas {sum} vs {uni}"
    );
    // shared arcs: used once forward and once reversed
    let mut uses: HashMap<usize, Vec<(u32, bool)>> = HashMap::new();
    for (p, rings) in g.part_rings.iter().enumerate() {
        for r in rings {
            for &(a, rev) in &r.arcs {
                uses.entry(a).or_default().push((p as u32 + 1, rev));
            }
        }
    }
    for (a, u) in &uses {
        let arc = &g.network.arcs[*a];
        if arc.right != 0 {
            assert_eq!(u.len(), 2, "interior arc {a} used by both parts");
            assert!(u.contains(&(arc.left, false)) && u.contains(&(arc.right, true)));
        } else {
            assert_eq!(u, &vec![(arc.left, false)]);
        }
    }
    // simple, non-crossing rings per part and for the union
    for (p, rings) in g.parts.iter().enumerate() {
        assert!(!rings_conflict(rings), "part {} rings conflict", p + 1);
        for r in rings {
            assert!(r.len() >= 3);
        }
    }
    assert!(!rings_conflict(&g.union), "union rings conflict");
    // rings of different parts never cross: all rings of two parts together conflict only by
    // shared edges, so check the arcs instead via the union of all parts' boundaries
    g
}

#[test]
fn four_quadrants_of_a_disc() {
    let labels = Array2::from_shape_fn((120, 120), |(r, c)| {
        let (y, x) = (r as f64 - 59.5, c as f64 - 59.5);
        if x * x + y * y < 50.0 * 50.0 {
            1 + (r >= 60) as u32 * 2 + (c >= 60) as u32
        } else {
            0
        }
    });
    let g = check(&labels, &GeometryOptions::default());
    assert_eq!(g.union.len(), 1);
    for p in &g.parts {
        assert_eq!(p.len(), 1);
        assert!(signed_area(&p[0]) > 0.0);
    }
    // one junction in the centre plus four on the outline
    assert_eq!(g.network.junctions.len(), 5);
}

#[test]
fn nested_parts_and_holes() {
    // part 2 is an island inside part 1, which has a hole (label 0) too
    let labels = Array2::from_shape_fn((80, 80), |(r, c)| {
        let d = (r as i64 - 40).abs().max((c as i64 - 40).abs());
        if d < 8 {
            2
        } else if (15..35).contains(&r) && (55..70).contains(&c) {
            0
        } else if d < 36 {
            1
        } else {
            0
        }
    });
    let g = check(&labels, &GeometryOptions::default());
    assert_eq!(g.parts[0].len(), 3, "outer, hole around part 2, real hole");
    assert_eq!(g.parts[1].len(), 1);
    assert_eq!(g.union.len(), 2);
}

#[test]
fn checkerboard_and_junction_corners() {
    let labels = ndarray::array![[1, 2, 0, 0], [2, 1, 0, 3], [0, 0, 3, 0], [4, 4, 0, 0]];
    let g = check(
        &labels,
        &GeometryOptions {
            min_ring_area: 0.0,
            min_ring_length: 0.0,
            ..Default::default()
        },
    );
    assert_eq!(g.parts.len(), 4);
    let net = trace_partition(labels.view());
    let total: usize = net
        .arcs
        .iter()
        .map(|a| a.points.len() - if a.closed { 0 } else { 2 })
        .sum();
    // every boundary pixel edge in exactly one arc
    let mut count = 0;
    let (rows, cols) = labels.dim();
    let at = |r: i64, c: i64| {
        if r < 0 || c < 0 || r >= rows as i64 || c >= cols as i64 {
            0
        } else {
            labels[[r as usize, c as usize]]
        }
    };
    for r in -1..=rows as i64 {
        for c in -1..=cols as i64 {
            if at(r, c) != at(r, c + 1) {
                count += 1;
            }
            if at(r, c) != at(r + 1, c) {
                count += 1;
            }
        }
    }
    assert_eq!(total, count);
}

#[test]
fn empty_labels() {
    let g = abstract_partition(
        Array2::<u32>::zeros((0, 3)).view(),
        &GeometryOptions::default(),
    )
    .unwrap();
    assert!(g.parts.is_empty() && g.union.is_empty());
    let g = abstract_partition(
        Array2::<u32>::zeros((5, 3)).view(),
        &GeometryOptions::default(),
    )
    .unwrap();
    assert!(g.parts.is_empty() && g.union.is_empty());
    let mut l = Array2::<u32>::zeros((2, 2));
    l[[0, 0]] = 5;
    assert!(matches!(
        abstract_partition(l.view(), &GeometryOptions::default()),
        Err(neusoga_scalespace::GeomError::LabelOutOfRange {
            label: 5,
            pixels: 4
        })
    ));
}

fn labels_strategy() -> impl Strategy<Value = Array2<u32>> {
    (2usize..24, 2usize..24, 1u32..5).prop_flat_map(|(r, c, k)| {
        proptest::collection::vec(0..=k, r * c).prop_map(move |v| {
            Array2::from_shape_vec((r, c), v).unwrap_or_else(|_| Array2::zeros((1, 1)))
        })
    })
}

/// Blocky random partitions (each label painted as 3x3 blocks) to get longer arcs.
fn blocky_strategy() -> impl Strategy<Value = Array2<u32>> {
    (2usize..10, 2usize..10, 1u32..5).prop_flat_map(|(r, c, k)| {
        proptest::collection::vec(0..=k, r * c).prop_map(move |v| {
            Array2::from_shape_fn((3 * r, 3 * c), |(y, x)| v[(y / 3) * c + x / 3])
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]
    #[test]
    fn random_partitions_add_up(l in labels_strategy()) {
        check(&l, &GeometryOptions { min_ring_area: 0.0, min_ring_length: 0.0, ..Default::default() });
    }
    #[test]
    fn blocky_partitions_add_up(l in blocky_strategy(), tol in 0.3f64..3.0) {
        check(&l, &GeometryOptions { dp_tolerance: tol, ..Default::default() });
    }
}

/// [`abstract_partition_within`]: the parts' edges add up to the union's exactly, and the
/// union is the one-part geometry's rings with the junctions inserted (the same vertices in
/// the same order, collinear points added: the same polygons).
fn check_within(labels: &Array2<u32>, opts: &GeometryOptions) {
    let union = labels.mapv(|l| l != 0);
    let whole = abstract_mask(union.view(), opts).unwrap();
    let (g, fits) = abstract_partition_within(labels.view(), &whole, opts).unwrap();
    let parts_net = net(&edges(g.parts.iter().flatten()));
    let union_net = net(&edges(g.union.iter()));
    assert_eq!(
        parts_net, union_net,
        "parts' edges minus shared pairs must equal the union's"
    );
    if !fits {
        return;
    }
    let wa: f64 = whole.rings.iter().map(|r| signed_area(r)).sum();
    let ua: f64 = g.union.iter().map(|r| signed_area(r)).sum();
    assert!(
        (wa - ua).abs() <= 1e-9 * wa.abs().max(1.0),
        "areas {wa} vs {ua}"
    );
    // every edge of the one-part rings is in the union, or split there at inserted junctions:
    // each of its vertices is a union vertex, and the union's edges stay on its segments
    let vertices: std::collections::HashSet<(u64, u64)> =
        g.union.iter().flatten().map(|&p| key(p)).collect();
    for p in whole.rings.iter().flatten() {
        assert!(
            vertices.contains(&key(*p)),
            "vertex {p:?} of the one-part rings is lost"
        );
    }
    let on_whole = |p: Point2<f64>| {
        whole.rings.iter().any(|r| {
            (0..r.len()).any(|i| {
                let (a, b) = (r[i], r[(i + 1) % r.len()]);
                let e = b - a;
                let t = ((p - a).dot(&e) / e.norm_squared().max(1e-300)).clamp(0.0, 1.0);
                (a + e * t - p).norm() <= 1e-9
            })
        })
    };
    for p in g.union.iter().flatten() {
        assert!(on_whole(*p), "union vertex {p:?} is off the one-part rings");
    }
}

#[test]
fn within_keeps_the_one_part_rings_of_a_split_ellipse_with_a_hole() {
    let mask = Array2::from_shape_fn((80, 100), |(r, c)| {
        let (y, x) = (r as f64 - 40.0, c as f64 - 50.0);
        x * x / 1600.0 + y * y / 900.0 < 1.0 && (x - 10.0).powi(2) + y * y >= 64.0
    });
    // three parts; the seam between 2 and 3 runs through the hole
    let labels = Array2::from_shape_fn((80, 100), |(r, c)| match (mask[[r, c]], c < 50, r < 40) {
        (false, _, _) => 0,
        (true, true, _) => 1,
        (true, false, true) => 2,
        (true, false, false) => 3,
    });
    let opts = GeometryOptions::default();
    let whole = abstract_mask(mask.view(), &opts).unwrap();
    let (_, fits) = abstract_partition_within(labels.view(), &whole, &opts).unwrap();
    assert!(fits);
    check_within(&labels, &opts);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]
    #[test]
    fn within_blocky_partitions_add_up_to_the_one_part_rings(l in blocky_strategy(), tol in 0.3f64..3.0) {
        check_within(&l, &GeometryOptions { dp_tolerance: tol, ..Default::default() });
    }
}
