//! Mask and RGB images, decoded with memory limits.

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageError, ImageReader, RgbImage};
use ndarray::Array2;

use super::error::{io_error, one_line, ObserveError};
use super::ObserveOptions;

fn too_large(path: &Path, w: u64, h: u64, limit: String, option: &str) -> ObserveError {
    ObserveError::ImageTooLarge {
        path: path.to_path_buf(),
        width: w,
        height: h,
        limit,
        option: option.into(),
    }
}

fn map_image_error(
    path: &Path,
    e: ImageError,
    dims: (u64, u64),
    opts: &ObserveOptions,
) -> ObserveError {
    match e {
        ImageError::Limits(l) => too_large(
            path,
            dims.0,
            dims.1,
            format!(
                "{} bytes of decoder memory ({})",
                opts.max_image_bytes,
                one_line(&l.to_string())
            ),
            "max_image_bytes",
        ),
        ImageError::IoError(io) => ObserveError::Image {
            path: path.to_path_buf(),
            message: format!(
                "the data ends early or cannot be read ({})",
                one_line(&io.to_string())
            ),
        },
        other => ObserveError::Image {
            path: path.to_path_buf(),
            message: readable(&one_line(&other.to_string())),
        },
    }
}

/// A decoder's message without the debug structs some decoders print: the PNG decoder's
/// `ChunkType { type: IHDR, critical: true, … }` becomes `IHDR`.
fn readable(message: &str) -> String {
    const CHUNK: &str = "ChunkType { type: ";
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(at) = rest.find(CHUNK) {
        out.push_str(&rest[..at]);
        let after = &rest[at + CHUNK.len()..];
        let (Some(comma), Some(close)) = (after.find(','), after.find('}')) else {
            out.push_str(&rest[at..]);
            return out;
        };
        out.push_str(&after[..comma.min(close)]);
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    out
}

/// Decodes an image file, refusing images larger than `opts.max_image_side` per side,
/// `opts.max_pixels` in total, or needing more than `opts.max_image_bytes` of decoder
/// memory. The header is checked before any pixel memory is allocated.
pub fn decode_image(path: &Path, opts: &ObserveOptions) -> Result<DynamicImage, ObserveError> {
    let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
    decode_image_bytes(path, &bytes, opts)
}

/// [`decode_image`] of the bytes of an image file; `path` names the source in errors (its
/// extension is the format's last resort when the bytes have no known signature).
pub fn decode_image_bytes(
    path: &Path,
    bytes: &[u8],
    opts: &ObserveOptions,
) -> Result<DynamicImage, ObserveError> {
    if bytes.is_empty() {
        return Err(ObserveError::Empty {
            path: path.to_path_buf(),
            expected: "an image".into(),
        });
    }
    let reader = |limited: bool| -> Result<ImageReader<Cursor<&[u8]>>, ObserveError> {
        let mut r = ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| io_error(path, e))?;
        if r.format().is_none() {
            if let Ok(f) = image::ImageFormat::from_path(path) {
                r.set_format(f);
            }
        }
        if r.format().is_none() {
            return Err(ObserveError::Image {
                path: path.to_path_buf(),
                message: "unrecognised image format: the file starts with no known signature"
                    .into(),
            });
        }
        if limited {
            let mut limits = image::Limits::default();
            limits.max_image_width = Some(opts.max_image_side);
            limits.max_image_height = Some(opts.max_image_side);
            limits.max_alloc = Some(opts.max_image_bytes);
            r.limits(limits);
        } else {
            // Reading the header allocates no pixel memory.
            r.no_limits();
        }
        Ok(r)
    };
    let (w, h) = reader(false)?
        .into_dimensions()
        .map_err(|e| map_image_error(path, e, (0, 0), opts))?;
    let dims = (w as u64, h as u64);
    if w > opts.max_image_side || h > opts.max_image_side {
        return Err(too_large(
            path,
            dims.0,
            dims.1,
            format!("{} pixels per side", opts.max_image_side),
            "max_image_side",
        ));
    }
    if dims.0 * dims.1 > opts.max_pixels {
        return Err(too_large(
            path,
            dims.0,
            dims.1,
            format!("{} pixels", opts.max_pixels),
            "max_pixels",
        ));
    }
    if w == 0 || h == 0 {
        return Err(ObserveError::Image {
            path: path.to_path_buf(),
            message: format!("the image is {w}x{h}; expected at least one pixel"),
        });
    }
    reader(true)?
        .decode()
        .map_err(|e| map_image_error(path, e, dims, opts))
}

/// Turns a decoded image into a mask: where the image has an alpha channel that is not
/// uniformly opaque (and `opts.use_alpha`), the object is `alpha > threshold`; otherwise it is
/// `luma > threshold` (white object on black). `opts.invert` flips the result.
pub fn image_to_mask(img: &DynamicImage, opts: &ObserveOptions) -> Array2<bool> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let t = opts.threshold;
    let mut mask = if opts.use_alpha && img.color().has_alpha() {
        let la = img.to_luma_alpha8();
        if la.pixels().any(|p| p.0[1] < 255) {
            Array2::from_shape_fn((h, w), |(r, c)| la.get_pixel(c as u32, r as u32).0[1] > t)
        } else {
            Array2::from_shape_fn((h, w), |(r, c)| la.get_pixel(c as u32, r as u32).0[0] > t)
        }
    } else {
        let l = img.to_luma8();
        Array2::from_shape_fn((h, w), |(r, c)| l.get_pixel(c as u32, r as u32).0[0] > t)
    };
    if opts.invert {
        mask.mapv_inplace(|v| !v);
    }
    mask
}

/// Loads a mask image (see [`image_to_mask`]).
pub fn load_mask_image(path: &Path, opts: &ObserveOptions) -> Result<Array2<bool>, ObserveError> {
    super::check_regular_file(path)?;
    let img = decode_image(path, opts)?;
    Ok(image_to_mask(&img, opts))
}

/// Loads an RGB image (with the same limits), e.g. the photograph SAM segments.
pub fn load_rgb_image(path: &Path, opts: &ObserveOptions) -> Result<RgbImage, ObserveError> {
    Ok(decode_image(path, opts)?.to_rgb8())
}
