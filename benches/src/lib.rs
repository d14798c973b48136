//! Shared helpers for the criterion benchmarks of the NeuSOGA crates (the benchmarks themselves
//! live in `benches/benches/NAME.rs`).
//!
//! [`masks`] holds deterministic synthetic mask generators so that every area benchmarks the same
//! kinds of input: a filled blob, thin strokes and the complement of the strokes (and the
//! pipeline benchmark's wavy blob and grid of strokes); [`curves`]
//! holds the closed test curve of the contour benchmarks; [`data`] lists the shared real data
//! the probes in `examples/` read; [`fidelity`] scores the pipeline and the potrace CLI on them.

pub mod fidelity;

pub mod masks {
    //! Deterministic benchmark masks, `Array2<bool>` indexed `[row, col]`.
    //!
    //! Every generator is a pure function of `(n_rows, n_cols, seed)`: it draws from a tiny local
    //! PRNG (SplitMix64), so results do not depend on any external crate's version. Feature sizes
    //! scale with `min(n_rows, n_cols)` so a 4096² mask looks like a 1024² one at 4× zoom, except
    //! the stroke width (3 px) and the hole radii (2–5 px), which stay in pixels.

    use ndarray::Array2;

    /// SplitMix64: a tiny, fast, statistically decent PRNG (public-domain algorithm by
    /// Sebastiano Vigna), enough for benchmark inputs.
    #[derive(Debug, Clone)]
    pub struct SplitMix64(u64);

    impl SplitMix64 {
        /// A generator started from `seed`.
        pub fn new(seed: u64) -> Self {
            Self(seed)
        }

        /// The next 64 random bits.
        pub fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }

