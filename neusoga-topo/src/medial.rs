//! Medial axis: the EDT ridge from the feature transform (integer medial axis), thinned to one
//! pixel, pruned of short spurs, and its graph of end points and branch points.

use ndarray::{Array2, ArrayView2};
use serde::{Deserialize, Serialize};

use crate::cores::pixel_center;
use crate::voids::central;
use crate::TopoError;

/// Parameters of [`medial_axis`]: public fields, a [`Default`] (also
/// [`MedialOptions::DEFAULT`]) and `with_*` builder methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MedialOptions {
    /// Two 4-adjacent foreground pixels whose nearest background pixels lie more than this many
    /// pixels apart straddle the ridge; the one nearer the bisector of those background pixels
    /// joins the axis (Hesselink & Roerdink's integer medial axis). Must be finite and `>= 1`.
    /// One-pixel-wide strokes are on the axis whatever this value. Default: 2.0.
    pub min_separation: f64,
    /// A spur (a branch from an end point to a branch point) is removed when its Euclidean
    /// length along the pixels is below `prune × (EDT at the branch point)`, or when the maximal
    /// disc at its end point lies inside the branch point's disc grown by 1.5 px (the end adds
    /// nothing to the shape the discs describe). Boundary noise makes
    /// spurs shorter than the local radius; real corners of a shape give branches of about
    /// `√2 ×` radius. Must be finite and `>= 0` (0 keeps every spur). Default: 1.0.
    pub prune: f64,
}

impl Default for MedialOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl MedialOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        min_separation: 2.0,
        prune: 1.0,
    };

    /// Sets [`MedialOptions::min_separation`].
    pub fn with_min_separation(mut self, value: f64) -> Self {
        self.min_separation = value;
        self
    }

    /// Sets [`MedialOptions::prune`].
    pub fn with_prune(mut self, value: f64) -> Self {
        self.prune = value;
        self
    }

    /// Checks the ranges of the fields.
    pub fn validate(&self) -> Result<(), TopoError> {
        if !self.min_separation.is_finite() || self.min_separation < 1.0 {
            return Err(TopoError::InvalidOption {
                name: "medial.min_separation",
                value: self.min_separation,
                expected: "a finite number >= 1",
            });
        }
        if !self.prune.is_finite() || self.prune < 0.0 {
            return Err(TopoError::InvalidOption {
                name: "medial.prune",
                value: self.prune,
                expected: "a finite number >= 0",
            });
        }
        Ok(())
    }
}

/// Kind of a medial-axis graph node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MedialNodeKind {
    /// One axis neighbour.
    End,
    /// Three or more branches meet (a cluster of adjacent junction pixels is one node).
    Branch,
    /// A closed loop with no end or branch point gets one node at its raster-first pixel.
    Loop,
    /// A single axis pixel with no neighbour.
    Isolated,
}

/// A node of the medial-axis graph.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MedialNode {
    /// Kind.
    pub kind: MedialNodeKind,
    /// Representative pixel `[row, col]` (the most central pixel of the node's cluster).
    pub pixel: [usize; 2],
    /// Centre `[x, y]` of the representative pixel.
    pub center: [f64; 2],
    /// EDT at the representative pixel (radius of the maximal disc), pixels.
    pub radius: f64,
    /// Every pixel of the node (more than one for a cluster of junction pixels).
    pub pixels: Vec<[usize; 2]>,
}

/// A branch of the medial axis between two nodes (equal for a loop).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MedialEdge {
    /// Node indices `[from, to]`.
    pub nodes: [usize; 2],
    /// Euclidean length along the pixel chain, node pixels included, in pixels.
    pub length: f64,
    /// The interior pixels of the branch, in order from `nodes[0]` to `nodes[1]`.
    pub pixels: Vec<[usize; 2]>,
}

/// The medial axis of a mask.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MedialAxis {
    /// Axis pixels `[row, col]` in raster order.
    pub pixels: Vec<[usize; 2]>,
    /// End, branch, loop and isolated nodes.
    pub nodes: Vec<MedialNode>,
    /// Branches between nodes.
    pub edges: Vec<MedialEdge>,
}

