//! The boundary curve `{value = level}`: marching squares on a raster, then Newton projection
//! with the analytic gradient.

use crate::{Field, Grid, Rings, SplineError};
use nalgebra::Point2;
use ndarray::Array2;
use std::collections::HashMap;

/// Hashes the vertex ids (distinct `i64` edge numbers) with one rotate, xor and multiply
/// (as rustc's FxHash): the default SipHash guards against adversarial keys, which these are
/// not, at several times the cost.
#[derive(Default, Clone, Copy)]
struct IdHasher(u64);

impl std::hash::Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }
}

/// A map keyed by vertex id.
type IdMap<V> = HashMap<i64, V, std::hash::BuildHasherDefault<IdHasher>>;

/// Options of [`level_set_with`]. Defaults: 8 Newton steps, tolerance `1e-12` on
/// `|value − level|`. Build with [`Default`] (also [`LevelSetOptions::DEFAULT`]) and the
/// `with_*` builder methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelSetOptions {
    /// Newton steps per vertex (0 keeps the linear interpolation of marching squares).
    /// Default: 8.
    pub newton_iterations: usize,
    /// Stop once `|value − level|` is below this. Default: `1e-12`.
    pub tolerance: f64,
}

impl LevelSetOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        newton_iterations: 8,
        tolerance: 1e-12,
    };

    /// Sets [`LevelSetOptions::newton_iterations`].
    pub fn with_newton_iterations(mut self, value: usize) -> Self {
        self.newton_iterations = value;
        self
    }

    /// Sets [`LevelSetOptions::tolerance`].
    pub fn with_tolerance(mut self, value: f64) -> Self {
        self.tolerance = value;
        self
    }
}

impl Default for LevelSetOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// [`level_set_with`] with default options.
pub fn level_set<F: Field + Sync + ?Sized>(
    field: &F,
    raster: &Array2<f64>,
    grid: &Grid,
    level: f64,
) -> Result<Rings, SplineError> {
    level_set_with(field, raster, grid, level, &LevelSetOptions::default())
}

/// The curves `{field = level}` as closed polylines (no repeated first vertex), oriented like
/// the input rings: the region `{field > level}` lies to the left, so outer boundaries have
/// positive shoelace area and holes negative.
///
/// `raster` must be `field` sampled on `grid` (`[row, col]`), e.g. [`AreaSpline::sample`](crate::AreaSpline::sample)
/// (crate::AreaSpline::sample). Marching squares runs on it, with saddles resolved by the
/// field's value at the cell centre; each vertex is then moved onto the curve by Newton steps
/// along the analytic gradient (a step that would leave the vertex's neighbourhood is
/// rejected and the interpolated vertex kept). Curves that reach the edge of the grid are
/// closed along the grid border (those border vertices are not projected). With the
/// `parallel` feature the vertices are projected on rayon's workers (the same curves), hence
/// `F: Sync`.
pub fn level_set_with<F: Field + Sync + ?Sized>(
    field: &F,
    raster: &Array2<f64>,
    grid: &Grid,
    level: f64,
    opts: &LevelSetOptions,
) -> Result<Rings, SplineError> {
    grid.validate()?;
    if raster.dim() != (grid.rows, grid.cols) {
        return Err(grid.error("the raster's shape does not match the grid"));
    }
    let marching = Marching::new(field, raster, grid, level);
    let (next, points, starts) = marching.march();
    let placed = project_vertices(field, points, grid, level, opts);
    Ok(link_rings(&starts, &next, &placed))
}

/// The corner offsets `(di, dj)` of a cell, clockwise from the top left.
const CORNER: [(i64, i64); 4] = [(0, 0), (0, 1), (1, 1), (1, 0)];
/// The corners of each cell edge (top, right, bottom, left).
const EDGE_CORNERS: [(usize, usize); 4] = [(0, 1), (1, 2), (3, 2), (0, 3)];
/// The mid-point of each cell edge in cell units.
const MID: [(f64, f64); 4] = [(0.5, 0.0), (1.0, 0.5), (0.5, 1.0), (0.0, 0.5)];

/// The vertices found by marching squares: per edge id, the crossing point and whether it
/// may be projected.
type Crossings = IdMap<(Point2<f64>, bool)>;

/// Marching squares over a raster padded by one ring of outside nodes.
struct Marching<'a, F: ?Sized> {
    field: &'a F,
    raster: &'a Array2<f64>,
    grid: &'a Grid,
    level: f64,
    rows: i64,
    cols: i64,
    /// Padded node columns.
    np: i64,
    /// Node signs (`1` inside), `(rows + 2) × (cols + 2)`, row-major.
    ins: Vec<u8>,
}

