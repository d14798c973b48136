//! Regular sampling grids.

use crate::SplineError;
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// A regular grid of sample points `(x0 + c·dx, y0 + r·dy)` for `c < cols`, `r < rows`.
///
/// Rasters sampled on a grid are `Array2<f64>` indexed `[row, col]`. For an image of
/// `width × height` pixels, [`Grid::pixel_centers`] gives the pixel centres `(c + 0.5, r + 0.5)`
/// of the crate-wide pixel convention (pixel `(r, c)` is the square `[c, c+1] × [r, r+1]`).
///
/// ```
/// use neusoga_areaspline::Grid;
/// let g = Grid::pixel_centers(4, 3);
/// assert_eq!((g.cols, g.rows), (4, 3));
/// assert_eq!(g.point(2, 1).x, 1.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// x of column 0.
    pub x0: f64,
    /// y of row 0.
    pub y0: f64,
    /// Column spacing (must be positive).
    pub dx: f64,
    /// Row spacing (must be positive).
    pub dy: f64,
    /// Number of columns (≥ 1).
    pub cols: usize,
    /// Number of rows (≥ 1).
    pub rows: usize,
}

impl Grid {
    /// A grid from its origin, spacings and size (not validated until used; see
    /// [`Grid::validate`]).
    pub fn new(x0: f64, y0: f64, dx: f64, dy: f64, cols: usize, rows: usize) -> Grid {
        Grid {
            x0,
            y0,
            dx,
            dy,
            cols,
            rows,
        }
    }

    /// The centres `(c + 0.5, r + 0.5)` of a `width × height` pixel image.
    pub fn pixel_centers(width: usize, height: usize) -> Grid {
        Grid::new(0.5, 0.5, 1.0, 1.0, width, height)
    }

    /// A `cols × rows` grid whose first and last samples lie on the corners of the rectangle
    /// `[xmin, xmax] × [ymin, ymax]` (`dx = (xmax − xmin)/(cols − 1)`; a single column or row
    /// sits at `xmin` / `ymin`).
    pub fn covering(xmin: f64, xmax: f64, ymin: f64, ymax: f64, cols: usize, rows: usize) -> Grid {
        let dx = if cols > 1 {
            (xmax - xmin) / (cols - 1) as f64
        } else {
            1.0
        };
        let dy = if rows > 1 {
            (ymax - ymin) / (rows - 1) as f64
        } else {
            1.0
        };
        Grid::new(xmin, ymin, dx, dy, cols, rows)
    }

    /// The sample point of row `r`, column `c`: exactly `(x0 + c·dx, y0 + r·dy)` as computed by
    /// the raster routines, so point evaluation at it reproduces the raster.
    #[inline]
    pub fn point(&self, row: usize, col: usize) -> Point2<f64> {
        Point2::new(self.x(col), self.y(row))
    }

    /// x of column `c`.
    #[inline]
    pub fn x(&self, col: usize) -> f64 {
        self.x0 + col as f64 * self.dx
    }

    /// y of row `r`.
    #[inline]
    pub fn y(&self, row: usize) -> f64 {
        self.y0 + row as f64 * self.dy
    }

    /// The error for this grid, with `reason`.
    pub(crate) fn error(&self, reason: &'static str) -> SplineError {
        SplineError::Grid {
            reason,
            x0: self.x0,
            y0: self.y0,
            dx: self.dx,
            dy: self.dy,
            cols: self.cols,
            rows: self.rows,
        }
    }

    /// Checks that the grid is non-empty with finite origin and positive finite spacings.
    pub fn validate(&self) -> Result<(), SplineError> {
        let err = |reason| self.error(reason);
        if self.cols == 0 || self.rows == 0 {
            return Err(err("the grid has no samples"));
        }
        if !(self.x0.is_finite() && self.y0.is_finite()) {
            return Err(err("the origin is not finite"));
        }
        if !(self.dx.is_finite() && self.dx > 0.0 && self.dy.is_finite() && self.dy > 0.0) {
            return Err(err("spacings must be positive and finite"));
        }
        let xe = self.x(self.cols - 1);
        let ye = self.y(self.rows - 1);
        if !(xe.is_finite() && ye.is_finite()) {
            return Err(err("the grid extent is not finite"));
        }
        if self.cols.checked_mul(self.rows).is_none() {
            return Err(err("the grid is too large"));
        }
        Ok(())
    }
}
