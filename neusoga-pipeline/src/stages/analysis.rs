//! The reasoning after stage S: the model's exact invariants, symmetries, motifs and graph
//! ([`neusoga_reason`]), for `analysis.json`.

use std::time::Instant;

use ndarray::Array2;
use neusoga_areaspline::{Model, Rings};
use neusoga_reason::{analyze_sampled, Analysis, AnalysisOptions};

use super::{boundary_curve, compose_raster, ms};
use crate::PipelineError;

/// The analysis of a model with an image size as the pipeline sees it: `G` at the pixel
/// centres and `F = 0` traced as for the metrics ([`boundary_curve`]); without an image
/// size, [`neusoga_reason::analyze`]'s own raster over the support. `neusoga analyze` on a
/// `model.json` of `neusoga run` therefore gives the run's `analysis.json`.
pub fn analyze_model(model: &Model) -> Result<Analysis, PipelineError> {
    let Some(grid) = model.pixel_grid() else {
        return Ok(neusoga_reason::analyze(model, &AnalysisOptions::DEFAULT)?);
    };
    let field = compose_raster(model, &grid)?;
    let boundary = boundary_curve(model, grid.rows, grid.cols)?;
    Ok(analyze_sampled(
        model,
        &field,
        &grid,
        &boundary,
        &AnalysisOptions::DEFAULT,
    )?)
}

/// With `on`, the analysis of the run's model from its field raster and boundary when both
/// were computed ([`analyze_model`] otherwise), and its time in ms.
pub(crate) fn analysis(
    on: bool,
    model: &Model,
    field: &Array2<f64>,
    boundary: &Rings,
) -> Result<(Option<Analysis>, f64), PipelineError> {
    if !on {
        return Ok((None, 0.0));
    }
    let t = Instant::now();
    let analysis = match model.pixel_grid() {
        Some(grid) if field.dim() == (grid.rows, grid.cols) && !boundary.is_empty() => {
            analyze_sampled(model, field, &grid, boundary, &AnalysisOptions::DEFAULT)?
        }
        _ => analyze_model(model)?,
    };
    Ok((Some(analysis), ms(t)))
}
