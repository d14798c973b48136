//! The tensor-product B-spline kernel `K(z) = B(z₁) B(z₂)` and its one-dimensional factor.

use crate::SplineError;
use std::sync::Arc;

/// Largest supported B-spline degree.
pub const MAX_DEGREE: usize = 10;

/// The centred uniform B-spline of degree `d` and knot spacing `h` in one variable, with its
/// CDF, derivative and first moment, stored as one polynomial per knot interval in the local
/// variable `u = (s − k_j)/h ∈ [0, 1]`, `k_j = −R + j h`.
#[derive(Debug, Clone)]
pub(crate) struct Bspline1 {
    pub degree: usize,
    pub h: f64,
    pub radius: f64,
    pub inv_h: f64,
    /// `coef[j][k]`: coefficient of `u^k` of the cardinal B-spline `N_d(j + u)` (so `B = N/h`).
    pub(crate) coef: Vec<Vec<f64>>,
    /// `cdf[j][k]`: coefficient of `u^k` of `C(k_j + h u) − C(k_j)`.
    pub(crate) cdf: Vec<Vec<f64>>,
    /// `C(k_j)`, `j = 0..=d+1`.
    pub(crate) cum: Vec<f64>,
    /// `dcoef[j][k]`: coefficient of `u^k` of `dN/du`.
    dcoef: Vec<Vec<f64>>,
    /// `mom[j][k]`: coefficient of `u^k` of `D(k_j + h u) − D(k_j)`, `D(x) = ∫_{−∞}^x s B(s) ds`.
    mom: Vec<Vec<f64>>,
    /// `D(k_j)`.
    mom_cum: Vec<f64>,
    /// Gauss–Legendre nodes on `[−1, 1]` (`d + 1` of them).
    pub gl_nodes: Vec<f64>,
    /// Gauss–Legendre weights.
    pub gl_weights: Vec<f64>,
    /// `coef` in fixed-size rows (for the degree-specialised evaluation).
    coef_f: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1],
    /// `cdf` in fixed-size rows.
    cdf_f: [[f64; MAX_DEGREE + 2]; MAX_DEGREE + 1],
    /// `(node, weight)` pairs of the Gauss–Legendre rule.
    pub gl_f: [(f64, f64); MAX_DEGREE + 1],
}

fn binom(n: usize, k: usize) -> i128 {
    if k > n {
        return 0;
    }
    let mut r: i128 = 1;
    for i in 0..k {
        r = r * (n - i) as i128 / (i + 1) as i128;
    }
    r
}

#[inline]
fn horner(c: &[f64], u: f64) -> f64 {
    let mut acc = 0.0;
    for &a in c.iter().rev() {
        acc = acc * u + a;
    }
    acc
}

/// Gauss–Legendre nodes and weights on `[−1, 1]` by Newton iteration on `P_n`.
pub(crate) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0f64, z);
            if n == 0 {
                break;
            }
            if n == 1 {
                p1 = z;
                p0 = 1.0;
            } else {
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
            }
            // p1 = P_n(z), p0 = P_{n-1}(z)
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-17 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    let mut pairs: Vec<(f64, f64)> = x.into_iter().zip(w).collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    pairs.into_iter().unzip()
}

