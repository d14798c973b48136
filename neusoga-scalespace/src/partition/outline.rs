//! The outline of a partition within a whole's geometry: the whole's rings cut at the junctions
//! the partition's arcs meet them, each piece oriented like the ring it belongs to.

use super::*;

/// A pixel corner (a junction), in integer coordinates.
pub(super) type Corner = (i64, i64);

/// The vertex of each visit (junction, contour, traced point before it) in a ring.
pub(super) type VisitAt = HashMap<(Corner, usize, usize), usize>;

/// The new places of moved junctions.
pub(super) type Moved = HashMap<Corner, Point2<f64>>;

/// Key of a traced point (mid-edge points have half-integer coordinates).
pub(super) fn half_key(p: Point2<f64>) -> (i64, i64) {
    ((2.0 * p.x).round() as i64, (2.0 * p.y).round() as i64)
}

/// The fixed control polygons of the outline arcs (pieces of `whole`'s rings) and the new
/// places of the outline junctions; `None` when `whole` does not fit the network.
pub(super) fn outline_from(
    network: &BoundaryNetwork,
    whole: &crate::MaskGeometry,
) -> Option<(Vec<FixedArc>, Moved)> {
    // traced point → (contour, index along it), contour → ring
    let mut contour_of: HashMap<(i64, i64), (usize, usize)> = HashMap::new();
    for (k, c) in whole.contours.iter().enumerate() {
        for (i, &p) in c.points.iter().enumerate() {
            contour_of.insert(half_key(p), (k, i));
        }
    }
    // whether the outline arcs run along their contours (and rings) or against them: every
    // outline arc has the region on the same side, so one arc with two traced points tells
    let along = network.arcs.iter().find_map(|a| {
        let mids = if a.closed {
            &a.points[..]
        } else {
            a.points.get(1..a.points.len().saturating_sub(1))?
        };
        let (&(k1, i1), &(k2, i2)) = (
            contour_of.get(&half_key(*mids.first()?))?,
            contour_of.get(&half_key(*mids.get(1)?))?,
        );
        let n = whole.contours.get(k1)?.points.len();
        (a.right == 0 && k1 == k2).then_some((i1 + 1) % n == i2)
    });
    let mut ring_of = vec![None; whole.contours.len()];
    for (r, rep) in whole.reports.iter().enumerate() {
        *ring_of.get_mut(rep.contour)? = Some(r);
    }
    // every outline arc's ring (an open arc's second point is its first mid-edge point)
    let mut arc_ring = vec![None; network.arcs.len()];
    for (i, a) in network.arcs.iter().enumerate() {
        if a.right != 0 {
            continue;
        }
        let probe = if a.closed {
            a.points.first()?
        } else {
            a.points.get(1)?
        };
        let (contour, _) = *contour_of.get(&half_key(*probe))?;
        arc_ring[i] = Some(ring_of[contour]?);
    }
    let along = along?;
    // A visit of a ring at a junction: the contour and the index of its traced point just
    // before the junction (a ring passes a corner where two pieces of a component touch
    // diagonally twice, each visit on its own side of the corner). Both arcs that meet at a
    // visit name it alike; its place on the ring is the projection of the traced chord's
    // middle across the junction.
    let visit = |a: &Arc, at_start: bool| -> Option<(Corner, usize, usize)> {
        let (j, m) = if at_start {
            (a.points.first()?, a.points.get(1)?)
        } else {
            (
                a.points.last()?,
                a.points.get(a.points.len().checked_sub(2)?)?,
            )
        };
        let (k, im) = *contour_of.get(&half_key(*m))?;
        let n = whole.contours[k].points.len();
        // the traced point just before the junction in contour order
        let before = if at_start == along {
            (im + n - 1) % n
        } else {
            im
        };
        Some(((j.x.round() as i64, j.y.round() as i64), k, before))
    };
    let mut visits: Vec<Vec<(Corner, usize, usize)>> = vec![Vec::new(); whole.rings.len()];
    let mut ends = vec![None; network.arcs.len()];
    for (i, a) in network.arcs.iter().enumerate() {
        if let (Some(r), false) = (arc_ring[i], a.closed) {
            let pair = (visit(a, true)?, visit(a, false)?);
            for v in [pair.0, pair.1] {
                if !visits[r].contains(&v) {
                    visits[r].push(v);
                }
            }
            ends[i] = Some(pair);
        }
    }
    let mut moved = HashMap::new();
    // per ring: the ring with the visits inserted, and each visit's vertex
    let mut rings: Vec<(Vec<Point2<f64>>, VisitAt)> = Vec::new();
    for (r, vs) in visits.iter().enumerate() {
        let hints: Vec<Point2<f64>> = vs
            .iter()
            .map(|&(_, k, before)| {
                let pts = &whole.contours[k].points;
                let (p, q) = (pts[before], pts[(before + 1) % pts.len()]);
                Point2::new(0.5 * (p.x + q.x), 0.5 * (p.y + q.y))
            })
            .collect();
        let (ring, index) = insert_projections(&whole.rings[r], &hints);
        for (v, &k) in vs.iter().zip(&index) {
            moved.entry(v.0).or_insert(ring[k]);
        }
        let at = vs.iter().copied().zip(index).collect();
        rings.push((ring, at));
    }
    let mut fixed = vec![None; network.arcs.len()];
    for (i, a) in network.arcs.iter().enumerate() {
        let Some(r) = arc_ring[i] else { continue };
        let rep = &whole.reports[r];
        let (ring, at) = &rings[r];
        let piece = match ends[i] {
            None => oriented_like(ring.clone(), &a.points),
            Some((start, end)) => {
                let (from, to) = (*at.get(&start)?, *at.get(&end)?);
                ring_piece(ring, from, to, along, start == end)
            }
        };
        fixed[i] = Some((piece, rep.max_deviation, rep.source));
    }
    Some((fixed, moved))
}

