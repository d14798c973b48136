//! Brute-force references shared by the integration tests.
#![allow(
    dead_code,
    reason = "each test binary uses only some of the shared references"
)]

use ndarray::Array2;
use neusoga_topo::Connectivity;

/// Brute-force EDT: distance between pixel centres to the nearest `false` pixel (infinity when
/// there is none), 0 on `false` pixels.
pub(crate) fn brute_edt(m: &Array2<bool>) -> Array2<f32> {
    let bg: Vec<(usize, usize)> = m
        .indexed_iter()
        .filter(|(_, &v)| !v)
        .map(|(p, _)| p)
        .collect();
    Array2::from_shape_fn(m.dim(), |(r, c)| {
        if !m[[r, c]] {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for &(a, b) in &bg {
            let d = ((a as f64 - r as f64).powi(2) + (b as f64 - c as f64).powi(2)).sqrt();
            best = best.min(d);
        }
        best as f32
    })
}

fn neighbours(eight: bool) -> &'static [(isize, isize)] {
    if eight {
        &[
            (-1, -1),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ]
    } else {
        &[(-1, 0), (0, -1), (0, 1), (1, 0)]
    }
}

/// Flood-fill labels of the pixels equal to `value` under 8- or 4-connectivity, in raster order
/// of first pixels; `-1` elsewhere. Returns (labels, count).
pub(crate) fn flood(m: &Array2<bool>, value: bool, eight: bool) -> (Array2<i64>, usize) {
    let (rows, cols) = m.dim();
    let mut lab = Array2::from_elem((rows, cols), -1i64);
    let mut n = 0;
    for r in 0..rows {
        for c in 0..cols {
            if m[[r, c]] != value || lab[[r, c]] >= 0 {
                continue;
            }
            let mut stack = vec![(r, c)];
            lab[[r, c]] = n as i64;
            while let Some((a, b)) = stack.pop() {
                for &(dr, dc) in neighbours(eight) {
                    let (x, y) = (a as isize + dr, b as isize + dc);
                    if x < 0 || y < 0 || x >= rows as isize || y >= cols as isize {
                        continue;
                    }
                    let (x, y) = (x as usize, y as usize);
                    if m[[x, y]] == value && lab[[x, y]] < 0 {
                        lab[[x, y]] = n as i64;
                        stack.push((x, y));
                    }
                }
            }
            n += 1;
        }
    }
    (lab, n)
}

/// Brute-force components, holes and hole parents.
pub(crate) struct Brute {
    pub fg: Array2<i64>,
    pub n_fg: usize,
    /// Hole index per pixel (-1 elsewhere), holes in raster order.
    pub holes: Array2<i64>,
    pub n_holes: usize,
    /// Parent component of each hole: the adjacent component that alone still encloses it.
    pub parent: Vec<usize>,
}

pub(crate) fn brute(m: &Array2<bool>, conn: Connectivity) -> Brute {
    let eight = conn == Connectivity::Eight;
    let (rows, cols) = m.dim();
    let (fg, n_fg) = flood(m, true, eight);
    let (bg, n_bg) = flood(m, false, !eight);
    let mut touches = vec![false; n_bg];
    for ((r, c), &l) in bg.indexed_iter() {
        if l >= 0 && (r == 0 || c == 0 || r + 1 == rows || c + 1 == cols) {
            touches[l as usize] = true;
        }
    }
    let mut map = vec![-1i64; n_bg];
    let mut n_holes = 0;
    for k in 0..n_bg {
        if !touches[k] {
            map[k] = n_holes as i64;
            n_holes += 1;
        }
    }
    let holes = bg.mapv(|l| if l >= 0 { map[l as usize] } else { -1 });
    let mut parent = vec![usize::MAX; n_holes];
    for h in 0..n_holes {
        // Adjacent components (under the background connectivity).
        let mut adj = Vec::new();
        for ((r, c), &l) in holes.indexed_iter() {
            if l != h as i64 {
                continue;
            }
            for &(dr, dc) in neighbours(!eight) {
                let (x, y) = ((r as isize + dr) as usize, (c as isize + dc) as usize);
                if let Some(&f) = fg.get((x, y)) {
                    if f >= 0 && !adj.contains(&(f as usize)) {
                        adj.push(f as usize);
                    }
                }
            }
        }
        for &k in &adj {
            let only = fg.mapv(|f| f == k as i64);
            let (b2, n2) = flood(&only, false, !eight);
            let mut t2 = vec![false; n2];
            for ((r, c), &l) in b2.indexed_iter() {
                if l >= 0 && (r == 0 || c == 0 || r + 1 == rows || c + 1 == cols) {
                    t2[l as usize] = true;
                }
            }
            let (r0, c0) = holes
                .indexed_iter()
                .find(|(_, &l)| l == h as i64)
                .map(|(p, _)| p)
                .unwrap();
            if !t2[b2[[r0, c0]] as usize] {
                parent[h] = k;
            }
        }
    }
    Brute {
        fg,
        n_fg,
        holes,
        n_holes,
        parent,
    }
}

/// A mask from a picture: `#` foreground, anything else background.
pub(crate) fn pic(rows: &[&str]) -> Array2<bool> {
    let h = rows.len();
    let w = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    Array2::from_shape_fn((h, w), |(r, c)| rows[r].as_bytes().get(c) == Some(&b'#'))
}

/// A mask of pixels whose centre lies within `radius` of one of the discs `(cx, cy, r)`.
pub(crate) fn discs(rows: usize, cols: usize, d: &[(f64, f64, f64)]) -> Array2<bool> {
    Array2::from_shape_fn((rows, cols), |(r, c)| {
        let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
        d.iter()
            .any(|&(cx, cy, rr)| (x - cx).powi(2) + (y - cy).powi(2) <= rr * rr)
    })
}

/// Annulus centred at `(cx, cy)` (pixel-centre distance in `[r0, r1]`).
pub(crate) fn annulus(
    rows: usize,
    cols: usize,
    cx: f64,
    cy: f64,
    r0: f64,
    r1: f64,
) -> Array2<bool> {
    Array2::from_shape_fn((rows, cols), |(r, c)| {
        let d = ((c as f64 + 0.5 - cx).powi(2) + (r as f64 + 0.5 - cy).powi(2)).sqrt();
        (r0..=r1).contains(&d)
    })
}