        /// A uniform `f64` in `[0, 1)`.
        pub fn next_f64(&mut self) -> f64 {
            (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
        }

        /// A uniform `f64` in `[lo, hi)`.
        pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next_f64()
        }
    }

    /// Sets every pixel whose centre lies within `radius` of `(cy, cx)` (pixel-centre coordinates
    /// `(r + 0.5, c + 0.5)`) to `value`; returns how many pixels changed.
    fn paint_disc(m: &mut Array2<bool>, cy: f64, cx: f64, radius: f64, value: bool) -> usize {
        let (nr, nc) = m.dim();
        if nr == 0 || nc == 0 || radius <= 0.0 {
            return 0;
        }
        let r0 = (cy - radius - 0.5).floor().max(0.0) as usize;
        let r1 = ((cy + radius - 0.5).ceil().max(-1.0) + 1.0).min(nr as f64) as usize;
        let rr = radius * radius;
        let mut changed = 0;
        for r in r0..r1 {
            let dy = r as f64 + 0.5 - cy;
            let h2 = rr - dy * dy;
            if h2 < 0.0 {
                continue;
            }
            let h = h2.sqrt();
            let c0 = (cx - h - 0.5).ceil().max(0.0);
            let c1 = (cx + h - 0.5).floor().min(nc as f64 - 1.0);
            if c1 < c0 {
                continue;
            }
            for c in c0 as usize..=c1 as usize {
                let p = &mut m[[r, c]];
                if *p != value {
                    *p = value;
                    changed += 1;
                }
            }
        }
        changed
    }

    /// A filled blob: a union of random discs covering about 40 % of the mask, with small holes
    /// (discs of radius 2–5 px cleared inside the foreground, about one per 4000 px of foreground).
    pub fn blob(n_rows: usize, n_cols: usize, seed: u64) -> Array2<bool> {
        let mut m = Array2::from_elem((n_rows, n_cols), false);
        let total = n_rows * n_cols;
        if total == 0 {
            return m;
        }
        let mut rng = SplitMix64::new(seed ^ 0xB10B_0000_0000_0001);
        let s = n_rows.min(n_cols) as f64;
        let target = (total as f64 * 0.40) as usize;
        let mut filled = 0usize;
        // Discs of radius s/40 .. s/10, centres anywhere (they may overhang the border).
        while filled < target {
            let cy = rng.range(0.0, n_rows as f64);
            let cx = rng.range(0.0, n_cols as f64);
            let rad = rng.range(s / 40.0, s / 10.0).max(1.0);
            filled += paint_disc(&mut m, cy, cx, rad, true);
        }
        // Small holes, only where the whole hole falls inside the foreground region sampled.
        let n_holes = filled / 4000;
        let mut placed = 0;
        let mut tries = 0;
        while placed < n_holes && tries < n_holes * 20 + 20 {
            tries += 1;
            let r = (rng.next_u64() % n_rows as u64) as usize;
            let c = (rng.next_u64() % n_cols as u64) as usize;
            if !m[[r, c]] {
                continue;
            }
            let rad = rng.range(2.0, 5.0);
            paint_disc(&mut m, r as f64 + 0.5, c as f64 + 0.5, rad, false);
            placed += 1;
        }
        m
    }

    /// Thin structures: random straight 3-px-wide strokes covering about 3 % of the mask.
    pub fn thin(n_rows: usize, n_cols: usize, seed: u64) -> Array2<bool> {
        let mut m = Array2::from_elem((n_rows, n_cols), false);
        let total = n_rows * n_cols;
        if total == 0 {
            return m;
        }
        let mut rng = SplitMix64::new(seed ^ 0x7417_0000_0000_0002);
        let s = n_rows.min(n_cols) as f64;
        let target = ((total as f64 * 0.03) as usize).max(1);
        let mut filled = 0usize;
        let mut guard = 0usize;
        while filled < target && guard < 1_000_000 {
            guard += 1;
            let y0 = rng.range(0.0, n_rows as f64);
            let x0 = rng.range(0.0, n_cols as f64);
            let ang = rng.range(0.0, std::f64::consts::TAU);
            let len = rng.range(s / 16.0, s / 4.0).max(2.0);
            let steps = (len * 2.0).ceil() as usize;
            let (dy, dx) = (
                ang.sin() * len / steps as f64,
                ang.cos() * len / steps as f64,
            );
            for k in 0..=steps {
                let y = y0 + dy * k as f64;
                let x = x0 + dx * k as f64;
                // A 3 × 3 px square centred on the pixel containing (x, y).
                if y < 0.0 || x < 0.0 {
                    continue;
                }
                let (r, c) = (y as usize, x as usize);
                for rr in r.saturating_sub(1)..(r + 2).min(n_rows) {
                    for cc in c.saturating_sub(1)..(c + 2).min(n_cols) {
                        let p = &mut m[[rr, cc]];
                        if !*p {
                            *p = true;
                            filled += 1;
                        }
                    }
                }
            }
        }
        m
    }

    /// The complement of [`thin`] with the same arguments (about 97 % foreground).
    pub fn thin_complement(n_rows: usize, n_cols: usize, seed: u64) -> Array2<bool> {
        thin(n_rows, n_cols, seed).mapv(|v| !v)
    }

    /// The pipeline benchmark's filled blob, `n × n`: a disc of radius about 0.38 n with a
    /// wavy boundary (5 and 13 lobes) and two round holes (3 rings in all). Pixel `[r, c]` is
    /// inside when its centre `(c + 0.5, r + 0.5)` is.
    pub fn wavy_blob(n: usize) -> Array2<bool> {
        let c = n as f64 / 2.0;
        Array2::from_shape_fn((n, n), |(r, col)| {
            let (x, y) = (col as f64 + 0.5 - c, r as f64 + 0.5 - c);
            let a = y.atan2(x);
            let rad = (x * x + y * y).sqrt();
            let edge = 0.38 * n as f64 * (1.0 + 0.08 * (5.0 * a).sin() + 0.03 * (13.0 * a).cos());
            let h1 = ((x - 0.12 * n as f64).powi(2) + y * y).sqrt() < 0.06 * n as f64;
            let h2 = ((x + 0.15 * n as f64).powi(2) + (y - 0.1 * n as f64).powi(2)).sqrt()
                < 0.04 * n as f64;
            rad < edge && !h1 && !h2
        })
    }

    /// The pipeline benchmark's thin strokes, `n × n`: a grid of 3-px lines every 64 px and two
    /// families of 3-px diagonals, inside a margin of 0.1 n (about 350 holes at 1024²).
    pub fn grid_strokes(n: usize) -> Array2<bool> {
        Array2::from_shape_fn((n, n), |(r, c)| {
            let m = 0.1 * n as f64;
            let (x, y) = (c as f64, r as f64);
            let inside = x > m && y > m && x < n as f64 - m && y < n as f64 - m;
            inside
                && (r % 64 < 3 || c % 64 < 3 || ((r + c) % 181) < 3 || ((r + 2 * n - c) % 233) < 3)
        })
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        fn density(m: &Array2<bool>) -> f64 {
            m.iter().filter(|&&v| v).count() as f64 / m.len() as f64
        }

        #[test]
        fn densities_and_determinism() {
            let b = blob(256, 300, 1);
            assert!((0.35..0.45).contains(&density(&b)), "{}", density(&b));
            assert_eq!(b, blob(256, 300, 1));
            assert_ne!(b, blob(256, 300, 2));
            let t = thin(256, 300, 1);
            assert!((0.025..0.04).contains(&density(&t)), "{}", density(&t));
            let tc = thin_complement(256, 300, 1);
            assert!((density(&t) + density(&tc) - 1.0).abs() < 1e-12);
            assert_eq!(blob(0, 5, 1).dim(), (0, 5));
            assert_eq!(thin(5, 0, 1).dim(), (5, 0));
            let tiny = blob(1, 1, 3);
            assert_eq!(tiny.dim(), (1, 1));
            let w = wavy_blob(256);
            assert!((0.35..0.5).contains(&density(&w)), "{}", density(&w));
            assert!(w[[128, 128]] && !w[[0, 0]]);
            let g = grid_strokes(256);
            assert!((0.05..0.2).contains(&density(&g)), "{}", density(&g));
            assert_eq!(wavy_blob(0).dim(), (0, 0));
        }
    }
}

pub mod curves {
    //! Deterministic closed curves for the contour benchmarks.

    use nalgebra::Point2;

    /// A wobbly closed curve of `n` points around the origin (radius about 1500 px with three
    /// harmonics; points about 1 px apart for n = 10 000).
    pub fn wobbly(n: usize) -> Vec<Point2<f64>> {
        (0..n)
            .map(|i| {
                let t = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 1500.0
                    + 60.0 * (7.0 * t).sin()
                    + 15.0 * (53.0 * t).cos()
                    + 3.0 * (611.0 * t).sin();
                Point2::new(r * t.cos(), r * t.sin())
            })
            .collect()
    }
}

pub mod data {
    //! The shared real data (`../shared/data`) as the probes in `examples/` read it.

    use std::path::{Path, PathBuf};

    /// Every file under `data/modelnet40/*/`, sorted by path (empty when the folder is absent).
    pub fn modelnet_files(data: &Path) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(data.join("modelnet40"))
            .into_iter()
            .flatten()
            .flatten()
            .flat_map(|class| {
                std::fs::read_dir(class.path())
                    .into_iter()
                    .flatten()
                    .flatten()
            })
            .map(|f| f.path())
            .collect();
        files.sort();
        files
    }
}

/// The median of `v` (the mean of the middle two for an even count; NaN when empty).
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
