//! Exact Euclidean distance transform of binary masks.
//!
//! Same semantics as `scipy.ndimage.distance_transform_edt(mask)`: every `true` (foreground)
//! pixel gets the Euclidean distance between pixel centres to the nearest `false` (background)
//! pixel, and every `false` pixel gets 0.
//!
//! ```
//! use ndarray::array;
//! let mask = array![
//!     [false, false, false, false, false],
//!     [false, true,  true,  true,  false],
//!     [false, true,  true,  true,  false],
//!     [false, true,  true,  true,  false],
//!     [false, false, false, false, false],
//! ];
//! let d = neusoga_edt::distance_transform(mask.view());
//! assert_eq!(d[[2, 2]], 2.0);
//! assert_eq!(d[[1, 1]], 1.0);
//! assert_eq!(d[[0, 0]], 0.0);
//! ```
//!
//! # Conventions and units
//!
//! * Masks are `ndarray` arrays indexed `[row, col]`; any memory layout is accepted (slices with
//!   steps, negative strides, transposed views): non-standard layouts are copied once.
//! * Distances are measured between pixel centres in units of [`EdtOptions::spacing`]
//!   (`[row spacing, col spacing]`, default `[1, 1]` = pixels).
//! * [`squared_distance_transform`] returns `f64` squared distances; with unit spacing they are
//!   exact integers (exact for every mask with fewer than 2⁵³ squared pixels of extent).
//! * [`distance_transform`] returns `f32` = the square root taken in `f64` of the exact squared
//!   distance, then rounded to `f32` (within 1 ulp of the correctly rounded value).
//! * [`feature_transform`] returns, per pixel, the `[row, col]` of a nearest background pixel
//!   (like scipy's `return_indices`, but as one `[u32; 2]` per pixel); ties may resolve to any of
//!   the equally near pixels.
//! * [`signed_distance`] is positive inside: `+EDT(mask)` on `true` pixels and `−EDT(!mask)` on
//!   `false` pixels, so its magnitude is at least one spacing everywhere and it is zero at no
//!   pixel centre; the boundary (zero crossing) lies between a `true` and a `false` pixel.
//!
//! # Documented edge cases
//!
//! | input | result |
//! |---|---|
//! | 0×N or N×0 | an empty array of the same shape |
//! | 1×1 `false` | `[[0]]` |
//! | 1×1 `true` | `[[+∞]]` (no background), or `[[1]]` with `outside_is_background` |
//! | 2×2 with one `false` pixel | 1 beside it, √2 diagonally |
//! | all background | all zeros |
//! | all foreground (no background anywhere) | every distance `+∞` (squared: `+∞`): there is no background to measure to (SciPy 1.17 instead measures to a phantom background pixel at `(−1, 0)`); [`feature_transform`] returns [`EdtError::NoBackground`]; with `outside_is_background` the distances are to the outside |
//! | 1×N, N×1, 1×100000 | the 1-D distance to the nearest `false` pixel along the line |
//!
//! # Algorithm
//!
//! Separable and exact, O(rows × cols): a vertical pass computed as forward and backward sweeps
//! across whole rows (contiguous memory, vectorised), then the Meijster / Felzenszwalb–Huttenlocher
//! lower envelope of parabolas along each row, with the row cut at its background pixels. Only
//! the rows of the bounding box of the `true` pixels, grown by one pixel, are swept, and only
//! the box itself when it spans at most two thirds of the width (the pixels outside are
//! background, and no distance inside depends on them), so an object on a mostly empty canvas
//! costs about its box. With
//! the default feature `parallel` (rayon) the rows are cut into blocks processed on rayon's
//! current thread pool and stitched exactly: the output is bit-identical to the serial one.
//! The number of threads is rayon's (`RAYON_NUM_THREADS`, or run inside a
//! `rayon::ThreadPool::install`).
//!
//! [`deepest`] finds the largest distance over a region given as pixel runs (the centre of its
//! largest inscribed disc), enveloping only the rows whose vertical distances can hold it.
//!
//! Invalid spacing (≤ 0, NaN, infinite) is an [`EdtError`], never a panic.

