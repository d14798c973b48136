//! Void nodes: the deepest point of every hole (maximum of the EDT of the complement).

use serde::{Deserialize, Serialize};

use crate::cores::pixel_center;
use crate::label::{BoundingBox, Hole, Members, RunLabels};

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

/// One void per hole, in hole order, for a mask of `rows × cols` pixels. The largest EDT value
/// of the complement over each hole is found on the hole's bounding box grown by one pixel (the
/// nearest foreground pixel of a hole pixel always lies in it) with [`neusoga_edt::deepest`],
/// which envelopes only the box's rows that can hold it; or, when the boxes together are larger
/// than the image, the EDT is computed once on the whole image (of the hole pixels), then one
/// pass over the holes' runs finds every hole's deepest pixel.
pub(crate) fn voids(
    (rows, cols): (usize, usize),
    holes: &[Hole],
    lab: &(dyn Members + Sync),
) -> Vec<Void> {
    if holes.is_empty() || rows == 0 || cols == 0 {
        return Vec::new();
    }
    let whole = boxes_area((rows, cols), holes) > rows * cols;
    voids_by((rows, cols), holes, lab, whole)
}

impl RunLabels {
    /// The void of every hole (its deepest pixel, see [`Void`]), in hole order: what
    /// [`extract_labelled`](crate::extract_labelled) reports as [`Topology::voids`](crate::Topology::voids).
    ///
    /// They depend on the labelling alone (not on the mask's EDT): an EDT of the hole pixels,
    /// or of each hole's bounding box when those are smaller.
    ///
    /// ```
    /// use ndarray::array;
    /// use neusoga_topo::{Connectivity, RunLabels};
    /// let ring = array![
    ///     [true, true, true, true],
    ///     [true, false, false, true],
    ///     [true, true, true, true],
    /// ];
    /// let l = RunLabels::new(ring.view(), Connectivity::Eight);
    /// let v = l.voids();
    /// assert_eq!(v.len(), 1);
    /// assert_eq!((v[0].hole, v[0].radius), (0, 1.0));
    /// ```
    pub fn voids(&self) -> Vec<Void> {
        voids(self.dim(), self.holes(), self)
    }
}

/// `b` grown by one pixel, within a `rows × cols` image (both at least 1).
fn grown(b: &BoundingBox, (rows, cols): (usize, usize)) -> BoundingBox {
    BoundingBox {
        row_min: b.row_min.saturating_sub(1),
        col_min: b.col_min.saturating_sub(1),
        row_max: (b.row_max + 1).min(rows - 1),
        col_max: (b.col_max + 1).min(cols - 1),
    }
}

/// Total area of the holes' grown bounding boxes.
fn boxes_area(dims: (usize, usize), holes: &[Hole]) -> usize {
    holes
        .iter()
        .map(|h| {
            let g = grown(&h.bbox, dims);
            g.height() * g.width()
        })
        .sum()
}

/// Total area of the grown boxes from which their EDTs are computed in parallel.
#[cfg(feature = "parallel")]
const PARALLEL_AREA: usize = 1 << 16;

/// [`voids`] with one EDT of the whole image (`whole`) or one per grown bounding box.
fn voids_by(
    (rows, cols): (usize, usize),
    holes: &[Hole],
    lab: &(dyn Members + Sync),
    whole: bool,
) -> Vec<Void> {
    if holes.is_empty() || rows == 0 || cols == 0 {
        return Vec::new();
    }
    let found: Vec<Option<([usize; 2], f32)>> = if whole {
        // Only the hole pixels as the transform's foreground: the exterior background counts as
        // a zero, which changes no hole pixel's distance (the lattice points of a disc around a
        // hole pixel that contains no foreground pixel are 4-connected background, so they lie
        // in that hole), and it keeps the transform's runs short.
        let d = neusoga_edt::distance_transform(lab.hole_mask().view());
        deepest_per_hole(holes.len(), lab, |r, c| d[[r, c]])
    } else {
        let one = |h: &Hole| {
            // the largest distance over the hole's runs, from the EDT of the box's background
            // (only the rows that can hold it are enveloped), then the central tied pixel
            let g = grown(&h.bbox, (rows, cols));
            let mut runs = Vec::new();
            lab.hole_runs_of(h, &mut |r, c0, c1| {
                runs.push([r - g.row_min, c0 - g.col_min, c1 - g.col_min]);
            });
            // (`InvalidRun` cannot occur: the hole's runs are maximal, in raster order and
            // inside its grown box; an empty hole has no void)
            let d = neusoga_edt::deepest(lab.background_in(&g).view(), &runs).ok()??;
            let pixels: Vec<[usize; 2]> = d
                .pixels
                .iter()
                .map(|p| [p[0] + g.row_min, p[1] + g.col_min])
                .collect();
            central(&pixels).map(|p| (p, d.distance))
        };
        // in parallel when the boxes are worth a task each (like the EDT's own threshold)
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            if boxes_area((rows, cols), holes) >= PARALLEL_AREA && holes.len() > 1 {
                holes.par_iter().map(one).collect()
            } else {
                holes.iter().map(one).collect()
            }
        }
        #[cfg(not(feature = "parallel"))]
        {
            holes.iter().map(one).collect()
        }
    };
    holes
        .iter()
        .zip(found)
        .filter_map(|(h, f)| {
            f.map(|(pixel, radius)| Void {
                center: pixel_center(pixel),
                pixel,
                radius: radius as f64,
                hole: h.id,
                component: h.component,
            })
        })
        .collect()
}

