//! The analysis of a model: its invariants, symmetries, motifs and structure graph, and
//! `analysis.json`.

use crate::graph::{structure_graph, Graph};
use crate::invariants::Invariants;
use crate::motifs::{motifs, Motif, MotifOptions};
use crate::symmetry::{symmetry, FieldSamples, Symmetry, SymmetryOptions};
use crate::{Moments, ReasonError};
use nalgebra::Point2;
use ndarray::Array2;
use neusoga_areaspline::{level_set, AreaSpline, Composition, Grid, Model, Rings};
use serde::Serialize;

/// The `format` of `analysis.json`.
pub const ANALYSIS_FORMAT: &str = "neusoga-analysis/1";

/// Options of [`analyze`]. Defaults: at most 2²² samples of `G` for the boundary and the
/// symmetries, [`SymmetryOptions::DEFAULT`], [`MotifOptions::DEFAULT`]. Build with [`Default`] (also
/// [`AnalysisOptions::DEFAULT`]) and the `with_*` methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisOptions {
    /// The most samples of the raster of `G` on which the boundary is traced and the
    /// symmetries are scored: it covers the support of `G` at 1 px spacing (pixel centres),
    /// coarser when that would take more. Default: `1 << 22`.
    pub max_samples: usize,
    /// The symmetry search.
    pub symmetry: SymmetryOptions,
    /// The motif search.
    pub motifs: MotifOptions,
}

impl AnalysisOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        max_samples: 1 << 22,
        symmetry: SymmetryOptions::DEFAULT,
        motifs: MotifOptions::DEFAULT,
    };

    /// Sets [`AnalysisOptions::symmetry`].
    pub fn with_symmetry(mut self, symmetry: SymmetryOptions) -> Self {
        self.symmetry = symmetry;
        self
    }

    /// Sets [`AnalysisOptions::max_samples`].
    pub fn with_max_samples(mut self, n: usize) -> Self {
        self.max_samples = n;
        self
    }
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What [`analyze`] found: `analysis.json` ([`Analysis::to_json`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// The invariants of `G`.
    pub invariants: Invariants,
    /// Its mirror axes and rotation.
    pub symmetry: Symmetry,
    /// Groups of rings of the same shape.
    pub motifs: Vec<Motif>,
    /// Parts, rings and their relations.
    pub graph: Graph,
}

impl Analysis {
    /// `analysis.json`: `{"format": "neusoga-analysis/1", "invariants": {…}, "symmetry":
    /// {…}, "motifs": […], "graph": {"nodes": […], "edges": […]}}`, pretty-printed.
    pub fn to_json(&self) -> String {
        #[derive(Serialize)]
        struct File<'a> {
            format: &'static str,
            #[serde(flatten)]
            analysis: &'a Analysis,
        }
        let file = File {
            format: ANALYSIS_FORMAT,
            analysis: self,
        };
        // every field is a number, a string, an array or a struct of them: cannot fail
        serde_json::to_string_pretty(&file).unwrap_or_default()
    }
}

/// Analyses a model: its exact invariants ([`Invariants`]) and its symmetries ([`Symmetry`]).
///
/// ```
/// use nalgebra::Point2;
/// use neusoga_areaspline::{Kernel, Model, ModelPart};
/// use neusoga_reason::{analyze, AnalysisOptions};
/// let square = vec![
///     Point2::new(10.0, 10.0), Point2::new(50.0, 10.0),
///     Point2::new(50.0, 50.0), Point2::new(10.0, 50.0),
/// ];
/// let model = Model::new(Kernel::new(3, 1.0)?, vec![ModelPart { id: 0, rings: vec![square] }]);
/// let a = analyze(&model, &AnalysisOptions::DEFAULT)?;
/// assert!((a.invariants.area - 1600.0).abs() < 1e-9);
/// assert_eq!(a.symmetry.rotation.order, Some(4));
/// assert_eq!(a.symmetry.reflections.len(), 4);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn analyze(model: &Model, opts: &AnalysisOptions) -> Result<Analysis, ReasonError> {
    check_model(model)?;
    let splines = model.splines()?;
    let field = model.field()?;
    let grid = analysis_grid(&splines, opts.max_samples);
    let raster = field.sample(&grid)?;
    let boundary = level_set(&field, &raster, &grid, model.level)?;
    analyze_sampled(model, &raster, &grid, &boundary, opts)
}

/// [`analyze`] with the raster of `G` and its boundary already at hand (the pipeline's
/// `field.npy` and traced `F = 0`): `raster` is `G` sampled on `grid`, which should cover
/// the support of `G` (outside it the symmetry scores take `G = 0`), and `boundary` the
/// oriented rings of `{G = level}`.
pub fn analyze_sampled(
    model: &Model,
    raster: &Array2<f64>,
    grid: &Grid,
    boundary: &Rings,
    opts: &AnalysisOptions,
) -> Result<Analysis, ReasonError> {
    check_model(model)?;
    opts.symmetry.validate()?;
    let sum = matches!(model.composition, Composition::Sum);
    let (moments, exact) = if sum {
        (exact_moments(&model.splines()?, &model.kernel)?, true)
    } else {
        (region_moments(boundary)?, false)
    };
    let invariants = Invariants::new(moments, exact, boundary);
    let c = moments.origin();
    let relative;
    let raster = if sum {
        raster
    } else {
        relative = relative_to_background(raster);
        &relative
    };
    let input = FieldSamples {
        raster,
        grid,
        centroid: c,
        area: invariants.area,
        perimeter: invariants.perimeter,
        band: edge_band(model, c, grid),
    };
    let symmetry = symmetry(&input, &opts.symmetry)?;
    let motifs = motifs(model, &opts.motifs)?;
    let graph = structure_graph(model, &symmetry.reflections, &motifs);
    Ok(Analysis {
        invariants,
        symmetry,
        motifs,
        graph,
    })
}

