//! Pixel → world frames and orthographic views.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::error::ObserveError;

pub use neusoga_areaspline::Frame;

/// An orthographic view of 3-D data.
///
/// Each view has a right-handed orthonormal basis `(u, v, w)` with `u × v = w`: `u` points to
/// the right of the image, `v` up (so image rows run along `−v`), and `w` towards the viewer
/// (the data is seen looking along `−w`).
///
/// | view | `u` | `v` | `w` |
/// |---|---|---|---|
/// | `Xy` | +x | +y | +z |
/// | `Xz` | +x | +z | −y |
/// | `Yz` | +y | +z | +x |
/// | `Direction(d)` | `v × w` | reference up made orthogonal to `w` | `d / |d|` |
///
/// For a direction, the reference up is +z, or +y when `d` is within 0.1° of the z axis. This
/// basis is continuous in `d` away from the z axis and agrees with the principal views:
/// `Direction([0,0,1])` = `Xy`, `Direction([1,0,0])` = `Yz`, `Direction([0,-1,0])` = `Xz`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum View {
    /// Onto the x-y plane (looking along −z). For ModelNet40 point clouds (y up) this is the
    /// front view.
    Xy,
    /// Onto the x-z plane (looking along +y). For ModelNet40 meshes (z up) this is the front
    /// view.
    Xz,
    /// Onto the y-z plane (looking along −x).
    Yz,
    /// Looking along `−d` (the viewer sits at `+d`); `d` need not be normalised.
    Direction([f64; 3]),
}

impl View {
    /// The three principal views, `all` on the command line.
    pub const PRINCIPAL: [View; 3] = [View::Xy, View::Xz, View::Yz];

    /// Parses a view list: `xy`, `xz`, `yz` (also `yx`, `zx`, `zy`), `all` (the three principal
    /// views), a direction `dx,dy,dz` such as `1,1,1` (also written as its name, `d1,1,1`), or
    /// several of these separated by `;` (e.g. `xy;1,1,1`).
    ///
    /// ```
    /// use neusoga_pipeline::observe::View;
    /// assert_eq!(View::parse("all").unwrap().len(), 3);
    /// assert_eq!(View::parse("1,1,1").unwrap(), vec![View::Direction([1.0, 1.0, 1.0])]);
    /// assert_eq!(View::parse("d1,1,1").unwrap(), View::parse("1,1,1").unwrap());
    /// assert!(View::parse("0,0,0").is_err());
    /// ```
    pub fn parse(s: &str) -> Result<Vec<View>, ObserveError> {
        let mut out = Vec::new();
        for part in s.split(';') {
            let p = part.trim().to_ascii_lowercase();
            match p.as_str() {
                "all" => out.extend_from_slice(&View::PRINCIPAL),
                "xy" | "yx" => out.push(View::Xy),
                "xz" | "zx" => out.push(View::Xz),
                "yz" | "zy" => out.push(View::Yz),
                _ => {
                    // a direction, also as its name `d1,1,1` ([`View::name`])
                    let numeric =
                        |r: &&str| r.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c));
                    let p = p.strip_prefix('d').filter(numeric).unwrap_or(&p);
                    let comps: Vec<&str> = p.split(',').map(str::trim).collect();
                    let nums: Option<Vec<f64>> =
                        comps.iter().map(|c| c.parse::<f64>().ok()).collect();
                    match nums {
                        Some(n) if n.len() == 3 => {
                            let v = View::Direction([n[0], n[1], n[2]]);
                            v.basis()?;
                            out.push(v);
                        }
                        _ => {
                            return Err(ObserveError::InvalidOption {
                                option: "view".into(),
                                message: format!(
                                "expected xy, xz, yz, all or a direction such as 1,1,1, found {}",
                                super::error::quote(part.trim())
                            ),
                            })
                        }
                    }
                }
            }
        }
        Ok(out)
    }

    /// The view's orthonormal basis `(u, v, w)` (see the type's documentation); an error for a
    /// zero or non-finite direction.
    pub fn basis(&self) -> Result<[Vector3<f64>; 3], ObserveError> {
        let x = Vector3::x();
        let y = Vector3::y();
        let z = Vector3::z();
        Ok(match *self {
            View::Xy => [x, y, z],
            View::Xz => [x, z, -y],
            View::Yz => [y, z, x],
            View::Direction(d) => {
                let d = Vector3::new(d[0], d[1], d[2]);
                let n = d.norm();
                if !(n.is_finite() && n > 0.0) {
                    return Err(ObserveError::InvalidOption {
                        option: "view".into(),
                        message: format!(
                            "direction ({}, {}, {}) must be finite and non-zero",
                            d.x, d.y, d.z
                        ),
                    });
                }
                let w = d / n;
                let reference = if w.z.abs() > (0.1f64.to_radians()).cos() {
                    y
                } else {
                    z
                };
                let v = (reference - w * reference.dot(&w)).normalize();
                let u = v.cross(&w);
                [u, v, w]
            }
        })
    }

    /// A short name for file names and reports: `xy`, `xz`, `yz` or `d1,1,1`.
    pub fn name(&self) -> String {
        match self {
            View::Xy => "xy".into(),
            View::Xz => "xz".into(),
            View::Yz => "yz".into(),
            View::Direction(d) => format!("d{},{},{}", d[0], d[1], d[2]),
        }
    }
}

impl std::fmt::Display for View {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}
