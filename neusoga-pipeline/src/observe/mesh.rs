//! Triangle meshes and their text formats: `.off` (as ModelNet40 ships it) and `.obj`.

use std::path::Path;

use nalgebra::Point3;

use super::error::{quote, ObserveError};
use super::points::parse_coord;

/// A triangle mesh: vertex positions and triangles as index triples into `vertices`.
///
/// Orientation and manifoldness do not matter to the observation layer: a silhouette is the
/// union of the projected triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions (any units).
    pub vertices: Vec<Point3<f64>>,
    /// Triangles, each three indices into `vertices`.
    pub triangles: Vec<[usize; 3]>,
}

impl Mesh {
    /// Checks that every index is in range and every coordinate finite; `name` labels the mesh in
    /// the error message.
    pub fn validate(&self, name: &Path) -> Result<(), ObserveError> {
        for (i, v) in self.vertices.iter().enumerate() {
            if let Some(&bad) = v.coords.iter().find(|c| !c.is_finite()) {
                return Err(ObserveError::NonFinite {
                    path: name.to_path_buf(),
                    location: format!("vertex {i}"),
                    value: bad,
                });
            }
        }
        let n = self.vertices.len();
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(&bad) = tri.iter().find(|&&k| k >= n) {
                return Err(ObserveError::Degenerate {
                    path: name.to_path_buf(),
                    message: format!(
                        "triangle {t} refers to vertex {bad}, expected an index below {n} (the vertex count)"
                    ),
                });
            }
        }
        Ok(())
    }

    /// Appends a polygon (vertex indices in order) as a triangle fan `(i0, ik, ik+1)`; polygons
    /// with fewer than three vertices add nothing.
    pub fn push_polygon(&mut self, poly: &[usize]) {
        for k in 1..poly.len().saturating_sub(1) {
            self.triangles.push([poly[0], poly[k], poly[k + 1]]);
        }
    }
}

/// Content lines of a text file: `(1-based line number, text without comment, trimmed)`.
fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().filter_map(|(i, l)| {
        let l = match l.find('#') {
            Some(k) => &l[..k],
            None => l,
        };
        let l = l.trim();
        (!l.is_empty()).then_some((i + 1, l))
    })
}

fn parse_count(path: &Path, line: usize, tok: &str, what: &str) -> Result<usize, ObserveError> {
    tok.parse::<usize>().map_err(|_| ObserveError::Syntax {
        path: path.to_path_buf(),
        line,
        expected: format!("a non-negative integer ({what})"),
        found: quote(tok),
    })
}

/// Parses an OFF mesh. Handles the ModelNet40 quirks: the header glued to the counts
/// (`OFF1234 5678 0`), CRLF line endings, `#` comments, polygons with more than three vertices
/// (fan-triangulated), duplicated vertices, and the `COFF`/`NOFF`/`CNOFF` variants (extra
/// per-vertex and per-face values are ignored).
pub(crate) fn parse_off(path: &Path, text: &str) -> Result<Mesh, ObserveError> {
    let p = || path.to_path_buf();
    let mut lines = content_lines(text);
    let Some((hline, header)) = lines.next() else {
        return Err(ObserveError::Empty {
            path: p(),
            expected: "an OFF header".into(),
        });
    };
    let Some(pos) = header.find("OFF") else {
        return Err(ObserveError::Syntax {
            path: p(),
            line: hline,
            expected: "the OFF header".into(),
            found: quote(header),
        });
    };
    let prefix = &header[..pos];
    if !prefix
        .chars()
        .all(|c| matches!(c, 'C' | 'N' | 'S' | 'T' | '4'))
    {
        return Err(ObserveError::Syntax {
            path: p(),
            line: hline,
            expected: "the OFF header".into(),
            found: quote(header),
        });
    }
    let rest = header[pos + 3..].trim();
    let (cline, counts): (usize, Vec<&str>) = if rest.is_empty() {
        match lines.next() {
            Some((l, s)) => (l, s.split_whitespace().collect()),
            None => {
                return Err(ObserveError::Count {
                    path: p(),
                    location: "end of file".into(),
                    message: "expected the counts line `vertices faces edges` after the header"
                        .into(),
                })
            }
        }
    } else {
        (hline, rest.split_whitespace().collect())
    };
    if counts.len() < 2 {
        return Err(ObserveError::Syntax {
            path: p(),
            line: cline,
            expected: "counts `vertices faces edges`".into(),
            found: quote(&counts.join(" ")),
        });
    }
    let nv = parse_count(path, cline, counts[0], "vertex count")?;
    let nf = parse_count(path, cline, counts[1], "face count")?;
    if let Some(ne) = counts.get(2) {
        parse_count(path, cline, ne, "edge count")?;
    }
    // Do not trust the header for the allocation size.
    let mut mesh = Mesh {
        vertices: Vec::with_capacity(nv.min(text.len() / 6 + 1)),
        triangles: Vec::with_capacity(nf.min(text.len() / 6 + 1)),
    };
    for k in 0..nv {
        let Some((line, l)) = lines.next() else {
            return Err(ObserveError::Count {
                path: p(),
                location: "end of file".into(),
                message: format!(
                    "expected {nv} vertices as the header (line {cline}) says, found {k}"
                ),
            });
        };
        let toks: Vec<&str> = l.split_whitespace().collect();
        if toks.len() < 3 {
            return Err(ObserveError::Syntax {
                path: p(),
                line,
                expected: format!("vertex {k} as 3 numbers (x y z)"),
                found: quote(l),
            });
        }
        let x = parse_coord(path, line, toks[0], "a number for x")?;
        let y = parse_coord(path, line, toks[1], "a number for y")?;
        let z = parse_coord(path, line, toks[2], "a number for z")?;
        mesh.vertices.push(Point3::new(x, y, z));
    }
    let mut poly = Vec::new();
    for k in 0..nf {
        let Some((line, l)) = lines.next() else {
            return Err(ObserveError::Count {
                path: p(),
                location: "end of file".into(),
                message: format!(
                    "expected {nf} faces as the header (line {cline}) says, found {k}"
                ),
            });
        };
        let mut toks = l.split_whitespace();
        let n_tok = toks.next().unwrap_or("");
        let n = parse_count(path, line, n_tok, "number of face vertices")?;
        poly.clear();
        for j in 0..n {
            let Some(t) = toks.next() else {
                return Err(ObserveError::Syntax {
                    path: p(),
                    line,
                    expected: format!("{n} vertex indices for face {k}"),
                    found: format!("{j}"),
                });
            };
            let idx: i64 = t.parse().map_err(|_| ObserveError::Syntax {
                path: p(),
                line,
                expected: "an integer vertex index".into(),
                found: quote(t),
            })?;
            if idx < 0 || idx as u64 >= nv as u64 {
                return Err(ObserveError::IndexOutOfRange {
                    path: p(),
                    line,
                    index: idx,
                    vertices: nv,
                });
            }
            poly.push(idx as usize);
        }
        mesh.push_polygon(&poly);
    }
    if let Some((line, l)) = lines.next() {
        return Err(ObserveError::Count {
            path: p(),
            location: format!("line {line}"),
            message: format!(
                "expected end of file after {nv} vertices and {nf} faces (header line {cline}), found {}",
                quote(l)
            ),
        });
    }
    Ok(mesh)
}

