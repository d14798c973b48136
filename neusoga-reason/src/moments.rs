//! Moments up to order 4 of polygons and of their area splines, in closed form.

use nalgebra::Point2;
use neusoga_areaspline::Kernel;
use serde::Serialize;

/// The highest total order `p + q` of the moments kept.
pub const MAX_ORDER: usize = 4;

/// `C(n, k)` for `n ≤ 8`.
fn binomial(n: usize, k: usize) -> f64 {
    const ROWS: [[u32; 9]; 9] = {
        let mut t = [[0u32; 9]; 9];
        let mut n = 0;
        while n < 9 {
            t[n][0] = 1;
            let mut k = 1;
            while k <= n {
                t[n][k] = t[n - 1][k - 1] + if k < n { t[n - 1][k] } else { 0 };
                k += 1;
            }
            n += 1;
        }
        t
    };
    f64::from(ROWS[n][k])
}

/// The moments `m_pq = ∫∫ (x − o₁)^p (y − o₂)^q f(x, y) dx dy` of a function `f` of the plane
/// about an origin `o`, for `p + q ≤ 4` ([`MAX_ORDER`]).
///
/// [`Moments::of_rings`] gives them for the indicator of oriented rings (holes count
/// negatively), exactly, by Green's theorem edge by edge; [`Moments::convolved`] turns those of
/// `χ_P` into those of the area spline `G = χ_P ∗ K`.
///
/// ```
/// use nalgebra::Point2;
/// use neusoga_reason::Moments;
/// let square = vec![Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), Point2::new(2.0, 2.0), Point2::new(0.0, 2.0)];
/// let m = Moments::of_rings(&[square], Point2::new(1.0, 1.0));
/// assert!((m.get(0, 0) - 4.0).abs() < 1e-12);
/// assert!(m.get(1, 0).abs() < 1e-12);
/// assert!((m.get(2, 0) - 4.0 / 3.0).abs() < 1e-12); // ∫∫ x² over [−1, 1]²
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Moments {
    origin: Point2<f64>,
    m: [[f64; MAX_ORDER + 1]; MAX_ORDER + 1],
}

impl Moments {
    /// The moments of the rings' indicator (winding-number weighted: outer rings with positive
    /// shoelace area add, holes subtract) about `origin`. Each edge `a → b` contributes
    /// `c/((p+q+2)(p+q+1)C(p+q,p)) Σᵢ Σⱼ C(i+j,i) C(p+q−i−j,q−j) a₁ⁱ b₁^{p−i} a₂ʲ b₂^{q−j}`
    /// with `c = a₁b₂ − b₁a₂`, in coordinates relative to `origin` (so choose an origin near
    /// the rings: the centroid keeps every term small).
    pub fn of_rings(rings: &[Vec<Point2<f64>>], origin: Point2<f64>) -> Moments {
        let mut m = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
        for ring in rings {
            let n = ring.len();
            for k in 0..n {
                let a = ring[k] - origin;
                let b = ring[(k + 1) % n] - origin;
                add_edge(&mut m, [a.x, a.y], [b.x, b.y]);
            }
        }
        for (p, row) in m.iter_mut().enumerate() {
            for (q, v) in row.iter_mut().enumerate().take(MAX_ORDER + 1 - p) {
                let s = p + q;
                *v /= ((s + 2) * (s + 1)) as f64 * binomial(s, p);
            }
        }
        Moments { origin, m }
    }

    /// The moments of `f ∗ K` from those of `f`: the kernel is a tensor product of centred
    /// one-dimensional factors with moments `μ_k` ([`kernel_moments`]), so
    /// `m_pq(f ∗ K) = Σᵢ Σⱼ C(p,i) C(q,j) m_ij(f) μ_{p−i} μ_{q−j}` (about the same origin).
    pub fn convolved(&self, kernel: &Kernel) -> Moments {
        let mu = kernel_moments(kernel);
        self.map(|p, q| {
            let mut s = 0.0;
            for i in 0..=p {
                for j in 0..=q {
                    s += binomial(p, i) * binomial(q, j) * self.m[i][j] * mu[p - i] * mu[q - j];
                }
            }
            s
        })
    }

    /// The same moments about another origin: with `d = self.origin − origin`,
    /// `m′_pq = Σᵢ Σⱼ C(p,i) C(q,j) d₁^{p−i} d₂^{q−j} m_ij`.
    pub fn about(&self, origin: Point2<f64>) -> Moments {
        let d = self.origin - origin;
        let mut out = self.map(|p, q| {
            let mut s = 0.0;
            for i in 0..=p {
                for j in 0..=q {
                    s += binomial(p, i)
                        * binomial(q, j)
                        * d.x.powi((p - i) as i32)
                        * d.y.powi((q - j) as i32)
                        * self.m[i][j];
                }
            }
            s
        });
        out.origin = origin;
        out
    }

