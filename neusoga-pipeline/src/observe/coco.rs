//! COCO `instances_*.json`: streaming parse, selection, polygon and RLE masks.
//!
//! Masks are `height × width` (the annotation's image). A polygon covers the pixels whose
//! centre `(c + 0.5, r + 0.5)` it contains (even-odd rule per polygon; the polygons of one
//! object are united). RLE counts run over the image in column-major order starting with a
//! run of zeros, as in the COCO API; the compressed string form is the COCO API's LEB128-like
//! encoding (6-bit groups offset by 48, counts after the second stored as differences to the
//! count two places before), implemented by [`rle_to_string`] and [`rle_from_string`].

use std::cell::RefCell;
use std::fmt;
use std::io::{BufReader, Read};
use std::path::Path;

use nalgebra::Point2;
use ndarray::{Array2, ArrayView2};
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};

use super::error::{io_error, one_line, ObserveError};
use super::raster::{boundary_pixels, load_rgb_image};
use super::{CocoSelection, Frame, Instances, Observation, ObserveOptions};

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

fn field_err(path: &Path, field: String, message: String) -> ObserveError {
    ObserveError::Field {
        path: path.to_path_buf(),
        field,
        message,
    }
}

fn describe(v: &Value) -> String {
    let s = match v {
        Value::Null => "null".to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => format!("the string {}", super::error::quote(s)),
        Value::Array(a) => format!("an array of {} element(s)", a.len()),
        Value::Object(_) => "an object".to_string(),
    };
    one_line(&s)
}

fn get<'v>(
    path: &Path,
    obj: &'v Map<String, Value>,
    ctx: &str,
    key: &str,
) -> Result<&'v Value, ObserveError> {
    obj.get(key).ok_or_else(|| {
        field_err(
            path,
            format!("{ctx}.{key}"),
            "missing; expected a value".into(),
        )
    })
}

fn get_u64(
    path: &Path,
    obj: &Map<String, Value>,
    ctx: &str,
    key: &str,
) -> Result<u64, ObserveError> {
    let v = get(path, obj, ctx, key)?;
    v.as_u64()
        .or_else(|| {
            v.as_f64()
                .filter(|f| f.fract() == 0.0 && *f >= 0.0 && *f < 1.8e19)
                .map(|f| f as u64)
        })
        .ok_or_else(|| {
            field_err(
                path,
                format!("{ctx}.{key}"),
                format!("expected a non-negative integer, found {}", describe(v)),
            )
        })
}

fn as_object<'v>(
    path: &Path,
    v: &'v Value,
    ctx: &str,
) -> Result<&'v Map<String, Value>, ObserveError> {
    v.as_object().ok_or_else(|| {
        field_err(
            path,
            ctx.to_string(),
            format!("expected an object, found {}", describe(v)),
        )
    })
}

fn parse_image(path: &Path, v: &Value, i: usize) -> Result<CocoImage, ObserveError> {
    let ctx = format!("images[{i}]");
    let o = as_object(path, v, &ctx)?;
    let width = get_u64(path, o, &ctx, "width")?;
    let height = get_u64(path, o, &ctx, "height")?;
    Ok(CocoImage {
        id: get_u64(path, o, &ctx, "id")?,
        width: usize::try_from(width).unwrap_or(usize::MAX),
        height: usize::try_from(height).unwrap_or(usize::MAX),
        file_name: o
            .get("file_name")
            .and_then(Value::as_str)
            .unwrap_or("")
            .to_string(),
    })
}

fn parse_category(path: &Path, v: &Value, i: usize) -> Result<CocoCategory, ObserveError> {
    let ctx = format!("categories[{i}]");
    let o = as_object(path, v, &ctx)?;
    let name = get(path, o, &ctx, "name")?;
    Ok(CocoCategory {
        id: get_u64(path, o, &ctx, "id")?,
        name: name
            .as_str()
            .ok_or_else(|| {
                field_err(
                    path,
                    format!("{ctx}.name"),
                    format!("expected a string, found {}", describe(name)),
                )
            })?
            .to_string(),
    })
}

