//! The separable exact transform.
//!
//! Pass 1 (vertical) computes, for every pixel, `g` = the number of rows to the nearest background
//! pixel in the same column. It runs as a forward sweep and a backward sweep across whole rows
//! (each row reads the previous one), so memory is walked contiguously and the loops vectorise.
//! Pass 2 (horizontal) computes, per row, the lower envelope of the parabolas
//! `x ↦ (x − i)²·wc + g(i)²·wr` (the envelope of Meijster et al. 2000 / Felzenszwalb–
//! Huttenlocher, built with Maurer et al.'s division-free removal test) and evaluates it at every
//! pixel of the row.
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
//! With unit spacing, a candidate of column distance `g` at distances `p` and `q` from the
//! run's two bounding background pixels is pushed only if `g² ≤ p·q`: otherwise it is above
//! their envelope everywhere and could only be pushed to be popped (a quarter of the candidates
//! under a wide, deep object such as a rendered lampshade).
//!
//! The envelope is built with a division-free test (is the middle of three parabolas hidden?)
//! and read back with one forward pointer. Pixels owned by their own column's parabola alone
//! (flat rows under a straight edge, where every column stays on the envelope: 96 % of the
//! envelope's segments on a rendered mesh like ModelNet40's stool) are reported as runs whose
//! distance is the column distance itself, and the boundary between neighbouring columns is a
//! shift instead of a division. With unit spacing it runs in `i64` (or `i128` for
//! extents of 2²⁰ and more), so squared distances are integer-exact; anisotropic spacing uses
//! `f64`.

mod sinks;
pub(crate) use sinks::{DistSink, FeatureSink, SqSink};

/// `g` values at or above this mean "no background in this column on that side".
pub(crate) const BIG: u32 = 1 << 30;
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
    /// Arithmetic of the envelope (set by [`run`] from the spacing and the extent).
    mode: Mode,
    /// Whether candidates that can never be on a run's envelope are left out ([`push_run`]);
    /// always on outside the tests, which compare against the full envelope.
    prune: bool,
}

impl Params {
    /// Parameters for squared spacings `wr`, `wc`.
    pub(crate) fn new(wr: f64, wc: f64, outside: bool) -> Self {
        Self {
            wr,
            wc,
            outside,
            mode: Mode::Auto,
            prune: true,
        }
    }

    /// These parameters with the arithmetic fixed for an `nr × nc` mask (unless set already).
    pub(crate) fn resolved(mut self, nr: usize, nc: usize) -> Self {
        if self.mode == Mode::Auto {
            self.mode = if self.wr != 1.0 || self.wc != 1.0 {
                Mode::Float
            } else if nr.max(nc) < (1 << 20) {
                // |products| ≤ nr²·nc + nc³ < 2⁶² here.
                Mode::Int64
            } else {
                Mode::Int128
            };
        }
        self
    }
}

/// Which number type the envelope computes in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// Chosen by [`run`] from the spacing and the extent.
    Auto,
    /// Unit spacing, extents where every product fits `i64`.
    Int64,
    /// Unit spacing, huge extents.
    Int128,
    /// Anisotropic spacing.
    Float,
}

/// Number type of the envelope: squared distances and the division-free hidden-parabola test.
///
/// The envelope stack stores one *key* per candidate column `i` of height `f_i`: in the integer
/// modes `a_i = f_i + i²` (then the parabolas' intersections are `(a_v − a_u) / 2(v − u)` and the
/// hidden test needs two products instead of five, with the same integer value), in the float
/// mode `f_i` itself (the test keeps its original rounding).
trait Arith: Copy + PartialOrd {
    /// The key of the parabola of column `i` at vertical distance `g` (height `g²·wr`).
    fn key(i: i64, g: u32, p: &Params) -> Self;
    /// The key of the virtual background candidate at column `i` (height 0).
    fn zero_key(i: i64) -> Self;
    /// Whether the parabola of `v` is nowhere strictly below both neighbours `u < v < w` on the
    /// lower envelope of `x ↦ wc·(x − i)² + f_i` (its intersection with `u` is not left of its
    /// intersection with `w`): `f_v(w−u) − f_u(w−v) − f_w(v−u) − wc(v−u)(w−v)(w−u) ≥ 0`,
    /// from the keys.
    fn hidden(u: i64, ku: Self, v: i64, kv: Self, w: i64, kw: Self, p: &Params) -> bool;
    /// The first integer `x` at which the parabola of `v` is not above that of `u < v`:
    /// `⌈(f_v − f_u + wc(v−u)(v+u)) / (2wc(v−u))⌉`, clamped to `[lo, hi]`, from the keys.
    fn boundary(u: i64, ku: Self, v: i64, kv: Self, p: &Params, lo: i64, hi: i64) -> i64;
    /// The height `f_i` of the candidate at column `i` with key `k`, as `f64`.
    fn height_f64(i: i64, k: Self) -> f64;
}

