//! The separable exact transform.
//!
//! Pass 1 (vertical) computes, for every pixel, `g` = the number of rows to the nearest background
//! pixel in the same column. It runs as a forward sweep and a backward sweep across whole rows
//! (each row reads the previous one), so memory is walked contiguously and the loops vectorise.
//! Pass 2 (horizontal) computes, per row, the lower envelope of the parabolas
//! `x ↦ (x − i)²·wc + g(i)²·wr` (Meijster et al. 2000, the same envelope as
//! Felzenszwalb–Huttenlocher) and evaluates it at every pixel of the row.
//!
//! The backward sweep is fused with pass 2: as soon as a row's `g` is final it is enveloped while
//! still in cache. For parallelism the rows are cut into blocks; each block sweeps locally and the
//! blocks are stitched with per-column "nearest background above / below the block" values, which
//! is exact integer arithmetic, so the output does not depend on the number of blocks.
//!
//! Pass 2 splits each row at its background pixels (`g = 0`): no parabola beyond a background
//! pixel can beat that pixel inside the run, so every run of foreground is enveloped on its own
//! with the two bounding background pixels as extra candidates.
//!
//! With unit spacing every intermediate value is an integer below 2⁵³, so the `f64` arithmetic is
//! exact (the division in the separator is correctly rounded and only its floor is used, which is
//! exact for these magnitudes); squared distances are therefore integer-exact.

/// `g` values at or above this mean "no background in this column on that side".
pub(crate) const BIG: u32 = 1 << 31;
/// Largest number of rows the `u32` sweep handles (taller masks are transposed first).
pub(crate) const MAX_ROWS: usize = (1 << 30) - 1;
const NONE: u32 = u32::MAX;

/// Weights and border mode of one transform.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Params {
    /// Squared row spacing.
    pub wr: f64,
    /// Squared column spacing.
    pub wc: f64,
    /// Whether the pixels just outside the array are background.
    pub outside: bool,
}

/// Per-thread scratch of the envelope: candidate positions, values and interval starts.
pub(crate) struct Scratch {
    s: Vec<i64>,
    f: Vec<f64>,
    t: Vec<i64>,
}

impl Scratch {
    fn new(nc: usize) -> Self {
        Self {
            s: vec![0; nc + 2],
            f: vec![0.0; nc + 2],
            t: vec![0; nc + 2],
        }
    }
}

/// Receives one finished row of `g` and writes that row of the output.
pub(crate) trait RowSink: Sync {
    /// Output element.
    type Out: Send + Copy;
    /// Writes output row `r` from the final column distances `g` of that row; `mask` is the
    /// whole row-major `nr × g.len()` mask.
    fn write_row(
        &self,
        mask: &[bool],
        nr: usize,
        r: usize,
        g: &[u32],
        out: &mut [Self::Out],
        p: &Params,
        sc: &mut Scratch,
    );
}

#[inline(always)]
fn cost(x: i64, i: i64, fi: f64, wc: f64) -> f64 {
    let d = (x - i) as f64;
    d * d * wc + fi
}

/// Pushes candidate `(u, fu)` onto the envelope of the run `[a, b)`.
#[inline(always)]
fn push(sc: &mut Scratch, len: &mut usize, u: i64, fu: f64, a: i64, b: i64, wc: f64) {
    let (s, f, t) = (&mut sc.s, &mut sc.f, &mut sc.t);
    while *len > 0 {
        let k = *len - 1;
        if cost(t[k], s[k], f[k], wc) > cost(t[k], u, fu, wc) {
            *len = k;
        } else {
            break;
        }
    }
    if *len == 0 {
        s[0] = u;
        f[0] = fu;
        t[0] = a;
        *len = 1;
    } else {
        let k = *len - 1;
        let i = s[k];
        let num = ((u - i) * (u + i)) as f64 * wc + (fu - f[k]);
        let den = (2 * (u - i)) as f64 * wc;
        let w = ((num / den).floor() as i64 + 1).max(t[k] + 1);
        if w < b {
            s[*len] = u;
            f[*len] = fu;
            t[*len] = w;
            *len += 1;
        }
    }
}