impl MedialAxis {
    /// The axis as a mask of the given shape (pixels outside it are ignored).
    pub fn mask(&self, rows: usize, cols: usize) -> Array2<bool> {
        let mut m = Array2::from_elem((rows, cols), false);
        for p in &self.pixels {
            if let Some(v) = m.get_mut((p[0], p[1])) {
                *v = true;
            }
        }
        m
    }
}

/// Offsets of the 8 neighbours in circular order starting north (clockwise).
const RING: [(isize, isize); 8] = [
    (-1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
];

struct Grid {
    rows: usize,
    cols: usize,
    on: Vec<bool>,
}

impl Grid {
    #[inline]
    fn at(&self, r: isize, c: isize) -> bool {
        r >= 0
            && c >= 0
            && (r as usize) < self.rows
            && (c as usize) < self.cols
            && self.on[r as usize * self.cols + c as usize]
    }

    fn ring(&self, i: usize) -> [bool; 8] {
        let (r, c) = ((i / self.cols) as isize, (i % self.cols) as isize);
        let mut out = [false; 8];
        for (k, (dr, dc)) in RING.iter().enumerate() {
            out[k] = self.at(r + dr, c + dc);
        }
        out
    }

    fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let (r, c) = ((i / self.cols) as isize, (i % self.cols) as isize);
        // 4-neighbours first, then diagonals.
        [0usize, 2, 4, 6, 1, 3, 5, 7]
            .into_iter()
            .map(move |k| (r + RING[k].0, c + RING[k].1))
            .filter(move |&(rr, cc)| self.at(rr, cc))
            .map(move |(rr, cc)| rr as usize * self.cols + cc as usize)
    }
}

/// Number of 0→1 transitions around the ring (crossing number).
fn transitions(n: &[bool; 8]) -> usize {
    (0..8).filter(|&k| !n[k] && n[(k + 1) % 8]).count()
}

fn step_len(a: usize, b: usize, cols: usize) -> f64 {
    let dr = (a / cols).abs_diff(b / cols);
    let dc = (a % cols).abs_diff(b % cols);
    if dr + dc == 2 {
        std::f64::consts::SQRT_2
    } else {
        1.0
    }
}

/// The medial axis of `mask` (foreground `true`) given its EDT `edt` (same shape).
///
/// 1. Ridge: for every pair of 4-adjacent foreground pixels `p`, `q` with nearest background
///    pixels `a`, `b` (the feature transform of `neusoga-edt`) more than
///    [`MedialOptions::min_separation`] apart, the one of `p`, `q` nearer the bisector of `a`,
///    `b` is on the ridge; foreground pixels between two background pixels (one-pixel strokes)
///    are too.
/// 2. Zhang–Suen thinning of the ridge to one pixel.
/// 3. Spurs shorter than [`MedialOptions::prune`] × the radius at their branch point are
///    removed (one round).
/// 4. Graph: end points (one neighbour), branch points (three or more crossings), loops.
///
/// A mask without background pixels has an empty axis (no boundary lies inside the image).
pub fn medial_axis(
    mask: ArrayView2<bool>,
    edt: ArrayView2<f32>,
    opts: &MedialOptions,
) -> Result<MedialAxis, TopoError> {
    opts.validate()?;
    crate::check_shapes(mask, edt)?;
    let (rows, cols) = mask.dim();
    if rows == 0 || cols == 0 || mask.iter().all(|&v| v) {
        // No background pixel: there is no boundary inside the image to take a ridge from.
        return Ok(MedialAxis {
            pixels: Vec::new(),
            nodes: Vec::new(),
            edges: Vec::new(),
        });
    }
    let ft = neusoga_edt::feature_transform(mask, &neusoga_edt::EdtOptions::default())
        .map_err(|e| TopoError::Edt(e.to_string()))?;
    let sep2 = opts.min_separation * opts.min_separation;
    let mut g = Grid {
        rows,
        cols,
        on: vec![false; rows * cols],
    };
    for r in 0..rows {
        for c in 0..cols {
            if !mask[[r, c]] {
                continue;
            }
            let p = [r as i64, c as i64];
            let a = ft[[r, c]];
            let a = [a[0] as i64, a[1] as i64];
            for (rr, cc) in [(r, c + 1), (r + 1, c)] {
                if rr >= rows || cc >= cols || !mask[[rr, cc]] {
                    continue;
                }
                let q = [rr as i64, cc as i64];
                let b = ft[[rr, cc]];
                let b = [b[0] as i64, b[1] as i64];
                let d = [b[0] - a[0], b[1] - a[1]];
                if ((d[0] * d[0] + d[1] * d[1]) as f64) <= sep2 {
                    continue;
                }
                let s = d[0] * (p[0] + q[0] - a[0] - b[0]) + d[1] * (p[1] + q[1] - a[1] - b[1]);
                if s >= 0 {
                    g.on[r * cols + c] = true;
                } else {
                    g.on[rr * cols + cc] = true;
                }
            }
            if stroke(mask, r, c) {
                g.on[r * cols + c] = true;
            }
        }
    }
    thin(&mut g);
    prune(&mut g, edt, opts.prune);
    Ok(graph(&g, edt))
}