mod core;
mod deepest;
mod error;

pub use deepest::{deepest, Deepest};
pub use error::EdtError;

use ndarray::{Array2, ArrayView2};

/// Options of every transform, in the style of lyon's `FillOptions`: public fields, a
/// [`Default`] (also [`EdtOptions::DEFAULT`]) and `with_*` builder methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdtOptions {
    /// Distance between pixel centres along `[rows, cols]` (y then x). Both must be finite and
    /// greater than zero. Default `[1.0, 1.0]`.
    pub spacing: [f64; 2],
    /// Treat the pixels just outside the array as background, i.e. measure as if the mask were
    /// padded with one `false` pixel on every side (a foreground pixel in a corner then has
    /// distance 1). Default `false` (SciPy's behaviour: only pixels of the array count).
    pub outside_is_background: bool,
    /// Use rayon's current thread pool (when the crate feature `parallel` is on, the default).
    /// The output is identical either way. Default `true`.
    pub parallel: bool,
}

impl EdtOptions {
    /// The default options: unit spacing, outside not background, parallel.
    pub const DEFAULT: Self = Self {
        spacing: [1.0, 1.0],
        outside_is_background: false,
        parallel: true,
    };

    /// Sets [`EdtOptions::spacing`] (`row`, `col`).
    pub fn with_spacing(mut self, row: f64, col: f64) -> Self {
        self.spacing = [row, col];
        self
    }

    /// Sets [`EdtOptions::outside_is_background`].
    pub fn with_outside_is_background(mut self, yes: bool) -> Self {
        self.outside_is_background = yes;
        self
    }

    /// Sets [`EdtOptions::parallel`].
    pub fn with_parallel(mut self, yes: bool) -> Self {
        self.parallel = yes;
        self
    }

    fn params(&self) -> Result<core::Params, EdtError> {
        let [row, col] = self.spacing;
        if !(row.is_finite() && col.is_finite() && row > 0.0 && col > 0.0) {
            return Err(EdtError::InvalidSpacing { row, col });
        }
        Ok(core::Params::new(
            row * row,
            col * col,
            self.outside_is_background,
        ))
    }
}

impl Default for EdtOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Number of row blocks for a mask of `nr × nc` pixels.
fn block_count(nr: usize, nc: usize, parallel: bool) -> usize {
    #[cfg(feature = "parallel")]
    {
        let threads = rayon::current_num_threads();
        if parallel && threads > 1 && nr.saturating_mul(nc) >= 1 << 15 {
            // Four blocks per thread balance uneven content and a late-joining worker (a
            // block of a 1024² mask is then 128 rows, its `g` half a megabyte, still in cache
            // for the backward sweep); keep blocks at least 16 rows tall.
            return (threads * 4).min(nr / 16).max(1);
        }
    }
    let _ = (nr, nc, parallel);
    1
}

/// Runs `sink` over `mask` (any layout), transposing masks too tall for the sweep.
/// `transpose_out` maps an output element of the transposed problem back.
fn drive<S: core::RowSink>(
    mask: ArrayView2<'_, bool>,
    p: core::Params,
    parallel: bool,
    fill: S::Out,
    sink: S,
    transpose_out: fn(S::Out) -> S::Out,
) -> Array2<S::Out> {
    drive_limited(
        mask,
        p,
        parallel,
        fill,
        sink,
        transpose_out,
        <S::Out as core::GStore>::MAX_ROWS,
        None,
    )
}

