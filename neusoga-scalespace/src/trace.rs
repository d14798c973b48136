//! Border following with hierarchy on the pixel-crack grid.
//!
//! Every contour point is the **midpoint of one boundary pixel edge** ("crack"): the edge between a
//! foreground pixel and a background pixel (or the outside of the image, which counts as
//! background). Consecutive points are joined through the pixel corner between them, so a ring
//! runs at most `1/(2√2)` px from the exact pixel boundary. Mid-edge points are used rather than
//! corner points because
//! - every boundary pixel edge appears exactly once in exactly one ring (a bijection that is easy
//!   to test and that the partition code relies on);
//! - rings stay *simple* even where two foreground pixels touch only diagonally: the two passes
//!   through the shared corner become two parallel chords `1/√2` px apart instead of a pinch, so
//!   smoothing and simplification start from simple, pairwise disjoint rings.
//!
//! Orientation follows DESIGN §3: the foreground is on the mathematical left of the direction of
//! travel (`(-dy, dx)`), so outer rings have positive shoelace area in pixel coordinates (x right,
//! y down) and holes negative area. Connectivity: with [`Connectivity::Eight`] (the default)
//! diagonal foreground neighbours belong to one component and the background is 4-connected; with
//! [`Connectivity::Four`] the dual.

use nalgebra::Point2;
use ndarray::ArrayView2;
use serde::{Deserialize, Serialize};

/// Foreground connectivity; the background uses the dual one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Connectivity {
    /// Edge neighbours only (background then 8-connected).
    Four,
    /// Edge and corner neighbours (background then 4-connected). The default (DESIGN §3).
    #[default]
    Eight,
}

/// Options of [`trace`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TraceOptions {
    /// Foreground connectivity. Default [`Connectivity::Eight`].
    pub connectivity: Connectivity,
}

/// One traced boundary ring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contour {
    /// Mid-edge points in pixel coordinates, closed implicitly, foreground on the left.
    pub points: Vec<Point2<f64>>,
    /// `true` for a hole (background component enclosed by foreground): negative area.
    pub is_hole: bool,
    /// The enclosing ring (Suzuki–Abe hierarchy): for a hole, the outer ring of its component; for
    /// an outer ring, the hole it lies in, or `None` at the top level.
    pub parent: Option<usize>,
    /// Nesting depth: 0 for top-level outer rings, 1 for their holes, 2 for components inside
    /// those holes, and so on. Even depth = outer ring, odd = hole.
    pub depth: usize,
    /// Shoelace area of `points` (positive for outer rings, negative for holes), px².
    pub signed_area: f64,
}

impl Contour {
    /// Perimeter of the ring in px.
    pub fn length(&self) -> f64 {
        crate::ring_length(&self.points, true)
    }
}

/// Direction of travel: 0 = +x (E), 1 = +y (S), 2 = −x (W), 3 = −y (N). Turning left (math sense,
/// y down) is `d + 1`.
pub(crate) const DX: [i64; 4] = [1, 0, -1, 0];
pub(crate) const DY: [i64; 4] = [0, 1, 0, -1];

/// Traces every boundary ring of `mask` (indexed `[row, col]`), with hierarchy.
///
/// Rings come in raster order of their first vertical boundary edge (top to bottom, left to
/// right), so a parent always precedes its children. Shapes touching the image border are closed
/// as if the image were padded with background. An empty mask (or one without foreground) gives
/// no rings. Runs in time linear in the number of pixels plus boundary edges.
///
/// ```
/// use ndarray::array;
/// use neusoga_scalespace::{trace, TraceOptions};
/// let mask = array![[true, true, true], [true, false, true], [true, true, true]];
/// let rings = trace(mask.view(), &TraceOptions::default());
/// assert_eq!(rings.len(), 2);
/// assert!(!rings[0].is_hole && rings[0].signed_area > 0.0);
/// assert!(rings[1].is_hole && rings[1].parent == Some(0));
/// ```
pub fn trace(mask: ArrayView2<bool>, opts: &TraceOptions) -> Vec<Contour> {
    let (rows, cols) = mask.dim();
    if rows == 0 || cols == 0 {
        return Vec::new();
    }
    let w = cols + 2;
    let mut buf = vec![0u8; w * (rows + 2)];
    for (r, row) in mask.outer_iter().enumerate() {
        let base = (r + 1) * w + 1;
        let dst = &mut buf[base..base + cols];
        if let Some(src) = row.as_slice() {
            for (d, s) in dst.iter_mut().zip(src) {
                *d = u8::from(*s);
            }
        } else {
            for (d, s) in dst.iter_mut().zip(row.iter()) {
                *d = u8::from(*s);
            }
        }
    }
    trace_padded(&buf, rows, cols, opts.connectivity == Connectivity::Eight)
}