/// [`deepest`] for every hole at once, in one pass over the holes' runs.
fn deepest_per_hole(
    n: usize,
    lab: &dyn Members,
    value: impl Fn(usize, usize) -> f32,
) -> Vec<Option<([usize; 2], f32)>> {
    let mut best = vec![f32::NEG_INFINITY; n];
    let mut ties: Vec<Vec<[usize; 2]>> = vec![Vec::new(); n];
    lab.hole_runs(&mut |h, r, c0, c1| {
        let (Some(b), Some(t)) = (best.get_mut(h), ties.get_mut(h)) else {
            return;
        };
        for c in c0..c1 {
            let v = value(r, c);
            if v > *b {
                *b = v;
                t.clear();
                t.push([r, c]);
            } else if v == *b {
                t.push([r, c]);
            }
        }
    });
    ties.iter()
        .zip(best)
        .map(|(t, b)| central(t).map(|p| (p, b)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::label::label;
    use crate::{Connectivity, RunLabels};
    use ndarray::Array2;
    use proptest::prelude::*;

    /// The definition: per hole, the pixels at the largest distance to a foreground pixel
    /// (brute force), the one closest to their centroid.
    fn reference(
        mask: &Array2<bool>,
        hole_labels: &Array2<u32>,
        n: usize,
    ) -> Vec<([usize; 2], f32)> {
        let fg: Vec<(i64, i64)> = mask
            .indexed_iter()
            .filter(|(_, &v)| v)
            .map(|((r, c), _)| (r as i64, c as i64))
            .collect();
        (1..=n as u32)
            .map(|h| {
                let mut best = f32::NEG_INFINITY;
                let mut ties = Vec::new();
                for ((r, c), &l) in hole_labels.indexed_iter() {
                    if l != h {
                        continue;
                    }
                    let d2 = fg
                        .iter()
                        .map(|&(fr, fc)| (fr - r as i64).pow(2) + (fc - c as i64).pow(2))
                        .min()
                        .unwrap_or(i64::MAX);
                    let d = (d2 as f32).sqrt();
                    if d > best {
                        best = d;
                        ties.clear();
                    }
                    if d == best {
                        ties.push([r, c]);
                    }
                }
                (central(&ties).unwrap_or([0, 0]), best)
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(150))]
        /// Both ways of computing the distances (one EDT of the hole pixels, or one per grown
        /// box) and both labellings give the definition's voids; lines of random slopes make
        /// many holes whose boxes overlap.
        #[test]
        fn voids_match_the_definition(
            rows in 3usize..28, cols in 3usize..28, lines in 1usize..6, seed in any::<u64>(),
            eight in any::<bool>(),
        ) {
            let mut st = seed | 1;
            let mut next = move || { st ^= st << 13; st ^= st >> 7; st ^= st << 17; st };
            let params: Vec<(i64, i64, i64)> = (0..lines)
                .map(|_| ((next() % 7) as i64 - 3, (next() % 7) as i64 - 3, (next() % 40) as i64))
                .collect();
            let mask = Array2::from_shape_fn((rows, cols), |(r, c)| {
                let (r, c) = (r as i64, c as i64);
                r == 0 || c == 0 || r + 1 == rows as i64 || c + 1 == cols as i64
                    || params.iter().any(|&(a, b, k)| (a * r + b * c + k).rem_euclid(9) == 0)
            });
            let conn = if eight { Connectivity::Eight } else { Connectivity::Four };
            let images = label(mask.view(), conn);
            let runs = RunLabels::new(mask.view(), conn);
            let want = reference(&mask, &images.hole_labels, images.holes.len());
            for whole in [false, true] {
                for lab in [&images as &(dyn Members + Sync), &runs] {
                    let got = voids_by(mask.dim(), &images.holes, lab, whole);
                    prop_assert_eq!(got.len(), want.len());
                    for (v, (p, d)) in got.iter().zip(&want) {
                        prop_assert_eq!((v.pixel, v.radius), (*p, *d as f64), "whole {}", whole);
                    }
                }
            }
            prop_assert_eq!(runs.voids(), voids((rows, cols), &images.holes, &images));
        }
    }
}
