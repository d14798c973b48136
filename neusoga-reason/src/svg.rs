//! `analysis.svg`: the model with what the analysis found drawn over it.

use nalgebra::Point2;
use neusoga_areaspline::Model;
use std::fmt::Write;

use crate::Analysis;

/// Colours of the motifs, in turn.
const PALETTE: [&str; 8] = [
    "#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4", "#f032e6", "#9a6324",
];

/// The model's control polygons (grey; rings of a motif filled in its colour), its mirror axes
/// (dashed red lines through the centroid), the centre of rotation (a circle, with the order),
/// and the graph's `adjacent` and `mirror` edges between part centroids (thin blue and red
/// lines), on a canvas of the model's image size (or its rings' extent).
pub fn to_svg(analysis: &Analysis, model: &Model) -> String {
    let (w, h) = canvas(model);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let colour = |part: usize, ring: usize| {
        analysis.motifs.iter().enumerate().find_map(|(k, m)| {
            m.members
                .iter()
                .any(|x| x.part == part && x.ring == ring)
                .then_some(PALETTE[k % PALETTE.len()])
        })
    };
    for (i, p) in model.parts.iter().enumerate() {
        for (j, r) in p.rings.iter().enumerate() {
            let fill = colour(i, j).unwrap_or("none");
            let _ = writeln!(
                s,
                r##"<polygon points="{}" fill="{fill}" fill-opacity="0.45" stroke="#555" stroke-width="1"/>"##,
                points(r)
            );
        }
    }
    let c = analysis.invariants.centroid;
    let reach = (w.max(h)) as f64;
    for a in &analysis.symmetry.reflections {
        let t = a.angle_deg.to_radians();
        let (dx, dy) = (t.cos() * reach, t.sin() * reach);
        let _ = writeln!(
            s,
            r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#d00" stroke-width="1.5" stroke-dasharray="6 4"/>"##,
            a.point[0] - dx,
            a.point[1] - dy,
            a.point[0] + dx,
            a.point[1] + dy
        );
    }
    let centres = part_centres(model);
    for e in &analysis.graph.edges {
        let stroke = match e.relation {
            "adjacent" => "#36c",
            "mirror" => "#d00",
            _ => continue,
        };
        let (Some(a), Some(b)) = (centre_of(&centres, &e.a), centre_of(&centres, &e.b)) else {
            continue;
        };
        let _ = writeln!(
            s,
            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{stroke}" stroke-width="0.8"/>"#,
            a.x, a.y, b.x, b.y
        );
    }
    let rot = &analysis.symmetry.rotation;
    let label = match (rot.continuous, rot.order) {
        (true, _) => "∞".to_string(),
        (false, Some(n)) => n.to_string(),
        (false, None) => String::new(),
    };
    let _ = writeln!(
        s,
        r##"<circle cx="{:.2}" cy="{:.2}" r="4" fill="#d00"/><text x="{:.2}" y="{:.2}" font-size="14" font-family="sans-serif" fill="#d00">{label}</text>"##,
        c[0],
        c[1],
        c[0] + 6.0,
        c[1] - 6.0
    );
    s.push_str("</svg>\n");
    s
}

/// The image size, or the rings' extent from the origin.
fn canvas(model: &Model) -> (usize, usize) {
    if let Some(im) = model.image {
        return (im.width.max(1), im.height.max(1));
    }
    let (mut x, mut y) = (1.0f64, 1.0f64);
    for p in model.parts.iter().flat_map(|p| &p.rings).flatten() {
        x = x.max(p.x);
        y = y.max(p.y);
    }
    ((x.ceil() + 1.0) as usize, (y.ceil() + 1.0) as usize)
}

fn points(r: &[Point2<f64>]) -> String {
    let mut s = String::new();
    for p in r {
        let _ = write!(s, "{:.2},{:.2} ", p.x, p.y);
    }
    s.trim_end().to_string()
}

/// The mean vertex of each part's outer rings.
fn part_centres(model: &Model) -> Vec<Point2<f64>> {
    model
        .parts
        .iter()
        .map(|p| {
            let outer: Vec<&Point2<f64>> = p
                .rings
                .iter()
                .filter(|r| neusoga_areaspline::shoelace(r) > 0.0)
                .flatten()
                .collect();
            let n = outer.len().max(1) as f64;
            let (sx, sy) = outer
                .iter()
                .fold((0.0, 0.0), |(x, y), q| (x + q.x, y + q.y));
            Point2::new(sx / n, sy / n)
        })
        .collect()
}

/// The centre of the part a node id `p{i}` names.
fn centre_of(centres: &[Point2<f64>], id: &str) -> Option<Point2<f64>> {
    let i: usize = id.strip_prefix('p')?.parse().ok()?;
    centres.get(i).copied()
}
