//! Composition of fields: Li's (2007) smooth Booleans and R-functions.
//!
//! All fields here follow the crate convention "boundary at value 1/2" ([`LEVEL`]), so
//! compositions nest. For area splines of *disjoint* parts (a partition) use the exact
//! [`AreaSpline::sum`](crate::AreaSpline::sum) instead.
//!
//! * Smooth max/min (Li 2007): `max_δ(a, b) = (a + b + A(a − b))/2`,
//!   `min_δ(a, b) = (a + b − A(a − b))/2`, where `A = |·| * (n-fold box on [−δ/n, δ/n])` is a
//!   piecewise polynomial, `C^n`, equal to `|x|` for `|x| ≥ δ` (`n = 1`: `(x² + δ²)/(2δ)`;
//!   `n = 2`: `δ/3 + x²/δ − |x|³/(3δ²)`). Shift-invariant, so they act on `G` directly.
//!   Difference: `a ∖ b = min_δ(a, 1 − b)`.
//! * R-functions in the inside-positive convention on `F = G − 1/2`:
//!   `x ∨ y = x + y + √(x² + y²)`, `x ∧ y = x + y − √(x² + y²)`, returned as `1/2 + F`.
//!   They keep the sign (the shape) exactly but not the value scale; they are not
//!   differentiable where both arguments are `1/2` (there the gradient uses `∂/∂x = 1`).

use crate::kernel::Bspline1;
use crate::{Field, SplineError, LEVEL};
use nalgebra::{Matrix2, Point2, Vector2};
use std::sync::Arc;

/// Largest supported smoothing order `n` of [`Smoothing`].
pub const MAX_SMOOTH_ORDER: usize = 11;

/// Li's smooth absolute value `A_δ,n = |·| * (n-fold box on [−δ/n, δ/n])`: parameters of the
/// smooth Booleans.
///
/// Defaults: `delta = 0.1` (in units of `G`, i.e. the blend acts where the two fields differ
/// by less than 0.1), `order = 3` (`C³`, matching the default kernel degree).
#[derive(Debug, Clone)]
pub struct Smoothing {
    delta: f64,
    order: usize,
    b: Arc<Bspline1>,
}

impl Default for Smoothing {
    fn default() -> Self {
        Smoothing::new(Smoothing::DEFAULT_DELTA, Smoothing::DEFAULT_ORDER)
            .unwrap_or_else(|_| unreachable!("the defaults are valid"))
    }
}

impl Smoothing {
    /// Default blend width `δ`.
    pub const DEFAULT_DELTA: f64 = 0.1;
    /// Default order `n`.
    pub const DEFAULT_ORDER: usize = 3;

    /// `A` with blend half-width `delta > 0` and `order` boxes (`1..=MAX_SMOOTH_ORDER`).
    pub fn new(delta: f64, order: usize) -> Result<Smoothing, SplineError> {
        if !(delta.is_finite() && delta > 0.0) {
            return Err(SplineError::Smooth {
                name: "delta",
                value: delta,
                reason: "must be positive and finite",
            });
        }
        if order == 0 || order > MAX_SMOOTH_ORDER {
            return Err(SplineError::Smooth {
                name: "order",
                value: order as f64,
                reason: "must be in 1..=11",
            });
        }
        let b = Bspline1::new(order - 1, 2.0 * delta / order as f64);
        Ok(Smoothing {
            delta,
            order,
            b: Arc::new(b),
        })
    }

    /// The blend half-width `δ`.
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// The order `n` (`A` is `C^n`).
    pub fn order(&self) -> usize {
        self.order
    }

