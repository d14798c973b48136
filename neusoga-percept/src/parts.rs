//! The training-free part decomposition: a seeded watershed on −EDT with neck-based merging.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap, VecDeque};

use ndarray::{Array2, ArrayView2};

use crate::scene::check_distance;
use crate::{Part, PerceptError, Scene, Segmentation, Segmenter};

/// Options of [`PartSegmenter`]: public fields, a [`Default`] (also [`PartOptions::DEFAULT`])
/// and `with_*` builder methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartOptions {
    /// Two adjacent parts are merged when the pass between them — the highest EDT value along
    /// their shared border, i.e. the half-width of the passage joining them — is at least
    /// `neck_fraction` × the larger of the two parts' core radii (their peak EDT). Below that
    /// the passage is a neck (a constriction relative to the bigger part) and the parts stay
    /// apart. Must lie in [0, 1]: 0 merges every touching pair (one part per component), 1
    /// merges only parts whose passage is as wide as the larger core.
    ///
    /// (The larger radius is used, not the smaller: a limb attached to a body — a chair's leg on
    /// its seat — passes into the body at its own full width, so against its own radius it never
    /// shows a neck.) Default: 0.7.
    pub neck_fraction: f64,
    /// Merge parts without a neck between them (see `neck_fraction`); `false` keeps the raw
    /// watershed basins, one per distinct seed. Default: `true`.
    pub merge: bool,
}

impl PartOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        neck_fraction: 0.7,
        merge: true,
    };

    /// Sets [`PartOptions::neck_fraction`].
    pub fn with_neck_fraction(mut self, value: f64) -> Self {
        self.neck_fraction = value;
        self
    }

    /// Sets [`PartOptions::merge`].
    pub fn with_merge(mut self, value: bool) -> Self {
        self.merge = value;
        self
    }

    /// Checks the options: `neck_fraction` in [0, 1].
    pub fn validate(&self) -> Result<(), PerceptError> {
        let frac = self.neck_fraction;
        if !(0.0..=1.0).contains(&frac) {
            return Err(PerceptError::InvalidOption {
                name: "PartOptions::neck_fraction",
                value: frac.to_string(),
                reason: "must lie in [0, 1]",
            });
        }
        Ok(())
    }
}

impl Default for PartOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Part decomposition by a seeded watershed on −EDT from the positive prompts.
///
/// * Each positive prompt seeds a basin at the pixel containing its centre. When that pixel is
///   outside the mask, the seed moves to the inside pixel of largest EDT within the prompt's
///   radius (at least 1.5 px) of the centre; a prompt with no inside pixel there answers no part.
///   The seed then climbs the EDT (steepest strict ascent, 8-neighbours) to a local maximum, so
///   that a prompt placed on the slope of a core seeds that core. Prompts that land on the same
///   pixel share a basin.
/// * Basins grow by priority flooding (largest EDT first, 8-connected, ties in insertion
///   order), so borders fall on the valleys of the EDT, i.e. on the necks of the shape.
/// * A connected component of the mask that no prompt reaches becomes one part answering no
///   prompt, so the parts always form a partition of the mask ([`Segmentation::partition`] is
///   `true`).
/// * Adjacent parts are merged, most-alike pair first, while the pass between them is at least
///   [`PartOptions::neck_fraction`] of the larger core radius: a disc stays one part whatever
///   the number of prompts in it, two discs joined by a thin bridge give two parts, a chair
///   silhouette splits into seat, back and legs.
///
/// The score of a part is 1 − (largest pass-to-core ratio to a neighbouring part), clamped to
/// [0, 1]: 1 for an isolated part, near 0 for a part that barely failed to merge.
///
/// Needs [`Scene::distance`] (the EDT of the mask in pixels, as from `neusoga-edt`). Deterministic.
#[derive(Debug, Clone, Copy, Default)]
pub struct PartSegmenter {
    /// The options.
    pub options: PartOptions,
}

impl PartSegmenter {
    /// A part segmenter with the given options.
    pub fn new(options: PartOptions) -> Self {
        Self { options }
    }
}

#[derive(PartialEq)]
struct Item {
    d: f32,
    seq: u64,
    r: usize,
    c: usize,
}
impl Eq for Item {}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        self.d.total_cmp(&o.d).then_with(|| o.seq.cmp(&self.seq))
    }
}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

const N8: [(isize, isize); 8] = [
    (-1, -1),
    (-1, 0),
    (-1, 1),
    (0, -1),
    (0, 1),
    (1, -1),
    (1, 0),
    (1, 1),
];

fn neighbour(
    r: usize,
    c: usize,
    dr: isize,
    dc: isize,
    rows: usize,
    cols: usize,
) -> Option<(usize, usize)> {
    let nr = r.checked_add_signed(dr)?;
    let nc = c.checked_add_signed(dc)?;
    (nr < rows && nc < cols).then_some((nr, nc))
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

impl Segmenter for PartSegmenter {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        self.options.validate()?;
        scene.validate()?;
        let dist = scene
            .distance
            .ok_or_else(|| PerceptError::MissingDistance {
                backend: self.name().to_string(),
            })?;
        check_distance(scene.mask, dist)?;
        let labels = watershed(scene.mask, dist, scene.positive);
        Ok(build_parts(scene.mask, dist, &labels, self.options))
    }

    fn name(&self) -> &str {
        "parts"
    }
}

