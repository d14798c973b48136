//! `deepest` against the full transform scanned over the same runs.

use ndarray::Array2;
use neusoga_edt::{deepest, distance_transform, Deepest, EdtError};
use proptest::prelude::*;

/// The maximal runs of `select` (raster order).
fn runs_of(select: &Array2<bool>) -> Vec<[usize; 3]> {
    let mut runs = Vec::new();
    for (r, row) in select.outer_iter().enumerate() {
        let mut c = 0;
        while c < row.len() {
            if row[c] {
                let a = c;
                while c < row.len() && row[c] {
                    c += 1;
                }
                runs.push([r, a, c]);
            } else {
                c += 1;
            }
        }
    }
    runs
}

/// The reference: the transform, scanned over the runs.
fn reference(mask: &Array2<bool>, runs: &[[usize; 3]]) -> Option<Deepest> {
    let d = distance_transform(mask.view());
    let mut best = f32::NEG_INFINITY;
    let mut pixels = Vec::new();
    for &[r, a, b] in runs {
        for c in a..b {
            let v = d[[r, c]];
            if v > best {
                best = v;
                pixels.clear();
            }
            if v == best {
                pixels.push([r, c]);
            }
        }
    }
    (!runs.is_empty()).then_some(Deepest {
        distance: best,
        pixels,
    })
}

/// A `rows × cols` mask with each pixel `true` with probability `p`.
fn grid(rows: usize, cols: usize, p: f64) -> impl Strategy<Value = Array2<bool>> {
    prop::collection::vec(prop::bool::weighted(p), rows * cols)
        .prop_map(move |v| Array2::from_shape_vec((rows, cols), v).unwrap())
}

/// A mask and a region of it (each of `dims`), with foreground probability `p` and region
/// probability `q`.
fn mask_and_region() -> impl Strategy<Value = (Array2<bool>, Array2<bool>)> {
    (
        1usize..40,
        1usize..40,
        prop::sample::select(vec![1.0, 0.98, 0.9, 0.6, 0.2]),
        0.05f64..0.95,
    )
        .prop_flat_map(|(rows, cols, p, q)| (grid(rows, cols, p), grid(rows, cols, q)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    /// Random masks (sparse to full background), random regions: the same distance and the
    /// same pixels as the full transform.
    #[test]
    fn equals_the_full_transform(
        (mask, mut select) in mask_and_region(),
        on_foreground in any::<bool>(),
    ) {
        if on_foreground {
            // a region inside the foreground, as a hole's pixels are
            select.zip_mut_with(&mask, |s, &m| *s &= m);
        }
        let runs = runs_of(&select);
        prop_assert_eq!(deepest(mask.view(), &runs).unwrap(), reference(&mask, &runs));
    }

    /// Compact regions (discs and boxes), where most rows are skipped.
    #[test]
    fn compact_regions(
        (rows, cols, specks) in (8usize..120, 8usize..120).prop_flat_map(|(rows, cols)| {
            (Just(rows), Just(cols), prop::collection::vec((0..rows, 0..cols), 0..6))
        }),
        cy in 0.0f64..1.0,
        cx in 0.0f64..1.0,
        radius in 1.0f64..60.0,
        square in any::<bool>(),
    ) {
        let (y0, x0) = (cy * rows as f64, cx * cols as f64);
        let inside = |r: usize, c: usize| {
            let (y, x) = (r as f64 - y0, c as f64 - x0);
            if square { y.abs().max(x.abs()) < radius } else { y * y + x * x < radius * radius }
        };
        let mut mask = Array2::from_shape_fn((rows, cols), |(r, c)| inside(r, c));
        // a few foreground (false) specks inside the region
        for (r, c) in specks {
            mask[[r, c]] = false;
        }
        let region = Array2::from_shape_fn((rows, cols), |(r, c)| mask[[r, c]] && inside(r, c));
        let runs = runs_of(&region);
        prop_assert_eq!(deepest(mask.view(), &runs).unwrap(), reference(&mask, &runs));
    }
}

#[test]
fn no_background_gives_infinity_and_layouts_are_read() {
    let mask = Array2::from_elem((3, 4), true);
    let d = deepest(mask.view(), &[[1, 0, 4]]).unwrap().unwrap();
    assert_eq!(d.distance, f32::INFINITY);
    assert_eq!(d.pixels.len(), 4);
    let m = Array2::from_shape_fn((9, 13), |(r, c)| (r * 13 + c) % 7 != 0);
    let t = m.t();
    let tm = t.as_standard_layout().into_owned();
    let runs = runs_of(&tm);
    assert_eq!(deepest(t, &runs).unwrap(), reference(&tm, &runs));
    assert_eq!(deepest(m.view(), &[]).unwrap(), None);
}

#[test]
fn bad_runs_are_errors_with_their_values() {
    let m = Array2::from_elem((4, 5), true);
    for (runs, bad) in [
        (vec![[0, 2, 2]], [0, 2, 2]),
        (vec![[4, 0, 1]], [4, 0, 1]),
        (vec![[1, 3, 6]], [1, 3, 6]),
        (vec![[2, 0, 3], [1, 0, 1]], [1, 0, 1]),
        (vec![[2, 0, 3], [2, 2, 4]], [2, 2, 4]),
    ] {
        let e = deepest(m.view(), &runs).unwrap_err();
        assert_eq!(
            e,
            EdtError::InvalidRun {
                row: bad[0],
                start: bad[1],
                end: bad[2],
                rows: 4,
                cols: 5
            }
        );
        assert!(e.to_string().contains("4x5"), "{e}");
    }
}