/// The radii about `c` within which the model's edges, grown by the kernel's reach (√2·R,
/// its support's corner) and two raster steps (the bilinear samples), lie: inside and
/// outside that annulus `G` is constant.
fn edge_band(model: &Model, c: Point2<f64>, grid: &Grid) -> [f64; 2] {
    let reach = std::f64::consts::SQRT_2 * model.kernel.radius() + 2.0 * grid.dx.max(grid.dy);
    let (mut near, mut far) = (f64::INFINITY, 0.0f64);
    for ring in model.parts.iter().flat_map(|p| &p.rings) {
        for (i, &a) in ring.iter().enumerate() {
            let b = ring[(i + 1) % ring.len()];
            far = far.max((a - c).norm());
            near = near.min(segment_distance(c, a, b));
        }
    }
    if far == 0.0 {
        return [0.0, f64::INFINITY];
    }
    [(near - reach).max(0.0), far + reach]
}

/// The distance from `p` to the segment `a b`.
fn segment_distance(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let e = b - a;
    let len2 = e.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&e) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + e * t)).norm()
}

/// Parts present and every vertex finite.
fn check_model(model: &Model) -> Result<(), ReasonError> {
    if model.parts.is_empty() {
        return Err(ReasonError::NoParts);
    }
    for (part, p) in model.parts.iter().enumerate() {
        for (ring, r) in p.rings.iter().enumerate() {
            if let Some((vertex, v)) = r
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.x.is_finite() && v.y.is_finite()))
            {
                return Err(ReasonError::NonFinite {
                    part,
                    ring,
                    vertex,
                    x: v.x,
                    y: v.y,
                });
            }
        }
    }
    Ok(())
}

/// The moments of the sum of the parts' splines about its centroid, in closed form: those of
/// the polygons (about a nearby origin first, then about the centroid, to keep the powers
/// small), convolved with the kernel's.
fn exact_moments(
    splines: &[AreaSpline],
    kernel: &neusoga_areaspline::Kernel,
) -> Result<Moments, ReasonError> {
    let polygon = |origin: Point2<f64>| {
        let mut m = Moments::of_rings(&[], origin);
        for s in splines {
            m.add(&Moments::of_rings(s.rings(), origin));
        }
        m
    };
    let origin = vertex_mean(splines);
    let m = polygon(origin);
    let area = m.get(0, 0);
    if !(area > 0.0 && area.is_finite()) {
        return Err(ReasonError::NoArea { area });
    }
    let c = Point2::new(origin.x + m.get(1, 0) / area, origin.y + m.get(0, 1) / area);
    Ok(polygon(c).convolved(kernel))
}

/// The mean of every vertex (an origin near the rings).
fn vertex_mean(splines: &[AreaSpline]) -> Point2<f64> {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
    for v in splines.iter().flat_map(|s| s.rings()).flatten() {
        sx += v.x;
        sy += v.y;
        n += 1;
    }
    if n == 0 {
        Point2::origin()
    } else {
        Point2::new(sx / n as f64, sy / n as f64)
    }
}

/// The moments of the region enclosed by oriented rings (outer positive, holes negative),
/// about its centroid.
fn region_moments(boundary: &[Vec<Point2<f64>>]) -> Result<Moments, ReasonError> {
    let n = boundary.iter().map(Vec::len).sum::<usize>().max(1) as f64;
    let (sx, sy) = boundary
        .iter()
        .flatten()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x, y + p.y));
    let origin = Point2::new(sx / n, sy / n);
    let m = Moments::of_rings(boundary, origin);
    let area = m.get(0, 0);
    if !(area > 0.0 && area.is_finite()) {
        return Err(ReasonError::NoArea { area });
    }
    let c = Point2::new(origin.x + m.get(1, 0) / area, origin.y + m.get(0, 1) / area);
    Ok(Moments::of_rings(boundary, c))
}

/// A union field does not vanish far from its parts (the smooth maximum and the R-function
/// of two zeros are positive): rescale it so that its value at the raster's corner, far
/// from every part, is 0 and 1 stays 1, clamped to `[0, 1]`.
fn relative_to_background(raster: &Array2<f64>) -> Array2<f64> {
    let b = raster.first().copied().unwrap_or(0.0);
    if b != 0.0 && b < 1.0 {
        raster.mapv(|g| ((g - b) / (1.0 - b)).clamp(0.0, 1.0))
    } else {
        raster.clone()
    }
}

/// A grid on the pixel-centre lattice over the union of the splines' supports, one sample
/// beyond on each side, at 1 px spacing or coarser to stay within `max_samples`.
fn analysis_grid(splines: &[AreaSpline], max_samples: usize) -> Grid {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for (lo, hi) in splines.iter().filter_map(AreaSpline::support) {
        x0 = x0.min(lo.x);
        y0 = y0.min(lo.y);
        x1 = x1.max(hi.x);
        y1 = y1.max(hi.y);
    }
    if x0 > x1 {
        return Grid::pixel_centers(1, 1);
    }
    let (w, h) = (x1 - x0 + 2.0, y1 - y0 + 2.0);
    let step = ((w * h) / max_samples.max(16) as f64)
        .sqrt()
        .max(1.0)
        .ceil();
    let snap = |v: f64| ((v - 0.5) / step).floor() * step + 0.5 - step;
    let (gx, gy) = (snap(x0), snap(y0));
    let cols = ((x1 - gx) / step).ceil() as usize + 2;
    let rows = ((y1 - gy) / step).ceil() as usize + 2;
    Grid::new(gx, gy, step, step, cols, rows)
}
