//! Arc-length resampling, periodic Gaussian smoothing and the paper's coarse/fine fusion.

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::Point2;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};

use crate::error::{check_nonneg, check_points, check_positive, GeomError};

/// The Gaussian is truncated at `TRUNCATE · σ` samples, where its weight is below `e^{-32}` ≈
/// 1.3·10⁻¹⁴ of the peak: far below f64 round-off of the sums involved.
pub const TRUNCATE: f64 = 8.0;

/// Kernels with more taps than this (`2⌈8σ⌉ + 1`) are applied by FFT in [`smooth_closed`].
pub const DIRECT_MAX_TAPS: usize = 97;

/// Resamples a closed ring at (about) `spacing` px of arc length.
///
/// The ring is treated as the closed polygon through its points. The output has
/// `n = max(3, round(L / spacing))` points at equal arc-length steps `L / n` starting at
/// `ring[0]`, where `L` is the perimeter (so the actual spacing is within a factor
/// `1 ± spacing / (2L)` of the requested one).
///
/// Errors: fewer than 2 points, non-finite coordinates, `spacing` not finite and positive, zero
/// perimeter.
pub fn resample_closed(ring: &[Point2<f64>], spacing: f64) -> Result<Vec<Point2<f64>>, GeomError> {
    check_points(ring, "ring", 2)?;
    check_positive("resample_spacing", spacing)?;
    let len = crate::ring_length(ring, true);
    if len <= 0.0 {
        return Err(GeomError::ZeroLength {
            what: "ring",
            len: ring.len(),
        });
    }
    let n = ((len / spacing).round() as usize).max(3);
    Ok(walk(ring, true, len, n, false))
}

/// Resamples an open arc at (about) `spacing` px, keeping both end points exactly.
///
/// The output has `n + 1` points, `n = max(1, round(L / spacing))`, at equal arc-length steps.
/// Errors as for [`resample_closed`].
pub fn resample_open(arc: &[Point2<f64>], spacing: f64) -> Result<Vec<Point2<f64>>, GeomError> {
    check_points(arc, "arc", 2)?;
    check_positive("resample_spacing", spacing)?;
    let len = crate::ring_length(arc, false);
    if len <= 0.0 {
        return Err(GeomError::ZeroLength {
            what: "arc",
            len: arc.len(),
        });
    }
    let n = ((len / spacing).round() as usize).max(1);
    let mut out = walk(arc, false, len, n, true);
    if let (Some(last), Some(end)) = (out.last_mut(), arc.last()) {
        *last = *end;
    }
    Ok(out)
}

