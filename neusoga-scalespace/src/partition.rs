//! Partitions: one boundary network, each arc smoothed and simplified once, shared by both sides.

use std::collections::HashMap;

use nalgebra::Point2;
use ndarray::ArrayView2;
use serde::{Deserialize, Serialize};

use crate::abstraction::GeometryOptions;
use crate::error::GeomError;
use crate::refine::{settle, Curve, CurveSource};
use crate::smooth::{fuse, fuse_open_fixed, resample_closed, resample_open};
use crate::trace::{DX, DY};
use crate::{Ring, Rings};

mod outline;
use outline::{outline_from, Moved};

/// One arc of the boundary network between two labels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arc {
    /// Traced points. Open arcs: the start junction (a pixel corner), the mid-points of the pixel
    /// edges along the arc, the end junction. Closed loops: mid-points only (closed implicitly).
    pub points: Vec<Point2<f64>>,
    /// `true` for a closed loop without junctions.
    pub closed: bool,
    /// Label on the left of the direction of travel (the larger label).
    pub left: u32,
    /// Label on the right (the smaller one; 0 = outside the region or the image).
    pub right: u32,
    start: (u32, u32, u8),
    end: (u32, u32, u8),
}

/// The boundary network of a label image: arcs between junctions, and closed loops.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoundaryNetwork {
    /// All arcs, each boundary pixel edge in exactly one.
    pub arcs: Vec<Arc>,
    /// Junctions: pixel corners where three or more labels (counting 0 and the outside) meet.
    pub junctions: Vec<Point2<f64>>,
    /// Largest label (the number of parts `k`).
    pub parts: u32,
}

/// Traces the boundary network of `labels` (`0` = outside the region, `1..=k` = parts) on the
/// pixel-edge grid.
///
/// Junctions are pixel corners where ≥ 3 distinct labels meet (the outside of the image counts as
/// label 0). A corner where two labels meet diagonally (checkerboard) is resolved, not made a
/// junction: the diagonal pixels of the label that owns the corner stay connected (the non-zero
/// label against 0, matching 8-connected foreground; otherwise the smaller label), so the arcs
/// pass the corner as two chords `1/√2` px apart and rings stay simple. Every arc is oriented
/// with its larger label on the left.
pub fn trace_partition(labels: ArrayView2<u32>) -> BoundaryNetwork {
    let (rows, cols) = labels.dim();
    let mut parts = 0u32;
    if rows == 0 || cols == 0 {
        return BoundaryNetwork {
            arcs: Vec::new(),
            junctions: Vec::new(),
            parts,
        };
    }
    let w = cols + 2;
    let mut buf = vec![0u32; w * (rows + 2)];
    for ((r, c), &v) in labels.indexed_iter() {
        buf[(r + 1) * w + c + 1] = v;
        parts = parts.max(v);
    }
    let net = Net {
        buf: &buf,
        w,
        rows,
        cols,
    };
    let mut vv = vec![false; rows * (cols + 1)];
    let mut hv = vec![false; (rows + 1) * cols];
    let mut arcs = Vec::new();
    let mut junctions = Vec::new();
    for y in 0..=rows {
        for x in 0..=cols {
            if !net.is_junction(x, y) {
                continue;
            }
            junctions.push(Point2::new(x as f64, y as f64));
            for d in 0..4 {
                let (l, r) = net.sides(x, y, d);
                if l > r {
                    arcs.push(net.follow(x, y, d, true, &mut vv, &mut hv));
                }
            }
        }
    }
    // closed loops
    for r in 0..rows {
        for x in 0..=cols {
            if vv[r * (cols + 1) + x] {
                continue;
            }
            let a = buf[(r + 1) * w + x];
            let b = buf[(r + 1) * w + x + 1];
            if a == b {
                continue;
            }
            let arc = if a > b {
                net.follow(x, r, 1, false, &mut vv, &mut hv)
            } else {
                net.follow(x, r + 1, 3, false, &mut vv, &mut hv)
            };
            arcs.push(arc);
        }
    }
    BoundaryNetwork {
        arcs,
        junctions,
        parts,
    }
}

struct Net<'a> {
    buf: &'a [u32],
    w: usize,
    rows: usize,
    cols: usize,
}