impl Arith for i64 {
    #[inline(always)]
    fn key(i: i64, g: u32, _p: &Params) -> Self {
        let g = g as i64;
        g * g + i * i
    }
    #[inline(always)]
    fn zero_key(i: i64) -> Self {
        i * i
    }
    #[inline(always)]
    fn hidden(u: i64, ku: Self, v: i64, kv: Self, w: i64, kw: Self, _p: &Params) -> bool {
        // (a_v − a_u)(w − v) − (a_w − a_v)(v − u) equals the five-product form exactly; with
        // extents below 2²⁰ every key is below 2⁴² and every product below 2⁶²
        (kv - ku) * (w - v) >= (kw - kv) * (v - u)
    }
    #[inline(always)]
    fn boundary(u: i64, ku: Self, v: i64, kv: Self, _p: &Params, lo: i64, hi: i64) -> i64 {
        let num = kv - ku;
        let den = 2 * (v - u);
        // Ceiling division for den > 0 (by a shift for neighbouring columns, the usual case).
        let t = if den == 2 {
            (num + 1) >> 1
        } else {
            -((-num).div_euclid(den))
        };
        t.clamp(lo, hi)
    }
    #[inline(always)]
    fn height_f64(i: i64, k: Self) -> f64 {
        (k - i * i) as f64
    }
}

impl Arith for i128 {
    #[inline(always)]
    fn key(i: i64, g: u32, _p: &Params) -> Self {
        let (g, i) = (g as i128, i as i128);
        g * g + i * i
    }
    #[inline(always)]
    fn zero_key(i: i64) -> Self {
        let i = i as i128;
        i * i
    }
    #[inline(always)]
    fn hidden(u: i64, ku: Self, v: i64, kv: Self, w: i64, kw: Self, _p: &Params) -> bool {
        (kv - ku) * (w - v) as i128 >= (kw - kv) * (v - u) as i128
    }
    #[inline(always)]
    fn boundary(u: i64, ku: Self, v: i64, kv: Self, _p: &Params, lo: i64, hi: i64) -> i64 {
        let num = kv - ku;
        let den = 2 * (v - u) as i128;
        let t = -((-num).div_euclid(den));
        t.clamp(lo as i128, hi as i128) as i64
    }
    #[inline(always)]
    fn height_f64(i: i64, k: Self) -> f64 {
        let i = i as i128;
        (k - i * i) as f64
    }
}

impl Arith for f64 {
    #[inline(always)]
    fn key(_i: i64, g: u32, p: &Params) -> Self {
        let g = g as f64;
        g * g * p.wr
    }
    #[inline(always)]
    fn zero_key(_i: i64) -> Self {
        0.0
    }
    #[inline(always)]
    fn hidden(u: i64, fu: Self, v: i64, fv: Self, w: i64, fw: Self, p: &Params) -> bool {
        let (vu, wv, wu) = ((v - u) as f64, (w - v) as f64, (w - u) as f64);
        fv * wu - fu * wv - fw * vu - p.wc * (vu * wv * wu) >= 0.0
    }
    #[inline(always)]
    fn boundary(u: i64, fu: Self, v: i64, fv: Self, p: &Params, lo: i64, hi: i64) -> i64 {
        let (uf, vf) = (u as f64, v as f64);
        let q = (fv - fu + p.wc * (vf - uf) * (vf + uf)) / (2.0 * p.wc * (vf - uf));
        if q.is_nan() || q <= lo as f64 {
            return lo;
        }
        if q >= hi as f64 {
            return hi;
        }
        let t = q as i64;
        if (t as f64) < q {
            t + 1
        } else {
            t
        }
    }
    #[inline(always)]
    fn height_f64(_i: i64, k: Self) -> f64 {
        k
    }
}