    /// `(A(x), A′(x), A″(x))`. `A(x) = x (2C(x) − 1) − 2D(x)` with `C` the CDF and `D` the
    /// first moment of the `(n−1)`-degree B-spline of support `(−δ, δ)`; `A′ = 2C − 1`,
    /// `A″ = 2B`.
    pub fn abs(&self, x: f64) -> (f64, f64, f64) {
        if x >= self.delta {
            (x, 1.0, 0.0)
        } else if x <= -self.delta {
            (-x, -1.0, 0.0)
        } else {
            let c = self.b.c(x);
            let a = x * (2.0 * c - 1.0) - 2.0 * self.b.moment(x);
            (a, 2.0 * c - 1.0, 2.0 * self.b.b(x))
        }
    }
}

/// A binary operation `φ(a, b)` with its partial derivatives.
#[derive(Debug, Clone)]
pub(crate) enum BinOp {
    SmoothMax(Smoothing),
    SmoothMin(Smoothing),
    SmoothDiff(Smoothing),
    RUnion,
    RInter,
}

/// `[φ, φ_a, φ_b, φ_aa, φ_ab, φ_bb]`.
type Partials = [f64; 6];

impl BinOp {
    pub(crate) fn value(&self, a: f64, b: f64) -> f64 {
        match self {
            BinOp::SmoothMax(s) => 0.5 * (a + b + s.abs(a - b).0),
            BinOp::SmoothMin(s) => 0.5 * (a + b - s.abs(a - b).0),
            BinOp::SmoothDiff(s) => {
                let b = 2.0 * LEVEL - b;
                0.5 * (a + b - s.abs(a - b).0)
            }
            BinOp::RUnion => {
                let (x, y) = (a - LEVEL, b - LEVEL);
                LEVEL + x + y + x.hypot(y)
            }
            BinOp::RInter => {
                let (x, y) = (a - LEVEL, b - LEVEL);
                LEVEL + x + y - x.hypot(y)
            }
        }
    }

    pub(crate) fn partials(&self, a: f64, b: f64) -> Partials {
        match self {
            BinOp::SmoothMax(s) => {
                let (v, d1, d2) = s.abs(a - b);
                [
                    0.5 * (a + b + v),
                    0.5 * (1.0 + d1),
                    0.5 * (1.0 - d1),
                    0.5 * d2,
                    -0.5 * d2,
                    0.5 * d2,
                ]
            }
            BinOp::SmoothMin(s) => smooth_min_partials(s, a, b),
            BinOp::SmoothDiff(s) => {
                let [v, pa, pb, paa, pab, pbb] = smooth_min_partials(s, a, 2.0 * LEVEL - b);
                [v, pa, -pb, paa, -pab, pbb]
            }
            BinOp::RUnion | BinOp::RInter => {
                let sg = if matches!(self, BinOp::RUnion) {
                    1.0
                } else {
                    -1.0
                };
                let (x, y) = (a - LEVEL, b - LEVEL);
                let rho = x.hypot(y);
                if rho == 0.0 {
                    [LEVEL + x + y, 1.0, 1.0, 0.0, 0.0, 0.0]
                } else {
                    let r3 = rho * rho * rho;
                    [
                        LEVEL + x + y + sg * rho,
                        1.0 + sg * x / rho,
                        1.0 + sg * y / rho,
                        sg * y * y / r3,
                        -sg * x * y / r3,
                        sg * x * x / r3,
                    ]
                }
            }
        }
    }

    pub(crate) fn gradient(
        &self,
        a: f64,
        b: f64,
        ga: Vector2<f64>,
        gb: Vector2<f64>,
    ) -> Vector2<f64> {
        let p = self.partials(a, b);
        ga * p[1] + gb * p[2]
    }

    pub(crate) fn hessian(
        &self,
        a: f64,
        b: f64,
        ga: Vector2<f64>,
        gb: Vector2<f64>,
        ha: Matrix2<f64>,
        hb: Matrix2<f64>,
    ) -> Matrix2<f64> {
        let p = self.partials(a, b);
        ha * p[1]
            + hb * p[2]
            + ga * ga.transpose() * p[3]
            + (ga * gb.transpose() + gb * ga.transpose()) * p[4]
            + gb * gb.transpose() * p[5]
    }
}

