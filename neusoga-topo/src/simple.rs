//! Simple deformations: whether one mask is reached from another by flipping simple pixels.
//!
//! A pixel is *simple* when flipping it (foreground to background or back) changes the topology
//! of neither the foreground nor the background: with [`Connectivity::Eight`] (foreground 8,
//! background 4) exactly when the foreground of its eight neighbours forms one 8-component and
//! the background of its eight neighbours one 4-component 4-adjacent to the pixel (Rosenfeld's
//! characterisation; with [`Connectivity::Four`] the two connectivities swap). Whether a pixel
//! is simple depends only on its eight neighbours, so a sequence of simple flips is checked
//! locally, and it keeps the Betti numbers: a mask that differs from another on a few pixels
//! has the other's Betti numbers whenever those pixels can be flipped one at a time, each
//! simple when it is flipped ([`MaskDifference::is_simple`]). That answers "same Betti numbers?" in time proportional to the
//! differences instead of a scan of the whole mask.

use crate::Connectivity;
use ndarray::{ArrayView2, CowArray, Ix2};
use std::sync::OnceLock;

/// The neighbours of a pixel as `(dr, dc)`, in the bit order of the neighbourhood codes.
const NEIGHBOURS: [(isize, isize); 8] = [
    (-1, -1),
    (-1, 0),
    (-1, 1),
    (0, -1),
    (0, 1),
    (1, -1),
    (1, 0),
    (1, 1),
];

/// Number of components of the neighbours whose bit in `code` is `value`, under 8-adjacency
/// (`eight`) or 4-adjacency between the neighbours, counting only the components that hold an
/// edge neighbour of the centre if `edge_only`.
fn components(code: u8, value: bool, eight: bool, edge_only: bool) -> usize {
    let member = |k: usize| ((code >> k) & 1 == 1) == value;
    let adjacent = |u: usize, v: usize| {
        let ((ur, uc), (vr, vc)) = (NEIGHBOURS[u], NEIGHBOURS[v]);
        let (dr, dc) = ((ur - vr).abs(), (uc - vc).abs());
        if eight {
            dr.max(dc) == 1
        } else {
            dr + dc == 1
        }
    };
    let mut seen = [false; 8];
    let mut count = 0;
    for start in 0..8 {
        if seen[start] || !member(start) {
            continue;
        }
        // flood the component of `start`
        let mut stack = vec![start];
        seen[start] = true;
        let mut has_edge = false;
        while let Some(u) = stack.pop() {
            let (r, c) = NEIGHBOURS[u];
            has_edge |= r == 0 || c == 0;
            for v in 0..8 {
                if !seen[v] && member(v) && adjacent(u, v) {
                    seen[v] = true;
                    stack.push(v);
                }
            }
        }
        if has_edge || !edge_only {
            count += 1;
        }
    }
    count
}

/// Whether a pixel whose neighbourhood code is `code` is simple, per connectivity
/// (`[Four, Eight]`), indexed by the code.
fn simple_table() -> &'static [[bool; 256]; 2] {
    static TABLE: OnceLock<[[bool; 256]; 2]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [[false; 256]; 2];
        for code in 0..=255u8 {
            // Four: foreground 4-components 4-adjacent to the pixel, background 8-components
            t[0][code as usize] = components(code, true, false, true) == 1
                && components(code, false, true, false) == 1;
            // Eight: foreground 8-components, background 4-components 4-adjacent to the pixel
            t[1][code as usize] = components(code, true, true, false) == 1
                && components(code, false, false, true) == 1;
        }
        t
    })
}

/// Whether the centre of the 3×3 neighbourhood whose eight neighbours are `code` (bit `k` set
/// when neighbour `k` is foreground, neighbours in raster order: the row above left to right,
/// then left, right, then the row below) is a simple pixel under `conn`.
///
/// ```
/// use neusoga_topo::{is_simple, Connectivity};
/// // the top edge of a thick object: its three upper neighbours are background
/// assert!(is_simple(0b1111_1000, Connectivity::Eight));
/// // an interior pixel (removing it would make a hole) and an isolated one
/// assert!(!is_simple(0b1111_1111, Connectivity::Eight));
/// assert!(!is_simple(0, Connectivity::Eight));
/// // the middle of a one-pixel line (removing it would cut the line)
/// assert!(!is_simple(0b0001_1000, Connectivity::Eight));
/// ```
pub fn is_simple(code: u8, conn: Connectivity) -> bool {
    let t = simple_table();
    match conn {
        Connectivity::Four => t[0][code as usize],
        Connectivity::Eight => t[1][code as usize],
    }
}

