//! The partition contract: any set of part claims → a partition of the observation mask.
//!
//! Stage G composes the parts' area splines by their exact sum, which equals the whole's field
//! only when the parts partition the observation: every foreground pixel in exactly one part,
//! nothing outside the mask, each part 8-connected. Backends such as SAM return masks that
//! overlap, leave pixels unclaimed and reach outside the mask; [`Partitioner::resolve`] turns
//! any such set of [`Claim`]s into a partition, in five steps:
//!
//! 1. **Duplicates merge.** Two claims whose in-mask pixels overlap with an IoU of at least
//!    [`PartitionOptions::duplicate_iou`] are one claim (prompts joined, the higher score kept,
//!    the priority of each pixel the larger of the two).
//! 2. **Highest claim wins.** A mask pixel claimed by several parts goes to the one of highest
//!    priority there: the logit for a [`ClaimMap::Logits`] claim, the claim's score for a
//!    [`ClaimMap::Mask`]; ties go to the smaller claim (the more specific one), then the
//!    earlier. Claims outside the mask are ignored.
//! 3. **Unclaimed pixels go to the geodesically nearest part.** A breadth-first flood from
//!    every claimed pixel through the mask's 8-connected pixels (chessboard steps, so the
//!    distance is the number of 8-neighbour steps inside the mask; ties to the part whose
//!    front arrived first in raster order). A mask component that no claim reaches becomes a
//!    part of its own (answering no prompt, score 0).
//! 4. **Pieces and slivers join their neighbour.** Each part's 8-connected pieces are found;
//!    the largest piece stays the part, every other piece, and every part whose area is below
//!    [`PartitionOptions::min_area`] px, joins the neighbouring part it shares the longest
//!    boundary with (the most 4-adjacent pixel pairs, or 8-adjacent ones when it touches only
//!    at corners), smallest first. A piece with no neighbour (a small component of the mask)
//!    stays a part of its own.
//! 5. **Order.** Parts keep the order of the claims they come from; parts made in step 3
//!    follow, in raster order of their first pixel.
//!
//! The result is a [`Segmentation`] with [`Segmentation::partition`] `true`, and a
//! [`PartitionReport`] counting what each step changed. Cost: O(pixels · claims) for step 2,
//! O(pixels) for the others.

use std::collections::{HashMap, VecDeque};

use ndarray::{Array2, ArrayView2};

use crate::{Part, PerceptError, Scene, Segmentation, Segmenter};

/// What a claim says about each pixel.
#[derive(Debug, Clone, PartialEq)]
pub enum ClaimMap {
    /// A binary mask (`true` = claimed); every claimed pixel has the claim's score as priority.
    Mask(Array2<bool>),
    /// A logit map: pixels whose logit exceeds `threshold` are claimed, with the logit as
    /// priority (SAM's mask logits, threshold 0).
    Logits {
        /// The logits, of the mask's shape; every value must be finite.
        logits: Array2<f32>,
        /// Pixels with a logit above this are claimed.
        threshold: f32,
    },
}

/// One part as a backend proposes it, before it is made part of a partition.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// The pixels claimed and their priorities.
    pub map: ClaimMap,
    /// Indices of the positive prompts it answers.
    pub prompts: Vec<usize>,
    /// The backend's confidence (as [`Part::score`]).
    pub score: f32,
    /// Name of the backend.
    pub backend: String,
}

impl Claim {
    /// A claim from a [`Part`] (its mask, prompts, score and backend).
    pub fn from_part(part: Part) -> Self {
        Self {
            map: ClaimMap::Mask(part.mask),
            prompts: part.prompts,
            score: part.score,
            backend: part.backend,
        }
    }

    fn dim(&self) -> (usize, usize) {
        match &self.map {
            ClaimMap::Mask(m) => m.dim(),
            ClaimMap::Logits { logits, .. } => logits.dim(),
        }
    }

