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
//! simple when it is flipped ([`MaskDifference::deformation`]). That answers "same Betti
//! numbers?" in time proportional to the differences instead of a scan of the whole mask.

use crate::{Betti, Connectivity};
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
/// assert!(d.deformation(Connectivity::Eight).simple);
/// // a hole punched into it: not a simple deformation
/// let mut holed = large.clone();
/// holed[[5, 5]] = false;
/// let d = MaskDifference::new(large.view(), holed.view(), 100).unwrap();
/// assert_eq!(d.differing(), &[5 * 12 + 5]);
/// assert!(!d.deformation(Connectivity::Eight).simple);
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

    /// What flipping the differing pixels does under `conn`: whether the second mask is
    /// reached from the first by flipping them one at a time, each simple when flipped, and
    /// the change of the Euler number. Flips are tried in raster order, and a pixel that is
    /// not simple is tried again whenever one of its neighbours is flipped, until no pixel
    /// waiting is simple; the pixels left are then flipped anyway, in raster order, for the
    /// Euler number. Cost: at most nine tests of a few lookups per differing pixel.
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
    ///     let f = d.deformation(conn);
    ///     assert!(!f.simple);
    ///     assert_eq!(f.euler_change, euler_number(b.view(), conn) - euler_number(a.view(), conn));
    /// }
    /// assert_eq!(d.deformation(Connectivity::Eight).euler_change, -1); // one hole more
    /// assert_eq!(d.deformation(Connectivity::Four).euler_change, 0); // and one component more
    /// ```
    pub fn deformation(&self, conn: Connectivity) -> Deformation {
        let (rows, cols) = self.before.dim();
        match self.before.as_slice() {
            Some(x) => flip(x, rows, cols, &self.differing, conn),
            None => Deformation {
                simple: false,
                euler_change: 0,
            },
        }
    }

    /// Whether the second mask `after` (the one compared) has the Betti numbers `target`,
    /// given the first mask's `before`: from the differing pixels alone when they flip one at
    /// a time, each simple (then its Betti numbers are `before`), or when the Euler number
    /// they change already differs from the target's; only otherwise is `after` labelled
    /// ([`crate::betti_numbers`]).
    ///
    /// ```
    /// use ndarray::Array2;
    /// use neusoga_topo::{betti_numbers, Connectivity, MaskDifference};
    /// let a = Array2::from_shape_fn((9, 9), |(r, c)| (1..8).contains(&r) && (1..8).contains(&c));
    /// let mut b = a.clone();
    /// b[[4, 4]] = false; // a hole
    /// let (conn, before) = (Connectivity::Eight, betti_numbers(a.view(), Connectivity::Eight));
    /// let d = MaskDifference::new(a.view(), b.view(), 10).unwrap();
    /// assert!(!d.has_betti(b.view(), conn, before, before));
    /// assert!(d.has_betti(b.view(), conn, before, betti_numbers(b.view(), conn)));
    /// ```
    pub fn has_betti(
        &self,
        after: ArrayView2<'_, bool>,
        conn: Connectivity,
        before: Betti,
        target: Betti,
    ) -> bool {
        let f = self.deformation(conn);
        if f.simple {
            before == target
        } else if before.euler() + f.euler_change != target.euler() {
            false // the Euler number b0 − b1 already differs from the target's
        } else {
            crate::betti_numbers(after, conn) == target
        }
    }
}

/// What flipping the differing pixels of a [`MaskDifference`] does
/// ([`MaskDifference::deformation`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Deformation {
    /// Whether the second mask is reached from the first by flipping the differing pixels one
    /// at a time, each simple when flipped: then both masks have the same Betti numbers.
    /// `false` says only that no such order was found: the Betti numbers may still agree.
    pub simple: bool,
    /// `χ(after) − χ(before)`: the change of the Euler number `b0 − b1` (as
    /// [`crate::euler_number`] counts it, Gray's bit quads with the image padded with
    /// background). A change says that the Betti numbers differ; none says nothing.
    pub euler_change: i64,
}

/// No differing pixel (in [`flip`]'s neighbour lists).
const NONE: u32 = u32::MAX;