/// Per-thread scratch of the envelope: candidate positions and heights.
pub(crate) struct Scratch {
    s: Vec<i64>,
    fi: Vec<i64>,
    fw: Vec<i128>,
    ff: Vec<f64>,
}

impl Scratch {
    /// Buffers for rows of `nc` pixels under `p` (resolved).
    pub(crate) fn for_params(nc: usize, p: &Params) -> Self {
        Self::new(nc, p.mode)
    }

    fn new(nc: usize, mode: Mode) -> Self {
        let n = nc + 2;
        Self {
            s: vec![0; n],
            fi: if mode == Mode::Int64 {
                vec![0; n]
            } else {
                Vec::new()
            },
            fw: if mode == Mode::Int128 {
                vec![0; n]
            } else {
                Vec::new()
            },
            ff: if mode == Mode::Float {
                vec![0.0; n]
            } else {
                Vec::new()
            },
        }
    }
}

/// An output element that can hold a column distance `g` between the two sweeps (the output
/// array doubles as the sweep buffer, so no second image-sized buffer is allocated).
pub(crate) trait GStore: Send + Sync + Copy {
    /// Largest number of rows for which every `g` (up to `rows + 1`) round-trips exactly.
    const MAX_ROWS: usize;
    /// Stores `g`; values `≥ BIG` need only stay `≥ BIG`.
    fn put(g: u32) -> Self;
    /// Reads back `g`.
    fn get(self) -> u32;
    /// One forward-sweep step: `prev + 1` on foreground, 0 on background.
    fn step(prev: Self, foreground: bool) -> Self;
}

// The float outputs hold `g` in their bits between the sweeps (never read as numbers): integer
// steps, no conversions, and the sweeps vectorise.
impl GStore for f32 {
    const MAX_ROWS: usize = 1 << 29;
    #[inline(always)]
    fn put(g: u32) -> Self {
        f32::from_bits(g)
    }
    #[inline(always)]
    fn get(self) -> u32 {
        self.to_bits()
    }
    #[inline(always)]
    fn step(prev: Self, foreground: bool) -> Self {
        f32::from_bits(prev.to_bits().wrapping_add(1) * (foreground as u32))
    }
}

impl GStore for f64 {
    const MAX_ROWS: usize = 1 << 29;
    #[inline(always)]
    fn put(g: u32) -> Self {
        f64::from_bits(g as u64)
    }
    #[inline(always)]
    fn get(self) -> u32 {
        self.to_bits() as u32
    }
    #[inline(always)]
    fn step(prev: Self, foreground: bool) -> Self {
        f64::from_bits(prev.to_bits().wrapping_add(1) * (foreground as u64))
    }
}

impl GStore for [u32; 2] {
    const MAX_ROWS: usize = 1 << 29;
    #[inline(always)]
    fn put(g: u32) -> Self {
        [g, 0]
    }
    #[inline(always)]
    fn get(self) -> u32 {
        self[0]
    }
    #[inline(always)]
    fn step(prev: Self, foreground: bool) -> Self {
        [prev[0].wrapping_add(1) * (foreground as u32), 0]
    }
}

/// The rows of a mask inside a larger row-major array: row `r` is the `cols` pixels from
/// `r·stride` of `data` on (`stride ≥ cols`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct MaskRows<'a> {
    /// The pixels from the first row's first on.
    pub data: &'a [bool],
    /// The distance between the starts of consecutive rows.
    pub stride: usize,
}

impl<'a> MaskRows<'a> {
    /// Row `r`, `cols` pixels (empty beyond the data).
    #[inline(always)]
    fn row(&self, r: usize, cols: usize) -> &'a [bool] {
        self.data
            .get(r * self.stride..r * self.stride + cols)
            .unwrap_or(&[])
    }

    /// The rows from row `r` on.
    fn skip_rows(&self, r: usize) -> MaskRows<'a> {
        MaskRows {
            data: self.data.get(r * self.stride..).unwrap_or(&[]),
            stride: self.stride,
        }
    }
}

