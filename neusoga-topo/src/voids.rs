//! Void nodes: the deepest point of every hole (maximum of the EDT of the complement).

use ndarray::{s, Array2, ArrayView2};
use serde::{Deserialize, Serialize};

use crate::cores::pixel_center;
use crate::label::{BoundingBox, Hole, Members};

/// The deepest point of a hole: the centre of the largest disc inside the hole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Void {
    /// Centre `[x, y]` in pixel coordinates (pixel centre).
    pub center: [f64; 2],
    /// `[row, col]` of the void pixel.
    pub pixel: [usize; 2],
    /// Distance from the void pixel's centre to the nearest foreground pixel centre, in pixels.
    pub radius: f64,
    /// The hole it marks.
    pub hole: usize,
    /// The component enclosing the hole.
    pub component: usize,
}

/// Among the pixels `visit` reports (in raster order), the one maximising `value`; ties go to
/// the tied pixel closest to the centroid of the tied pixels, then to the raster-first one.
pub(crate) fn deepest(
    visit: impl FnOnce(&mut dyn FnMut(usize, usize)),
    value: impl Fn(usize, usize) -> f32,
) -> Option<([usize; 2], f32)> {
    let mut best = f32::NEG_INFINITY;
    let mut ties: Vec<[usize; 2]> = Vec::new();
    visit(&mut |r, c| {
        let v = value(r, c);
        if v > best {
            best = v;
            ties.clear();
            ties.push([r, c]);
        } else if v == best {
            ties.push([r, c]);
        }
    });
    central(&ties).map(|p| (p, best))
}

/// The pixel of `set` closest to the set's centroid (raster-first on ties; `set` in raster
/// order).
pub(crate) fn central(set: &[[usize; 2]]) -> Option<[usize; 2]> {
    if set.len() <= 1 {
        return set.first().copied();
    }
    let n = set.len() as f64;
    let mr = set.iter().map(|p| p[0] as f64).sum::<f64>() / n;
    let mc = set.iter().map(|p| p[1] as f64).sum::<f64>() / n;
    let mut best = None;
    let mut best_d = f64::INFINITY;
    for p in set {
        let d = (p[0] as f64 - mr).powi(2) + (p[1] as f64 - mc).powi(2);
        if d < best_d {
            best_d = d;
            best = Some(*p);
        }
    }
    best
}

/// One void per hole, in hole order. The EDT of the complement is computed on each hole's
/// bounding box grown by one pixel (the nearest foreground pixel of a hole pixel always lies in
/// it), or once on the whole image (of the hole pixels) when the boxes together are larger than
/// the image.
pub(crate) fn voids(mask: ArrayView2<bool>, holes: &[Hole], lab: &dyn Members) -> Vec<Void> {
    if holes.is_empty() {
        return Vec::new();
    }
    let (rows, cols) = mask.dim();
    let grown = |b: &BoundingBox| BoundingBox {
        row_min: b.row_min.saturating_sub(1),
        col_min: b.col_min.saturating_sub(1),
        row_max: (b.row_max + 1).min(rows - 1),
        col_max: (b.col_max + 1).min(cols - 1),
    };
    let total: usize = holes
        .iter()
        .map(|h| {
            let g = grown(&h.bbox);
            g.height() * g.width()
        })
        .sum();
    let whole: Option<Array2<f32>> = if total > rows * cols {
        // Only the hole pixels as the transform's foreground: the exterior background counts as
        // a zero, which changes no hole pixel's distance (the lattice points of a disc around a
        // hole pixel that contains no foreground pixel are 4-connected background, so they lie
        // in that hole), and it keeps the transform's runs short.
        Some(neusoga_edt::distance_transform(lab.hole_mask().view()))
    } else {
        None
    };
    let mut out = Vec::with_capacity(holes.len());
    for h in holes {
        let g = grown(&h.bbox);
        let member = |f: &mut dyn FnMut(usize, usize)| lab.hole_pixels(h, f);
        let found = match &whole {
            Some(d) => deepest(member, |r, c| d[[r, c]]),
            None => {
                let crop = mask
                    .slice(s![g.row_min..=g.row_max, g.col_min..=g.col_max])
                    .mapv(|v| !v);
                let d = neusoga_edt::distance_transform(crop.view());
                deepest(member, |r, c| d[[r - g.row_min, c - g.col_min]])
            }
        };
        if let Some((pixel, radius)) = found {
            out.push(Void {
                center: pixel_center(pixel),
                pixel,
                radius: radius as f64,
                hole: h.id,
                component: h.component,
            });
        }
    }
    out
}