/// The pixels where two masks of the same shape differ, and whether the second is a simple
/// deformation of the first: reached by flipping those pixels one at a time, each simple (under
/// a connectivity, pixels outside the image counting as background) in the mask of that
/// moment. Then the second mask has the Betti numbers of the first (as
/// [`crate::betti_numbers`] counts them).
///
/// ```
/// use ndarray::Array2;
/// use neusoga_topo::{betti_numbers, Connectivity, MaskDifference};
/// let square = |r0: usize, r1: usize| {
///     Array2::from_shape_fn((12, 12), |(r, c)| (r0..r1).contains(&r) && (2..10).contains(&c))
/// };
/// // a square grown by two rows: the same topology
/// let (small, large) = (square(4, 8), square(2, 8));
/// let d = MaskDifference::new(small.view(), large.view(), 100).unwrap();
/// assert_eq!(d.differing().len(), 16);
/// assert!(d.is_simple(Connectivity::Eight));
/// // a hole punched into it: not a simple deformation
/// let mut holed = large.clone();
/// holed[[5, 5]] = false;
/// let d = MaskDifference::new(large.view(), holed.view(), 100).unwrap();
/// assert_eq!(d.differing(), &[5 * 12 + 5]);
/// assert!(!d.is_simple(Connectivity::Eight));
/// assert_eq!(betti_numbers(holed.view(), Connectivity::Eight).b1, 1);
/// ```
#[derive(Debug, Clone)]
pub struct MaskDifference<'a> {
    /// The first mask, in standard layout.
    before: CowArray<'a, bool, Ix2>,
    /// Raster indices of the differing pixels, ascending.
    differing: Vec<usize>,
}

