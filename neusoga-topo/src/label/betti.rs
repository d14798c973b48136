//! Betti and Euler numbers of a mask without a labelling: components and holes counted from
//! runs, in bands on rayon's workers for large masks; Gray's bit quads for the Euler number.

use super::*;

/// Betti numbers `b0` (foreground components under `conn`) and `b1` (holes: background
/// components under the dual connectivity that do not touch the border), from one raster scan
/// with no label image (with the `parallel` feature, masks of 2¹⁶ pixels and more are scanned
/// as bands of rows on rayon's workers, whose sets are joined at the seams: the same numbers).
/// Only the rows from the first with a `true` pixel to the last are scanned: the rows beyond
/// are background touching the border, and so is any background of the first and last rows
/// scanned (beside them, or the border itself), so they change neither number.
///
/// ```
/// use ndarray::Array2;
/// use neusoga_topo::{betti_numbers, Connectivity};
/// // A figure eight: two holes.
/// let mut m = Array2::from_elem((3, 5), true);
/// m[[1, 1]] = false;
/// m[[1, 3]] = false;
/// let b = betti_numbers(m.view(), Connectivity::Eight);
/// assert_eq!((b.b0, b.b1), (1, 2));
/// ```
pub fn betti_numbers(mask: ArrayView2<bool>, conn: Connectivity) -> Betti {
    match object_rows(mask) {
        None => Betti::default(),
        Some((r0, r1)) => betti_of_rows(mask.slice(ndarray::s![r0..r1, ..]), conn),
    }
}

/// The rows `r0..r1` from the first row of `mask` with a `true` pixel to the last, or `None`
/// without one. Rows in standard layout are tested 64 pixels at a time (an OR per block
/// vectorises), from each end.
pub(super) fn object_rows(mask: ArrayView2<bool>) -> Option<(usize, usize)> {
    let rows = mask.nrows();
    let has_object = |r: usize| {
        let row = mask.row(r);
        match row.as_slice() {
            Some(x) => x.chunks(64).any(|c| c.iter().fold(false, |a, &v| a | v)),
            None => row.iter().any(|&v| v),
        }
    };
    let first = (0..rows).find(|&r| has_object(r))?;
    let last = (first..rows)
        .rev()
        .find(|&r| has_object(r))
        .unwrap_or(first);
    Some((first, last + 1))
}

/// [`betti_numbers`] of all the rows of `mask`.
pub(super) fn betti_of_rows(mask: ArrayView2<bool>, conn: Connectivity) -> Betti {
    // large masks: bands of rows scanned on rayon's workers, joined at their seams
    #[cfg(feature = "parallel")]
    {
        let (rows, cols) = mask.dim();
        if rows * cols >= 1 << 16 && rows >= 64 {
            let bands = (2 * rayon::current_num_threads()).clamp(1, rows / 32);
            if bands > 1 {
                return betti_banded(mask, conn, bands);
            }
        }
    }
    betti_serial(mask, conn)
}

/// [`betti_numbers`] in one scan.
pub(super) fn betti_serial(mask: ArrayView2<bool>, conn: Connectivity) -> Betti {
    let mut s = scan(mask, conn);
    let n = s.parent.len();
    let mut b = Betti::default();
    let mut border = vec![false; n];
    for l in 0..n {
        let root = find(&mut s.parent, l as u32) as usize;
        border[root] |= s.stats[l].border;
    }
    for l in 0..n {
        if s.parent[l] as usize == l {
            if s.stats[l].fg {
                b.b0 += 1;
            } else if !border[l] {
                b.b1 += 1;
            }
        }
    }
    b
}

