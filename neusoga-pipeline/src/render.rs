//! The eight stage panels of `stages.png`.
//!
//! Panels (left to right, top to bottom): observation, EDT, cores and voids, segmentation,
//! multi-scale contours (traced grey, coarse blue, fine green, hybrid red), control polygon,
//! field G (diverging colour map, white at 1/2), boundary F = 0 over the observation. Each panel
//! is the observation's size scaled down to at most [`MAX_PANEL`] px.

use nalgebra::Point2;

use crate::canvas::{colors, diverging, palette, viridis, Canvas, Rgb};
use crate::pipeline::{Abstraction, PartsGeometry};

/// Largest panel side in px.
pub const MAX_PANEL: usize = 512;
/// Gap between the panels and around them, px.
pub const GAP: usize = 4;

fn panel_size(rows: usize, cols: usize) -> (usize, usize, f64) {
    let side = rows.max(cols).max(1);
    let s = if side > MAX_PANEL {
        MAX_PANEL as f64 / side as f64
    } else {
        1.0
    };
    let w = ((cols as f64 * s).round() as usize).max(1);
    let h = ((rows as f64 * s).round() as usize).max(1);
    (w, h, s)
}

fn scaled(ring: &[Point2<f64>], s: f64) -> Vec<Point2<f64>> {
    ring.iter().map(|p| Point2::new(p.x * s, p.y * s)).collect()
}

fn mask_panel(a: &Abstraction, w: usize, h: usize, on: Rgb, off: Rgb) -> Canvas {
    Canvas::from_raster(&a.mask, w, h, |b| if b { on } else { off })
}

fn label(cv: &mut Canvas, text: &str) {
    let scale = if cv.width() >= 256 { 2 } else { 1 };
    let w = text.len() * 6 * scale + 4;
    for y in 0..(7 * scale + 4) {
        for x in 0..w {
            cv.blend(x, y, colors::BLACK, 0.6);
        }
    }
    cv.text(2, 2, text, colors::WHITE, scale);
}

/// Render the eight panels into one canvas (4 × 2 grid).
pub fn stages(a: &Abstraction) -> Canvas {
    let (rows, cols) = a.mask.dim();
    let (w, h, s) = panel_size(rows, cols);
    let lw = 1.5;
    let mut panels = Vec::with_capacity(8);

    // 1. Observation: the RGB image when there is one, else the mask.
    let mut p = match &a.image {
        Some(img) => Canvas::from_image(img, w, h),
        None => mask_panel(a, w, h, colors::WHITE, colors::BLACK),
    };
    label(&mut p, "1 observation");
    panels.push(p);

    // 2. EDT.
    let max_d = a.edt.iter().copied().fold(0.0f32, f32::max).max(1e-6);
    let mut p = Canvas::from_raster(&a.edt, w, h, |d| {
        if d > 0.0 {
            viridis((d / max_d) as f64)
        } else {
            colors::BLACK
        }
    });
    label(&mut p, "2 edt");
    panels.push(p);

    // 3. Cores and voids.
    let mut p = mask_panel(a, w, h, [200, 200, 200], colors::WHITE);
    for c in &a.topology.cores {
        let ctr = Point2::new(c.center[0] * s, c.center[1] * s);
        p.circle(ctr, (c.radius * s).max(1.0), colors::RED, 1.2);
        p.disc(ctr, 2.0, colors::RED, 1.0);
    }
    for v in &a.topology.voids {
        let ctr = Point2::new(v.center[0] * s, v.center[1] * s);
        p.circle(ctr, (v.radius * s).max(1.0), colors::BLUE, 1.2);
        p.disc(ctr, 2.0, colors::BLUE, 1.0);
    }
    label(&mut p, "3 cores and voids");
    panels.push(p);

    // 4. Segmentation.
    let labels = a.segmentation.labels(rows, cols);
    let mut p = Canvas::from_raster(&labels, w, h, |l| {
        if l == 0 {
            colors::WHITE
        } else {
            palette(l as usize - 1)
        }
    });
    label(&mut p, "4 segmentation");
    panels.push(p);

    // 5. Multi-scale contours.
    let mut p = mask_panel(a, w, h, [235, 235, 235], colors::WHITE);
    let draw_fusions = |gs: &[neusoga_scalespace::MaskGeometry], p: &mut Canvas| {
        for g in gs {
            for c in &g.contours {
                p.ring(&scaled(&c.points, s), colors::GREY, 1.0);
            }
            for f in &g.fusions {
                p.ring(&scaled(&f.coarse, s), colors::BLUE, 1.0);
                p.ring(&scaled(&f.fine, s), colors::GREEN, 1.0);
                p.ring(&scaled(&f.hybrid, s), colors::RED, 1.0);
            }
        }
    };
    match &a.geometry {
        PartsGeometry::Separate(gs) => draw_fusions(gs, &mut p),
        PartsGeometry::Partition(pg) => {
            for arc in &pg.network.arcs {
                let pts = scaled(&arc.points, s);
                if arc.closed {
                    p.ring(&pts, colors::GREY, 1.0);
                } else {
                    p.polyline(&pts, colors::GREY, 1.0);
                }
            }
            for (i, arc) in pg.arcs.iter().enumerate() {
                let pts = scaled(arc, s);
                let closed = pg.network.arcs.get(i).map(|a| a.closed).unwrap_or(false);
                if closed {
                    p.ring(&pts, colors::RED, 1.0);
                } else {
                    p.polyline(&pts, colors::RED, 1.0);
                }
            }
        }
    }
    label(&mut p, "5 multi-scale contours");
    panels.push(p);

    // 6. Control polygons.
    let mut p = mask_panel(a, w, h, [235, 235, 235], colors::WHITE);
    for (k, rings) in a.part_rings.iter().enumerate() {
        let col = if a.part_rings.len() == 1 {
            colors::DARK
        } else {
            palette(k)
        };
        for r in rings {
            let pts = scaled(r, s);
            p.ring(&pts, col, lw);
            for q in &pts {
                p.disc(*q, 2.0, colors::ORANGE, 1.0);
            }
        }
    }
    label(&mut p, "6 control polygon");
    panels.push(p);

    // 7. Field.
    let mut p = Canvas::from_raster(&a.field, w, h, diverging);
    label(&mut p, "7 field g");
    panels.push(p);

    // 8. Boundary.
    let mut p = mask_panel(a, w, h, [215, 215, 215], colors::WHITE);
    for r in &a.boundary {
        p.ring(&scaled(r, s), colors::RED, lw);
    }
    label(&mut p, "8 boundary f=0");
    panels.push(p);

    let mut out = Canvas::new(4 * w + 5 * GAP, 2 * h + 3 * GAP, [90, 90, 90]);
    for (i, p) in panels.iter().enumerate() {
        let (c, r) = (i % 4, i / 4);
        out.blit(p, GAP + c * (w + GAP), GAP + r * (h + GAP));
    }
    out
}
