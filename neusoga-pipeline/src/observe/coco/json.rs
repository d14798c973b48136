//! The streaming parse of a COCO instances file: the top-level object's `images` and
//! `categories` read whole, its `annotations` one by one through a filter; each element's shape
//! is a serde derive ([`super::shape`]) and `serde_path_to_error` names the field in errors.

use std::cell::RefCell;
use std::fmt;
use std::io::Read;
use std::path::Path;

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::error::Category;
use serde_json::Value;

use super::shape::{AnnotationEntry, CategoryEntry, ImageEntry, SegmentationEntry};

use super::{AnnotationKey, CocoAnnotation, CocoCategory, CocoFile, CocoImage, CocoSegmentation};
use crate::observe::error::{io_error, one_line, ObserveError};

pub(super) fn field_err(path: &Path, field: String, message: String) -> ObserveError {
    ObserveError::Field {
        path: path.to_path_buf(),
        field,
        message,
    }
}

/// The field a data error points at: the tracked path, a missing field's own name appended
/// (`annotations[3].id`, not `annotations[3]`); `prefix` is where `path` starts.
fn field_of(prefix: &str, path: &serde_path_to_error::Path, message: &str) -> String {
    let mut field = prefix.to_string();
    let tracked = path.to_string();
    if tracked != "." {
        if !field.is_empty() && !tracked.starts_with('[') {
            field.push('.');
        }
        field.push_str(&tracked);
    }
    if let Some(name) = message
        .strip_prefix("missing field `")
        .and_then(|r| r.strip_suffix('`'))
    {
        if !field.is_empty() {
            field.push('.');
        }
        field.push_str(name);
    }
    field
}

/// serde_json's message without the " at line L column C" it appends (the variants carry
/// those).
fn message_of(e: &serde_json::Error) -> String {
    let mut msg = one_line(&e.to_string());
    if let Some(k) = msg.rfind(" at line ") {
        msg.truncate(k);
    }
    msg
}

/// A kept annotation's segmentation, typed; errors name `{ctx}…`.
fn parse_segmentation(path: &Path, v: Value, ctx: &str) -> Result<CocoSegmentation, ObserveError> {
    serde_path_to_error::deserialize::<_, SegmentationEntry>(v)
        .map(|s| s.0)
        .map_err(|e| {
            let message = message_of(e.inner());
            field_err(path, field_of(ctx, e.path(), &message), message)
        })
}

struct Ctx<'a> {
    path: &'a Path,
    filter: RefCell<&'a mut dyn FnMut(AnnotationKey) -> bool>,
    error: RefCell<Option<ObserveError>>,
}

impl<'a> Ctx<'a> {
    fn new(path: &'a Path, filter: &'a mut dyn FnMut(AnnotationKey) -> bool) -> Ctx<'a> {
        Ctx {
            path,
            filter: RefCell::new(filter),
            error: RefCell::new(None),
        }
    }

    fn fail<E: de::Error>(&self, e: ObserveError) -> E {
        let msg = e.to_string();
        *self.error.borrow_mut() = Some(e);
        E::custom(msg)
    }
}

/// What the top-level object held; `images` and `annotations` must both be there.
struct TopLevel {
    file: CocoFile,
    seen_images: bool,
    seen_annotations: bool,
}

struct Top<'c, 'a>(&'c Ctx<'a>);