fn walk(
    pts: &[Point2<f64>],
    closed: bool,
    len: f64,
    n: usize,
    include_end: bool,
) -> Vec<Point2<f64>> {
    let step = len / n as f64;
    let m = pts.len();
    let segs = if closed { m } else { m - 1 };
    let mut out = Vec::with_capacity(n + 1);
    let total = if include_end { n + 1 } else { n };
    let mut seg = 0usize;
    let mut seg_start = 0.0f64; // arc length at the start of `seg`
    let mut seg_len = (pts[1 % m] - pts[0]).norm();
    for k in 0..total {
        let s = k as f64 * step;
        while seg + 1 < segs && seg_start + seg_len < s {
            seg_start += seg_len;
            seg += 1;
            seg_len = (pts[(seg + 1) % m] - pts[seg]).norm();
        }
        let a = pts[seg];
        let b = pts[(seg + 1) % m];
        let t = if seg_len > 0.0 {
            ((s - seg_start) / seg_len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(a + (b - a) * t);
    }
    out
}

/// Normalised, folded (periodic, length `n`) sampled Gaussian of standard deviation `sigma`
/// samples: `k[j] = Σ_{i ≡ j mod n, |i| ≤ ⌈8σ⌉} exp(−i²/2σ²) / Σ_{|i| ≤ ⌈8σ⌉} exp(−i²/2σ²)`.
fn folded_kernel(sigma: f64, n: usize) -> Vec<f64> {
    let mut k = vec![0.0; n];
    if sigma <= 0.0 {
        k[0] = 1.0;
        return k;
    }
    let r = (TRUNCATE * sigma).ceil() as i64;
    let mut total = 0.0;
    let nn = n as i64;
    for i in -r..=r {
        let v = (-((i * i) as f64) / (2.0 * sigma * sigma)).exp();
        total += v;
        k[i.rem_euclid(nn) as usize] += v;
    }
    for v in &mut k {
        *v /= total;
    }
    k
}

fn half_kernel(sigma: f64) -> Vec<f64> {
    let r = (TRUNCATE * sigma).ceil() as usize;
    let mut w: Vec<f64> = (0..=r)
        .map(|i| (-((i * i) as f64) / (2.0 * sigma * sigma)).exp())
        .collect();
    let total = w[0] + 2.0 * w[1..].iter().sum::<f64>();
    for v in &mut w {
        *v /= total;
    }
    w
}

fn taps(sigma: f64) -> usize {
    if sigma <= 0.0 {
        1
    } else {
        2 * (TRUNCATE * sigma).ceil() as usize + 1
    }
}

/// Periodic convolution of a complex signal (x + iy) with the sampled Gaussian, direct sum.
pub(crate) fn conv_direct(s: &[Complex64], sigma: f64) -> Vec<Complex64> {
    let n = s.len();
    if sigma <= 0.0 || n == 0 {
        return s.to_vec();
    }
    let r = (TRUNCATE * sigma).ceil() as usize;
    if 2 * r + 1 > n {
        let k = folded_kernel(sigma, n);
        return (0..n)
            .map(|i| {
                let mut acc = Complex64::new(0.0, 0.0);
                for (j, kj) in k.iter().enumerate() {
                    // k is symmetric, so s[i - j] and s[i + j] are interchangeable.
                    acc += s[(i + n - j) % n] * *kj;
                }
                acc
            })
            .collect();
    }
    let w = half_kernel(sigma);
    // Periodic extension by r samples on both sides, as separate x and y arrays so that the tap
    // loop below runs over contiguous f64 (vectorised).
    let m = n + 2 * r;
    let mut xs = Vec::with_capacity(m);
    let mut ys = Vec::with_capacity(m);
    for c in s[n - r..].iter().chain(s).chain(&s[..r]) {
        xs.push(c.re);
        ys.push(c.im);
    }
    let mut ox: Vec<f64> = xs[r..r + n].iter().map(|v| v * w[0]).collect();
    let mut oy: Vec<f64> = ys[r..r + n].iter().map(|v| v * w[0]).collect();
    for (j, &wj) in w.iter().enumerate().skip(1) {
        let (xl, xr) = (&xs[r - j..r - j + n], &xs[r + j..r + j + n]);
        for ((o, a), b) in ox.iter_mut().zip(xl).zip(xr) {
            *o += (a + b) * wj;
        }
        let (yl, yr) = (&ys[r - j..r - j + n], &ys[r + j..r + j + n]);
        for ((o, a), b) in oy.iter_mut().zip(yl).zip(yr) {
            *o += (a + b) * wj;
        }
    }
    ox.into_iter()
        .zip(oy)
        .map(|(x, y)| Complex64::new(x, y))
        .collect()
}

/// Forward and inverse plans of one length.
type Plans = (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>);

thread_local! {
    /// This thread's plans by length.
    static PLANS: RefCell<HashMap<usize, Plans>> = RefCell::new(HashMap::new());
}

/// The forward and inverse FFT plans of length `n`, each length planned by a fresh planner.
///
/// A planner that has planned other lengths may build another algorithm for the same length
/// (rustfft reuses what it has cached: seen for n = 7776), whose results differ in the last
/// bits. With one planner per thread, a ring's fusion would then depend on which rings its
/// thread had fused before, and stage G's output on the scheduling. Planning every length
/// afresh makes the plans, and so the fusion, a function of the length alone.
fn plans(n: usize) -> Plans {
    PLANS.with(|cache| {
        cache
            .borrow_mut()
            .entry(n)
            .or_insert_with(|| {
                let mut p = FftPlanner::new();
                (p.plan_fft_forward(n), p.plan_fft_inverse(n))
            })
            .clone()
    })
}

/// Spectrum of a signal, for applying several kernels to it.
pub(crate) struct Spectrum {
    data: Vec<Complex64>,
    inverse: Arc<dyn Fft<f64>>,
}

impl Spectrum {
    pub(crate) fn new(s: &[Complex64]) -> Self {
        let (fwd, inverse) = plans(s.len());
        let mut data = s.to_vec();
        fwd.process(&mut data);
        Spectrum { data, inverse }
    }

    /// Periodic convolution with the folded Gaussian of `sigma` samples.
    pub(crate) fn convolve(&self, sigma: f64) -> Vec<Complex64> {
        let n = self.data.len();
        let k: Vec<f64> = if sigma >= 0.5 {
            gaussian_spectrum(sigma, n)
        } else {
            let mut k: Vec<Complex64> = folded_kernel(sigma, n)
                .into_iter()
                .map(|v| Complex64::new(v, 0.0))
                .collect();
            let (fwd, _) = plans(n);
            fwd.process(&mut k);
            k.into_iter().map(|c| c.re).collect()
        };
        let scale = 1.0 / n as f64;
        let mut out: Vec<Complex64> = self
            .data
            .iter()
            .zip(&k)
            .map(|(a, b)| a * (b * scale))
            .collect();
        self.inverse.process(&mut out);
        out
    }
}

/// DFT of the periodically wrapped, normalised sampled Gaussian, in closed form by Poisson
/// summation: `H[j] = Σ_m exp(−2π²σ²(j/n − m)²) / Σ_m exp(−2π²σ²m²)`. It differs from the DFT of
/// the kernel truncated at `8σ` by less than `e^{-32}` (relative), i.e. the same convolution as
/// the direct sum to round-off.
fn gaussian_spectrum(sigma: f64, n: usize) -> Vec<f64> {
    let c = 2.0 * std::f64::consts::PI * std::f64::consts::PI * sigma * sigma;
    let mmax = (40.0 / c).sqrt().ceil() as i64 + 1;
    let norm: f64 = (-mmax..=mmax).map(|m| (-c * (m * m) as f64).exp()).sum();
    (0..n)
        .map(|j| {
            let f = j as f64 / n as f64;
            let s: f64 = (-mmax..=mmax + 1)
                .map(|m| {
                    let e = c * (f - m as f64).powi(2);
                    if e > 45.0 {
                        0.0
                    } else {
                        (-e).exp()
                    }
                })
                .sum();
            s / norm
        })
        .collect()
}

/// Periodic Gaussian convolution, choosing the direct sum or the FFT by kernel size.
pub(crate) fn conv(s: &[Complex64], sigma: f64) -> Vec<Complex64> {
    if taps(sigma) <= DIRECT_MAX_TAPS || s.len() < 8 {
        conv_direct(s, sigma)
    } else {
        Spectrum::new(s).convolve(sigma)
    }
}

fn to_complex(ring: &[Point2<f64>]) -> Vec<Complex64> {
    ring.iter().map(|p| Complex64::new(p.x, p.y)).collect()
}

fn to_points(s: &[Complex64]) -> Vec<Point2<f64>> {
    s.iter().map(|c| Point2::new(c.re, c.im)).collect()
}

/// Gaussian smoothing of a closed ring, periodic in the point index.
///
/// `sigma` is in **samples** (point indices): on a ring resampled at spacing `s` px it is
/// `σ_px / s`. The kernel is the sampled Gaussian `exp(−i²/2σ²)`, truncated at `|i| ≤ ⌈8σ⌉`,
/// normalised to sum 1 and wrapped around the ring (so any σ works, even σ larger than the ring:
/// the result tends to the centroid). `sigma = 0` returns the ring unchanged. Kernels of up to
/// [`DIRECT_MAX_TAPS`] taps are applied by direct summation, longer ones by FFT (`O(N log N)`);
/// both compute the same convolution (see [`smooth_closed_direct`], [`smooth_closed_fft`]).
///
/// Errors: fewer than 1 point, non-finite coordinates, `sigma` negative or not finite.
pub fn smooth_closed(ring: &[Point2<f64>], sigma: f64) -> Result<Vec<Point2<f64>>, GeomError> {
    check_points(ring, "ring", 1)?;
    check_nonneg("sigma", sigma)?;
    Ok(to_points(&conv(&to_complex(ring), sigma)))
}

/// [`smooth_closed`] by direct summation only (`O(N σ)`).
pub fn smooth_closed_direct(
    ring: &[Point2<f64>],
    sigma: f64,
) -> Result<Vec<Point2<f64>>, GeomError> {
    check_points(ring, "ring", 1)?;
    check_nonneg("sigma", sigma)?;
    Ok(to_points(&conv_direct(&to_complex(ring), sigma)))
}

/// [`smooth_closed`] by FFT only (`O(N log N)` for any σ).
pub fn smooth_closed_fft(ring: &[Point2<f64>], sigma: f64) -> Result<Vec<Point2<f64>>, GeomError> {
    check_points(ring, "ring", 1)?;
    check_nonneg("sigma", sigma)?;
    if sigma == 0.0 {
        return Ok(ring.to_vec());
    }
    Ok(to_points(&Spectrum::new(&to_complex(ring)).convolve(sigma)))
}

/// Gaussian smoothing of an open arc with both end points held fixed.
///
/// The arc minus the straight line through its end points is extended by point reflection about
/// both ends (an odd, periodic signal of period `2(n − 1)`), smoothed periodically as in
/// [`smooth_closed`], and the line added back. A symmetric kernel maps odd signals to odd signals,
/// so the end points stay exactly where they are, and straight arcs stay straight.
pub fn smooth_open_fixed(arc: &[Point2<f64>], sigma: f64) -> Result<Vec<Point2<f64>>, GeomError> {
    check_points(arc, "arc", 2)?;
    check_nonneg("sigma", sigma)?;
    let (ext, line) = odd_extension(arc);
    let sm = conv(&ext, sigma);
    Ok(from_odd(&sm, &line, arc))
}

/// Odd periodic extension of `arc − line(arc)`; returns it and the line samples.
fn odd_extension(arc: &[Point2<f64>]) -> (Vec<Complex64>, Vec<Complex64>) {
    let n = arc.len();
    let a = Complex64::new(arc[0].x, arc[0].y);
    let b = Complex64::new(arc[n - 1].x, arc[n - 1].y);
    let line: Vec<Complex64> = (0..n)
        .map(|i| a + (b - a) * (i as f64 / (n - 1) as f64))
        .collect();
    let q: Vec<Complex64> = arc
        .iter()
        .zip(&line)
        .map(|(p, l)| Complex64::new(p.x, p.y) - l)
        .collect();
    let mut ext = q.clone();
    for i in (1..n - 1).rev() {
        ext.push(-q[i]);
    }
    (ext, line)
}

fn from_odd(sm: &[Complex64], line: &[Complex64], arc: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let n = arc.len();
    let mut out: Vec<Point2<f64>> = (0..n)
        .map(|i| Point2::new(sm[i].re + line[i].re, sm[i].im + line[i].im))
        .collect();
    out[0] = arc[0];
    out[n - 1] = arc[n - 1];
    out
}

/// Parameters of the paper's coarse/fine scale-space fusion (DESIGN §4, Geometry).
///
/// Defaults are the paper's preset (`σ_c = 6`, `σ_f = 1.5`, `τ = 2`, `σ_w = 3`), chosen there for
/// 512² canvases. The pipeline's error-bounded mode sets `tau` from a maximum boundary error.
/// Build with [`Default`] (also [`FusionOptions::DEFAULT`]) and the `with_*` builder methods.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FusionOptions {
    /// σ_c: coarse Gaussian, px of arc length. Default: 6.0.
    pub sigma_coarse: f64,
    /// σ_f: fine Gaussian, px of arc length. Default: 1.5.
    pub sigma_fine: f64,
    /// τ: where `ε(t) = |C_coarse − C_fine| > τ` (px) the contour is marked as detail.
    /// Default: 2.0.
    pub tau: f64,
    /// σ_w: Gaussian smoothing of the detail mask `M(t)`, in samples. Default: 3.0.
    pub sigma_weight: f64,
}

impl Default for FusionOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl FusionOptions {
    /// The paper's preset, as a constant.
    pub const DEFAULT: Self = Self {
        sigma_coarse: 6.0,
        sigma_fine: 1.5,
        tau: 2.0,
        sigma_weight: 3.0,
    };

    /// Sets [`FusionOptions::sigma_coarse`].
    pub fn with_sigma_coarse(mut self, value: f64) -> Self {
        self.sigma_coarse = value;
        self
    }

    /// Sets [`FusionOptions::sigma_fine`].
    pub fn with_sigma_fine(mut self, value: f64) -> Self {
        self.sigma_fine = value;
        self
    }

    /// Sets [`FusionOptions::tau`].
    pub fn with_tau(mut self, value: f64) -> Self {
        self.tau = value;
        self
    }

    /// Sets [`FusionOptions::sigma_weight`].
    pub fn with_sigma_weight(mut self, value: f64) -> Self {
        self.sigma_weight = value;
        self
    }

    /// Checks every field (all finite and ≥ 0).
    pub fn validate(&self) -> Result<(), GeomError> {
        check_nonneg("fusion.sigma_coarse", self.sigma_coarse)?;
        check_nonneg("fusion.sigma_fine", self.sigma_fine)?;
        check_nonneg("fusion.tau", self.tau)?;
        check_nonneg("fusion.sigma_weight", self.sigma_weight)
    }
}

/// Result of [`fuse`]: every curve has one point per input sample, index-aligned.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fusion {
    /// `C_coarse = G_σc * C`.
    pub coarse: Vec<Point2<f64>>,
    /// `C_fine = G_σf * C`.
    pub fine: Vec<Point2<f64>>,
    /// `ε(t) = |C_coarse(t) − C_fine(t)|`, px.
    pub deviation: Vec<f64>,
    /// `M(t) = [ε(t) > τ]`.
    pub detail: Vec<bool>,
    /// `W = G_σw * M`, clamped to [0, 1].
    pub weight: Vec<f64>,
    /// `C_hybrid = (1 − W) C_coarse + W C_fine`.
    pub hybrid: Vec<Point2<f64>>,
}