impl Bspline1 {
    pub(crate) fn new(degree: usize, h: f64) -> Self {
        let d = degree;
        let mut fact: i128 = 1;
        for i in 2..=d {
            fact *= i as i128;
        }
        let factf = fact as f64;
        let mut coef = Vec::with_capacity(d + 1);
        for j in 0..=d {
            let mut c = vec![0.0; d + 1];
            for (k, ck) in c.iter_mut().enumerate() {
                let mut s: i128 = 0;
                for i in 0..=j {
                    let sign = if i % 2 == 0 { 1 } else { -1 };
                    s += sign * binom(d + 1, i) * ((j - i) as i128).pow((d - k) as u32);
                }
                *ck = (binom(d, k) * s) as f64 / factf;
            }
            coef.push(c);
        }
        let mut cdf = Vec::with_capacity(d + 1);
        let mut cum = vec![0.0; d + 2];
        for j in 0..=d {
            let mut c = vec![0.0; d + 2];
            for k in 0..=d {
                c[k + 1] = coef[j][k] / (k + 1) as f64;
            }
            cum[j + 1] = cum[j] + c.iter().sum::<f64>();
            cdf.push(c);
        }
        // Symmetry: C(k_j) = 1 − C(k_{d+1−j}); enforce the exact end value.
        cum[d + 1] = 1.0;
        let dcoef = coef
            .iter()
            .map(|c| {
                if d == 0 {
                    vec![0.0]
                } else {
                    (1..=d).map(|k| k as f64 * c[k]).collect()
                }
            })
            .collect();
        let radius = (d + 1) as f64 * h / 2.0;
        // D(k_j + h u) − D(k_j) = ∫_0^u (k_j + h v) N(j + v) dv
        let mut mom = Vec::with_capacity(d + 1);
        let mut mom_cum = vec![0.0; d + 2];
        for j in 0..=d {
            let kj = -radius + j as f64 * h;
            let mut c = vec![0.0; d + 3];
            for k in 0..=d {
                c[k + 1] += kj * coef[j][k] / (k + 1) as f64;
                c[k + 2] += h * coef[j][k] / (k + 2) as f64;
            }
            mom_cum[j + 1] = mom_cum[j] + c.iter().sum::<f64>();
            mom.push(c);
        }
        let (gl_nodes, gl_weights) = gauss_legendre(d + 1);
        let mut coef_f = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        let mut cdf_f = [[0.0; MAX_DEGREE + 2]; MAX_DEGREE + 1];
        let mut gl_f = [(0.0, 0.0); MAX_DEGREE + 1];
        for j in 0..=d {
            coef_f[j][..=d].copy_from_slice(&coef[j]);
            cdf_f[j][..=d + 1].copy_from_slice(&cdf[j]);
            gl_f[j] = (gl_nodes[j], gl_weights[j]);
        }
        Bspline1 {
            degree,
            h,
            radius,
            inv_h: 1.0 / h,
            coef,
            cdf,
            cum,
            dcoef,
            mom,
            mom_cum,
            gl_nodes,
            gl_weights,
            coef_f,
            cdf_f,
            gl_f,
        }
    }

    /// [`Bspline1::b_in`] for a degree `D` known at compile time (`D == self.degree`): the
    /// same arithmetic in the same order, unrolled.
    #[inline(always)]
    pub(crate) fn b_in_fixed<const D: usize>(&self, j: usize, s: f64) -> f64 {
        let c = &self.coef_f[j];
        let u = self.local(j, s);
        let mut acc = c[D];
        for k in (0..D).rev() {
            acc = acc * u + c[k];
        }
        acc * self.inv_h
    }

    /// [`Bspline1::c_in`] for a degree `D` known at compile time (`D == self.degree`).
    #[inline(always)]
    pub(crate) fn c_in_fixed<const D: usize>(&self, j: usize, s: f64) -> f64 {
        let c = &self.cdf_f[j];
        let u = self.local(j, s);
        let mut acc = c[D + 1];
        for k in (0..=D).rev() {
            acc = acc * u + c[k];
        }
        self.cum[j] + acc
    }

    /// Knot `k_j = −R + j h`.
    #[inline]
    pub(crate) fn knot(&self, j: usize) -> f64 {
        -self.radius + j as f64 * self.h
    }

    /// Index of the knot interval containing `s` (clamped to `0..=d`).
    #[inline]
    pub(crate) fn piece(&self, s: f64) -> usize {
        // ⌊t⌋ clamped to 0..=d without a libm `floor` (the baseline x86-64 target has no
        // rounding instruction): on [1, d) the truncating cast is the floor; NaN gives 0
        let t = (s + self.radius) * self.inv_h;
        if !(t >= 1.0) {
            0
        } else if t >= self.degree as f64 {
            self.degree
        } else {
            t as i32 as usize // 1 ≤ t < d ≤ MAX_DEGREE
        }
    }

    #[inline]
    fn local(&self, j: usize, s: f64) -> f64 {
        (s - self.knot(j)) * self.inv_h
    }

    /// `B(s)` using the polynomial of piece `j`.
    #[inline]
    pub(crate) fn b_in(&self, j: usize, s: f64) -> f64 {
        horner(&self.coef[j], self.local(j, s)) * self.inv_h
    }

    /// `C(s)` using the polynomial of piece `j`.
    #[inline]
    pub(crate) fn c_in(&self, j: usize, s: f64) -> f64 {
        self.cum[j] + horner(&self.cdf[j], self.local(j, s))
    }

