//! COCO `instances_*.json`: streaming parse, selection, polygon and RLE masks.
//!
//! Masks are `height × width` (the annotation's image). Polygons become masks exactly as the
//! COCO API's `annToMask` makes them ([`rasterize_polygons`]: the pixel centres tested on a
//! boundary quantised to 1/5 px; the polygons of one object united). RLE counts run over the image in column-major order starting with a
//! run of zeros, as in the COCO API; the compressed string form is the COCO API's LEB128-like
//! encoding (6-bit groups offset by 48, counts after the second stored as differences to the
//! count two places before), implemented by [`rle_to_string`] and [`rle_from_string`].

mod json;
mod poly;
mod rle;
mod select;
mod shape;

use std::io::{BufReader, Read};
use std::path::Path;

use ndarray::Array2;

use super::error::{io_error, ObserveError};
use json::field_err;
pub use poly::rasterize_polygons;
use rle::decode_inner;
pub use rle::{decode_rle, encode_rle, rle_from_string, rle_to_string};
pub(crate) use select::load_coco;

/// An entry of `images`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CocoImage {
    /// `id`.
    pub id: u64,
    /// `width` in pixels.
    pub width: usize,
    /// `height` in pixels.
    pub height: usize,
    /// `file_name` (empty when absent).
    pub file_name: String,
}

/// An entry of `categories`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CocoCategory {
    /// `id`.
    pub id: u64,
    /// `name`, e.g. `person`.
    pub name: String,
}

/// An annotation's `segmentation`.
#[derive(Clone, Debug, PartialEq)]
pub enum CocoSegmentation {
    /// One or more polygons `[x0, y0, x1, y1, ...]` in pixel coordinates (polygons of fewer
    /// than 3 points in the file enclose no area and are dropped when parsing).
    Polygons(Vec<Vec<f64>>),
    /// Uncompressed RLE: run lengths (column-major, starting with zeros) and `[height, width]`.
    Rle {
        /// Run lengths.
        counts: Vec<u64>,
        /// `[height, width]`.
        size: [usize; 2],
    },
    /// Compressed RLE (the COCO API's string form) and `[height, width]`.
    CompressedRle {
        /// The encoded counts.
        counts: String,
        /// `[height, width]`.
        size: [usize; 2],
    },
}

/// An entry of `annotations`.
#[derive(Clone, Debug, PartialEq)]
pub struct CocoAnnotation {
    /// `id`.
    pub id: u64,
    /// `image_id`.
    pub image_id: u64,
    /// `category_id`.
    pub category_id: u64,
    /// `area` as written in the file (0 when absent).
    pub area: f64,
    /// `iscrowd` (false when absent).
    pub iscrowd: bool,
    /// `segmentation`.
    pub segmentation: CocoSegmentation,
    /// Position in the file's `annotations` array (for error messages).
    pub index: usize,
}

/// The parts of a COCO instances file the observation layer uses.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CocoFile {
    /// All `images`.
    pub images: Vec<CocoImage>,
    /// All `categories`.
    pub categories: Vec<CocoCategory>,
    /// The annotations that passed the filter, in file order.
    pub annotations: Vec<CocoAnnotation>,
    /// How many annotations the file holds in all.
    pub annotation_count: usize,
    /// Smallest and largest annotation id in the file.
    pub annotation_id_range: Option<(u64, u64)>,
}

/// The annotation's `(id, image_id, category_id)` handed to a filter before its segmentation is
/// converted.
pub(crate) type AnnotationKey = (u64, u64, u64);

impl CocoFile {
    /// Parses a COCO file in one streaming pass, keeping every annotation.
    pub fn open(path: &Path) -> Result<CocoFile, ObserveError> {
        CocoFile::open_filtered(path, |_| true)
    }