fn smooth_min_partials(s: &Smoothing, a: f64, b: f64) -> Partials {
    let (v, d1, d2) = s.abs(a - b);
    [
        0.5 * (a + b - v),
        0.5 * (1.0 - d1),
        0.5 * (1.0 + d1),
        -0.5 * d2,
        0.5 * d2,
        -0.5 * d2,
    ]
}

macro_rules! composite {
    ($(#[$doc:meta])* $name:ident, smooth, $op:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone)]
        pub struct $name<A, B> {
            /// First operand.
            pub a: A,
            /// Second operand.
            pub b: B,
            op: BinOp,
        }
        impl<A: Field, B: Field> $name<A, B> {
            /// Composes `a` and `b` with the given smoothing.
            pub fn new(a: A, b: B, smoothing: Smoothing) -> Self {
                $name { a, b, op: BinOp::$op(smoothing) }
            }
        }
        composite!(@field $name);
    };
    ($(#[$doc:meta])* $name:ident, plain, $op:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone)]
        pub struct $name<A, B> {
            /// First operand.
            pub a: A,
            /// Second operand.
            pub b: B,
            op: BinOp,
        }
        impl<A: Field, B: Field> $name<A, B> {
            /// Composes `a` and `b`.
            pub fn new(a: A, b: B) -> Self {
                $name { a, b, op: BinOp::$op }
            }
        }
        composite!(@field $name);
    };
    (@field $name:ident) => {
        impl<A: Field, B: Field> Field for $name<A, B> {
            fn value(&self, p: Point2<f64>) -> f64 {
                self.op.value(self.a.value(p), self.b.value(p))
            }
            fn gradient(&self, p: Point2<f64>) -> Vector2<f64> {
                self.op.gradient(self.a.value(p), self.b.value(p), self.a.gradient(p), self.b.gradient(p))
            }
            fn hessian(&self, p: Point2<f64>) -> Matrix2<f64> {
                self.op.hessian(
                    self.a.value(p),
                    self.b.value(p),
                    self.a.gradient(p),
                    self.b.gradient(p),
                    self.a.hessian(p),
                    self.b.hessian(p),
                )
            }
        }
    };
}

composite!(
    /// Li's smooth union `max_δ(a, b)` (shape `a ∪ b`).
    SmoothUnion, smooth, SmoothMax
);
composite!(
    /// Li's smooth intersection `min_δ(a, b)` (shape `a ∩ b`).
    SmoothIntersection, smooth, SmoothMin
);
composite!(
    /// Li's smooth difference `min_δ(a, 1 − b)` (shape `a ∖ b`).
    SmoothDifference, smooth, SmoothDiff
);
composite!(
    /// R-function union `1/2 + (x + y + √(x² + y²))`, `x = a − 1/2`, `y = b − 1/2`.
    RUnion, plain, RUnion
);
composite!(
    /// R-function intersection `1/2 + (x + y − √(x² + y²))`, `x = a − 1/2`, `y = b − 1/2`.
    RIntersection, plain, RInter
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_abs_closed_forms() {
        let d = 0.3;
        let s1 = Smoothing::new(d, 1).unwrap();
        let s2 = Smoothing::new(d, 2).unwrap();
        for i in 0..=100 {
            let x = -0.4 + 0.008 * i as f64;
            let e1 = if x.abs() >= d {
                x.abs()
            } else {
                (x * x + d * d) / (2.0 * d)
            };
            let e2 = if x.abs() >= d {
                x.abs()
            } else {
                d / 3.0 + x * x / d - x.abs().powi(3) / (3.0 * d * d)
            };
            assert!((s1.abs(x).0 - e1).abs() < 1e-14, "{x}");
            assert!((s2.abs(x).0 - e2).abs() < 1e-14, "{x}");
        }
    }
}
