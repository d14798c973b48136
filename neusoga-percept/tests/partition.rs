//! The partition contract: whatever the claims, the parts partition the mask into 8-connected
//! pieces (checked against brute-force references).

use ndarray::Array2;
use neusoga_percept::{
    is_partition, Claim, ClaimMap, Part, PartitionOptions, Partitioner, PerceptError,
};
use proptest::prelude::*;

/// The 8-connected components of `mask`, by brute-force flood fill: a component index per
/// pixel (`usize::MAX` outside) and the number of components.
fn components(mask: &Array2<bool>) -> (Array2<usize>, usize) {
    let (rows, cols) = mask.dim();
    let mut comp = Array2::from_elem((rows, cols), usize::MAX);
    let mut n = 0;
    for r0 in 0..rows {
        for c0 in 0..cols {
            if !mask[[r0, c0]] || comp[[r0, c0]] != usize::MAX {
                continue;
            }
            let mut stack = vec![(r0, c0)];
            comp[[r0, c0]] = n;
            while let Some((r, c)) = stack.pop() {
                for dr in -1i64..=1 {
                    for dc in -1i64..=1 {
                        let (rr, cc) = (r as i64 + dr, c as i64 + dc);
                        if rr < 0 || cc < 0 || rr >= rows as i64 || cc >= cols as i64 {
                            continue;
                        }
                        let (rr, cc) = (rr as usize, cc as usize);
                        if mask[[rr, cc]] && comp[[rr, cc]] == usize::MAX {
                            comp[[rr, cc]] = n;
                            stack.push((rr, cc));
                        }
                    }
                }
            }
            n += 1;
        }
    }
    (comp, n)
}

fn area(m: &Array2<bool>) -> usize {
    m.iter().filter(|&&b| b).count()
}

/// A mask from a seed: a few overlapping rectangles and discs, with noise.
fn shape(rows: usize, cols: usize, blobs: &[(u8, u8, u8, bool)], noise: &[u16]) -> Array2<bool> {
    let mut m = Array2::from_elem((rows, cols), false);
    for &(a, b, s, disc) in blobs {
        let (cr, cc) = (a as usize % rows, b as usize % cols);
        let s = 1 + s as usize % (rows.max(cols) / 2).max(1);
        for r in 0..rows {
            for c in 0..cols {
                let (dr, dc) = (r as f64 - cr as f64, c as f64 - cc as f64);
                let inside = if disc {
                    dr * dr + dc * dc <= (s * s) as f64
                } else {
                    dr.abs() <= s as f64 && dc.abs() <= (s / 2 + 1) as f64
                };
                m[[r, c]] |= inside;
            }
        }
    }
    for &k in noise {
        let i = k as usize % (rows * cols);
        let (r, c) = (i / cols, i % cols);
        m[[r, c]] = !m[[r, c]];
    }
    m
}

/// A random claim: its blobs, its noise, its score, and whether it is a logit map.
type ClaimSeed = (Vec<(u8, u8, u8, bool)>, Vec<u16>, f32, bool);

fn claims_strategy() -> impl Strategy<Value = Vec<ClaimSeed>> {
    prop::collection::vec(
        (
            prop::collection::vec(any::<(u8, u8, u8, bool)>(), 1..3),
            prop::collection::vec(any::<u16>(), 0..8),
            0.0f32..1.0,
            any::<bool>(),
        ),
        0..6,
    )
}

