//! The [`Field`] trait: a scalar field with closed-form derivatives.

use nalgebra::{Matrix2, Point2, Vector2};

/// The boundary level of every field in this crate: the shape is `{value ≥ 1/2}` and its
/// boundary `{value = 1/2}` (`F = G − 1/2`, inside positive).
pub const LEVEL: f64 = 0.5;

/// A smooth scalar field of the plane with analytic first and second derivatives.
///
/// For an [`AreaSpline`](crate::AreaSpline) the value is `G ∈ [0, 1]` (for simple rings) and
/// the boundary is `G = 1/2` ([`LEVEL`]); every composition in [`crate::compose`] keeps that
/// convention, so compositions nest.
pub trait Field {
    /// The value at `p`.
    fn value(&self, p: Point2<f64>) -> f64;
    /// The gradient `(∂/∂x, ∂/∂y)` at `p`.
    fn gradient(&self, p: Point2<f64>) -> Vector2<f64>;
    /// The Hessian `[[∂xx, ∂xy], [∂xy, ∂yy]]` at `p`.
    fn hessian(&self, p: Point2<f64>) -> Matrix2<f64>;
}

impl<F: Field + ?Sized> Field for &F {
    fn value(&self, p: Point2<f64>) -> f64 {
        (**self).value(p)
    }
    fn gradient(&self, p: Point2<f64>) -> Vector2<f64> {
        (**self).gradient(p)
    }
    fn hessian(&self, p: Point2<f64>) -> Matrix2<f64> {
        (**self).hessian(p)
    }
}

impl<F: Field + ?Sized> Field for Box<F> {
    fn value(&self, p: Point2<f64>) -> f64 {
        (**self).value(p)
    }
    fn gradient(&self, p: Point2<f64>) -> Vector2<f64> {
        (**self).gradient(p)
    }
    fn hessian(&self, p: Point2<f64>) -> Matrix2<f64> {
        (**self).hessian(p)
    }
}

impl<F: Field + ?Sized> Field for std::sync::Arc<F> {
    fn value(&self, p: Point2<f64>) -> f64 {
        (**self).value(p)
    }
    fn gradient(&self, p: Point2<f64>) -> Vector2<f64> {
        (**self).gradient(p)
    }
    fn hessian(&self, p: Point2<f64>) -> Matrix2<f64> {
        (**self).hessian(p)
    }
}
