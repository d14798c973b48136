//! Symmetry discovery: mirror axes and the order of rotation of a model's field `G`, scored by
//! the L1 distance between `G` and `G ∘ T`.
//!
//! Every isometry that maps `G` onto itself fixes its centroid, so the centre of rotation and
//! a point of every mirror axis is the centroid of `G` (exact, from the moments). `G` is
//! resampled on a polar grid around it (bilinear interpolation of a raster of `G`; `radii`
//! rings of samples one pixel or less apart, `angles` directions), and for a candidate
//! transform `T` the distance `D = ∫|G − G∘T| dA` is the polar quadrature
//! `Σ_i r_i Δr Δφ Σ_j |P_ij − P_i(T φ_j)|` (linear interpolation along each ring of samples).
//! Two figures come from it:
//!
//! * the **score** `1 − D / (2 ∫G)`, in `[0, 1]` (1: `G∘T = G`);
//! * the **displacement** `D / L` with `L` the length of the boundary `{G = level}`: for a
//!   boundary moved by `u(s)`, `∫|G − G∘T| ≈ ∮|u| ds`, so this is the mean distance in
//!   pixels between the boundary and its image. A symmetry is reported when it is at most
//!   [`SymmetryOptions::tolerance`] (default 1 px, the pipeline's default `--max-error`).
//!   Equivalently, the score threshold is `1 − tolerance · L / (2 ∫G)`.
//!
//! The rotation order is the largest `n ≤ max_order` whose rotations by `k·360°/n` all pass
//! (`k = 1 … n/2`: a near-circle of order 11 passes the rotation by 30° within 1 px, not
//! the one by 60°; orders whose squared difference, from the rings' spectra, already exceeds
//! twice the limit are not scored: `|G − G∘T| ≤ 1`, so it bounds the L1 distance); a
//! rotation by `360° / (max_order + ½)` passing means a continuous symmetry (a disc, an
//! annulus): reported as `continuous` with no order and no list of axes. Mirror axes: the
//! angles `θ` where the L2 correlation `Σ P(φ) P(2θ − φ)` peaks (all at once by FFT) are
//! refined by golden-section search on `D`; with rotation order `n` the axes are the best one
//! and its images by the rotations, `θ₀ + k·180°/n`, each scored on its own.

use nalgebra::Point2;
use ndarray::Array2;
use neusoga_areaspline::Grid;
use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;
use serde::Serialize;
use std::f64::consts::{PI, TAU};

use crate::ReasonError;

/// Options of [`symmetry`]. Defaults: tolerance 1 px, orders up to 32, 512 directions, at most
/// 192 rings of samples. Build with [`Default`] (also [`SymmetryOptions::DEFAULT`]) and the
/// `with_*` methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymmetryOptions {
    /// The largest mean boundary displacement (px) at which a transform counts as a symmetry.
    /// Default: 1.0.
    pub tolerance: f64,
    /// The highest rotation order tested. Default: 32.
    pub max_order: usize,
    /// Directions of the polar grid. Default: 512 (0.7° apart; the axes are refined between
    /// them).
    pub angles: usize,
    /// The most rings of samples of the polar grid (they are one raster step apart below
    /// this). Default: 192.
    pub max_radii: usize,
}

impl SymmetryOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        tolerance: 1.0,
        max_order: 32,
        angles: 512,
        max_radii: 192,
    };

    /// Sets [`SymmetryOptions::tolerance`].
    pub fn with_tolerance(mut self, px: f64) -> Self {
        self.tolerance = px;
        self
    }

    /// Sets [`SymmetryOptions::max_order`].
    pub fn with_max_order(mut self, n: usize) -> Self {
        self.max_order = n;
        self
    }

    /// Checks the ranges: tolerance positive and finite, `max_order ≥ 2`, `angles` 64 to
    /// 65 536, `max_radii` 8 to 65 536.
    pub fn validate(&self) -> Result<(), ReasonError> {
        let bad = ReasonError::out_of_range;
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return bad("tolerance", self.tolerance, "positive and finite (px)");
        }
        if self.max_order < 2 {
            return bad("max_order", self.max_order as f64, "at least 2");
        }
        if !(64..=65_536).contains(&self.angles) {
            return bad("angles", self.angles as f64, "64 to 65536");
        }
        if !(8..=65_536).contains(&self.max_radii) {
            return bad("max_radii", self.max_radii as f64, "8 to 65536");
        }
        Ok(())
    }
}