impl<'a, F: Field + ?Sized> Marching<'a, F> {
    /// The node signs of `raster` against `level`.
    fn new(field: &'a F, raster: &'a Array2<f64>, grid: &'a Grid, level: f64) -> Self {
        let (rows, cols) = (grid.rows as i64, grid.cols as i64);
        let np = cols + 2;
        let mut ins = vec![0u8; ((rows + 2) * np) as usize];
        for (r, row) in raster.outer_iter().enumerate() {
            let base = (r + 1) * np as usize + 1;
            let dst = &mut ins[base..base + cols as usize];
            match row.as_slice() {
                Some(src) => {
                    for (o, &v) in dst.iter_mut().zip(src) {
                        *o = u8::from(v - level > 0.0);
                    }
                }
                None => {
                    for (o, &v) in dst.iter_mut().zip(row.iter()) {
                        *o = u8::from(v - level > 0.0);
                    }
                }
            }
        }
        Marching {
            field,
            raster,
            grid,
            level,
            rows,
            cols,
            np,
            ins,
        }
    }

    /// The node value less the level (`None` outside the raster).
    fn val(&self, i: i64, j: i64) -> Option<f64> {
        let (r, c) = (i - 1, j - 1);
        if r < 0 || c < 0 || r >= self.rows || c >= self.cols {
            None
        } else {
            Some(self.raster[[r as usize, c as usize]] - self.level)
        }
    }

    fn inside(&self, i: i64, j: i64) -> bool {
        self.ins[(i * self.np + j) as usize] != 0
    }

    fn pos(&self, i: i64, j: i64) -> Point2<f64> {
        self.grid
            .point((i - 1).max(0) as usize, (j - 1).max(0) as usize)
    }

    /// The crossing point on the edge between nodes `n0` and `n1`; `true` if it may be
    /// projected (both nodes in the raster).
    fn crossing(&self, n0: (i64, i64), n1: (i64, i64)) -> (Point2<f64>, bool) {
        match (self.val(n0.0, n0.1), self.val(n1.0, n1.1)) {
            (Some(f0), Some(f1)) => {
                let t = if f0 != f1 { f0 / (f0 - f1) } else { 0.5 };
                let (p0, p1) = (self.pos(n0.0, n0.1), self.pos(n1.0, n1.1));
                (p0 + (p1 - p0) * t, true)
            }
            (Some(_), None) => (self.pos(n0.0, n0.1), false),
            (None, Some(_)) => (self.pos(n1.0, n1.1), false),
            (None, None) => (self.pos(n0.0, n0.1), false),
        }
    }

    /// Every cell the curve crosses: the links `next` from edge id to edge id (the region
    /// inside on the left), the crossings, and the edge ids links start from.
    fn march(&self) -> (IdMap<i64>, Crossings, Vec<i64>) {
        let (rows, cols, np) = (self.rows, self.cols, self.np);
        let mut next: IdMap<i64> = IdMap::default();
        let mut points: Crossings = IdMap::default();
        let mut starts: Vec<i64> = Vec::new();
        for i in 0..rows + 1 {
            let (top, bottom) = (
                &self.ins[(i * np) as usize..((i + 1) * np) as usize],
                &self.ins[((i + 1) * np) as usize..((i + 2) * np) as usize],
            );
            let mut j = 0;
            while j < cols + 1 {
                let ju = j as usize;
                let c = top[ju];
                // most cells have four equal corners, and nothing crosses them: 16 such cells
                // (17 node columns) are skipped at once
                if ju + 17 <= top.len() {
                    let differ = top[ju..ju + 17]
                        .iter()
                        .zip(&bottom[ju..ju + 17])
                        .fold(0u8, |a, (&t, &b)| a | (t ^ c) | (b ^ c));
                    if differ == 0 {
                        j += 16;
                        continue;
                    }
                }
                // a `while` with explicit steps: a `for` that skips 16 columns by `continue`
                // is 1.4–2× slower here
                j += 1;
                if top[ju + 1] == c && bottom[ju] == c && bottom[ju + 1] == c {
                    continue;
                }
                self.cell(i, j - 1, (&mut next, &mut points, &mut starts));
            }
        }
        (next, points, starts)
    }