fn drive_limited<S: core::RowSink>(
    mask: ArrayView2<'_, bool>,
    p: core::Params,
    parallel: bool,
    fill: S::Out,
    sink: S,
    transpose_out: fn(S::Out) -> S::Out,
    max_rows: usize,
    blocks: Option<usize>,
) -> Array2<S::Out> {
    let (nr, nc) = mask.dim();
    if nr > max_rows && nc <= max_rows {
        // Tall mask: the transform of the transpose, with the spacing swapped, transposed back.
        let pt = core::Params::new(p.wc, p.wr, p.outside);
        let t = drive_limited(mask.t(), pt, parallel, fill, sink, |v| v, max_rows, blocks);
        return t.t().as_standard_layout().mapv(transpose_out);
    }
    let owned;
    let data: &[bool] = match mask.as_slice() {
        Some(s) => s,
        None => {
            owned = mask.as_standard_layout().into_owned();
            owned.as_slice().unwrap_or(&[])
        }
    };
    let mut out = vec![fill; nr * nc];
    // The background around the object keeps `fill` (the sink's background output) unswept:
    // only the rows of the object's bounding box grown by one pixel are transformed, in place.
    // When the box spans at most two thirds of the width, only the box is, compactly at the
    // start of `out`, then moved into place (the move costs less than the background columns
    // it skips; sweeping the short rows strided across the whole array is slower).
    let (rows, cols) = if S::BACKGROUND_IS_CONSTANT {
        let (rows, cols) = object_box(data, nr, nc);
        let cols = if 3 * cols.len() <= 2 * nc {
            cols
        } else {
            0..nc
        };
        (rows, cols)
    } else {
        (0..nr, 0..nc)
    };
    let (br, bc) = (rows.len(), cols.len());
    if br == 0 || bc == 0 {
        return Array2::from_shape_vec((nr, nc), out)
            .unwrap_or_else(|_| Array2::from_elem((nr, nc), fill));
    }
    let blocks = blocks.unwrap_or_else(|| block_count(br, bc, parallel));
    let mask = core::MaskRows {
        data: data.get(rows.start * nc + cols.start..).unwrap_or(&[]),
        stride: nc,
    };
    if bc == nc {
        if let Some(o) = out.get_mut(rows.start * nc..rows.end * nc) {
            core::run(mask, br, bc, &p, blocks, &sink, o);
        }
    } else if let Some(o) = out.get_mut(..br * bc) {
        core::run(mask, br, bc, &p, blocks, &sink, o);
        // Row i of the box moves from i·bc to (r0 + i)·nc + c0, which is not below it: moved
        // last row first, no row overwrites one still to move. Then everything of the start
        // that is not in the box is background again.
        for i in (0..br).rev() {
            out.copy_within(i * bc..(i + 1) * bc, (rows.start + i) * nc + cols.start);
        }
        let used = br * bc;
        for r in 0..rows.end {
            if r * nc >= used {
                break;
            }
            let row = r * nc..(r + 1) * nc;
            if rows.contains(&r) {
                out[row.start..row.start + cols.start].fill(fill);
                out[row.start + cols.end..row.end].fill(fill);
            } else {
                out[row].fill(fill);
            }
        }
    }
    Array2::from_shape_vec((nr, nc), out).unwrap_or_else(|_| Array2::from_elem((nr, nc), fill))
}

/// The rows and columns of the row-major `nr × nc` mask that need a sweep: the bounding box
/// of its `true` pixels grown by one pixel on each side (within the array; empty without any
/// `true` pixel). Every pixel outside is background; so is the margin on each side unless it
/// is the array's edge, and a nearest background pixel of a pixel inside is then inside
/// (moving one that lies beyond the margin onto the margin brings it nearer), whether or not
/// the outside of the array counts as background.
fn object_box(
    data: &[bool],
    nr: usize,
    nc: usize,
) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
    let row = |r: usize| data.get(r * nc..(r + 1) * nc).unwrap_or(&[]);
    let Some(first) = (0..nr).find(|&r| any_true(row(r))) else {
        return (0..0, 0..0);
    };
    let last = (first..nr)
        .rev()
        .find(|&r| any_true(row(r)))
        .unwrap_or(first);
    // the columns: each row is searched only outside the columns found so far, and only
    // where a vectorised test finds an object pixel
    let (mut c0, mut c1) = (nc, 0);
    for r in first..=last {
        let x = row(r);
        if let Some(head) = x.get(..c0).filter(|h| any_true(h)) {
            c0 = head.iter().position(|&v| v).unwrap_or(c0);
        }
        let from = c1.max(c0);
        if let Some(tail) = x.get(from..).filter(|t| any_true(t)) {
            c1 = tail.iter().rposition(|&v| v).map_or(c1, |c| from + c + 1);
        }
    }
    (
        first.saturating_sub(1)..(last + 2).min(nr),
        c0.saturating_sub(1)..(c1 + 1).min(nc),
    )
}

