//! Observations (layer O): masks, images, point clouds, meshes and COCO annotations turned into
//! binary masks with a pixel → world [`Frame`].
//!
//! [`load`] picks the format from the file extension (or [`ObserveOptions::format`]) and returns
//! one [`Observation`] per view (3-D inputs) or per selected object (COCO "every instance").
//!
//! # Inputs
//!
//! | format | extensions | what becomes the mask |
//! |---|---|---|
//! | mask image | png jpg jpeg bmp gif tif tiff webp pgm pbm ppm pnm | `luma > threshold`, or `alpha > threshold` when an alpha channel is present and not uniformly opaque; `invert` flips |
//! | ModelNet40 cloud | txt | `x,y,z[,nx,ny,nz]` per line (commas; whitespace also accepted) |
//! | XYZ cloud | xyz | `x y z ...` per line (whitespace) |
//! | PLY cloud / mesh | ply | ASCII, binary little- or big-endian; `vertex` x/y/z of any numeric type; a `face` element with a vertex-index list makes it a mesh |
//! | OFF mesh | off | ModelNet40's quirks: header glued to the counts (`OFF1234 5678 0`), CRLF, comments, polygons (fan-triangulated), duplicated vertices |
//! | OBJ mesh | obj | `v` and `f` (`a`, `a/b`, `a//c`, `a/b/c`, negative indices) |
//! | COCO | json | `instances_*.json`: polygons, uncompressed and compressed RLE; selection by [`CocoSelection`] |
//!
//! An RGB image can be attached to any raster observation with [`ObserveOptions::image`] (for
//! SAM); its size must equal the mask's.
//!
//! # Projection (3-D inputs)
//!
//! The data is normalised to the unit ball ([`Normalization`]: centre of the bounding box,
//! scale = largest distance from it), projected orthographically onto the view's plane
//! ([`View::basis`]: `u` right, `v` up), and placed on a square `resolution × resolution` canvas
//! keeping the aspect ratio: with the default [`Fit::Bounds`] the projected bounding box is
//! centred and its longer side spans `resolution · (1 − 2·margin)` pixels (default margin 5 %
//! per side, so 26 px at 512²). See [`Projection`].
//!
//! The frame maps pixels to the input's own units along `u` and `v` (y up), so it flips
//! orientation; for ModelNet40 `.txt` clouds these are the normalised coordinates.
//!
//! Meshes are rasterised as filled triangles tested at pixel centres: the exact silhouette
//! ([`fill_triangle`]).
//!
//! # Point clouds: splat and closing rule
//!
//! Each point sets the pixel it falls in. The *spacing* `δ` is the
//! [`PointOptions::spacing_quantile`] (default 0.9) of the 3-D nearest-neighbour distances
//! (coincident duplicates skipped; at most 4096 query points) converted to pixels. Then, with
//! Euclidean discs on the exact EDT:
//!
//! * splat radius `s = splat_factor · δ` (default factor 0, clamped to `[0, resolution/4]`):
//!   rim samples of a surface project densely onto the true silhouette, so growing them
//!   would overshoot it;
//! * closing radius `r = closing_factor · δ` (default factor 2, clamped to
//!   `[1, resolution/4]`): a surface sampled every `δ` (ModelNet40 samples are random, so the
//!   largest empty discs are a few spacings wide) becomes solid, while gaps wider than `2r`
//!   (the slats of a chair back, a bicycle frame) stay open;
//! * hole radius `ρ = hole_factor · δ` (default factor 3): after the closing, enclosed
//!   background components whose inscribed radius (largest EDT inside the component) is at
//!   most `ρ` are sampling gaps and are filled ([`fill_small_holes`]); real holes are wider.
//!
//! The mask is `{EDT(D) > r}` with `D = {EDT(¬seeds) ≤ s + r}` (dilate by `s + r`, erode by `r`),
//! then the small holes are filled. All radii can be fixed in pixels
//! ([`PointOptions::splat_radius`], [`PointOptions::closing_radius`],
//! [`PointOptions::hole_radius`]). Measured on ModelNet40 `airplane_0001`: the cloud's masks
//! agree with the mesh's exact silhouettes with IoU 0.907 (front) and 0.967 (top) at 512².
//!
//! # Other frames
//!
//! Mask images and COCO annotations keep pixel coordinates: their frame is the identity.
//!
//! # Errors
//!
//! Every failure is an [`ObserveError`] whose message is one line naming the file, the line,
//! byte offset or field, and what was expected. Nothing panics on user data; headers are never
//! trusted for allocation sizes, and images are decoded with [`image::Limits`].