impl Net<'_> {
    /// Labels NW, NE, SW, SE of corner (x, y).
    fn quad(&self, x: usize, y: usize) -> [u32; 4] {
        let b = y * self.w + x;
        [
            self.buf[b],
            self.buf[b + 1],
            self.buf[b + self.w],
            self.buf[b + self.w + 1],
        ]
    }
    fn is_junction(&self, x: usize, y: usize) -> bool {
        let q = self.quad(x, y);
        let mut distinct = 1;
        if q[1] != q[0] {
            distinct += 1;
        }
        if q[2] != q[0] && q[2] != q[1] {
            distinct += 1;
        }
        if q[3] != q[0] && q[3] != q[1] && q[3] != q[2] {
            distinct += 1;
        }
        distinct >= 3
    }
    /// (left, right) labels of the pixel edge leaving corner (x, y) in direction d.
    fn sides(&self, x: usize, y: usize, d: usize) -> (u32, u32) {
        let q = self.quad(x, y);
        match d {
            0 => (q[3], q[1]),
            1 => (q[2], q[3]),
            2 => (q[0], q[2]),
            _ => (q[1], q[0]),
        }
    }
    fn in_grid(&self, x: i64, y: i64) -> bool {
        x >= 0 && y >= 0 && x as usize <= self.cols && y as usize <= self.rows
    }
    fn mark(&self, x: usize, y: usize, d: usize, vv: &mut [bool], hv: &mut [bool]) {
        match d {
            0 => hv[y * self.cols + x] = true,
            2 => hv[y * self.cols + x - 1] = true,
            1 => vv[y * (self.cols + 1) + x] = true,
            _ => vv[(y - 1) * (self.cols + 1) + x] = true,
        }
    }
    fn follow(
        &self,
        x0: usize,
        y0: usize,
        d0: usize,
        open: bool,
        vv: &mut [bool],
        hv: &mut [bool],
    ) -> Arc {
        let (left, right) = self.sides(x0, y0, d0);
        let mut pts = Vec::new();
        if open {
            pts.push(Point2::new(x0 as f64, y0 as f64));
        }
        let (mut x, mut y, mut d) = (x0, y0, d0);
        loop {
            self.mark(x, y, d, vv, hv);
            pts.push(Point2::new(
                x as f64 + 0.5 * DX[d] as f64,
                y as f64 + 0.5 * DY[d] as f64,
            ));
            let nx = x as i64 + DX[d];
            let ny = y as i64 + DY[d];
            if !self.in_grid(nx, ny) {
                // cannot happen: boundary edges never leave the padded grid
                break;
            }
            let (cx, cy) = (nx as usize, ny as usize);
            if open && self.is_junction(cx, cy) {
                pts.push(Point2::new(cx as f64, cy as f64));
                let end = (cx as u32, cy as u32, ((d + 2) & 3) as u8);
                return Arc {
                    points: pts,
                    closed: false,
                    left,
                    right,
                    start: (x0 as u32, y0 as u32, d0 as u8),
                    end,
                };
            }
            // next direction keeping `left` on the left
            let q = self.quad(cx, cy);
            let (al, ar) = ahead(q, d);
            let fl = al == left;
            let fr = ar == left;
            let owner = if left == 0 || right == 0 {
                left.max(right)
            } else {
                left.min(right)
            };
            d = if fl && fr {
                (d + 3) & 3
            } else if fl {
                d
            } else if fr && owner == left {
                (d + 3) & 3
            } else {
                (d + 1) & 3
            };
            x = cx;
            y = cy;
            if !open && x == x0 && y == y0 && d == d0 {
                break;
            }
            if pts.len() > 4 * (self.rows + 2) * (self.cols + 2) {
                break; // defensive: never loops forever
            }
        }
        let s = (x0 as u32, y0 as u32, d0 as u8);
        Arc {
            points: pts,
            closed: true,
            left,
            right,
            start: s,
            end: s,
        }
    }
}

/// (ahead-left, ahead-right) labels at a corner for travel direction d.
fn ahead(q: [u32; 4], d: usize) -> (u32, u32) {
    match d {
        0 => (q[3], q[1]),
        1 => (q[2], q[3]),
        2 => (q[0], q[2]),
        _ => (q[1], q[0]),
    }
}

