//! Export as code: a self-contained evaluator of a model's `G` and its gradient in another
//! language ([`export`], one [`CodeWriter`] per [`Language`]).
//!
//! The generated code holds the kernel (its degree, knot spacing, the polynomial of each knot
//! interval of `B` and of its CDF `C`, the Gauss–Legendre rule) and the model's merged edges
//! `(a, b, multiplicity)` as constants, and evaluates the closed form of the crate docs edge by
//! edge: `E(a,b)(p) = −e₂ ∫₀¹ C(α − t e₁) B(β − t e₂) dt` and
//! `∇E = (−e₂, e₁) ∫₀¹ B(α − t e₁) B(β − t e₂) dt`, each integral split at the parameters where
//! either argument crosses a knot and integrated exactly by `d + 1` Gauss–Legendre nodes per
//! piece (the integrands are polynomials of degree `≤ 2d + 1` there). Edges whose y-range misses
//! `(p₂ − R, p₂ + R)` are skipped (they contribute exactly 0). No dependency beyond the
//! language's standard library; the cost is linear in the edges (no spatial index). C, Python
//! and JavaScript evaluate in f64; the shaders (GLSL, WGSL) in f32.
//!
//! ```
//! use nalgebra::Point2;
//! use neusoga_areaspline::{export, Kernel, Language, Model, ModelPart};
//! let square = vec![
//!     Point2::new(0.0, 0.0), Point2::new(8.0, 0.0), Point2::new(8.0, 8.0), Point2::new(0.0, 8.0),
//! ];
//! let model = Model::new(Kernel::new(1, 1.0)?, vec![ModelPart { id: 0, rings: vec![square] }]);
//! let c = export(&model, Language::C)?;
//! assert!(c.contains("double neusoga_value(double x, double y)"));
//! # Ok::<(), neusoga_areaspline::SplineError>(())
//! ```

mod c;
mod glsl;
mod js;
mod python;
mod wgsl;

use crate::{Composition, Model, SplineError};

/// The languages [`export`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Language {
    /// C99: `double neusoga_value(double x, double y)` and
    /// `void neusoga_gradient(double x, double y, double out[2])`.
    C,
    /// Python 3: module-level `value(x, y)` and `gradient(x, y)` (floats, or numpy arrays
    /// element by element when numpy is installed).
    Python,
    /// JavaScript: an ES module exporting `value(x, y)` and `gradient(x, y)` (`[gx, gy]`).
    Js,
    /// GLSL ES 3.00 / GLSL 3.30 (WebGL 2, OpenGL): `float neusoga_value(vec2 p)` and
    /// `vec2 neusoga_gradient(vec2 p)`, to include in a shader; f32 (`highp`).
    Glsl,
    /// WGSL (WebGPU): `fn neusoga_value(p: vec2<f32>) -> f32` and
    /// `fn neusoga_gradient(p: vec2<f32>) -> vec2<f32>`, to include in a shader module; f32.
    Wgsl,
}

impl Language {
    /// The language of a name: `c`, `python` (or `py`), `js` (or `javascript`), `glsl`, `wgsl`.
    pub fn parse(s: &str) -> Option<Language> {
        match s {
            "c" => Some(Language::C),
            "python" | "py" => Some(Language::Python),
            "js" | "javascript" => Some(Language::Js),
            "glsl" => Some(Language::Glsl),
            "wgsl" => Some(Language::Wgsl),
            _ => None,
        }
    }

    /// The usual file extension.
    pub fn extension(&self) -> &'static str {
        match self {
            Language::C => "c",
            Language::Python => "py",
            Language::Js => "mjs",
            Language::Glsl => "glsl",
            Language::Wgsl => "wgsl",
        }
    }

    fn writer(&self) -> &'static dyn CodeWriter {
        match self {
            Language::C => &c::CWriter,
            Language::Python => &python::PythonWriter,
            Language::Js => &js::JsWriter,
            Language::Glsl => &glsl::GlslWriter,
            Language::Wgsl => &wgsl::WgslWriter,
        }
    }
}

