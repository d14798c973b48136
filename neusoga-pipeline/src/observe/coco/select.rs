//! The observations of a COCO selection: an annotation, an image's instances (united or the
//! largest), or a category's annotations.

use std::path::Path;

use ndarray::Array2;

use super::{AnnotationKey, CocoAnnotation, CocoFile, CocoSegmentation};
use crate::metrics::boundary_pixel_count;
use crate::observe::error::ObserveError;
use crate::observe::raster::load_rgb_image;
use crate::observe::{CocoSelection, Frame, Instances, Observation, ObserveOptions};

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
    let file = CocoFile::open_filtered(path, annotation_filter(path, &opts.coco)?)?;
    let groups = select(&file, path, &opts.coco)?;
    let mut out = Vec::with_capacity(groups.len());
    for group in groups {
        if let Some(mut obs) = observation(&file, path, &group, opts.max_pixels)? {
            if let Some(p) = &opts.image {
                attach_image(&mut obs, &file, group.annotations[0], p, opts)?;
            }
            out.push(obs);
        }
    }
    Ok(out)
}

/// The annotations one observation unites (or takes the largest of), and its source label.
struct Group<'f> {
    label: String,
    annotations: Vec<&'f CocoAnnotation>,
    largest: bool,
}

/// Which annotations the streaming parse keeps for `sel` (an error without a selection).
fn annotation_filter(
    path: &Path,
    sel: &CocoSelection,
) -> Result<Box<dyn FnMut(AnnotationKey) -> bool>, ObserveError> {
    Ok(match sel {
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
    })
}

/// The groups of `sel` in `file`; a selection that finds nothing is an error with a hint.
fn select<'f>(
    file: &'f CocoFile,
    path: &Path,
    sel: &CocoSelection,
) -> Result<Vec<Group<'f>>, ObserveError> {
    let src = path.display().to_string();
    match sel {
        CocoSelection::None => Ok(Vec::new()),
        CocoSelection::Annotation(id) => Ok(vec![annotation_group(file, path, &src, *id)?]),
        CocoSelection::Image {
            image_id,
            category,
            instances,
        } => Ok(vec![image_group(
            file,
            path,
            &src,
            (*image_id, category.as_deref()),
            *instances == Instances::Largest,
        )?]),
        CocoSelection::Category { name, limit } => {
            category_groups(file, path, &src, name, limit.unwrap_or(usize::MAX))
        }
    }
}

/// One annotation by id.
fn annotation_group<'f>(
    file: &'f CocoFile,
    path: &Path,
    src: &str,
    id: u64,
) -> Result<Group<'f>, ObserveError> {
    let Some(a) = file.annotations.iter().find(|a| a.id == id) else {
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
    Ok(Group {
        label: format!("{src}#ann={id}"),
        annotations: vec![a],
        largest: false,
    })
}

/// An image's annotations (of one category, when named): united, or the largest.
fn image_group<'f>(
    file: &'f CocoFile,
    path: &Path,
    src: &str,
    (image_id, category): (u64, Option<&str>),
    largest: bool,
) -> Result<Group<'f>, ObserveError> {
    if file.image(image_id).is_none() {
        return Err(ObserveError::NotFound {
            path: path.to_path_buf(),
            what: format!("image id {image_id}"),
            hint: format!("the file has {} images", file.images.len()),
        });
    }
    let cat = match category {
        Some(name) => Some(named_category(file, path, name)?),
        None => None,
    };
    let annotations: Vec<&CocoAnnotation> = file
        .annotations
        .iter()
        .filter(|a| a.image_id == image_id && cat.is_none_or(|c| c.id == a.category_id))
        .collect();
    if annotations.is_empty() {
        return Err(ObserveError::NotFound {
            path: path.to_path_buf(),
            what: format!(
                "an annotation of {} in image id {image_id}",
                cat.map(|c| format!("category {:?}", c.name))
                    .unwrap_or_else(|| "any category".into())
            ),
            hint: image_hint(file, image_id),
        });
    }
    let mut label = format!("{src}#image={image_id}");
    if let Some(c) = cat {
        label.push_str(&format!("&category={}", c.name));
    }
    if largest {
        label.push_str("&largest");
    }
    Ok(Group {
        label,
        annotations,
        largest,
    })
}

