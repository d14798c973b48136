//! Repeated motifs: rings that are the same shape up to a similarity (translation, rotation,
//! uniform scale and, optionally, reflection).
//!
//! Each ring (a hole taken with its orientation reversed) is resampled at `samples` points
//! equally spaced along its length. Two rings are compared in three steps:
//!
//! 1. **prefilter**: the first two Hu invariants of the ring's region (invariant under
//!    similarities) within a relative `prefilter` of each other;
//! 2. **alignment**: for every cyclic shift of the samples (and, with reflections, of the
//!    mirrored samples), the least-squares similarity `z ↦ a z + b` (complex `a`: rotation and
//!    scale) from the representative onto the member, in closed form;
//! 3. **residual**: the root-mean-square distance (px, in the member's frame) of the best
//!    alignment; a match when it is at most `tolerance` px and at most `relative` times the
//!    member's `√|area|`.
//!
//! Rings are taken largest first; each joins the first group whose representative it matches,
//! or starts a group. Outer rings and holes form separate groups; rings smaller than
//! `min_size` px (`√|area|`) are not considered. Groups of at least two members are reported,
//! each member with the transform `[a, b, c, d, e, f]` (`x′ = a x + b y + c`,
//! `y′ = d x + e y + f`) that maps the representative (the first member, whose transform is the
//! identity) onto it.

use nalgebra::Point2;
use neusoga_areaspline::Model;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use serde::Serialize;
use std::sync::Arc;

use crate::{Moments, ReasonError};

/// Options of [`motifs`]. Defaults: 256 samples, 1 px tolerance, 2 % relative, prefilter 15 %,
/// reflections allowed, rings of at least 4 px. Build with [`Default`] (also
/// [`MotifOptions::DEFAULT`]) and the `with_*` methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotifOptions {
    /// Samples per ring along its length. Default: 256 (their phase against the
    /// representative's costs up to about 0.5 % of the size in residual).
    pub samples: usize,
    /// The largest RMS residual of a match, px. Default: 1.0.
    pub tolerance: f64,
    /// The largest RMS residual of a match relative to the member's `√|area|`. Default: 0.02.
    pub relative: f64,
    /// The largest relative difference of the first two Hu invariants. Default: 0.15.
    pub prefilter: f64,
    /// Whether a mirrored copy is the same motif. Default: true.
    pub reflections: bool,
    /// The smallest `√|area|` of a ring considered, px. Default: 4.
    pub min_size: f64,
}

impl MotifOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        samples: 256,
        tolerance: 1.0,
        relative: 0.02,
        prefilter: 0.15,
        reflections: true,
        min_size: 4.0,
    };

    /// Sets [`MotifOptions::reflections`].
    pub fn with_reflections(mut self, yes: bool) -> Self {
        self.reflections = yes;
        self
    }

    /// Sets [`MotifOptions::tolerance`].
    pub fn with_tolerance(mut self, px: f64) -> Self {
        self.tolerance = px;
        self
    }

    /// Checks the ranges: `samples` 8 to 4096, the tolerances positive and finite, `min_size`
    /// finite and ≥ 0.
    pub fn validate(&self) -> Result<(), ReasonError> {
        let bad = ReasonError::out_of_range;
        if !(8..=4096).contains(&self.samples) {
            return bad("samples", self.samples as f64, "8 to 4096");
        }
        for (name, v) in [
            ("tolerance", self.tolerance),
            ("relative", self.relative),
            ("prefilter", self.prefilter),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "positive and finite");
            }
        }
        if !(self.min_size.is_finite() && self.min_size >= 0.0) {
            return bad("min_size", self.min_size, "finite and ≥ 0 (px)");
        }
        Ok(())
    }
}

impl Default for MotifOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One member of a motif.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MotifMember {
    /// Index of the part in the model.
    pub part: usize,
    /// Index of the ring in the part.
    pub ring: usize,
    /// `[a, b, c, d, e, f]`: `x′ = a x + b y + c`, `y′ = d x + e y + f` maps the
    /// representative onto this member.
    pub transform: [f64; 6],
    /// Whether the transform reflects.
    pub reflected: bool,
    /// RMS distance of the aligned representative from this member (px).
    pub residual: f64,
}

