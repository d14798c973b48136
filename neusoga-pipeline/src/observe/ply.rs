//! PLY: ASCII, binary little-endian and binary big-endian; the `vertex` element's x/y/z (any
//! numeric type) and, when present, the `face` element's vertex-index list.

use std::path::Path;

use nalgebra::Point3;

use super::error::{io_error, quote, ObserveError};
use super::mesh::Mesh;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Le,
    Be,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    fn read(self, b: &[u8], enc: Encoding) -> f64 {
        macro_rules! rd {
            ($t:ty, $n:expr) => {{
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                (if enc == Encoding::Be {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }) as f64
            }};
        }
        match self {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => rd!(i16, 2),
            Scalar::U16 => rd!(u16, 2),
            Scalar::I32 => rd!(i32, 4),
            Scalar::U32 => rd!(u32, 4),
            Scalar::F32 => rd!(f32, 4),
            Scalar::F64 => rd!(f64, 8),
        }
    }
}

#[derive(Clone, Debug)]
enum Property {
    Scalar(Scalar, String),
    List(Scalar, Scalar, String),
}

impl Property {
    fn name(&self) -> &str {
        match self {
            Property::Scalar(_, n) | Property::List(_, _, n) => n,
        }
    }
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    line: usize,
    props: Vec<Property>,
}

const SUPPORTED_FORMATS: &str = "ascii, binary_little_endian or binary_big_endian (version 1.0)";

fn parse_header(path: &Path, text: &str) -> Result<(Encoding, Vec<Element>), ObserveError> {
    let p = || path.to_path_buf();
    let mut enc = None;
    let mut elements: Vec<Element> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        let toks: Vec<&str> = l.split_whitespace().collect();
        if i == 0 {
            if l != "ply" {
                return Err(ObserveError::Syntax {
                    path: p(),
                    line,
                    expected: "the magic line `ply`".into(),
                    found: quote(l),
                });
            }
            continue;
        }
        match toks.first().copied() {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => {
                let e = match (toks.get(1).copied(), toks.get(2).copied()) {
                    (Some("ascii"), Some("1.0")) => Encoding::Ascii,
                    (Some("binary_little_endian"), Some("1.0")) => Encoding::Le,
                    (Some("binary_big_endian"), Some("1.0")) => Encoding::Be,
                    _ => {
                        return Err(ObserveError::Unsupported {
                            path: p(),
                            location: format!("line {line}"),
                            what: "PLY format".into(),
                            found: toks[1..].join(" "),
                            expected: SUPPORTED_FORMATS.into(),
                        })
                    }
                };
                enc = Some(e);
            }
            Some("element") => {
                let (Some(name), Some(count)) = (toks.get(1), toks.get(2)) else {
                    return Err(ObserveError::Syntax {
                        path: p(),
                        line,
                        expected: "`element NAME COUNT`".into(),
                        found: quote(l),
                    });
                };
                let count = count.parse::<usize>().map_err(|_| ObserveError::Syntax {
                    path: p(),
                    line,
                    expected: "a non-negative element count".into(),
                    found: quote(count),
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    line,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(ObserveError::Syntax {
                        path: p(),
                        line,
                        expected: "an `element` line before the first `property`".into(),
                        found: quote(l),
                    });
                };
                let bad_type = |t: &str| ObserveError::Unsupported {
                    path: p(),
                    location: format!("line {line}"),
                    what: "PLY property type".into(),
                    found: t.to_string(),
                    expected:
                        "char, uchar, short, ushort, int, uint, float, double (or int8 .. float64)"
                            .into(),
                };
                let prop = if toks.get(1) == Some(&"list") {
                    let (Some(ct), Some(it), Some(name)) = (toks.get(2), toks.get(3), toks.get(4))
                    else {
                        return Err(ObserveError::Syntax {
                            path: p(),
                            line,
                            expected: "`property list COUNT_TYPE ITEM_TYPE NAME`".into(),
                            found: quote(l),
                        });
                    };
                    let c = Scalar::parse(ct).ok_or_else(|| bad_type(ct))?;
                    if !c.is_integer() {
                        return Err(bad_type(ct));
                    }
                    let t = Scalar::parse(it).ok_or_else(|| bad_type(it))?;
                    Property::List(c, t, name.to_string())
                } else {
                    let (Some(t), Some(name)) = (toks.get(1), toks.get(2)) else {
                        return Err(ObserveError::Syntax {
                            path: p(),
                            line,
                            expected: "`property TYPE NAME`".into(),
                            found: quote(l),
                        });
                    };
                    Property::Scalar(
                        Scalar::parse(t).ok_or_else(|| bad_type(t))?,
                        name.to_string(),
                    )
                };
                el.props.push(prop);
            }
            Some("end_header") => break,
            Some(other) => {
                return Err(ObserveError::Syntax {
                    path: p(),
                    line,
                    expected:
                        "a PLY header keyword (format, element, property, comment, end_header)"
                            .into(),
                    found: quote(other),
                })
            }
        }
    }
    let enc = enc.ok_or_else(|| ObserveError::Count {
        path: p(),
        location: "header".into(),
        message: format!("no `format` line; expected one of {SUPPORTED_FORMATS}"),
    })?;
    Ok((enc, elements))
}

