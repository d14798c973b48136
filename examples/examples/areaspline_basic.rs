//! The area spline of a polygon with a hole: field raster, boundary curve, model.json and SVG.
//!
//! `cargo run -p neusoga-examples --example areaspline_basic -- [OUT_DIR]`

use nalgebra::Point2;
use neusoga_areaspline::{
    level_set, to_svg, AreaSpline, Field, Grid, Kernel, Model, ModelPart, SplineError,
};

fn main() -> Result<(), SplineError> {
    let out = std::env::args().nth(1).unwrap_or_else(|| ".".into());
    let outer: Vec<Point2<f64>> = (0..40)
        .map(|i| {
            let t = i as f64 / 40.0 * std::f64::consts::TAU;
            let r = 90.0 + 25.0 * (3.0 * t).sin();
            Point2::new(128.0 + r * t.cos(), 128.0 + r * t.sin())
        })
        .collect();
    // a hole: negative orientation
    let hole = vec![
        Point2::new(110.0, 110.0),
        Point2::new(110.0, 150.0),
        Point2::new(150.0, 150.0),
        Point2::new(150.0, 110.0),
    ];
    let kernel = Kernel::from_radius(3, 4.0)?;
    let rings = vec![outer, hole];
    let g = AreaSpline::new(rings.clone(), kernel.clone())?;
    let grid = Grid::pixel_centers(256, 256);
    let raster = g.sample(&grid)?;
    let curves = level_set(&g, &raster, &grid, 0.5)?;
    println!(
        "area {:.3} (∫G), centroid {:?}, {} boundary curves, G(128,128) = {:.6}",
        g.area(),
        g.centroid(),
        curves.len(),
        g.value(Point2::new(128.0, 128.0))
    );
    let model = Model::new(kernel, vec![ModelPart { id: 0, rings }]);
    let json_path = format!("{out}/areaspline_model.json");
    std::fs::write(&json_path, model.to_json()).map_err(|e| SplineError::Io {
        path: json_path.clone(),
        message: e.to_string(),
    })?;
    let svg_path = format!("{out}/areaspline.svg");
    std::fs::write(&svg_path, to_svg(g.rings(), &curves, 256.0, 256.0)).map_err(|e| {
        SplineError::Io {
            path: svg_path.clone(),
            message: e.to_string(),
        }
    })?;
    println!("wrote {json_path} and {svg_path}");
    Ok(())
}