/// A group of rings of the same shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Motif {
    /// Whether the rings are holes.
    pub holes: bool,
    /// The members, the representative first (identity transform, residual 0).
    pub members: Vec<MotifMember>,
}

/// A ring ready for comparison.
struct Candidate {
    part: usize,
    ring: usize,
    hole: bool,
    size: f64,
    hu: [f64; 2],
    /// The mean of the samples.
    mean: Complex64,
    /// `Σ |z − mean|²`.
    energy: f64,
    /// The DFT of the centred samples `z − mean` (`z = x + i y`, counter-clockwise).
    spectrum: Vec<Complex64>,
}

/// The motifs among the model's rings (module docs).
pub fn motifs(model: &Model, opts: &MotifOptions) -> Result<Vec<Motif>, ReasonError> {
    opts.validate()?;
    let mut planner = FftPlanner::<f64>::new();
    let fft = Fft2 {
        fwd: planner.plan_fft_forward(opts.samples),
        inv: planner.plan_fft_inverse(opts.samples),
    };
    let mut cands: Vec<Candidate> = Vec::new();
    for (part, p) in model.parts.iter().enumerate() {
        for (ring, r) in p.rings.iter().enumerate() {
            if let Some(c) = candidate(part, ring, r, opts, &fft) {
                cands.push(c);
            }
        }
    }
    cands.sort_by(|a, b| b.size.total_cmp(&a.size));
    let mut groups: Vec<(usize, Vec<MotifMember>)> = Vec::new();
    for (k, c) in cands.iter().enumerate() {
        let found = groups.iter_mut().find_map(|(rep, members)| {
            let r = &cands[*rep];
            if r.hole != c.hole || !similar_hu(r.hu, c.hu, opts.prefilter) {
                return None;
            }
            let m = align(r, c, opts, &fft)?;
            Some((members, m))
        });
        match found {
            Some((members, m)) => members.push(m),
            None => groups.push((
                k,
                vec![MotifMember {
                    part: c.part,
                    ring: c.ring,
                    transform: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
                    reflected: false,
                    residual: 0.0,
                }],
            )),
        }
    }
    Ok(groups
        .into_iter()
        .filter(|(_, m)| m.len() >= 2)
        .map(|(rep, members)| Motif {
            holes: cands[rep].hole,
            members,
        })
        .collect())
}

/// The ring resampled and described, or `None` when too small or degenerate.
fn candidate(
    part: usize,
    ring: usize,
    r: &[Point2<f64>],
    opts: &MotifOptions,
    fft: &Fft2,
) -> Option<Candidate> {
    if r.len() < 3 {
        return None;
    }
    let area = neusoga_areaspline::shoelace(r);
    let hole = area < 0.0;
    let mut pts: Vec<Point2<f64>> = r.to_vec();
    if hole {
        pts.reverse();
    }
    let size = area.abs().sqrt();
    if size.is_nan() || size < opts.min_size.max(f64::MIN_POSITIVE) {
        return None;
    }
    let origin = pts[0];
    let m = Moments::of_rings(std::slice::from_ref(&pts), origin);
    let a = m.get(0, 0);
    let c = Point2::new(origin.x + m.get(1, 0) / a, origin.y + m.get(0, 1) / a);
    let m = Moments::of_rings(std::slice::from_ref(&pts), c);
    let eta = |p: usize, q: usize| m.get(p, q) / a.powf(1.0 + (p + q) as f64 / 2.0);
    let (n20, n02, n11) = (eta(2, 0), eta(0, 2), eta(1, 1));
    let hu = [n20 + n02, (n20 - n02).powi(2) + 4.0 * n11 * n11];
    let z = resample(&pts, opts.samples);
    let n = z.len() as f64;
    let mean = z.iter().fold(Complex64::new(0.0, 0.0), |a, p| {
        a + Complex64::new(p.0, p.1)
    }) / n;
    let mut spectrum: Vec<Complex64> = z.iter().map(|p| Complex64::new(p.0, p.1) - mean).collect();
    let energy = spectrum.iter().map(|v| v.norm_sqr()).sum();
    fft.fwd.process(&mut spectrum);
    Some(Candidate {
        part,
        ring,
        hole,
        size,
        hu,
        mean,
        energy,
        spectrum,
    })
}