/// Whether `row` holds a `true`, 32 pixels at a time (an OR per block vectorises).
fn any_true(row: &[bool]) -> bool {
    let mut blocks = row.chunks_exact(32);
    blocks.by_ref().any(|b| b.iter().fold(false, |a, &v| a | v))
        || blocks.remainder().contains(&true)
}

/// The Euclidean distance transform with default options (unit spacing, outside not
/// background): every `true` pixel gets its distance to the nearest `false` pixel, `false` pixels
/// get 0, and if there is no `false` pixel at all every pixel gets `+∞`.
///
/// ```
/// use ndarray::array;
/// let d = neusoga_edt::distance_transform(array![[true, true, false]].view());
/// assert_eq!(d, array![[2.0f32, 1.0, 0.0]]);
/// ```
pub fn distance_transform(mask: ArrayView2<'_, bool>) -> Array2<f32> {
    let p = core::Params::new(1.0, 1.0, false);
    drive(mask, p, true, 0.0f32, core::DistSink, |v| v)
}

/// The Euclidean distance transform with options (spacing, outside as background,
/// parallelism). See the [crate docs](crate) for conventions and edge cases.
///
/// ```
/// use ndarray::array;
/// use neusoga_edt::{distance_transform_with, EdtOptions};
/// let mask = array![[true, true, true]];
/// let opts = EdtOptions::default().with_outside_is_background(true).with_spacing(1.0, 0.5);
/// let d = distance_transform_with(mask.view(), &opts)?;
/// assert_eq!(d, array![[0.5f32, 1.0, 0.5]]);
/// # Ok::<(), neusoga_edt::EdtError>(())
/// ```
///
/// # Errors
/// [`EdtError::InvalidSpacing`] when a spacing component is ≤ 0, NaN or infinite.
pub fn distance_transform_with(
    mask: ArrayView2<'_, bool>,
    opts: &EdtOptions,
) -> Result<Array2<f32>, EdtError> {
    let p = opts.params()?;
    Ok(drive(mask, p, opts.parallel, 0.0f32, core::DistSink, |v| v))
}

/// The distances of an object mask, finite wherever there is an object: as
/// [`distance_transform_with`], except that a mask without any background pixel (the object
/// fills the array) is measured to the outside of the array, as if `outside_is_background`
/// were set: the array's border is then the object's boundary. The one rule the pipeline's
/// stage E and the topology's cores share.
///
/// ```
/// use ndarray::Array2;
/// let full = Array2::from_elem((3, 5), true);
/// let d = neusoga_edt::object_distance_transform(full.view(), &Default::default())?;
/// assert_eq!(d[[1, 2]], 2.0); // to the outside above and below
/// # Ok::<(), neusoga_edt::EdtError>(())
/// ```
///
/// # Errors
/// [`EdtError::InvalidSpacing`] when a spacing component is ≤ 0, NaN or infinite.
pub fn object_distance_transform(
    mask: ArrayView2<'_, bool>,
    opts: &EdtOptions,
) -> Result<Array2<f32>, EdtError> {
    // `any` stops at the first background pixel
    let no_background = !mask.iter().any(|&b| !b);
    let opts = opts.with_outside_is_background(opts.outside_is_background || no_background);
    distance_transform_with(mask, &opts)
}

/// Squared Euclidean distances as `f64`; with unit spacing these are exact integers
/// (`+∞` where there is no background at all).
///
/// ```
/// use ndarray::array;
/// let mask = array![[false, true], [true, true]];
/// let d2 = neusoga_edt::squared_distance_transform(mask.view(), &Default::default())?;
/// assert_eq!(d2, array![[0.0, 1.0], [1.0, 2.0]]);
/// # Ok::<(), neusoga_edt::EdtError>(())
/// ```
///
/// # Errors
/// [`EdtError::InvalidSpacing`] when a spacing component is ≤ 0, NaN or infinite.
pub fn squared_distance_transform(
    mask: ArrayView2<'_, bool>,
    opts: &EdtOptions,
) -> Result<Array2<f64>, EdtError> {
    let p = opts.params()?;
    Ok(drive(mask, p, opts.parallel, 0.0f64, core::SqSink, |v| v))
}

