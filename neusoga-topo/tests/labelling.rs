//! Components, holes, Betti and Euler numbers against brute-force flood fill.

mod common;

use common::{annulus, brute, discs, pic};
use ndarray::Array2;
use neusoga_topo::{betti_numbers, euler_number, label, Betti, Connectivity};
use proptest::prelude::*;

fn check_against_brute(m: &Array2<bool>, conn: Connectivity) -> Result<(), TestCaseError> {
    let b = brute(m, conn);
    let l = label(m.view(), conn);
    prop_assert_eq!(l.components.len(), b.n_fg);
    prop_assert_eq!(l.holes.len(), b.n_holes);
    // Same partition, same (raster) order.
    for ((r, c), &k) in b.fg.indexed_iter() {
        prop_assert_eq!(l.labels[[r, c]] as i64, k + 1, "fg label at {:?}", (r, c));
        prop_assert_eq!(l.hole_labels[[r, c]] as i64, b.holes[[r, c]] + 1);
    }
    for comp in &l.components {
        let pixels: Vec<(usize, usize)> =
            b.fg.indexed_iter()
                .filter(|(_, &k)| k == comp.id as i64)
                .map(|(p, _)| p)
                .collect();
        prop_assert_eq!(comp.area, pixels.len());
        prop_assert_eq!(comp.bbox.row_min, pixels.iter().map(|p| p.0).min().unwrap());
        prop_assert_eq!(comp.bbox.row_max, pixels.iter().map(|p| p.0).max().unwrap());
        prop_assert_eq!(comp.bbox.col_min, pixels.iter().map(|p| p.1).min().unwrap());
        prop_assert_eq!(comp.bbox.col_max, pixels.iter().map(|p| p.1).max().unwrap());
        prop_assert_eq!(comp.first_pixel, [pixels[0].0, pixels[0].1]);
    }
    for h in &l.holes {
        prop_assert_eq!(h.component, b.parent[h.id], "parent of hole {}", h.id);
        prop_assert!(l.components[h.component].holes.contains(&h.id));
        let area = b.holes.iter().filter(|&&k| k == h.id as i64).count();
        prop_assert_eq!(h.area, area);
    }
    let bt = betti_numbers(m.view(), conn);
    prop_assert_eq!(
        bt,
        Betti {
            b0: b.n_fg,
            b1: b.n_holes
        }
    );
    prop_assert_eq!(euler_number(m.view(), conn), bt.euler());
    Ok(())
}