    /// The links of the crossed cell `(i, j)`; a saddle is decided by the field at the cell
    /// centre.
    fn cell(
        &self,
        i: i64,
        j: i64,
        (next, points, starts): (&mut IdMap<i64>, &mut Crossings, &mut Vec<i64>),
    ) {
        let np = self.np;
        let hid = |i: i64, j: i64| 2 * (i * np + j);
        let vid = |i: i64, j: i64| 2 * (i * np + j) + 1;
        let s: [bool; 4] = std::array::from_fn(|k| self.inside(i + CORNER[k].0, j + CORNER[k].1));
        let ids = [hid(i, j), vid(i, j + 1), hid(i + 1, j), vid(i, j)];
        let crossing_edges: Vec<usize> = (0..4)
            .filter(|&e| s[EDGE_CORNERS[e].0] != s[EDGE_CORNERS[e].1])
            .collect();
        let pairs: Vec<(usize, usize)> = if crossing_edges.len() == 2 {
            vec![(crossing_edges[0], crossing_edges[1])]
        } else {
            let real = CORNER
                .iter()
                .all(|&(di, dj)| self.val(i + di, j + dj).is_some());
            let centre_in = real && {
                let p0 = self.pos(i, j);
                let c = Point2::new(p0.x + 0.5 * self.grid.dx, p0.y + 0.5 * self.grid.dy);
                self.field.value(c) - self.level > 0.0
            };
            if centre_in == s[0] {
                vec![(0, 1), (2, 3)]
            } else {
                vec![(3, 0), (1, 2)]
            }
        };
        for (ea, eb) in pairs {
            // an inside corner of ea
            let (c0, c1) = EDGE_CORNERS[ea];
            let k = if s[c0] { c0 } else { c1 };
            let (kx, ky) = (CORNER[k].1 as f64, CORNER[k].0 as f64);
            let (px, py) = MID[ea];
            let (qx, qy) = MID[eb];
            let cross = (qx - px) * (ky - py) - (qy - py) * (kx - px);
            let (from, to) = if cross > 0.0 { (ea, eb) } else { (eb, ea) };
            for e in [from, to] {
                let id = ids[e];
                points.entry(id).or_insert_with(|| {
                    let (a, b) = EDGE_CORNERS[e];
                    self.crossing(
                        (i + CORNER[a].0, j + CORNER[a].1),
                        (i + CORNER[b].0, j + CORNER[b].1),
                    )
                });
            }
            next.insert(ids[from], ids[to]);
            starts.push(ids[from]);
        }
    }
}

/// Every vertex moved onto the curve by Newton steps along the gradient, once and
/// independently (on rayon's workers with `parallel`); a step that would leave the vertex's
/// neighbourhood (1.5 cell diagonals) keeps the interpolated vertex.
fn project_vertices<F: Field + Sync + ?Sized>(
    field: &F,
    points: Crossings,
    grid: &Grid,
    level: f64,
    opts: &LevelSetOptions,
) -> IdMap<Point2<f64>> {
    let max_move = 1.5 * (grid.dx * grid.dx + grid.dy * grid.dy).sqrt();
    let project = |p0: Point2<f64>| -> Point2<f64> {
        let mut p = p0;
        for _ in 0..opts.newton_iterations {
            let f = field.value(p) - level;
            if !f.is_finite() || f.abs() <= opts.tolerance {
                break;
            }
            let g = field.gradient(p);
            let g2 = g.norm_squared();
            if !(g2 > 0.0) || !g2.is_finite() {
                break;
            }
            let q = p - g * (f / g2);
            if !(q.x.is_finite() && q.y.is_finite()) || (q - p0).norm() > max_move {
                return p0;
            }
            p = q;
        }
        p
    };
    let place =
        |&(id, (p, proj)): &(i64, (Point2<f64>, bool))| (id, if proj { project(p) } else { p });
    let vertices: Vec<(i64, (Point2<f64>, bool))> = points.into_iter().collect();
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        vertices.par_iter().map(place).collect()
    }
    #[cfg(not(feature = "parallel"))]
    vertices.iter().map(place).collect()
}

/// The closed rings: from every start, the links followed until they close or end,
/// consecutive repeats and a repeated first vertex dropped; rings of fewer than three
/// vertices left out.
fn link_rings(starts: &[i64], next: &IdMap<i64>, placed: &IdMap<Point2<f64>>) -> Rings {
    let mut out = Vec::new();
    let mut visited: IdMap<()> = IdMap::default();
    for &s in starts {
        if visited.contains_key(&s) {
            continue;
        }
        let mut ring = Vec::new();
        let mut cur = s;
        loop {
            if visited.insert(cur, ()).is_some() {
                break;
            }
            if let Some(&p) = placed.get(&cur) {
                ring.push(p);
            }
            match next.get(&cur) {
                Some(&n) => cur = n,
                None => break,
            }
        }
        ring.dedup();
        while ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        if ring.len() >= 3 {
            out.push(ring);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_defaults_and_builders() {
        assert_eq!(LevelSetOptions::DEFAULT, LevelSetOptions::default());
        let o = LevelSetOptions::DEFAULT
            .with_newton_iterations(0)
            .with_tolerance(1e-6);
        assert_eq!(o.newton_iterations, 0);
        assert_eq!(o.tolerance, 1e-6);
        assert_eq!(
            LevelSetOptions::DEFAULT.with_newton_iterations(3).tolerance,
            LevelSetOptions::DEFAULT.tolerance
        );
    }
}