    /// The claim's priorities, as flat slices (the claim in standard layout).
    fn priorities(&self) -> Priorities<'_> {
        match &self.map {
            ClaimMap::Mask(m) => Priorities::Mask(m.as_slice().unwrap_or(&[]), self.score),
            ClaimMap::Logits { logits, threshold } => {
                Priorities::Logits(logits.as_slice().unwrap_or(&[]), *threshold)
            }
        }
    }
}

/// A claim's priorities by flat pixel index.
#[derive(Clone, Copy)]
enum Priorities<'a> {
    Mask(&'a [bool], f32),
    Logits(&'a [f32], f32),
}

impl Priorities<'_> {
    /// The priority at flat index `i`, `None` where the claim does not claim the pixel.
    #[inline]
    fn get(self, i: usize) -> Option<f32> {
        match self {
            Priorities::Mask(m, score) => m.get(i).copied().filter(|&b| b).map(|_| score),
            Priorities::Logits(l, threshold) => l.get(i).copied().filter(|&v| v > threshold),
        }
    }
}

/// Options of [`Partitioner`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartitionOptions {
    /// Parts (and pieces of parts) smaller than this many pixels join the neighbour they share
    /// the longest boundary with. Default `16` px (a 4×4 square: smaller parts cannot carry a
    /// control polygon of their own at the default kernel radius). `0` or `1` keeps every part.
    pub min_area: usize,
    /// Claims whose in-mask pixels overlap with at least this IoU are merged. In (0, 1].
    /// Default `0.9`.
    pub duplicate_iou: f32,
}

impl PartitionOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        min_area: 16,
        duplicate_iou: 0.9,
    };

    /// Sets [`PartitionOptions::min_area`].
    pub fn with_min_area(mut self, min_area: usize) -> Self {
        self.min_area = min_area;
        self
    }

    /// Sets [`PartitionOptions::duplicate_iou`].
    pub fn with_duplicate_iou(mut self, duplicate_iou: f32) -> Self {
        self.duplicate_iou = duplicate_iou;
        self
    }

    /// Checks the options: `duplicate_iou` in (0, 1].
    pub fn validate(&self) -> Result<(), PerceptError> {
        if !(self.duplicate_iou > 0.0 && self.duplicate_iou <= 1.0) {
            return Err(PerceptError::InvalidOption {
                name: "PartitionOptions::duplicate_iou",
                value: self.duplicate_iou.to_string(),
                reason: "must lie in (0, 1]",
            });
        }
        Ok(())
    }
}

impl Default for PartitionOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What [`Partitioner::resolve`] changed, step by step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PartitionReport {
    /// Claims given.
    pub claims: usize,
    /// Claims merged into another as duplicates (step 1).
    pub duplicates_merged: usize,
    /// Claims with no pixel inside the mask, dropped.
    pub empty_claims: usize,
    /// Claimed pixels outside the mask, ignored.
    pub outside_pixels: usize,
    /// Mask pixels claimed by two or more claims (step 2).
    pub contested_pixels: usize,
    /// Mask pixels no claim reached, given to the nearest part (step 3).
    pub unclaimed_pixels: usize,
    /// Mask components no claim reached, made parts of their own (step 3).
    pub new_parts: usize,
    /// Pieces and slivers joined to a neighbour (step 4).
    pub pieces_joined: usize,
    /// Parts in the partition.
    pub parts: usize,
}

/// Turns claims into a partition of a mask. See the [module docs](self).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Partitioner {
    /// The options.
    pub options: PartitionOptions,
}

/// No part (label 0 is outside the mask; labels are `1 + claim index`).
const NONE: u32 = 0;

impl Partitioner {
    /// A partitioner with the given options.
    pub fn new(options: PartitionOptions) -> Self {
        Self { options }
    }