impl Default for SymmetryOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A mirror axis of `G`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reflection {
    /// The axis' direction in degrees in `[0, 180)`, from +x toward +y (y down).
    pub angle_deg: f64,
    /// A point of the axis: the centroid of `G`.
    pub point: [f64; 2],
    /// `1 − ∫|G − G∘T| / (2∫G)` (module docs).
    pub score: f64,
    /// `∫|G − G∘T|` over the boundary's length: the mean boundary displacement (px).
    pub displacement: f64,
}

/// The rotational symmetry of `G`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rotation {
    /// The order `n` (1: none); `None` when the symmetry is continuous.
    pub order: Option<usize>,
    /// The centre: the centroid of `G`.
    pub center: [f64; 2],
    /// The score of the rotation by `360°/n` (1 for order 1; for a continuous symmetry, that
    /// of the rotation by `360°/(max_order + ½)`).
    pub score: f64,
    /// The mean boundary displacement of that rotation (px; 0 for order 1).
    pub displacement: f64,
    /// Whether `G` is invariant under rotations by any angle (a disc, an annulus).
    pub continuous: bool,
}

/// The symmetries found ([`symmetry`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Symmetry {
    /// The mirror axes, by angle (empty for a continuous symmetry: every axis through the
    /// centre is one).
    pub reflections: Vec<Reflection>,
    /// The rotation.
    pub rotation: Rotation,
    /// Whether the symmetry is continuous (then `reflections` is empty and
    /// `rotation.order` is `None`).
    pub continuous: bool,
}

/// `G` resampled on a polar grid about a centre.
struct Polar {
    /// `radii × angles` samples, row `i` at radius `(i + ½) Δr`.
    p: Vec<f64>,
    /// `r_i Δr Δφ`, the area of each sample of row `i`.
    w: Vec<f64>,
    angles: usize,
    /// The rows that are not constant, outermost first (where the differences are).
    active: Vec<usize>,
    /// `∫G`, the scores' normalisation.
    mass: f64,
}

impl Polar {
    fn new(input: &FieldSamples<'_>, opts: &SymmetryOptions) -> Polar {
        let (raster, grid, c) = (input.raster, input.grid, input.centroid);
        let (gx1, gy1) = (
            grid.x0 + grid.dx * (grid.cols - 1) as f64,
            grid.y0 + grid.dy * (grid.rows - 1) as f64,
        );
        let corner = [
            (grid.x0, grid.y0),
            (gx1, grid.y0),
            (grid.x0, gy1),
            (gx1, gy1),
        ]
        .iter()
        .map(|&(x, y)| (x - c.x).hypot(y - c.y))
        .fold(0.0, f64::max);
        let r_in = input.band[0].clamp(0.0, corner);
        let r_out = input.band[1].clamp(r_in, corner);
        let step = grid.dx.min(grid.dy);
        let radii = (((r_out - r_in) / step).ceil() as usize).clamp(8, opts.max_radii);
        let dr = (r_out - r_in) / radii as f64;
        let angles = opts.angles;
        let dphi = TAU / angles as f64;
        let dirs: Vec<(f64, f64)> = (0..angles).map(|j| (j as f64 * dphi).sin_cos()).collect();
        let radius = |i: usize| r_in + (i as f64 + 0.5) * dr;
        let w: Vec<f64> = (0..radii).map(|i| radius(i) * dr * dphi).collect();
        let mut p = vec![0.0; radii * angles];
        // the samples are scattered over the raster (cache misses): one ring per task
        let fill = |(i, row): (usize, &mut [f64])| {
            let r = radius(i);
            for (v, &(s, co)) in row.iter_mut().zip(&dirs) {
                *v = bilinear(raster, grid, c.x + r * co, c.y + r * s);
            }
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            p.par_chunks_mut(angles).enumerate().for_each(fill);
        }
        #[cfg(not(feature = "parallel"))]
        p.chunks_mut(angles).enumerate().for_each(fill);
        let active = (0..radii)
            .rev()
            .filter(|&i| {
                let row = &p[i * angles..(i + 1) * angles];
                row.iter().any(|&v| v != row[0])
            })
            .collect();
        Polar {
            p,
            w,
            angles,
            active,
            mass: input.area,
        }
    }

