//! The row sinks of the EDT's second pass: distances (`f32`), squared distances (`f64`) and the
//! feature transform.

use super::*;

/// Writes `sqrt(d²)` rounded to `f32`.
pub(crate) struct DistSink;

pub(super) struct DistRow<'a> {
    out: &'a mut [f32],
    wc: f64,
    /// Unit spacing with integer heights (the integer modes): squared distances below 2²⁴ are
    /// exact in `f32`, and `f32`'s correctly rounded square root of them is the `f64` square
    /// root rounded to `f32` (double rounding is innocuous for the square root from 53 to 24
    /// bits), so such segments are computed in `f32`, four lanes at a time.
    unit: bool,
}

/// 2²⁴: the integers below it are exact in `f32`.
pub(super) const F32_EXACT: f64 = 16_777_216.0;

impl Segments for DistRow<'_> {
    #[inline(always)]
    fn zeros(&mut self, x0: usize, x1: usize) {
        if let Some(o) = self.out.get_mut(x0..x1) {
            o.fill(0.0);
        }
    }
    #[inline(always)]
    fn segment(&mut self, x0: usize, x1: usize, s: i64, f: f64) {
        let wc = self.wc;
        // Whole groups of 8 (vector width), running past x1 into pixels that a later segment
        // or run of this row overwrites (`row_pass` reports them left to right), except at
        // the row's end.
        let padded = (x1 + 7 - x0) / 8 * 8;
        let x1p = (x0 + padded).min(self.out.len()).max(x1);
        if let Some(o) = self.out.get_mut(x0..x1p) {
            let (d0, d1) = (x0 as i64 - s, x1p as i64 - 1 - s);
            let dmax = d0.unsigned_abs().max(d1.unsigned_abs()) as f64;
            if self.unit && dmax * dmax + f < F32_EXACT {
                // every d² + f below 2²⁴: exact in f32 (so is every d, j and d0 + j)
                let (d0, f) = (d0 as i32, f as f32);
                for (j, v) in (0i32..).zip(o.iter_mut()) {
                    let d = (d0 + j) as f32;
                    *v = (d * d + f).sqrt();
                }
            } else if let Some(o) = o.get_mut(..x1 - x0) {
                let d0 = d0 as f64;
                for (j, v) in o.iter_mut().enumerate() {
                    let d = d0 + j as f64;
                    *v = (d * d * wc + f).sqrt() as f32;
                }
            }
        }
    }
    #[inline(always)]
    fn none(&mut self, x0: usize, x1: usize) {
        if let Some(o) = self.out.get_mut(x0..x1) {
            o.fill(f32::INFINITY);
        }
    }
    #[inline(always)]
    fn own(&mut self, x0: usize, x1: usize, g: &[u32], p: &Params) {
        if let (Some(o), Some(g)) = (self.out.get_mut(x0..x1), g.get(x0..x1)) {
            if self.unit {
                // √(g²) = g exactly, as `segment` computes it in f32 (g² < 2²⁴) or f64, for
                // every g below 2²⁴ (integers there are exact in f32)
                for (v, &gv) in o.iter_mut().zip(g) {
                    *v = if gv < 1 << 24 {
                        gv as f32
                    } else {
                        own_height(gv, p).sqrt() as f32
                    };
                }
            } else {
                // `segment`'s f64 path at d = 0
                for (v, &gv) in o.iter_mut().zip(g) {
                    *v = own_height(gv, p).sqrt() as f32;
                }
            }
        }
    }
}

impl RowSink for DistSink {
    type Out = f32;
    const BACKGROUND_IS_CONSTANT: bool = true;
    #[inline]
    fn write_row(
        &self,
        _mask: MaskRows<'_>,
        _nr: usize,
        _r: usize,
        g: &[u32],
        out: &mut [f32],
        p: &Params,
        sc: &mut Scratch,
    ) {
        row_pass(
            g,
            p,
            sc,
            &mut DistRow {
                out,
                wc: p.wc,
                unit: matches!(p.mode, Mode::Int64 | Mode::Int128),
            },
        );
    }
}