/// The feature transform: for every pixel the `[row, col]` of a nearest background (`false`)
/// pixel under the given spacing; a background pixel points at itself. When several background
/// pixels are equally near, any one of them may be reported.
///
/// ```
/// use ndarray::array;
/// let mask = array![[true, true, false], [true, true, true]];
/// let f = neusoga_edt::feature_transform(mask.view(), &Default::default())?;
/// assert_eq!(f[[1, 0]], [0, 2]);
/// assert_eq!(f[[0, 2]], [0, 2]);
/// # Ok::<(), neusoga_edt::EdtError>(())
/// ```
///
/// # Errors
/// [`EdtError::InvalidSpacing`] for bad spacing; [`EdtError::NoBackground`] when the (non-empty)
/// mask has no `false` pixel; [`EdtError::FeatureOutside`] when `outside_is_background` is set
/// (pad the mask instead); [`EdtError::TooLarge`] when a dimension exceeds `u32::MAX`.
pub fn feature_transform(
    mask: ArrayView2<'_, bool>,
    opts: &EdtOptions,
) -> Result<Array2<[u32; 2]>, EdtError> {
    let p = opts.params()?;
    let (rows, cols) = mask.dim();
    if opts.outside_is_background {
        return Err(EdtError::FeatureOutside { rows, cols });
    }
    if rows > u32::MAX as usize || cols > u32::MAX as usize {
        return Err(EdtError::TooLarge { rows, cols });
    }
    if rows > 0 && cols > 0 && mask.iter().all(|&v| v) {
        return Err(EdtError::NoBackground { rows, cols });
    }
    Ok(drive(
        mask,
        p,
        opts.parallel,
        [0u32, 0u32],
        core::FeatureSink,
        |[r, c]| [c, r],
    ))
}