/// Whether `(r, c)` lies between two background pixels (left and right, or above and below).
fn between(mask: ArrayView2<bool>, r: usize, c: usize) -> (bool, bool) {
    let (rows, cols) = mask.dim();
    let bg = |rr: usize, cc: usize| !mask[[rr, cc]];
    let h = c > 0 && c + 1 < cols && bg(r, c - 1) && bg(r, c + 1);
    let v = r > 0 && r + 1 < rows && bg(r - 1, c) && bg(r + 1, c);
    (h, v)
}

/// A pixel of a one-pixel-wide stroke: between two background pixels, and either isolated
/// from all four sides or next to another such pixel (a lone boundary bump is not a stroke).
fn stroke(mask: ArrayView2<bool>, r: usize, c: usize) -> bool {
    let (h, v) = between(mask, r, c);
    if !(h || v) {
        return false;
    }
    if h && v {
        return true;
    }
    let (rows, cols) = mask.dim();
    for rr in r.saturating_sub(1)..(r + 2).min(rows) {
        for cc in c.saturating_sub(1)..(c + 2).min(cols) {
            if (rr, cc) != (r, c) && mask[[rr, cc]] {
                let (h2, v2) = between(mask, rr, cc);
                if (h && h2) || (v && v2) {
                    return true;
                }
            }
        }
    }
    false
}

/// Zhang–Suen thinning restricted to the set pixels.
fn thin(g: &mut Grid) {
    let mut list: Vec<usize> = (0..g.on.len()).filter(|&i| g.on[i]).collect();
    loop {
        let mut changed = false;
        for sub in 0..2 {
            let mut del = Vec::new();
            for &i in &list {
                if !g.on[i] {
                    continue;
                }
                let n = g.ring(i);
                let b = n.iter().filter(|&&x| x).count();
                if !(2..=6).contains(&b) || transitions(&n) != 1 {
                    continue;
                }
                // n: N, NE, E, SE, S, SW, W, NW
                let (pn, pe, ps, pw) = (n[0], n[2], n[4], n[6]);
                let ok = if sub == 0 {
                    !(pe && ps && (pn || pw))
                } else {
                    !(pn && pw && (pe || ps))
                };
                if ok {
                    del.push(i);
                }
            }
            for &i in &del {
                g.on[i] = false;
            }
            changed |= !del.is_empty();
        }
        list.retain(|&i| g.on[i]);
        if !changed {
            break;
        }
    }
}

fn is_junction(g: &Grid, i: usize) -> bool {
    transitions(&g.ring(i)) >= 3
}

fn is_end(g: &Grid, i: usize) -> bool {
    let n = g.ring(i);
    n.iter().any(|&x| x) && transitions(&n) == 1
}

/// Slack, in pixels, of the containment test of [`prune`] (digitisation of the discs).
const SPUR_SLACK: f64 = 1.5;

