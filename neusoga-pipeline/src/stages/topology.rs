//! Stages E and T: the observation's EDT, and its topology (components, holes, cores, voids).

use std::time::Instant;

use ndarray::Array2;
use neusoga_edt::EdtOptions;
use neusoga_topo::{RunLabels, Topology, TopologyExtractor};

use super::ms;
use crate::pipeline::Timings;
use crate::PipelineError;

/// Stages E and T on `mask`, timed into `timings` (`edt`, `topology`).
///
/// A mask without background (the object fills the canvas) gets its distances to the outside
/// of the image ([`neusoga_edt::object_distance_transform`]), whose border is then the
/// object's boundary, as stage G closes shapes at the border. When the extractor can take a
/// labelling computed beforehand ([`TopologyExtractor::labelling_connectivity`]), this thread
/// labels the mask's runs while a rayon task computes the EDT; the labelling counts as
/// topology.
pub(crate) fn edt_and_topology(
    extractor: &(dyn TopologyExtractor + Send),
    mask: &Array2<bool>,
    timings: &mut Timings,
) -> Result<(Array2<f32>, Topology), PipelineError> {
    let transform = || neusoga_edt::object_distance_transform(mask.view(), &EdtOptions::DEFAULT);
    let t = Instant::now();
    let mut edt_ms = 0.0;
    let mut edt = None;
    let labels = rayon::in_place_scope(|s| {
        let (edt, edt_ms) = (&mut edt, &mut edt_ms);
        s.spawn(move |_| {
            *edt = Some(transform());
            *edt_ms = ms(t);
        });
        let conn = extractor.labelling_connectivity()?;
        let t_l = Instant::now();
        Some((RunLabels::new(mask.view(), conn), ms(t_l)))
    });
    let edt = match edt {
        Some(e) => e?,
        None => transform()?,
    };
    timings.edt = edt_ms;

    let t = Instant::now();
    let topology = match &labels {
        Some((l, _)) => extractor.extract_labelled(mask.view(), edt.view(), l)?,
        None => extractor.extract(mask.view(), edt.view())?,
    };
    timings.topology = ms(t) + labels.as_ref().map_or(0.0, |l| l.1);
    Ok((edt, topology))
}