/// Signed distance, positive inside: `+EDT(mask)` at `true` pixels, `−EDT(!mask)` at `false`
/// pixels (the distance to the nearest `true` pixel). Its magnitude is at least one spacing at
/// every pixel, so it is never zero on a pixel centre; the zero level lies between the centres
/// of neighbouring `true` and `false` pixels (half-way for axis-aligned neighbours).
///
/// `outside_is_background` applies to the inside part only (the outside of the array counts as
/// outside of the shape). A mask without `false` pixels is `+∞` everywhere (unless the outside is
/// background); one without `true` pixels is `−∞` everywhere.
///
/// ```
/// use ndarray::array;
/// let mask = array![[false, false, true, true]];
/// let s = neusoga_edt::signed_distance(mask.view(), &Default::default())?;
/// assert_eq!(s, array![[-2.0f32, -1.0, 1.0, 2.0]]);
/// # Ok::<(), neusoga_edt::EdtError>(())
/// ```
///
/// # Errors
/// [`EdtError::InvalidSpacing`] when a spacing component is ≤ 0, NaN or infinite.
pub fn signed_distance(
    mask: ArrayView2<'_, bool>,
    opts: &EdtOptions,
) -> Result<Array2<f32>, EdtError> {
    let inside = distance_transform_with(mask, opts)?;
    let complement = mask.mapv(|v| !v);
    let outside_opts = opts.with_outside_is_background(false);
    let outside = distance_transform_with(complement.view(), &outside_opts)?;
    let mut out = inside;
    ndarray::Zip::from(&mut out)
        .and(&outside)
        .and(&mask)
        .for_each(|o, &d_out, &m| {
            if !m {
                *o = -d_out;
            }
        });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    /// The transpose path for very tall masks, exercised with a small row limit.
    #[test]
    fn tall_masks_are_transposed_exactly() {
        let mut st = 0x1234_5678_9abc_def1u64;
        let mask = Array2::from_shape_fn((37, 5), |_| {
            st ^= st << 13;
            st ^= st >> 7;
            st ^= st << 17;
            !st.is_multiple_of(3)
        });
        let p = EdtOptions::default()
            .with_spacing(1.5, 0.75)
            .params()
            .expect("valid spacing");
        let direct = drive_limited(
            mask.view(),
            p,
            false,
            0.0f64,
            core::SqSink,
            |v| v,
            usize::MAX,
            None,
        );
        for blocks in [1, 3] {
            let tall = drive_limited(
                mask.view(),
                p,
                false,
                0.0f64,
                core::SqSink,
                |v| v,
                10,
                Some(blocks),
            );
            assert_eq!(direct, tall);
        }
        let f_direct = drive_limited(
            mask.view(),
            p,
            false,
            [0u32; 2],
            core::FeatureSink,
            |[r, c]| [c, r],
            usize::MAX,
            None,
        );
        let f_tall = drive_limited(
            mask.view(),
            p,
            false,
            [0u32; 2],
            core::FeatureSink,
            |[r, c]| [c, r],
            10,
            None,
        );
        // Features may differ on ties; both must point at background at the reported distance.
        for (((r, c), a), b) in f_direct.indexed_iter().zip(f_tall.iter()) {
            for f in [a, b] {
                assert!(!mask[[f[0] as usize, f[1] as usize]]);
            }
            let d = |f: &[u32; 2]| {
                let dr = (f[0] as f64 - r as f64) * 1.5;
                let dc = (f[1] as f64 - c as f64) * 0.75;
                dr * dr + dc * dc
            };
            assert!((d(a) - d(b)).abs() < 1e-9);
        }
    }

    /// The transform of the whole array, every pixel swept (no bounding box), in `blocks`
    /// row blocks.
    fn whole_sq(mask: &Array2<bool>, p: &core::Params, blocks: usize) -> Vec<f64> {
        let (nr, nc) = mask.dim();
        let mut out = vec![0.0; nr * nc];
        let data = mask.as_slice().expect("standard layout");
        let rows = core::MaskRows { data, stride: nc };
        core::run(rows, nr, nc, p, blocks, &core::SqSink, &mut out);
        out
    }

    proptest::proptest! {
        /// Sweeping only the object's bounding box (grown by one pixel) gives what sweeping
        /// every pixel gives (exactly with unit spacing, to rounding otherwise), with any
        /// margins (none, so the box touches the edges, included), either border mode and any
        /// number of row blocks.
        #[test]
        fn the_bounding_box_sweep_is_the_whole_sweep(
            nr in 1usize..60, nc in 1usize..60, margins in proptest::array::uniform4(0usize..5),
            density in 0.05f64..1.0, seed in proptest::prelude::any::<u64>(),
            outside in proptest::prelude::any::<bool>(), blocks in 1usize..7,
            spacing in proptest::sample::select(vec![(1.0, 1.0), (1.5, 0.75), (0.7, 1.3)]),
        ) {
            let mut st = seed | 1;
            let [top, bottom, left, right] = margins;
            let mask = Array2::from_shape_fn((nr, nc), |(r, c)| {
                st ^= st << 13;
                st ^= st >> 7;
                st ^= st << 17;
                r >= top && r + bottom < nr && c >= left && c + right < nc
                    && ((st >> 11) as f64 / (1u64 << 53) as f64) < density
            });
            let p = EdtOptions::default()
                .with_spacing(spacing.0, spacing.1)
                .with_outside_is_background(outside)
                .params()
                .expect("valid spacing");
            let boxed = drive_limited(
                mask.view(), p, false, 0.0f64, core::SqSink, |v| v, usize::MAX, Some(blocks),
            );
            let whole = whole_sq(&mask, &p, blocks);
            let boxed = boxed.as_slice().expect("standard layout");
            if spacing == (1.0, 1.0) {
                // integer arithmetic: exact
                proptest::prop_assert_eq!(boxed, &whole[..]);
            } else {
                // the float envelope's boundaries are computed from column indices, which the
                // box shifts: ties may round to the other (equally near) candidate
                for (i, (&a, &b)) in boxed.iter().zip(&whole).enumerate() {
                    proptest::prop_assert!(
                        a == b || (a - b).abs() <= 1e-12 * b.abs(), "pixel {}: {} vs {}", i, a, b
                    );
                }
            }
        }
    }
}