/// `4·(χ with the centre set − χ with it clear)` for each neighbourhood code, per connectivity
/// (`[Four, Eight]`): the change of Gray's quad sum `n1 − n3 ∓ 2·nD` over the four 2×2 windows
/// holding the centre.
fn euler_table() -> &'static [[i8; 256]; 2] {
    static TABLE: OnceLock<[[i8; 256]; 2]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [[0i8; 256]; 2];
        for (k, diagonal) in [2i8, -2].into_iter().enumerate() {
            for code in 0..=255u8 {
                let at = |dr: isize, dc: isize, centre: bool| -> bool {
                    if (dr, dc) == (0, 0) {
                        return centre;
                    }
                    let bit = NEIGHBOURS.iter().position(|&n| n == (dr, dc)).unwrap_or(0);
                    (code >> bit) & 1 == 1
                };
                let quad = |wr: isize, wc: isize, centre: bool| -> i8 {
                    let (a, b) = (at(wr, wc, centre), at(wr, wc + 1, centre));
                    let (d, e) = (at(wr + 1, wc, centre), at(wr + 1, wc + 1, centre));
                    match a as u8 + b as u8 + d as u8 + e as u8 {
                        1 => 1,
                        3 => -1,
                        2 if a == e => diagonal,
                        _ => 0,
                    }
                };
                let mut change = 0;
                for (wr, wc) in [(-1, -1), (-1, 0), (0, -1), (0, 0)] {
                    change += quad(wr, wc, true) - quad(wr, wc, false);
                }
                t[k][code as usize] = change;
            }
        }
        t
    })
}