/// Where the x/y/z scalars and the face list sit inside their elements.
struct Layout {
    vertex: Option<(usize, [usize; 3])>,
    face: Option<(usize, usize)>,
}

fn layout(path: &Path, elements: &[Element]) -> Result<Layout, ObserveError> {
    let mut out = Layout {
        vertex: None,
        face: None,
    };
    for (ei, el) in elements.iter().enumerate() {
        if el.name == "vertex" && out.vertex.is_none() {
            let mut idx = [usize::MAX; 3];
            for (pi, pr) in el.props.iter().enumerate() {
                if let Property::Scalar(_, n) = pr {
                    match n.as_str() {
                        "x" => idx[0] = pi,
                        "y" => idx[1] = pi,
                        "z" => idx[2] = pi,
                        _ => {}
                    }
                }
            }
            if let Some(k) = idx.iter().position(|&i| i == usize::MAX) {
                return Err(ObserveError::Count {
                    path: path.to_path_buf(),
                    location: format!("line {}", el.line),
                    message: format!(
                        "element `vertex` has no scalar property `{}`; expected x, y and z",
                        ["x", "y", "z"][k]
                    ),
                });
            }
            out.vertex = Some((ei, idx));
        } else if el.name == "face" && out.face.is_none() {
            if let Some(pi) = el.props.iter().position(|pr| {
                matches!(pr, Property::List(..))
                    && matches!(pr.name(), "vertex_indices" | "vertex_index")
            }) {
                out.face = Some((ei, pi));
            }
        }
    }
    if out.vertex.is_none() {
        return Err(ObserveError::Count {
            path: path.to_path_buf(),
            location: "header".into(),
            message: "no `element vertex`; expected one with properties x, y, z".into(),
        });
    }
    Ok(out)
}

/// Finds the end of the header (`end_header` + line break) in the raw bytes.
fn header_end(path: &Path, bytes: &[u8]) -> Result<usize, ObserveError> {
    let key = b"end_header";
    let limit = bytes.len().min(1 << 20);
    let pos = bytes[..limit]
        .windows(key.len())
        .position(|w| w == key)
        .ok_or_else(|| ObserveError::Count {
            path: path.to_path_buf(),
            location: "header".into(),
            message: "no `end_header` line in the first MiB; expected a PLY header".into(),
        })?;
    let mut end = pos + key.len();
    if bytes.get(end) == Some(&b'\r') {
        end += 1;
    }
    if bytes.get(end) == Some(&b'\n') {
        end += 1;
    }
    Ok(end)
}

fn check_index(path: &Path, location: &str, v: f64, n: usize) -> Result<usize, ObserveError> {
    if v.fract() == 0.0 && v >= 0.0 && v < n as f64 {
        Ok(v as usize)
    } else {
        Err(ObserveError::Count {
            path: path.to_path_buf(),
            location: location.to_string(),
            message: format!(
                "face vertex index {v} out of range, expected 0 <= index < {n} (the vertex count)"
            ),
        })
    }
}

/// Loads a PLY file as a mesh (no triangles when it has no `face` element).
pub(crate) fn load_ply(path: &Path) -> Result<Mesh, ObserveError> {
    let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
    parse_ply(path, &bytes)
}

