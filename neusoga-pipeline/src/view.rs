//! `neusoga view`: a local editor of a model in the browser.
//!
//! A small HTTP server on the loopback interface serves one page (its HTML, JS and CSS are
//! embedded in the binary; nothing is fetched from elsewhere) and a handful of fixed routes:
//!
//! | route | what |
//! |---|---|
//! | `GET /`, `/app.js`, `/style.css` | the page |
//! | `GET /api/model` | the model.json being edited |
//! | `GET /api/report` | report.json beside it (404 when there is none) |
//! | `GET /api/observation.png` | the observation (the object pixels of edt.npy beside it; 404 without) |
//! | `GET /api/shader?degree=D&radius=R` | the GLSL of that kernel with the edges from a texture ([`neusoga_areaspline::glsl_edge_texture`]) |
//! | `POST /api/save` | a model.json: validated, written atomically (the previous file kept as `model.json.bak`), and measured against the observation |
//!
//! Every other path is 404: no file outside the model's folder, and no file but those, is
//! ever read. Requests larger than [`ViewOptions::max_request_bytes`] are refused (413) before
//! they are read; a save whose JSON is not a valid model is refused (400) with the model
//! reader's one-line message, and the file is left untouched.

use std::io::Read;
use std::net::{Ipv4Addr, SocketAddr};
use std::path::{Path, PathBuf};

use ndarray::Array2;
use neusoga_areaspline::{Grid, Kernel, Model};
use neusoga_topo::Connectivity;
use serde::Serialize;

use crate::artifacts::{self, ArtifactError};
use crate::commands::{one_line, CliError};
use crate::metrics;

/// The page, embedded.
const INDEX_HTML: &str = include_str!("view/index.html");
const APP_JS: &str = include_str!("view/app.js");
const STYLE_CSS: &str = include_str!("view/style.css");

/// Options of [`Viewer::serve`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViewOptions {
    /// The port on 127.0.0.1; 0 takes any free one. Default: 0.
    pub port: u16,
    /// The largest request body accepted, bytes. Default: 64 MiB.
    pub max_request_bytes: usize,
}

impl ViewOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        port: 0,
        max_request_bytes: 64 << 20,
    };
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What the viewer edits: a model.json, and what lies beside it.
#[derive(Debug, Clone)]
pub struct Viewer {
    model_path: PathBuf,
    report_path: PathBuf,
    observation: Option<Array2<bool>>,
}

/// One reply: status, content type, body.
#[derive(Debug)]
struct Reply {
    status: u16,
    content_type: &'static str,
    body: Vec<u8>,
}

impl Reply {
    fn ok(content_type: &'static str, body: impl Into<Vec<u8>>) -> Reply {
        Reply {
            status: 200,
            content_type,
            body: body.into(),
        }
    }

    fn error(status: u16, message: impl std::fmt::Display) -> Reply {
        let body = serde_json::json!({ "error": one_line(message) }).to_string();
        Reply {
            status,
            content_type: "application/json",
            body: body.into_bytes(),
        }
    }
}

/// The metrics of a saved model against the observation.
#[derive(Debug, Clone, Serialize)]
pub struct SavedMetrics {
    /// IoU of `{G ≥ ½}` at pixel centres and the observation.
    pub iou: f64,
    /// Symmetric Hausdorff distance of F = 0 and the observation's pixel boundary, px.
    pub hausdorff: f64,
    /// Symmetric mean distance, px.
    pub mean_distance: f64,
    /// Betti numbers `[b0, b1]` of the observation.
    pub betti_observation: [usize; 2],
    /// Betti numbers `[b0, b1]` of the model's mask.
    pub betti_model: [usize; 2],
    /// Control points of the model.
    pub control_points: usize,
}