/// `ring` with the projection of every point of `points` onto it inserted as a vertex (none
/// where it falls on a vertex), and the index of each projection in the new ring.
pub(super) fn insert_projections(
    ring: &[Point2<f64>],
    points: &[Point2<f64>],
) -> (Vec<Point2<f64>>, Vec<usize>) {
    let n = ring.len();
    // (segment, t, point) of each projection
    let proj: Vec<(usize, f64, Point2<f64>)> = points
        .iter()
        .map(|&p| {
            (0..n)
                .map(|s| {
                    let (a, b) = (ring[s], ring[(s + 1) % n]);
                    let e = b - a;
                    let len2 = e.norm_squared();
                    let t = if len2 > 0.0 {
                        ((p - a).dot(&e) / len2).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    let q = a + e * t;
                    (s, t, q, (p - q).norm_squared())
                })
                .min_by(|x, y| x.3.total_cmp(&y.3))
                .map(|(s, t, q, _)| (s, t, q))
                .unwrap_or((0, 0.0, p))
        })
        .collect();
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        (proj[a].0, proj[a].1)
            .partial_cmp(&(proj[b].0, proj[b].1))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut out = Vec::with_capacity(n + points.len());
    let mut index = vec![0usize; points.len()];
    let mut next = 0;
    for s in 0..n {
        out.push(ring[s]);
        while next < order.len() && proj[order[next]].0 == s {
            let (_, t, q) = proj[order[next]];
            let end = ring[(s + 1) % n];
            index[order[next]] = if t <= 1e-12 {
                out.len() - 1
            } else if t >= 1.0 - 1e-12 {
                usize::MAX // the next vertex, fixed below
            } else {
                if out.last() != Some(&q) {
                    out.push(q);
                }
                let _ = end;
                out.len() - 1
            };
            next += 1;
        }
    }
    // projections onto a segment's end are the next vertex (the first one for the last)
    for (k, idx) in index.iter_mut().enumerate() {
        if *idx == usize::MAX {
            let s = proj[k].0;
            let target = ring[(s + 1) % n];
            *idx = out.iter().position(|&p| p == target).unwrap_or(0);
        }
    }
    (out, index)
}

/// `ring` reversed if its orientation differs from the traced `like`'s.
pub(super) fn oriented_like(mut ring: Vec<Point2<f64>>, like: &[Point2<f64>]) -> Vec<Point2<f64>> {
    if (crate::signed_area(&ring) > 0.0) != (crate::signed_area(like) > 0.0) {
        ring.reverse();
    }
    ring
}

/// The piece of `ring` from vertex `from` to vertex `to` (both included), along the ring's
/// orientation if `forward`, else against it; `looped`: the arc leaves and returns to one
/// junction (the whole ring).
pub(super) fn ring_piece(
    ring: &[Point2<f64>],
    from: usize,
    to: usize,
    forward: bool,
    looped: bool,
) -> Vec<Point2<f64>> {
    let n = ring.len();
    if from == to && !looped {
        // two junctions projected onto one vertex
        return vec![ring[from], ring[to]];
    }
    let step = if forward { 1 } else { n - 1 };
    let mut v = vec![ring[from]];
    let mut k = from;
    loop {
        k = (k + step) % n;
        v.push(ring[k]);
        if k == to || v.len() > n {
            break;
        }
    }
    v
}