fn parse_size(path: &Path, o: &Map<String, Value>, ctx: &str) -> Result<[usize; 2], ObserveError> {
    let v = get(path, o, ctx, "size")?;
    let bad = || {
        field_err(
            path,
            format!("{ctx}.size"),
            format!(
                "expected [height, width] as two non-negative integers, found {}",
                describe(v)
            ),
        )
    };
    let a = v.as_array().ok_or_else(bad)?;
    if a.len() != 2 {
        return Err(bad());
    }
    let h = a[0].as_u64().ok_or_else(bad)?;
    let w = a[1].as_u64().ok_or_else(bad)?;
    Ok([
        usize::try_from(h).map_err(|_| bad())?,
        usize::try_from(w).map_err(|_| bad())?,
    ])
}

fn parse_segmentation(path: &Path, v: &Value, ctx: &str) -> Result<CocoSegmentation, ObserveError> {
    match v {
        Value::Array(polys) => {
            let mut out = Vec::with_capacity(polys.len());
            for (j, p) in polys.iter().enumerate() {
                let bad = |found: String| {
                    field_err(
                        path,
                        format!("{ctx}[{j}]"),
                        format!(
                            "expected a polygon [x0, y0, x1, y1, ...] (an even count of numbers), found {found}"
                        ),
                    )
                };
                let arr = p.as_array().ok_or_else(|| bad(describe(p)))?;
                let coords: Option<Vec<f64>> = arr.iter().map(Value::as_f64).collect();
                let coords = coords.ok_or_else(|| bad("a non-number".into()))?;
                if coords.len() % 2 != 0 {
                    return Err(bad(format!("{} number(s)", coords.len())));
                }
                // Fewer than 3 points enclose no area (real files have a few such polygons
                // next to proper ones): they cover no pixel centre, so they are skipped.
                if coords.len() >= 6 {
                    out.push(coords);
                }
            }
            Ok(CocoSegmentation::Polygons(out))
        }
        Value::Object(o) => {
            let size = parse_size(path, o, ctx)?;
            let counts = get(path, o, ctx, "counts")?;
            match counts {
                Value::String(s) => Ok(CocoSegmentation::CompressedRle {
                    counts: s.clone(),
                    size,
                }),
                Value::Array(a) => {
                    let mut c = Vec::with_capacity(a.len());
                    for (j, x) in a.iter().enumerate() {
                        c.push(x.as_u64().ok_or_else(|| {
                            field_err(
                                path,
                                format!("{ctx}.counts[{j}]"),
                                format!(
                                    "expected a non-negative integer run length, found {}",
                                    describe(x)
                                ),
                            )
                        })?);
                    }
                    Ok(CocoSegmentation::Rle { counts: c, size })
                }
                other => Err(field_err(
                    path,
                    format!("{ctx}.counts"),
                    format!(
                        "expected a list of run lengths or an RLE string, found {}",
                        describe(other)
                    ),
                )),
            }
        }
        other => Err(field_err(
            path,
            ctx.to_string(),
            format!(
                "expected a list of polygons or an RLE object, found {}",
                describe(other)
            ),
        )),
    }
}

/// The annotation's `(id, image_id, category_id)` handed to a filter before its segmentation is
/// converted.
pub(super) type AnnotationKey = (u64, u64, u64);

struct Ctx<'a> {
    path: &'a Path,
    filter: RefCell<&'a mut dyn FnMut(AnnotationKey) -> bool>,
    error: RefCell<Option<ObserveError>>,
}

impl Ctx<'_> {
    fn fail<E: de::Error>(&self, e: ObserveError) -> E {
        let msg = e.to_string();
        *self.error.borrow_mut() = Some(e);
        E::custom(msg)
    }
}

struct Top<'c, 'a>(&'c Ctx<'a>);

impl<'de> DeserializeSeed<'de> for Top<'_, '_> {
    type Value = CocoFile;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<CocoFile, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for Top<'_, '_> {
    type Value = CocoFile;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a COCO instances object with `images`, `annotations` and `categories`")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<CocoFile, A::Error> {
        let ctx = self.0;
        let mut out = CocoFile::default();
        let (mut seen_images, mut seen_annotations) = (false, false);
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "images" => {
                    seen_images = true;
                    let vals: Vec<Value> = map.next_value()?;
                    for (i, v) in vals.iter().enumerate() {
                        out.images
                            .push(parse_image(ctx.path, v, i).map_err(|e| ctx.fail(e))?);
                    }
                }
                "categories" => {
                    let vals: Vec<Value> = map.next_value()?;
                    for (i, v) in vals.iter().enumerate() {
                        out.categories
                            .push(parse_category(ctx.path, v, i).map_err(|e| ctx.fail(e))?);
                    }
                }
                "annotations" => {
                    seen_annotations = true;
                    map.next_value_seed(Anns(ctx, &mut out))?;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        for (seen, f) in [(seen_images, "images"), (seen_annotations, "annotations")] {
            if !seen {
                return Err(ctx.fail(field_err(
                    ctx.path,
                    f.into(),
                    "missing; expected a COCO instances file (with images, annotations, categories)".into(),
                )));
            }
        }
        Ok(out)
    }
}

struct Anns<'c, 'a, 'o>(&'c Ctx<'a>, &'o mut CocoFile);