/// Per-arc summary of the abstraction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArcReport {
    /// Label on the left.
    pub left: u32,
    /// Label on the right.
    pub right: u32,
    /// Closed loop?
    pub closed: bool,
    /// Traced points.
    pub contour_points: usize,
    /// Resampled points.
    pub samples: usize,
    /// Control vertices (including both end points for open arcs).
    pub control_vertices: usize,
    /// Maximum distance of the fine samples from their control segment, px.
    pub max_deviation: f64,
    /// Curve that was simplified.
    pub source: CurveSource,
    /// Dropped (a closed loop below the minimum length or area): removed from both sides.
    pub dropped: bool,
}

/// One assembled ring of a part (or of the union) with its report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartitionRing {
    /// The arcs it is made of, in order: (index into the network's arcs, traversed reversed).
    pub arcs: Vec<(usize, bool)>,
    /// Control polygon (closed implicitly), oriented: outer positive, hole negative.
    pub points: Vec<Point2<f64>>,
    /// Traced points along the ring.
    pub contour_points: usize,
    /// Control vertices (`points.len()`).
    pub control_vertices: usize,
    /// Largest arc deviation along the ring, px.
    pub max_deviation: f64,
    /// Shoelace area of `points`, px².
    pub area: f64,
    /// Shoelace area of the traced ring, px².
    pub contour_area: f64,
}

/// Output of [`abstract_partition`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartitionGeometry {
    /// `parts[k-1]`: the rings of label `k`, oriented (empty if the label has no pixels).
    pub parts: Vec<Rings>,
    /// The rings of the union of all parts (labels ≠ 0).
    pub union: Rings,
    /// Per part, per ring: composition and report (same order as `parts`).
    pub part_rings: Vec<Vec<PartitionRing>>,
    /// Per union ring: composition and report.
    pub union_rings: Vec<PartitionRing>,
    /// Simplified arcs, index-aligned with `network.arcs` (empty for dropped arcs). Open arcs
    /// include both end points.
    pub arcs: Vec<Ring>,
    /// Per arc report, index-aligned with `network.arcs`.
    pub arc_reports: Vec<ArcReport>,
    /// The traced network.
    pub network: BoundaryNetwork,
}

/// The geometry stage for a partition: `labels` is 0 outside the region and `1..=k` on the
/// parts (disjoint by construction, covering the region).
///
/// The boundary network is traced once ([`trace_partition`]); every arc is resampled, fused
/// (open arcs with their end points fixed, [`fuse_open_fixed`]) and simplified once
/// (Douglas–Peucker with fixed end points; closed loops with [`simplify_closed`](crate::simplify_closed)),
/// with the same fallbacks and crossing prevention as [`abstract_mask`](crate::abstract_mask)
/// applied to all arcs together. Each part's rings and the union's rings are then assembled from
/// the same simplified arcs (an arc shared by two parts is used reversed by one of them, with
/// identical coordinates), so the edge multiset of all parts equals the union's plus pairs of
/// opposite edges: area-spline fields add up exactly. At junctions a ring takes the tightest turn,
/// so a ring that meets itself at a junction is split there into rings that touch at one vertex.
///
/// Errors: out-of-range options, a label larger than the number of pixels.
///
/// Closed loops shorter than `min_ring_length` or smaller than `min_ring_area` are dropped from
/// both sides (the surrounding part absorbs the area, so the sum stays exact).
pub fn abstract_partition(
    labels: ArrayView2<u32>,
    opts: &GeometryOptions,
) -> Result<PartitionGeometry, GeomError> {
    check_input(labels, opts)?;
    let network = trace_partition(labels);
    let fixed = vec![None; network.arcs.len()];
    simplify_network(network, opts, fixed, &HashMap::new())
}

