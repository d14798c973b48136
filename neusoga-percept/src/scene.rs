//! The stage boundary: prompts, scenes, parts and the [`Segmenter`] trait.

use ndarray::{Array2, ArrayView2};

use crate::PerceptError;

/// A point prompt: a core (positive) or a void node (negative) of the topology stage.
///
/// `center` is in pixel coordinates (x right, y down; the centre of pixel (row r, col c) is
/// (c + 0.5, r + 0.5)); `radius` is the inscribed radius in pixels (the EDT at the core).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prompt {
    /// (x, y) in pixel coordinates.
    pub center: [f64; 2],
    /// Radius in pixels (≥ 0).
    pub radius: f64,
}

impl Prompt {
    /// A prompt at `(x, y)` with the given radius.
    pub fn new(x: f64, y: f64, radius: f64) -> Self {
        Self {
            center: [x, y],
            radius,
        }
    }

    /// A prompt at the centre of pixel `(row, col)`.
    pub fn at_pixel(row: usize, col: usize, radius: f64) -> Self {
        Self::new(col as f64 + 0.5, row as f64 + 0.5, radius)
    }

    /// The pixel `(row, col)` containing the centre, if it lies inside a `rows × cols` image.
    pub fn pixel(&self, rows: usize, cols: usize) -> Option<(usize, usize)> {
        let [x, y] = self.center;
        if !(x.is_finite() && y.is_finite()) || x < 0.0 || y < 0.0 {
            return None;
        }
        let (c, r) = (x.floor() as usize, y.floor() as usize);
        (r < rows && c < cols).then_some((r, c))
    }
}

/// One observation to segment: the mask, optionally its RGB image, and the prompts.
///
/// Build it with [`Scene::new`] and the `with_*` methods, or as a struct literal.
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    /// The observation mask, `[row, col]`, `true` = inside.
    pub mask: ArrayView2<'a, bool>,
    /// An RGB image of the observation (same width and height as the mask). When absent, image
    /// backends render the mask white on black.
    pub image: Option<&'a image::RgbImage>,
    /// Positive prompts (the cores).
    pub positive: &'a [Prompt],
    /// Negative prompts (the void nodes).
    pub negative: &'a [Prompt],
    /// The Euclidean distance transform of `mask` (distance of each inside pixel to the nearest
    /// outside pixel, in pixels; 0 outside), as computed by `neusoga-edt`. Needed by
    /// [`PartSegmenter`](crate::PartSegmenter).
    pub distance: Option<ArrayView2<'a, f32>>,
}

impl<'a> Scene<'a> {
    /// A scene with the mask only (no image, no prompts, no distance).
    pub fn new(mask: ArrayView2<'a, bool>) -> Self {
        Self {
            mask,
            image: None,
            positive: &[],
            negative: &[],
            distance: None,
        }
    }

    /// Sets the RGB image.
    pub fn with_image(mut self, image: &'a image::RgbImage) -> Self {
        self.image = Some(image);
        self
    }

    /// Sets the positive and negative prompts.
    pub fn with_prompts(mut self, positive: &'a [Prompt], negative: &'a [Prompt]) -> Self {
        self.positive = positive;
        self.negative = negative;
        self
    }

    /// Sets the distance transform of the mask.
    pub fn with_distance(mut self, distance: ArrayView2<'a, f32>) -> Self {
        self.distance = Some(distance);
        self
    }

    /// Mask height (rows) and width (columns).
    pub fn size(&self) -> (usize, usize) {
        self.mask.dim()
    }

    /// Checks the scene: a non-empty mask, an image of the mask's size, finite prompts inside the
    /// image with finite non-negative radii, and (when present) a distance array of the mask's
    /// shape with finite non-negative values.
    pub fn validate(&self) -> Result<(), PerceptError> {
        let (rows, cols) = self.mask.dim();
        if rows == 0 || cols == 0 {
            return Err(PerceptError::EmptyMask { rows, cols });
        }
        if let Some(img) = self.image {
            if img.width() as usize != cols || img.height() as usize != rows {
                return Err(PerceptError::ImageShape {
                    image_width: img.width(),
                    image_height: img.height(),
                    mask_width: cols,
                    mask_height: rows,
                });
            }
        }
        for (kind, list) in [("positive", self.positive), ("negative", self.negative)] {
            for (index, p) in list.iter().enumerate() {
                let [x, y] = p.center;
                let ok = x.is_finite()
                    && y.is_finite()
                    && p.radius.is_finite()
                    && p.radius >= 0.0
                    && (0.0..=cols as f64).contains(&x)
                    && (0.0..=rows as f64).contains(&y);
                if !ok {
                    return Err(PerceptError::InvalidPrompt {
                        kind,
                        index,
                        x,
                        y,
                        radius: p.radius,
                        width: cols,
                        height: rows,
                    });
                }
            }
        }
        if let Some(d) = self.distance {
            check_distance(self.mask, d)?;
        }
        Ok(())
    }
}