/// Basin labels (0 = outside) and, per label `k ≥ 1`, the prompts seeding it.
pub(crate) struct Labels {
    pub(crate) labels: Array2<u32>,
    pub(crate) prompts: Vec<Vec<usize>>, // index k-1
}

fn seed_pixel(
    mask: ArrayView2<'_, bool>,
    dist: ArrayView2<'_, f32>,
    p: &crate::Prompt,
) -> Option<(usize, usize)> {
    let (rows, cols) = mask.dim();
    if let Some((r, c)) = p.pixel(rows, cols) {
        if mask[[r, c]] {
            return Some(climb(mask, dist, r, c));
        }
    }
    let [x, y] = p.center;
    let rad = p.radius.max(1.5);
    let r0 = (y - rad).floor().max(0.0) as usize;
    let r1 = ((y + rad).ceil().max(0.0) as usize).min(rows);
    let c0 = (x - rad).floor().max(0.0) as usize;
    let c1 = ((x + rad).ceil().max(0.0) as usize).min(cols);
    let mut best: Option<(f32, usize, usize)> = None;
    for r in r0..r1 {
        for c in c0..c1 {
            let (dx, dy) = (c as f64 + 0.5 - x, r as f64 + 0.5 - y);
            if mask[[r, c]] && dx * dx + dy * dy <= rad * rad {
                let d = dist[[r, c]];
                if best.is_none_or(|(bd, _, _)| d > bd) {
                    best = Some((d, r, c));
                }
            }
        }
    }
    best.map(|(_, r, c)| climb(mask, dist, r, c))
}

/// Steepest strict ascent of the EDT from (r, c), staying inside the mask.
fn climb(
    mask: ArrayView2<'_, bool>,
    dist: ArrayView2<'_, f32>,
    mut r: usize,
    mut c: usize,
) -> (usize, usize) {
    let (rows, cols) = mask.dim();
    loop {
        let mut best = (dist[[r, c]], r, c);
        for (dr, dc) in N8 {
            if let Some((nr, nc)) = neighbour(r, c, dr, dc, rows, cols) {
                if mask[[nr, nc]] && dist[[nr, nc]] > best.0 {
                    best = (dist[[nr, nc]], nr, nc);
                }
            }
        }
        if (best.1, best.2) == (r, c) {
            return (r, c);
        }
        (r, c) = (best.1, best.2);
    }
}

pub(crate) fn watershed(
    mask: ArrayView2<'_, bool>,
    dist: ArrayView2<'_, f32>,
    positive: &[crate::Prompt],
) -> Labels {
    let (rows, cols) = mask.dim();
    let mut labels = Array2::<u32>::zeros((rows, cols));
    let mut prompts: Vec<Vec<usize>> = Vec::new();
    let mut heap = BinaryHeap::new();
    let mut seq = 0u64;
    for (i, p) in positive.iter().enumerate() {
        let Some((r, c)) = seed_pixel(mask, dist, p) else {
            continue;
        };
        let l = labels[[r, c]];
        if l != 0 {
            prompts[l as usize - 1].push(i);
            continue;
        }
        prompts.push(vec![i]);
        labels[[r, c]] = prompts.len() as u32;
        heap.push(Item {
            d: dist[[r, c]],
            seq,
            r,
            c,
        });
        seq += 1;
    }
    while let Some(Item { r, c, .. }) = heap.pop() {
        let l = labels[[r, c]];
        for (dr, dc) in N8 {
            if let Some((nr, nc)) = neighbour(r, c, dr, dc, rows, cols) {
                if mask[[nr, nc]] && labels[[nr, nc]] == 0 {
                    labels[[nr, nc]] = l;
                    heap.push(Item {
                        d: dist[[nr, nc]],
                        seq,
                        r: nr,
                        c: nc,
                    });
                    seq += 1;
                }
            }
        }
    }
    // Components that no prompt reached: one part each.
    let mut queue = VecDeque::new();
    for r in 0..rows {
        for c in 0..cols {
            if mask[[r, c]] && labels[[r, c]] == 0 {
                prompts.push(Vec::new());
                let l = prompts.len() as u32;
                labels[[r, c]] = l;
                queue.push_back((r, c));
                while let Some((pr, pc)) = queue.pop_front() {
                    for (dr, dc) in N8 {
                        if let Some((nr, nc)) = neighbour(pr, pc, dr, dc, rows, cols) {
                            if mask[[nr, nc]] && labels[[nr, nc]] == 0 {
                                labels[[nr, nc]] = l;
                                queue.push_back((nr, nc));
                            }
                        }
                    }
                }
            }
        }
    }
    Labels { labels, prompts }
}

