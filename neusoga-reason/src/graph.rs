//! The structure graph of a model: its parts and rings, and how they relate.
//!
//! Nodes: every part (`p{i}`) and every ring (`p{i}r{j}`). Edges (`a`, `b` node ids):
//!
//! * `boundary`: an outer ring bounds its part (value: the ring's length, px);
//! * `contains`: a part contains its hole (value: the hole's area), and a hole contains a part
//!   whose outer rings lie inside it (value: the part's area);
//! * `adjacent`: two parts share control-polygon edges (a partition's seams; value: the shared
//!   length, px);
//! * `mirror`: a mirror axis of the whole maps one part onto another (their reflected
//!   centroids within `max(2 px, 5 % √area)`, areas within 5 %; value: the axis angle, °);
//! * `same_motif`: a motif's representative ring and each other member (value: the residual,
//!   px).

use nalgebra::Point2;
use neusoga_areaspline::{shoelace, Model};
use serde::Serialize;
use std::collections::HashMap;

use crate::invariants::ring_length;
use crate::{Motif, Reflection};

/// A node of the structure graph.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Node {
    /// `p{i}` for part `i`, `p{i}r{j}` for its ring `j`.
    pub id: String,
    /// `"part"` or `"ring"`.
    pub kind: &'static str,
    /// The part's index in the model.
    pub part: usize,
    /// The ring's index in the part (rings only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ring: Option<usize>,
    /// Whether the ring is a hole (rings only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hole: Option<bool>,
    /// The area enclosed (px²; a part's: the sum of its rings', holes negative).
    pub area: f64,
}

/// An edge of the structure graph.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Edge {
    /// One end (a node id).
    pub a: String,
    /// The other end.
    pub b: String,
    /// `boundary`, `contains`, `adjacent`, `mirror` or `same_motif` (module docs).
    pub relation: &'static str,
    /// The relation's figure (module docs).
    pub value: f64,
}

/// Nodes and edges ([`structure_graph`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Graph {
    /// Parts, then rings.
    pub nodes: Vec<Node>,
    /// The relations.
    pub edges: Vec<Edge>,
}

fn part_id(i: usize) -> String {
    format!("p{i}")
}

fn ring_id(i: usize, j: usize) -> String {
    format!("p{i}r{j}")
}

/// The structure graph of `model` given its mirror axes and motifs (module docs).
pub fn structure_graph(model: &Model, reflections: &[Reflection], motifs: &[Motif]) -> Graph {
    let mut nodes = Vec::new();
    let mut edges = Vec::new();
    let areas: Vec<f64> = model
        .parts
        .iter()
        .map(|p| p.rings.iter().map(|r| shoelace(r)).sum())
        .collect();
    for (i, &area) in areas.iter().enumerate() {
        nodes.push(Node {
            id: part_id(i),
            kind: "part",
            part: i,
            ring: None,
            hole: None,
            area,
        });
    }
    for (i, p) in model.parts.iter().enumerate() {
        for (j, r) in p.rings.iter().enumerate() {
            let a = shoelace(r);
            nodes.push(Node {
                id: ring_id(i, j),
                kind: "ring",
                part: i,
                ring: Some(j),
                hole: Some(a < 0.0),
                area: a.abs(),
            });
            let (x, y, relation, value) = if a < 0.0 {
                (part_id(i), ring_id(i, j), "contains", -a)
            } else {
                (ring_id(i, j), part_id(i), "boundary", ring_length(r))
            };
            edges.push(Edge {
                a: x,
                b: y,
                relation,
                value,
            });
        }
    }
    edges.extend(parts_in_holes(model, &areas));
    edges.extend(adjacency(model));
    edges.extend(mirrors(model, &areas, reflections));
    for m in motifs {
        let rep = &m.members[0];
        for other in &m.members[1..] {
            edges.push(Edge {
                a: ring_id(rep.part, rep.ring),
                b: ring_id(other.part, other.ring),
                relation: "same_motif",
                value: other.residual,
            });
        }
    }
    Graph { nodes, edges }
}

/// Whether `p` is inside `ring` (even-odd rule).
fn inside(p: Point2<f64>, ring: &[Point2<f64>]) -> bool {
    let mut c = false;
    for i in 0..ring.len() {
        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            c = !c;
        }
    }
    c
}

