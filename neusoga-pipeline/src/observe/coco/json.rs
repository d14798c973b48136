//! The streaming parse of a COCO instances file: the top-level object's `images` and
//! `categories` read whole, its `annotations` one by one through a filter, every field checked
//! with its path in the error.

use std::cell::RefCell;
use std::fmt;
use std::io::Read;
use std::path::Path;

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};

use super::{AnnotationKey, CocoAnnotation, CocoCategory, CocoFile, CocoImage, CocoSegmentation};
use crate::observe::error::{io_error, one_line, ObserveError};

pub(super) fn field_err(path: &Path, field: String, message: String) -> ObserveError {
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
        Value::String(s) => format!("the string {}", crate::observe::error::quote(s)),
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

/// [`CocoFile::from_reader`]: one streaming pass, the annotations `filter` rejects dropped
/// as soon as they are read.
pub(super) fn read<R: Read>(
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
