//! Which stages may run together. Every stage uses rayon inside; in addition, two overlaps
//! make a run with a segmenter that keeps the mask ([`Segmenter::keeps_mask`]: the identity)
//! faster on two cores:
//!
//! * [`front`]: stage G of the mask does not depend on the topology, so it runs as a rayon
//!   task beside stages E and T, followed on that core by the first rendering of the Betti
//!   check (at R₀ if stages E and T are done by then, else at the radius the cores most likely
//!   give, when the mask is thick enough for that: [`thick`]);
//! * [`perceive`]: the check of that first synthesis (or the synthesis at R₀ itself) runs as
//!   a rayon task while the running thread segments.
//!
//! Both results are used only if the segmentation is indeed the mask as its only part
//! (checked, so a segmenter that claims it wrongly still gets its own parts), and a rendering
//! at another radius than R₀ is discarded. The stages themselves ([`crate::stages`]) know
//! nothing of this.

use std::sync::OnceLock;
use std::time::Instant;

use ndarray::Array2;
use neusoga_areaspline::{Composition, Grid};
use neusoga_percept::{Partitioner, Segmenter};
use neusoga_scalespace::{Contour, GeomError, GeometryOptions, MaskGeometry};
use neusoga_topo::{Topology, TopologyExtractor};

use crate::check::Check;
use crate::observe::Observation;
use crate::pipeline::Timings;
use crate::stages::geometry::Geometry;
use crate::stages::perception::{self, Perception};
use crate::stages::radius;
use crate::stages::synthesis::{Rendered, Synthesis, Synthesiser};
use crate::stages::{ms, topology};
use crate::{Overlap, PipelineError, PipelineOptions};

/// Stage G of the mask, computed beside stages E and T, and the rendering done right after it.
#[derive(Debug)]
pub(crate) struct EarlyGeometry {
    /// Stage G of the mask (its error is reported only if the geometry is used).
    pub(crate) geometry: Result<MaskGeometry, GeomError>,
    /// Its time, ms.
    pub(crate) ms: f64,
    /// The first rendering, when one was made.
    pub(crate) render: Option<EarlyRender>,
}

/// A rendering of the early geometry at `radius`, before its check.
#[derive(Debug)]
pub(crate) struct EarlyRender {
    /// The radius, px.
    pub(crate) radius: f64,
    /// The rendering.
    pub(crate) rendered: Result<Rendered, PipelineError>,
    /// Its time, ms.
    pub(crate) ms: f64,
}

/// What the early geometry needs: the options, stage G's options, the grid of pixel centres,
/// the radius to render at when R₀ is not known yet (`guess`), and the error budget's radius
/// and corner rounding (for R₀ once the topology is known).
#[derive(Debug, Clone, Copy)]
pub(crate) struct EarlyInputs<'a> {
    /// The pipeline's options.
    pub(crate) options: &'a PipelineOptions,
    /// Stage G's options.
    pub(crate) geometry: &'a GeometryOptions,
    /// The pixel centres.
    pub(crate) grid: &'a Grid,
    /// The radius the cores most likely give.
    pub(crate) guess: f64,
    /// The error budget's radius and corner rounding ([`radius::first_radius`]).
    pub(crate) budget: (f64, f64),
}

/// Stages E and T on this thread; with `early`, stage G of the mask and its first rendering
/// as a rayon task beside them.
pub(crate) fn front(
    extractor: &(dyn TopologyExtractor + Send),
    obs: &Observation,
    early: Option<EarlyInputs<'_>>,
    timings: &mut Timings,
) -> Result<(Array2<f32>, Topology, Option<EarlyGeometry>), PipelineError> {
    // R₀ itself, once stages E and T are done
    let known = OnceLock::new();
    let mut out = None;
    let front = rayon::in_place_scope(|s| {
        if let Some(inputs) = early {
            let (out, known) = (&mut out, &known);
            s.spawn(move |_| *out = Some(early_geometry(obs, inputs, known)));
        }
        let front = topology::edt_and_topology(extractor, &obs.mask, timings);
        if let (Ok((_, topology)), Some(inputs)) = (&front, early) {
            // (ignored when already set: it is set only here)
            let _ = known.set(radius::first_radius(inputs.options, inputs.budget, topology).0);
        }
        front
    })?;
    Ok((front.0, front.1, out))
}

/// Stage G of the mask, then its rendering at R₀ when `known` holds it by then, else at the
/// guess when the mask is thick enough.
fn early_geometry(
    obs: &Observation,
    inputs: EarlyInputs<'_>,
    known: &OnceLock<f64>,
) -> EarlyGeometry {
    let t = Instant::now();
    let geometry = neusoga_scalespace::abstract_mask(obs.mask.view(), inputs.geometry);
    let ms_g = ms(t);
    let render = geometry.as_ref().ok().and_then(|g| {
        let t = Instant::now();
        let radius = match known.get() {
            Some(&r0) => r0,
            None => thick(&g.contours, inputs.guess).then_some(inputs.guess)?,
        };
        let synthesiser = Synthesiser {
            options: inputs.options,
            obs,
            part_rings: std::slice::from_ref(&g.rings),
            composition: Composition::Sum,
            grid: inputs.grid,
            traced: None,
        };
        let rendered = synthesiser.render(radius);
        Some(EarlyRender {
            radius,
            rendered,
            ms: ms(t),
        })
    });
    EarlyGeometry {
        geometry,
        ms: ms_g,
        render,
    }
}

/// The first synthesis of the early geometry: its rendering checked, when it was made at
/// `radius`, else the synthesis at `radius`. Its time, ms, with the rendering's.
pub(crate) type FirstSynthesis = (Result<Synthesis, PipelineError>, f64);

