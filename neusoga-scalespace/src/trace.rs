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

/// Foreground connectivity; the background uses the dual one (stage T's type, re-exported).
pub use neusoga_topo::Connectivity;

/// The JSON spelling of the connectivity in stage G's options, `"Four"` or `"Eight"` (what
/// `report.json`'s `parameters.geometry.connectivity` has always held; `Connectivity` itself,
/// in `topology.json`, writes `"four"` / `"eight"`). Both spellings are read.
pub(crate) mod connectivity_name {
    use super::Connectivity;
    use serde::{de, Deserialize, Deserializer, Serializer};

    /// Writes `"Four"` or `"Eight"`.
    pub(crate) fn serialize<S: Serializer>(c: &Connectivity, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(match c {
            Connectivity::Four => "Four",
            Connectivity::Eight => "Eight",
        })
    }

    /// Reads `"Four"`, `"Eight"`, `"four"` or `"eight"`.
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Connectivity, D::Error> {
        let name = String::deserialize(d)?;
        match name.as_str() {
            "Four" | "four" => Ok(Connectivity::Four),
            "Eight" | "eight" => Ok(Connectivity::Eight),
            other => Err(de::Error::unknown_variant(other, &["Four", "Eight"])),
        }
    }
}

/// Options of [`trace`]: public fields, a [`Default`] (also [`TraceOptions::DEFAULT`]) and
/// `with_*` builder methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TraceOptions {
    /// Foreground connectivity. Default: [`Connectivity::Eight`].
    #[serde(with = "connectivity_name")]
    pub connectivity: Connectivity,
}

impl TraceOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        connectivity: Connectivity::Eight,
    };

    /// Sets [`TraceOptions::connectivity`].
    pub fn with_connectivity(mut self, value: Connectivity) -> Self {
        self.connectivity = value;
        self
    }
}

impl Default for TraceOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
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
    trace_up_to(mask, opts, usize::MAX)
}

/// [`trace`], stopping as soon as it has found more than `limit` rings (then it returns those
/// `limit + 1` rings, without their hierarchy): a bound on the work spent on noise-like masks.
pub(crate) fn trace_up_to(
    mask: ArrayView2<bool>,
    opts: &TraceOptions,
    limit: usize,
) -> Vec<Contour> {
    let (rows, cols) = mask.dim();
    if rows == 0 || cols == 0 {
        return Vec::new();
    }
    let w = cols + 2;
    let mut buf = vec![0u8; w * (rows + 2)];
    // x of every vertical boundary crack, row by row (`row_start[r]..row_start[r + 1]`), found
    // right after each row is copied, while it is still in L1
    let mut cracks: Vec<u32> = Vec::new();
    let mut row_start: Vec<usize> = Vec::with_capacity(rows + 1);
    for (r, row) in mask.outer_iter().enumerate() {
        let base = (r + 1) * w;
        let dst = &mut buf[base + 1..base + 1 + cols];
        if let Some(src) = row.as_slice() {
            for (d, s) in dst.iter_mut().zip(src) {
                *d = u8::from(*s);
            }
        } else {
            for (d, s) in dst.iter_mut().zip(row.iter()) {
                *d = u8::from(*s);
            }
        }
        row_start.push(cracks.len());
        row_cracks(&buf[base..base + w], &mut cracks);
    }
    row_start.push(cracks.len());
    trace_padded(
        &mut buf,
        rows,
        cols,
        &cracks,
        &row_start,
        opts.connectivity == Connectivity::Eight,
        limit,
    )
}

/// Appends the x (0..=cols) of every foreground/background change of one padded row: crack x
/// lies between padded pixels x and x + 1.
fn row_cracks(row: &[u8], out: &mut Vec<u32>) {
    let ncracks = row.len() - 1;
    let mut i = 0usize;
    while i < ncracks {
        if i + 33 <= row.len() {
            // skip 32 cracks at a time where nothing changes (the common case)
            let chunk = &row[i..i + 33];
            let mut any = 0u64;
            for k in 0..4 {
                any |= word(&chunk[8 * k..]) ^ word(&chunk[8 * k + 1..]);
            }
            if any == 0 {
                i += 32;
                continue;
            }
        }
        let n = (ncracks - i).min(8);
        // one bit per byte (bit 8k) marks a change at crack i + k
        let mut diff = if n == 8 {
            word(&row[i..]) ^ word(&row[i + 1..])
        } else {
            let mut d = 0u64;
            for k in 0..n {
                d |= u64::from(row[i + k] ^ row[i + k + 1]) << (8 * k);
            }
            d
        };
        while diff != 0 {
            out.push((i + (diff.trailing_zeros() / 8) as usize) as u32);
            diff &= diff - 1;
        }
        i += n;
    }
}

/// Bit 0 of a padded pixel: foreground. Bit 1: the vertical crack on the pixel's left side has
/// been traced.
const FG: u8 = 1;
const LEFT_TRACED: u8 = 2;

/// The first 8 bytes of `b` as a little-endian word (`b` has at least 8).
#[inline(always)]
fn word(b: &[u8]) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[..8]);
    u64::from_le_bytes(a)
}