mod coco;
mod error;
mod frame;
mod mesh;
mod outliers;
mod parse;
mod ply;
mod points;
mod project;
mod raster;

use std::path::{Path, PathBuf};

use image::RgbImage;
use nalgebra::Point3;
use ndarray::Array2;

pub use coco::{
    decode_rle, encode_rle, rasterize_polygons, rle_from_string, rle_to_string, CocoAnnotation,
    CocoCategory, CocoFile, CocoImage, CocoSegmentation,
};
pub use error::ObserveError;
pub use frame::{Frame, View};
pub use mesh::Mesh;
pub use outliers::{outlier_warning, trim_points, OUTLIER_FACTOR, OUTLIER_SHARE};
pub use parse::{parse_coco, parse_mask_image, parse_mesh, parse_points, MEMORY};
pub use project::{
    close_mask, fill_small_holes, fill_triangle, nearest_neighbor_distances, project_mesh,
    project_points, project_points_with_radii, rasterize_triangles, Normalization, Projection,
    SplatRadii,
};
pub use raster::{
    decode_image, decode_image_bytes, image_to_mask, load_mask_image, load_rgb_image,
};

/// One observation: a binary mask, optionally the RGB image it came from, and its frame.
#[derive(Clone, Debug)]
pub struct Observation {
    /// The object mask, `[row, col]`, `true` = object.
    pub mask: Array2<bool>,
    /// The RGB image of the same size (COCO photographs, [`ObserveOptions::image`]).
    pub image: Option<RgbImage>,
    /// Pixel → world map.
    pub frame: Frame,
    /// Where it came from (the file path, with `#ann=ID` etc. for COCO selections).
    pub source: String,
    /// The view (`xy`, `xz`, `yz`, `d1,1,1`) for 3-D inputs, `image` for rasters, `coco` for
    /// annotations.
    pub view: String,
    /// Size of the input: points of a cloud, vertices of a mesh, polygon vertices of a COCO
    /// polygon annotation, boundary pixels of a mask image or RLE.
    pub input_points: usize,
    /// What loading it did that its user may not expect (far points, trimmed points).
    pub warnings: Vec<crate::Warning>,
}

impl Observation {
    /// An observation of `mask` alone, as [`load`] makes of a mask image: no image, the
    /// identity frame (pixel units), view `image`, and `input_points` the mask's
    /// [`boundary_pixel_count`](crate::metrics::boundary_pixel_count).
    ///
    /// ```
    /// use ndarray::Array2;
    /// use neusoga_pipeline::{metrics::boundary_pixel_count, observe::Observation};
    ///
    /// let square = Array2::from_shape_fn((32, 32), |(r, c)| (8..24).contains(&r) && (8..24).contains(&c));
    /// let obs = Observation::from_mask(square, "square");
    /// assert_eq!((obs.source.as_str(), obs.view.as_str()), ("square", "image"));
    /// assert_eq!(obs.input_points, boundary_pixel_count(obs.mask.view())); // the outline's 60
    /// assert_eq!(obs.input_points, 60);
    /// ```
    pub fn from_mask(mask: Array2<bool>, source: impl Into<String>) -> Self {
        Self {
            input_points: crate::metrics::boundary_pixel_count(mask.view()),
            warnings: Vec::new(),
            mask,
            image: None,
            frame: Frame::identity(),
            source: source.into(),
            view: "image".into(),
        }
    }
}