    /// The parts of `segmentation` made a partition of `mask` (see [`Partitioner::resolve`]).
    /// A segmentation that is already a partition of 8-connected parts of at least
    /// [`PartitionOptions::min_area`] px comes back with the same parts.
    pub fn partition(
        &self,
        mask: ArrayView2<'_, bool>,
        segmentation: Segmentation,
    ) -> Result<(Segmentation, PartitionReport), PerceptError> {
        let backend = segmentation.backend;
        let claims = segmentation
            .parts
            .into_iter()
            .map(Claim::from_part)
            .collect();
        self.resolve(mask, claims, &backend)
    }

    /// Resolves `claims` into a partition of `mask`, named `backend`. Errors: a claim whose map
    /// does not have the mask's shape ([`PerceptError::ClaimShape`]), a non-finite logit or
    /// threshold ([`PerceptError::InvalidLogit`]), invalid options, an empty mask.
    pub fn resolve(
        &self,
        mask: ArrayView2<'_, bool>,
        claims: Vec<Claim>,
        backend: &str,
    ) -> Result<(Segmentation, PartitionReport), PerceptError> {
        self.options.validate()?;
        let (rows, cols) = mask.dim();
        if rows == 0 || cols == 0 {
            return Err(PerceptError::EmptyMask { rows, cols });
        }
        let claims = claims
            .into_iter()
            .enumerate()
            .map(|(i, c)| standard_claim(i, c, (rows, cols)))
            .collect::<Result<Vec<_>, _>>()?;
        let mask = mask.as_standard_layout();
        let inside = mask.as_slice().unwrap_or(&[]);
        let mut report = PartitionReport {
            claims: claims.len(),
            ..PartitionReport::default()
        };
        let cover = Coverage::new(&claims, rows, cols);
        let (group, size) =
            group_duplicates(&cover, inside, self.options.duplicate_iou, &mut report);
        let mut labels = assign(&cover, inside, &group, &size, &mut report);
        // a group's prompts are its claims', its score their best
        let mut infos: Vec<Info> = claims
            .iter()
            .map(|c| Info {
                prompts: c.prompts.clone(),
                score: c.score,
                backend: c.backend.clone(),
            })
            .collect();
        for (k, &g) in group.iter().enumerate() {
            if g != k {
                let (prompts, score) = (infos[k].prompts.clone(), infos[k].score);
                let into = &mut infos[g];
                for p in prompts {
                    if !into.prompts.contains(&p) {
                        into.prompts.push(p);
                    }
                }
                into.score = into.score.max(score);
            }
        }
        fill_unclaimed(
            &mut labels,
            inside,
            rows,
            cols,
            &mut infos,
            backend,
            &mut report,
        );
        join_pieces(
            &mut labels,
            rows,
            cols,
            self.options.min_area,
            &mut infos,
            &mut report,
        );
        let parts = collect_parts(&labels, rows, cols, infos);
        report.parts = parts.len();
        let mut segmentation = Segmentation::new(parts, backend, mask.view());
        segmentation.partition = true;
        debug_assert!(crate::is_partition(&segmentation.parts, mask.view()));
        Ok((segmentation, report))
    }
}

/// The prompts, score and backend of a label.
struct Info {
    prompts: Vec<usize>,
    score: f32,
    backend: String,
}

/// A claim checked and in standard layout.
fn standard_claim(index: usize, mut c: Claim, dim: (usize, usize)) -> Result<Claim, PerceptError> {
    if c.dim() != dim {
        let (found_rows, found_cols) = c.dim();
        return Err(PerceptError::ClaimShape {
            index,
            rows: dim.0,
            cols: dim.1,
            found_rows,
            found_cols,
        });
    }
    c.map = match c.map {
        ClaimMap::Mask(m) => ClaimMap::Mask(m.as_standard_layout().into_owned()),
        ClaimMap::Logits { logits, threshold } => {
            if !threshold.is_finite() {
                return Err(PerceptError::InvalidLogit {
                    index,
                    row: 0,
                    col: 0,
                    value: threshold,
                    what: "threshold",
                });
            }
            if let Some(((row, col), &value)) = logits.indexed_iter().find(|(_, v)| !v.is_finite())
            {
                return Err(PerceptError::InvalidLogit {
                    index,
                    row,
                    col,
                    value,
                    what: "logit",
                });
            }
            ClaimMap::Logits {
                logits: logits.as_standard_layout().into_owned(),
                threshold,
            }
        }
    };
    Ok(c)
}