/// Whether `mask` has a `true` pixel: 64 pixels per vectorised test in standard layout (an
/// object far down a large canvas costs a fraction of a pixel-by-pixel search).
fn any_object(mask: ArrayView2<'_, bool>) -> bool {
    match mask.as_slice() {
        Some(s) => s.chunks(64).any(|c| c.iter().fold(false, |a, &b| a | b)),
        None => mask.iter().any(|&b| b),
    }
}

pub(crate) fn check_distance(
    mask: ArrayView2<'_, bool>,
    d: ArrayView2<'_, f32>,
) -> Result<(), PerceptError> {
    let (rows, cols) = mask.dim();
    if d.dim() != (rows, cols) {
        return Err(PerceptError::DistanceShape {
            rows,
            cols,
            found_rows: d.nrows(),
            found_cols: d.ncols(),
        });
    }
    let bad = |v: &f32| !(*v >= 0.0 && *v < f32::INFINITY);
    // a flat, branch-free scan first (the common, valid case); indices only for the error
    // on the bits: a value is bad iff its bits exceed those of f32::MAX (+∞, NaN, or any
    // negative number), except −0.0; integer compares that vectorise
    let bad_bits = |v: &f32| {
        let b = v.to_bits();
        ((b > 0x7f7f_ffff) & (b != 0x8000_0000)) as u32
    };
    let any_bad = match d.as_slice() {
        Some(s) => s
            .chunks(4096)
            .any(|c| c.iter().map(bad_bits).sum::<u32>() != 0),
        None => d.iter().any(bad),
    };
    if any_bad {
        if let Some(((row, col), &value)) = d.indexed_iter().find(|(_, v)| bad(v)) {
            return Err(PerceptError::InvalidDistance { row, col, value });
        }
    }
    Ok(())
}

/// One part found by a segmenter.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The part's mask, same shape as the scene mask.
    pub mask: Array2<bool>,
    /// Indices into [`Scene::positive`] of the prompts this part answers (may be empty for a part
    /// that no prompt reached, see [`PartSegmenter`](crate::PartSegmenter)).
    pub prompts: Vec<usize>,
    /// Backend-specific confidence, about [0, 1] (SAM: the decoder's predicted IoU, which can
    /// slightly exceed 1; part decomposition: how clearly the part is separated from its
    /// neighbours, in [0, 1]; identity: 1).
    pub score: f32,
    /// Name of the backend that produced the part.
    pub backend: String,
}

impl Part {
    /// Number of pixels in the part.
    pub fn area(&self) -> usize {
        self.mask.iter().filter(|&&b| b).count()
    }
}

/// The result of segmenting one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Segmentation {
    /// The parts, in a deterministic order.
    pub parts: Vec<Part>,
    /// Name of the backend that produced the segmentation.
    pub backend: String,
    /// `true` when the parts are pairwise disjoint and their union is exactly the scene mask.
    pub partition: bool,
}

impl Segmentation {
    /// Builds a segmentation and computes [`Segmentation::partition`] against `mask`.
    pub fn new(parts: Vec<Part>, backend: impl Into<String>, mask: ArrayView2<'_, bool>) -> Self {
        let partition = is_partition(&parts, mask);
        Self {
            parts,
            backend: backend.into(),
            partition,
        }
    }

    /// A label image: 0 outside every part, `k` for pixels of part `k − 1` (the first part wins
    /// where parts overlap). This is the input of `neusoga-scalespace`'s `abstract_partition`.
    pub fn labels(&self, rows: usize, cols: usize) -> Array2<u32> {
        let mut labels = Array2::<u32>::zeros((rows, cols));
        for (k, part) in self.parts.iter().enumerate().rev() {
            if part.mask.dim() != (rows, cols) {
                continue;
            }
            for (l, &b) in labels.iter_mut().zip(part.mask.iter()) {
                if b {
                    *l = k as u32 + 1;
                }
            }
        }
        labels
    }
}