/// `contains` edges from a hole to each part whose outer rings' first vertices lie inside it
/// (the smallest such hole when holes nest).
fn parts_in_holes(model: &Model, areas: &[f64]) -> Vec<Edge> {
    let holes: Vec<(usize, usize, f64)> = model
        .parts
        .iter()
        .enumerate()
        .flat_map(|(i, p)| {
            p.rings.iter().enumerate().filter_map(move |(j, r)| {
                let a = shoelace(r);
                (a < 0.0).then_some((i, j, -a))
            })
        })
        .collect();
    let mut out = Vec::new();
    for (k, p) in model.parts.iter().enumerate() {
        let outer: Vec<&Vec<Point2<f64>>> = p.rings.iter().filter(|r| shoelace(r) > 0.0).collect();
        let Some(first) = outer.first() else { continue };
        let host = holes
            .iter()
            .filter(|&&(i, _, _)| i != k)
            .filter(|&&(i, j, _)| {
                let hole = &model.parts[i].rings[j];
                outer.iter().all(|r| inside(r[0], hole)) && inside(first[0], hole)
            })
            .min_by(|a, b| a.2.total_cmp(&b.2));
        if let Some(&(i, j, _)) = host {
            out.push(Edge {
                a: ring_id(i, j),
                b: part_id(k),
                relation: "contains",
                value: areas[k],
            });
        }
    }
    out
}

/// `adjacent` edges: the length of the control-polygon edges two parts share (each traversed
/// once by each, in opposite directions).
fn adjacency(model: &Model) -> Vec<Edge> {
    type Key = [u64; 4];
    let key = |a: Point2<f64>, b: Point2<f64>| -> Key {
        [a.x.to_bits(), a.y.to_bits(), b.x.to_bits(), b.y.to_bits()]
    };
    let mut owner: HashMap<Key, usize> = HashMap::new();
    for (i, p) in model.parts.iter().enumerate() {
        for r in &p.rings {
            for k in 0..r.len() {
                owner.insert(key(r[k], r[(k + 1) % r.len()]), i);
            }
        }
    }
    let mut shared: HashMap<(usize, usize), f64> = HashMap::new();
    for (i, p) in model.parts.iter().enumerate() {
        for r in &p.rings {
            for k in 0..r.len() {
                let (a, b) = (r[k], r[(k + 1) % r.len()]);
                if let Some(&j) = owner.get(&key(b, a)) {
                    if j > i {
                        *shared.entry((i, j)).or_default() += (b - a).norm();
                    }
                }
            }
        }
    }
    let mut pairs: Vec<((usize, usize), f64)> = shared.into_iter().collect();
    pairs.sort_by_key(|p| p.0);
    pairs
        .into_iter()
        .map(|((i, j), len)| Edge {
            a: part_id(i),
            b: part_id(j),
            relation: "adjacent",
            value: len,
        })
        .collect()
}

/// `mirror` edges: parts that a mirror axis of the whole maps onto each other.
fn mirrors(model: &Model, areas: &[f64], reflections: &[Reflection]) -> Vec<Edge> {
    let centroid = |i: usize| -> Option<Point2<f64>> {
        let rings = &model.parts[i].rings;
        let m = crate::Moments::of_rings(rings, rings.first()?.first().copied()?);
        let a = m.get(0, 0);
        (a > 0.0).then(|| m.origin() + nalgebra::Vector2::new(m.get(1, 0) / a, m.get(0, 1) / a))
    };
    let cs: Vec<Option<Point2<f64>>> = (0..model.parts.len()).map(centroid).collect();
    let mut out = Vec::new();
    for axis in reflections {
        let t = axis.angle_deg.to_radians();
        let (d, o) = (
            nalgebra::Vector2::new(t.cos(), t.sin()),
            Point2::new(axis.point[0], axis.point[1]),
        );
        let reflect = |p: Point2<f64>| {
            let v = p - o;
            o + d * (2.0 * v.dot(&d)) - v
        };
        for i in 0..cs.len() {
            let Some(ci) = cs[i] else { continue };
            let image = reflect(ci);
            for j in i + 1..cs.len() {
                let Some(cj) = cs[j] else { continue };
                let tol = (0.05 * areas[i].abs().sqrt()).max(2.0);
                let same_area =
                    (areas[i] - areas[j]).abs() <= 0.05 * areas[i].abs().max(areas[j].abs());
                if same_area && (image - cj).norm() <= tol {
                    out.push(Edge {
                        a: part_id(i),
                        b: part_id(j),
                        relation: "mirror",
                        value: axis.angle_deg,
                    });
                }
            }
        }
    }
    out
}