/// An input format (normally chosen from the file extension).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A mask image in any format the `image` crate reads.
    MaskImage,
    /// ModelNet40 `.txt` point cloud (`x,y,z[,nx,ny,nz]`).
    ModelNetTxt,
    /// `.xyz` point cloud (whitespace separated).
    Xyz,
    /// `.ply` point cloud or mesh.
    Ply,
    /// `.off` mesh.
    Off,
    /// `.obj` mesh.
    Obj,
    /// COCO `instances_*.json`.
    Coco,
}

impl Format {
    /// The format for a file extension (case-insensitive), or `None`.
    pub fn from_extension(ext: &str) -> Option<Format> {
        Some(match ext.to_ascii_lowercase().as_str() {
            "png" | "jpg" | "jpeg" | "bmp" | "gif" | "tif" | "tiff" | "webp" | "pgm" | "pbm"
            | "ppm" | "pnm" => Format::MaskImage,
            "txt" => Format::ModelNetTxt,
            "xyz" => Format::Xyz,
            "ply" => Format::Ply,
            "off" => Format::Off,
            "obj" => Format::Obj,
            "json" => Format::Coco,
            _ => return None,
        })
    }

    /// The format of a path, from its extension.
    pub fn from_path(path: &Path) -> Result<Format, ObserveError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        Format::from_extension(&ext).ok_or_else(|| ObserveError::UnknownFormat {
            path: path.to_path_buf(),
            extension: ext,
        })
    }
}

/// How the projected data is placed on the canvas.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fit {
    /// Centre the projected bounding box; its longer side spans the canvas minus the margins
    /// (default: every view uses the full resolution).
    #[default]
    Bounds,
    /// Centre the unit disc of the normalised data; it spans the canvas minus the margins (the
    /// same scale in every view).
    UnitSphere,
}

/// How a COCO annotation file is narrowed to objects.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum CocoSelection {
    /// No selection: loading a COCO file is an error that says how to select.
    #[default]
    None,
    /// One annotation by its `id` (`--ann-id ID`).
    Annotation(u64),
    /// The annotations of one image (`--image-id ID`), optionally of one category
    /// (`--category NAME`, the category's `name`), merged into one mask or only the largest.
    Image {
        /// The image's `id`.
        image_id: u64,
        /// A category name; `None` = every category.
        category: Option<String>,
        /// Union of all matching instances, or only the largest.
        instances: Instances,
    },
    /// Every instance of a category across the file, one observation each (in file order, at
    /// most `limit` of them, `None` = all).
    Category {
        /// The category's `name`.
        name: String,
        /// The most observations to return.
        limit: Option<usize>,
    },
}

/// Which of several matching COCO instances make the mask.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Instances {
    /// The union of all of them (default).
    #[default]
    All,
    /// The one with the largest mask area.
    Largest,
}

/// How point clouds become solid silhouettes (see the module documentation for the rule).
/// Build with [`Default`] (also [`PointOptions::DEFAULT`]) and the `with_*` builder methods.
#[derive(Clone, Debug, PartialEq)]
pub struct PointOptions {
    /// Quantile of the 3-D nearest-neighbour distances taken as the point spacing δ, in
    /// `[0, 1]`. Default: 0.9.
    pub spacing_quantile: f64,
    /// Splat radius = `splat_factor · δ` (px). Default: 0.0.
    pub splat_factor: f64,
    /// Closing radius = `closing_factor · δ` (px, at least 1). Default: 2.0.
    pub closing_factor: f64,
    /// Enclosed holes with an inscribed radius up to `hole_factor · δ` (px) are filled; 0
    /// disables. Default: 3.0.
    pub hole_factor: f64,
    /// A fixed hole radius in pixels instead of the rule (finite, `>= 0`). Default: `None`.
    pub hole_radius: Option<f64>,
    /// A fixed splat radius in pixels instead of the rule (finite, `>= 0`). Default: `None`.
    pub splat_radius: Option<f64>,
    /// A fixed closing radius in pixels instead of the rule (finite, `>= 0`). Default: `None`.
    pub closing_radius: Option<f64>,
    /// Leave out the `⌈trim·n⌉` of the `n` points farthest from the per-axis median before
    /// the canvas is fitted (outliers that would shrink the rest to a few pixels), in
    /// `[0, 0.5)`; reported as [`crate::Warning::Trimmed`]. Default: 0 (every point).
    pub trim: f64,
}