/// `true` when `parts` are pairwise disjoint and cover exactly `mask`.
pub fn is_partition(parts: &[Part], mask: ArrayView2<'_, bool>) -> bool {
    if parts.iter().any(|p| p.mask.dim() != mask.dim()) {
        return false;
    }
    if let [only] = parts {
        // one memory comparison when both are in standard layout (the usual case)
        return match (only.mask.as_slice(), mask.as_slice()) {
            (Some(a), Some(b)) => a == b,
            _ => only.mask.view() == mask,
        };
    }
    let mut count = Array2::<u8>::zeros(mask.dim());
    for p in parts {
        ndarray::Zip::from(&mut count)
            .and(&p.mask)
            .for_each(|c, &b| *c = c.saturating_add(u8::from(b)));
    }
    ndarray::Zip::from(&count)
        .and(mask)
        .all(|&c, &m| c == u8::from(m))
}

/// The time of one sub-step of the last [`Segmenter::segment`] call.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Step {
    /// What the step does (`"encoder"`, `"cache_read"`, `"decoder"`, `"partition"`, …).
    pub name: &'static str,
    /// Wall time, ms.
    pub ms: f64,
    /// How many times it ran (decoder calls, say).
    pub count: usize,
}

/// A segmentation backend: turns a [`Scene`] into parts.
///
/// `segment` takes `&mut self` so that backends can keep state (ONNX sessions, caches).
pub trait Segmenter {
    /// Segments one scene.
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError>;
    /// A short name for reports (`"identity"`, `"parts"`, `"sam"`, …).
    fn name(&self) -> &str;
    /// Whether [`Segmenter::segment`] answers every scene with the scene's mask as its only part
    /// (or with no part). A pipeline may then start the geometry of the mask, and what follows
    /// from it, before the segmentation is done, and need not attach the distance transform to
    /// the scene (`neusoga-pipeline` does not). Default `false`; [`IdentitySegmenter`] says
    /// `true`.
    fn keeps_mask(&self) -> bool {
        false
    }
    /// The sub-steps of the last call to [`Segmenter::segment`] with their times (for reports).
    /// Default: none.
    fn steps(&self) -> Vec<Step> {
        Vec::new()
    }
}

impl<S: Segmenter + ?Sized> Segmenter for Box<S> {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        (**self).segment(scene)
    }
    fn name(&self) -> &str {
        (**self).name()
    }
    fn keeps_mask(&self) -> bool {
        (**self).keeps_mask()
    }
    fn steps(&self) -> Vec<Step> {
        (**self).steps()
    }
}

impl<S: Segmenter + ?Sized> Segmenter for &mut S {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        (**self).segment(scene)
    }
    fn name(&self) -> &str {
        (**self).name()
    }
    fn keeps_mask(&self) -> bool {
        (**self).keeps_mask()
    }
    fn steps(&self) -> Vec<Step> {
        (**self).steps()
    }
}

/// A segmenter that could not be built (e.g. `SamSegmenter::from_files` without the model
/// files): `segment` returns the construction error, so that a [`Fallback`] engages.
///
/// `Fallback::new(SamSegmenter::from_files(enc, dec, opts), PartSegmenter::default())` thus
/// uses SAM where it is installed and the part decomposition elsewhere.
impl<S: Segmenter> Segmenter for Result<S, PerceptError> {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        match self {
            Ok(s) => s.segment(scene),
            Err(e) => Err(e.clone()),
        }
    }
    fn name(&self) -> &str {
        match self {
            Ok(s) => s.name(),
            Err(_) => "unavailable",
        }
    }
    fn keeps_mask(&self) -> bool {
        matches!(self, Ok(s) if s.keeps_mask())
    }
    fn steps(&self) -> Vec<Step> {
        self.as_ref().map(|s| s.steps()).unwrap_or_default()
    }
}

/// Composition of segmenters.
pub trait SegmenterExt: Segmenter + Sized {
    /// A segmenter that uses `fallback` when `self` errors or returns no part.
    fn or_else<B: Segmenter>(self, fallback: B) -> Fallback<Self, B> {
        Fallback::new(self, fallback)
    }