/// [`abstract_partition`] whose union keeps the control polygons of `whole`, the
/// [`abstract_mask`](crate::abstract_mask) of the region (labels ≠ 0) with the same options:
/// the model of the parts then sums to the one-part model's field, so the partition keeps
/// whatever the one-part model keeps (Betti numbers, IoU, boundary distances), up to rounding.
///
/// Every arc between a part and the outside becomes the piece of `whole`'s ring of its traced
/// contour between the projections of its two junctions onto that ring (inserted as
/// vertices); a closed arc becomes the whole ring. Only the seams between two parts are fused
/// and simplified, their ends at the outline moved to those projections. Seams are not kept
/// from crossing the outline: a part's rings may then cross near a junction, but the sum, in
/// which every seam cancels, is the union's field exactly.
///
/// Falls back to [`abstract_partition`] (and says so in the second value, `false`) when
/// `whole` does not fit `labels` (a traced outline arc of the partition on no contour of
/// `whole`, or on one that `whole` dropped), or when the union assembled this way does not
/// have `whole`'s area (a junction that one ring passes twice, at a corner where two pieces of
/// a component touch diagonally, is placed on one of its two visits only; even a fraction of a
/// pixel there can open or close a one-pixel hole).
pub fn abstract_partition_within(
    labels: ArrayView2<u32>,
    whole: &crate::MaskGeometry,
    opts: &GeometryOptions,
) -> Result<(PartitionGeometry, bool), GeomError> {
    check_input(labels, opts)?;
    let network = trace_partition(labels);
    if let Some((fixed, moved)) = outline_from(&network, whole) {
        let g = simplify_network(network, opts, fixed, &moved)?;
        // the union must be `whole`'s region (a junction that its ring passes twice, where
        // two pieces of one component touch at a corner, is not placed on the right visit)
        let area =
            |rings: &[Vec<Point2<f64>>]| rings.iter().map(|r| crate::signed_area(r)).sum::<f64>();
        let (a, b) = (area(&g.union), area(&whole.rings));
        if (a - b).abs() <= 1e-9 * b.abs().max(1.0) {
            return Ok((g, true));
        }
    }
    Ok((abstract_partition(labels, opts)?, false))
}

/// Valid options and no label above the number of pixels.
fn check_input(labels: ArrayView2<u32>, opts: &GeometryOptions) -> Result<(), GeomError> {
    opts.validate()?;
    let pixels = labels.len();
    match labels.iter().max() {
        Some(&label) if label as usize > pixels => {
            Err(GeomError::LabelOutOfRange { label, pixels })
        }
        _ => Ok(()),
    }
}

/// A control polygon given for an arc (not simplified): its points, deviation and source.
type FixedArc = Option<(Vec<Point2<f64>>, f64, CurveSource)>;