/// Which claims claim each pixel: per row, the claims whose bounding box meets it.
struct Coverage<'a> {
    maps: Vec<Priorities<'a>>,
    /// Per row, the claims whose claimed pixels reach into it, with their column range.
    rows: Vec<Vec<(usize, usize, usize)>>,
    cols: usize,
}

impl<'a> Coverage<'a> {
    fn new(claims: &'a [Claim], rows: usize, cols: usize) -> Self {
        let maps: Vec<Priorities<'a>> = claims.iter().map(Claim::priorities).collect();
        let mut per_row = vec![Vec::new(); rows];
        for (k, m) in maps.iter().enumerate() {
            for (r, list) in per_row.iter_mut().enumerate() {
                let row = r * cols..(r + 1) * cols;
                let first = row.clone().find(|&i| m.get(i).is_some());
                if let Some(lo) = first {
                    let hi = row.rev().find(|&i| m.get(i).is_some()).unwrap_or(lo);
                    list.push((k, lo - r * cols, hi - r * cols));
                }
            }
        }
        Self {
            maps,
            rows: per_row,
            cols,
        }
    }

    /// The claims of pixel `i` with their priorities.
    fn claimers(&self, i: usize, out: &mut Vec<(usize, f32)>) {
        out.clear();
        let (r, c) = (i / self.cols, i % self.cols);
        for &(k, lo, hi) in &self.rows[r] {
            if (lo..=hi).contains(&c) {
                if let Some(p) = self.maps[k].get(i) {
                    out.push((k, p));
                }
            }
        }
    }
}

/// Step 1: each claim whose in-mask pixels overlap those of an earlier claim with IoU ≥
/// `min_iou` joins that claim's group (the first such); returns each claim's group (the index
/// of its first claim) and each claim's in-mask area.
fn group_duplicates(
    cover: &Coverage<'_>,
    inside: &[bool],
    min_iou: f32,
    report: &mut PartitionReport,
) -> (Vec<usize>, Vec<usize>) {
    let k = cover.maps.len();
    let mut size = vec![0usize; k];
    let mut both: HashMap<(usize, usize), usize> = HashMap::new();
    let mut list = Vec::new();
    for (i, &m) in inside.iter().enumerate() {
        cover.claimers(i, &mut list);
        if !m {
            report.outside_pixels += list.len();
            continue;
        }
        for (x, &(a, _)) in list.iter().enumerate() {
            size[a] += 1;
            for &(b, _) in &list[x + 1..] {
                *both.entry((a, b)).or_insert(0) += 1;
            }
        }
    }
    let mut group: Vec<usize> = (0..k).collect();
    for b in 0..k {
        let dup = (0..b).find(|&a| {
            let i = both.get(&(a, b)).copied().unwrap_or(0);
            let u = size[a] + size[b] - i;
            u > 0 && i as f32 >= min_iou * u as f32
        });
        if let Some(a) = dup {
            group[b] = group[a];
            report.duplicates_merged += 1;
        }
    }
    (group, size)
}

