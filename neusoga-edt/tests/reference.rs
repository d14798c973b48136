//! Property tests against an O(N²) brute-force reference.

use ndarray::{s, Array2, ArrayView2};
use neusoga_edt::{
    distance_transform, distance_transform_with, feature_transform, signed_distance,
    squared_distance_transform, EdtError, EdtOptions,
};
use proptest::prelude::*;

/// Brute-force squared distances: for each pixel, the minimum over all background pixels (and,
/// with `outside`, the virtual background ring around the array) of `(dr·sr)² + (dc·sc)²`.
fn brute_sq(mask: ArrayView2<bool>, sr: f64, sc: f64, outside: bool) -> Array2<f64> {
    let (nr, nc) = mask.dim();
    let mut bg: Vec<(i64, i64)> = mask
        .indexed_iter()
        .filter(|(_, &v)| !v)
        .map(|((r, c), _)| (r as i64, c as i64))
        .collect();
    if outside {
        for r in -1..=nr as i64 {
            bg.push((r, -1));
            bg.push((r, nc as i64));
        }
        for c in 0..nc as i64 {
            bg.push((-1, c));
            bg.push((nr as i64, c));
        }
    }
    Array2::from_shape_fn((nr, nc), |(r, c)| {
        if !mask[[r, c]] {
            return 0.0;
        }
        bg.iter()
            .map(|&(br, bc)| {
                let dr = (br - r as i64) as f64 * sr;
                let dc = (bc - c as i64) as f64 * sc;
                dr * dr + dc * dc
            })
            .fold(f64::INFINITY, f64::min)
    })
}

/// Difference in units in the last place between two finite or equal `f32`s.
fn ulps(a: f32, b: f32) -> u32 {
    if a == b {
        return 0;
    }
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs() as u32
}

/// A random mask of one of several kinds: uniform noise of a given density, blobs, lines, or
/// rectangles (flat rows, where every column's own candidate is on the envelope).
fn mask_strategy() -> impl Strategy<Value = Array2<bool>> {
    (1usize..=40, 1usize..=40, 0.0f64..=1.0, any::<u64>(), 0u8..4).prop_map(
        |(nr, nc, density, seed, kind)| {
            let mut st = seed | 1;
            let mut next = move || {
                st ^= st << 13;
                st ^= st >> 7;
                st ^= st << 17;
                (st >> 11) as f64 / (1u64 << 53) as f64
            };
            match kind {
                0 => Array2::from_shape_fn((nr, nc), |_| next() < density),
                1 => {
                    // A few discs of background on foreground (density sets how many).
                    let discs: Vec<(f64, f64, f64)> = (0..(1 + (density * 6.0) as usize))
                        .map(|_| (next() * nr as f64, next() * nc as f64, 1.0 + next() * 8.0))
                        .collect();
                    Array2::from_shape_fn((nr, nc), |(r, c)| {
                        !discs.iter().any(|&(y, x, rad)| {
                            (r as f64 - y).powi(2) + (c as f64 - x).powi(2) < rad * rad
                        })
                    })
                }
                3 => {
                    // A few foreground rectangles on background (density sets how many).
                    let boxes: Vec<[f64; 4]> = (0..(1 + (density * 5.0) as usize))
                        .map(|_| {
                            let (r, c) = (next() * nr as f64, next() * nc as f64);
                            [r, c, r + 1.0 + next() * 30.0, c + 1.0 + next() * 30.0]
                        })
                        .collect();
                    Array2::from_shape_fn((nr, nc), |(r, c)| {
                        let (y, x) = (r as f64, c as f64);
                        boxes
                            .iter()
                            .any(|b| y >= b[0] && y < b[2] && x >= b[1] && x < b[3])
                    })
                }
                _ => {
                    // Sparse background lines and points on foreground.
                    let rows: Vec<usize> = (0..nr).filter(|_| next() < density * 0.2).collect();
                    let cols: Vec<usize> = (0..nc).filter(|_| next() < density * 0.2).collect();
                    Array2::from_shape_fn((nr, nc), |(r, c)| {
                        !(rows.contains(&r) || cols.contains(&c)) && next() > 0.01
                    })
                }
            }
        },
    )
}