/// `n` points equally spaced along the closed polyline, from its first vertex.
fn resample(pts: &[Point2<f64>], n: usize) -> Vec<(f64, f64)> {
    let m = pts.len();
    let lens: Vec<f64> = (0..m).map(|i| (pts[(i + 1) % m] - pts[i]).norm()).collect();
    let total: f64 = lens.iter().sum();
    let mut out = Vec::with_capacity(n);
    let (mut edge, mut start) = (0usize, 0.0);
    for k in 0..n {
        let s = total * k as f64 / n as f64;
        while edge + 1 < m && start + lens[edge] < s {
            start += lens[edge];
            edge += 1;
        }
        let t = if lens[edge] > 0.0 {
            ((s - start) / lens[edge]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = pts[edge] + (pts[(edge + 1) % m] - pts[edge]) * t;
        out.push((p.x, p.y));
    }
    out
}

/// Hu's first two invariants within a relative `tol` (the second compared on the scale of
/// the first squared, since it vanishes for isotropic shapes).
fn similar_hu(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    let scale = a[0].max(b[0]);
    (a[0] - b[0]).abs() <= tol * scale && (a[1] - b[1]).abs() <= tol * scale * scale
}

/// The forward and inverse DFT of the sample count.
struct Fft2 {
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
}

/// The best similarity from the representative `r` onto `c` over every cyclic shift (and
/// the mirrored samples), if its residual passes. With `u`, `w` the centred samples of `r` and
/// `c`, the least-squares `a` for the shift `s` is `Σ_j w_j conj(u_{j+s}) / Σ|u|²` (mirrored:
/// `Σ_j w_j u_{s−j}`, the representative conjugated and run backwards) and the residual
/// `Σ|w|² − |Σ …|² / Σ|u|²`; the sums for every `s` at once are a correlation (a
/// convolution), by DFT.
fn align(r: &Candidate, c: &Candidate, opts: &MotifOptions, fft: &Fft2) -> Option<MotifMember> {
    let n = r.spectrum.len();
    if r.energy <= 0.0 {
        return None;
    }
    let mut best: Option<(f64, Complex64, bool)> = None;
    let mirrors: &[bool] = if opts.reflections {
        &[false, true]
    } else {
        &[false]
    };
    for &mirror in mirrors {
        let mut buf: Vec<Complex64> = c
            .spectrum
            .iter()
            .zip(&r.spectrum)
            .map(|(w, u)| if mirror { w * u } else { w * u.conj() })
            .collect();
        if mirror {
            fft.inv.process(&mut buf);
        } else {
            fft.fwd.process(&mut buf);
        }
        for v in &buf {
            // Σ_j w_j conj(u_{j+s}) = DFT(W·conj U)[s] / n (mirrored: the inverse DFT of W·U)
            let corr = v / n as f64;
            let rss = (c.energy - corr.norm_sqr() / r.energy).max(0.0);
            if best.is_none_or(|b| rss < b.0) {
                best = Some((rss, corr / r.energy, mirror));
            }
        }
    }
    let (rss, a, mirror) = best?;
    let residual = (rss / n as f64).sqrt();
    if residual > opts.tolerance || residual > opts.relative * c.size {
        return None;
    }
    // member = a·(rep − ū) + w̄, the representative conjugated first when mirrored
    let ur = if mirror { r.mean.conj() } else { r.mean };
    let t = c.mean - a * ur;
    let transform = if mirror {
        // z ↦ a·conj(z) + t: x′ = a₁ x + a₂ y + t₁, y′ = a₂ x − a₁ y + t₂
        [a.re, a.im, t.re, a.im, -a.re, t.im]
    } else {
        [a.re, -a.im, t.re, a.im, a.re, t.im]
    };
    Some(MotifMember {
        part: c.part,
        ring: c.ring,
        transform,
        reflected: mirror,
        residual,
    })
}