/// Receives one finished row of `g` and writes that row of the output.
pub(crate) trait RowSink: Sync {
    /// Output element.
    type Out: GStore;
    /// Whether the output of a background pixel is the same for every pixel (the distance
    /// sinks' 0), so that pixels of background around the object need no sweep.
    const BACKGROUND_IS_CONSTANT: bool;
    /// Writes output row `r` from the final column distances `g` of that row; `mask` holds
    /// the whole `nr × g.len()` mask.
    fn write_row(
        &self,
        mask: MaskRows<'_>,
        nr: usize,
        r: usize,
        g: &[u32],
        out: &mut [Self::Out],
        p: &Params,
        sc: &mut Scratch,
    );
}

/// Receives the envelope of one row as segments.
pub(crate) trait Segments {
    /// Pixels `x0..x1` are background (distance 0, nearest background = themselves).
    fn zeros(&mut self, x0: usize, x1: usize);
    /// Pixels `x0..x1` have nearest candidate column `s` (−1 or `n` for the virtual outside
    /// background) of height `f`: squared distance `wc·(x − s)² + f`.
    fn segment(&mut self, x0: usize, x1: usize, s: i64, f: f64);
    /// Pixels `x0..x1` have no background at all.
    fn none(&mut self, x0: usize, x1: usize);
    /// Pixels `x0..x1` are each nearest to the candidate of their own column, at the height
    /// `g(x)` of `g` (the row's column distances): squared distance [`own_height`]. The
    /// default reports them as one-pixel segments.
    #[inline(always)]
    fn own(&mut self, x0: usize, x1: usize, g: &[u32], p: &Params) {
        for x in x0..x1 {
            self.segment(x, x + 1, x as i64, own_height(g[x], p));
        }
    }
}

/// The height (squared distance) of the candidate of column distance `g`, exactly as the
/// envelope reports it (`Arith::height_f64` of `Arith::key`).
#[inline(always)]
pub(crate) fn own_height(g: u32, p: &Params) -> f64 {
    if p.mode == Mode::Float {
        let g = g as f64;
        g * g * p.wr
    } else {
        let g = g as i64;
        (g * g) as f64
    }
}

/// Pushes candidate `(w, fw)` onto the envelope stack `s[..len]`, `f[..len]`, removing the
/// candidates it hides.
#[inline(always)]
fn push<V: Arith>(s: &mut [i64], f: &mut [V], len: &mut usize, w: i64, fw: V, p: &Params) {
    let mut l = *len;
    if l >= 2 {
        let (mut v, mut fv) = (s[l - 1], f[l - 1]);
        let (mut u, mut fu) = (s[l - 2], f[l - 2]);
        while V::hidden(u, fu, v, fv, w, fw, p) {
            l -= 1;
            if l < 2 {
                break;
            }
            v = u;
            fv = fu;
            u = s[l - 2];
            fu = f[l - 2];
        }
    }
    s[l] = w;
    f[l] = fw;
    *len = l + 1;
}

/// Pushes the candidates of the foreground run `a..b` of `g` whose `useful(g², p, q)` holds,
/// where `p = u − a + 1` and `q = b − u` are a candidate's distances to the columns `a − 1`
/// and `b` just outside the run (and whose `g` is below `BIG`).
///
/// With unit spacing, candidate `u` of height `g²` lies below the background candidate at
/// `a − 1` exactly right of `x_L = u + (g² − p²)/2p`, and below the one at `b` exactly left of
/// `x_R = u + (q² − g²)/2q`. With both present it is strictly above their envelope on the
/// whole real line iff `x_L > x_R`, i.e. `g² > p·q`; with only the left one, strictly above
/// it on `[a − 1, b − 1]` iff `x_L > b − 1`, i.e. `g² > p(p + 2q − 2)` (the right one: the
/// mirror image). Such a candidate is never on the envelope over the run's pixels (the
/// boundary of whatever precedes it there would fall beyond `b − 1`), so leaving it out
/// changes no segment, ties included, and saves its push and later pop: most of the
/// candidates under a wide object whose columns are deep.
#[inline(always)]
fn push_run<V: Arith>(
    s: &mut [i64],
    f: &mut [V],
    len: &mut usize,
    g: &[u32],
    a: usize,
    b: usize,
    p: &Params,
    useful: impl Fn(u64, u64, u64) -> bool,
) {
    // `push` with the top two entries kept in registers across the run (`top`, then `next`;
    // meaningful only while the stack holds at least one, resp. two entries)
    let mut l = *len;
    let at = |k: usize| (s[k], f[k]);
    let mut top = if l >= 1 {
        at(l - 1)
    } else {
        (0, V::zero_key(0))
    };
    let mut next = if l >= 2 { at(l - 2) } else { top };
    for (u, &gu) in (a..b).zip(&g[a..b]) {
        let g2 = u64::from(gu) * u64::from(gu);
        if !(gu < BIG && useful(g2, (u - a + 1) as u64, (b - u) as u64)) {
            continue;
        }
        let (w, fw) = (u as i64, V::key(u as i64, gu, p));
        while l >= 2 && V::hidden(next.0, next.1, top.0, top.1, w, fw, p) {
            l -= 1;
            top = next;
            if l >= 2 {
                next = (s[l - 2], f[l - 2]);
            }
        }
        if let (Some(sl), Some(fl)) = (s.get_mut(l), f.get_mut(l)) {
            *sl = w;
            *fl = fw;
        }
        next = top;
        top = (w, fw);
        l += 1;
    }
    *len = l;
}