/// Lower envelope along one row. Calls `emit(x, squared_distance, nearest_column)` once for every
/// `x` in `0..g.len()`; `nearest_column` is −1 or `g.len()` for the virtual background outside
/// the array, and −1 with `+∞` when there is no candidate at all.
#[inline(always)]
pub(crate) fn row_pass<E: FnMut(usize, f64, i64)>(
    g: &[u32],
    p: &Params,
    sc: &mut Scratch,
    mut emit: E,
) {
    let n = g.len();
    let wc = p.wc;
    let wr = p.wr;
    let mut x = 0usize;
    while x < n {
        if g[x] == 0 {
            emit(x, 0.0, x as i64);
            x += 1;
            continue;
        }
        let a = x;
        let mut b = a + 1;
        while b < n && g[b] != 0 {
            b += 1;
        }
        let (ai, bi) = (a as i64, b as i64);
        let mut len = 0usize;
        if a > 0 || p.outside {
            push(sc, &mut len, ai - 1, 0.0, ai, bi, wc);
        }
        for u in a..b {
            let gu = g[u];
            if gu < BIG {
                let gf = gu as f64;
                push(sc, &mut len, u as i64, gf * gf * wr, ai, bi, wc);
            }
        }
        if b < n || p.outside {
            push(sc, &mut len, bi, 0.0, ai, bi, wc);
        }
        if len == 0 {
            for xx in a..b {
                emit(xx, f64::INFINITY, -1);
            }
        } else {
            let mut k = len - 1;
            for xx in (a..b).rev() {
                let xi = xx as i64;
                while sc.t[k] > xi && k > 0 {
                    k -= 1;
                }
                emit(xx, cost(xi, sc.s[k], sc.f[k], wc), sc.s[k]);
            }
        }
        x = b;
    }
}

/// Local forward sweep of one block (`mask` and `g` hold its rows). Returns, per column, the
/// absolute row of the first background pixel in the block (`NONE` when there is none) if
/// `track_first`, else an empty vector.
fn forward_block(
    mask: &[bool],
    g: &mut [u32],
    nc: usize,
    row0: usize,
    track_first: bool,
) -> Vec<u32> {
    let rows = mask.len() / nc;
    let mut first = if track_first {
        vec![NONE; nc]
    } else {
        Vec::new()
    };
    for lr in 0..rows {
        let (done, rest) = g.split_at_mut(lr * nc);
        let cur = &mut rest[..nc];
        let mrow = &mask[lr * nc..(lr + 1) * nc];
        if lr == 0 {
            for (o, &m) in cur.iter_mut().zip(mrow) {
                *o = (BIG + 1) * (m as u32);
            }
        } else {
            let prev = &done[(lr - 1) * nc..];
            for ((o, &pv), &m) in cur.iter_mut().zip(prev).zip(mrow) {
                *o = pv.wrapping_add(1) * (m as u32);
            }
        }
        if track_first {
            let r = (row0 + lr) as u32;
            for (fr, &m) in first.iter_mut().zip(mrow) {
                let cand = if m { NONE } else { r };
                *fr = (*fr).min(cand);
            }
        }
    }
    first
}