/// [`betti_numbers`] from `bands` bands of rows scanned independently (on rayon's workers with
/// the `parallel` feature): the sets of each band are joined with those of the next where the
/// runs of the band's last row and of the next band's first row touch (same value, under that
/// value's connectivity); a set touches the border if any of its bands' sets does.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
pub(super) fn betti_banded(mask: ArrayView2<bool>, conn: Connectivity, bands: usize) -> Betti {
    let std = mask.as_standard_layout();
    let rows = std.nrows();
    let bands = bands.clamp(1, rows.max(1));
    let per = rows.div_ceil(bands);
    let ranges: Vec<(usize, usize)> = (0..rows)
        .step_by(per.max(1))
        .map(|r0| (r0, (r0 + per).min(rows)))
        .collect();
    let band = |&(r0, r1): &(usize, usize)| {
        let view = std.slice(ndarray::s![r0..r1, ..]);
        let mut sc = scan_band(view, conn, [r0 == 0, r1 == rows]);
        // every label's root within the band
        for l in 0..sc.parent.len() {
            find(&mut sc.parent, l as u32);
        }
        sc
    };
    #[cfg(feature = "parallel")]
    let scans: Vec<Scan> = {
        use rayon::prelude::*;
        ranges.par_iter().map(band).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let scans: Vec<Scan> = ranges.iter().map(band).collect();

    // global sets: band k's label l is offset[k] + its band root
    let mut offset = Vec::with_capacity(scans.len());
    let mut total = 0usize;
    for sc in &scans {
        offset.push(total as u32);
        total += sc.parent.len();
    }
    let mut parent: Vec<u32> = (0..total as u32).collect();
    let global = |k: usize, l: u32| offset[k] + scans[k].parent[l as usize];
    let fg_eight = conn == Connectivity::Eight;
    for k in 1..scans.len() {
        let (up, down) = (&scans[k - 1], &scans[k]);
        let last = up.rows - 1;
        let a = &up.runs[up.row_start[last]..up.row_start[last + 1]];
        let b = &down.runs[down.row_start[0]..down.row_start[1]];
        let mut j = 0;
        for ra in a {
            let fg = up.stats[ra.label as usize].fg;
            let eight = fg == fg_eight;
            // runs of `b` ending before `ra` starts touch neither it nor the runs after it
            while j < b.len() && b[j].end < ra.start {
                j += 1;
            }
            let mut q = j;
            while q < b.len() && b[q].start <= ra.end {
                let rb = &b[q];
                let touches = if eight {
                    true
                } else {
                    rb.start < ra.end && rb.end > ra.start
                };
                if touches && down.stats[rb.label as usize].fg == fg {
                    union(&mut parent, global(k - 1, ra.label), global(k, rb.label));
                }
                q += 1;
            }
        }
    }
    let mut border = vec![false; total];
    for (k, sc) in scans.iter().enumerate() {
        for (l, st) in sc.stats.iter().enumerate() {
            let root = find(&mut parent, global(k, l as u32)) as usize;
            border[root] |= st.border;
        }
    }
    let mut b = Betti::default();
    for (k, sc) in scans.iter().enumerate() {
        for (l, st) in sc.stats.iter().enumerate() {
            let g = offset[k] + l as u32;
            // each global set counted once: at its root, which is a band root
            if sc.parent[l] as usize == l && parent[g as usize] == g {
                if st.fg {
                    b.b0 += 1;
                } else if !border[g as usize] {
                    b.b1 += 1;
                }
            }
        }
    }
    b
}

/// Euler number (components − holes) from local 2×2 configurations (Gray's bit-quads), an
/// independent check of [`betti_numbers`]: `(n1 − n3 − 2·nD)/4` for 8-connected foreground,
/// `(n1 − n3 + 2·nD)/4` for 4-connected, the image padded with background.
pub fn euler_number(mask: ArrayView2<bool>, conn: Connectivity) -> i64 {
    let (rows, cols) = mask.dim();
    let get = |r: isize, c: isize| -> bool {
        if r < 0 || c < 0 || r as usize >= rows || c as usize >= cols {
            false
        } else {
            mask[[r as usize, c as usize]]
        }
    };
    let (mut n1, mut n3, mut nd) = (0i64, 0i64, 0i64);
    for r in -1..rows as isize {
        for c in -1..cols as isize {
            let a = get(r, c);
            let b = get(r, c + 1);
            let d = get(r + 1, c);
            let e = get(r + 1, c + 1);
            let k = a as u8 + b as u8 + d as u8 + e as u8;
            match k {
                1 => n1 += 1,
                3 => n3 += 1,
                2 if a == e => nd += 1,
                _ => {}
            }
        }
    }
    match conn {
        Connectivity::Eight => (n1 - n3 - 2 * nd) / 4,
        Connectivity::Four => (n1 - n3 + 2 * nd) / 4,
    }
}
