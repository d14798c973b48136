//! Stage S: the area splines of the control polygons at a kernel radius, `{G ≥ 1/2}` at the
//! pixel centres, and the Betti check's verdict on it.

use ndarray::Array2;
use neusoga_areaspline::{Composition, Grid, Kernel, Model, ModelField, Rings, LEVEL};
use neusoga_scalespace::{Connectivity, CurveSource, GeometryOptions};

use super::PartsGeometry;
use crate::check::Check;
use crate::observe::Observation;
use crate::{PipelineError, PipelineOptions};

/// A synthesis before the check: the model, its field (`None` when `{G ≥ 1/2}` came from the
/// convolution of traced contours, which does not need it: it is built for the chosen
/// synthesis only), `{G ≥ 1/2}` at the pixel centres, and the kernel.
#[derive(Debug, Clone)]
pub(crate) struct Rendered {
    /// The model.
    pub(crate) model: Model,
    /// Its field, when it was built.
    pub(crate) field: Option<ModelField>,
    /// `{G ≥ 1/2}` at the pixel centres.
    pub(crate) mask: Array2<bool>,
    /// The kernel.
    pub(crate) kernel: Kernel,
}

impl Rendered {
    /// The rendering with the verdict of `check` on its `{G ≥ 1/2}`.
    pub(crate) fn checked(self, check: &Check<'_>) -> Synthesis {
        let passes = check.passes(&self.mask);
        Synthesis {
            rendered: self,
            passes,
        }
    }
}

/// One synthesis of the radius search: a rendering and whether it passed the check.
#[derive(Debug, Clone)]
pub(crate) struct Synthesis {
    /// The rendering.
    pub(crate) rendered: Rendered,
    /// Whether its `{G ≥ 1/2}` passed the check ([`Check::passes`]).
    pub(crate) passes: bool,
}

/// Rings that are exactly the traced contours of `mask` (one part, every ring
/// [`CurveSource::Traced`], none dropped, traced with eight-connectivity if `eight`): their
/// `{G ≥ 1/2}` at the pixel centres is a convolution of the mask
/// ([`neusoga_areaspline::traced_level_mask`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TracedRegion<'a> {
    mask: &'a Array2<bool>,
    eight: bool,
}

impl<'a> TracedRegion<'a> {
    /// The region of `geometry` when it is one part of traced contours of `mask`, summed.
    pub(crate) fn of(
        geometry: &PartsGeometry,
        mask: &'a Array2<bool>,
        composition: Composition,
        options: &GeometryOptions,
    ) -> Option<TracedRegion<'a>> {
        match geometry {
            PartsGeometry::Separate(gs) if gs.len() == 1 && composition == Composition::Sum => {
                let g = &gs[0];
                (g.dropped.is_empty() && g.reports.iter().all(|r| r.source == CurveSource::Traced))
                    .then_some(TracedRegion {
                        mask,
                        eight: options.connectivity == Connectivity::Eight,
                    })
            }
            _ => None,
        }
    }
}

/// What a synthesis is made of: the control rings of every part, how they compose, the
/// observation (size and frame) and the grid of its pixel centres.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Synthesiser<'a> {
    /// The kernel degree.
    pub(crate) options: &'a PipelineOptions,
    /// The observation.
    pub(crate) obs: &'a Observation,
    /// Each part's control rings.
    pub(crate) part_rings: &'a [Rings],
    /// How the parts compose.
    pub(crate) composition: Composition,
    /// The pixel centres of the observation.
    pub(crate) grid: &'a Grid,
    /// The rings' region, when they are traced contours of the observation.
    pub(crate) traced: Option<TracedRegion<'a>>,
}

impl Synthesiser<'_> {
    /// The model with the kernel of radius `radius`, and its `{G ≥ 1/2}` at the pixel
    /// centres: G is evaluated only near the control polygons, or for traced contours by
    /// convolution of their mask (the closed form decides near-ties).
    pub(crate) fn render(&self, radius: f64) -> Result<Rendered, PipelineError> {
        let (rows, cols) = self.obs.mask.dim();
        let kernel = Kernel::from_radius(self.options.degree, radius)?;
        let model = build_model(
            self.part_rings,
            &kernel,
            self.composition,
            cols,
            rows,
            Some(&self.obs.frame),
        );
        let by_convolution = self
            .traced
            .and_then(|t| neusoga_areaspline::traced_level_mask(t.mask, t.eight, &kernel));
        let (field, mask) = match by_convolution {
            Some(m) => (None, m),
            None => {
                let field = model.field()?;
                let m = field.sample_mask(self.grid, LEVEL)?;
                (Some(field), m)
            }
        };
        Ok(Rendered {
            model,
            field,
            mask,
            kernel,
        })
    }

    /// [`Synthesiser::render`] at `radius`, checked.
    pub(crate) fn synthesise(
        &self,
        radius: f64,
        check: &Check<'_>,
    ) -> Result<Synthesis, PipelineError> {
        Ok(self.render(radius)?.checked(check))
    }
}

/// The symbolic model (pixel coordinates) of part rings with a kernel and a composition,
/// recording the observation's size and frame.
pub fn build_model(
    part_rings: &[Rings],
    kernel: &Kernel,
    composition: Composition,
    width: usize,
    height: usize,
    frame: Option<&crate::observe::Frame>,
) -> Model {
    let parts = part_rings
        .iter()
        .enumerate()
        .map(|(i, rings)| neusoga_areaspline::ModelPart {
            id: i as u64,
            rings: rings.clone(),
        })
        .collect();
    let mut m = Model::new(kernel.clone(), parts);
    m.composition = composition;
    m.image = Some(neusoga_areaspline::ImageSize { width, height });
    m.frame = frame.copied();
    m
}