fn trace_padded(buf: &[u8], rows: usize, cols: usize, eight: bool) -> Vec<Contour> {
    let w = cols + 2;
    let vw = cols + 1;
    // Ring id + 1 of every vertical crack (row r, x in 0..=cols), 0 = not yet traced.
    let mut vid = vec![0u32; rows * vw];
    let mut out: Vec<Contour> = Vec::new();
    for r in 0..rows {
        let row = &buf[(r + 1) * w..(r + 2) * w];
        let mut last: Option<usize> = None;
        let mut i = 0usize;
        // Crack x = i lies between row[i] (pixel col i-1) and row[i+1] (pixel col i).
        while i + 1 < w {
            if i + 9 <= w {
                let a = u64::from_le_bytes(row[i..i + 8].try_into().unwrap_or([0; 8]));
                let b = u64::from_le_bytes(row[i + 1..i + 9].try_into().unwrap_or([0; 8]));
                if a == b {
                    i += 8;
                    continue;
                }
            }
            let end = (i + 8).min(w - 1);
            while i < end {
                let left = row[i];
                let right = row[i + 1];
                if left != right {
                    let x = i;
                    let id = vid[r * vw + x];
                    if id != 0 {
                        last = Some(id as usize - 1);
                    } else {
                        let new = out.len();
                        let is_hole = left != 0;
                        let parent = match last {
                            None => None,
                            Some(q) => {
                                if out[q].is_hole != is_hole {
                                    Some(q)
                                } else {
                                    out[q].parent
                                }
                            }
                        };
                        let depth = parent.map_or(0, |p| out[p].depth + 1);
                        let points =
                            follow(buf, w, vw, &mut vid, x, r, is_hole, eight, new as u32 + 1);
                        let signed_area = crate::signed_area(&points);
                        out.push(Contour {
                            points,
                            is_hole,
                            parent,
                            depth,
                            signed_area,
                        });
                        last = Some(new);
                    }
                }
                i += 1;
            }
        }
    }
    out
}

/// Follows one ring from the vertical crack at (row `r`, x), marking its vertical cracks.
#[allow(clippy::too_many_arguments)]
fn follow(
    buf: &[u8],
    w: usize,
    vw: usize,
    vid: &mut [u32],
    x0: usize,
    r: usize,
    is_hole: bool,
    eight: bool,
    mark: u32,
) -> Vec<Point2<f64>> {
    // Foreground on the left: fg right of the crack -> travel N from the corner below; fg on the
    // left of the crack -> travel S from the corner above.
    let (sx, sy, sd) = if is_hole {
        (x0 as i64, r as i64, 1usize)
    } else {
        (x0 as i64, r as i64 + 1, 3usize)
    };
    let (mut x, mut y, mut d) = (sx, sy, sd);
    let mut pts = Vec::new();
    let wi = w as i64;
    loop {
        // Traverse the crack from (x, y) in direction d.
        match d {
            1 => vid[y as usize * vw + x as usize] = mark,
            3 => vid[(y - 1) as usize * vw + x as usize] = mark,
            _ => {}
        }
        pts.push(Point2::new(
            x as f64 + 0.5 * DX[d] as f64,
            y as f64 + 0.5 * DY[d] as f64,
        ));
        x += DX[d];
        y += DY[d];
        let base = y * wi + x; // padded index of the NW pixel of corner (x, y)
        let (al, ar) = match d {
            0 => (base + wi + 1, base + 1),
            1 => (base + wi, base + wi + 1),
            2 => (base, base + wi),
            _ => (base + 1, base),
        };
        let fl = buf[al as usize] != 0;
        let fr = buf[ar as usize] != 0;
        d = if eight {
            if fr {
                (d + 3) & 3
            } else if fl {
                d
            } else {
                (d + 1) & 3
            }
        } else if fl {
            if fr {
                (d + 3) & 3
            } else {
                d
            }
        } else {
            (d + 1) & 3
        };
        if x == sx && y == sy && d == sd {
            break;
        }
    }
    pts
}
