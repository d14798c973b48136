//! [`Frame`]: the affine map from pixel to world coordinates that a model records.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// An affine map from pixel coordinates (x right, y down, DESIGN §3) to world coordinates.
///
/// `pixel_to_world = [a, b, c, d, e, f]` maps `(x, y)` to `(a·x + b·y + c, d·x + e·y + f)`,
/// the layout of `model.json`'s `frame` field (DESIGN §5).
///
/// ```
/// use neusoga_areaspline::Frame;
/// use nalgebra::Point2;
/// let f = Frame { pixel_to_world: [0.5, 0.0, -1.0, 0.0, -0.5, 1.0] };
/// let inv = f.invert().unwrap();
/// let p = Point2::new(3.0, 7.0);
/// let q = inv.apply(f.apply(p));
/// assert!((q - p).norm() < 1e-12);
/// assert!(f.flips_orientation());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// `[a, b, c, d, e, f]`: `x' = a·x + b·y + c`, `y' = d·x + e·y + f`.
    pub pixel_to_world: [f64; 6],
}

impl Default for Frame {
    /// The identity (world = pixel coordinates).
    fn default() -> Self {
        Frame::identity()
    }
}

impl Frame {
    /// The identity map: world coordinates are pixel coordinates (y down).
    pub const fn identity() -> Frame {
        Frame {
            pixel_to_world: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        }
    }

    /// Maps a pixel-space point to world coordinates.
    pub fn apply(&self, p: Point2<f64>) -> Point2<f64> {
        let [a, b, c, d, e, f] = self.pixel_to_world;
        Point2::new(a * p.x + b * p.y + c, d * p.x + e * p.y + f)
    }

    /// Determinant of the linear part (`a·e − b·d`): world area per pixel area, negative when
    /// the frame flips orientation (y down → y up).
    pub fn determinant(&self) -> f64 {
        let [a, b, _, d, e, _] = self.pixel_to_world;
        a * e - b * d
    }

    /// Whether the frame reverses orientation (then rings must be reversed when written in world
    /// units so that outer rings keep a positive area, DESIGN §3).
    pub fn flips_orientation(&self) -> bool {
        self.determinant() < 0.0
    }

    /// The inverse map (world → pixel), as a frame; `None` when the linear part is singular or
    /// not finite.
    pub fn invert(&self) -> Option<Frame> {
        let [a, b, c, d, e, f] = self.pixel_to_world;
        let det = a * e - b * d;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let ia = e / det;
        let ib = -b / det;
        let id = -d / det;
        let ie = a / det;
        let out = [ia, ib, -(ia * c + ib * f), id, ie, -(id * c + ie * f)];
        out.iter().all(|v| v.is_finite()).then_some(Frame {
            pixel_to_world: out,
        })
    }

    /// The composition `outer ∘ self` (first `self`, then `outer`).
    pub fn then(&self, outer: &Frame) -> Frame {
        let [a, b, c, d, e, f] = self.pixel_to_world;
        let [p, q, r, s, t, u] = outer.pixel_to_world;
        Frame {
            pixel_to_world: [
                p * a + q * d,
                p * b + q * e,
                p * c + q * f + r,
                s * a + t * d,
                s * b + t * e,
                s * c + t * f + u,
            ],
        }
    }
}