/// Writes the squared distance as `f64`.
pub(crate) struct SqSink;

pub(super) struct SqRow<'a> {
    out: &'a mut [f64],
    wc: f64,
}

impl Segments for SqRow<'_> {
    #[inline(always)]
    fn zeros(&mut self, x0: usize, x1: usize) {
        if let Some(o) = self.out.get_mut(x0..x1) {
            o.fill(0.0);
        }
    }
    #[inline(always)]
    fn segment(&mut self, x0: usize, x1: usize, s: i64, f: f64) {
        let wc = self.wc;
        if let Some(o) = self.out.get_mut(x0..x1) {
            let d0 = (x0 as i64 - s) as f64;
            for (j, v) in o.iter_mut().enumerate() {
                let d = d0 + j as f64;
                *v = d * d * wc + f;
            }
        }
    }
    #[inline(always)]
    fn none(&mut self, x0: usize, x1: usize) {
        if let Some(o) = self.out.get_mut(x0..x1) {
            o.fill(f64::INFINITY);
        }
    }
}

impl RowSink for SqSink {
    type Out = f64;
    const BACKGROUND_IS_CONSTANT: bool = true;
    #[inline]
    fn write_row(
        &self,
        _mask: MaskRows<'_>,
        _nr: usize,
        _r: usize,
        g: &[u32],
        out: &mut [f64],
        p: &Params,
        sc: &mut Scratch,
    ) {
        row_pass(g, p, sc, &mut SqRow { out, wc: p.wc });
    }
}

/// Writes the `(row, col)` of the nearest background pixel (requires `outside == false` and at
/// least one background pixel).
pub(crate) struct FeatureSink;

pub(super) struct FeatureRow<'a> {
    out: &'a mut [[u32; 2]],
    mask: MaskRows<'a>,
    g: &'a [u32],
    nr: usize,
    r: usize,
}

impl Segments for FeatureRow<'_> {
    fn zeros(&mut self, x0: usize, x1: usize) {
        let r = self.r as u32;
        if let Some(o) = self.out.get_mut(x0..x1) {
            for (x, v) in (x0..x1).zip(o) {
                *v = [r, x as u32];
            }
        }
    }
    fn segment(&mut self, x0: usize, x1: usize, s: i64, _f: f64) {
        let nc = self.g.len();
        let feature = if s < 0 || s as usize >= nc {
            [u32::MAX, u32::MAX]
        } else {
            let i = s as usize;
            let r = self.r;
            let gi = self.g[i] as usize;
            // The nearest background in column `i` is `gi` rows above or below.
            let above = r >= gi && !self.mask.row(r - gi, nc).get(i).copied().unwrap_or(true);
            let row = if above {
                r - gi
            } else {
                (r + gi).min(self.nr.saturating_sub(1))
            };
            [row as u32, i as u32]
        };
        if let Some(o) = self.out.get_mut(x0..x1) {
            o.fill(feature);
        }
    }
    fn none(&mut self, x0: usize, x1: usize) {
        if let Some(o) = self.out.get_mut(x0..x1) {
            o.fill([u32::MAX, u32::MAX]);
        }
    }
}

impl RowSink for FeatureSink {
    type Out = [u32; 2];
    // a background pixel points at itself
    const BACKGROUND_IS_CONSTANT: bool = false;
    fn write_row(
        &self,
        mask: MaskRows<'_>,
        nr: usize,
        r: usize,
        g: &[u32],
        out: &mut [[u32; 2]],
        p: &Params,
        sc: &mut Scratch,
    ) {
        row_pass(
            g,
            p,
            sc,
            &mut FeatureRow {
                out,
                mask,
                g,
                nr,
                r,
            },
        );
    }
}