/// Removes spurs (end point to branch point) shorter than `factor × edt(branch point)`, and spurs
/// whose end point's maximal disc lies inside the branch point's disc grown by [`SPUR_SLACK`].
fn prune(g: &mut Grid, edt: ArrayView2<f32>, factor: f64) {
    if factor <= 0.0 {
        return;
    }
    let cols = g.cols;
    let largest = edt.iter().fold(0.0f32, |m, &v| if v > m { v } else { m }) as f64;
    // No spur longer than this can be pruned: stop walking there.
    let cap = factor * largest + 2.0;
    let ends: Vec<usize> = (0..g.on.len())
        .filter(|&i| g.on[i] && is_end(g, i))
        .collect();
    let mut stamp = vec![0u32; g.on.len()];
    let mut remove = Vec::new();
    for (k, &e) in ends.iter().enumerate() {
        let tag = k as u32 + 1;
        let mut path = vec![e];
        stamp[e] = tag;
        let mut len = 0.0;
        let mut cur = e;
        let mut junction = None;
        while len <= cap {
            let Some(n) = g.neighbours(cur).find(|&n| stamp[n] != tag) else {
                break;
            };
            len += step_len(cur, n, cols);
            if is_junction(g, n) {
                junction = Some(n);
                break;
            }
            stamp[n] = tag;
            path.push(n);
            cur = n;
        }
        if let Some(j) = junction {
            let r = edt[[j / cols, j % cols]] as f64;
            let re = edt[[e / cols, e % cols]] as f64;
            let (dr, dc) = (
                (e / cols) as f64 - (j / cols) as f64,
                (e % cols) as f64 - (j % cols) as f64,
            );
            let inside = re + (dr * dr + dc * dc).sqrt() <= r + SPUR_SLACK;
            if len < factor * r || inside {
                remove.extend(path);
            }
        }
    }
    for i in remove {
        g.on[i] = false;
    }
}

fn graph(g: &Grid, edt: ArrayView2<f32>) -> MedialAxis {
    let cols = g.cols;
    let n = g.on.len();
    let pixels: Vec<[usize; 2]> = (0..n)
        .filter(|&i| g.on[i])
        .map(|i| [i / cols, i % cols])
        .collect();
    let (mut node_of, mut nodes) = find_nodes(g, edt);
    let mut visited = vec![false; n];
    let mut edges = node_edges(g, &nodes, &node_of, &mut visited);
    // Loops without nodes.
    for i in 0..n {
        if !g.on[i] || visited[i] || node_of[i] != usize::MAX {
            continue;
        }
        let id = nodes.len();
        node_of[i] = id;
        nodes.push(node(edt, MedialNodeKind::Loop, vec![[i / cols, i % cols]]));
        let first = g
            .neighbours(i)
            .find(|&k| !visited[k] && node_of[k] == usize::MAX);
        if let Some(k) = first {
            if let Some(e) = walk(g, &node_of, (id, i, k), &mut visited) {
                edges.push(e);
            }
        }
    }
    MedialAxis {
        pixels,
        nodes,
        edges,
    }
}

/// The node of `members` (pixels `[row, col]`): at their central pixel, with its EDT radius.
fn node(edt: ArrayView2<f32>, kind: MedialNodeKind, members: Vec<[usize; 2]>) -> MedialNode {
    let pixel = central(&members).unwrap_or([0, 0]);
    MedialNode {
        kind,
        pixel,
        center: pixel_center(pixel),
        radius: edt[[pixel[0], pixel[1]]] as f64,
        pixels: members,
    }
}