    /// A segmenter whose segmentations are made partitions of the scene's mask
    /// ([`Partitioner`](crate::Partitioner)).
    fn partitioned(self, partitioner: crate::Partitioner) -> crate::Partitioned<Self> {
        crate::Partitioned::new(self, partitioner)
    }
}

impl<S: Segmenter> SegmenterExt for S {}

/// Uses `primary`, and `fallback` when `primary` errors or finds no part. See
/// [`SegmenterExt::or_else`].
#[derive(Debug)]
pub struct Fallback<A, B> {
    /// The segmenter tried first.
    pub primary: A,
    /// The segmenter used when the first fails or finds nothing.
    pub fallback: B,
    name: String,
    last_error: Option<PerceptError>,
    engaged: bool,
}

impl<A: Segmenter, B: Segmenter> Fallback<A, B> {
    /// Chains `primary` and `fallback`.
    pub fn new(primary: A, fallback: B) -> Self {
        let name = format!("{} or {}", primary.name(), fallback.name());
        Self {
            primary,
            fallback,
            name,
            last_error: None,
            engaged: false,
        }
    }

    /// The primary's error from the last call to `segment`, when it failed.
    pub fn last_error(&self) -> Option<&PerceptError> {
        self.last_error.as_ref()
    }

    /// Whether the last call to `segment` used the fallback.
    pub fn engaged(&self) -> bool {
        self.engaged
    }
}

impl<A: Segmenter, B: Segmenter> Segmenter for Fallback<A, B> {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        self.last_error = None;
        self.engaged = false;
        match self.primary.segment(scene) {
            Ok(seg) if !seg.parts.is_empty() => return Ok(seg),
            Ok(_) => {}
            Err(e) => self.last_error = Some(e),
        }
        self.engaged = true;
        self.fallback
            .segment(scene)
            .map_err(|fallback_error| match self.last_error.clone() {
                Some(primary_error) => PerceptError::FallbackFailed {
                    primary: self.primary.name().to_string(),
                    primary_error: Box::new(primary_error),
                    fallback: self.fallback.name().to_string(),
                    fallback_error: Box::new(fallback_error),
                },
                None => fallback_error,
            })
    }

    fn name(&self) -> &str {
        &self.name
    }

    /// Both segmenters keep the mask.
    fn keeps_mask(&self) -> bool {
        self.primary.keeps_mask() && self.fallback.keeps_mask()
    }

    /// The steps of the segmenter that answered.
    fn steps(&self) -> Vec<Step> {
        if self.engaged {
            self.fallback.steps()
        } else {
            self.primary.steps()
        }
    }
}

/// The paper's near-identity case on clean masks: the mask unchanged, as one part answering every
/// positive prompt (score 1). Finds no part when the mask is all background.
#[derive(Debug, Clone, Copy, Default)]
pub struct IdentitySegmenter;

impl Segmenter for IdentitySegmenter {
    fn segment(&mut self, scene: &Scene<'_>) -> Result<Segmentation, PerceptError> {
        scene.validate()?;
        let mut parts = Vec::new();
        if any_object(scene.mask) {
            parts.push(Part {
                mask: scene.mask.to_owned(),
                prompts: (0..scene.positive.len()).collect(),
                score: 1.0,
                backend: "identity".into(),
            });
        }
        Ok(Segmentation::new(parts, "identity", scene.mask))
    }

    fn name(&self) -> &str {
        "identity"
    }

    fn keeps_mask(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    fn part(mask: Array2<bool>) -> Part {
        Part {
            mask,
            prompts: Vec::new(),
            score: 1.0,
            backend: "test".into(),
        }
    }

    #[test]
    fn one_part_is_a_partition_exactly_when_it_is_the_mask() {
        let mask = Array2::from_shape_fn((5, 7), |(r, c)| (r * 7 + c) % 3 != 0);
        assert!(is_partition(&[part(mask.clone())], mask.view()));
        let mut other = mask.clone();
        other[[4, 6]] = !other[[4, 6]];
        assert!(!is_partition(&[part(other.clone())], mask.view()));
        // a mask that is not in standard layout is compared element by element
        let t = mask.t().to_owned();
        assert!(is_partition(&[part(mask.clone())], t.t()));
        assert!(!is_partition(&[part(other)], t.t()));
        assert!(!is_partition(&[part(t.clone())], mask.view()));
    }
}