/// Runs the whole transform of the row-major `nr × nc` mask into `out` (row-major, same size)
/// with `blocks` row blocks (1 = serial).
pub(crate) fn run<S: RowSink>(
    mask: &[bool],
    nr: usize,
    nc: usize,
    p: &Params,
    blocks: usize,
    sink: &S,
    out: &mut [S::Out],
) {
    if nr == 0 || nc == 0 {
        return;
    }
    debug_assert!(nr <= MAX_ROWS);
    debug_assert_eq!(mask.len(), nr * nc);
    debug_assert_eq!(out.len(), nr * nc);
    let blocks = blocks.clamp(1, nr);
    let rpb = nr.div_ceil(blocks);
    let blocks = nr.div_ceil(rpb);
    let chunk = rpb * nc;
    let mut g = vec![0u32; nr * nc];

    // Phase 1: local forward sweeps.
    let firsts: Vec<Vec<u32>> = {
        let f = |(k, (gb, mb)): (usize, (&mut [u32], &[bool]))| {
            forward_block(mb, gb, nc, k * rpb, k > 0)
        };
        #[cfg(feature = "parallel")]
        {
            if blocks > 1 {
                use rayon::prelude::*;
                g.par_chunks_mut(chunk)
                    .zip(mask.par_chunks(chunk))
                    .enumerate()
                    .map(f)
                    .collect()
            } else {
                g.chunks_mut(chunk)
                    .zip(mask.chunks(chunk))
                    .enumerate()
                    .map(f)
                    .collect()
            }
        }
        #[cfg(not(feature = "parallel"))]
        {
            g.chunks_mut(chunk)
                .zip(mask.chunks(chunk))
                .enumerate()
                .map(f)
                .collect()
        }
    };

    // Phase 2: per block, the distance from the row above the block to the nearest background
    // above it, and from the row below the block to the nearest background at or below it.
    let mut ups: Vec<Vec<u32>> = Vec::with_capacity(blocks);
    let mut downs: Vec<Vec<u32>> = vec![Vec::new(); blocks];
    {
        // Absolute row of the last background seen so far (i64::MIN = none); −1 is the virtual row.
        let mut last: Vec<i64> = vec![if p.outside { -1 } else { i64::MIN }; nc];
        for k in 0..blocks {
            let a = (k * rpb) as i64;
            let b = ((k + 1) * rpb).min(nr);
            ups.push(
                last.iter()
                    .map(|&l| {
                        if l == i64::MIN {
                            BIG
                        } else {
                            (a - 1 - l) as u32
                        }
                    })
                    .collect(),
            );
            let lastrow = &g[(b - 1) * nc..b * nc];
            for (l, &gv) in last.iter_mut().zip(lastrow) {
                if gv < BIG {
                    *l = (b - 1) as i64 - gv as i64;
                }
            }
        }
        let mut first: Vec<i64> = vec![if p.outside { nr as i64 } else { i64::MAX }; nc];
        for k in (0..blocks).rev() {
            let b = (((k + 1) * rpb).min(nr)) as i64;
            downs[k] = first
                .iter()
                .map(|&f| if f == i64::MAX { BIG } else { (f - b) as u32 })
                .collect();
            if k > 0 {
                for (f, &fb) in first.iter_mut().zip(&firsts[k]) {
                    if fb != NONE {
                        *f = fb as i64;
                    }
                }
            }
        }
    }

    // Phase 3: backward sweeps fused with the row envelopes.
    type Job<'a, T> = (
        usize,
        ((&'a [u32], &'a mut [T]), (&'a Vec<u32>, &'a Vec<u32>)),
    );
    let finish = |(k, ((gb, ob), (up, down))): Job<'_, S::Out>| {
        let rows = gb.len() / nc;
        let a = k * rpb;
        let mut next = down.clone();
        let mut sc = Scratch::new(nc);
        for lr in (0..rows).rev() {
            let off = (lr + 1) as u32;
            let grow = &gb[lr * nc..(lr + 1) * nc];
            for ((nx, &gl), &u) in next.iter_mut().zip(grow).zip(up.iter()) {
                *nx = gl.min(u.wrapping_add(off)).min(nx.wrapping_add(1));
            }
            sink.write_row(
                mask,
                nr,
                a + lr,
                &next,
                &mut ob[lr * nc..(lr + 1) * nc],
                p,
                &mut sc,
            );
        }
    };
    #[cfg(feature = "parallel")]
    {
        if blocks > 1 {
            use rayon::prelude::*;
            g.par_chunks(chunk)
                .zip(out.par_chunks_mut(chunk))
                .zip(ups.par_iter().zip(downs.par_iter()))
                .enumerate()
                .for_each(finish);
            return;
        }
    }
    g.chunks(chunk)
        .zip(out.chunks_mut(chunk))
        .zip(ups.iter().zip(downs.iter()))
        .enumerate()
        .for_each(finish);
}