fn check_exact(mask: &Array2<bool>, opts: &EdtOptions) -> Result<(), TestCaseError> {
    let [sr, sc] = opts.spacing;
    let want = brute_sq(mask.view(), sr, sc, opts.outside_is_background);
    let got = squared_distance_transform(mask.view(), opts).expect("valid options");
    let d = distance_transform_with(mask.view(), opts).expect("valid options");
    let unit = sr == 1.0 && sc == 1.0;
    for ((idx, &w), (&g, &dv)) in want.indexed_iter().zip(got.iter().zip(d.iter())) {
        if unit || w.is_infinite() {
            prop_assert_eq!(g, w, "squared distance at {:?}", idx);
        } else {
            prop_assert!(
                (g - w).abs() <= 1e-12 * w.max(1.0),
                "{:?}: {} vs {}",
                idx,
                g,
                w
            );
        }
        let wd = w.sqrt() as f32;
        if unit || w.is_infinite() {
            // unit spacing: the correctly rounded square root of the exact squared distance
            prop_assert_eq!(dv, wd, "distance at {:?}", idx);
        } else {
            prop_assert!(ulps(dv, wd) <= 2, "distance at {:?}: {} vs {}", idx, dv, wd);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn squared_exact_and_distance_within_one_ulp(mask in mask_strategy(), outside in any::<bool>(), parallel in any::<bool>()) {
        let opts = EdtOptions::default().with_outside_is_background(outside).with_parallel(parallel);
        check_exact(&mask, &opts)?;
    }

    #[test]
    fn anisotropic_spacing_matches_reference(
        mask in mask_strategy(),
        sr in 0.1f64..5.0,
        sc in 0.1f64..5.0,
        outside in any::<bool>(),
    ) {
        let opts = EdtOptions::default().with_spacing(sr, sc).with_outside_is_background(outside);
        check_exact(&mask, &opts)?;
    }

    #[test]
    fn feature_points_at_background_at_the_distance(mask in mask_strategy(), sr in prop::sample::select(vec![1.0, 0.5, 2.5]), sc in prop::sample::select(vec![1.0, 0.7, 3.0])) {
        let opts = EdtOptions::default().with_spacing(sr, sc);
        let d2 = squared_distance_transform(mask.view(), &opts).expect("valid");
        match feature_transform(mask.view(), &opts) {
            Err(EdtError::NoBackground { rows, cols }) => {
                prop_assert!(mask.iter().all(|&v| v));
                prop_assert_eq!((rows, cols), mask.dim());
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
            Ok(f) => {
                for ((r, c), &[fr, fc]) in f.indexed_iter() {
                    let (fr, fc) = (fr as usize, fc as usize);
                    prop_assert!(fr < mask.nrows() && fc < mask.ncols());
                    prop_assert!(!mask[[fr, fc]], "({},{}) -> ({},{}) is foreground", r, c, fr, fc);
                    let dr = (fr as f64 - r as f64) * sr;
                    let dc = (fc as f64 - c as f64) * sc;
                    let fd = dr * dr + dc * dc;
                    prop_assert!((fd - d2[[r, c]]).abs() <= 1e-12 * fd.max(1.0),
                        "({},{}): feature at {} but distance {}", r, c, fd, d2[[r, c]]);
                }
            }
        }
    }

    #[test]
    fn signed_distance_is_mask_minus_complement(mask in mask_strategy(), outside in any::<bool>()) {
        let opts = EdtOptions::default().with_outside_is_background(outside);
        let s = signed_distance(mask.view(), &opts).expect("valid");
        let inside = distance_transform_with(mask.view(), &opts).expect("valid");
        let comp = mask.mapv(|v| !v);
        let outside_d = distance_transform(comp.view());
        for ((idx, &m), &sv) in mask.indexed_iter().zip(s.iter()) {
            prop_assert!(sv != 0.0, "zero at {:?}", idx);
            if m {
                prop_assert!(sv > 0.0);
                prop_assert_eq!(sv, inside[idx]);
            } else {
                prop_assert!(sv < 0.0);
                prop_assert_eq!(sv, -outside_d[idx]);
            }
        }
    }

    /// Views with steps, negative strides and transposes give the transform of the copied mask.
    #[test]
    fn any_strides(mask in mask_strategy(), step_r in 1usize..4, step_c in 1usize..4) {
        let opts = EdtOptions::default();
        let views = [
            mask.slice(s![..;step_r, ..;step_c]).to_owned(),
            mask.slice(s![..;-1, ..]).to_owned(),
        ];
        let strided = [
            squared_distance_transform(mask.slice(s![..;step_r, ..;step_c]), &opts).expect("valid"),
            squared_distance_transform(mask.slice(s![..;-1, ..]), &opts).expect("valid"),
        ];
        for (v, got) in views.iter().zip(&strided) {
            prop_assert_eq!(got, &brute_sq(v.view(), 1.0, 1.0, false));
        }
        let t = squared_distance_transform(mask.t(), &opts).expect("valid");
        let direct = squared_distance_transform(mask.view(), &opts).expect("valid");
        prop_assert_eq!(t, direct.t().to_owned());
    }
}
