//! Comparing models: a descriptor distance from the invariants, and the area of the symmetric
//! difference after aligning one model onto the other by its invariants.

use nalgebra::{Point2, Vector2};
use neusoga_areaspline::{rings_mask, Model, Ring};
use serde::Serialize;

use crate::Analysis;

/// The symbolic descriptor of a model: the seven Hu invariants of `G` as
/// `−sign(h)·log₁₀|h|` (0 for `h = 0`; OpenCV's `matchShapes` scale; the seventh, which changes
/// sign under a reflection, as `−log₁₀|h|`), the elongation
/// `σ_minor / σ_major` and the compactness `4π·area / perimeter²`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Descriptor(pub [f64; 9]);

impl Descriptor {
    /// The descriptor of an analysis.
    pub fn of(a: &Analysis) -> Descriptor {
        let inv = &a.invariants;
        let mut d = [0.0; 9];
        for (k, &h) in inv.hu.iter().enumerate() {
            d[k] = log_hu(if k == 6 { h.abs() } else { h });
        }
        let [major, minor] = inv.principal_axes;
        d[7] = if major.sigma > 0.0 {
            minor.sigma / major.sigma
        } else {
            1.0
        };
        d[8] = if inv.perimeter > 0.0 {
            4.0 * std::f64::consts::PI * inv.area / (inv.perimeter * inv.perimeter)
        } else {
            0.0
        };
        Descriptor(d)
    }

    /// The Euclidean distance, each component divided by `scale` (1 where `scale` is 0).
    pub fn distance(&self, other: &Descriptor, scale: &[f64; 9]) -> f64 {
        self.0
            .iter()
            .zip(&other.0)
            .zip(scale)
            .map(|((a, b), s)| {
                let s = if *s > 0.0 { *s } else { 1.0 };
                ((a - b) / s).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    }
}

/// `−sign(h)·log₁₀|h|`, 0 for `h = 0`.
pub fn log_hu(h: f64) -> f64 {
    if h == 0.0 || !h.is_finite() {
        0.0
    } else {
        -h.signum() * h.abs().log10()
    }
}

/// What [`compare`] found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// [`Descriptor::distance`] of the two descriptors (unscaled).
    pub descriptor_distance: f64,
    /// `[a, b, c, d, e, f]` (`x′ = a x + b y + c`, `y′ = d x + e y + f`) mapping the second
    /// model onto the first: centroids, principal axes and `√area` matched, the rotation and
    /// reflection of least symmetric difference.
    pub transform: [f64; 6],
    /// Whether the transform reflects.
    pub reflected: bool,
    /// The area of the symmetric difference of the two control-polygon regions after the
    /// alignment (px² of the first model), on a grid of at most 512² over both.
    pub symmetric_difference: f64,
    /// Their intersection over union after the alignment.
    pub iou: f64,
}

/// Compares two analysed models (module docs): the second is aligned onto the first.
pub fn compare(a: &Model, aa: &Analysis, b: &Model, ab: &Analysis) -> Comparison {
    let ca = Point2::from(aa.invariants.centroid);
    let cb = Point2::from(ab.invariants.centroid);
    let s = (aa.invariants.area / ab.invariants.area).abs().sqrt();
    let s = if s.is_finite() && s > 0.0 { s } else { 1.0 };
    let ra: Vec<Ring> = a.parts.iter().flat_map(|p| p.rings.clone()).collect();
    let rb: Vec<Ring> = b.parts.iter().flat_map(|p| p.rings.clone()).collect();
    let axis = |x: &Analysis| x.invariants.principal_axes[0].angle_deg.to_radians();
    let mut best: Option<(f64, f64, [f64; 6], bool)> = None;
    for mirror in [false, true] {
        // the major axes matched (two ways), then every 10° for isotropic shapes
        let tb = if mirror { -axis(ab) } else { axis(ab) };
        let base = axis(aa) - tb;
        let angles = [base, base + std::f64::consts::PI]
            .into_iter()
            .chain((0..36).map(|k| k as f64 * std::f64::consts::TAU / 36.0));
        for t in angles {
            let m = similarity(s, t, mirror, cb, ca);
            let moved: Vec<Ring> = rb
                .iter()
                .map(|r| r.iter().map(|p| apply(&m, *p)).collect())
                .collect();
            let (sd, iou) = symmetric_difference(&ra, &moved);
            if best.is_none_or(|b| sd < b.0) {
                best = Some((sd, iou, m, mirror));
            }
        }
    }
    let (sd, iou, transform, reflected) =
        best.unwrap_or((0.0, 1.0, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0], false));
    Comparison {
        descriptor_distance: Descriptor::of(aa).distance(&Descriptor::of(ab), &[1.0; 9]),
        transform,
        reflected,
        symmetric_difference: sd,
        iou,
    }
}

/// `p ↦ ca + s·R(t)·M·(p − cb)` with `M` the reflection `y ↦ −y` when mirrored.
fn similarity(s: f64, t: f64, mirror: bool, cb: Point2<f64>, ca: Point2<f64>) -> [f64; 6] {
    let (sn, cs) = t.sin_cos();
    let f = if mirror { -1.0 } else { 1.0 };
    let (a, b, d, e) = (s * cs, -s * sn * f, s * sn, s * cs * f);
    let off = Vector2::new(ca.x - (a * cb.x + b * cb.y), ca.y - (d * cb.x + e * cb.y));
    [a, b, off.x, d, e, off.y]
}

fn apply(m: &[f64; 6], p: Point2<f64>) -> Point2<f64> {
    Point2::new(
        m[0] * p.x + m[1] * p.y + m[2],
        m[3] * p.x + m[4] * p.y + m[5],
    )
}