impl<'a> MaskDifference<'a> {
    /// Compares `before` and `after`: `None` when their shapes differ or more than `limit`
    /// pixels differ. Cost: one comparison of the two masks, equal stretches skipped 256
    /// pixels at a time (and 32 at a time within the others).
    pub fn new(
        before: ArrayView2<'a, bool>,
        after: ArrayView2<'_, bool>,
        limit: usize,
    ) -> Option<Self> {
        if before.dim() != after.dim() {
            return None;
        }
        let a: CowArray<'a, bool, Ix2> = if before.is_standard_layout() {
            before.into()
        } else {
            before.as_standard_layout().into_owned().into()
        };
        let b = after.as_standard_layout();
        let mut differing = Vec::new();
        {
            let (x, y) = (a.as_slice()?, b.as_slice()?);
            // equal chunks compared as memory; in the others, pieces of 32 pixels compared by a
            // branch-free fold (which vectorises), and only the unequal pieces pixel by pixel
            const CHUNK: usize = 256;
            const PIECE: usize = 32;
            for (k, (cx, cy)) in x.chunks(CHUNK).zip(y.chunks(CHUNK)).enumerate() {
                if cx == cy {
                    continue;
                }
                for (p, (px, py)) in cx.chunks(PIECE).zip(cy.chunks(PIECE)).enumerate() {
                    if !px.iter().zip(py).fold(false, |d, (u, v)| d | (u != v)) {
                        continue;
                    }
                    for (j, (u, v)) in px.iter().zip(py).enumerate() {
                        if u != v {
                            if differing.len() == limit {
                                return None;
                            }
                            differing.push(k * CHUNK + p * PIECE + j);
                        }
                    }
                }
            }
        }
        Some(MaskDifference {
            before: a,
            differing,
        })
    }

    /// Raster indices (`row * cols + col`) of the pixels where the two masks differ, ascending.
    pub fn differing(&self) -> &[usize] {
        &self.differing
    }

    /// `χ(after) − χ(before)`: the change of the Euler number (components − holes) under
    /// `conn`, from the 2×2 windows (Gray's bit quads, as [`crate::euler_number`] counts them,
    /// the image padded with background) that hold a differing pixel. Where the flips are not
    /// simple, a change says that the Betti numbers differ; no change says nothing.
    ///
    /// ```
    /// use ndarray::Array2;
    /// use neusoga_topo::{euler_number, Connectivity, MaskDifference};
    /// let a = Array2::from_shape_fn((9, 9), |(r, c)| (1..8).contains(&r) && (1..8).contains(&c));
    /// let mut b = a.clone();
    /// b[[4, 4]] = false; // a hole
    /// b[[0, 0]] = true; // a second component, touching the first at a corner
    /// let d = MaskDifference::new(a.view(), b.view(), 10).unwrap();
    /// for conn in [Connectivity::Eight, Connectivity::Four] {
    ///     assert_eq!(
    ///         d.euler_change(conn),
    ///         euler_number(b.view(), conn) - euler_number(a.view(), conn)
    ///     );
    /// }
    /// assert_eq!(d.euler_change(Connectivity::Eight), -1); // one hole more
    /// assert_eq!(d.euler_change(Connectivity::Four), 0); // and one component more
    /// ```
    pub fn euler_change(&self, conn: Connectivity) -> i64 {
        let (rows, cols) = self.before.dim();
        let Some(x) = self.before.as_slice() else {
            return 0;
        };
        if self.differing.is_empty() {
            return 0;
        }
        let rows_of = RowIndex::new(&self.differing, rows, cols);
        // the windows holding a differing pixel, by the padded position of their top left
        // pixel (row and column −1 ..= rows − 1, cols − 1, shifted by one)
        let pc = cols + 1;
        let mut windows: Vec<usize> = Vec::with_capacity(4 * self.differing.len());
        for &i in &self.differing {
            let (r, c) = (i / cols, i % cols);
            for wr in r..=r + 1 {
                for wc in c..=c + 1 {
                    windows.push(wr * pc + wc);
                }
            }
        }
        windows.sort_unstable();
        windows.dedup();
        let get = |r: isize, c: isize, after: bool| -> bool {
            if r < 0 || c < 0 || r as usize >= rows || c as usize >= cols {
                return false;
            }
            let j = r as usize * cols + c as usize;
            x[j] ^ (after && rows_of.find(j).is_some())
        };
        // 4 χ of one window: n1 − n3 ∓ 2 nD
        let quad = |wr: isize, wc: isize, after: bool| -> i64 {
            let (a, b) = (get(wr, wc, after), get(wr, wc + 1, after));
            let (d, e) = (get(wr + 1, wc, after), get(wr + 1, wc + 1, after));
            match a as u8 + b as u8 + d as u8 + e as u8 {
                1 => 1,
                3 => -1,
                2 if a == e => match conn {
                    Connectivity::Eight => -2,
                    Connectivity::Four => 2,
                },
                _ => 0,
            }
        };
        let mut change = 0;
        for w in windows {
            let (wr, wc) = ((w / pc) as isize - 1, (w % pc) as isize - 1);
            change += quad(wr, wc, true) - quad(wr, wc, false);
        }
        change / 4
    }

    /// Whether the second mask is reached from the first by flipping the differing pixels one
    /// at a time, each simple under `conn` when flipped. Flips are tried in raster order, in
    /// passes, until every pixel is flipped or a pass flips none (at most 32 passes). `false`
    /// says only that no such order was found: the Betti numbers may still agree. Cost: a few
    /// lookups per differing pixel and pass.
    pub fn is_simple(&self, conn: Connectivity) -> bool {
        let (rows, cols) = self.before.dim();
        match self.before.as_slice() {
            Some(x) => flips_are_simple(x, rows, cols, &self.differing, conn),
            None => false,
        }
    }
}

/// The differing pixels of each row: `differing[start[r]..start[r + 1]]`.
struct RowIndex<'a> {
    differing: &'a [usize],
    start: Vec<usize>,
    cols: usize,
}

impl<'a> RowIndex<'a> {
    fn new(differing: &'a [usize], rows: usize, cols: usize) -> Self {
        let mut start = vec![0usize; rows + 1];
        for &i in differing {
            start[i / cols + 1] += 1;
        }
        for r in 0..rows {
            start[r + 1] += start[r];
        }
        RowIndex {
            differing,
            start,
            cols,
        }
    }

    /// The position in `differing` of pixel `j`, if it differs.
    fn find(&self, j: usize) -> Option<usize> {
        let r = j / self.cols;
        let (lo, hi) = (self.start[r], self.start[r + 1]);
        let at = lo + self.differing[lo..hi].partition_point(|&q| q < j);
        (at < hi && self.differing[at] == j).then_some(at)
    }
}

/// No differing pixel (in [`flips_are_simple`]'s neighbour lists).
const NONE: u32 = u32::MAX;