    /// `B'(s)` using the polynomial of piece `j`.
    #[inline]
    pub(crate) fn db_in(&self, j: usize, s: f64) -> f64 {
        horner(&self.dcoef[j], self.local(j, s)) * self.inv_h * self.inv_h
    }

    /// `B(s)`, zero outside `(−R, R)`.
    #[inline]
    pub(crate) fn b(&self, s: f64) -> f64 {
        if s <= -self.radius || s >= self.radius || s.is_nan() {
            0.0
        } else {
            self.b_in(self.piece(s), s)
        }
    }

    /// `B'(s)` (the pointwise derivative; zero for degree 0).
    #[inline]
    pub(crate) fn db(&self, s: f64) -> f64 {
        if s <= -self.radius || s >= self.radius || s.is_nan() {
            0.0
        } else {
            self.db_in(self.piece(s), s)
        }
    }

    /// `C(s) = ∫_{−∞}^s B`, exactly 0 at `s ≤ −R` and exactly 1 at `s ≥ R`.
    #[inline]
    pub(crate) fn c(&self, s: f64) -> f64 {
        if s <= -self.radius {
            0.0
        } else if s >= self.radius {
            1.0
        } else {
            self.c_in(self.piece(s), s)
        }
    }

    /// [`Bspline1::c`] for a degree `D` known at compile time (`D == self.degree`; `D == 0`:
    /// any degree): the same arithmetic in the same order.
    #[inline(always)]
    pub(crate) fn c_fixed<const D: usize>(&self, s: f64) -> f64 {
        if D == 0 {
            self.c(s)
        } else if s <= -self.radius {
            0.0
        } else if s >= self.radius {
            1.0
        } else {
            self.c_in_fixed::<D>(self.piece(s), s)
        }
    }

    /// First moment `D(s) = ∫_{−∞}^s t B(t) dt` (zero outside `(−R, R)` by symmetry).
    #[inline]
    pub(crate) fn moment(&self, s: f64) -> f64 {
        if s <= -self.radius || s >= self.radius {
            0.0
        } else {
            let j = self.piece(s);
            self.mom_cum[j] + horner(&self.mom[j], self.local(j, s))
        }
    }
}

/// The area spline's convolution kernel `K(z) = B(z₁) B(z₂)`: a tensor product of centred
/// uniform B-splines of degree `d` with knot spacing `h`.
///
/// * `∫K = 1`, support `(−R, R)²` with `R = (d + 1) h / 2` ([`Kernel::radius`]);
/// * standard deviation of each factor `σ = h √((d + 1) / 12)` ([`Kernel::sigma`]);
/// * `K` is `C^{d−1}`, so the area spline `G = χ_P * K` is `C^d`.
///
/// Li & Tian's parameters (`n` boxes of half-width `δ`) are `d = n − 1`, `h = 2δ`
/// ([`Kernel::from_li_tian`]). Units are those of the ring coordinates (pixels in the
/// pipeline).
///
/// ```
/// use neusoga_areaspline::Kernel;
/// let k = Kernel::new(3, 2.0).unwrap();
/// assert_eq!(k.radius(), 4.0);
/// let lt = Kernel::from_li_tian(2, 0.015).unwrap();
/// assert_eq!((lt.degree(), lt.h()), (1, 0.03));
/// ```
#[derive(Clone)]
pub struct Kernel {
    pub(crate) b: Arc<Bspline1>,
}

impl std::fmt::Debug for Kernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Kernel")
            .field("degree", &self.b.degree)
            .field("h", &self.b.h)
            .field("radius", &self.b.radius)
            .finish()
    }
}

impl PartialEq for Kernel {
    fn eq(&self, other: &Self) -> bool {
        self.b.degree == other.b.degree && self.b.h == other.b.h
    }
}