/// Step 2: each mask pixel to the claim of highest priority (ties: the smaller claim, then
/// the earlier), labelled with its group: `1 + group`, [`NONE`] where no claim reaches.
fn assign(
    cover: &Coverage<'_>,
    inside: &[bool],
    group: &[usize],
    size: &[usize],
    report: &mut PartitionReport,
) -> Vec<u32> {
    let mut labels = vec![NONE; inside.len()];
    let mut list = Vec::new();
    for (i, &m) in inside.iter().enumerate() {
        if !m {
            continue;
        }
        cover.claimers(i, &mut list);
        let mut best: Option<(f32, usize, usize)> = None;
        for &(k, p) in &list {
            let better = match best {
                None => true,
                Some((bp, bs, _)) => p > bp || (p == bp && size[k] < bs),
            };
            if better {
                best = Some((p, size[k], k));
            }
        }
        if let Some(&(first, _)) = list.first() {
            if list.iter().any(|&(k, _)| group[k] != group[first]) {
                report.contested_pixels += 1;
            }
        }
        if let Some((_, _, k)) = best {
            labels[i] = group[k] as u32 + 1;
        }
    }
    report.empty_claims = (0..group.len())
        .filter(|&k| group[k] == k && size[k] == 0)
        .count();
    labels
}

/// The 8 neighbours of pixel `i` in a `rows × cols` raster.
fn neighbours8(i: usize, rows: usize, cols: usize) -> impl Iterator<Item = usize> {
    let (r, c) = ((i / cols) as isize, (i % cols) as isize);
    (-1isize..=1)
        .flat_map(move |dr| (-1isize..=1).map(move |dc| (dr, dc)))
        .filter(|&d| d != (0, 0))
        .filter_map(move |(dr, dc)| {
            let (rr, cc) = (r + dr, c + dc);
            (rr >= 0 && cc >= 0 && (rr as usize) < rows && (cc as usize) < cols)
                .then(|| rr as usize * cols + cc as usize)
        })
}

/// Step 3: unclaimed mask pixels to the geodesically nearest part (breadth-first through the
/// mask's 8-neighbours); a mask component no claim reaches becomes a new part.
fn fill_unclaimed(
    labels: &mut [u32],
    inside: &[bool],
    rows: usize,
    cols: usize,
    infos: &mut Vec<Info>,
    backend: &str,
    report: &mut PartitionReport,
) {
    let mut queue: VecDeque<usize> = (0..labels.len()).filter(|&i| labels[i] != NONE).collect();
    report.unclaimed_pixels = (0..labels.len())
        .filter(|&i| inside[i] && labels[i] == NONE)
        .count();
    let flood = |labels: &mut [u32], queue: &mut VecDeque<usize>| {
        while let Some(i) = queue.pop_front() {
            let l = labels[i];
            for j in neighbours8(i, rows, cols) {
                if inside[j] && labels[j] == NONE {
                    labels[j] = l;
                    queue.push_back(j);
                }
            }
        }
    };
    flood(labels, &mut queue);
    // components no claim reached
    for i in 0..labels.len() {
        if inside[i] && labels[i] == NONE {
            infos.push(Info {
                prompts: Vec::new(),
                score: 0.0,
                backend: backend.to_string(),
            });
            labels[i] = infos.len() as u32;
            report.new_parts += 1;
            queue.push_back(i);
            flood(labels, &mut queue);
        }
    }
}

/// 8-connected components of `mask`: a label per pixel, 0 outside, `1..=n` inside.
#[cfg(feature = "sam")]
pub(crate) fn components8(mask: ArrayView2<'_, bool>) -> Array2<u32> {
    let (rows, cols) = mask.dim();
    let inside: Vec<u32> = mask.iter().map(|&b| u32::from(b)).collect();
    let (piece, _) = pieces(&inside, rows, cols);
    let labels = piece
        .into_iter()
        .map(|p| if p == usize::MAX { 0 } else { p as u32 + 1 })
        .collect();
    Array2::from_shape_vec((rows, cols), labels).unwrap_or_else(|_| Array2::zeros((rows, cols)))
}

