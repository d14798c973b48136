//! The shape of a COCO instances file's elements as serde-derived structs, and the few
//! leniencies real files need (ids written as `5.0`, `iscrowd` as a boolean).

use std::fmt;

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Unexpected, Visitor};
use serde::Deserialize;
use serde_json::Value;

use super::CocoSegmentation;

/// An entry of `images`.
#[derive(Deserialize)]
pub(super) struct ImageEntry {
    #[serde(deserialize_with = "count")]
    pub(super) id: u64,
    #[serde(deserialize_with = "count")]
    pub(super) width: u64,
    #[serde(deserialize_with = "count")]
    pub(super) height: u64,
    #[serde(default)]
    pub(super) file_name: Option<String>,
}

/// An entry of `categories`.
#[derive(Deserialize)]
pub(super) struct CategoryEntry {
    #[serde(deserialize_with = "count")]
    pub(super) id: u64,
    pub(super) name: String,
}

/// An entry of `annotations`, its segmentation kept as JSON until the filter has kept it.
#[derive(Deserialize)]
pub(super) struct AnnotationEntry {
    #[serde(deserialize_with = "count")]
    pub(super) id: u64,
    #[serde(deserialize_with = "count")]
    pub(super) image_id: u64,
    #[serde(deserialize_with = "count")]
    pub(super) category_id: u64,
    #[serde(default)]
    pub(super) area: Option<f64>,
    #[serde(default, deserialize_with = "flag")]
    pub(super) iscrowd: bool,
    #[serde(default)]
    pub(super) segmentation: Option<Value>,
}

/// A `segmentation`: a list of polygons or an RLE object (`counts` a list or a string).
pub(super) struct SegmentationEntry(pub(super) CocoSegmentation);

#[derive(Deserialize)]
struct RleEntry {
    counts: Counts,
    size: [usize; 2],
}

enum Counts {
    Runs(Vec<u64>),
    Compressed(String),
}

/// One run length of an uncompressed RLE.
struct Run(u64);

impl<'de> Deserialize<'de> for Run {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        count(d).map(Run)
    }
}

/// A non-negative integer, also when written as an integral float (`5.0`).
fn count<'de, D: Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    d.deserialize_any(CountVisitor)
}

/// `iscrowd`: an integer (non-zero is true) or a boolean; null is false.
fn flag<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    d.deserialize_any(FlagVisitor)
}

struct CountVisitor;

impl Visitor<'_> for CountVisitor {
    type Value = u64;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a non-negative integer")
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<u64, E> {
        Ok(v)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<u64, E> {
        u64::try_from(v).map_err(|_| E::invalid_value(Unexpected::Signed(v), &self))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<u64, E> {
        if v.fract() == 0.0 && (0.0..1.8e19).contains(&v) {
            Ok(v as u64)
        } else {
            Err(E::invalid_value(Unexpected::Float(v), &self))
        }
    }
}

struct FlagVisitor;

impl Visitor<'_> for FlagVisitor {
    type Value = bool;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("0, 1 or a boolean")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<bool, E> {
        Ok(v)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<bool, E> {
        Ok(v != 0)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<bool, E> {
        Ok(v != 0)
    }
    fn visit_unit<E: de::Error>(self) -> Result<bool, E> {
        Ok(false)
    }
}

impl<'de> Deserialize<'de> for SegmentationEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(SegmentationVisitor)
    }
}

struct SegmentationVisitor;

impl<'de> Visitor<'de> for SegmentationVisitor {
    type Value = SegmentationEntry;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of polygons or an RLE object")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<SegmentationEntry, A::Error> {
        let mut polygons = Vec::with_capacity(seq.size_hint().unwrap_or(1));
        while let Some(Polygon(coords)) = seq.next_element()? {
            // Fewer than 3 points enclose no area (real files have a few such polygons next
            // to proper ones): they cover no pixel centre, so they are skipped.
            if coords.len() >= 6 {
                polygons.push(coords);
            }
        }
        Ok(SegmentationEntry(CocoSegmentation::Polygons(polygons)))
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<SegmentationEntry, A::Error> {
        let rle = RleEntry::deserialize(de::value::MapAccessDeserializer::new(map))?;
        Ok(SegmentationEntry(match rle.counts {
            Counts::Runs(counts) => CocoSegmentation::Rle {
                counts,
                size: rle.size,
            },
            Counts::Compressed(counts) => CocoSegmentation::CompressedRle {
                counts,
                size: rle.size,
            },
        }))
    }
}

/// One polygon `[x0, y0, x1, y1, ...]`: an even count of numbers.
struct Polygon(Vec<f64>);

impl<'de> Deserialize<'de> for Polygon {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let coords = Vec::<f64>::deserialize(d)?;
        if coords.len() % 2 != 0 {
            return Err(de::Error::custom(format_args!(
                "expected a polygon [x0, y0, x1, y1, ...] (an even count of numbers), found {} number(s)",
                coords.len()
            )));
        }
        Ok(Polygon(coords))
    }
}

impl<'de> Deserialize<'de> for Counts {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(CountsVisitor)
    }
}

struct CountsVisitor;

impl<'de> Visitor<'de> for CountsVisitor {
    type Value = Counts;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of run lengths or an RLE string")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Counts, E> {
        Ok(Counts::Compressed(v.to_string()))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Counts, A::Error> {
        let mut runs = Vec::with_capacity(seq.size_hint().unwrap_or(0));
        while let Some(Run(run)) = seq.next_element()? {
            runs.push(run);
        }
        Ok(Counts::Runs(runs))
    }
}