fn build_parts(
    mask: ArrayView2<'_, bool>,
    dist: ArrayView2<'_, f32>,
    basins: &Labels,
    opts: PartOptions,
) -> Segmentation {
    let (rows, cols) = mask.dim();
    let n = basins.prompts.len();
    let labels = &basins.labels;
    let mut peak = vec![0f64; n];
    for ((r, c), &l) in labels.indexed_iter() {
        if l > 0 {
            let k = l as usize - 1;
            peak[k] = peak[k].max(f64::from(dist[[r, c]]));
        }
    }
    // Pass value between adjacent basins: max over 8-adjacent pixel pairs of min(EDT).
    let mut pass: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    for r in 0..rows {
        for c in 0..cols {
            let a = labels[[r, c]];
            if a == 0 {
                continue;
            }
            for (dr, dc) in [(0, 1), (1, -1), (1, 0), (1, 1)] {
                if let Some((nr, nc)) = neighbour(r, c, dr, dc, rows, cols) {
                    let b = labels[[nr, nc]];
                    if b != 0 && b != a {
                        let key = (a.min(b) as usize - 1, a.max(b) as usize - 1);
                        let v = f64::from(dist[[r, c]].min(dist[[nr, nc]]));
                        let e = pass.entry(key).or_insert(v);
                        *e = e.max(v);
                    }
                }
            }
        }
    }
    let ratio = |p: f64, a: f64, b: f64| {
        let m = a.max(b);
        if m <= 0.0 {
            1.0
        } else {
            p / m
        }
    };
    let mut parent: Vec<usize> = (0..n).collect();
    let mut gpeak = peak.clone();
    if opts.merge {
        loop {
            // Group-level passes.
            let mut gpass: BTreeMap<(usize, usize), f64> = BTreeMap::new();
            for (&(a, b), &v) in &pass {
                let (ga, gb) = (find(&mut parent, a), find(&mut parent, b));
                if ga != gb {
                    let e = gpass.entry((ga.min(gb), ga.max(gb))).or_insert(v);
                    *e = e.max(v);
                }
            }
            let best = gpass
                .iter()
                .map(|(&(a, b), &v)| ((a, b), ratio(v, gpeak[a], gpeak[b])))
                .fold(None::<((usize, usize), f64)>, |acc, x| match acc {
                    Some(a) if a.1 >= x.1 => Some(a),
                    _ => Some(x),
                });
            match best {
                Some(((a, b), q)) if q >= opts.neck_fraction => {
                    parent[b] = a;
                    gpeak[a] = gpeak[a].max(gpeak[b]);
                }
                _ => break,
            }
        }
    }
    let roots: Vec<usize> = (0..n).map(|k| find(&mut parent, k)).collect();
    // Score: 1 − the largest remaining ratio to a neighbouring group.
    let mut worst = vec![0f64; n];
    {
        let mut gpass: BTreeMap<(usize, usize), f64> = BTreeMap::new();
        for (&(a, b), &v) in &pass {
            let (ga, gb) = (roots[a], roots[b]);
            if ga != gb {
                let e = gpass.entry((ga.min(gb), ga.max(gb))).or_insert(v);
                *e = e.max(v);
            }
        }
        for (&(a, b), &v) in &gpass {
            let q = ratio(v, gpeak[a], gpeak[b]);
            worst[a] = worst[a].max(q);
            worst[b] = worst[b].max(q);
        }
    }
    // Order groups: prompted ones by smallest prompt index, then the rest by first label.
    let mut groups: Vec<usize> = (0..n).filter(|&k| roots[k] == k).collect();
    let mut gprompts: Vec<Vec<usize>> = vec![Vec::new(); n];
    for k in 0..n {
        gprompts[roots[k]].extend_from_slice(&basins.prompts[k]);
    }
    for g in &mut gprompts {
        g.sort_unstable();
    }
    groups.sort_by_key(|&g| (gprompts[g].first().copied().unwrap_or(usize::MAX), g));
    let mut index = vec![usize::MAX; n];
    for (i, &g) in groups.iter().enumerate() {
        index[g] = i;
    }
    let mut parts: Vec<Part> = groups
        .iter()
        .map(|&g| Part {
            mask: Array2::from_elem((rows, cols), false),
            prompts: std::mem::take(&mut gprompts[g]),
            score: (1.0 - worst[g]).clamp(0.0, 1.0) as f32,
            backend: "parts".into(),
        })
        .collect();
    for ((r, c), &l) in labels.indexed_iter() {
        if l > 0 {
            let i = index[roots[l as usize - 1]];
            parts[i].mask[[r, c]] = true;
        }
    }
    Segmentation::new(parts, "parts", mask)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_defaults_builders_and_validation() {
        assert_eq!(PartOptions::DEFAULT, PartOptions::default());
        let o = PartOptions::DEFAULT
            .with_neck_fraction(0.25)
            .with_merge(false);
        assert_eq!(o.neck_fraction, 0.25);
        assert!(!o.merge);
        assert!(o.validate().is_ok());
        assert!(PartOptions::DEFAULT
            .with_neck_fraction(1.5)
            .validate()
            .is_err());
    }
}