/// Simplifies every arc of `network` but the `fixed` ones, moves the ends of the simplified
/// open arcs that start or end at a junction of `moved` (pixel-corner coordinates) there, and
/// assembles the parts' and the union's rings.
fn simplify_network(
    network: BoundaryNetwork,
    opts: &GeometryOptions,
    fixed: Vec<FixedArc>,
    moved: &Moved,
) -> Result<PartitionGeometry, GeomError> {
    let n = network.arcs.len();
    let traced = arcs_of_traced_rings(&network, opts);
    let mut dropped = vec![false; n];
    let mut curves = Vec::new();
    let mut curve_of = vec![None; n];
    let mut samples_of = vec![0usize; n];
    for (i, arc) in network.arcs.iter().enumerate() {
        if fixed[i].is_some() {
            continue;
        }
        if arc.closed {
            let area = crate::signed_area(&arc.points);
            let len = crate::ring_length(&arc.points, true);
            if len < opts.min_ring_length || area.abs() < opts.min_ring_area || area == 0.0 {
                dropped[i] = true;
                continue;
            }
            let s = resample_closed(&arc.points, opts.resample_spacing)?;
            let f = fuse(&s, &opts.fusion)?;
            samples_of[i] = s.len();
            curve_of[i] = Some(curves.len());
            curves.push(Curve {
                candidates: vec![f.hybrid, f.fine, arc.points.clone()],
                reference: vec![1, 1, 2],
                closed: true,
                sign: if area > 0.0 { 1 } else { -1 },
                min_area: opts.min_control_area(area),
                level: if opts.keeps_traced(area, len) { 2 } else { 0 },
                exact: opts.keeps_traced(area, len),
                keep: Vec::new(),
                scale: 1.0,
            });
        } else {
            let s = resample_open(&arc.points, opts.resample_spacing)?;
            let f = fuse_open_fixed(&s, &opts.fusion)?;
            samples_of[i] = s.len();
            curve_of[i] = Some(curves.len());
            // a loop through a single junction must keep its orientation and some area
            let looped = arc.points.first() == arc.points.last();
            let area = if looped {
                crate::signed_area(&arc.points)
            } else {
                0.0
            };
            curves.push(Curve {
                candidates: vec![f.hybrid, f.fine, arc.points.clone()],
                reference: vec![1, 1, 2],
                closed: false,
                sign: if !looped || area == 0.0 {
                    0
                } else if area > 0.0 {
                    1
                } else {
                    -1
                },
                min_area: opts.min_control_area(area),
                level: if traced[i] { 2 } else { 0 },
                exact: traced[i],
                keep: Vec::new(),
                scale: 1.0,
            });
        }
    }
    settle(&mut curves, opts.simplify(), opts.prevent_crossings);
    let mut arcs = Vec::with_capacity(n);
    let mut arc_reports = Vec::with_capacity(n);
    let mut devs = vec![0.0; n];
    for (i, arc) in network.arcs.iter().enumerate() {
        let (ctrl, dev, source) = match (&fixed[i], curve_of[i]) {
            (Some(f), _) => f.clone(),
            (None, Some(ci)) => {
                let c = &curves[ci];
                let src = match c.level {
                    0 => CurveSource::Hybrid,
                    1 => CurveSource::Fine,
                    _ => CurveSource::Traced,
                };
                let mut ctrl = c.control();
                if !arc.closed {
                    move_ends(&mut ctrl, moved);
                }
                (ctrl, c.max_deviation(), src)
            }
            (None, None) => (Vec::new(), 0.0, CurveSource::Traced),
        };
        devs[i] = dev;
        arc_reports.push(ArcReport {
            left: arc.left,
            right: arc.right,
            closed: arc.closed,
            contour_points: arc.points.len(),
            samples: samples_of[i],
            control_vertices: ctrl.len(),
            max_deviation: dev,
            source,
            dropped: dropped[i],
        });
        arcs.push(ctrl);
    }
    let starts = start_map(&network);
    let k = network.parts;
    let mut parts = Vec::with_capacity(k as usize);
    let mut part_rings = Vec::with_capacity(k as usize);
    for label in 1..=k {
        let rings = assemble(&network, &arcs, &dropped, &devs, &starts, |l| l == label);
        parts.push(rings.iter().map(|r| r.points.clone()).collect());
        part_rings.push(rings);
    }
    let union_rings = assemble(&network, &arcs, &dropped, &devs, &starts, |l| l != 0);
    let union = union_rings.iter().map(|r| r.points.clone()).collect();
    Ok(PartitionGeometry {
        parts,
        union,
        part_rings,
        union_rings,
        arcs,
        arc_reports,
        network,
    })
}

/// Per arc: whether it lies on a traced ring (of a part or of the union) that keeps its traced
/// contour ([`GeometryOptions::keeps_traced`]: a tiny ring such as a one-pixel hole between two
/// parts, or a thin one), so that its arcs keep every traced point, as
/// [`abstract_mask`](crate::abstract_mask) keeps such rings.
fn arcs_of_traced_rings(network: &BoundaryNetwork, opts: &GeometryOptions) -> Vec<bool> {
    let n = network.arcs.len();
    let mut traced = vec![false; n];
    if opts.keep_traced_area <= 0.0 && opts.keep_traced_width <= 0.0 {
        return traced;
    }
    let raw: Vec<Vec<Point2<f64>>> = network.arcs.iter().map(|a| a.points.clone()).collect();
    let (none, zeros) = (vec![false; n], vec![0.0; n]);
    let starts = start_map(network);
    let mut mark = |rings: Vec<PartitionRing>| {
        for r in rings {
            let closed = r.arcs.len() == 1 && network.arcs[r.arcs[0].0].closed;
            if closed {
                continue; // closed loops decide by themselves
            }
            let length = crate::ring_length(&r.points, true);
            if opts.keeps_traced(r.contour_area, length) {
                for &(j, _) in &r.arcs {
                    traced[j] = true;
                }
            }
        }
    };
    for label in 1..=network.parts {
        mark(assemble(network, &raw, &none, &zeros, &starts, |l| {
            l == label
        }));
    }
    mark(assemble(network, &raw, &none, &zeros, &starts, |l| l != 0));
    traced
}

/// Moves the end points of an open arc's control polygon that lie at a pixel corner of
/// `moved` to their new place.
fn move_ends(ctrl: &mut [Point2<f64>], moved: &Moved) {
    if moved.is_empty() {
        return;
    }
    let n = ctrl.len();
    for k in [0, n.saturating_sub(1)] {
        if let Some(p) = ctrl.get(k) {
            if let Some(q) = moved.get(&(p.x.round() as i64, p.y.round() as i64)) {
                ctrl[k] = *q;
            }
        }
    }
}