impl Kernel {
    /// A kernel of degree `degree` (`0..=MAX_DEGREE`) and knot spacing `h > 0`.
    pub fn new(degree: usize, h: f64) -> Result<Kernel, SplineError> {
        if degree > MAX_DEGREE {
            return Err(SplineError::Degree {
                degree,
                max: MAX_DEGREE,
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(SplineError::KernelSize {
                name: "h",
                value: h,
            });
        }
        let b = Bspline1::new(degree, h);
        if !b.radius.is_finite() || b.radius <= 0.0 {
            return Err(SplineError::KernelSize {
                name: "h",
                value: h,
            });
        }
        Ok(Kernel { b: Arc::new(b) })
    }

    /// Li & Tian's parameterisation: `n` boxes of half-width `delta`, i.e. degree `n − 1` and
    /// `h = 2 δ`. The authors' demo uses `n = 2`, `δ = 0.015`.
    pub fn from_li_tian(n: usize, delta: f64) -> Result<Kernel, SplineError> {
        if n == 0 || n > MAX_DEGREE + 1 {
            return Err(SplineError::BoxCount {
                n,
                max: MAX_DEGREE + 1,
            });
        }
        if !(delta.is_finite() && delta > 0.0) {
            return Err(SplineError::KernelSize {
                name: "delta",
                value: delta,
            });
        }
        Kernel::new(n - 1, 2.0 * delta)
    }

    /// A kernel of the given degree whose support radius is `radius` (`h = 2R / (d + 1)`).
    pub fn from_radius(degree: usize, radius: f64) -> Result<Kernel, SplineError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(SplineError::KernelSize {
                name: "radius",
                value: radius,
            });
        }
        Kernel::new(degree, 2.0 * radius / (degree + 1) as f64)
    }

    /// A kernel of the given degree whose factors have standard deviation `sigma`
    /// (`h = σ √(12 / (d + 1))`).
    pub fn from_sigma(degree: usize, sigma: f64) -> Result<Kernel, SplineError> {
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(SplineError::KernelSize {
                name: "sigma",
                value: sigma,
            });
        }
        Kernel::new(degree, sigma * (12.0 / (degree + 1) as f64).sqrt())
    }

    /// The B-spline degree `d` (the field is `C^d`).
    pub fn degree(&self) -> usize {
        self.b.degree
    }

    /// The knot spacing `h`.
    pub fn h(&self) -> f64 {
        self.b.h
    }

    /// The support radius `R = (d + 1) h / 2`: `K(z) = 0` when `|z₁| ≥ R` or `|z₂| ≥ R`.
    pub fn radius(&self) -> f64 {
        self.b.radius
    }

    /// The standard deviation of each one-dimensional factor, `σ = h √((d + 1) / 12)`.
    pub fn sigma(&self) -> f64 {
        self.b.h * ((self.b.degree + 1) as f64 / 12.0).sqrt()
    }

    /// The one-dimensional factor `B(s)`.
    pub fn b(&self, s: f64) -> f64 {
        self.b.b(s)
    }

    /// The CDF `C(s) = ∫_{−∞}^s B`.
    pub fn cdf(&self, s: f64) -> f64 {
        self.b.c(s)
    }

    /// The derivative `B′(s)` (pointwise; identically 0 for degree 0).
    pub fn derivative(&self, s: f64) -> f64 {
        self.b.db(s)
    }

    /// The kernel `K(z) = B(z₁) B(z₂)`.
    pub fn eval(&self, z1: f64, z2: f64) -> f64 {
        self.b.b(z1) * self.b.b(z2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gl_integrates_polynomials() {
        for n in 1..=11 {
            let (x, w) = gauss_legendre(n);
            for p in 0..(2 * n) {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p as i32)).sum();
                let exact = if p % 2 == 1 {
                    0.0
                } else {
                    2.0 / (p + 1) as f64
                };
                assert!((q - exact).abs() < 1e-13, "n={n} p={p} {q} {exact}");
            }
        }
    }

    #[test]
    fn bspline_partition_and_cdf() {
        for d in 0..=MAX_DEGREE {
            let b = Bspline1::new(d, 0.7);
            assert!((b.cum[d + 1] - 1.0).abs() < 1e-15);
            // symmetric, continuous, integrates to 1
            for j in 0..=d + 1 {
                let cj = b.cum[j];
                let sym = 1.0 - b.cum[d + 1 - j];
                assert!((cj - sym).abs() < 1e-13, "d={d} j={j}");
            }
            for i in 0..200 {
                let s = -b.radius + (i as f64 + 0.5) * 2.0 * b.radius / 200.0;
                assert!((b.b(s) - b.b(-s)).abs() < 1e-12);
                assert!(b.b(s) >= 0.0);
                assert!((b.moment(s) - b.moment(-s)).abs() < 1e-12);
            }
        }
    }
}