impl PointOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        spacing_quantile: 0.9,
        splat_factor: 0.0,
        closing_factor: 2.0,
        hole_factor: 3.0,
        hole_radius: None,
        splat_radius: None,
        closing_radius: None,
        trim: 0.0,
    };

    /// Sets [`PointOptions::spacing_quantile`].
    pub fn with_spacing_quantile(mut self, value: f64) -> Self {
        self.spacing_quantile = value;
        self
    }

    /// Sets [`PointOptions::splat_factor`].
    pub fn with_splat_factor(mut self, value: f64) -> Self {
        self.splat_factor = value;
        self
    }

    /// Sets [`PointOptions::closing_factor`].
    pub fn with_closing_factor(mut self, value: f64) -> Self {
        self.closing_factor = value;
        self
    }

    /// Sets [`PointOptions::hole_factor`].
    pub fn with_hole_factor(mut self, value: f64) -> Self {
        self.hole_factor = value;
        self
    }

    /// Sets [`PointOptions::hole_radius`].
    pub fn with_hole_radius(mut self, value: Option<f64>) -> Self {
        self.hole_radius = value;
        self
    }

    /// Sets [`PointOptions::splat_radius`].
    pub fn with_splat_radius(mut self, value: Option<f64>) -> Self {
        self.splat_radius = value;
        self
    }

    /// Sets [`PointOptions::trim`].
    pub fn with_trim(mut self, value: f64) -> Self {
        self.trim = value;
        self
    }

    /// Sets [`PointOptions::closing_radius`].
    pub fn with_closing_radius(mut self, value: Option<f64>) -> Self {
        self.closing_radius = value;
        self
    }

    /// Checks the ranges the point-cloud projection refuses: the fixed radii finite and
    /// `>= 0`, `spacing_quantile` in `[0, 1]`, `trim` in `[0, 0.5)` (the same errors as
    /// [`load`] of a point cloud).
    pub fn validate(&self) -> Result<(), ObserveError> {
        for (name, v) in [
            ("points.splat_radius", self.splat_radius),
            ("points.closing_radius", self.closing_radius),
            ("points.hole_radius", self.hole_radius),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(ObserveError::InvalidOption {
                        option: name.into(),
                        message: format!("expected a finite radius >= 0 px, found {v}"),
                    });
                }
            }
        }
        if !(self.spacing_quantile.is_finite() && (0.0..=1.0).contains(&self.spacing_quantile)) {
            return Err(ObserveError::InvalidOption {
                option: "points.spacing_quantile".into(),
                message: format!("expected 0..=1, found {}", self.spacing_quantile),
            });
        }
        if !(self.trim.is_finite() && (0.0..0.5).contains(&self.trim)) {
            return Err(ObserveError::InvalidOption {
                option: "points.trim".into(),
                message: format!(
                    "expected a fraction of the points in [0, 0.5), found {}",
                    crate::pipeline::short_number(self.trim)
                ),
            });
        }
        Ok(())
    }
}

impl Default for PointOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The default pixel budget of an observation, [`ObserveOptions::max_pixels`]: 64 Mi
/// (67 108 864 = 8192²). A run of that size peaks at about 30 bytes per pixel, 2 GB
/// (`docs/performance.md`).
pub const MAX_PIXELS: u64 = 1 << 26;