    /// Moments from a table `m[p][q]` about `origin` (entries with `p + q > 4` are ignored).
    pub fn from_table(origin: Point2<f64>, table: [[f64; MAX_ORDER + 1]; MAX_ORDER + 1]) -> Self {
        Moments { origin, m: table }.map(|p, q| table[p][q])
    }

    /// `m_pq` (0 when `p + q > 4`).
    pub fn get(&self, p: usize, q: usize) -> f64 {
        if p + q > MAX_ORDER {
            0.0
        } else {
            self.m[p][q]
        }
    }

    /// The origin the moments are taken about.
    pub fn origin(&self) -> Point2<f64> {
        self.origin
    }

    /// Adds another function's moments about the same origin (moments are linear).
    pub fn add(&mut self, other: &Moments) {
        let other = other.about(self.origin);
        for p in 0..=MAX_ORDER {
            for q in 0..=MAX_ORDER - p {
                self.m[p][q] += other.m[p][q];
            }
        }
    }

    /// A table of the same origin with `m_pq = f(p, q)` for `p + q ≤ 4`.
    fn map(&self, f: impl Fn(usize, usize) -> f64) -> Moments {
        let mut m = [[0.0; MAX_ORDER + 1]; MAX_ORDER + 1];
        for (p, row) in m.iter_mut().enumerate() {
            for (q, v) in row.iter_mut().enumerate().take(MAX_ORDER + 1 - p) {
                *v = f(p, q);
            }
        }
        Moments {
            origin: self.origin,
            m,
        }
    }
}

/// Adds the unnormalised Green's-theorem terms of the edge `a → b` to `m`.
fn add_edge(m: &mut [[f64; MAX_ORDER + 1]; MAX_ORDER + 1], a: [f64; 2], b: [f64; 2]) {
    let c = a[0] * b[1] - b[0] * a[1];
    if c == 0.0 {
        return;
    }
    // powers a₁ⁱ, b₁ⁱ, a₂ʲ, b₂ʲ up to 4
    let pw = |v: f64| [1.0, v, v * v, v * v * v, v * v * v * v];
    let (ax, bx, ay, by) = (pw(a[0]), pw(b[0]), pw(a[1]), pw(b[1]));
    for (p, row) in m.iter_mut().enumerate() {
        for (q, v) in row.iter_mut().enumerate().take(MAX_ORDER + 1 - p) {
            let mut s = 0.0;
            for i in 0..=p {
                for j in 0..=q {
                    s += binomial(i + j, i)
                        * binomial(p + q - i - j, q - j)
                        * ax[i]
                        * bx[p - i]
                        * ay[j]
                        * by[q - j];
                }
            }
            *v += c * s;
        }
    }
}

/// The moments `μ_k = ∫ t^k B(t) dt`, `k = 0..=4`, of the kernel's one-dimensional factor: a
/// centred uniform B-spline of degree `d`, the density of the sum of `d + 1` independent
/// uniform variables of width `h`, so `μ₀ = 1`, the odd moments vanish,
/// `μ₂ = (d + 1) h²/12` and `μ₄ = 3 μ₂² − (d + 1) h⁴/120` (cumulants add).
pub fn kernel_moments(kernel: &Kernel) -> [f64; MAX_ORDER + 1] {
    let n = (kernel.degree() + 1) as f64;
    let h2 = kernel.h() * kernel.h();
    let mu2 = n * h2 / 12.0;
    [1.0, 0.0, mu2, 0.0, 3.0 * mu2 * mu2 - n * h2 * h2 / 120.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_moments_match_quadrature_of_the_factor() {
        for d in 0..=5 {
            let k = Kernel::new(d, 1.3).unwrap();
            let mu = kernel_moments(&k);
            let r = k.radius();
            let n = 200_000;
            let dt = 2.0 * r / n as f64;
            let mut q = [0.0; 5];
            for i in 0..n {
                let t = -r + (i as f64 + 0.5) * dt;
                let b = k.b(t) * dt;
                for (e, v) in q.iter_mut().enumerate() {
                    *v += b * t.powi(e as i32);
                }
            }
            for e in 0..5 {
                assert!(
                    (q[e] - mu[e]).abs() < 1e-6,
                    "d {d} μ{e}: {} vs {}",
                    q[e],
                    mu[e]
                );
            }
        }
    }

    #[test]
    fn shifting_the_origin_is_exact_for_a_triangle() {
        let tri = vec![
            Point2::new(1.0, 2.0),
            Point2::new(7.0, 3.0),
            Point2::new(3.0, 9.0),
        ];
        let a = Moments::of_rings(std::slice::from_ref(&tri), Point2::new(0.0, 0.0));
        let b = Moments::of_rings(&[tri], Point2::new(3.5, 4.0)).about(Point2::origin());
        for p in 0..=4 {
            for q in 0..=4 - p {
                let (x, y) = (a.get(p, q), b.get(p, q));
                assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "{p}{q}: {x} {y}");
            }
        }
    }
}