pub(crate) fn parse_ply(path: &Path, bytes: &[u8]) -> Result<Mesh, ObserveError> {
    check_magic(path, bytes)?;
    let end = header_end(path, bytes)?;
    let header = String::from_utf8_lossy(&bytes[..end]);
    let (enc, elements) = parse_header(path, &header)?;
    let body = Body {
        path,
        lay: layout(path, &elements)?,
        elements: &elements,
        header_lines: header.lines().count(),
        end,
    };
    let (mut mesh, polys) = match enc {
        Encoding::Ascii => body.read_ascii(&bytes[end..])?,
        Encoding::Le | Encoding::Be => body.read_binary(&bytes[end..], enc)?,
    };
    let n = mesh.vertices.len();
    let mut poly = Vec::new();
    for (loc, l) in &polys {
        poly.clear();
        for &v in l {
            poly.push(check_index(path, loc, v, n)?);
        }
        mesh.push_polygon(&poly);
    }
    if mesh.vertices.is_empty() {
        return Err(ObserveError::Empty {
            path: path.to_path_buf(),
            expected: "at least one vertex (the header declares 0)".into(),
        });
    }
    Ok(mesh)
}

/// An empty file, or one that does not start with the magic line `ply`, is an error.
fn check_magic(path: &Path, bytes: &[u8]) -> Result<(), ObserveError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(ObserveError::Empty {
            path: path.to_path_buf(),
            expected: "a PLY header".into(),
        });
    }
    if !bytes.starts_with(b"ply") {
        let first = String::from_utf8_lossy(&bytes[..bytes.len().min(20)]).into_owned();
        return Err(ObserveError::Syntax {
            path: path.to_path_buf(),
            line: 1,
            expected: "the magic line `ply`".into(),
            found: quote(first.lines().next().unwrap_or("")),
        });
    }
    Ok(())
}

/// The faces read, as vertex-index lists with their location for errors.
type Polygons = Vec<(String, Vec<f64>)>;

/// What a body reader fills: the mesh, the faces, and the buffers of one element's values and
/// of one list property.
type Reading = (Mesh, Polygons, Vec<f64>, Vec<f64>);

/// What reading a PLY body needs: its elements and where the vertices and faces are among
/// them, and where the body starts (`end` bytes, `header_lines` lines in).
struct Body<'a> {
    path: &'a Path,
    elements: &'a [Element],
    lay: Layout,
    header_lines: usize,
    end: usize,
}