impl Viewer {
    /// The viewer of `path`: a model.json, or a folder holding one (a `neusoga run` folder);
    /// the observation is read from edt.npy beside it when there is one.
    pub fn open(path: &Path) -> Result<Viewer, CliError> {
        let model_path = if path.is_dir() {
            path.join("model.json")
        } else {
            path.to_path_buf()
        };
        let text = std::fs::read_to_string(&model_path).map_err(|e| {
            CliError::BadInput(format!(
                "cannot read {}: {}",
                model_path.display(),
                one_line(e)
            ))
        })?;
        Model::from_json(&text).map_err(|e| {
            CliError::BadInput(format!("{}: {}", model_path.display(), one_line(e)))
        })?;
        let dir = model_path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let observation = std::fs::read(dir.join("edt.npy"))
            .ok()
            .and_then(|b| artifacts::read_npy_f32(&b).ok())
            .map(|edt| edt.mapv(|d| d > 0.0));
        Ok(Viewer {
            report_path: dir.join("report.json"),
            model_path,
            observation,
        })
    }

    /// The model file edited.
    pub fn model_path(&self) -> &Path {
        &self.model_path
    }

    /// Serves the page on 127.0.0.1 until the process ends; `ready` gets the address first.
    pub fn serve(&self, opts: ViewOptions, ready: impl FnOnce(SocketAddr)) -> Result<(), CliError> {
        let addr = SocketAddr::from((Ipv4Addr::LOCALHOST, opts.port));
        let server = tiny_http::Server::http(addr)
            .map_err(|e| CliError::Runtime(format!("cannot listen on {addr}: {e}")))?;
        let bound = server
            .server_addr()
            .to_ip()
            .ok_or_else(|| CliError::Runtime("not an IP listener".into()))?;
        ready(bound);
        for request in server.incoming_requests() {
            self.answer(request, opts);
        }
        Ok(())
    }

    fn answer(&self, mut request: tiny_http::Request, opts: ViewOptions) {
        let reply = match request.body_length() {
            Some(n) if n > opts.max_request_bytes => Reply::error(
                413,
                format!(
                    "request of {n} bytes; at most {} accepted",
                    opts.max_request_bytes
                ),
            ),
            _ => {
                let mut body = Vec::new();
                let limit = opts.max_request_bytes as u64 + 1;
                match request.as_reader().take(limit).read_to_end(&mut body) {
                    Ok(n) if n as u64 >= limit => Reply::error(413, "request too large"),
                    Ok(_) => self.route(request.method(), request.url(), &body),
                    Err(e) => Reply::error(400, format!("cannot read the request: {e}")),
                }
            }
        };
        let header = tiny_http::Header::from_bytes("Content-Type", reply.content_type)
            .unwrap_or_else(|_| unreachable!("a static header"));
        let response = tiny_http::Response::from_data(reply.body)
            .with_status_code(reply.status)
            .with_header(header);
        let _ = request.respond(response);
    }

    fn route(&self, method: &tiny_http::Method, url: &str, body: &[u8]) -> Reply {
        use tiny_http::Method::{Get, Post};
        let (path, query) = url.split_once('?').unwrap_or((url, ""));
        match (method, path) {
            (Get, "/" | "/index.html") => Reply::ok("text/html; charset=utf-8", INDEX_HTML),
            (Get, "/app.js") => Reply::ok("text/javascript; charset=utf-8", APP_JS),
            (Get, "/style.css") => Reply::ok("text/css; charset=utf-8", STYLE_CSS),
            (Get, "/api/model") => self.file(&self.model_path),
            (Get, "/api/report") => self.file(&self.report_path),
            (Get, "/api/observation.png") => self.observation_png(),
            (Get, "/api/shader") => shader(query),
            (Post, "/api/save") => self.save(body),
            (_, "/" | "/index.html" | "/app.js" | "/style.css" | "/api/model" | "/api/report")
            | (_, "/api/observation.png" | "/api/shader" | "/api/save") => {
                Reply::error(405, format!("{method} is not allowed on {path}"))
            }
            _ => Reply::error(404, format!("no {path} here")),
        }
    }

    fn file(&self, path: &Path) -> Reply {
        match std::fs::read(path) {
            Ok(b) => Reply::ok("application/json", b),
            Err(e) => Reply::error(404, format!("{}: {e}", path.display())),
        }
    }