fn trace_padded(
    buf: &mut [u8],
    rows: usize,
    cols: usize,
    cracks: &[u32],
    row_start: &[usize],
    eight: bool,
    limit: usize,
) -> Vec<Contour> {
    let w = cols + 2;
    let mut out: Vec<Contour> = Vec::new();
    // For every ring after the first on its row: (row, x of the nearest crack to its left, ring).
    // The ring owning that crack decides the parent (resolved after the scan, so that no
    // per-crack ring id has to be stored).
    let mut queries: Vec<(u32, u32, u32)> = Vec::new();
    for r in 0..rows {
        let base = (r + 1) * w;
        let mut last: Option<u32> = None;
        for &x in &cracks[row_start[r]..row_start[r + 1]] {
            let right = buf[base + x as usize + 1];
            if right & LEFT_TRACED == 0 {
                let new = out.len();
                let is_hole = right & FG == 0;
                if let Some(l) = last {
                    queries.push((r as u32, l, new as u32));
                }
                let points = follow(buf, w, x as usize, r, is_hole, eight);
                let signed_area = crate::signed_area(&points);
                out.push(Contour {
                    points,
                    is_hole,
                    parent: None,
                    depth: 0,
                    signed_area,
                });
                if out.len() > limit {
                    return out;
                }
            }
            last = Some(x);
        }
    }
    resolve_hierarchy(&mut out, queries);
    out
}

/// Parents and depths from the recorded (row, crack, ring) queries: the ring owning the crack
/// just left of a ring's first crack encloses it (if the kinds differ) or shares its parent.
fn resolve_hierarchy(out: &mut [Contour], mut queries: Vec<(u32, u32, u32)>) {
    if queries.is_empty() {
        return;
    }
    queries.sort_unstable();
    let rows = queries.last().map_or(0, |q| q.0 as usize + 1);
    let mut query_row = vec![false; rows];
    for q in &queries {
        query_row[q.0 as usize] = true;
    }
    let last_ring = queries.iter().map(|q| q.2).max().unwrap_or(0) as usize;
    let mut owner = vec![u32::MAX; out.len()];
    for (q, c) in out.iter().enumerate().take(last_ring) {
        for p in &c.points {
            // vertical crack mid-points: integer x, y = row + 1/2 (both exact in f64)
            let x = p.x as u32;
            if x as f64 != p.x {
                continue;
            }
            let row = (p.y - 0.5) as usize;
            if row >= rows || !query_row[row] {
                continue;
            }
            let key = (row as u32, x);
            let lo = queries.partition_point(|e| (e.0, e.1) < key);
            for e in &queries[lo..] {
                if (e.0, e.1) != key {
                    break;
                }
                owner[e.2 as usize] = q as u32;
            }
        }
    }
    for k in 0..out.len() {
        let q = owner[k];
        if q == u32::MAX {
            continue;
        }
        let q = q as usize;
        let parent = if out[q].is_hole != out[k].is_hole {
            Some(q)
        } else {
            out[q].parent
        };
        out[k].parent = parent;
        out[k].depth = parent.map_or(0, |p| out[p].depth + 1);
    }
}

/// Follows one ring from the vertical crack at (row `r`, x), marking its vertical cracks.
fn follow(
    buf: &mut [u8],
    w: usize,
    x0: usize,
    r: usize,
    is_hole: bool,
    eight: bool,
) -> Vec<Point2<f64>> {
    // Foreground on the left: fg right of the crack -> travel N from the corner below; fg on the
    // left of the crack -> travel S from the corner above.
    let (sx, sy, sd) = if is_hole {
        (x0 as i64, r as i64, 1usize)
    } else {
        (x0 as i64, r as i64 + 1, 3usize)
    };
    let (mut x, mut y, mut d) = (sx, sy, sd);
    let mut pts = Vec::with_capacity(64);
    let wi = w as i64;
    // Branches rather than lookup tables: along straight runs they predict well and let the next
    // step start before the pixel loads of this one complete.
    loop {
        // Traverse the crack from (x, y) in direction d; a vertical crack at x on row yy is the
        // left side of padded pixel (yy + 1, x + 1).
        match d {
            1 => buf[((y + 1) * wi + x + 1) as usize] |= LEFT_TRACED,
            3 => buf[(y * wi + x + 1) as usize] |= LEFT_TRACED,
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
        let fl = buf[al as usize] & FG != 0;
        let fr = buf[ar as usize] & FG != 0;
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

#[cfg(test)]
mod tests {
    use super::{Connectivity, TraceOptions};

    /// Stage G's options keep their JSON spelling of the shared `Connectivity` (`"Eight"`, as
    /// `report.json` has it) and read both spellings back.
    #[test]
    fn the_connectivity_keeps_its_spelling_in_the_options() {
        let json = serde_json::to_string(&TraceOptions::DEFAULT).unwrap();
        assert_eq!(json, r#"{"connectivity":"Eight"}"#);
        for (text, c) in [("Four", Connectivity::Four), ("eight", Connectivity::Eight)] {
            let o: TraceOptions =
                serde_json::from_str(&format!(r#"{{"connectivity":"{text}"}}"#)).unwrap();
            assert_eq!(o.connectivity, c);
        }
        assert!(serde_json::from_str::<TraceOptions>(r#"{"connectivity":"six"}"#).is_err());
        // the type itself, in topology.json
        assert_eq!(
            serde_json::to_string(&Connectivity::Four).unwrap(),
            r#""four""#
        );
    }
}
