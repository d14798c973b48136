//! Keyword options as the command line's arguments: the same names (underscores for hyphens),
//! the same defaults ([`ObserveArgs::default`], [`PipelineArgs::default`]) and the same checks.

use std::path::PathBuf;

use clap::ValueEnum;
use neusoga_pipeline::cli::{ObserveArgs, PipelineArgs};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;

/// The options of `load` (the observation layer's).
pub(crate) const OBSERVE_KEYS: &[&str] = &[
    "view",
    "resolution",
    "trim",
    "threshold",
    "invert",
    "image",
    "format",
    "ann_id",
    "image_id",
    "category",
    "limit",
];

/// The options of `abstract` (the pipeline's).
pub(crate) const PIPELINE_KEYS: &[&str] = &[
    "segmenter",
    "preset",
    "max_error",
    "degree",
    "radius",
    "composition",
    "sam",
    "betti_check",
    "max_rings",
    "world",
];

/// The keys of a `sam` dict.
const SAM_KEYS: &[&str] = &["encoder", "decoder", "cache", "max_prompts", "max_points"];

/// Keyword options split into the two argument groups.
#[derive(Debug, Clone, Default)]
pub(crate) struct Options {
    /// The observation layer's.
    pub(crate) observe: ObserveArgs,
    /// The pipeline's.
    pub(crate) pipeline: PipelineArgs,
}

/// A `TypeError` for a keyword outside `allowed`, as Python's own.
fn check_keys(kwargs: &Bound<'_, PyDict>, allowed: &[&str], what: &str) -> PyResult<()> {
    for key in kwargs.keys() {
        let key: String = key.extract()?;
        if !allowed.contains(&key.as_str()) {
            return Err(PyTypeError::new_err(format!(
                "{what} got an unexpected keyword argument {key:?} (expected one of: {})",
                allowed.join(", ")
            )));
        }
    }
    Ok(())
}

/// The value of `key`, when given and not `None`.
fn get<'py, T: for<'a> FromPyObject<'a, 'py>>(
    kwargs: &Bound<'py, PyDict>,
    key: &str,
) -> PyResult<Option<T>> {
    match kwargs.get_item(key)? {
        Some(v) if !v.is_none() => v.extract::<T>().map(Some).map_err(|_| {
            PyTypeError::new_err(format!(
                "invalid {key}={}: expected {}",
                v.repr().map(|r| r.to_string()).unwrap_or_default(),
                std::any::type_name::<T>()
                    .rsplit("::")
                    .next()
                    .unwrap_or("a value")
            ))
        }),
        _ => Ok(None),
    }
}

/// A command-line enum from its name (`"smooth-union"` or `"smooth_union"`).
fn choice<E: ValueEnum>(key: &str, value: &str) -> PyResult<E> {
    E::from_str(&value.replace('_', "-"), true).map_err(|_| {
        let names: Vec<String> = E::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_string()))
            .collect();
        errors::value(format!(
            "invalid {key} {value:?}: expected one of {}",
            names.join(", ")
        ))
    })
}

/// `view`: `"xy"`, `"xy;1,1,1"`, or a sequence of views.
fn views(kwargs: &Bound<'_, PyDict>) -> PyResult<Option<String>> {
    let Some(v) = kwargs.get_item("view")? else {
        return Ok(None);
    };
    if let Ok(s) = v.extract::<String>() {
        return Ok(Some(s));
    }
    let list: Vec<String> = v
        .extract()
        .map_err(|_| PyTypeError::new_err("invalid view: expected a str or a list of str"))?;
    Ok(Some(list.join(";")))
}

impl Options {
    /// The options in `kwargs` (each one of `allowed`), the command line's defaults for the rest.
    pub(crate) fn from_kwargs(
        kwargs: Option<&Bound<'_, PyDict>>,
        allowed: &[&[&str]],
        what: &str,
    ) -> PyResult<Options> {
        let mut o = Options::default();
        let Some(kw) = kwargs else {
            return Ok(o);
        };
        check_keys(kw, &allowed.concat(), what)?;
        o.read_observe(kw)?;
        o.read_pipeline(kw)?;
        Ok(o)
    }

    fn read_observe(&mut self, kw: &Bound<'_, PyDict>) -> PyResult<()> {
        let a = &mut self.observe;
        if let Some(v) = views(kw)? {
            a.view = v;
        }
        a.resolution = get(kw, "resolution")?.unwrap_or(a.resolution);
        a.trim = get(kw, "trim")?.unwrap_or(a.trim);
        a.threshold = get(kw, "threshold")?.unwrap_or(a.threshold);
        a.invert = get(kw, "invert")?.unwrap_or(a.invert);
        a.image = get::<PathBuf>(kw, "image")?.or(a.image.take());
        a.format = get(kw, "format")?.or(a.format.take());
        a.ann_id = get(kw, "ann_id")?;
        a.image_id = get(kw, "image_id")?;
        a.category = get(kw, "category")?;
        a.limit = get(kw, "limit")?;
        Ok(())
    }

    fn read_pipeline(&mut self, kw: &Bound<'_, PyDict>) -> PyResult<()> {
        let a = &mut self.pipeline;
        if let Some(s) = get::<String>(kw, "segmenter")? {
            a.segmenter = choice("segmenter", &s)?;
        }
        if let Some(s) = get::<String>(kw, "preset")? {
            a.preset = choice("preset", &s)?;
        }
        if let Some(s) = get::<String>(kw, "composition")? {
            a.composition = choice("composition", &s)?;
        }
        a.max_error = get(kw, "max_error")?.unwrap_or(a.max_error);
        a.degree = get(kw, "degree")?.unwrap_or(a.degree);
        a.radius = get(kw, "radius")?;
        a.no_betti_check = !get(kw, "betti_check")?.unwrap_or(true);
        a.max_rings = get(kw, "max_rings")?.unwrap_or(a.max_rings);
        a.world = get(kw, "world")?.unwrap_or(a.world);
        if let Some(sam) = get::<Bound<'_, PyDict>>(kw, "sam")? {
            check_keys(&sam, SAM_KEYS, "sam")?;
            a.sam_encoder = get(&sam, "encoder")?;
            a.sam_decoder = get(&sam, "decoder")?;
            a.sam_cache = get(&sam, "cache")?;
            a.sam_max_prompts = get(&sam, "max_prompts")?.unwrap_or(a.sam_max_prompts);
            a.sam_max_points = get(&sam, "max_points")?.unwrap_or(a.sam_max_points);
        }
        Ok(())
    }
}