    fn observation_png(&self) -> Reply {
        let Some(mask) = &self.observation else {
            return Reply::error(404, "no observation (edt.npy) beside the model");
        };
        let (rows, cols) = mask.dim();
        let img = image::GrayImage::from_fn(cols as u32, rows as u32, |x, y| {
            image::Luma([if mask[[y as usize, x as usize]] {
                255
            } else {
                0
            }])
        });
        let mut buf = std::io::Cursor::new(Vec::new());
        match img.write_to(&mut buf, image::ImageFormat::Png) {
            Ok(()) => Reply::ok("image/png", buf.into_inner()),
            Err(e) => Reply::error(500, format!("cannot encode the observation: {e}")),
        }
    }

    /// A save: the model validated, the old file kept as `.bak`, the new one written
    /// atomically, the metrics against the observation.
    fn save(&self, body: &[u8]) -> Reply {
        let model = match std::str::from_utf8(body)
            .map_err(|e| e.to_string())
            .and_then(|t| Model::from_json(t).map_err(|e| e.to_string()))
            .and_then(|m| m.field().map(|_| m).map_err(|e| e.to_string()))
        {
            Ok(m) => m,
            Err(e) => return Reply::error(400, format!("not saved: {e}")),
        };
        if let Err(e) = self.write_with_backup(&model) {
            return Reply::error(500, format!("not saved: {e}"));
        }
        let metrics = self.measure(&model);
        let body = serde_json::json!({ "saved": self.model_path.display().to_string(), "metrics": metrics });
        Reply::ok("application/json", body.to_string())
    }

    fn write_with_backup(&self, model: &Model) -> Result<(), ArtifactError> {
        let previous = std::fs::read(&self.model_path).map_err(|source| ArtifactError::Io {
            path: self.model_path.clone(),
            source,
        })?;
        let mut bak = self.model_path.clone().into_os_string();
        bak.push(".bak");
        artifacts::write_atomic(Path::new(&bak), &previous)?;
        let mut text = model.to_json();
        text.push('\n');
        artifacts::write_atomic(&self.model_path, text.as_bytes())
    }

    /// The metrics of `model` against the observation (`None` without one).
    pub fn measure(&self, model: &Model) -> Option<SavedMetrics> {
        let obs = self.observation.as_ref()?;
        let (rows, cols) = obs.dim();
        let grid = Grid::pixel_centers(cols, rows);
        let field = model.field().ok()?;
        let mask = field.sample_mask(&grid, model.level).ok()?;
        let boundary = model.boundary(&grid).ok()?;
        let d = metrics::curve_distance(obs.view(), &boundary);
        let betti = |m: &Array2<bool>| {
            let b = neusoga_topo::label(m.view(), Connectivity::default()).betti();
            [b.b0, b.b1]
        };
        Some(SavedMetrics {
            iou: metrics::iou(obs.view(), mask.view()),
            hausdorff: d.hausdorff,
            mean_distance: d.mean,
            betti_observation: betti(obs),
            betti_model: betti(&mask),
            control_points: model
                .parts
                .iter()
                .flat_map(|p| &p.rings)
                .map(Vec::len)
                .sum(),
        })
    }
}

/// `GET /api/shader?degree=D&radius=R`.
fn shader(query: &str) -> Reply {
    let mut degree = None;
    let mut radius = None;
    for pair in query.split('&') {
        match pair.split_once('=') {
            Some(("degree", v)) => degree = v.parse::<usize>().ok(),
            Some(("radius", v)) => radius = v.parse::<f64>().ok(),
            _ => {}
        }
    }
    let (Some(d), Some(r)) = (degree, radius) else {
        return Reply::error(400, "expected ?degree=D&radius=R");
    };
    match Kernel::from_radius(d, r) {
        Ok(k) => Reply::ok(
            "text/plain; charset=utf-8",
            neusoga_areaspline::glsl_edge_texture(&k),
        ),
        Err(e) => Reply::error(400, e),
    }
}