type StartMap = HashMap<(u32, u32, u8), (usize, bool)>;

fn start_map(net: &BoundaryNetwork) -> StartMap {
    let mut m = HashMap::new();
    for (i, a) in net.arcs.iter().enumerate() {
        if !a.closed {
            m.insert(a.start, (i, false));
            m.insert(a.end, (i, true));
        }
    }
    m
}

fn directed<'a>(
    pts: &'a [Point2<f64>],
    reversed: bool,
) -> Box<dyn Iterator<Item = Point2<f64>> + 'a> {
    if reversed {
        Box::new(pts.iter().rev().copied())
    } else {
        Box::new(pts.iter().copied())
    }
}

fn assemble(
    net: &BoundaryNetwork,
    ctrl: &[Vec<Point2<f64>>],
    dropped: &[bool],
    devs: &[f64],
    starts: &StartMap,
    inside: impl Fn(u32) -> bool,
) -> Vec<PartitionRing> {
    let use_of = |a: &Arc| -> Option<bool> {
        match (inside(a.left), inside(a.right)) {
            (true, false) => Some(false),
            (false, true) => Some(true),
            _ => None,
        }
    };
    let mut out = Vec::new();
    let mut used = vec![false; net.arcs.len()];
    for (i, a) in net.arcs.iter().enumerate() {
        if used[i] || dropped[i] {
            continue;
        }
        let Some(rev) = use_of(a) else { continue };
        if a.closed {
            used[i] = true;
            let pts: Vec<Point2<f64>> = directed(&ctrl[i], rev).collect();
            let raw: Vec<Point2<f64>> = directed(&a.points, rev).collect();
            out.push(PartitionRing {
                arcs: vec![(i, rev)],
                control_vertices: pts.len(),
                area: crate::signed_area(&pts),
                points: pts,
                contour_points: a.points.len(),
                max_deviation: devs[i],
                contour_area: crate::signed_area(&raw),
            });
            continue;
        }
        // chain open arcs through junctions
        let mut seq = Vec::new();
        let mut cur = (i, rev);
        loop {
            if used[cur.0] {
                break;
            }
            used[cur.0] = true;
            seq.push(cur);
            let arc = &net.arcs[cur.0];
            // arrival state at the end junction
            let (ex, ey, back) = if cur.1 { arc.start } else { arc.end };
            let din = ((back as usize) + 2) & 3;
            // tightest turn first: left, straight, right (the 4-connected rule)
            let next = [(din + 1) & 3, din, (din + 3) & 3]
                .into_iter()
                .filter_map(|d| starts.get(&(ex, ey, d as u8)).copied())
                .find(|&(j, r)| use_of(&net.arcs[j]) == Some(r));
            match next {
                Some(nx) => cur = nx,
                None => break,
            }
        }
        let mut pts = Vec::new();
        let mut raw = Vec::new();
        let mut contour_points = 0;
        let mut dev = 0.0f64;
        for (s, &(j, r)) in seq.iter().enumerate() {
            let c: Vec<Point2<f64>> = directed(&ctrl[j], r).collect();
            // the piece's end is the next piece's start, except where a ring passes a junction
            // on two visits placed apart (`abstract_partition_within`): then both are kept,
            // and the step between them is matched by one back elsewhere on the ring
            let (nj, nr) = seq[(s + 1) % seq.len()];
            let next_first = if nr {
                ctrl[nj].last()
            } else {
                ctrl[nj].first()
            };
            let keep_end = c.len() > 1 && c.last() != next_first;
            pts.extend_from_slice(&c[..c.len() - usize::from(!keep_end && !c.is_empty())]);
            let rr: Vec<Point2<f64>> = directed(&net.arcs[j].points, r).collect();
            raw.extend_from_slice(&rr[..rr.len().saturating_sub(1)]);
            contour_points += net.arcs[j].points.len().saturating_sub(2);
            dev = dev.max(devs[j]);
        }
        out.push(PartitionRing {
            arcs: seq,
            control_vertices: pts.len(),
            area: crate::signed_area(&pts),
            points: pts,
            contour_points,
            max_deviation: dev,
            contour_area: crate::signed_area(&raw),
        });
    }
    out
}