    fn row(&self, i: usize) -> &[f64] {
        &self.p[i * self.angles..(i + 1) * self.angles]
    }

    /// `∫|G − G∘T|` for `T` mapping direction index `j` to `a·j + s` (`a = 1`: rotation by
    /// `s·Δφ`; `a = −1`: reflection about the axis at `s·Δφ/2`), stopping once above `stop`.
    /// Rings of samples that are constant (inside or outside everything) contribute nothing.
    fn distance(&self, a: f64, s: f64, stop: f64) -> f64 {
        let n = self.angles;
        let nf = n as f64;
        let map: Vec<(usize, usize, f64)> = (0..n)
            .map(|j| {
                let t = (a * j as f64 + s).rem_euclid(nf);
                let k = t.floor();
                let f = t - k;
                let k = (k as usize) % n;
                (k, (k + 1) % n, f)
            })
            .collect();
        let row_distance = |i: usize| {
            let row = self.row(i);
            let sum: f64 = row
                .iter()
                .zip(&map)
                .map(|(&v, &(k0, k1, f))| {
                    let u = row[k0] + f * (row[k1] - row[k0]);
                    (v - u).abs()
                })
                .sum();
            self.w[i] * sum
        };
        #[cfg(feature = "parallel")]
        if stop == f64::INFINITY {
            // every ring's sum on its own, added in order: the same bits on any thread count
            use rayon::prelude::*;
            let rows: Vec<f64> = self.active.par_iter().map(|&i| row_distance(i)).collect();
            return rows.iter().sum();
        }
        let mut d = 0.0;
        for &i in &self.active {
            d += row_distance(i);
            if d > stop {
                break;
            }
        }
        d
    }

    /// `S_m = Σ_i w_i |P̂_im|² / N` for the signed frequencies `m` of `0..N` (`m > N/2` read
    /// as `m − N`): by Parseval, rotating by `α` moves `Σ_m S_m · 4 sin²(mα/2)` of squared
    /// difference ([`Polar::rotation_l2`]).
    fn spectrum(&self) -> Vec<f64> {
        let n = self.angles;
        let fwd = FftPlanner::<f64>::new().plan_fft_forward(n);
        let mut acc = vec![0.0; n];
        let mut buf = vec![Complex64::new(0.0, 0.0); n];
        for &i in &self.active {
            for (b, &v) in buf.iter_mut().zip(self.row(i)) {
                *b = Complex64::new(v, 0.0);
            }
            fwd.process(&mut buf);
            for (a, b) in acc.iter_mut().zip(&buf) {
                *a += self.w[i] * b.norm_sqr() / n as f64;
            }
        }
        acc
    }

    /// `Σ_i w_i Σ_j (P_ij − P_i(φ_j + α))²` with band-limited interpolation, from the
    /// spectrum. Since `|G − G∘T| ≤ 1`, this is at most the L1 distance (up to the
    /// interpolation): a rotation whose L2 figure is well above the limit cannot pass.
    fn rotation_l2(spectrum: &[f64], alpha: f64) -> f64 {
        let n = spectrum.len();
        spectrum
            .iter()
            .enumerate()
            .map(|(m, &s)| {
                let f = if m > n / 2 {
                    m as f64 - n as f64
                } else {
                    m as f64
                };
                s * 4.0 * (0.5 * f * alpha).sin().powi(2)
            })
            .sum()
    }