/// Options of [`load`]. Every field has a documented default ([`Default`]); build with it and
/// the `with_*` builder methods. (No `DEFAULT` constant: the default `views` is a non-empty
/// `Vec`, which a constant cannot hold.)
#[derive(Clone, Debug, PartialEq)]
pub struct ObserveOptions {
    /// Canvas side in pixels for 3-D inputs, in `1..=32768`. Default: 512.
    pub resolution: usize,
    /// Views for 3-D inputs, one observation each. Default: `[View::Xy]`.
    pub views: Vec<View>,
    /// Margin on each side of the canvas as a fraction of `resolution`, in `[0, 0.5)`.
    /// Default: 0.05.
    pub margin: f64,
    /// How the projection is placed on the canvas. Default: [`Fit::Bounds`].
    pub fit: Fit,
    /// Mask images: a pixel is object when its luma (or alpha) is `> threshold`. Default: 127.
    pub threshold: u8,
    /// Mask images: use the alpha channel when there is one that is not uniformly opaque.
    /// Default: `true`.
    pub use_alpha: bool,
    /// Flip object and background of mask images. Default: `false`.
    pub invert: bool,
    /// Point-cloud splatting and closing. Default: [`PointOptions::DEFAULT`].
    pub points: PointOptions,
    /// COCO selection. Default: [`CocoSelection::None`].
    pub coco: CocoSelection,
    /// An RGB image to attach (same size as the mask). For COCO this may also be a directory,
    /// then the annotation's `file_name` is looked up in it. Default: `None`.
    pub image: Option<PathBuf>,
    /// Force a format instead of guessing from the extension. Default: `None`.
    pub format: Option<Format>,
    /// Largest accepted image side in pixels (checked from the header). Default: 16384.
    pub max_image_side: u32,
    /// The pixel budget of every observation: mask images (checked from the header), COCO
    /// canvases (the image entry's width × height) and 3-D canvases (`resolution²`). Default:
    /// [`MAX_PIXELS`].
    pub max_pixels: u64,
    /// Largest decoder allocation in bytes ([`image::Limits::max_alloc`]). Default: 1 GiB
    /// (1 073 741 824).
    pub max_image_bytes: u64,
}

impl Default for ObserveOptions {
    fn default() -> Self {
        ObserveOptions {
            resolution: 512,
            views: vec![View::Xy],
            margin: 0.05,
            fit: Fit::Bounds,
            threshold: 127,
            use_alpha: true,
            invert: false,
            points: PointOptions::default(),
            coco: CocoSelection::None,
            image: None,
            format: None,
            max_image_side: 16384,
            max_pixels: MAX_PIXELS,
            max_image_bytes: 1 << 30,
        }
    }
}

impl ObserveOptions {
    /// Sets [`ObserveOptions::resolution`].
    pub fn with_resolution(mut self, value: usize) -> Self {
        self.resolution = value;
        self
    }

    /// Sets [`ObserveOptions::views`].
    pub fn with_views(mut self, value: Vec<View>) -> Self {
        self.views = value;
        self
    }

    /// Sets [`ObserveOptions::margin`].
    pub fn with_margin(mut self, value: f64) -> Self {
        self.margin = value;
        self
    }

    /// Sets [`ObserveOptions::fit`].
    pub fn with_fit(mut self, value: Fit) -> Self {
        self.fit = value;
        self
    }

    /// Sets [`ObserveOptions::threshold`].
    pub fn with_threshold(mut self, value: u8) -> Self {
        self.threshold = value;
        self
    }

    /// Sets [`ObserveOptions::use_alpha`].
    pub fn with_use_alpha(mut self, value: bool) -> Self {
        self.use_alpha = value;
        self
    }

    /// Sets [`ObserveOptions::invert`].
    pub fn with_invert(mut self, value: bool) -> Self {
        self.invert = value;
        self
    }

    /// Sets [`ObserveOptions::points`].
    pub fn with_points(mut self, value: PointOptions) -> Self {
        self.points = value;
        self
    }

    /// Sets [`ObserveOptions::coco`].
    pub fn with_coco(mut self, value: CocoSelection) -> Self {
        self.coco = value;
        self
    }

    /// Sets [`ObserveOptions::image`].
    pub fn with_image(mut self, value: Option<PathBuf>) -> Self {
        self.image = value;
        self
    }

    /// Sets [`ObserveOptions::format`].
    pub fn with_format(mut self, value: Option<Format>) -> Self {
        self.format = value;
        self
    }

    /// Sets [`ObserveOptions::max_image_side`].
    pub fn with_max_image_side(mut self, value: u32) -> Self {
        self.max_image_side = value;
        self
    }