/// The paper's adaptive coarse/fine fusion of a closed, uniformly sampled ring.
///
/// The ring should be resampled first ([`resample_closed`]); σ_c and σ_f are converted from px to
/// samples with the ring's mean spacing (perimeter / number of points), σ_w is in samples.
///
/// ```
/// use nalgebra::Point2;
/// use neusoga_scalespace::{fuse, resample_closed, FusionOptions};
/// let square = [Point2::new(0.0, 0.0), Point2::new(40.0, 0.0), Point2::new(40.0, 40.0), Point2::new(0.0, 40.0)];
/// let ring = resample_closed(&square, 1.0).unwrap();
/// let f = fuse(&ring, &FusionOptions::default()).unwrap();
/// assert_eq!(f.hybrid.len(), ring.len());
/// // the corners are detail: there the hybrid follows the fine curve
/// assert!(f.detail.iter().any(|&m| m));
/// ```
pub fn fuse(ring: &[Point2<f64>], opts: &FusionOptions) -> Result<Fusion, GeomError> {
    check_points(ring, "ring", 3)?;
    opts.validate()?;
    let len = crate::ring_length(ring, true);
    if len <= 0.0 {
        return Err(GeomError::ZeroLength {
            what: "ring",
            len: ring.len(),
        });
    }
    let spacing = len / ring.len() as f64;
    let s = to_complex(ring);
    let (coarse, fine) = two_scales(&s, opts.sigma_coarse / spacing, opts.sigma_fine / spacing);
    let f = blend(coarse, fine, opts);
    Ok(to_fusion(f))
}