/// Writes `sqrt(d²)` rounded to `f32`.
pub(crate) struct DistSink;

impl RowSink for DistSink {
    type Out = f32;
    #[inline]
    fn write_row(
        &self,
        _mask: &[bool],
        _nr: usize,
        _r: usize,
        g: &[u32],
        out: &mut [f32],
        p: &Params,
        sc: &mut Scratch,
    ) {
        row_pass(g, p, sc, |x, d2, _| {
            if let Some(o) = out.get_mut(x) {
                *o = d2.sqrt() as f32;
            }
        });
    }
}

/// Writes the squared distance as `f64`.
pub(crate) struct SqSink;

impl RowSink for SqSink {
    type Out = f64;
    #[inline]
    fn write_row(
        &self,
        _mask: &[bool],
        _nr: usize,
        _r: usize,
        g: &[u32],
        out: &mut [f64],
        p: &Params,
        sc: &mut Scratch,
    ) {
        row_pass(g, p, sc, |x, d2, _| {
            if let Some(o) = out.get_mut(x) {
                *o = d2;
            }
        });
    }
}

/// Writes the `(row, col)` of the nearest background pixel (requires `outside == false` and at
/// least one background pixel).
pub(crate) struct FeatureSink;

impl RowSink for FeatureSink {
    type Out = [u32; 2];
    fn write_row(
        &self,
        mask: &[bool],
        nr: usize,
        r: usize,
        g: &[u32],
        out: &mut [[u32; 2]],
        p: &Params,
        sc: &mut Scratch,
    ) {
        let nc = g.len();
        row_pass(g, p, sc, |x, _d2, i| {
            let Some(o) = out.get_mut(x) else { return };
            if i < 0 || i as usize >= nc {
                *o = [u32::MAX, u32::MAX];
                return;
            }
            let i = i as usize;
            let gi = g[i] as usize;
            // The nearest background in column `i` is `gi` rows above or below.
            let above = r >= gi && !mask.get((r - gi) * nc + i).copied().unwrap_or(true);
            let row = if above {
                r - gi
            } else {
                (r + gi).min(nr.saturating_sub(1))
            };
            *o = [row as u32, i as u32];
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn run_sq(mask: &[bool], nr: usize, nc: usize, outside: bool, blocks: usize) -> Vec<f64> {
        let p = Params {
            wr: 1.0,
            wc: 1.0,
            outside,
        };
        let mut out = vec![0.0; nr * nc];
        run(mask, nr, nc, &p, blocks, &SqSink, &mut out);
        out
    }

    proptest! {
        /// Any number of blocks gives bit-identical output (the parallel stitching is exact).
        #[test]
        fn blocks_do_not_change_output(
            nr in 1usize..40, nc in 1usize..40, density in 0.0f64..1.0, seed in any::<u64>(),
            outside in any::<bool>(), blocks in 2usize..9,
        ) {
            let mut st = seed | 1;
            let mask: Vec<bool> = (0..nr * nc).map(|_| {
                st ^= st << 13; st ^= st >> 7; st ^= st << 17;
                ((st >> 11) as f64 / (1u64 << 53) as f64) < density
            }).collect();
            let one = run_sq(&mask, nr, nc, outside, 1);
            let many = run_sq(&mask, nr, nc, outside, blocks);
            prop_assert_eq!(one, many);
        }
    }
}