    /// Sets [`ObserveOptions::max_pixels`].
    pub fn with_max_pixels(mut self, value: u64) -> Self {
        self.max_pixels = value;
        self
    }

    /// Sets [`ObserveOptions::max_image_bytes`].
    pub fn with_max_image_bytes(mut self, value: u64) -> Self {
        self.max_image_bytes = value;
        self
    }

    /// Checks the ranges the 3-D projection refuses: `resolution` in `1..=32768` with
    /// `resolution²` within [`ObserveOptions::max_pixels`], `margin` in `[0, 0.5)`, and
    /// [`PointOptions::validate`] (the same errors as [`load`] of a point cloud or mesh).
    pub fn validate(&self) -> Result<(), ObserveError> {
        project::check_canvas(self.resolution, self.margin)?;
        project::check_canvas_pixels(self.resolution, self.max_pixels)?;
        self.points.validate()
    }
}

/// Reads a whole text file (UTF-8; invalid bytes become U+FFFD and then fail to parse as
/// numbers).
/// Refuses what is not a regular file before it is opened: a folder, and a FIFO (whose read
/// would wait for a writer forever), socket or device.
pub(crate) fn check_regular_file(path: &Path) -> Result<(), ObserveError> {
    let meta = std::fs::metadata(path).map_err(|e| error::io_error(path, e))?;
    if meta.is_file() {
        return Ok(());
    }
    let kind = if meta.is_dir() {
        "a directory"
    } else {
        file_kind(&meta)
    };
    Err(ObserveError::NotAFile {
        path: path.to_path_buf(),
        kind,
    })
}

#[cfg(unix)]
fn file_kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_block_device() || t.is_char_device() {
        "a device"
    } else {
        "not a regular file"
    }
}

#[cfg(not(unix))]
fn file_kind(_meta: &std::fs::Metadata) -> &'static str {
    "not a regular file"
}

fn read_text(path: &Path) -> Result<String, ObserveError> {
    let bytes = std::fs::read(path).map_err(|e| error::io_error(path, e))?;
    text_of(path, bytes)
}

/// The text of a file's bytes (UTF-8; invalid bytes become U+FFFD); [`ObserveError::Empty`]
/// when they are only white space.
fn text_of(path: &Path, bytes: Vec<u8>) -> Result<String, ObserveError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(ObserveError::Empty {
            path: path.to_path_buf(),
            expected: "data".into(),
        });
    }
    Ok(match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
    })
}

/// Loads a point cloud (`.txt`, `.xyz`, `.ply`; a PLY mesh gives its vertices).
pub fn load_points(path: &Path) -> Result<Vec<Point3<f64>>, ObserveError> {
    check_regular_file(path)?;
    match Format::from_path(path)? {
        Format::ModelNetTxt => {
            points::parse_text_points(path, &read_text(path)?, points::Separator::Comma)
        }
        Format::Xyz => {
            points::parse_text_points(path, &read_text(path)?, points::Separator::Whitespace)
        }
        Format::Ply => Ok(ply::load_ply(path)?.vertices),
        _ => Err(ObserveError::UnknownFormat {
            path: path.to_path_buf(),
            extension: path
                .extension()
                .map(|e| e.to_string_lossy().into_owned())
                .unwrap_or_default(),
        }),
    }
}