/// Whether the pixels `differing` (ascending raster indices) of the row-major `rows × cols`
/// mask `x` can be flipped one at a time, each simple when flipped.
fn flips_are_simple(
    x: &[bool],
    rows: usize,
    cols: usize,
    differing: &[usize],
    conn: Connectivity,
) -> bool {
    let n = differing.len();
    if n == 0 {
        return true;
    }
    if n >= NONE as usize {
        return false;
    }
    let rows_of = RowIndex::new(differing, rows, cols);
    // per differing pixel: its neighbours' values in the first mask as a code, and the index
    // (into `differing`) of each neighbour that differs too
    let mut codes = vec![0u8; n];
    let mut links = vec![[NONE; 8]; n];
    for (k, &i) in differing.iter().enumerate() {
        let (r, c) = (i / cols, i % cols);
        for (bit, &(dr, dc)) in NEIGHBOURS.iter().enumerate() {
            let (rr, cc) = (r as isize + dr, c as isize + dc);
            if rr < 0 || cc < 0 || rr as usize >= rows || cc as usize >= cols {
                continue; // outside: background
            }
            let j = rr as usize * cols + cc as usize;
            if x[j] {
                codes[k] |= 1 << bit;
            }
            if let Some(at) = rows_of.find(j) {
                links[k][bit] = at as u32;
            }
        }
    }
    let table = simple_table();
    let table = match conn {
        Connectivity::Four => &table[0],
        Connectivity::Eight => &table[1],
    };
    let mut flipped = vec![false; n];
    let mut pending: Vec<usize> = (0..n).collect();
    for _ in 0..32 {
        let mut kept = 0;
        for j in 0..pending.len() {
            let k = pending[j];
            let mut code = codes[k];
            for (bit, &l) in links[k].iter().enumerate() {
                if l != NONE && flipped[l as usize] {
                    code ^= 1 << bit;
                }
            }
            if table[code as usize] {
                flipped[k] = true;
            } else {
                pending[kept] = k;
                kept += 1;
            }
        }
        if kept == 0 {
            return true;
        }
        if kept == pending.len() {
            return false;
        }
        pending.truncate(kept);
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::betti_numbers;
    use ndarray::Array2;
    use proptest::prelude::*;

    /// The 3×3 patch (inside a 5×5 background frame) with neighbourhood `code` around a
    /// centre of value `centre`.
    fn patch(code: u8, centre: bool) -> Array2<bool> {
        let mut m = Array2::from_elem((5, 5), false);
        for (bit, &(dr, dc)) in NEIGHBOURS.iter().enumerate() {
            m[[(2 + dr) as usize, (2 + dc) as usize]] = (code >> bit) & 1 == 1;
        }
        m[[2, 2]] = centre;
        m
    }

    /// The table against the Betti numbers: a pixel is simple exactly when flipping it keeps
    /// the Betti numbers of its neighbourhood framed by background (in the plane, a flip
    /// changes the topology iff it changes b0 or b1 of that frame), for both connectivities.
    #[test]
    fn simple_means_the_flip_keeps_the_betti_numbers_of_the_neighbourhood() {
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let mut simple = 0;
            for code in 0..=255u8 {
                let keeps = betti_numbers(patch(code, true).view(), conn)
                    == betti_numbers(patch(code, false).view(), conn);
                assert_eq!(is_simple(code, conn), keeps, "{conn:?} code {code:08b}");
                simple += usize::from(is_simple(code, conn));
            }
            // the classical counts are equal for the two dual pairs
            assert!(simple > 0 && simple < 256);
        }
        // the same count for both connectivities (complementing a code swaps the two roles)
        let count = |conn| (0..=255u8).filter(|&c| is_simple(c, conn)).count();
        assert_eq!(count(Connectivity::Four), count(Connectivity::Eight));
        for code in 0..=255u8 {
            assert_eq!(
                is_simple(code, Connectivity::Eight),
                is_simple(!code, Connectivity::Four),
                "{code:08b}"
            );
        }
    }

    /// A random mask and a copy with some pixels flipped (near the first mask's boundary when
    /// `near`, anywhere otherwise).
    fn pair(
        rows: usize,
        cols: usize,
        seed: u64,
        density: f64,
        flips: usize,
        near: bool,
    ) -> (Array2<bool>, Array2<bool>) {
        let mut st = seed | 1;
        let mut next = move || {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            st
        };
        // blobs: a few discs, so that the masks have components and holes
        let mut a = Array2::from_elem((rows, cols), false);
        for _ in 0..1 + (next() % 5) {
            let (cr, cc) = ((next() % rows as u64) as f64, (next() % cols as u64) as f64);
            let rad = 1.0 + (next() % 1000) as f64 / 1000.0 * density * rows as f64;
            let fill = next() % 3 != 0;
            for ((r, c), v) in a.indexed_iter_mut() {
                let d = ((r as f64 - cr).powi(2) + (c as f64 - cc).powi(2)).sqrt();
                if d <= rad {
                    *v = fill;
                }
            }
        }
        let mut b = a.clone();
        for _ in 0..flips {
            let (r, c) = (next() as usize % rows, next() as usize % cols);
            let boundary = (0..3).any(|dr| {
                (0..3).any(|dc| {
                    let (rr, cc) = ((r + dr).wrapping_sub(1), (c + dc).wrapping_sub(1));
                    rr < rows && cc < cols && a[[rr, cc]] != a[[r, c]]
                })
            });
            if boundary || !near {
                b[[r, c]] = !b[[r, c]];
            }
        }
        (a, b)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Whenever the flips are found simple, the Betti numbers agree; the differing pixels
        /// are exactly those that differ, ascending; the limit is honoured.
        #[test]
        fn a_simple_deformation_keeps_the_betti_numbers(
            rows in 1usize..24, cols in 1usize..24, seed in any::<u64>(),
            density in 0.05f64..0.6, flips in 0usize..40, near in any::<bool>(),
            eight in any::<bool>(),
        ) {
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            let (a, b) = pair(rows, cols, seed, density, flips, near);
            let d = MaskDifference::new(a.view(), b.view(), usize::MAX).unwrap();
            let expected: Vec<usize> = a.iter().zip(b.iter()).enumerate()
                .filter(|(_, (u, v))| u != v).map(|(i, _)| i).collect();
            prop_assert_eq!(d.differing(), &expected[..]);
            prop_assert_eq!(
                d.euler_change(conn),
                crate::euler_number(b.view(), conn) - crate::euler_number(a.view(), conn)
            );
            if d.is_simple(conn) {
                prop_assert_eq!(betti_numbers(a.view(), conn), betti_numbers(b.view(), conn));
            }
            // the other way round (each flip is undone by the same flip)
            let back = MaskDifference::new(b.view(), a.view(), usize::MAX).unwrap();
            if back.is_simple(conn) {
                prop_assert_eq!(betti_numbers(a.view(), conn), betti_numbers(b.view(), conn));
            }
            if !expected.is_empty() {
                prop_assert!(MaskDifference::new(a.view(), b.view(), expected.len() - 1).is_none());
                prop_assert!(MaskDifference::new(a.view(), b.view(), expected.len()).is_some());
            }
            // transposed views (copied to standard layout)
            let t = MaskDifference::new(a.t(), b.t(), usize::MAX).unwrap();
            if t.is_simple(conn) {
                prop_assert_eq!(betti_numbers(a.t(), conn), betti_numbers(b.t(), conn));
            }
        }
    }

    /// The flips of a smooth boundary moved by a pixel or two are found simple: the case the
    /// shortcut is for.
    #[test]
    fn a_grown_disc_is_a_simple_deformation() {
        let disc = |rad: f64| {
            Array2::from_shape_fn((64, 64), |(r, c)| {
                ((r as f64 - 31.5).powi(2) + (c as f64 - 30.2).powi(2)).sqrt() <= rad
            })
        };
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let (small, large) = (disc(20.0), disc(22.5));
            let d = MaskDifference::new(small.view(), large.view(), 10_000).unwrap();
            assert!(d.differing().len() > 100);
            assert!(d.is_simple(conn), "{conn:?}");
            // a ring instead: the hole is a change of topology
            let (outer, inner) = (disc(22.5), disc(5.0));
            let ring = Array2::from_shape_fn((64, 64), |(r, c)| outer[[r, c]] && !inner[[r, c]]);
            let d = MaskDifference::new(outer.view(), ring.view(), 10_000).unwrap();
            assert!(!d.is_simple(conn), "{conn:?}");
        }
        // shapes that differ, and an empty difference
        let a = disc(10.0);
        assert!(MaskDifference::new(a.view(), a.t().slice(ndarray::s![..63, ..]), 10).is_none());
        let d = MaskDifference::new(a.view(), a.view(), 0).unwrap();
        assert!(d.differing().is_empty() && d.is_simple(Connectivity::Eight));
    }
}
