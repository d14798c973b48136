//! Normalisation, orthographic projection and rasterisation of 3-D data.

use std::borrow::Cow;
use std::path::Path;

use nalgebra::{Point2, Point3, Vector3};
use ndarray::{Array2, ArrayView2};

use super::error::ObserveError;
use super::frame::{Frame, View};
use super::mesh::Mesh;
use super::outliers::{outlier_warning, robust_norm, trim_points};
use super::{Fit, Observation, ObserveOptions};
use crate::Warning;

/// The similarity that maps 3-D data into the unit ball: `p ↦ (p − center) / scale`.
///
/// `center` is the centre of the axis-aligned bounding box and `scale` the largest distance of
/// a point from it, so the normalised data touches the unit sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normalization {
    /// Centre of the bounding box, input units.
    pub center: Point3<f64>,
    /// Largest distance from `center`, input units (> 0).
    pub scale: f64,
}

impl Normalization {
    /// The normalisation of a point set; `None` when it is empty, not finite, or all points
    /// coincide.
    pub fn of(points: &[Point3<f64>]) -> Option<Normalization> {
        let first = points.first()?;
        let mut lo = first.coords;
        let mut hi = first.coords;
        for p in points {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        // Halves first and each distance rescaled by its largest component, so that neither
        // the centre nor a squared coordinate overflows (or underflows) for finite inputs near
        // the ends of the f64 range.
        let center = Point3::from(lo * 0.5 + hi * 0.5);
        let scale = points
            .iter()
            .map(|p| robust_norm(&(p - center)))
            .fold(0.0f64, f64::max);
        (scale.is_finite() && scale > 0.0).then_some(Normalization { center, scale })
    }

    /// Maps a point into the unit ball.
    pub fn apply(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from((p - self.center) / self.scale)
    }
}

/// An orthographic projection of normalised 3-D data onto a square canvas.
///
/// A point `p` has view coordinates `u = n(p)·û`, `v = n(p)·v̂` (`n` the [`Normalization`],
/// `(û, v̂, ŵ)` the [`View::basis`]); its pixel position is
/// `x = N/2 + k (u − u_c)`, `y = N/2 − k (v − v_c)` for a canvas of `N × N` pixels.
/// With [`Fit::Bounds`] `(u_c, v_c)` is the centre of the projected bounding box and `k` makes its
/// longer side span `N − 2·margin` pixels; with [`Fit::UnitSphere`] `(u_c, v_c) = (0, 0)` and the
/// unit disc spans `N − 2·margin` pixels (the same scale in every view).
#[derive(Clone, Debug, PartialEq)]
pub struct Projection {
    /// The view's basis `(u, v, w)`.
    pub basis: [Vector3<f64>; 3],
    /// The normalisation applied first.
    pub normalization: Normalization,
    /// Pixels per normalised unit (`k`).
    pub pixels_per_unit: f64,
    /// The view coordinates `(u_c, v_c)` that land on the canvas centre.
    pub center_uv: [f64; 2],
    /// Canvas side `N` in pixels.
    pub resolution: usize,
}

/// A canvas of `resolution` px (in `1..=32768`) with a `margin` (a fraction in `[0, 0.5)`) on
/// each side, or the error naming the bad option.
pub(crate) fn check_canvas(resolution: usize, margin: f64) -> Result<(), ObserveError> {
    if resolution == 0 || resolution > 1 << 15 {
        return Err(ObserveError::InvalidOption {
            option: "resolution".into(),
            message: format!("expected 1..=32768 pixels, found {resolution}"),
        });
    }
    if !(margin.is_finite() && (0.0..0.5).contains(&margin)) {
        return Err(ObserveError::InvalidOption {
            option: "margin".into(),
            message: format!("expected a fraction of the resolution in [0, 0.5), found {margin}"),
        });
    }
    Ok(())
}

/// A `resolution²` canvas within the pixel budget `max_pixels`
/// ([`ObserveOptions::max_pixels`](super::ObserveOptions::max_pixels)).
pub(crate) fn check_canvas_pixels(resolution: usize, max_pixels: u64) -> Result<(), ObserveError> {
    let pixels = (resolution as u64).saturating_mul(resolution as u64);
    if pixels > max_pixels {
        return Err(ObserveError::InvalidOption {
            option: "resolution".into(),
            message: format!(
                "a {resolution}² canvas has {pixels} pixels, more than the budget of {max_pixels} (ObserveOptions::max_pixels)"
            ),
        });
    }
    Ok(())
}

impl Projection {
    /// Sets up the projection of `points` (the mesh vertices or the cloud) for a view.
    pub fn new(
        points: &[Point3<f64>],
        view: &View,
        resolution: usize,
        margin: f64,
        fit: Fit,
        name: &Path,
    ) -> Result<Projection, ObserveError> {
        check_canvas(resolution, margin)?;
        if let Some((i, bad)) = points
            .iter()
            .enumerate()
            .find_map(|(i, p)| p.coords.iter().find(|c| !c.is_finite()).map(|c| (i, *c)))
        {
            return Err(ObserveError::NonFinite {
                path: name.to_path_buf(),
                location: format!("vertex {i}"),
                value: bad,
            });
        }
        let normalization =
            Normalization::of(points).ok_or_else(|| unnormalizable(points, name))?;
        let basis = view.basis()?;
        let n = resolution as f64;
        let usable = n * (1.0 - 2.0 * margin);
        let (center_uv, span) = match fit {
            Fit::UnitSphere => ([0.0, 0.0], 2.0),
            Fit::Bounds => {
                let (mut u0, mut u1, mut v0, mut v1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
                for p in points {
                    let q = normalization.apply(p).coords;
                    let (u, v) = (q.dot(&basis[0]), q.dot(&basis[1]));
                    u0 = u0.min(u);
                    u1 = u1.max(u);
                    v0 = v0.min(v);
                    v1 = v1.max(v);
                }
                let span = (u1 - u0).max(v1 - v0);
                // A view that sees everything edge-on collapses to a point: fall back to the
                // unit disc so that the frame stays invertible.
                let span = if span > 1e-12 { span } else { 2.0 };
                ([(u0 + u1) * 0.5, (v0 + v1) * 0.5], span)
            }
        };
        Ok(Projection {
            basis,
            normalization,
            pixels_per_unit: usable / span,
            center_uv,
            resolution,
        })
    }

    /// Pixel position of a 3-D point.
    pub fn to_pixel(&self, p: &Point3<f64>) -> Point2<f64> {
        let q = self.normalization.apply(p).coords;
        let half = self.resolution as f64 * 0.5;
        let k = self.pixels_per_unit;
        Point2::new(
            half + k * (q.dot(&self.basis[0]) - self.center_uv[0]),
            half - k * (q.dot(&self.basis[1]) - self.center_uv[1]),
        )
    }

    /// The pixel → world frame: world coordinates are the input's own units measured along the
    /// view's `û` (right) and `v̂` (up) axes, i.e. `(p·û, p·v̂)` for the 3-D point `p` seen at
    /// that pixel. The frame flips orientation (y down → y up).
    pub fn frame(&self) -> Frame {
        let s = self.normalization.scale;
        let k = self.pixels_per_unit;
        let half = self.resolution as f64 * 0.5;
        let c = self.normalization.center.coords;
        let a = s / k;
        Frame {
            pixel_to_world: [
                a,
                0.0,
                s * self.center_uv[0] - a * half + c.dot(&self.basis[0]),
                0.0,
                -a,
                s * self.center_uv[1] + a * half + c.dot(&self.basis[1]),
            ],
        }
    }
}

/// Why finite `points` have no [`Normalization`]: they all coincide, or their distances from
/// the centre exceed `f64::MAX`.
fn unnormalizable(points: &[Point3<f64>], name: &Path) -> ObserveError {
    let distinct = points.iter().any(|p| *p != points[0]);
    let message = if distinct {
        let largest = points
            .iter()
            .flat_map(|p| p.coords.iter().map(|c| c.abs()))
            .fold(0.0f64, f64::max);
        format!(
            "coordinates up to {largest:e} spread too far for f64 distances; expected \
             distances from the centre below {:e} (rescale the input)",
            f64::MAX
        )
    } else {
        format!(
            "{} point(s) that all coincide; expected at least two distinct points",
            points.len()
        )
    };
    ObserveError::Degenerate {
        path: name.to_path_buf(),
        message,
    }
}

/// Fills every pixel whose centre `(c + 0.5, r + 0.5)` lies in the closed triangle `t`
/// (pixel coordinates, DESIGN §3). Degenerate (zero-area) triangles fill nothing.
pub fn fill_triangle(mask: &mut Array2<bool>, t: &[Point2<f64>; 3]) {
    let (h, w) = mask.dim();
    let [a, mut b, mut c] = *t;
    let area2 = (b - a).perp(&(c - a));
    if !area2.is_finite() || area2 == 0.0 {
        return;
    }
    if area2 < 0.0 {
        std::mem::swap(&mut b, &mut c);
    }
    let ymin = a.y.min(b.y).min(c.y);
    let ymax = a.y.max(b.y).max(c.y);
    let xmin = a.x.min(b.x).min(c.x);
    let xmax = a.x.max(b.x).max(c.x);
    let r0 = (ymin - 0.5).ceil().max(0.0);
    let r1 = (ymax - 0.5).floor().min(h as f64 - 1.0);
    if r0 > r1 || xmax < 0.5 - 1.0 || xmin > w as f64 {
        return;
    }
    let edges = [(a, b), (b, c), (c, a)];
    const EPS: f64 = 1e-9;
    for r in r0 as usize..=r1 as usize {
        let y = r as f64 + 0.5;
        let (mut xl, mut xr) = (xmin, xmax);
        let mut empty = false;
        for (p, q) in edges {
            // Inside (counter-clockwise in these coordinates): (q − p) × (x − p) ≥ 0, i.e.
            // A·x + B ≥ 0 with A = −(q.y − p.y), B = (q.x − p.x)(y − p.y) + (q.y − p.y) p.x.
            let dy = q.y - p.y;
            let dx = q.x - p.x;
            let bterm = dx * (y - p.y);
            if dy == 0.0 {
                if bterm < 0.0 {
                    empty = true;
                    break;
                }
            } else {
                let x = p.x + bterm / dy;
                if dy < 0.0 {
                    xl = xl.max(x);
                } else {
                    xr = xr.min(x);
                }
            }
        }
        if empty {
            continue;
        }
        let c0 = (xl - EPS - 0.5).ceil().max(0.0);
        let c1 = (xr + EPS - 0.5).floor().min(w as f64 - 1.0);
        if c0 > c1 {
            continue;
        }
        let mut row = mask.row_mut(r);
        for v in row
            .iter_mut()
            .skip(c0 as usize)
            .take((c1 - c0) as usize + 1)
        {
            *v = true;
        }
    }
}

/// Rasterises triangles given in pixel coordinates onto a `height × width` mask: a pixel is set
/// when its centre lies in some closed triangle (an exact silhouette, no sampling).
pub fn rasterize_triangles(
    triangles: &[[Point2<f64>; 3]],
    width: usize,
    height: usize,
) -> Array2<bool> {
    let mut mask = Array2::from_elem((height, width), false);
    for t in triangles {
        fill_triangle(&mut mask, t);
    }
    mask
}

/// Projects a mesh for a view: normalise, project orthographically, rasterise the triangles at
/// `opts.resolution`² (see [`Projection`]). `source` is recorded in the observation.
pub fn project_mesh(
    mesh: &Mesh,
    view: &View,
    opts: &ObserveOptions,
    source: &str,
) -> Result<Observation, ObserveError> {
    let name = Path::new(source);
    check_canvas_pixels(opts.resolution, opts.max_pixels)?;
    mesh.validate(name)?;
    if mesh.triangles.is_empty() {
        return Err(ObserveError::Degenerate {
            path: name.to_path_buf(),
            message: format!(
                "mesh with {} vertices and no faces; expected at least one triangle",
                mesh.vertices.len()
            ),
        });
    }
    // Normalise over the vertices that faces use, so stray points do not shrink the object.
    let mut used = vec![false; mesh.vertices.len()];
    for t in &mesh.triangles {
        for &k in t {
            used[k] = true;
        }
    }
    let pts: Vec<Point3<f64>> = mesh
        .vertices
        .iter()
        .zip(&used)
        .filter_map(|(p, &u)| u.then_some(*p))
        .collect();
    let proj = Projection::new(&pts, view, opts.resolution, opts.margin, opts.fit, name)?;
    let px: Vec<Point2<f64>> = mesh.vertices.iter().map(|p| proj.to_pixel(p)).collect();
    let n = opts.resolution;
    let mut mask = Array2::from_elem((n, n), false);
    for t in &mesh.triangles {
        fill_triangle(&mut mask, &[px[t[0]], px[t[1]], px[t[2]]]);
    }
    Ok(Observation {
        mask,
        image: None,
        frame: proj.frame(),
        source: source.to_string(),
        view: view.name(),
        input_points: mesh.vertices.len(),
        warnings: Vec::new(),
    })
}

/// Nearest-neighbour distances of a sample of `points` (at most `max_queries`, evenly strided)
/// to the whole set, with a uniform grid. Coincident duplicates are skipped (distance 0 is not a
/// spacing); the search stops 16 grid rings out, so a far outlier gets the nearest point found
/// within that range, or none.
///
/// Distances are in input units; at extreme scales (|extent| beyond 2^±400) the search runs in a
/// frame rescaled by a power of two, so that clouds scaled by 1e160 or 1e-200 find the same
/// neighbours (a distance beyond `f64::MAX` comes back infinite).
pub fn nearest_neighbor_distances(points: &[Point3<f64>], max_queries: usize) -> Vec<f64> {
    let (mut distances, unit) = scaled_nearest_neighbor_distances(points, max_queries);
    if unit != 1.0 {
        distances.iter_mut().for_each(|d| *d /= unit);
    }
    distances
}

/// [`nearest_neighbor_distances`] in units of `1 / unit`: `unit` is 1 unless the extent is
/// beyond 2^±400, when it is the power of two that brings the largest half-extent near 1.
fn scaled_nearest_neighbor_distances(
    points: &[Point3<f64>],
    max_queries: usize,
) -> (Vec<f64>, f64) {
    let unit = points.first().map_or(1.0, |_| extreme_scale_unit(points));
    if unit == 1.0 {
        return (grid_nearest_neighbor_distances(points, max_queries), 1.0);
    }
    let rescaled: Vec<Point3<f64>> = points.iter().map(|p| p * unit).collect();
    (
        grid_nearest_neighbor_distances(&rescaled, max_queries),
        unit,
    )
}

/// 1, or the power of two `2^-e` (`e` in −1000..=1000) with the cloud's largest half-extent
/// `≈ 2^e` when that is beyond 2^±400 (squared distances would overflow or underflow).
fn extreme_scale_unit(points: &[Point3<f64>]) -> f64 {
    let mut lo = points[0].coords;
    let mut hi = points[0].coords;
    for p in points {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    let half = (hi * 0.5 - lo * 0.5).amax();
    let bound = 2f64.powi(400);
    if !(half.is_finite() && half > 0.0) || (half < bound && half > 1.0 / bound) {
        return 1.0;
    }
    let e = (half.log2().floor() as i64).clamp(-1000, 1000);
    f64::from_bits(((1023 - e) as u64) << 52)
}

/// The grid search behind [`nearest_neighbor_distances`], in the points' own units.
fn grid_nearest_neighbor_distances(points: &[Point3<f64>], max_queries: usize) -> Vec<f64> {
    let n = points.len();
    if n < 2 {
        return Vec::new();
    }
    let mut lo = points[0].coords;
    let mut hi = points[0].coords;
    for p in points {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    let ext = hi - lo;
    let diag = ext.norm();
    if !(diag.is_finite() && diag > 0.0) {
        return Vec::new();
    }
    // Surface samples: about sqrt(n) cells across the diagonal; at most 128 cells per axis.
    let cell = (diag / (n as f64).sqrt()).max(diag / 128.0);
    let dims: [usize; 3] =
        std::array::from_fn(|k| ((ext[k] / cell).floor() as usize + 1).clamp(1, 129));
    let idx_of = |p: &Point3<f64>| -> [usize; 3] {
        std::array::from_fn(|k| (((p[k] - lo[k]) / cell) as usize).min(dims[k] - 1))
    };
    let lin = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
    let ncell = dims[0] * dims[1] * dims[2];
    let mut start = vec![0u32; ncell + 1];
    for p in points {
        start[lin(idx_of(p)) + 1] += 1;
    }
    for i in 0..ncell {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut order = vec![0u32; n];
    for (i, p) in points.iter().enumerate() {
        let l = lin(idx_of(p));
        order[fill[l] as usize] = i as u32;
        fill[l] += 1;
    }
    let stride = n.div_ceil(max_queries.max(1)).max(1);
    // Isolated outliers stop the search after 16 rings (they say nothing about the spacing).
    let max_ring = dims.iter().copied().max().unwrap_or(1).min(16);
    let mut out = Vec::with_capacity(n / stride + 1);
    for qi in (0..n).step_by(stride) {
        let q = &points[qi];
        let c = idx_of(q);
        let mut best = f64::INFINITY;
        for ring in 0..=max_ring {
            let r = ring as isize;
            for dz in -r..=r {
                for dy in -r..=r {
                    for dx in -r..=r {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != r {
                            continue;
                        }
                        let cc = [c[0] as isize + dx, c[1] as isize + dy, c[2] as isize + dz];
                        if cc
                            .iter()
                            .zip(&dims)
                            .any(|(&v, &d)| v < 0 || v >= d as isize)
                        {
                            continue;
                        }
                        let l = lin([cc[0] as usize, cc[1] as usize, cc[2] as usize]);
                        for &j in &order[start[l] as usize..start[l + 1] as usize] {
                            let d = (points[j as usize] - q).norm();
                            if d > 0.0 && d < best {
                                best = d;
                            }
                        }
                    }
                }
            }
            if best <= ring as f64 * cell {
                break;
            }
        }
        if best.is_finite() {
            out.push(best);
        }
    }
    out
}

/// The `q`-quantile (0 ≤ q ≤ 1, nearest rank) of a non-empty slice.
fn quantile(values: &mut [f64], q: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let k = ((values.len() - 1) as f64 * q).round() as usize;
    values[k.min(values.len() - 1)]
}

/// Radii used to turn a point cloud into a solid silhouette, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplatRadii {
    /// The point spacing in pixels: the `spacing_quantile` of 3-D nearest-neighbour distances
    /// times the projection's pixels per input unit.
    pub spacing: f64,
    /// Disc radius each point is splatted with.
    pub splat: f64,
    /// Radius of the morphological closing.
    pub closing: f64,
    /// Enclosed holes whose inscribed radius (largest EDT inside) is at most this are filled.
    pub hole: f64,
}

/// Fills every background component (4-connected) that does not touch the image border and
/// whose inscribed radius — the largest distance from one of its pixel centres to the nearest
/// foreground pixel centre, by the exact EDT — is at most `max_radius` pixels. Returns the
/// number of holes filled.
pub fn fill_small_holes(mask: &mut Array2<bool>, max_radius: f64) -> usize {
    if max_radius <= 0.0 {
        return 0;
    }
    let (h, w) = mask.dim();
    let background = mask.mapv(|v| !v);
    let depth = neusoga_edt::distance_transform(background.view());
    // The background as runs `(row, c0, c1)` (columns `c0..c1`), row after row; runs of
    // adjacent rows that share a column are 4-connected, joined by union–find.
    let mut runs: Vec<(usize, usize, usize)> = Vec::new();
    let mut row_start = Vec::with_capacity(h + 1);
    for (r, row) in background.rows().into_iter().enumerate() {
        row_start.push(runs.len());
        let mut c = 0;
        while c < w {
            if row[c] {
                let c0 = c;
                while c < w && row[c] {
                    c += 1;
                }
                runs.push((r, c0, c));
            } else {
                c += 1;
            }
        }
    }
    row_start.push(runs.len());
    let mut parent: Vec<usize> = (0..runs.len()).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for r in 1..h {
        let (mut i, mut j) = (row_start[r - 1], row_start[r]);
        while i < row_start[r] && j < row_start[r + 1] {
            let ((_, a0, a1), (_, b0, b1)) = (runs[i], runs[j]);
            if a0 < b1 && b0 < a1 {
                let (ra, rb) = (find(&mut parent, i), find(&mut parent, j));
                parent[ra.max(rb)] = ra.min(rb);
            }
            if a1 < b1 {
                i += 1;
            } else {
                j += 1;
            }
        }
    }
    // per component: whether it touches the border, and its deepest pixel
    let mut border = vec![false; runs.len()];
    let mut deepest = vec![0.0f32; runs.len()];
    for (k, &(r, c0, c1)) in runs.iter().enumerate() {
        let root = find(&mut parent, k);
        border[root] |= r == 0 || r + 1 == h || c0 == 0 || c1 == w;
        let d = (c0..c1)
            .map(|c| depth[(r, c)])
            .fold(deepest[root], f32::max);
        deepest[root] = d;
    }
    let fills = |root: usize| !border[root] && f64::from(deepest[root]) <= max_radius;
    for (k, &(r, c0, c1)) in runs.iter().enumerate() {
        if fills(find(&mut parent, k)) {
            for c in c0..c1 {
                mask[(r, c)] = true;
            }
        }
    }
    (0..runs.len())
        .filter(|&k| parent[k] == k && fills(k))
        .count()
}

/// Morphological closing with a Euclidean disc of radius `radius` pixels, on the exact EDT:
/// dilation `D = {EDT(¬mask) ≤ radius}`, then erosion `{EDT(D) > radius}`. The result contains
/// `mask` (a closing is extensive); pixels outside the image count as neither.
pub fn close_mask(mask: ArrayView2<bool>, radius: f64) -> Array2<bool> {
    dilate_erode(mask, radius, radius)
}

/// Dilates the mask by `grow` then erodes by `shrink` (both Euclidean discs, exact EDT).
fn dilate_erode(mask: ArrayView2<bool>, grow: f64, shrink: f64) -> Array2<bool> {
    let complement = mask.mapv(|v| !v);
    let to_fg = neusoga_edt::distance_transform(complement.view());
    let grow = grow as f32;
    let dilated = to_fg.mapv(|d| d <= grow);
    if shrink <= 0.0 {
        return dilated;
    }
    let depth = neusoga_edt::distance_transform(dilated.view());
    let shrink = shrink as f32;
    // Where the dilation covers the whole image there is no background: `distance_transform`
    // returns +inf everywhere and every pixel stays.
    depth.mapv(|d| d > shrink)
}

/// Projects a point cloud for a view: splat every point to its pixel, then close
/// morphologically with radii from the point spacing (see the module documentation for the
/// rule); `source` is recorded in the observation.
pub fn project_points(
    points: &[Point3<f64>],
    view: &View,
    opts: &ObserveOptions,
    source: &str,
) -> Result<Observation, ObserveError> {
    project_points_with_radii(points, view, opts, source).map(|(o, _)| o)
}

/// [`project_points`], also returning the radii that were used.
pub fn project_points_with_radii(
    points: &[Point3<f64>],
    view: &View,
    opts: &ObserveOptions,
    source: &str,
) -> Result<(Observation, SplatRadii), ObserveError> {
    let name = Path::new(source);
    check_canvas_pixels(opts.resolution, opts.max_pixels)?;
    opts.points.validate()?;
    let input_points = points.len();
    let (kept, warning) = trimmed(points, opts.points.trim);
    let points = kept.as_ref();
    let proj = Projection::new(points, view, opts.resolution, opts.margin, opts.fit, name)?;
    let radii = splat_radii(points, &proj, opts)?;
    let n = opts.resolution;
    let mut seeds = Array2::from_elem((n, n), false);
    for p in points {
        let q = proj.to_pixel(p);
        if q.x >= 0.0 && q.y >= 0.0 {
            let (c, r) = (q.x as usize, q.y as usize);
            if let Some(v) = seeds.get_mut((r, c)) {
                *v = true;
            }
        }
    }
    let mut mask = dilate_erode(seeds.view(), radii.splat + radii.closing, radii.closing);
    fill_small_holes(&mut mask, radii.hole);
    Ok((
        Observation {
            mask,
            image: None,
            frame: proj.frame(),
            source: source.to_string(),
            view: view.name(),
            input_points,
            warnings: warning.into_iter().collect(),
        },
        radii,
    ))
}

/// The points that [`PointOptions::trim`](super::PointOptions::trim) keeps, with the warning
/// that says how many it left out, or (without trimming) the warning about far outliers.
fn trimmed(points: &[Point3<f64>], trim: f64) -> (Cow<'_, [Point3<f64>]>, Option<Warning>) {
    if trim > 0.0 {
        let kept = trim_points(points, trim);
        let warning = Warning::Trimmed {
            points: points.len() - kept.len(),
            of: points.len(),
        };
        (Cow::Owned(kept), Some(warning))
    } else {
        (Cow::Borrowed(points), outlier_warning(points))
    }
}

fn splat_radii(
    points: &[Point3<f64>],
    proj: &Projection,
    opts: &ObserveOptions,
) -> Result<SplatRadii, ObserveError> {
    let po = &opts.points;
    po.validate()?;
    let (mut nn, unit) = scaled_nearest_neighbor_distances(points, 4096);
    // Pixels per unit of the distances (input units unless the cloud's scale is extreme).
    let px_per_input = proj.pixels_per_unit / (proj.normalization.scale * unit);
    let spacing = if nn.is_empty() {
        0.0
    } else {
        quantile(&mut nn, po.spacing_quantile) * px_per_input
    };
    let max_r = opts.resolution as f64 * 0.25;
    let closing = po
        .closing_radius
        .unwrap_or((po.closing_factor * spacing).clamp(1.0, max_r));
    let splat = po
        .splat_radius
        .unwrap_or((po.splat_factor * spacing).clamp(0.0, max_r));
    let hole = po
        .hole_radius
        .unwrap_or((po.hole_factor * spacing).clamp(0.0, max_r));
    Ok(SplatRadii {
        spacing,
        splat,
        closing,
        hole,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pixel-by-pixel flood fill that [`fill_small_holes`] replaced: the reference.
    fn fill_small_holes_by_flood(mask: &mut Array2<bool>, max_radius: f64) -> usize {
        if max_radius <= 0.0 {
            return 0;
        }
        let (h, w) = mask.dim();
        let depth = neusoga_edt::distance_transform(mask.mapv(|v| !v).view());
        let mut seen = Array2::from_elem((h, w), false);
        let mut filled = 0;
        for r0 in 0..h {
            for c0 in 0..w {
                if mask[(r0, c0)] || seen[(r0, c0)] {
                    continue;
                }
                seen[(r0, c0)] = true;
                let (mut stack, mut comp) = (vec![(r0, c0)], Vec::new());
                let (mut border, mut deepest) = (false, 0.0f32);
                while let Some((r, c)) = stack.pop() {
                    comp.push((r, c));
                    deepest = deepest.max(depth[(r, c)]);
                    border |= r == 0 || c == 0 || r + 1 == h || c + 1 == w;
                    let near = [
                        (r.wrapping_sub(1), c),
                        (r + 1, c),
                        (r, c.wrapping_sub(1)),
                        (r, c + 1),
                    ];
                    for (rr, cc) in near {
                        if rr < h && cc < w && !mask[(rr, cc)] && !seen[(rr, cc)] {
                            seen[(rr, cc)] = true;
                            stack.push((rr, cc));
                        }
                    }
                }
                if !border && f64::from(deepest) <= max_radius {
                    for &(r, c) in &comp {
                        mask[(r, c)] = true;
                    }
                    filled += 1;
                }
            }
        }
        filled
    }

    #[test]
    fn run_labelled_hole_filling_equals_the_flood_fill() {
        let mut st = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            st >> 11
        };
        let mut filled_some = 0;
        for case in 0..60 {
            let (h, w) = [(1, 9), (9, 1), (2, 2), (17, 23), (40, 31), (64, 64)][case % 6];
            let density = [10, 35, 50, 65, 80][case % 5];
            let mask = Array2::from_shape_fn((h, w), |_| next() % 100 < density);
            for radius in [0.0, 0.5, 1.0, 1.5, 3.0, 1e9] {
                let (mut a, mut b) = (mask.clone(), mask.clone());
                let (na, nb) = (
                    fill_small_holes(&mut a, radius),
                    fill_small_holes_by_flood(&mut b, radius),
                );
                assert_eq!(
                    (na, &a),
                    (nb, &b),
                    "case {case} ({h}×{w}, {density} %), radius {radius}"
                );
                filled_some += usize::from(na > 0);
            }
        }
        assert!(filled_some > 20, "{filled_some}");
    }
}