/// Lower envelope along one row, reported to `out` as segments covering `0..g.len()`.
#[inline(always)]
pub(crate) fn row_pass<O: Segments>(g: &[u32], p: &Params, sc: &mut Scratch, out: &mut O) {
    match p.mode {
        Mode::Int64 => row_pass_in::<i64, O>(g, p, &mut sc.s, &mut sc.fi, out),
        Mode::Int128 => row_pass_in::<i128, O>(g, p, &mut sc.s, &mut sc.fw, out),
        Mode::Float | Mode::Auto => row_pass_in::<f64, O>(g, p, &mut sc.s, &mut sc.ff, out),
    }
}

#[inline(always)]
fn row_pass_in<V: Arith, O: Segments>(
    g: &[u32],
    p: &Params,
    s: &mut [i64],
    f: &mut [V],
    out: &mut O,
) {
    let n = g.len();
    if s.len() < n + 2 || f.len() < n + 2 {
        return;
    }
    let mut x = 0usize;
    while x < n {
        if g[x] == 0 {
            // background runs are skipped 16 pixels at a time (an OR per block vectorises)
            let mut y = x + 1;
            while y + 16 <= n && g[y..y + 16].iter().fold(0, |a, &v| a | v) == 0 {
                y += 16;
            }
            while y < n && g[y] == 0 {
                y += 1;
            }
            out.zeros(x, y);
            x = y;
            continue;
        }
        let a = x;
        // and foreground runs 16 at a time (a minimum per block vectorises)
        let mut b = a + 1;
        while b + 16 <= n && g[b..b + 16].iter().fold(u32::MAX, |m, &v| m.min(v)) != 0 {
            b += 16;
        }
        while b < n && g[b] != 0 {
            b += 1;
        }
        let (ai, bi) = (a as i64, b as i64);
        let (left, right) = (a > 0 || p.outside, b < n || p.outside);
        let mut len = 0usize;
        if left {
            push(s, f, &mut len, ai - 1, V::zero_key(ai - 1), p);
        }
        // Candidates that are nowhere strictly below the envelope of the run's bounding
        // background candidates are not pushed (see `useful`), with unit spacing.
        let unit = p.prune && matches!(p.mode, Mode::Int64 | Mode::Int128);
        match (unit, left, right) {
            (true, true, true) => push_run(s, f, &mut len, g, a, b, p, |g2, p, q| g2 <= p * q),
            (true, true, false) => push_run(s, f, &mut len, g, a, b, p, |g2, p, q| {
                g2 <= p.saturating_mul(p + 2 * q - 2)
            }),
            (true, false, true) => push_run(s, f, &mut len, g, a, b, p, |g2, p, q| {
                g2 <= q.saturating_mul(q + 2 * p - 2)
            }),
            _ => push_run(s, f, &mut len, g, a, b, p, |_, _, _| true),
        }
        if right {
            push(s, f, &mut len, bi, V::zero_key(bi), p);
        }
        if len == 0 {
            out.none(a, b);
        } else {
            // Entry k owns the integers from its boundary with k − 1 to that of k + 1. Pixels
            // owned by their own column's candidate alone (flat rows: every column on the
            // envelope) are reported in runs (`own_from..start`).
            let mut start = ai;
            let mut own_from = ai;
            for k in 0..len {
                let end = if k + 1 < len {
                    V::boundary(s[k], f[k], s[k + 1], f[k + 1], p, start, bi)
                } else {
                    bi
                };
                if end > start {
                    if end == start + 1 && s[k] == start {
                        start = end;
                        continue;
                    }
                    if own_from < start {
                        out.own(own_from as usize, start as usize, g, p);
                    }
                    out.segment(
                        start as usize,
                        end as usize,
                        s[k],
                        V::height_f64(s[k], f[k]),
                    );
                    start = end;
                    own_from = end;
                }
            }
            if own_from < start {
                out.own(own_from as usize, start as usize, g, p);
            }
        }
        x = b;
    }
}

