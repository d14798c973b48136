//! `refit` equals a fresh `abstract_mask` with the new options, on masks with holes, specks,
//! one-pixel slits and touching rings, for every simplification option it may change.

use ndarray::Array2;
use neusoga_scalespace::{abstract_mask, refit, GeometryOptions};

/// A deterministic mask: discs and rectangles, minus holes, specks and slits (xorshift).
fn mask(seed: u64, n: usize) -> Array2<bool> {
    let mut st = seed | 1;
    let mut next = move |k: usize| {
        st ^= st << 13;
        st ^= st >> 7;
        st ^= st << 17;
        (st % k.max(1) as u64) as usize
    };
    let mut m = Array2::from_elem((n, n), false);
    for _ in 0..1 + next(4) {
        let (cy, cx, r) = (next(n), next(n), 3 + next(n / 3));
        for ((y, x), v) in m.indexed_iter_mut() {
            let (dy, dx) = (y as f64 - cy as f64, x as f64 - cx as f64);
            if dx * dx + dy * dy < (r * r) as f64 {
                *v = true;
            }
        }
    }
    for _ in 0..next(30) {
        // one-pixel holes, specks and short slits
        let (y, x, len, down) = (next(n), next(n), 1 + next(8), next(2) == 0);
        let value = next(3) == 0;
        for k in 0..len {
            let (yy, xx) = if down { (y + k, x) } else { (y, x + k) };
            if yy < n && xx < n {
                m[[yy, xx]] = value;
            }
        }
    }
    m
}

#[test]
fn refit_equals_a_fresh_run() {
    let fitted = GeometryOptions {
        min_ring_length: 2.0,
        min_ring_area: 0.25,
        keep_traced_area: 4.0,
        keep_traced_width: 1.5,
        min_area_ratio: 0.75,
        ..GeometryOptions::default()
    };
    let variants = [
        GeometryOptions {
            keep_traced_area: f64::MAX,
            ..fitted
        },
        GeometryOptions {
            dp_tolerance: 0.3,
            keep_traced_width: 0.0,
            ..fitted
        },
        GeometryOptions {
            prevent_crossings: false,
            min_area_ratio: 0.0,
            ..fitted
        },
        GeometryOptions::default(),
    ];
    for seed in 0..12u64 {
        let m = mask(seed, 48 + 8 * seed as usize);
        for (base, changed) in [
            (fitted, variants[0]),
            (fitted, variants[1]),
            (fitted, variants[2]),
        ]
        .into_iter()
        .chain([(
            variants[3],
            GeometryOptions {
                keep_traced_area: f64::MAX,
                ..variants[3]
            },
        )]) {
            let g = abstract_mask(m.view(), &base).unwrap();
            let want = abstract_mask(m.view(), &changed).unwrap();
            assert_eq!(refit(&g, &base, &changed).unwrap(), want, "seed {seed}");
            // and back again
            assert_eq!(refit(&want, &changed, &base).unwrap(), g, "seed {seed}");
        }
    }
}

#[test]
fn refit_refuses_options_that_change_the_tracing_or_the_fusion() {
    let m = mask(3, 64);
    let base = GeometryOptions::default();
    let g = abstract_mask(m.view(), &base).unwrap();
    let mut f = base;
    f.fusion.sigma_fine = 1.0;
    for (opts, name) in [
        (
            GeometryOptions {
                resample_spacing: 0.5,
                ..base
            },
            "resample_spacing",
        ),
        (f, "fusion.sigma_fine"),
        (
            GeometryOptions {
                min_ring_area: 0.25,
                ..base
            },
            "min_ring_area",
        ),
        (
            GeometryOptions {
                connectivity: neusoga_scalespace::Connectivity::Four,
                ..base
            },
            "connectivity",
        ),
    ] {
        let e = refit(&g, &base, &opts).unwrap_err().to_string();
        assert!(e.contains(name), "{e}");
    }
}