/// 8-connected pieces of equal label: a piece index per pixel (`usize::MAX` outside) and each
/// piece's (label, area).
fn pieces(labels: &[u32], rows: usize, cols: usize) -> (Vec<usize>, Vec<(u32, usize)>) {
    let mut piece = vec![usize::MAX; labels.len()];
    let mut info = Vec::new();
    let mut stack = Vec::new();
    for s in 0..labels.len() {
        if labels[s] == NONE || piece[s] != usize::MAX {
            continue;
        }
        let id = info.len();
        let l = labels[s];
        let mut area = 0usize;
        piece[s] = id;
        stack.push(s);
        while let Some(i) = stack.pop() {
            area += 1;
            for j in neighbours8(i, rows, cols) {
                if labels[j] == l && piece[j] == usize::MAX {
                    piece[j] = id;
                    stack.push(j);
                }
            }
        }
        info.push((l, area));
    }
    (piece, info)
}

/// Contacts of the pieces marked in `from`: per piece, the other pieces it touches with their
/// 4-adjacent and 8-adjacent (corner only) pixel pair counts.
fn contacts(
    piece: &[usize],
    rows: usize,
    cols: usize,
    from: &[bool],
) -> Vec<HashMap<usize, (usize, usize)>> {
    let mut out = vec![HashMap::new(); from.len()];
    for i in 0..piece.len() {
        let a = piece[i];
        if a == usize::MAX || !from[a] {
            continue;
        }
        let (r, c) = (i / cols, i % cols);
        for j in neighbours8(i, rows, cols) {
            let b = piece[j];
            if b == usize::MAX || b == a {
                continue;
            }
            let e = out[a].entry(b).or_insert((0, 0));
            if j / cols == r || j % cols == c {
                e.0 += 1;
            } else {
                e.1 += 1;
            }
        }
    }
    out
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Step 4: every piece of a part but its largest, and every part below `min_area`, joins the
/// neighbouring group it shares the longest boundary with, smallest first. A group left
/// without its label's main piece (an isolated stray piece) gets a label of its own.
fn join_pieces(
    labels: &mut [u32],
    rows: usize,
    cols: usize,
    min_area: usize,
    infos: &mut Vec<Info>,
    report: &mut PartitionReport,
) {
    let (piece, info) = pieces(labels, rows, cols);
    let n = info.len();
    // the largest piece of each label (first on ties) is its main piece
    let mut main: HashMap<u32, usize> = HashMap::new();
    for (p, &(l, a)) in info.iter().enumerate() {
        let e = main.entry(l).or_insert(p);
        if a > info[*e].1 {
            *e = p;
        }
    }
    let is_main = |p: usize| main.get(&info[p].0) == Some(&p);
    let settled: Vec<bool> = (0..n)
        .map(|p| is_main(p) && info[p].1 >= min_area)
        .collect();
    if settled.iter().all(|&s| s) {
        return;
    }
    let unsettled: Vec<bool> = settled.iter().map(|&s| !s).collect();
    let touch = contacts(&piece, rows, cols, &unsettled);
    let mut parent: Vec<usize> = (0..n).collect();
    let mut area: Vec<usize> = info.iter().map(|x| x.1).collect();
    let mut members: Vec<Vec<usize>> = (0..n).map(|p| vec![p]).collect();
    let mut order: Vec<usize> = (0..n).filter(|&p| !settled[p]).collect();
    order.sort_by_key(|&p| (info[p].1, p));
    for p in order {
        let g = find(&mut parent, p);
        if g != p || (is_main(p) && area[g] >= min_area) {
            continue; // absorbed already, or grown to a part of its own
        }
        // the neighbouring group with the longest shared boundary (lowest index on ties)
        let mut shared: HashMap<usize, (usize, usize)> = HashMap::new();
        for &m in &members[g] {
            for (&q, &pairs) in &touch[m] {
                let h = find(&mut parent, q);
                if h != g {
                    let e = shared.entry(h).or_insert((0, 0));
                    e.0 += pairs.0;
                    e.1 += pairs.1;
                }
            }
        }
        let Some((&h, _)) = shared.iter().max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0))) else {
            continue; // an isolated piece stays a part of its own
        };
        report.pieces_joined += 1;
        parent[g] = h;
        area[h] += area[g];
        let moved = std::mem::take(&mut members[g]);
        members[h].extend(moved);
    }
    // each group's label: its settled piece's, else its largest piece's while no other group
    // has that label, else a new one
    let mut best: HashMap<usize, (bool, usize, usize)> = HashMap::new();
    for p in 0..n {
        let g = find(&mut parent, p);
        let key = (settled[p], info[p].1, usize::MAX - p);
        let e = best.entry(g).or_insert(key);
        if key > *e {
            *e = key;
        }
    }
    let mut groups: Vec<(usize, (bool, usize, usize))> = best.into_iter().collect();
    // settled groups first, then the larger ones
    groups.sort_by_key(|g| std::cmp::Reverse(g.1));
    let mut taken: HashMap<u32, usize> = HashMap::new();
    let mut group_label: HashMap<usize, u32> = HashMap::new();
    for (g, (_, _, inv)) in groups {
        let l = info[usize::MAX - inv].0;
        let label = if taken.contains_key(&l) {
            let src = &infos[l as usize - 1];
            infos.push(Info {
                prompts: Vec::new(),
                score: src.score,
                backend: src.backend.clone(),
            });
            infos.len() as u32
        } else {
            l
        };
        taken.insert(label, g);
        group_label.insert(g, label);
    }
    for i in 0..labels.len() {
        let p = piece[i];
        if p != usize::MAX {
            let g = find(&mut parent, p);
            labels[i] = group_label[&g];
        }
    }
}

