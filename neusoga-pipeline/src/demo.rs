//! Built-in demo observations, generated in code (no input files, no model weights).
//!
//! * [`chair_mesh`]: a chair-like triangle mesh made of boxes (seat, four legs, a backrest with
//!   two slats), z up, in arbitrary units;
//! * [`lamp_mesh`]: a lamp-like solid of revolution (base, stem, conical shade), z up;
//! * [`bicycle_mask`]: a bicycle-like binary mask drawn directly at any resolution: two spoked
//!   wheels and a frame, with many voids.
//!
//! The meshes are turned into observations through the observation layer's mesh projection (see
//! [`demo_observations`]).

use ndarray::Array2;

use crate::observe::{project_mesh, Frame, Observation, ObserveError, ObserveOptions, View};

/// A triangle mesh: vertices and triangles (indices into `vertices`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DemoMesh {
    /// Vertex positions `(x, y, z)`.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[usize; 3]>,
}

impl DemoMesh {
    /// The observation layer's mesh type.
    pub fn to_mesh(&self) -> crate::observe::Mesh {
        crate::observe::Mesh {
            vertices: self
                .vertices
                .iter()
                .map(|v| nalgebra::Point3::new(v[0], v[1], v[2]))
                .collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// Append an axis-aligned box `[min, max]` (12 triangles).
    pub fn add_box(&mut self, min: [f64; 3], max: [f64; 3]) {
        let b = self.vertices.len();
        for k in 0..8 {
            self.vertices.push([
                if k & 1 == 0 { min[0] } else { max[0] },
                if k & 2 == 0 { min[1] } else { max[1] },
                if k & 4 == 0 { min[2] } else { max[2] },
            ]);
        }
        const FACES: [[usize; 4]; 6] = [
            [0, 1, 3, 2],
            [4, 6, 7, 5],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 5, 7, 3],
        ];
        for f in FACES {
            self.triangles.push([b + f[0], b + f[1], b + f[2]]);
            self.triangles.push([b + f[0], b + f[2], b + f[3]]);
        }
    }

    /// Append the surface of revolution about the z axis of the profile `(radius, z)` polyline,
    /// with `segments` steps around the axis; ends with radius 0 close naturally.
    pub fn add_revolution(&mut self, profile: &[(f64, f64)], segments: usize) {
        let segments = segments.max(3);
        let b = self.vertices.len();
        for &(r, z) in profile {
            for s in 0..segments {
                let a = std::f64::consts::TAU * s as f64 / segments as f64;
                self.vertices.push([r * a.cos(), r * a.sin(), z]);
            }
        }
        for i in 0..profile.len().saturating_sub(1) {
            for s in 0..segments {
                let s2 = (s + 1) % segments;
                let p = b + i * segments;
                let q = b + (i + 1) * segments;
                self.triangles.push([p + s, p + s2, q + s2]);
                self.triangles.push([p + s, q + s2, q + s]);
            }
        }
    }
}

/// A chair-like mesh of boxes, z up: seat 1 × 1 at height 1, four legs, a backrest frame with
/// two vertical slats (so a front view has voids between the legs and in the back).
pub fn chair_mesh() -> DemoMesh {
    let mut m = DemoMesh::default();
    let t = 0.1; // leg thickness
                 // Seat.
    m.add_box([0.0, 0.0, 0.9], [1.0, 1.0, 1.0]);
    // Legs.
    for (x, y) in [
        (0.0, 0.0),
        (1.0 - t, 0.0),
        (0.0, 1.0 - t),
        (1.0 - t, 1.0 - t),
    ] {
        m.add_box([x, y, 0.0], [x + t, y + t, 0.9]);
    }
    // A stretcher between the front legs, low.
    m.add_box([0.0, 0.0, 0.25], [1.0, t, 0.33]);
    // Backrest: two posts, a top rail and two slats.
    let y0 = 1.0 - t;
    m.add_box([0.0, y0, 1.0], [t, 1.0, 2.0]);
    m.add_box([1.0 - t, y0, 1.0], [1.0, 1.0, 2.0]);
    m.add_box([0.0, y0, 1.85], [1.0, 1.0, 2.0]);
    m.add_box([0.3, y0, 1.0], [0.38, 1.0, 1.85]);
    m.add_box([0.62, y0, 1.0], [0.7, 1.0, 1.85]);
    m
}

/// A lamp-like solid of revolution about z: a flat base, a thin stem and a conical shade.
pub fn lamp_mesh() -> DemoMesh {
    let mut m = DemoMesh::default();
    let profile = [
        (0.0, 0.0),
        (0.6, 0.0),
        (0.6, 0.08),
        (0.12, 0.14),
        (0.05, 0.2),
        (0.05, 1.4),
        (0.25, 1.4),
        (0.7, 2.0),
        (0.25, 2.05),
        (0.0, 2.05),
    ];
    m.add_revolution(&profile, 48);
    m
}

fn dist_to_segment(px: f64, py: f64, a: (f64, f64), b: (f64, f64)) -> f64 {
    let (ex, ey) = (b.0 - a.0, b.1 - a.1);
    let ee = ex * ex + ey * ey;
    let t = if ee > 0.0 {
        (((px - a.0) * ex + (py - a.1) * ey) / ee).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (px - a.0 - t * ex, py - a.1 - t * ey);
    (dx * dx + dy * dy).sqrt()
}

/// A bicycle-like mask of `size × size` pixels (`size ≥ 32`): two wheels (tyre annulus, hub and
/// five spokes each), a diamond frame, a saddle and handlebars. The wheel sectors and the frame
/// triangles are voids (holes); everything is one 8-connected component.
pub fn bicycle_mask(size: usize) -> Array2<bool> {
    let size = size.max(32);
    let s = size as f64 / 512.0;
    let wheel_r = 105.0 * s;
    let tyre = 12.0 * s;
    let half = 5.0 * s; // half-width of the frame tubes and spokes
    let spoke = 3.5 * s;
    let rear = (130.0 * s, 330.0 * s);
    let front = (382.0 * s, 330.0 * s);
    let crank = (245.0 * s, 330.0 * s);
    let seat = (215.0 * s, 190.0 * s);
    let head = (352.0 * s, 200.0 * s);
    let tubes = [
        (rear, crank),
        (rear, seat),
        (seat, crank),
        (seat, head),
        (crank, head),
        (head, front),
        (seat, (205.0 * s, 160.0 * s)),
        (head, (345.0 * s, 160.0 * s)),
        ((180.0 * s, 158.0 * s), (235.0 * s, 158.0 * s)),
        ((330.0 * s, 160.0 * s), (375.0 * s, 150.0 * s)),
    ];
    let spoke_angles: Vec<f64> = (0..5)
        .map(|k| std::f64::consts::TAU * k as f64 / 5.0 + 0.3)
        .collect();
    let mask = Array2::from_shape_fn((size, size), |(r, c)| {
        let (x, y) = (c as f64 + 0.5, r as f64 + 0.5);
        for centre in [rear, front] {
            let d = ((x - centre.0).powi(2) + (y - centre.1).powi(2)).sqrt();
            if (d - wheel_r).abs() <= tyre * 0.5 || d <= 9.0 * s {
                return true;
            }
            if d < wheel_r {
                for &a in &spoke_angles {
                    let end = (centre.0 + wheel_r * a.cos(), centre.1 + wheel_r * a.sin());
                    if dist_to_segment(x, y, centre, end) <= spoke {
                        return true;
                    }
                }
            }
        }
        tubes
            .iter()
            .any(|&(a, b)| dist_to_segment(x, y, a, b) <= half)
    });
    // Where tubes and spokes meet at shallow angles the drawing leaves slivers of background a
    // few pixels large; fill them so that the voids are the wheel sectors and frame triangles.
    fill_small_holes(mask, (30.0 * s * s).max(4.0) as usize)
}

/// Fill the holes (4-connected background components not touching the border) of fewer than
/// `max_area` pixels.
pub fn fill_small_holes(mut mask: Array2<bool>, max_area: usize) -> Array2<bool> {
    let (rows, cols) = mask.dim();
    let mut seen = Array2::from_elem((rows, cols), false);
    let mut stack = Vec::new();
    for r0 in 0..rows {
        for c0 in 0..cols {
            if mask[[r0, c0]] || seen[[r0, c0]] {
                continue;
            }
            let mut comp = Vec::new();
            let mut border = false;
            seen[[r0, c0]] = true;
            stack.push((r0, c0));
            while let Some((r, c)) = stack.pop() {
                comp.push((r, c));
                if r == 0 || c == 0 || r + 1 == rows || c + 1 == cols {
                    border = true;
                }
                let nb = [
                    (r.wrapping_sub(1), c),
                    (r + 1, c),
                    (r, c.wrapping_sub(1)),
                    (r, c + 1),
                ];
                for (rr, cc) in nb {
                    if rr < rows && cc < cols && !mask[[rr, cc]] && !seen[[rr, cc]] {
                        seen[[rr, cc]] = true;
                        stack.push((rr, cc));
                    }
                }
            }
            if !border && comp.len() < max_area {
                for (r, c) in comp {
                    mask[[r, c]] = true;
                }
            }
        }
    }
    mask
}

/// The demo observations at `resolution`² px: the chair from the front (view xz) and from the
/// side (yz), the lamp from the front (xz), and the bicycle mask. Sources are `demo-chair`,
/// `demo-lamp` and `demo-bicycle`, with the view appended for the meshes.
pub fn demo_observations(resolution: usize) -> Result<Vec<Observation>, ObserveError> {
    let opts = ObserveOptions {
        resolution,
        ..ObserveOptions::default()
    };
    let chair = chair_mesh().to_mesh();
    let lamp = lamp_mesh().to_mesh();
    let mut out = Vec::new();
    for (mesh, name, view) in [
        (&chair, "demo-chair", View::Xz),
        (&chair, "demo-chair", View::Yz),
        (&lamp, "demo-lamp", View::Xz),
    ] {
        let mut o = project_mesh(mesh, &view, &opts, name)?;
        o.source = format!("{name}-{}", view.name());
        out.push(o);
    }
    out.push(Observation {
        mask: bicycle_mask(resolution),
        image: None,
        frame: Frame::identity(),
        source: "demo-bicycle".into(),
        view: "image".into(),
        input_points: 0,
        warnings: Vec::new(),
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_are_well_formed() {
        for m in [chair_mesh(), lamp_mesh()] {
            assert!(!m.triangles.is_empty());
            for t in &m.triangles {
                assert!(t.iter().all(|&i| i < m.vertices.len()));
            }
        }
        let b = bicycle_mask(128);
        let n = b.iter().filter(|&&v| v).count();
        assert!(n > 500 && n < 128 * 128 / 2, "{n}");
    }
}
