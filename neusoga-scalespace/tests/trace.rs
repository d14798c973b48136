//! Tracing against brute-force references.

use std::collections::{HashMap, VecDeque};

use ndarray::Array2;
use neusoga_scalespace::{is_simple, trace, Connectivity, TraceOptions};
use proptest::prelude::*;

fn get(m: &Array2<bool>, r: i64, c: i64) -> bool {
    r >= 0
        && c >= 0
        && (r as usize) < m.nrows()
        && (c as usize) < m.ncols()
        && m[[r as usize, c as usize]]
}

/// Doubled mid-point coordinates of every boundary pixel edge.
fn brute_edges(m: &Array2<bool>) -> Vec<(i64, i64)> {
    let mut out = Vec::new();
    for r in 0..m.nrows() as i64 {
        for c in 0..m.ncols() as i64 {
            if !get(m, r, c) {
                continue;
            }
            if !get(m, r - 1, c) {
                out.push((2 * c + 1, 2 * r));
            }
            if !get(m, r + 1, c) {
                out.push((2 * c + 1, 2 * r + 2));
            }
            if !get(m, r, c - 1) {
                out.push((2 * c, 2 * r + 1));
            }
            if !get(m, r, c + 1) {
                out.push((2 * c + 2, 2 * r + 1));
            }
        }
    }
    out.sort_unstable();
    out
}

/// Component labels (flood fill) of pixels with value `fg`, 8- or 4-connected, over a grid padded
/// by one pixel of background (so background outside the image is one component).
fn components(m: &Array2<bool>, fg: bool, eight: bool) -> HashMap<(i64, i64), usize> {
    let (rows, cols) = (m.nrows() as i64, m.ncols() as i64);
    let mut lab = HashMap::new();
    let mut next = 0;
    for r in -1..=rows {
        for c in -1..=cols {
            if get(m, r, c) != fg || lab.contains_key(&(r, c)) {
                continue;
            }
            let mut q = VecDeque::from([(r, c)]);
            lab.insert((r, c), next);
            while let Some((y, x)) = q.pop_front() {
                for dy in -1..=1i64 {
                    for dx in -1..=1i64 {
                        if (dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0) {
                            continue;
                        }
                        let (ny, nx) = (y + dy, x + dx);
                        if ny < -1
                            || nx < -1
                            || ny > rows
                            || nx > cols
                            || get(m, ny, nx) != fg
                            || lab.contains_key(&(ny, nx))
                        {
                            continue;
                        }
                        lab.insert((ny, nx), next);
                        q.push_back((ny, nx));
                    }
                }
            }
            next += 1;
        }
    }
    lab
}

/// (fg pixel, bg pixel) on both sides of the edge with doubled mid-point (x2, y2).
fn sides(m: &Array2<bool>, x2: i64, y2: i64) -> ((i64, i64), (i64, i64)) {
    let (a, b) = if x2 % 2 == 0 {
        let r = (y2 - 1) / 2;
        ((r, x2 / 2 - 1), (r, x2 / 2))
    } else {
        let c = (x2 - 1) / 2;
        ((y2 / 2 - 1, c), (y2 / 2, c))
    };
    if get(m, a.0, a.1) {
        (a, b)
    } else {
        (b, a)
    }
}