    /// `Σ_i w_i Σ_j P_ij P_i,(s − j)` for every integer `s`: the L2 overlap of `G` with its
    /// reflection about the axis at `s·Δφ/2`, by FFT.
    fn reflection_overlaps(&self) -> Vec<f64> {
        let n = self.angles;
        let mut planner = FftPlanner::<f64>::new();
        let fwd = planner.plan_fft_forward(n);
        let inv = planner.plan_fft_inverse(n);
        let mut acc = vec![Complex64::new(0.0, 0.0); n];
        let mut buf = vec![Complex64::new(0.0, 0.0); n];
        for (i, &w) in self.w.iter().enumerate() {
            for (b, &v) in buf.iter_mut().zip(self.row(i)) {
                *b = Complex64::new(v, 0.0);
            }
            fwd.process(&mut buf);
            for (a, b) in acc.iter_mut().zip(&buf) {
                *a += b * b * w;
            }
        }
        inv.process(&mut acc);
        acc.iter().map(|z| z.re / n as f64).collect()
    }
}

/// `raster` (sampled on `grid`) at `(x, y)`, bilinear; 0 outside the grid.
fn bilinear(raster: &Array2<f64>, grid: &Grid, x: f64, y: f64) -> f64 {
    let u = (x - grid.x0) / grid.dx;
    let v = (y - grid.y0) / grid.dy;
    if !(u >= 0.0 && v >= 0.0) {
        return 0.0;
    }
    // u, v ≥ 0: truncation is the floor (without a libm call)
    let (c, r) = (u as usize, v as usize);
    if c + 1 >= grid.cols || r + 1 >= grid.rows {
        return 0.0;
    }
    let (fu, fv) = (u - c as f64, v - r as f64);
    let top = raster[[r, c]] + fu * (raster[[r, c + 1]] - raster[[r, c]]);
    let bot = raster[[r + 1, c]] + fu * (raster[[r + 1, c + 1]] - raster[[r + 1, c]]);
    top + fv * (bot - top)
}

/// What [`symmetry`] works on: `G` sampled, and what is known of it.
#[derive(Debug, Clone, Copy)]
pub struct FieldSamples<'a> {
    /// `G` sampled on `grid` (`[row, col]`); outside the grid `G` is taken as 0.
    pub raster: &'a Array2<f64>,
    /// The raster's grid.
    pub grid: &'a Grid,
    /// The centroid of `G`: the centre of every symmetry.
    pub centroid: Point2<f64>,
    /// `∫G`, the scores' normalisation.
    pub area: f64,
    /// The length of the boundary `{G = level}`, the displacements' normalisation.
    pub perimeter: f64,
    /// Radii `[inner, outer]` about the centroid beyond which every circle has a constant `G`
    /// (no edge within the kernel's reach); `[0, f64::INFINITY]` when not known. Only the
    /// annulus between them is resampled.
    pub band: [f64; 2],
}

/// The symmetries of `G` from its samples (module docs).
pub fn symmetry(input: &FieldSamples<'_>, opts: &SymmetryOptions) -> Result<Symmetry, ReasonError> {
    opts.validate()?;
    let polar = Polar::new(input, opts);
    let judge = Judge {
        polar: &polar,
        perimeter: input.perimeter.max(f64::MIN_POSITIVE),
        tolerance: opts.tolerance,
    };
    let center = [input.centroid.x, input.centroid.y];
    let rotation = judge.rotation(opts.max_order, center);
    if rotation.continuous {
        return Ok(Symmetry {
            reflections: Vec::new(),
            rotation,
            continuous: true,
        });
    }
    let reflections = judge.reflections(rotation.order.unwrap_or(1), center);
    Ok(Symmetry {
        reflections,
        rotation,
        continuous: false,
    })
}

/// Scores transforms on the polar grid.
struct Judge<'a> {
    polar: &'a Polar,
    perimeter: f64,
    tolerance: f64,
}