/// The symmetric difference (area) and the IoU of two sets of rings, rasterised at the pixel
/// centres of a grid of at most 512² over both.
fn symmetric_difference(a: &[Ring], b: &[Ring]) -> (f64, f64) {
    let (mut lo, mut hi) = (
        Point2::new(f64::MAX, f64::MAX),
        Point2::new(f64::MIN, f64::MIN),
    );
    for p in a.iter().chain(b).flatten() {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    if lo.x > hi.x {
        return (0.0, 1.0);
    }
    let side = (hi.x - lo.x).max(hi.y - lo.y).max(1e-9);
    let step = (side / 512.0).max(1.0);
    let (cols, rows) = (
        ((hi.x - lo.x) / step).ceil() as usize + 2,
        ((hi.y - lo.y) / step).ceil() as usize + 2,
    );
    let to_grid = |rings: &[Ring]| -> Vec<Ring> {
        rings
            .iter()
            .map(|r| {
                r.iter()
                    .map(|p| Point2::new((p.x - lo.x) / step + 1.0, (p.y - lo.y) / step + 1.0))
                    .collect()
            })
            .collect()
    };
    let (ma, mb) = (
        rings_mask(&to_grid(a), rows, cols),
        rings_mask(&to_grid(b), rows, cols),
    );
    let (mut xor, mut or) = (0usize, 0usize);
    for (x, y) in ma.iter().zip(mb.iter()) {
        xor += usize::from(x != y);
        or += usize::from(*x || *y);
    }
    let cell = step * step;
    let iou = if or == 0 {
        1.0
    } else {
        1.0 - xor as f64 / or as f64
    };
    (xor as f64 * cell, iou)
}

/// One nearest neighbour in an [`Index`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Neighbour {
    /// Its position in the collection.
    pub index: usize,
    /// The scaled descriptor distance.
    pub distance: f64,
}

/// A collection's nearest neighbours and groups ([`index`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Index {
    /// The standard deviation of each descriptor component over the collection: the
    /// distances' scale.
    pub scale: [f64; 9],
    /// For each model, its `k` nearest others, nearest first.
    pub neighbours: Vec<Vec<Neighbour>>,
    /// Groups of similar models: the connected components (of two or more) of the graph that
    /// links every pair closer than [`Index::link`], each sorted.
    pub groups: Vec<Vec<usize>>,
    /// The linking distance: where the single-linkage merge distances jump most.
    pub link: f64,
}

/// The `k` nearest neighbours of every descriptor by [`Descriptor::distance`] with each
/// component scaled by its standard deviation over the collection, and the single-linkage
/// groups cut where the merge distances jump most (`O(n²)` pairs).
pub fn index(descriptors: &[Descriptor], k: usize) -> Index {
    let n = descriptors.len();
    let mut scale = [0.0; 9];
    if n > 1 {
        for (c, s) in scale.iter_mut().enumerate() {
            let mean = descriptors.iter().map(|d| d.0[c]).sum::<f64>() / n as f64;
            let var = descriptors
                .iter()
                .map(|d| (d.0[c] - mean).powi(2))
                .sum::<f64>()
                / n as f64;
            *s = var.sqrt();
        }
    }
    let neighbours: Vec<Vec<Neighbour>> = (0..n)
        .map(|i| {
            let mut all: Vec<Neighbour> = (0..n)
                .filter(|&j| j != i)
                .map(|j| Neighbour {
                    index: j,
                    distance: descriptors[i].distance(&descriptors[j], &scale),
                })
                .collect();
            all.sort_by(|a, b| {
                a.distance
                    .total_cmp(&b.distance)
                    .then(a.index.cmp(&b.index))
            });
            all.truncate(k);
            all
        })
        .collect();
    let (groups, link) = single_linkage(descriptors, &scale);
    Index {
        scale,
        neighbours,
        groups,
        link,
    }
}

/// Single-linkage groups cut at the largest relative jump of the merge distances (those of
/// the minimum spanning tree, increasing; below 5 % of the largest they count as equal): the
/// groups are the components joined below `link`, the geometric mean of the two distances
/// around the jump.
fn single_linkage(descriptors: &[Descriptor], scale: &[f64; 9]) -> (Vec<Vec<usize>>, f64) {
    let n = descriptors.len();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(n * n.saturating_sub(1) / 2);
    for i in 0..n {
        for j in i + 1..n {
            pairs.push((descriptors[i].distance(&descriptors[j], scale), i, j));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    let mut merges: Vec<(f64, usize, usize)> = Vec::new();
    for &(d, i, j) in &pairs {
        let (a, b) = (find(&mut parent, i), find(&mut parent, j));
        if a != b {
            parent[a.max(b)] = a.min(b);
            merges.push((d, i, j));
        }
    }
    // distances within 5 % of the largest merge count as equal (a noise floor), so that the
    // jump is not between two copies that differ by rounding
    let floor = 0.05 * merges.last().map_or(0.0, |m| m.0).max(f64::MIN_POSITIVE);
    let w = |k: usize| merges[k].0.max(floor);
    let cut = (0..merges.len().saturating_sub(1))
        .max_by(|&x, &y| (w(x + 1) / w(x)).total_cmp(&(w(y + 1) / w(y))))
        .map(|k| (w(k) * w(k + 1)).sqrt());
    let Some(link) = cut else {
        return (Vec::new(), 0.0);
    };
    let mut parent: Vec<usize> = (0..n).collect();
    for &(_, i, j) in merges.iter().filter(|m| m.0 <= link) {
        let (a, b) = (find(&mut parent, i), find(&mut parent, j));
        parent[a.max(b)] = a.min(b);
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in 0..n {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    (
        groups.into_values().filter(|g| g.len() >= 2).collect(),
        link,
    )
}