fn check(m: &Array2<bool>, conn: Connectivity) {
    let rings = trace(m.view(), &TraceOptions { connectivity: conn });
    let mut got: Vec<(i64, i64)> = rings
        .iter()
        .flat_map(|r| {
            r.points
                .iter()
                .map(|p| ((2.0 * p.x) as i64, (2.0 * p.y) as i64))
        })
        .collect();
    got.sort_unstable();
    assert_eq!(got, brute_edges(m), "every boundary edge exactly once");
    let eight = conn == Connectivity::Eight;
    let fgc = components(m, true, eight);
    let bgc = components(m, false, !eight);
    let outer_bg = bgc[&(-1, -1)];
    let b0 = fgc.values().collect::<std::collections::HashSet<_>>().len();
    let b1 = bgc
        .values()
        .filter(|&&v| v != outer_bg)
        .collect::<std::collections::HashSet<_>>()
        .len();
    assert_eq!(
        rings.iter().filter(|r| !r.is_hole).count(),
        b0,
        "outer rings = b0"
    );
    assert_eq!(rings.iter().filter(|r| r.is_hole).count(), b1, "holes = b1");
    // each ring separates one fg component from one bg component
    let mut ring_fg = Vec::new();
    let mut ring_bg = Vec::new();
    for r in &rings {
        assert!(r.points.len() >= 4);
        assert_eq!(r.signed_area > 0.0, !r.is_hole, "orientation");
        assert!(is_simple(&r.points), "traced ring simple");
        let p = r.points[0];
        let (f, b) = sides(m, (2.0 * p.x) as i64, (2.0 * p.y) as i64);
        let (cf, cb) = (fgc[&f], bgc[&b]);
        for q in &r.points {
            let (f2, b2) = sides(m, (2.0 * q.x) as i64, (2.0 * q.y) as i64);
            assert_eq!(fgc[&f2], cf);
            assert_eq!(bgc[&b2], cb);
        }
        ring_fg.push(cf);
        ring_bg.push(cb);
    }
    for (i, r) in rings.iter().enumerate() {
        match r.parent {
            Some(p) => {
                assert!(p < i, "parents come first");
                assert_ne!(rings[p].is_hole, r.is_hole);
                if r.is_hole {
                    assert_eq!(
                        ring_fg[p], ring_fg[i],
                        "hole belongs to its parent's component"
                    );
                } else {
                    assert_eq!(ring_bg[p], ring_bg[i], "component lies in its parent hole");
                }
                assert_eq!(r.depth, rings[p].depth + 1);
            }
            None => {
                assert!(!r.is_hole);
                assert_eq!(ring_bg[i], outer_bg);
                assert_eq!(r.depth, 0);
            }
        }
    }
}

fn mask_strategy() -> impl Strategy<Value = Array2<bool>> {
    (1usize..14, 1usize..14, 0.2f64..0.8).prop_flat_map(|(r, c, p)| {
        proptest::collection::vec(proptest::bool::weighted(p), r * c).prop_map(move |v| {
            Array2::from_shape_vec((r, c), v).unwrap_or_else(|_| Array2::from_elem((1, 1), false))
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn eight_connected_matches_brute_force(m in mask_strategy()) {
        check(&m, Connectivity::Eight);
    }
    #[test]
    fn four_connected_matches_brute_force(m in mask_strategy()) {
        check(&m, Connectivity::Four);
    }
}

#[test]
fn empty_and_degenerate_masks() {
    assert!(trace(
        Array2::from_elem((0, 5), true).view(),
        &TraceOptions::default()
    )
    .is_empty());
    assert!(trace(
        Array2::from_elem((7, 0), true).view(),
        &TraceOptions::default()
    )
    .is_empty());
    assert!(trace(
        Array2::from_elem((4, 4), false).view(),
        &TraceOptions::default()
    )
    .is_empty());
    let full = trace(
        Array2::from_elem((3, 5), true).view(),
        &TraceOptions::default(),
    );
    assert_eq!(full.len(), 1);
    // 3x5 block: area 15 minus four corners of 1/8
    assert!((full[0].signed_area - 14.5).abs() < 1e-12);
}

#[test]
fn nested_rings_and_non_contiguous_views() {
    // ring inside a hole inside a ring
    let m = Array2::from_shape_fn((9, 9), |(r, c)| {
        let d = (r as i64 - 4).abs().max((c as i64 - 4).abs());
        d == 4 || d <= 1
    });
    let rings = trace(m.view(), &TraceOptions::default());
    assert_eq!(rings.len(), 3);
    assert_eq!((rings[0].depth, rings[1].depth, rings[2].depth), (0, 1, 2));
    assert_eq!(rings[2].parent, Some(1));
    check(&m, Connectivity::Eight);
    // transposed view (not contiguous in memory)
    let t = m.t().to_owned();
    let rt = trace(m.t(), &TraceOptions::default());
    let r2 = trace(t.view(), &TraceOptions::default());
    assert_eq!(rt, r2);
}

#[test]
fn diagonal_contact_connectivity() {
    let m = ndarray::array![[true, false], [false, true]];
    assert_eq!(
        trace(
            m.view(),
            &TraceOptions {
                connectivity: Connectivity::Eight
            }
        )
        .len(),
        1
    );
    assert_eq!(
        trace(
            m.view(),
            &TraceOptions {
                connectivity: Connectivity::Four
            }
        )
        .len(),
        2
    );
}