/// Parses a Wavefront OBJ mesh: `v x y z [w]` and `f` records with `a`, `a/b`, `a//c` or
/// `a/b/c` references, 1-based or negative (relative to the vertices read so far). Everything
/// else (`vt`, `vn`, groups, materials, lines) is ignored.
pub(crate) fn parse_obj(path: &Path, text: &str) -> Result<Mesh, ObserveError> {
    let p = || path.to_path_buf();
    let mut mesh = Mesh::default();
    // Positive indices may only be checked once every vertex is known.
    let mut faces: Vec<(usize, Vec<i64>)> = Vec::new();
    let mut poly = Vec::new();
    for (line, l) in content_lines(text) {
        let mut toks = l.split_whitespace();
        match toks.next() {
            Some("v") => {
                let c: Vec<&str> = toks.collect();
                if c.len() < 3 {
                    return Err(ObserveError::Syntax {
                        path: p(),
                        line,
                        expected: "`v x y z`".into(),
                        found: quote(l),
                    });
                }
                let x = parse_coord(path, line, c[0], "a number for x")?;
                let y = parse_coord(path, line, c[1], "a number for y")?;
                let z = parse_coord(path, line, c[2], "a number for z")?;
                mesh.vertices.push(Point3::new(x, y, z));
            }
            Some("f") => {
                let mut refs = Vec::new();
                for t in toks {
                    let first = t.split('/').next().unwrap_or("");
                    let idx: i64 = first.parse().map_err(|_| ObserveError::Syntax {
                        path: p(),
                        line,
                        expected: "a face vertex `a`, `a/b`, `a//c` or `a/b/c` with integer a"
                            .into(),
                        found: quote(t),
                    })?;
                    let resolved = if idx < 0 {
                        let r = mesh.vertices.len() as i64 + idx;
                        if r < 0 {
                            return Err(ObserveError::IndexOutOfRange {
                                path: p(),
                                line,
                                index: idx,
                                vertices: mesh.vertices.len(),
                            });
                        }
                        r
                    } else if idx == 0 {
                        return Err(ObserveError::Syntax {
                            path: p(),
                            line,
                            expected: "a 1-based or negative vertex index".into(),
                            found: "0".into(),
                        });
                    } else {
                        idx - 1
                    };
                    refs.push(resolved);
                }
                if refs.len() < 3 {
                    return Err(ObserveError::Syntax {
                        path: p(),
                        line,
                        expected: "a face with at least 3 vertices".into(),
                        found: quote(l),
                    });
                }
                faces.push((line, refs));
            }
            _ => {}
        }
    }
    if mesh.vertices.is_empty() && faces.is_empty() {
        return Err(ObserveError::Empty {
            path: p(),
            expected: "`v` and `f` records".into(),
        });
    }
    let n = mesh.vertices.len();
    for (line, refs) in &faces {
        poly.clear();
        for &r in refs {
            if r as u64 >= n as u64 {
                return Err(ObserveError::IndexOutOfRange {
                    path: p(),
                    line: *line,
                    index: r + 1,
                    vertices: n,
                });
            }
            poly.push(r as usize);
        }
        mesh.push_polygon(&poly);
    }
    Ok(mesh)
}