impl Body<'_> {
    /// The vertex element's index and its x, y, z properties, and the last element needed.
    fn needed(&self) -> (usize, [usize; 3], usize) {
        let (vei, vidx) = self.lay.vertex.unwrap_or((usize::MAX, [0; 3]));
        let last_needed = self.lay.face.map(|f| f.0).unwrap_or(vei).max(vei);
        (vei, vidx, last_needed)
    }

    /// The vertices and faces of an ASCII body: one element per non-empty line.
    fn read_ascii(&self, body: &[u8]) -> Result<(Mesh, Polygons), ObserveError> {
        let (path, elements, lay, header_lines) =
            (self.path, self.elements, &self.lay, self.header_lines);
        let p = || path.to_path_buf();
        let (vei, vidx, last_needed) = self.needed();
        // the mesh and faces read, and the buffers of one element's values and one list
        let (mut mesh, mut polys, mut vals, mut list) = Reading::default();
        let text = String::from_utf8_lossy(body);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1 + header_lines, l.trim()))
            .filter(|(_, l)| !l.is_empty());
        for (ei, el) in elements.iter().enumerate().take(last_needed + 1) {
            for k in 0..el.count {
                let Some((line, l)) = lines.next() else {
                    return Err(ObserveError::Count {
                        path: p(),
                        location: "end of file".into(),
                        message: format!(
                            "expected {} `{}` lines as the header (line {}) says, found {k}",
                            el.count, el.name, el.line
                        ),
                    });
                };
                let mut toks = l.split_whitespace();
                let mut num = |what: &str| -> Result<f64, ObserveError> {
                    let t = toks.next().ok_or_else(|| ObserveError::Syntax {
                        path: p(),
                        line,
                        expected: format!("a value for `{what}`"),
                        found: "end of line".into(),
                    })?;
                    t.parse::<f64>().map_err(|_| ObserveError::Syntax {
                        path: p(),
                        line,
                        expected: format!("a number for `{what}`"),
                        found: quote(t),
                    })
                };
                vals.clear();
                for (pi, pr) in el.props.iter().enumerate() {
                    match pr {
                        Property::Scalar(_, n) => vals.push(num(n)?),
                        Property::List(_, _, n) => {
                            let c = num(n)?;
                            if !(c >= 0.0 && c.fract() == 0.0 && c <= 1e6) {
                                return Err(ObserveError::Syntax {
                                    path: p(),
                                    line,
                                    expected: format!("a list length for `{n}`"),
                                    found: format!("{c}"),
                                });
                            }
                            list.clear();
                            for _ in 0..c as usize {
                                list.push(num(n)?);
                            }
                            if Some((ei, pi)) == lay.face {
                                polys.push((format!("line {line}"), list.clone()));
                            }
                            vals.push(0.0);
                        }
                    }
                }
                if ei == vei {
                    push_vertex(path, &mut mesh, &vals, vidx, &format!("line {line}"))?;
                }
            }
        }
        Ok((mesh, polys))
    }

    /// The vertices and faces of a binary body in byte order `enc`.
    fn read_binary(&self, body: &[u8], enc: Encoding) -> Result<(Mesh, Polygons), ObserveError> {
        let (path, elements, lay, end) = (self.path, self.elements, &self.lay, self.end);
        let p = || path.to_path_buf();
        let (vei, vidx, last_needed) = self.needed();
        // the mesh and faces read, and the buffers of one element's values and one list
        let (mut mesh, mut polys, mut vals, mut list) = Reading::default();
        let mut off = 0usize;
        let take = |off: &mut usize, n: usize, what: &str| -> Result<usize, ObserveError> {
            if body.len() - *off < n {
                return Err(ObserveError::Truncated {
                    path: p(),
                    offset: end + *off,
                    what: what.to_string(),
                    expected: n,
                    found: body.len() - *off,
                });
            }
            let at = *off;
            *off += n;
            Ok(at)
        };
        for (ei, el) in elements.iter().enumerate().take(last_needed + 1) {
            mesh.vertices.reserve(if ei == vei {
                el.count.min(body.len() / 3)
            } else {
                0
            });
            for k in 0..el.count {
                vals.clear();
                for (pi, pr) in el.props.iter().enumerate() {
                    match pr {
                        Property::Scalar(t, n) => {
                            let at = take(&mut off, t.size(), &format!("`{}` {k} `{n}`", el.name))?;
                            vals.push(t.read(&body[at..], enc));
                        }
                        Property::List(ct, it, n) => {
                            let at = take(
                                &mut off,
                                ct.size(),
                                &format!("`{}` {k} `{n}` length", el.name),
                            )?;
                            let c = ct.read(&body[at..], enc);
                            if c < 0.0 {
                                return Err(ObserveError::Count {
                                    path: p(),
                                    location: format!("byte {}", end + at),
                                    message: format!("negative list length {c} for `{n}`"),
                                });
                            }
                            let c = c as usize;
                            let bytes_needed = c.saturating_mul(it.size());
                            let at = take(
                                &mut off,
                                bytes_needed,
                                &format!("`{}` {k} `{n}` items", el.name),
                            )?;
                            if Some((ei, pi)) == lay.face {
                                list.clear();
                                for j in 0..c {
                                    list.push(it.read(&body[at + j * it.size()..], enc));
                                }
                                polys.push((format!("byte {}", end + at), list.clone()));
                            }
                            vals.push(0.0);
                        }
                    }
                }
                if ei == vei {
                    push_vertex(path, &mut mesh, &vals, vidx, &format!("vertex {k}"))?;
                }
            }
        }
        Ok((mesh, polys))
    }
}

fn push_vertex(
    path: &Path,
    mesh: &mut Mesh,
    vals: &[f64],
    idx: [usize; 3],
    location: &str,
) -> Result<(), ObserveError> {
    let c = [vals[idx[0]], vals[idx[1]], vals[idx[2]]];
    if let Some(&bad) = c.iter().find(|v| !v.is_finite()) {
        return Err(ObserveError::NonFinite {
            path: path.to_path_buf(),
            location: location.to_string(),
            value: bad,
        });
    }
    mesh.vertices.push(Point3::new(c[0], c[1], c[2]));
    Ok(())
}