/// Stage P on this thread and, with `early` (the mask's geometry, and its rendering), the
/// first synthesis at `radius` as a rayon task beside it.
pub(crate) fn perceive(
    segmenter: &mut dyn Segmenter,
    (overlap, partitioner): (Overlap, &Partitioner),
    obs: &Observation,
    (edt, topology): (&Array2<f32>, &Topology),
    options: &PipelineOptions,
    early: Option<(&Geometry, Option<EarlyRender>)>,
    radius: f64,
    grid: &Grid,
) -> (Result<Perception, PipelineError>, Option<FirstSynthesis>) {
    let mut first = None;
    let perception = rayon::in_place_scope(|s| {
        if let Some((geometry, rendered)) = early {
            let first = &mut first;
            let observed = (topology.betti, topology.connectivity);
            // the rendering done beside stages E and T, if at this radius
            let rendered = rendered.filter(|e| e.radius == radius);
            s.spawn(move |_| {
                let t = Instant::now();
                let check = Check::new(options, obs, observed, &geometry.parts);
                let synthesiser = Synthesiser {
                    options,
                    obs,
                    part_rings: &geometry.rings,
                    composition: Composition::Sum,
                    grid,
                    traced: None,
                };
                let (r, before) = match rendered {
                    Some(e) => (e.rendered.map(|x| x.checked(&check)), e.ms),
                    None => (synthesiser.synthesise(radius, &check), 0.0),
                };
                *first = Some((r, before + ms(t)));
            });
        }
        perception::perceive(segmenter, (overlap, partitioner), obs, edt, topology)
    });
    (perception, first)
}

/// Stage G: the mask's geometry computed beside stages E and T, with the first synthesis
/// computed beside stage P, when the segmentation is the mask as one part (its stage G error,
/// if it had one, is then the run's); otherwise the parts' geometry, now. Timed into
/// `timings.geometry`; returns the geometry, the first synthesis, and its time, ms.
pub(crate) fn geometry(
    (early, early_error, first): (
        Option<(Geometry, f64)>,
        Option<GeomError>,
        Option<FirstSynthesis>,
    ),
    perception: &Perception,
    (options, overlap): (&GeometryOptions, Overlap),
    size: (usize, usize),
    timings: &mut Timings,
) -> Result<(Geometry, Option<Synthesis>, f64), PipelineError> {
    let t = Instant::now();
    match (perception.is_mask, early, early_error) {
        (true, _, Some(e)) => Err(e.into()),
        (true, Some((g, ms_g)), None) => {
            timings.geometry = ms_g;
            match first {
                Some((r, ms_s)) => Ok((g, Some(r?), ms_s)),
                None => Ok((g, None, 0.0)),
            }
        }
        _ => {
            let g = crate::stages::geometry::abstract_parts(
                &perception.segmentation,
                options,
                overlap,
                size,
            )?;
            timings.geometry = ms(t);
            Ok((g, None, 0.0))
        }
    }
}

/// Whether every component that `contours` bound (an outer ring less the holes directly in
/// it) has an area of at least `r` times its perimeter, holes included: a strip of
/// half-width `r` has about that ratio, and a disc of radius `2r`. A mask this thick has,
/// most likely, no structural core of a radius below `r` (a thinner part or component brings
/// the ratio of its component down), so that the first radius of the Betti check is the
/// error budget's.
fn thick(contours: &[Contour], r: f64) -> bool {
    let mut area = vec![0.0f64; contours.len()];
    let mut perimeter = vec![0.0f64; contours.len()];
    for (i, c) in contours.iter().enumerate() {
        let k = if c.is_hole {
            match c.parent {
                Some(k) if k < contours.len() => k,
                _ => continue,
            }
        } else {
            i
        };
        // (holes have negative areas)
        area[k] += c.signed_area;
        perimeter[k] += c.length();
    }
    contours
        .iter()
        .zip(area.iter().zip(&perimeter))
        .all(|(c, (&a, &p))| c.is_hole || a >= r * p)
}

#[cfg(test)]
mod tests {
    use super::thick;
    use ndarray::Array2;
    use neusoga_scalespace::{trace, TraceOptions};

    fn contours(mask: &Array2<bool>) -> Vec<neusoga_scalespace::Contour> {
        trace(mask.view(), &TraceOptions::default())
    }

    /// The area-to-perimeter test of the early rendering: a 40 px square (ratio ≈ 10) is thick
    /// at 2.17 px, a 3 px wide strip (≈ 1.4) is not, nor the square with a hole that leaves a
    /// 3 px frame, nor the square beside a small second component (each component counts).
    #[test]
    fn thick_asks_every_component() {
        let r = 2.17;
        let square = Array2::from_shape_fn((60, 60), |(y, x)| {
            (10..50).contains(&y) && (10..50).contains(&x)
        });
        assert!(thick(&contours(&square), r));
        let strip = Array2::from_shape_fn((60, 60), |(y, x)| {
            (10..50).contains(&y) && (10..13).contains(&x)
        });
        assert!(!thick(&contours(&strip), r));
        let frame = Array2::from_shape_fn((60, 60), |(y, x)| {
            square[[y, x]] && !((13..47).contains(&y) && (13..47).contains(&x))
        });
        assert!(!thick(&contours(&frame), r));
        // the square's frame is thick again once the hole is small
        let holed = Array2::from_shape_fn((60, 60), |(y, x)| {
            square[[y, x]] && !((28..32).contains(&y) && (28..32).contains(&x))
        });
        assert!(thick(&contours(&holed), r));
        let mut two = square.clone();
        for y in 53..56 {
            for x in 53..56 {
                two[[y, x]] = true;
            }
        }
        assert!(!thick(&contours(&two), r));
    }
}
