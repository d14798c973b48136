//! Stage G: the control polygons of the segmentation's parts (one part, a partition with
//! shared arcs, or parts abstracted one by one for a union).

use neusoga_areaspline::{Composition, Rings};
use neusoga_percept::Segmentation;
use neusoga_scalespace::{GeometryOptions, MaskGeometry, PartitionGeometry};

use crate::{Overlap, PipelineError};

/// The geometry of the parts (stage G output).
#[derive(Debug, Clone)]
pub enum PartsGeometry {
    /// One abstraction per part (one part, or overlapping parts).
    Separate(Vec<MaskGeometry>),
    /// A true partition with shared arcs.
    Partition(Box<PartitionGeometry>),
}

/// What stage G gives: the parts' geometry, each part's control rings, and how the parts
/// compose.
#[derive(Debug, Clone)]
pub(crate) struct Geometry {
    /// The parts' geometry.
    pub(crate) parts: PartsGeometry,
    /// Each part's control rings.
    pub(crate) rings: Vec<Rings>,
    /// How the parts' fields combine.
    pub(crate) composition: Composition,
}

impl Geometry {
    /// One part: the geometry of a mask.
    pub(crate) fn of_mask(g: MaskGeometry) -> Geometry {
        Geometry {
            rings: vec![g.rings.clone()],
            parts: PartsGeometry::Separate(vec![g]),
            composition: Composition::Sum,
        }
    }
}

/// Stage G for the segmentation's parts: one part, a partition (the union's control polygons
/// cut along the shared arcs, so the parts sum to the one-part model), or separately
/// abstracted overlapping parts composed as `overlap` says.
pub(crate) fn abstract_parts(
    segmentation: &Segmentation,
    options: &GeometryOptions,
    overlap: Overlap,
    (rows, cols): (usize, usize),
) -> Result<Geometry, PipelineError> {
    if segmentation.parts.len() == 1 {
        let g = neusoga_scalespace::abstract_mask(segmentation.parts[0].mask.view(), options)?;
        return Ok(Geometry::of_mask(g));
    }
    if segmentation.partition {
        let labels = segmentation.labels(rows, cols);
        let union = labels.mapv(|l| l != 0);
        let whole = neusoga_scalespace::abstract_mask(union.view(), options)?;
        let (pg, _) =
            neusoga_scalespace::abstract_partition_within(labels.view(), &whole, options)?;
        return Ok(Geometry {
            rings: pg.parts.clone(),
            parts: PartsGeometry::Partition(Box::new(pg)),
            composition: Composition::Sum,
        });
    }
    let gs = segmentation
        .parts
        .iter()
        .map(|p| neusoga_scalespace::abstract_mask(p.mask.view(), options))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Geometry {
        rings: gs.iter().map(|g| g.rings.clone()).collect(),
        parts: PartsGeometry::Separate(gs),
        composition: overlap.union(),
    })
}

/// Stage G again with `traced` options (every ring keeping its traced contour): the same
/// traced rings and fusions simplified differently for separate parts, the partition's
/// geometry anew.
pub(crate) fn refit_traced(
    geometry: &Geometry,
    segmentation: &Segmentation,
    (earlier, traced): (&GeometryOptions, &GeometryOptions),
    overlap: Overlap,
    size: (usize, usize),
) -> Result<Geometry, PipelineError> {
    match &geometry.parts {
        PartsGeometry::Separate(gs) => {
            let gs2 = gs
                .iter()
                .map(|x| neusoga_scalespace::refit(x, earlier, traced))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Geometry {
                rings: gs2.iter().map(|x| x.rings.clone()).collect(),
                parts: PartsGeometry::Separate(gs2),
                composition: geometry.composition,
            })
        }
        PartsGeometry::Partition(_) => abstract_parts(segmentation, traced, overlap, size),
    }
}