/// The isolated pixels, the ends and the clusters of adjacent junction pixels, in raster
/// order, and the node id of every pixel (`usize::MAX` for the others).
fn find_nodes(g: &Grid, edt: ArrayView2<f32>) -> (Vec<usize>, Vec<MedialNode>) {
    let cols = g.cols;
    let n = g.on.len();
    let mut node_of = vec![usize::MAX; n];
    let mut nodes: Vec<MedialNode> = Vec::new();
    for i in 0..n {
        if !g.on[i] || node_of[i] != usize::MAX {
            continue;
        }
        let ring = g.ring(i);
        let count = ring.iter().filter(|&&x| x).count();
        if count == 0 {
            node_of[i] = nodes.len();
            nodes.push(node(
                edt,
                MedialNodeKind::Isolated,
                vec![[i / cols, i % cols]],
            ));
        } else if is_end(g, i) {
            node_of[i] = nodes.len();
            nodes.push(node(edt, MedialNodeKind::End, vec![[i / cols, i % cols]]));
        } else if is_junction(g, i) {
            // Flood the cluster of adjacent junction pixels.
            let id = nodes.len();
            let mut members = Vec::new();
            let mut stack = vec![i];
            node_of[i] = id;
            while let Some(j) = stack.pop() {
                members.push(j);
                for k in g.neighbours(j) {
                    if node_of[k] == usize::MAX && is_junction(g, k) {
                        node_of[k] = id;
                        stack.push(k);
                    }
                }
            }
            members.sort_unstable();
            let members = members.iter().map(|&j| [j / cols, j % cols]).collect();
            nodes.push(node(edt, MedialNodeKind::Branch, members));
        }
    }
    (node_of, nodes)
}

/// The edges leaving every node: a walk from each of its pixels' neighbours outside it; two
/// nodes that touch are joined once.
fn node_edges(
    g: &Grid,
    nodes: &[MedialNode],
    node_of: &[usize],
    visited: &mut [bool],
) -> Vec<MedialEdge> {
    let cols = g.cols;
    let mut edges: Vec<MedialEdge> = Vec::new();
    let mut direct: Vec<(usize, usize)> = Vec::new();
    for (id, nd) in nodes.iter().enumerate() {
        let members: Vec<usize> = nd.pixels.iter().map(|p| p[0] * cols + p[1]).collect();
        for &m in &members {
            for k in g.neighbours(m).collect::<Vec<_>>() {
                if node_of[k] == id {
                    continue;
                }
                if node_of[k] != usize::MAX {
                    let key = (id.min(node_of[k]), id.max(node_of[k]));
                    if direct.contains(&key) {
                        continue;
                    }
                    direct.push(key);
                }
                if let Some(e) = walk(g, node_of, (id, m, k), visited) {
                    edges.push(e);
                }
            }
        }
    }
    edges
}

/// The edge from node `start_node` through its pixel `from` and the axis pixel `first`, along
/// the chain of pixels that belong to no node, to the node that ends it (`None` when `first`
/// was already walked).
fn walk(
    g: &Grid,
    node_of: &[usize],
    (start_node, from, first): (usize, usize, usize),
    visited: &mut [bool],
) -> Option<MedialEdge> {
    let cols = g.cols;
    let mut len = step_len(from, first, cols);
    if node_of[first] != usize::MAX {
        return Some(MedialEdge {
            nodes: [start_node, node_of[first]],
            length: len,
            pixels: Vec::new(),
        });
    }
    if visited[first] {
        return None;
    }
    let mut path = vec![first];
    visited[first] = true;
    let mut prev = from;
    let mut cur = first;
    loop {
        // A node neighbour (other than the one we came from, unless the chain is long) ends
        // the branch.
        let end = g.neighbours(cur).find(|&k| {
            node_of[k] != usize::MAX && !(k == prev || (node_of[k] == start_node && path.len() < 3))
        });
        if let Some(k) = end {
            len += step_len(cur, k, cols);
            return Some(MedialEdge {
                nodes: [start_node, node_of[k]],
                length: len,
                pixels: path.iter().map(|&j| [j / cols, j % cols]).collect(),
            });
        }
        let next = g
            .neighbours(cur)
            .find(|&k| !visited[k] && node_of[k] == usize::MAX);
        match next {
            Some(k) => {
                len += step_len(cur, k, cols);
                visited[k] = true;
                path.push(k);
                prev = cur;
                cur = k;
            }
            None => {
                // Dead end without a node (cannot happen on a thinned axis); close on the
                // start node.
                return Some(MedialEdge {
                    nodes: [start_node, start_node],
                    length: len,
                    pixels: path.iter().map(|&j| [j / cols, j % cols]).collect(),
                });
            }
        }
    }
}
