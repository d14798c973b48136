//! Every observation format as a pure parser of bytes: no file system, so that fuzz targets
//! and property tests can drive each one directly. Errors name the source [`MEMORY`].

use std::path::Path;

use nalgebra::Point3;
use ndarray::Array2;

use super::coco::CocoFile;
use super::mesh::{self, Mesh};
use super::points::{self, Separator};
use super::raster::{decode_image_bytes, image_to_mask};
use super::{ply, text_of, Format, ObserveError, ObserveOptions};

/// The source name of the parsers of bytes in their errors.
pub const MEMORY: &str = "<memory>";

fn memory() -> &'static Path {
    Path::new(MEMORY)
}

/// A point cloud from the bytes of a [`Format::ModelNetTxt`], [`Format::Xyz`] or
/// [`Format::Ply`] file (a PLY mesh gives its vertices).
///
/// ```
/// use neusoga_pipeline::observe::{parse_points, Format};
/// let pts = parse_points(b"0,0,0\n1,2,3,0,0,1\n", Format::ModelNetTxt)?;
/// assert_eq!(pts.len(), 2);
/// assert!(parse_points(b"1,2\n", Format::ModelNetTxt).is_err());
/// # Ok::<(), neusoga_pipeline::observe::ObserveError>(())
/// ```
pub fn parse_points(bytes: &[u8], format: Format) -> Result<Vec<Point3<f64>>, ObserveError> {
    let path = memory();
    match format {
        Format::ModelNetTxt => {
            points::parse_text_points(path, &text_of(path, bytes.to_vec())?, Separator::Comma)
        }
        Format::Xyz => {
            points::parse_text_points(path, &text_of(path, bytes.to_vec())?, Separator::Whitespace)
        }
        Format::Ply => Ok(ply::parse_ply(path, bytes)?.vertices),
        other => Err(not_a(other, "a point cloud")),
    }
}

/// A mesh from the bytes of a [`Format::Off`], [`Format::Obj`] or [`Format::Ply`] file,
/// validated (indices in range, finite vertices).
///
/// ```
/// use neusoga_pipeline::observe::{parse_mesh, Format};
/// let m = parse_mesh(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", Format::Off)?;
/// assert_eq!((m.vertices.len(), m.triangles.len()), (3, 1));
/// assert!(parse_mesh(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", Format::Off).is_err());
/// # Ok::<(), neusoga_pipeline::observe::ObserveError>(())
/// ```
pub fn parse_mesh(bytes: &[u8], format: Format) -> Result<Mesh, ObserveError> {
    let path = memory();
    let mesh = match format {
        Format::Off => mesh::parse_off(path, &text_of(path, bytes.to_vec())?)?,
        Format::Obj => mesh::parse_obj(path, &text_of(path, bytes.to_vec())?)?,
        Format::Ply => ply::parse_ply(path, bytes)?,
        other => return Err(not_a(other, "a mesh")),
    };
    mesh.validate(path)?;
    Ok(mesh)
}

/// A COCO instances file from its bytes, every annotation kept.
///
/// ```
/// use neusoga_pipeline::observe::parse_coco;
/// let json = br#"{"images": [{"id": 1, "width": 4, "height": 3}], "categories": [],
///   "annotations": [{"id": 7, "image_id": 1, "category_id": 1,
///                    "segmentation": [[0, 0, 4, 0, 4, 3]]}]}"#;
/// let coco = parse_coco(json)?;
/// assert_eq!(coco.annotations.len(), 1);
/// let mask = coco.mask("<memory>".as_ref(), &coco.annotations[0])?;
/// assert_eq!(mask.dim(), (3, 4));
/// assert!(parse_coco(br#"{"images": []}"#).is_err()); // no annotations
/// # Ok::<(), neusoga_pipeline::observe::ObserveError>(())
/// ```
pub fn parse_coco(bytes: &[u8]) -> Result<CocoFile, ObserveError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(ObserveError::Empty {
            path: memory().to_path_buf(),
            expected: "a COCO instances JSON object".into(),
        });
    }
    CocoFile::from_bytes(memory(), bytes)
}

/// A mask from the bytes of a mask image, under `opts`' threshold, alpha, inversion and size
/// limits ([`super::load_mask_image`]).
pub fn parse_mask_image(bytes: &[u8], opts: &ObserveOptions) -> Result<Array2<bool>, ObserveError> {
    Ok(image_to_mask(
        &decode_image_bytes(memory(), bytes, opts)?,
        opts,
    ))
}

/// The error for a format that does not hold what was asked for.
fn not_a(format: Format, what: &str) -> ObserveError {
    ObserveError::InvalidOption {
        option: "format".into(),
        message: format!("{format:?} does not hold {what}"),
    }
}