/// What a generated evaluator needs: the kernel's pieces and the merged edges.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportData {
    /// The B-spline degree `d`.
    pub degree: usize,
    /// The knot spacing `h`.
    pub h: f64,
    /// The support radius `R = (d + 1) h / 2`.
    pub radius: f64,
    /// `coef[j][k]`: coefficient of `u^k` of `h·B(k_j + h u)` on knot interval `j`.
    pub coef: Vec<Vec<f64>>,
    /// `cdf[j][k]`: coefficient of `u^k` of `C(k_j + h u) − C(k_j)`.
    pub cdf: Vec<Vec<f64>>,
    /// `C(k_j)`, `j = 0..=d + 1`.
    pub cum: Vec<f64>,
    /// Gauss–Legendre nodes on `[−1, 1]` (`d + 1`).
    pub gl_nodes: Vec<f64>,
    /// Their weights.
    pub gl_weights: Vec<f64>,
    /// `(a₁, a₂, b₁, b₂, multiplicity)` of each merged edge.
    pub edges: Vec<[f64; 5]>,
}

impl ExportData {
    /// The data of a model whose parts are summed.
    pub fn of(model: &Model) -> Result<ExportData, SplineError> {
        if !matches!(model.composition, Composition::Sum) {
            return Err(SplineError::Export {
                reason: format!(
                    "composition {} is not supported; only sum is exported",
                    model.composition.as_str()
                ),
            });
        }
        let field = model.field()?;
        let edges = field
            .parts()
            .iter()
            .flat_map(|s| s.edges())
            .map(|(a, b, w)| [a.x, a.y, b.x, b.y, w as f64])
            .collect();
        Ok(ExportData::of_kernel(&model.kernel, edges))
    }

    /// The data of `kernel` with these edges.
    pub fn of_kernel(kernel: &crate::Kernel, edges: Vec<[f64; 5]>) -> ExportData {
        let k = &kernel.b;
        ExportData {
            degree: k.degree,
            h: k.h,
            radius: k.radius,
            coef: k.coef.clone(),
            cdf: k.cdf.clone(),
            cum: k.cum.clone(),
            gl_nodes: k.gl_nodes.clone(),
            gl_weights: k.gl_weights.clone(),
            edges,
        }
    }
}

/// Writes the evaluator of [`ExportData`] in one language.
pub trait CodeWriter {
    /// The source text.
    fn write(&self, data: &ExportData) -> String;
}

/// The model's `G` and gradient as self-contained source code in `language` (module docs).
/// Only the sum composition is exported ([`SplineError::Export`] otherwise).
pub fn export(model: &Model, language: Language) -> Result<String, SplineError> {
    Ok(language.writer().write(&ExportData::of(model)?))
}

/// The GLSL evaluator (ES 3.00 / 3.30) of `kernel` with the edges read from a texture, for
/// editors that move control points without recompiling: `uniform sampler2D
/// neusoga_edge_texture` holds one edge `(a.x, a.y, b.x, b.y)` per RGBA32F texel (texel `i` at
/// `(i % width, i / width)`, multiplicity 1) and `uniform int neusoga_edge_count` their number;
/// `neusoga_value(vec2 p)` and `neusoga_gradient(vec2 p)` as for [`Language::Glsl`]. The
/// edges of every ring, unmerged, give the sum of the parts' fields (shared edges cancel).
pub fn glsl_edge_texture(kernel: &crate::Kernel) -> String {
    glsl::write_edge_texture(&ExportData::of_kernel(kernel, Vec::new()))
}

/// A number as the shortest text that reads back to the same `f64` in C, Python and JS (and
/// is a valid float literal of GLSL and WGSL).
pub(crate) fn num(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// `[a, b, …]` of numbers, with `open`/`close` brackets.
pub(crate) fn list(values: &[f64], open: &str, close: &str) -> String {
    let items: Vec<String> = values.iter().map(|&v| num(v)).collect();
    format!("{open}{}{close}", items.join(", "))
}
