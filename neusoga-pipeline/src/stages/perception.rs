//! Stage P: the topology's cores and voids prompt the segmenter; parts other than the mask
//! itself are made a partition of it.

use std::time::Instant;

use ndarray::Array2;
use neusoga_percept::{
    IdentitySegmenter, PartitionReport, Partitioner, Prompt, Scene, Segmentation, Segmenter, Step,
};
use neusoga_topo::Topology;

use super::{ms, same_mask};
use crate::observe::Observation;
use crate::{Overlap, PipelineError};

/// What stage P gives.
#[derive(Debug)]
pub(crate) struct Perception {
    /// The parts.
    pub(crate) segmentation: Segmentation,
    /// What the partition step changed (`None` when it did not run).
    pub(crate) partition: Option<PartitionReport>,
    /// The segmenter's sub-steps, and the partition step's.
    pub(crate) steps: Vec<Step>,
    /// Whether the segmentation is the mask as its only part.
    pub(crate) is_mask: bool,
    /// Time, ms.
    pub(crate) ms: f64,
}

/// The segmentation stage: the topology's cores and voids as prompts, the EDT as the distance
/// array; a segmenter that finds nothing falls back to the whole mask. With
/// [`Overlap::Partition`], parts other than the mask itself are made a partition of it
/// (`partitioner`, whose report is kept).
pub(crate) fn perceive(
    segmenter: &mut dyn Segmenter,
    (overlap, partitioner): (Overlap, &Partitioner),
    obs: &Observation,
    edt: &Array2<f32>,
    topology: &Topology,
) -> Result<Perception, PipelineError> {
    let t = Instant::now();
    let mask = &obs.mask;
    let (positive, negative) = prompts(topology);
    let scene = scene(segmenter, obs, edt, (&positive, &negative));
    let mut segmentation = segmenter.segment(&scene)?;
    let mut steps = segmenter.steps();
    if segmentation.parts.is_empty() {
        // A segmenter that finds nothing: fall back to the whole mask.
        segmentation = IdentitySegmenter.segment(&scene)?;
    }
    let mut is_mask = is_the_mask(&segmentation, mask);
    let mut partition = None;
    if overlap == Overlap::Partition && !is_mask {
        let t_p = Instant::now();
        let (s, r) = partitioner.partition(mask.view(), segmentation)?;
        segmentation = s;
        partition = Some(r);
        steps.push(Step {
            name: "partition_check",
            ms: ms(t_p),
            count: 1,
        });
        is_mask = is_the_mask(&segmentation, mask);
    }
    Ok(Perception {
        segmentation,
        partition,
        steps,
        is_mask,
        ms: ms(t),
    })
}

/// The prompts: the cores as positive, the voids as negative ones.
fn prompts(topology: &Topology) -> (Vec<Prompt>, Vec<Prompt>) {
    let positive = topology
        .cores
        .iter()
        .map(|c| Prompt::new(c.center[0], c.center[1], c.radius))
        .collect();
    let negative = topology
        .voids
        .iter()
        .map(|v| Prompt::new(v.center[0], v.center[1], v.radius))
        .collect();
    (positive, negative)
}

/// The segmenter's input: the mask, the prompts, the distances (unless the segmenter keeps the
/// mask: it has no use for them, and their check would scan every pixel) and the image.
fn scene<'a>(
    segmenter: &dyn Segmenter,
    obs: &'a Observation,
    edt: &'a Array2<f32>,
    (positive, negative): (&'a [Prompt], &'a [Prompt]),
) -> Scene<'a> {
    let mut scene = Scene::new(obs.mask.view()).with_prompts(positive, negative);
    if !segmenter.keeps_mask() {
        scene = scene.with_distance(edt.view());
    }
    if let Some(img) = &obs.image {
        scene = scene.with_image(img);
    }
    scene
}

/// Whether `segmentation` is `mask` as its only part.
fn is_the_mask(segmentation: &Segmentation, mask: &Array2<bool>) -> bool {
    segmentation.parts.len() == 1 && same_mask(&segmentation.parts[0].mask, mask)
}