impl<'de> DeserializeSeed<'de> for Top<'_, '_> {
    type Value = TopLevel;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<TopLevel, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for Top<'_, '_> {
    type Value = TopLevel;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a COCO instances object with `images`, `annotations` and `categories`")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<TopLevel, A::Error> {
        let mut top = TopLevel {
            file: CocoFile::default(),
            seen_images: false,
            seen_annotations: false,
        };
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "images" => {
                    top.seen_images = true;
                    let images: Vec<ImageEntry> = map.next_value()?;
                    top.file.images = images.into_iter().map(image_of).collect();
                }
                "categories" => {
                    let categories: Vec<CategoryEntry> = map.next_value()?;
                    top.file.categories = categories
                        .into_iter()
                        .map(|c| CocoCategory {
                            id: c.id,
                            name: c.name,
                        })
                        .collect();
                }
                "annotations" => {
                    top.seen_annotations = true;
                    map.next_value_seed(Anns(self.0, &mut top.file))?;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        Ok(top)
    }
}

fn image_of(im: ImageEntry) -> CocoImage {
    CocoImage {
        id: im.id,
        width: usize::try_from(im.width).unwrap_or(usize::MAX),
        height: usize::try_from(im.height).unwrap_or(usize::MAX),
        file_name: im.file_name.unwrap_or_default(),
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
        let mut index = 0usize;
        while let Some(a) = seq.next_element::<AnnotationEntry>()? {
            out.annotation_count += 1;
            out.annotation_id_range = Some(match out.annotation_id_range {
                None => (a.id, a.id),
                Some((lo, hi)) => (lo.min(a.id), hi.max(a.id)),
            });
            if (ctx.filter.borrow_mut())((a.id, a.image_id, a.category_id)) {
                let ann = annotation_of(ctx.path, a, index).map_err(|e| ctx.fail(e))?;
                out.annotations.push(ann);
            }
            index += 1;
        }
        Ok(())
    }
}

/// A kept annotation, its segmentation typed.
fn annotation_of(
    path: &Path,
    a: AnnotationEntry,
    index: usize,
) -> Result<CocoAnnotation, ObserveError> {
    let ctx = format!("annotations[{index}].segmentation");
    let segmentation = match a.segmentation {
        Some(v) => parse_segmentation(path, v, &ctx)?,
        None => return Err(field_err(path, ctx, "missing; expected a value".into())),
    };
    Ok(CocoAnnotation {
        id: a.id,
        image_id: a.image_id,
        category_id: a.category_id,
        area: a.area.unwrap_or(0.0),
        iscrowd: a.iscrowd,
        segmentation,
        index,
    })
}

/// [`CocoFile::from_reader`]: one streaming pass, the annotations `filter` rejects dropped
/// as soon as they are read, the path of every field tracked for the errors.
pub(super) fn read<R: Read>(
    path: &Path,
    reader: R,
    filter: &mut dyn FnMut(AnnotationKey) -> bool,
) -> Result<CocoFile, ObserveError> {
    let ctx = Ctx::new(path, filter);
    let mut de = serde_json::Deserializer::from_reader(reader);
    let mut track = serde_path_to_error::Track::new();
    let res = pass(
        &ctx,
        serde_path_to_error::Deserializer::new(&mut de, &mut track),
    )
    .and_then(|top| de.end().map(|_| top));
    finish(
        &ctx,
        res.map_err(|e| json_error(path, &e, Some(&track.path()))),
    )
}

/// [`read`] for a source that can be read again: the streaming pass runs untracked (a fifth
/// faster), and only when it meets a value of the wrong shape is the source read again with
/// the paths tracked, to name the field. The filter cannot change where that happens (a
/// rejected annotation's segmentation is skipped either way, a kept one's is checked apart),
/// so the second pass keeps none.
pub(super) fn read_again<R: Read>(
    path: &Path,
    mut open: impl FnMut() -> Result<R, ObserveError>,
    filter: &mut dyn FnMut(AnnotationKey) -> bool,
) -> Result<CocoFile, ObserveError> {
    let ctx = Ctx::new(path, filter);
    let mut de = serde_json::Deserializer::from_reader(open()?);
    let res = pass(&ctx, &mut de).and_then(|top| de.end().map(|_| top));
    let res = match res {
        Err(e) if e.classify() == Category::Data && ctx.error.borrow().is_none() => {
            match read(path, open()?, &mut |_| false) {
                Err(tracked @ ObserveError::Field { .. }) => Err(tracked),
                _ => Err(json_error(path, &e, None)),
            }
        }
        res => res.map_err(|e| json_error(path, &e, None)),
    };
    finish(&ctx, res)
}

/// The top-level object through `de`.
fn pass<'de, D: de::Deserializer<'de, Error = serde_json::Error>>(
    ctx: &Ctx<'_>,
    de: D,
) -> Result<TopLevel, serde_json::Error> {
    Top(ctx).deserialize(de)
}

/// The file, once `images` and `annotations` were both there; an error the visitors stored
/// (a kept annotation's segmentation) before the parser's own.
fn finish(ctx: &Ctx<'_>, res: Result<TopLevel, ObserveError>) -> Result<CocoFile, ObserveError> {
    if let Some(err) = ctx.error.borrow_mut().take() {
        return Err(err);
    }
    let top = res?;
    for (seen, f) in [
        (top.seen_images, "images"),
        (top.seen_annotations, "annotations"),
    ] {
        if !seen {
            return Err(field_err(
                ctx.path,
                f.into(),
                "missing; expected a COCO instances file (with images, annotations, categories)"
                    .into(),
            ));
        }
    }
    Ok(top.file)
}

/// A parse error as [`ObserveError`]: a value of the wrong shape names its field, bad syntax
/// its line and column, a read error the file.
fn json_error(
    path: &Path,
    e: &serde_json::Error,
    at: Option<&serde_path_to_error::Path>,
) -> ObserveError {
    let message = message_of(e);
    match e.classify() {
        Category::Io => io_error(path, std::io::Error::other(message)),
        Category::Data if at.is_some_and(|at| at.iter().next().is_some()) => {
            let at = at.map(|at| field_of("", at, &message)).unwrap_or_default();
            field_err(path, at, message)
        }
        category => ObserveError::Json {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: if category == Category::Eof {
                format!("the file ends early ({message})")
            } else {
                message
            },
        },
    }
}