/// [`MaskDifference::deformation`] of the pixels `differing` (ascending raster indices) of the
/// row-major `rows × cols` mask `x`.
fn flip(
    x: &[bool],
    rows: usize,
    cols: usize,
    differing: &[usize],
    conn: Connectivity,
) -> Deformation {
    let n = differing.len();
    if n == 0 || n >= NONE as usize {
        return Deformation {
            simple: n == 0,
            euler_change: 0,
        };
    }
    // the differing pixels of each row: `differing[start[r]..start[r + 1]]`
    let mut start = vec![0usize; rows + 1];
    for &i in differing {
        start[i / cols + 1] += 1;
    }
    for r in 0..rows {
        start[r + 1] += start[r];
    }
    // per differing pixel: its neighbours' values in the first mask as a code, and the index
    // (into `differing`) of each neighbour that differs too, found by walking the rows above,
    // at and below it alongside (both in column order)
    let mut codes = vec![0u8; n];
    let mut links = vec![[NONE; 8]; n];
    for r in 0..rows {
        let here = start[r]..start[r + 1];
        if here.is_empty() {
            continue;
        }
        for (dr, bits) in [
            (-1isize, [0usize, 1, 2]),
            (0, [3, NONE as usize, 4]),
            (1, [5, 6, 7]),
        ] {
            let rr = r as isize + dr;
            if rr < 0 || rr as usize >= rows {
                continue; // outside: background, and nothing differs
            }
            let rr = rr as usize;
            let (other, base) = (&differing[start[rr]..start[rr + 1]], rr * cols);
            let mut at = 0;
            for k in here.clone() {
                let c = differing[k] % cols;
                while at < other.len() && other[at] + 1 < base + c {
                    at += 1;
                }
                for (dc, &bit) in bits.iter().enumerate() {
                    if bit == NONE as usize || c + dc == 0 || c + dc > cols {
                        continue;
                    }
                    let j = base + c + dc - 1;
                    if x[j] {
                        codes[k] |= 1 << bit;
                    }
                    if let Some(q) = other[at..].iter().take(3).position(|&q| q == j) {
                        links[k][bit] = (start[rr] + at + q) as u32;
                    }
                }
            }
        }
    }
    let simple = simple_table();
    let (simple, euler) = match conn {
        Connectivity::Four => (&simple[0], &euler_table()[0]),
        Connectivity::Eight => (&simple[1], &euler_table()[1]),
    };
    let mut flipped = vec![false; n];
    // the neighbourhood code of differing pixel `k` now, and 4·Δχ of flipping it
    let code_now = |flipped: &[bool], k: usize| -> u8 {
        let mut code = codes[k];
        for (bit, &l) in links[k].iter().enumerate() {
            if l != NONE && flipped[l as usize] {
                code ^= 1 << bit;
            }
        }
        code
    };
    let change = |k: usize, code: u8| -> i64 {
        let d = i64::from(euler[code as usize]);
        if x[differing[k]] {
            -d // set to clear
        } else {
            d
        }
    };
    let mut euler_change = 0i64;
    // a work list: every pixel once in raster order, then again whenever a neighbour is
    // flipped while it waits (at most 9 tests per pixel)
    let mut queue: std::collections::VecDeque<usize> = (0..n).collect();
    let mut queued = vec![true; n];
    let mut left = n;
    while let Some(k) = queue.pop_front() {
        queued[k] = false;
        let code = code_now(&flipped, k);
        if !simple[code as usize] {
            continue;
        }
        euler_change += change(k, code); // 0 for a simple pixel, kept for clarity
        flipped[k] = true;
        left -= 1;
        for &l in &links[k] {
            if l != NONE && !flipped[l as usize] && !queued[l as usize] {
                queued[l as usize] = true;
                queue.push_back(l as usize);
            }
        }
    }
    let all_simple = left == 0;
    let pending: Vec<usize> = (0..n).filter(|&k| !flipped[k]).collect();
    // the pixels left, flipped anyway for the Euler number
    for &k in &pending {
        let code = code_now(&flipped, k);
        euler_change += change(k, code);
        flipped[k] = true;
    }
    Deformation {
        simple: all_simple,
        euler_change: euler_change / 4,
    }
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
        // the Euler table: the change of the framed neighbourhood's Euler number
        for (k, conn) in [Connectivity::Four, Connectivity::Eight]
            .into_iter()
            .enumerate()
        {
            for code in 0..=255u8 {
                let d = i64::from(euler_table()[k][code as usize]);
                let want = crate::euler_number(patch(code, true).view(), conn)
                    - crate::euler_number(patch(code, false).view(), conn);
                assert_eq!((d % 4, d / 4), (0, want), "{conn:?} code {code:08b}");
            }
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
            let f = d.deformation(conn);
            prop_assert_eq!(
                f.euler_change,
                crate::euler_number(b.view(), conn) - crate::euler_number(a.view(), conn)
            );
            if f.simple {
                prop_assert_eq!(f.euler_change, 0);
                prop_assert_eq!(betti_numbers(a.view(), conn), betti_numbers(b.view(), conn));
            }
            // the other way round (each flip is undone by the same flip)
            let back = MaskDifference::new(b.view(), a.view(), usize::MAX).unwrap();
            if back.deformation(conn).simple {
                prop_assert_eq!(betti_numbers(a.view(), conn), betti_numbers(b.view(), conn));
            }
            if !expected.is_empty() {
                prop_assert!(MaskDifference::new(a.view(), b.view(), expected.len() - 1).is_none());
                prop_assert!(MaskDifference::new(a.view(), b.view(), expected.len()).is_some());
            }
            // transposed views (copied to standard layout)
            let t = MaskDifference::new(a.t(), b.t(), usize::MAX).unwrap();
            if t.deformation(conn).simple {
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
            assert!(d.deformation(conn).simple, "{conn:?}");
            // a ring instead: the hole is a change of topology
            let (outer, inner) = (disc(22.5), disc(5.0));
            let ring = Array2::from_shape_fn((64, 64), |(r, c)| outer[[r, c]] && !inner[[r, c]]);
            let d = MaskDifference::new(outer.view(), ring.view(), 10_000).unwrap();
            assert!(!d.deformation(conn).simple, "{conn:?}");
        }
        // shapes that differ, and an empty difference
        let a = disc(10.0);
        assert!(MaskDifference::new(a.view(), a.t().slice(ndarray::s![..63, ..]), 10).is_none());
        let d = MaskDifference::new(a.view(), a.view(), 0).unwrap();
        assert!(d.differing().is_empty() && d.deformation(Connectivity::Eight).simple);
    }
}