impl<'de> DeserializeSeed<'de> for Anns<'_, '_, '_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Anns<'_, '_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of annotation objects")
    }
    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<(), S::Error> {
        let (ctx, out) = (self.0, self.1);
        let mut i = 0usize;
        while let Some(v) = seq.next_element::<Value>()? {
            let c = format!("annotations[{i}]");
            let o = as_object(ctx.path, &v, &c).map_err(|e| ctx.fail(e))?;
            let id = get_u64(ctx.path, o, &c, "id").map_err(|e| ctx.fail(e))?;
            let image_id = get_u64(ctx.path, o, &c, "image_id").map_err(|e| ctx.fail(e))?;
            let category_id = get_u64(ctx.path, o, &c, "category_id").map_err(|e| ctx.fail(e))?;
            out.annotation_count += 1;
            out.annotation_id_range = Some(match out.annotation_id_range {
                None => (id, id),
                Some((a, b)) => (a.min(id), b.max(id)),
            });
            let keep = (ctx.filter.borrow_mut())((id, image_id, category_id));
            if keep {
                let seg = get(ctx.path, o, &c, "segmentation").map_err(|e| ctx.fail(e))?;
                let segmentation = parse_segmentation(ctx.path, seg, &format!("{c}.segmentation"))
                    .map_err(|e| ctx.fail(e))?;
                out.annotations.push(CocoAnnotation {
                    id,
                    image_id,
                    category_id,
                    area: o.get("area").and_then(Value::as_f64).unwrap_or(0.0),
                    iscrowd: o.get("iscrowd").and_then(Value::as_u64).unwrap_or(0) != 0,
                    segmentation,
                    index: i,
                });
            }
            i += 1;
        }
        Ok(())
    }
}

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
        CocoFile::from_reader(path, BufReader::with_capacity(1 << 20, f), &mut filter)
    }

    /// Parses COCO JSON from a reader; `path` names the source in error messages.
    pub fn from_reader<R: Read>(
        path: &Path,
        reader: R,
        filter: &mut dyn FnMut(AnnotationKey) -> bool,
    ) -> Result<CocoFile, ObserveError> {
        let ctx = Ctx {
            path,
            filter: RefCell::new(filter),
            error: RefCell::new(None),
        };
        let mut de = serde_json::Deserializer::from_reader(reader);
        let res = Top(&ctx)
            .deserialize(&mut de)
            .and_then(|f| de.end().map(|_| f));
        match res {
            Ok(f) => Ok(f),
            Err(e) => {
                if let Some(err) = ctx.error.borrow_mut().take() {
                    return Err(err);
                }
                if e.is_io() {
                    return Err(io_error(
                        path,
                        std::io::Error::other(one_line(&e.to_string())),
                    ));
                }
                let mut msg = one_line(&e.to_string());
                // serde_json appends " at line L column C"; the variant carries those.
                if let Some(k) = msg.rfind(" at line ") {
                    msg.truncate(k);
                }
                if e.is_eof() {
                    msg = format!("the file ends early ({msg})");
                }
                Err(ObserveError::Json {
                    path: path.to_path_buf(),
                    line: e.line(),
                    column: e.column(),
                    message: msg,
                })
            }
        }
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

    /// The mask of an annotation on its image's canvas (`path` names the file in errors).
    pub fn mask(&self, path: &Path, ann: &CocoAnnotation) -> Result<Array2<bool>, ObserveError> {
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
        if h.checked_mul(w).is_none_or(|n| n > 1 << 28) {
            return Err(field_err(
                path,
                format!("images[id={}]", img.id),
                format!("image size {w}x{h} is too large; expected at most 2^28 pixels"),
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

/// Rasterises COCO polygons `[x0, y0, x1, y1, ...]` onto a `height × width` mask: a pixel is
/// set when its centre `(c + 0.5, r + 0.5)` is inside some polygon (each polygon by the
/// even-odd rule of [`neusoga_areaspline::rings_mask`]: a centre exactly on a left edge is
/// inside, on a right edge outside; the polygons united). Polygons with fewer than three points,
/// odd length or a non-finite coordinate are ignored.
pub fn rasterize_polygons(polygons: &[Vec<f64>], height: usize, width: usize) -> Array2<bool> {
    let mut mask = Array2::from_elem((height, width), false);
    for poly in polygons {
        if poly.len() < 6 || poly.len() % 2 != 0 || poly.iter().any(|v| !v.is_finite()) {
            continue;
        }
        let ring: Vec<Point2<f64>> = poly
            .chunks_exact(2)
            .map(|p| Point2::new(p[0], p[1]))
            .collect();
        let inside = neusoga_areaspline::rings_mask(&[ring], height, width);
        mask.zip_mut_with(&inside, |m, &i| *m |= i);
    }
    mask
}

fn decode_inner(counts: &[u64], height: usize, width: usize) -> Result<Array2<bool>, String> {
    let total = height as u128 * width as u128;
    let sum: u128 = counts.iter().map(|&c| c as u128).sum();
    if sum != total {
        return Err(format!(
            "run lengths sum to {sum}, expected height*width = {height}*{width} = {total}"
        ));
    }
    let mut mask = Array2::from_elem((height, width), false);
    let mut pos = 0usize;
    for (i, &c) in counts.iter().enumerate() {
        let c = c as usize;
        if i % 2 == 1 {
            for k in pos..pos + c {
                mask[(k % height, k / height)] = true;
            }
        }
        pos += c;
    }
    Ok(mask)
}

/// Decodes uncompressed RLE counts (column-major, starting with a run of zeros) into a
/// `height × width` mask; an error when the counts do not sum to `height · width`.
///
/// ```
/// use neusoga_pipeline::observe::{decode_rle, encode_rle};
/// let m = decode_rle(&[1, 2, 3], 2, 3).unwrap();
/// assert_eq!(m.iter().filter(|&&v| v).count(), 2);
/// assert!(m[(1, 0)] && m[(0, 1)]);
/// assert_eq!(encode_rle(m.view()), vec![1, 2, 3]);
/// assert!(decode_rle(&[1, 2], 2, 3).is_err());
/// ```
pub fn decode_rle(
    counts: &[u64],
    height: usize,
    width: usize,
) -> Result<Array2<bool>, ObserveError> {
    decode_inner(counts, height, width)
        .map_err(|m| field_err(Path::new("<rle>"), "counts".into(), m))
}

/// Encodes a mask as uncompressed RLE counts (column-major, first run = zeros, possibly 0).
pub fn encode_rle(mask: ArrayView2<bool>) -> Vec<u64> {
    let (h, w) = mask.dim();
    let mut out = Vec::new();
    let mut cur = false;
    let mut run = 0u64;
    for c in 0..w {
        for r in 0..h {
            let v = mask[(r, c)];
            if v != cur {
                out.push(run);
                run = 0;
                cur = v;
            }
            run += 1;
        }
    }
    out.push(run);
    out
}

/// Encodes RLE counts as the COCO API's compressed string.
pub fn rle_to_string(counts: &[u64]) -> String {
    let mut s = String::new();
    for i in 0..counts.len() {
        let mut x = counts[i] as i64;
        if i > 2 {
            x -= counts[i - 2] as i64;
        }
        loop {
            let mut c = (x & 0x1f) as u8;
            x >>= 5;
            let more = if c & 0x10 != 0 { x != -1 } else { x != 0 };
            if more {
                c |= 0x20;
            }
            s.push((c + 48) as char);
            if !more {
                break;
            }
        }
    }
    s
}

/// Decodes the COCO API's compressed RLE string into run lengths.
pub fn rle_from_string(s: &str) -> Result<Vec<u64>, ObserveError> {
    let err = |m: String| field_err(Path::new("<rle>"), "counts".into(), m);
    let b = s.as_bytes();
    let mut counts: Vec<u64> = Vec::new();
    let mut p = 0usize;
    while p < b.len() {
        let mut x: i64 = 0;
        let mut k = 0u32;
        loop {
            let Some(&ch) = b.get(p) else {
                return Err(err(format!(
                    "compressed RLE string ends inside a count at character {p}; expected a final character below 'P'"
                )));
            };
            if !(48..48 + 64).contains(&ch) {
                return Err(err(format!(
                    "character {:?} at position {p} is outside the RLE alphabet '0'..='o'",
                    ch as char
                )));
            }
            if k >= 12 {
                return Err(err(format!(
                    "count at position {p} is too long (more than 60 bits)"
                )));
            }
            let c = (ch - 48) as i64;
            x |= (c & 0x1f) << (5 * k);
            p += 1;
            k += 1;
            if c & 0x20 == 0 {
                if c & 0x10 != 0 {
                    x |= -1i64 << (5 * k);
                }
                break;
            }
        }
        let m = counts.len();
        if m > 2 {
            x += counts[m - 2] as i64;
        }
        if x < 0 {
            return Err(err(format!(
                "count {m} decodes to {x}; expected a non-negative run length"
            )));
        }
        counts.push(x as u64);
    }
    Ok(counts)
}

fn category_hint(file: &CocoFile) -> String {
    let names: Vec<&str> = file.categories.iter().map(|c| c.name.as_str()).collect();
    if names.is_empty() {
        "the file has no categories".into()
    } else if names.len() <= 12 {
        format!("categories are: {}", names.join(", "))
    } else {
        format!(
            "categories include: {}, ... ({} in all)",
            names[..12].join(", "),
            names.len()
        )
    }
}

fn polygon_points(seg: &CocoSegmentation) -> Option<usize> {
    match seg {
        CocoSegmentation::Polygons(p) => Some(p.iter().map(|v| v.len() / 2).sum()),
        _ => None,
    }
}

/// Loads the observations a COCO selection names (see [`CocoSelection`]).
pub(crate) fn load_coco(
    path: &Path,
    opts: &ObserveOptions,
) -> Result<Vec<Observation>, ObserveError> {
    let sel = opts.coco.clone();
    let keep: Box<dyn FnMut(AnnotationKey) -> bool> = match &sel {
        CocoSelection::None => {
            return Err(ObserveError::InvalidOption {
                option: "coco".into(),
                message: format!(
                    "{} is a COCO annotation file; expected a selection: an annotation id, or an image id (optionally with a category name)",
                    path.display()
                ),
            })
        }
        CocoSelection::Annotation(id) => {
            let id = *id;
            Box::new(move |k: AnnotationKey| k.0 == id)
        }
        CocoSelection::Image { image_id, .. } => {
            let id = *image_id;
            Box::new(move |k: AnnotationKey| k.1 == id)
        }
        CocoSelection::Category { .. } => Box::new(|_| true),
    };
    let file = CocoFile::open_filtered(path, keep)?;
    let src = path.display().to_string();
    let mut groups: Vec<(String, Vec<&CocoAnnotation>)> = Vec::new();
    let mut largest = false;
    match &sel {
        CocoSelection::None => {}
        CocoSelection::Annotation(id) => {
            let Some(a) = file.annotations.iter().find(|a| a.id == *id) else {
                let hint = match file.annotation_id_range {
                    Some((lo, hi)) => format!(
                        "the file has {} annotations with ids from {lo} to {hi}",
                        file.annotation_count
                    ),
                    None => "the file has no annotations".into(),
                };
                return Err(ObserveError::NotFound {
                    path: path.to_path_buf(),
                    what: format!("annotation id {id}"),
                    hint,
                });
            };
            groups.push((format!("{src}#ann={id}"), vec![a]));
        }
        CocoSelection::Image {
            image_id,
            category,
            instances,
        } => {
            if file.image(*image_id).is_none() {
                return Err(ObserveError::NotFound {
                    path: path.to_path_buf(),
                    what: format!("image id {image_id}"),
                    hint: format!("the file has {} images", file.images.len()),
                });
            }
            let cat = match category {
                Some(name) => {
                    Some(
                        file.category_by_name(name)
                            .ok_or_else(|| ObserveError::NotFound {
                                path: path.to_path_buf(),
                                what: format!("category {name:?}"),
                                hint: category_hint(&file),
                            })?,
                    )
                }
                None => None,
            };
            let anns: Vec<&CocoAnnotation> = file
                .annotations
                .iter()
                .filter(|a| a.image_id == *image_id && cat.is_none_or(|c| c.id == a.category_id))
                .collect();
            if anns.is_empty() {
                let present: Vec<String> = {
                    let mut ids: Vec<u64> = file
                        .annotations
                        .iter()
                        .filter(|a| a.image_id == *image_id)
                        .map(|a| a.category_id)
                        .collect();
                    ids.sort_unstable();
                    ids.dedup();
                    ids.iter()
                        .map(|id| {
                            file.categories
                                .iter()
                                .find(|c| c.id == *id)
                                .map(|c| c.name.clone())
                                .unwrap_or_else(|| format!("#{id}"))
                        })
                        .collect()
                };
                return Err(ObserveError::NotFound {
                    path: path.to_path_buf(),
                    what: format!(
                        "an annotation of {} in image id {image_id}",
                        cat.map(|c| format!("category {:?}", c.name))
                            .unwrap_or_else(|| "any category".into())
                    ),
                    hint: if present.is_empty() {
                        "the image has no annotations".into()
                    } else {
                        format!("the image has: {}", present.join(", "))
                    },
                });
            }
            largest = *instances == Instances::Largest;
            let mut label = format!("{src}#image={image_id}");
            if let Some(c) = cat {
                label.push_str(&format!("&category={}", c.name));
            }
            if largest {
                label.push_str("&largest");
            }
            groups.push((label, anns));
        }
        CocoSelection::Category { name, limit } => {
            let cat = file
                .category_by_name(name)
                .ok_or_else(|| ObserveError::NotFound {
                    path: path.to_path_buf(),
                    what: format!("category {name:?}"),
                    hint: category_hint(&file),
                })?;
            for a in file
                .annotations
                .iter()
                .filter(|a| a.category_id == cat.id)
                .take(limit.unwrap_or(usize::MAX))
            {
                groups.push((format!("{src}#ann={}", a.id), vec![a]));
            }
            if groups.is_empty() {
                return Err(ObserveError::NotFound {
                    path: path.to_path_buf(),
                    what: format!("an annotation of category {:?}", cat.name),
                    hint: format!(
                        "the file has {} annotations of other categories",
                        file.annotation_count
                    ),
                });
            }
        }
    }
    let mut out = Vec::with_capacity(groups.len());
    for (label, anns) in groups {
        let mut mask: Option<Array2<bool>> = None;
        let mut best = 0usize;
        let mut points = 0usize;
        let mut any_rle = false;
        for a in &anns {
            let m = file.mask(path, a)?;
            let p = polygon_points(&a.segmentation);
            any_rle |= p.is_none();
            if largest {
                let area = m.iter().filter(|&&v| v).count();
                if mask.is_none() || area > best {
                    best = area;
                    points = p.unwrap_or(0);
                    any_rle = p.is_none();
                    mask = Some(m);
                }
            } else {
                points += p.unwrap_or(0);
                match &mut mask {
                    None => mask = Some(m),
                    Some(acc) => ndarray::Zip::from(acc).and(&m).for_each(|x, &y| *x |= y),
                }
            }
        }
        let Some(mask) = mask else { continue };
        let image_entry = file.image(anns[0].image_id);
        if any_rle {
            points = boundary_pixels(&mask);
        }
        let mut obs = Observation {
            mask,
            image: None,
            frame: Frame::identity(),
            source: label,
            view: "coco".into(),
            input_points: points,
        };
        if let Some(p) = &opts.image {
            let file_path = if p.is_dir() {
                p.join(image_entry.map(|i| i.file_name.as_str()).unwrap_or(""))
            } else {
                p.clone()
            };
            let img = load_rgb_image(&file_path, opts)?;
            let (h, w) = obs.mask.dim();
            if img.width() as usize != w || img.height() as usize != h {
                return Err(ObserveError::InvalidOption {
                    option: "image".into(),
                    message: format!(
                        "{} is {}x{} but the annotation's image is {w}x{h}; expected the same size",
                        file_path.display(),
                        img.width(),
                        img.height()
                    ),
                });
            }
            obs.image = Some(img);
        }
        out.push(obs);
    }
    Ok(out)
}