/// Local forward sweep of one block (`g` holds its rows, `mask` starts at its first).
/// Returns, per column, the absolute row of the first background pixel in the block (`NONE`
/// when there is none) if `track_first`, else an empty vector.
fn forward_block<T: GStore>(
    mask: MaskRows<'_>,
    g: &mut [T],
    nc: usize,
    row0: usize,
    track_first: bool,
) -> Vec<u32> {
    let rows = g.len() / nc;
    let mut first = if track_first {
        vec![NONE; nc]
    } else {
        Vec::new()
    };
    for lr in 0..rows {
        let (done, rest) = g.split_at_mut(lr * nc);
        let cur = &mut rest[..nc];
        let mrow = mask.row(lr, nc);
        if lr == 0 {
            let big = T::put(BIG + 1);
            let zero = T::put(0);
            for (o, &m) in cur.iter_mut().zip(mrow) {
                *o = if m { big } else { zero };
            }
        } else {
            let prev = &done[(lr - 1) * nc..];
            for ((o, &pv), &m) in cur.iter_mut().zip(prev).zip(mrow) {
                *o = T::step(pv, m);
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

/// Runs the whole transform of the `nr × nc` mask `mask` into `out` (row-major, `nr × nc`)
/// with `blocks` row blocks (1 = serial).
pub(crate) fn run<S: RowSink>(
    mask: MaskRows<'_>,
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
    debug_assert!(nr <= S::Out::MAX_ROWS);
    debug_assert!(mask.stride >= nc && mask.data.len() >= (nr - 1) * mask.stride + nc);
    debug_assert_eq!(out.len(), nr * nc);
    let p = &p.resolved(nr, nc);
    let blocks = blocks.clamp(1, nr);
    let rpb = nr.div_ceil(blocks);
    let blocks = nr.div_ceil(rpb);
    let chunk = rpb * nc;
    // The forward sweep writes `g` into the output itself.
    let g = out;

    // Phase 1: local forward sweeps.
    let firsts: Vec<Vec<u32>> = {
        let f = |(k, gb): (usize, &mut [S::Out])| {
            forward_block(mask.skip_rows(k * rpb), gb, nc, k * rpb, k > 0)
        };
        #[cfg(feature = "parallel")]
        {
            if blocks > 1 {
                use rayon::prelude::*;
                g.par_chunks_mut(chunk).enumerate().map(f).collect()
            } else {
                g.chunks_mut(chunk).enumerate().map(f).collect()
            }
        }
        #[cfg(not(feature = "parallel"))]
        {
            g.chunks_mut(chunk).enumerate().map(f).collect()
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
            for (l, gv) in last.iter_mut().zip(lastrow) {
                let gv = gv.get();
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

    // Phase 3: backward sweeps fused with the row envelopes; each output row is read as `g`
    // and then overwritten with the result (the rows above still hold their `g`).
    type Job<'a, T> = (usize, (&'a mut [T], (&'a Vec<u32>, &'a Vec<u32>)));
    let finish = |(k, (ob, (up, down))): Job<'_, S::Out>| {
        let rows = ob.len() / nc;
        let a = k * rpb;
        let mut next = down.clone();
        let mut sc = Scratch::new(nc, p.mode);
        for lr in (0..rows).rev() {
            let off = (lr + 1) as u32;
            let orow = &mut ob[lr * nc..(lr + 1) * nc];
            for ((nx, gl), &u) in next.iter_mut().zip(orow.iter()).zip(up.iter()) {
                *nx = gl.get().min(u.wrapping_add(off)).min(nx.wrapping_add(1));
            }
            sink.write_row(mask, nr, a + lr, &next, orow, p, &mut sc);
        }
    };
    #[cfg(feature = "parallel")]
    {
        if blocks > 1 {
            use rayon::prelude::*;
            g.par_chunks_mut(chunk)
                .zip(ups.par_iter().zip(downs.par_iter()))
                .enumerate()
                .for_each(finish);
            return;
        }
    }
    g.chunks_mut(chunk)
        .zip(ups.iter().zip(downs.iter()))
        .enumerate()
        .for_each(finish);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn run_sq(mask: &[bool], nr: usize, nc: usize, outside: bool, blocks: usize) -> Vec<f64> {
        run_mode(mask, nr, nc, outside, blocks, Mode::Auto)
    }

    fn run_mode(
        mask: &[bool],
        nr: usize,
        nc: usize,
        outside: bool,
        blocks: usize,
        mode: Mode,
    ) -> Vec<f64> {
        let mut p = Params::new(1.0, 1.0, outside);
        p.mode = mode;
        let mut out = vec![0.0; nr * nc];
        let rows = MaskRows {
            data: mask,
            stride: nc,
        };
        run(rows, nr, nc, &p, blocks, &SqSink, &mut out);
        out
    }

    /// The segments a row's envelope reports, in order (one-pixel runs of `own` included).
    #[derive(Default, Debug, PartialEq)]
    struct Recorded(Vec<(u8, usize, usize, i64, u64)>);

    impl Segments for Recorded {
        fn zeros(&mut self, x0: usize, x1: usize) {
            self.0.push((0, x0, x1, 0, 0));
        }
        fn segment(&mut self, x0: usize, x1: usize, s: i64, f: f64) {
            self.0.push((1, x0, x1, s, f.to_bits()));
        }
        fn none(&mut self, x0: usize, x1: usize) {
            self.0.push((2, x0, x1, 0, 0));
        }
    }

    proptest! {
        /// Leaving out the candidates `push_run` rejects changes no segment of a row's
        /// envelope (which candidate owns each pixel, ties included), in both integer
        /// arithmetics and both border modes. Rows of deep columns over wide runs are where
        /// most candidates are rejected.
        #[test]
        fn rejected_candidates_are_never_on_the_envelope(
            n in 1usize..80, depth in 1u32..60, zeros in 0.0f64..0.3, none in 0.0f64..0.2,
            seed in any::<u64>(), outside in any::<bool>(), wide in any::<bool>(),
        ) {
            let mut st = seed | 1;
            let mut next = || {
                st ^= st << 13; st ^= st >> 7; st ^= st << 17;
                (st >> 11) as f64 / (1u64 << 53) as f64
            };
            let g: Vec<u32> = (0..n).map(|_| {
                let t = next();
                if t < zeros {
                    0
                } else if t < zeros + none {
                    BIG + 1
                } else if wide {
                    depth - (next() * f64::from(depth).min(4.0)) as u32
                } else {
                    1 + (next() * f64::from(depth)) as u32
                }
            }).collect();
            for mode in [Mode::Int64, Mode::Int128] {
                let mut with = Params::new(1.0, 1.0, outside);
                with.mode = mode;
                let without = Params { prune: false, ..with };
                let (mut a, mut b) = (Recorded::default(), Recorded::default());
                row_pass(&g, &with, &mut Scratch::new(n, mode), &mut a);
                row_pass(&g, &without, &mut Scratch::new(n, mode), &mut b);
                prop_assert_eq!(&a, &b);
            }
        }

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
            prop_assert_eq!(&one, &many);
            // The three arithmetics agree exactly for unit spacing at these sizes.
            prop_assert_eq!(&one, &run_mode(&mask, nr, nc, outside, 1, Mode::Int128));
            prop_assert_eq!(&one, &run_mode(&mask, nr, nc, outside, 1, Mode::Float));
        }
    }
}
