//! A small SVG writer: control polygons and the boundary `F = 0`.

use crate::SplineError;
use nalgebra::Point2;
use std::fmt::Write as _;
use std::path::Path;

/// Styles of [`to_svg_with`]. Defaults: boundary filled light blue (`#cfe3ff`, non-zero rule,
/// so holes oriented opposite stay empty) and stroked dark blue 1.5 px; control polygons red
/// 0.75 px with vertex dots of radius 1.5 px; white background.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgStyle {
    /// Fill of the region inside the boundary (`"none"` for no fill).
    pub boundary_fill: String,
    /// Stroke colour of the boundary.
    pub boundary_stroke: String,
    /// Stroke width of the boundary.
    pub boundary_width: f64,
    /// Stroke colour of the control polygons.
    pub control_stroke: String,
    /// Stroke width of the control polygons.
    pub control_width: f64,
    /// Radius of the control-point dots (0: none).
    pub vertex_radius: f64,
    /// Background colour (`None`: transparent).
    pub background: Option<String>,
}

impl Default for SvgStyle {
    fn default() -> Self {
        SvgStyle {
            boundary_fill: "#cfe3ff".into(),
            boundary_stroke: "#1f4e9c".into(),
            boundary_width: 1.5,
            control_stroke: "#d62728".into(),
            control_width: 0.75,
            vertex_radius: 1.5,
            background: Some("white".into()),
        }
    }
}

fn path_data(rings: &[Vec<Point2<f64>>]) -> String {
    let mut d = String::new();
    for r in rings {
        for (i, p) in r.iter().enumerate() {
            let _ = write!(
                d,
                "{}{:.3},{:.3} ",
                if i == 0 { "M" } else { "L" },
                p.x,
                p.y
            );
        }
        if !r.is_empty() {
            d.push_str("Z ");
        }
    }
    d.trim_end().to_string()
}

/// An SVG document of size `width × height` (user units = ring units, y down as in pixel
/// coordinates) showing the boundary curves and the control polygons, default style.
pub fn to_svg(
    control: &[Vec<Point2<f64>>],
    boundary: &[Vec<Point2<f64>>],
    width: f64,
    height: f64,
) -> String {
    to_svg_with(control, boundary, width, height, &SvgStyle::default())
}

/// [`to_svg`] with a style.
pub fn to_svg_with(
    control: &[Vec<Point2<f64>>],
    boundary: &[Vec<Point2<f64>>],
    width: f64,
    height: f64,
    style: &SvgStyle,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    if let Some(bg) = &style.background {
        let _ = writeln!(s, r#"  <rect width="100%" height="100%" fill="{bg}"/>"#);
    }
    if !boundary.is_empty() {
        let _ = writeln!(
            s,
            r#"  <path id="boundary" d="{}" fill="{}" fill-rule="nonzero" stroke="{}" stroke-width="{}"/>"#,
            path_data(boundary),
            style.boundary_fill,
            style.boundary_stroke,
            style.boundary_width
        );
    }
    if !control.is_empty() {
        let _ = writeln!(
            s,
            r#"  <path id="control" d="{}" fill="none" stroke="{}" stroke-width="{}"/>"#,
            path_data(control),
            style.control_stroke,
            style.control_width
        );
        if style.vertex_radius > 0.0 {
            let _ = writeln!(
                s,
                r#"  <g id="control-points" fill="{}">"#,
                style.control_stroke
            );
            for p in control.iter().flatten() {
                let _ = writeln!(
                    s,
                    r#"    <circle cx="{:.3}" cy="{:.3}" r="{}"/>"#,
                    p.x, p.y, style.vertex_radius
                );
            }
            s.push_str("  </g>\n");
        }
    }
    s.push_str("</svg>\n");
    s
}

/// Writes [`to_svg_with`] to `path`.
pub fn write_svg(
    path: &Path,
    control: &[Vec<Point2<f64>>],
    boundary: &[Vec<Point2<f64>>],
    width: f64,
    height: f64,
    style: &SvgStyle,
) -> Result<(), SplineError> {
    std::fs::write(path, to_svg_with(control, boundary, width, height, style)).map_err(|e| {
        SplineError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    })
}