/// Loads a mesh (`.off`, `.obj`, or a `.ply` with faces).
pub fn load_mesh(path: &Path) -> Result<Mesh, ObserveError> {
    check_regular_file(path)?;
    let mesh = match Format::from_path(path)? {
        Format::Off => mesh::parse_off(path, &read_text(path)?)?,
        Format::Obj => mesh::parse_obj(path, &read_text(path)?)?,
        Format::Ply => ply::load_ply(path)?,
        _ => {
            return Err(ObserveError::UnknownFormat {
                path: path.to_path_buf(),
                extension: path
                    .extension()
                    .map(|e| e.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            })
        }
    };
    mesh.validate(path)?;
    Ok(mesh)
}

fn views_or_default(opts: &ObserveOptions) -> Vec<View> {
    if opts.views.is_empty() {
        vec![View::Xy]
    } else {
        opts.views.clone()
    }
}

/// Attaches `opts.image` (when set and not a directory) to a raster observation.
fn attach_image(obs: &mut Observation, opts: &ObserveOptions) -> Result<(), ObserveError> {
    if let Some(p) = &opts.image {
        if p.is_dir() {
            return Ok(());
        }
        let img = load_rgb_image(p, opts)?;
        let (h, w) = obs.mask.dim();
        if img.width() as usize != w || img.height() as usize != h {
            return Err(ObserveError::InvalidOption {
                option: "image".into(),
                message: format!(
                    "{} is {}x{} but the mask {} is {w}x{h}; expected the same size",
                    p.display(),
                    img.width(),
                    img.height(),
                    obs.source
                ),
            });
        }
        obs.image = Some(img);
    }
    Ok(())
}

/// Loads a file as observations: one per view for point clouds and meshes, one for a mask
/// image, one or more for a COCO selection. See the module documentation.
pub fn load(path: &Path, opts: &ObserveOptions) -> Result<Vec<Observation>, ObserveError> {
    check_regular_file(path)?;
    let format = match opts.format {
        Some(f) => f,
        None => Format::from_path(path)?,
    };
    let source = path.display().to_string();
    match format {
        Format::MaskImage => {
            let mut obs = Observation::from_mask(load_mask_image(path, opts)?, source);
            attach_image(&mut obs, opts)?;
            Ok(vec![obs])
        }
        Format::ModelNetTxt | Format::Xyz => {
            let sep = if format == Format::Xyz {
                points::Separator::Whitespace
            } else {
                points::Separator::Comma
            };
            let pts = points::parse_text_points(path, &read_text(path)?, sep)?;
            views_or_default(opts)
                .iter()
                .map(|v| project_points(&pts, v, opts, &source))
                .collect()
        }
        Format::Ply => {
            let mesh = ply::load_ply(path)?;
            if mesh.triangles.is_empty() {
                views_or_default(opts)
                    .iter()
                    .map(|v| project_points(&mesh.vertices, v, opts, &source))
                    .collect()
            } else {
                views_or_default(opts)
                    .iter()
                    .map(|v| project_mesh(&mesh, v, opts, &source))
                    .collect()
            }
        }
        Format::Off | Format::Obj => {
            let text = read_text(path)?;
            let mesh = if format == Format::Off {
                mesh::parse_off(path, &text)?
            } else {
                mesh::parse_obj(path, &text)?
            };
            views_or_default(opts)
                .iter()
                .map(|v| project_mesh(&mesh, v, opts, &source))
                .collect()
        }
        Format::Coco => coco::load_coco(path, opts),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_defaults_builders_and_validation() {
        assert_eq!(PointOptions::DEFAULT, PointOptions::default());
        let p = PointOptions::DEFAULT
            .with_closing_factor(1.5)
            .with_hole_radius(Some(4.0));
        assert_eq!(p.closing_factor, 1.5);
        assert_eq!(p.hole_radius, Some(4.0));
        assert!(p.validate().is_ok());
        assert!(PointOptions::DEFAULT
            .with_spacing_quantile(1.5)
            .validate()
            .is_err());
        assert!(PointOptions::DEFAULT
            .with_splat_radius(Some(-1.0))
            .validate()
            .is_err());

        let o = ObserveOptions::default()
            .with_resolution(256)
            .with_views(View::PRINCIPAL.to_vec())
            .with_invert(true)
            .with_points(p.clone());
        assert_eq!(o.resolution, 256);
        assert_eq!(o.views, View::PRINCIPAL.to_vec());
        assert!(o.invert);
        assert_eq!(o.points, p);
        assert_eq!(o.margin, ObserveOptions::default().margin);
        assert!(o.validate().is_ok());
        assert!(ObserveOptions::default()
            .with_margin(0.5)
            .validate()
            .is_err());
        assert!(ObserveOptions::default()
            .with_resolution(0)
            .validate()
            .is_err());
    }
}