/// Step 5: the labels as parts, in label order; labels left without pixels are dropped.
fn collect_parts(labels: &[u32], rows: usize, cols: usize, infos: Vec<Info>) -> Vec<Part> {
    let mut masks: Vec<Option<Array2<bool>>> = vec![None; infos.len()];
    for (i, &l) in labels.iter().enumerate() {
        if l == NONE {
            continue;
        }
        let m = masks[l as usize - 1].get_or_insert_with(|| Array2::from_elem((rows, cols), false));
        m[[i / cols, i % cols]] = true;
    }
    masks
        .into_iter()
        .zip(infos)
        .filter_map(|(m, info)| {
            m.map(|mask| Part {
                mask,
                prompts: info.prompts,
                score: info.score,
                backend: info.backend,
            })
        })
        .collect()
}

/// A segmenter whose every segmentation is made a partition of the scene's mask by a
/// [`Partitioner`] (see [`SegmenterExt::partitioned`](crate::SegmenterExt::partitioned)).
#[derive(Debug)]
pub struct Partitioned<S> {
    /// The segmenter whose parts are resolved.
    pub inner: S,
    /// The resolution step.
    pub partitioner: Partitioner,
    last_report: Option<PartitionReport>,
}

impl<S: Segmenter> Partitioned<S> {
    /// `inner`'s segmentations resolved by `partitioner`.
    pub fn new(inner: S, partitioner: Partitioner) -> Self {
        Self {
            inner,
            partitioner,
            last_report: None,
        }
    }

    /// What the partition step changed in the last segmentation.
    pub fn last_report(&self) -> Option<&PartitionReport> {
        self.last_report.as_ref()
    }
}

impl<S: Segmenter> Segmenter for Partitioned<S> {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        let segmentation = self.inner.segment(scene)?;
        let (segmentation, report) = self.partitioner.partition(scene.mask, segmentation)?;
        self.last_report = Some(report);
        Ok(segmentation)
    }

    fn name(&self) -> &str {
        self.inner.name()
    }

    fn keeps_mask(&self) -> bool {
        self.inner.keeps_mask()
    }

    fn steps(&self) -> Vec<crate::Step> {
        self.inner.steps()
    }
}
