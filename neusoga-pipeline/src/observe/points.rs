//! Text point clouds: ModelNet40 `.txt` (`x,y,z[,nx,ny,nz]`) and `.xyz` (whitespace).

use std::path::Path;

use nalgebra::Point3;

use super::error::{quote, ObserveError};

/// Which separators a text point cloud uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Separator {
    /// ModelNet40 `.txt`: commas (whitespace around them tolerated; whitespace-only lines too).
    Comma,
    /// `.xyz`: whitespace.
    Whitespace,
}

/// Parses one number, with the file and line for the error message.
pub(crate) fn parse_coord(
    path: &Path,
    line: usize,
    token: &str,
    expected: &str,
) -> Result<f64, ObserveError> {
    let v: f64 = token.parse().map_err(|_| ObserveError::Syntax {
        path: path.to_path_buf(),
        line,
        expected: expected.to_string(),
        found: quote(token),
    })?;
    if !v.is_finite() {
        return Err(ObserveError::NonFinite {
            path: path.to_path_buf(),
            location: format!("line {line}"),
            value: v,
        });
    }
    Ok(v)
}

/// Parses a text point cloud: one point per line, the first three numbers are x, y, z, further
/// columns (normals, colours) are ignored. Blank lines and lines starting with `#` are skipped.
pub(crate) fn parse_text_points(
    path: &Path,
    text: &str,
    sep: Separator,
) -> Result<Vec<Point3<f64>>, ObserveError> {
    let mut pts = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let mut toks: Vec<&str> = match sep {
            Separator::Comma => l.split(',').map(str::trim).collect(),
            Separator::Whitespace => l.split_whitespace().collect(),
        };
        if sep == Separator::Comma && toks.len() == 1 {
            // A whitespace-separated line in a .txt file: accept it too.
            toks = l.split_whitespace().collect();
        }
        if toks.len() < 3 {
            return Err(ObserveError::Syntax {
                path: path.to_path_buf(),
                line,
                expected: "at least 3 numbers (x, y, z)".into(),
                found: format!("{} field(s) in {}", toks.len(), quote(l)),
            });
        }
        let mut c = [0.0; 3];
        for (k, name) in ["x", "y", "z"].iter().enumerate() {
            c[k] = parse_coord(path, line, toks[k], &format!("a number for {name}"))?;
        }
        for extra in &toks[3..] {
            if extra.parse::<f64>().is_err() {
                return Err(ObserveError::Syntax {
                    path: path.to_path_buf(),
                    line,
                    expected: "numbers only".into(),
                    found: quote(extra),
                });
            }
        }
        pts.push(Point3::new(c[0], c[1], c[2]));
    }
    if pts.is_empty() {
        return Err(ObserveError::Empty {
            path: path.to_path_buf(),
            expected: "one point (x, y, z) per line".into(),
        });
    }
    Ok(pts)
}