/// The categories an image's annotations have, for the error of a selection that finds none.
fn image_hint(file: &CocoFile, image_id: u64) -> String {
    let mut ids: Vec<u64> = file
        .annotations
        .iter()
        .filter(|a| a.image_id == image_id)
        .map(|a| a.category_id)
        .collect();
    ids.sort_unstable();
    ids.dedup();
    let present: Vec<String> = ids
        .iter()
        .map(|id| {
            file.categories
                .iter()
                .find(|c| c.id == *id)
                .map(|c| c.name.clone())
                .unwrap_or_else(|| format!("#{id}"))
        })
        .collect();
    if present.is_empty() {
        "the image has no annotations".into()
    } else {
        format!("the image has: {}", present.join(", "))
    }
}

/// The category named `name` ([`CocoFile::category_by_name`]), or an error listing them.
fn named_category<'f>(
    file: &'f CocoFile,
    path: &Path,
    name: &str,
) -> Result<&'f super::CocoCategory, ObserveError> {
    file.category_by_name(name)
        .ok_or_else(|| ObserveError::NotFound {
            path: path.to_path_buf(),
            what: format!("category {name:?}"),
            hint: category_hint(file),
        })
}

/// Each annotation of a category, one observation each, at most `limit`.
fn category_groups<'f>(
    file: &'f CocoFile,
    path: &Path,
    src: &str,
    name: &str,
    limit: usize,
) -> Result<Vec<Group<'f>>, ObserveError> {
    let cat = named_category(file, path, name)?;
    let groups: Vec<Group<'f>> = file
        .annotations
        .iter()
        .filter(|a| a.category_id == cat.id)
        .take(limit)
        .map(|a| Group {
            label: format!("{src}#ann={}", a.id),
            annotations: vec![a],
            largest: false,
        })
        .collect();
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
    Ok(groups)
}

/// The observation of a group: its annotations' masks united (or the largest), with the input
/// points of their polygons (the boundary pixels when an RLE is among them), on a canvas of at
/// most `max_pixels`; `None` for a group without annotations.
fn observation(
    file: &CocoFile,
    path: &Path,
    group: &Group<'_>,
    max_pixels: u64,
) -> Result<Option<Observation>, ObserveError> {
    let mut mask: Option<Array2<bool>> = None;
    let mut best = 0usize;
    let mut points = 0usize;
    let mut any_rle = false;
    for a in &group.annotations {
        let m = file.mask_within(path, a, max_pixels)?;
        let p = polygon_points(&a.segmentation);
        any_rle |= p.is_none();
        if group.largest {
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
    let Some(mask) = mask else { return Ok(None) };
    if any_rle {
        points = boundary_pixel_count(mask.view());
    }
    Ok(Some(Observation {
        mask,
        image: None,
        frame: Frame::identity(),
        source: group.label.clone(),
        view: "coco".into(),
        input_points: points,
        warnings: Vec::new(),
    }))
}

/// The RGB image of `ann`'s image (`p`: the file, or a folder holding the file named in
/// `images`), which must have the mask's size.
fn attach_image(
    obs: &mut Observation,
    file: &CocoFile,
    ann: &CocoAnnotation,
    p: &Path,
    opts: &ObserveOptions,
) -> Result<(), ObserveError> {
    let image_entry = file.image(ann.image_id);
    let file_path = if p.is_dir() {
        p.join(image_entry.map(|i| i.file_name.as_str()).unwrap_or(""))
    } else {
        p.to_path_buf()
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
    Ok(())
}