    /// Parses a COCO file in one streaming pass, keeping only the annotations whose
    /// `(id, image_id, category_id)` pass `filter`; the others are dropped as soon as they are
    /// read (so a 450 MB `instances_train2017.json` never sits in memory as a whole).
    pub fn open_filtered(
        path: &Path,
        mut filter: impl FnMut(AnnotationKey) -> bool,
    ) -> Result<CocoFile, ObserveError> {
        let f = std::fs::File::open(path).map_err(|e| io_error(path, e))?;
        let len = f.metadata().map(|m| m.len()).unwrap_or(1);
        if len == 0 {
            return Err(ObserveError::Empty {
                path: path.to_path_buf(),
                expected: "a COCO instances JSON object".into(),
            });
        }
        let mut first = Some(f);
        let open = || {
            let f = match first.take() {
                Some(f) => f,
                None => std::fs::File::open(path).map_err(|e| io_error(path, e))?,
            };
            Ok(BufReader::with_capacity(1 << 20, f))
        };
        json::read_again(path, open, &mut filter)
    }

    /// Parses COCO JSON from bytes; `path` names the source in error messages.
    pub(crate) fn from_bytes(path: &Path, bytes: &[u8]) -> Result<CocoFile, ObserveError> {
        json::read_again(path, || Ok(bytes), &mut |_| true)
    }

    /// Parses COCO JSON from a reader; `path` names the source in error messages.
    pub fn from_reader<R: Read>(
        path: &Path,
        reader: R,
        filter: &mut dyn FnMut(AnnotationKey) -> bool,
    ) -> Result<CocoFile, ObserveError> {
        json::read(path, reader, filter)
    }

    /// The image with this id.
    pub fn image(&self, id: u64) -> Option<&CocoImage> {
        self.images.iter().find(|i| i.id == id)
    }

    /// The category with this name (exact match first, then case-insensitive).
    pub fn category_by_name(&self, name: &str) -> Option<&CocoCategory> {
        self.categories.iter().find(|c| c.name == name).or_else(|| {
            self.categories
                .iter()
                .find(|c| c.name.eq_ignore_ascii_case(name))
        })
    }

    /// The mask of an annotation on its image's canvas (`path` names the file in errors), a
    /// canvas within the default pixel budget [`MAX_PIXELS`](super::MAX_PIXELS).
    pub fn mask(&self, path: &Path, ann: &CocoAnnotation) -> Result<Array2<bool>, ObserveError> {
        self.mask_within(path, ann, super::MAX_PIXELS)
    }

    /// [`CocoFile::mask`] on a canvas of at most `max_pixels` pixels.
    pub fn mask_within(
        &self,
        path: &Path,
        ann: &CocoAnnotation,
        max_pixels: u64,
    ) -> Result<Array2<bool>, ObserveError> {
        let ctx = format!("annotations[{}].segmentation", ann.index);
        let img = self.image(ann.image_id).ok_or_else(|| {
            field_err(
                path,
                format!("annotations[{}].image_id", ann.index),
                format!(
                    "image id {} is not in `images`; expected an existing image",
                    ann.image_id
                ),
            )
        })?;
        let (h, w) = (img.height, img.width);
        if h.checked_mul(w).is_none_or(|n| n as u64 > max_pixels) {
            return Err(field_err(
                path,
                format!("images[id={}]", img.id),
                format!(
                    "image size {w}x{h} is too large; expected at most {max_pixels} pixels (ObserveOptions::max_pixels)"
                ),
            ));
        }
        let check_size = |size: [usize; 2]| {
            if size != [h, w] {
                Err(field_err(
                    path,
                    format!("{ctx}.size"),
                    format!(
                        "is [{}, {}], expected the image's [height, width] = [{h}, {w}]",
                        size[0], size[1]
                    ),
                ))
            } else {
                Ok(())
            }
        };
        match &ann.segmentation {
            CocoSegmentation::Polygons(p) => Ok(rasterize_polygons(p, h, w)),
            CocoSegmentation::Rle { counts, size } => {
                check_size(*size)?;
                decode_inner(counts, h, w).map_err(|m| field_err(path, format!("{ctx}.counts"), m))
            }
            CocoSegmentation::CompressedRle { counts, size } => {
                check_size(*size)?;
                let c = rle_from_string(counts)
                    .map_err(|e| field_err(path, format!("{ctx}.counts"), e.to_string()))?;
                decode_inner(&c, h, w).map_err(|m| field_err(path, format!("{ctx}.counts"), m))
            }
        }
    }
}