/// [`fuse`] for an open arc with fixed end points (the odd periodic extension of
/// [`smooth_open_fixed`]); the arc should be resampled with [`resample_open`].
pub fn fuse_open_fixed(arc: &[Point2<f64>], opts: &FusionOptions) -> Result<Fusion, GeomError> {
    check_points(arc, "arc", 2)?;
    opts.validate()?;
    let len = crate::ring_length(arc, false);
    if len <= 0.0 {
        return Err(GeomError::ZeroLength {
            what: "arc",
            len: arc.len(),
        });
    }
    let n = arc.len();
    if n == 2 {
        let f = Fusion {
            coarse: arc.to_vec(),
            fine: arc.to_vec(),
            deviation: vec![0.0; 2],
            detail: vec![false; 2],
            weight: vec![0.0; 2],
            hybrid: arc.to_vec(),
        };
        return Ok(f);
    }
    let spacing = len / (n - 1) as f64;
    let (ext, line) = odd_extension(arc);
    let (coarse, fine) = two_scales(&ext, opts.sigma_coarse / spacing, opts.sigma_fine / spacing);
    let mut f = blend(coarse, fine, opts);
    // back from the odd extension to the arc
    let cut = |v: &[Complex64]| from_odd(v, &line, arc);
    let mut fu = Fusion {
        coarse: cut(&f.0),
        fine: cut(&f.1),
        deviation: std::mem::take(&mut f.2),
        detail: std::mem::take(&mut f.3),
        weight: std::mem::take(&mut f.4),
        hybrid: cut(&f.5),
    };
    fu.deviation.truncate(n);
    fu.detail.truncate(n);
    fu.weight.truncate(n);
    Ok(fu)
}