fn check_contract(mask: &Array2<bool>, parts: &[Part], min_area: usize) {
    assert!(
        is_partition(parts, mask.view()),
        "not a partition of the mask"
    );
    let (mask_comp, _) = components(mask);
    for (k, p) in parts.iter().enumerate() {
        let (comp, n) = components(&p.mask);
        assert_eq!(n, 1, "part {k} has {n} 8-connected pieces");
        let a = area(&p.mask);
        if a < min_area {
            // a small part is a whole component of the mask or touches no other part
            let c = p
                .mask
                .indexed_iter()
                .find(|(_, &b)| b)
                .map(|(i, _)| mask_comp[i])
                .unwrap_or(usize::MAX);
            let whole = mask_comp.iter().filter(|&&x| x == c).count() == a;
            let (rows, cols) = mask.dim();
            let touches_other = p.mask.indexed_iter().any(|((r, c), &b)| {
                b && parts.iter().enumerate().any(|(j, q)| {
                    j != k
                        && (r.saturating_sub(1)..(r + 2).min(rows)).any(|rr| {
                            (c.saturating_sub(1)..(c + 2).min(cols)).any(|cc| q.mask[[rr, cc]])
                        })
                })
            });
            assert!(
                whole || !touches_other,
                "part {k} of {a} px < {min_area} touches another part"
            );
            let _ = comp;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Random masks and random claims (masks and logit maps, overlapping, incomplete, outside
    /// the mask): the result partitions the mask into 8-connected parts.
    #[test]
    fn any_claims_give_a_partition_of_connected_parts(
        rows in 1usize..24,
        cols in 1usize..24,
        blobs in prop::collection::vec(any::<(u8, u8, u8, bool)>(), 1..4),
        noise in prop::collection::vec(any::<u16>(), 0..20),
        claims in claims_strategy(),
        min_area in 0usize..20,
    ) {
        let mask = shape(rows, cols, &blobs, &noise);
        let claims: Vec<Claim> = claims
            .iter()
            .enumerate()
            .map(|(k, (b, n, score, logits))| {
                let m = shape(rows, cols, b, n);
                let map = if *logits {
                    // a ramp that crosses the threshold inside the shape
                    let l = Array2::from_shape_fn((rows, cols), |(r, c)| {
                        if m[[r, c]] { 1.0 + ((r * 7 + c * 3 + k) % 5) as f32 } else { -1.0 }
                    });
                    ClaimMap::Logits { logits: l, threshold: 0.0 }
                } else {
                    ClaimMap::Mask(m)
                };
                Claim { map, prompts: vec![k], score: *score, backend: "test".into() }
            })
            .collect();
        let p = Partitioner::new(PartitionOptions::DEFAULT.with_min_area(min_area));
        let (seg, report) = p.resolve(mask.view(), claims, "test").unwrap();
        prop_assert!(seg.partition);
        prop_assert_eq!(report.parts, seg.parts.len());
        if area(&mask) > 0 {
            prop_assert!(!seg.parts.is_empty());
        }
        check_contract(&mask, &seg.parts, min_area);
    }

    /// A partition of connected parts at least `min_area` px large comes back unchanged.
    #[test]
    fn a_partition_of_connected_parts_is_kept(
        rows in 4usize..24,
        cols in 4usize..24,
        cut in 1usize..23,
    ) {
        let mask = Array2::from_elem((rows, cols), true);
        let cut = cut.min(cols - 1);
        let left = Array2::from_shape_fn((rows, cols), |(_, c)| c < cut);
        let right = Array2::from_shape_fn((rows, cols), |(_, c)| c >= cut);
        let parts = vec![
            Part { mask: left.clone(), prompts: vec![0], score: 0.5, backend: "t".into() },
            Part { mask: right.clone(), prompts: vec![1], score: 0.9, backend: "t".into() },
        ];
        let seg = neusoga_percept::Segmentation::new(parts.clone(), "t", mask.view());
        let (out, report) = Partitioner::new(PartitionOptions::DEFAULT.with_min_area(1))
            .partition(mask.view(), seg)
            .unwrap();
        prop_assert_eq!(out.parts, parts);
        prop_assert_eq!(report.unclaimed_pixels + report.contested_pixels + report.pieces_joined, 0);
    }
}

#[test]
fn the_highest_logit_wins_and_unclaimed_pixels_go_to_the_nearest_part() {
    // a 3×12 strip; claim A (logits) covers columns 0..8, claim B (mask, score 0.5) 4..10;
    // columns 10 and 11 are unclaimed
    let mask = Array2::from_elem((3, 12), true);
    let a = Array2::from_shape_fn((3, 12), |(_, c)| {
        if c < 8 {
            if c < 6 {
                2.0
            } else {
                0.25
            }
        } else {
            -3.0
        }
    });
    let b = Array2::from_shape_fn((3, 12), |(_, c)| (4..10).contains(&c));
    let claims = vec![
        Claim {
            map: ClaimMap::Logits {
                logits: a,
                threshold: 0.0,
            },
            prompts: vec![0],
            score: 0.9,
            backend: "t".into(),
        },
        Claim {
            map: ClaimMap::Mask(b),
            prompts: vec![1],
            score: 0.5,
            backend: "t".into(),
        },
    ];
    let (seg, report) = Partitioner::new(PartitionOptions::DEFAULT.with_min_area(1))
        .resolve(mask.view(), claims, "t")
        .unwrap();
    assert_eq!(seg.parts.len(), 2);
    // A wins columns 4, 5 (logit 2 > 0.5), B wins 6, 7 (0.5 > 0.25) and gets 10, 11
    let cols_of = |p: &Part| (0..12).filter(|&c| p.mask[[1, c]]).collect::<Vec<_>>();
    assert_eq!(cols_of(&seg.parts[0]), vec![0, 1, 2, 3, 4, 5]);
    assert_eq!(cols_of(&seg.parts[1]), vec![6, 7, 8, 9, 10, 11]);
    assert_eq!(report.contested_pixels, 12);
    assert_eq!(report.unclaimed_pixels, 6);
}

#[test]
fn slivers_and_stray_pieces_join_the_neighbour_with_the_longest_boundary() {
    // a 10×10 square: part A the left 6 columns, part B the right 4 plus a 2-px stray piece
    // inside A's area, which must join A; a duplicate of A merges
    let mask = Array2::from_elem((10, 10), true);
    let mut b = Array2::from_shape_fn((10, 10), |(_, c)| c >= 6);
    b[[2, 1]] = true;
    b[[2, 2]] = true;
    let a = Array2::from_shape_fn((10, 10), |(r, c)| c < 6 && !(r == 2 && (c == 1 || c == 2)));
    let part = |m: Array2<bool>, k: usize| Part {
        mask: m,
        prompts: vec![k],
        score: 1.0,
        backend: "t".into(),
    };
    let seg = neusoga_percept::Segmentation::new(
        vec![part(a.clone(), 0), part(b, 1), part(a, 2)],
        "t",
        mask.view(),
    );
    let (out, report) = Partitioner::default().partition(mask.view(), seg).unwrap();
    assert_eq!(out.parts.len(), 2);
    assert_eq!(area(&out.parts[0].mask), 60);
    assert_eq!(area(&out.parts[1].mask), 40);
    assert_eq!(out.parts[0].prompts, vec![0, 2]);
    assert_eq!(report.duplicates_merged, 1);
    assert_eq!(report.pieces_joined, 1);
}

#[test]
fn a_component_no_claim_reaches_is_a_part_of_its_own() {
    let mask = Array2::from_shape_fn((5, 11), |(_, c)| c != 5);
    let left = Array2::from_shape_fn((5, 11), |(_, c)| c < 5);
    let claims = vec![Claim::from_part(Part {
        mask: left,
        prompts: vec![0],
        score: 1.0,
        backend: "t".into(),
    })];
    let (seg, report) = Partitioner::default()
        .resolve(mask.view(), claims, "t")
        .unwrap();
    assert_eq!(seg.parts.len(), 2);
    assert!(seg.parts[1].prompts.is_empty());
    assert_eq!(report.new_parts, 1);
    assert_eq!(report.unclaimed_pixels, 25);
}

#[test]
fn bad_claims_are_typed_errors() {
    let mask = Array2::from_elem((4, 4), true);
    let wrong = vec![Claim::from_part(Part {
        mask: Array2::from_elem((4, 5), true),
        prompts: vec![],
        score: 1.0,
        backend: "t".into(),
    })];
    let e = Partitioner::default()
        .resolve(mask.view(), wrong, "t")
        .unwrap_err();
    assert!(
        matches!(
            e,
            PerceptError::ClaimShape {
                index: 0,
                found_cols: 5,
                ..
            }
        ),
        "{e}"
    );
    let mut l = Array2::from_elem((4, 4), 1.0f32);
    l[[2, 3]] = f32::NAN;
    let nan = vec![Claim {
        map: ClaimMap::Logits {
            logits: l,
            threshold: 0.0,
        },
        prompts: vec![],
        score: 1.0,
        backend: "t".into(),
    }];
    let e = Partitioner::default()
        .resolve(mask.view(), nan, "t")
        .unwrap_err();
    assert!(
        matches!(e, PerceptError::InvalidLogit { row: 2, col: 3, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("(row 2, col 3)"));
    let bad = Partitioner::new(PartitionOptions::DEFAULT.with_duplicate_iou(0.0));
    assert!(matches!(
        bad.resolve(mask.view(), vec![], "t"),
        Err(PerceptError::InvalidOption { .. })
    ));
    let empty = Array2::from_elem((0, 3), false);
    assert!(matches!(
        Partitioner::default().resolve(empty.view(), vec![], "t"),
        Err(PerceptError::EmptyMask { .. })
    ));
}