fn mask_strategy() -> impl Strategy<Value = Array2<bool>> {
    (1usize..14, 1usize..14, 0.2f64..0.8).prop_flat_map(|(r, c, p)| {
        proptest::collection::vec(proptest::bool::weighted(p), r * c)
            .prop_map(move |v| Array2::from_shape_vec((r, c), v).unwrap())
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn random_masks_match_flood_fill_eight(m in mask_strategy()) {
        check_against_brute(&m, Connectivity::Eight)?;
    }

    #[test]
    fn random_masks_match_flood_fill_four(m in mask_strategy()) {
        check_against_brute(&m, Connectivity::Four)?;
    }
}

fn betti(m: &Array2<bool>, conn: Connectivity) -> (usize, usize) {
    let b = betti_numbers(m.view(), conn);
    (b.b0, b.b1)
}

#[test]
fn disc_and_annulus() {
    let d = discs(31, 31, &[(15.5, 15.5, 10.0)]);
    assert_eq!(betti(&d, Connectivity::Eight), (1, 0));
    let a = annulus(41, 41, 20.5, 20.5, 8.0, 15.0);
    assert_eq!(betti(&a, Connectivity::Eight), (1, 1));
    assert_eq!(betti(&a, Connectivity::Four), (1, 1));
    let l = label(a.view(), Connectivity::Eight);
    assert_eq!(l.holes[0].component, 0);
    assert_eq!(l.hole_labels[[20, 20]], 1);
    check_against_brute(&a, Connectivity::Eight).unwrap();
}

#[test]
fn figure_eight_has_two_holes() {
    let m = pic(&[
        "..........", //
        ".#######..", //
        ".#..#..#..", //
        ".#..#..#..", //
        ".#######..", //
        "..........",
    ]);
    assert_eq!(betti(&m, Connectivity::Eight), (1, 2));
    assert_eq!(euler_number(m.view(), Connectivity::Eight), -1);
}

#[test]
fn bicycle_frame() {
    // Two wheels (annuli) joined by a frame triangle: 1 component, 3 holes (2 wheels + triangle).
    let mut m = annulus(60, 120, 25.5, 35.5, 12.0, 16.0);
    m.zip_mut_with(&annulus(60, 120, 94.5, 35.5, 12.0, 16.0), |a, &b| *a |= b);
    // frame: rows 18..=21 from col 25 to 95 (top bar), and diagonals down to the hubs
    for c in 25..=95 {
        for r in 18..=21 {
            m[[r, c]] = true;
        }
    }
    for t in 0..=30 {
        // left diagonal from (21, 40) down-left to the left hub area (35, 26)
        let r = 21 + t * 14 / 30;
        let c = 40 - t * 14 / 30;
        for dr in 0..3 {
            for dc in 0..3 {
                m[[r + dr, c + dc]] = true;
            }
        }
        // right diagonal from (21, 80) to (35, 94)
        let c = 80 + t * 14 / 30;
        for dr in 0..3 {
            for dc in 0..3 {
                m[[r + dr, c + dc]] = true;
            }
        }
    }
    // hubs
    m.zip_mut_with(
        &discs(60, 120, &[(26.0, 36.0, 2.5), (95.0, 36.0, 2.5)]),
        |a, &b| *a |= b,
    );
    let (b0, b1) = betti(&m, Connectivity::Eight);
    assert_eq!(b0, 1);
    check_against_brute(&m, Connectivity::Eight).unwrap();
    assert!(b1 >= 3, "wheels and frame leave at least 3 holes, got {b1}");
}

#[test]
fn nested_rings() {
    // A ring inside the hole of a ring: 2 components, 2 holes; the inner ring lies in hole 0.
    let mut m = annulus(61, 61, 30.5, 30.5, 22.0, 28.0);
    m.zip_mut_with(&annulus(61, 61, 30.5, 30.5, 6.0, 12.0), |a, &b| *a |= b);
    let l = label(m.view(), Connectivity::Eight);
    assert_eq!((l.components.len(), l.holes.len()), (2, 2));
    assert_eq!(l.components[0].enclosing_hole, None);
    assert_eq!(l.components[1].enclosing_hole, Some(0));
    assert_eq!(l.holes[0].component, 0);
    assert_eq!(l.holes[1].component, 1);
    assert_eq!(l.components[0].holes, vec![0]);
    assert_eq!(l.components[1].holes, vec![1]);
    check_against_brute(&m, Connectivity::Eight).unwrap();
}

#[test]
fn shapes_touching_the_border() {
    // A U open at the top border: no hole. A ring cut by the border: no hole either.
    let u = pic(&["#...#", "#...#", "#####"]);
    assert_eq!(betti(&u, Connectivity::Eight), (1, 0));
    let full = Array2::from_elem((4, 5), true);
    assert_eq!(betti(&full, Connectivity::Eight), (1, 0));
    let l = label(full.view(), Connectivity::Eight);
    assert!(l.components[0].touches_border);
    let c = pic(&["###", "#.#", "###"]);
    assert_eq!(betti(&c, Connectivity::Eight), (1, 1));
}

#[test]
fn single_pixels_and_diagonal_pairs() {
    let one = pic(&["#"]);
    assert_eq!(betti(&one, Connectivity::Eight), (1, 0));
    let none = pic(&["."]);
    assert_eq!(betti(&none, Connectivity::Eight), (0, 0));
    let diag = pic(&["#.", ".#"]);
    assert_eq!(betti(&diag, Connectivity::Eight), (1, 0));
    assert_eq!(betti(&diag, Connectivity::Four), (2, 0));
    // A diamond of four diagonal pixels encloses a hole under 8 (background 4) but not under 4.
    let diamond = pic(&[".#.", "#.#", ".#."]);
    assert_eq!(betti(&diamond, Connectivity::Eight), (1, 1));
    assert_eq!(betti(&diamond, Connectivity::Four), (4, 0));
    assert_eq!(euler_number(diamond.view(), Connectivity::Eight), 0);
    assert_eq!(euler_number(diamond.view(), Connectivity::Four), 4);
    let empty = Array2::<bool>::from_elem((0, 5), false);
    assert_eq!(betti(&empty, Connectivity::Eight), (0, 0));
    assert_eq!(label(empty.view(), Connectivity::Eight).components.len(), 0);
}

#[test]
fn checkerboard_worst_case() {
    let m = Array2::from_shape_fn((20, 21), |(r, c)| (r + c) % 2 == 0);
    check_against_brute(&m, Connectivity::Eight).unwrap();
    check_against_brute(&m, Connectivity::Four).unwrap();
    assert_eq!(betti(&m, Connectivity::Four).0, 210);
}