type Blend = (
    Vec<Complex64>,
    Vec<Complex64>,
    Vec<f64>,
    Vec<bool>,
    Vec<f64>,
    Vec<Complex64>,
);

fn two_scales(s: &[Complex64], sc: f64, sf: f64) -> (Vec<Complex64>, Vec<Complex64>) {
    if taps(sc) <= DIRECT_MAX_TAPS && taps(sf) <= DIRECT_MAX_TAPS || s.len() < 8 {
        (conv_direct(s, sc), conv_direct(s, sf))
    } else {
        let sp = Spectrum::new(s);
        let c = if taps(sc) <= DIRECT_MAX_TAPS {
            conv_direct(s, sc)
        } else {
            sp.convolve(sc)
        };
        let f = if taps(sf) <= DIRECT_MAX_TAPS {
            conv_direct(s, sf)
        } else {
            sp.convolve(sf)
        };
        (c, f)
    }
}

fn blend(coarse: Vec<Complex64>, fine: Vec<Complex64>, opts: &FusionOptions) -> Blend {
    let deviation: Vec<f64> = coarse
        .iter()
        .zip(&fine)
        .map(|(c, f)| (c - f).norm_sqr().sqrt())
        .collect();
    let detail: Vec<bool> = deviation.iter().map(|&e| e > opts.tau).collect();
    let weight: Vec<f64> = if detail.iter().all(|&m| !m) {
        vec![0.0; detail.len()]
    } else if detail.iter().all(|&m| m) {
        vec![1.0; detail.len()]
    } else {
        let m: Vec<Complex64> = detail
            .iter()
            .map(|&m| Complex64::new(if m { 1.0 } else { 0.0 }, 0.0))
            .collect();
        conv(&m, opts.sigma_weight)
            .iter()
            .map(|c| c.re.clamp(0.0, 1.0))
            .collect()
    };
    let hybrid: Vec<Complex64> = coarse
        .iter()
        .zip(&fine)
        .zip(&weight)
        .map(|((c, f), w)| c * (1.0 - w) + f * *w)
        .collect();
    (coarse, fine, deviation, detail, weight, hybrid)
}