impl Judge<'_> {
    /// `(score, displacement, passes)` of the transform `j ↦ a·j + s`.
    fn judge(&self, a: f64, s: f64) -> (f64, f64, bool) {
        let limit = self.tolerance * self.perimeter;
        // past twice the limit the exact figure does not matter; the score is then a bound
        let d = self.polar.distance(a, s, 2.0 * limit);
        let score = (1.0 - d / (2.0 * self.polar.mass)).clamp(0.0, 1.0);
        (score, d / self.perimeter, d <= limit)
    }

    fn rotation(&self, max_order: usize, center: [f64; 2]) -> Rotation {
        let per_radian = self.polar.angles as f64 / TAU;
        let (score, displacement, pass) =
            self.judge(1.0, TAU / (max_order as f64 + 0.5) * per_radian);
        if pass {
            return Rotation {
                order: None,
                center,
                score,
                displacement,
                continuous: true,
            };
        }
        let spectrum = self.polar.spectrum();
        // the L2 screen: twice the limit leaves room for the interpolations' difference
        let hopeless = |alpha: f64| {
            Polar::rotation_l2(&spectrum, alpha) > 2.0 * self.tolerance * self.perimeter
        };
        for n in (2..=max_order).rev() {
            if hopeless(TAU / n as f64) {
                continue;
            }
            let (score, displacement, pass) = self.judge(1.0, TAU / n as f64 * per_radian);
            // order n means every rotation by k·360°/n: a near-circle of order n − 1 passes
            // k = 1 of order n (a 1° slip), not k = 2 or n/2
            let group =
                || (2..=n / 2).all(|k| self.judge(1.0, TAU * k as f64 / n as f64 * per_radian).2);
            if pass && group() {
                return Rotation {
                    order: Some(n),
                    center,
                    score,
                    displacement,
                    continuous: false,
                };
            }
        }
        Rotation {
            order: Some(1),
            center,
            score: 1.0,
            displacement: 0.0,
            continuous: false,
        }
    }

    /// The best mirror axis and, with rotation order `n`, its `n − 1` images; those that pass.
    fn reflections(&self, order: usize, center: [f64; 2]) -> Vec<Reflection> {
        let Some(s0) = self.best_axis() else {
            return Vec::new();
        };
        let per_half_turn = self.polar.angles as f64; // s units per 180° of axis angle
        let mut out: Vec<Reflection> = (0..order)
            .filter_map(|k| {
                let s = s0 + 2.0 * k as f64 * per_half_turn / (2.0 * order as f64);
                let (score, displacement, pass) = self.judge(-1.0, s);
                pass.then(|| Reflection {
                    angle_deg: crate::angle_deg(s * PI / self.polar.angles as f64),
                    point: center,
                    score,
                    displacement,
                })
            })
            .collect();
        out.sort_by(|a, b| a.angle_deg.total_cmp(&b.angle_deg));
        out
    }

    /// The reflection parameter `s` (axis at `s·Δφ/2`) of least L1 distance among the
    /// strongest peaks of the L2 overlap, refined by golden-section search; `None` when even
    /// that peak is more than twice the tolerance away (no refinement can make it pass).
    fn best_axis(&self) -> Option<f64> {
        const CANDIDATES: usize = 3;
        let overlap = self.polar.reflection_overlaps();
        let n = overlap.len();
        let mut peaks: Vec<usize> = (0..n)
            .filter(|&s| {
                let v = overlap[s];
                v >= overlap[(s + n - 1) % n] && v > overlap[(s + 1) % n]
            })
            .collect();
        peaks.sort_by(|&a, &b| overlap[b].total_cmp(&overlap[a]));
        let stop = 2.0 * self.tolerance * self.perimeter;
        let (s, d) = peaks
            .into_iter()
            .take(CANDIDATES)
            .map(|s| (s as f64, self.polar.distance(-1.0, s as f64, stop)))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        (d <= stop).then(|| self.refine(s).0)
    }

    /// Golden-section search of the reflection distance on `[s − 1, s + 1]`.
    fn refine(&self, s: f64) -> (f64, f64) {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let f = |s: f64| self.polar.distance(-1.0, s, f64::INFINITY);
        let (mut lo, mut hi) = (s - 1.0, s + 1.0);
        let mut x1 = hi - g * (hi - lo);
        let mut x2 = lo + g * (hi - lo);
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..9 {
            if f1 <= f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - g * (hi - lo);
                f1 = f(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + g * (hi - lo);
                f2 = f(x2);
            }
        }
        if f1 <= f2 {
            (x1, f1)
        } else {
            (x2, f2)
        }
    }
}