fn to_fusion(f: Blend) -> Fusion {
    Fusion {
        coarse: to_points(&f.0),
        fine: to_points(&f.1),
        deviation: f.2,
        detail: f.3,
        weight: f.4,
        hybrid: to_points(&f.5),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smoothing of a signal is a function of the signal alone, whatever lengths this
    /// thread planned before: a warm planner builds another algorithm for 7776 samples after
    /// these lengths (which changed stage G's output with the scheduling).
    #[test]
    fn convolution_does_not_depend_on_the_lengths_planned_before() {
        let n = 7776;
        let signal: Vec<Complex64> = (0..n)
            .map(|i| {
                let t = i as f64 * std::f64::consts::TAU / n as f64;
                Complex64::new(t.cos() + 0.01 * (37.0 * t).sin(), t.sin())
            })
            .collect();
        let smooth = |s: &[Complex64]| Spectrum::new(s).convolve(6.0);
        let fresh = {
            let s = signal.clone();
            std::thread::spawn(move || smooth(&s)).join().unwrap()
        };
        for m in [
            12, 24, 36, 48, 60, 96, 100, 120, 125, 128, 144, 150, 200, 216, 250, 256, 500, 512,
            600, 750, 768, 1024,
        ] {
            plans(m);
        }
        assert_eq!(smooth(&signal), fresh);
    }
}
