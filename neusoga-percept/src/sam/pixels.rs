//! SAM's image side: the mask rendered when a scene has no image, the encoder's pre-processing
//! and the decoder logits' post-processing.

use super::*;
use ::image;

/// Renders a mask white on black (the image SAM sees when a scene has none).
pub fn render_mask(mask: ArrayView2<'_, bool>) -> RgbImage {
    let (rows, cols) = mask.dim();
    let mut img = RgbImage::new(cols as u32, rows as u32);
    for ((r, c), &b) in mask.indexed_iter() {
        if b {
            img.put_pixel(c as u32, r as u32, image::Rgb([255, 255, 255]));
        }
    }
    img
}

/// Standard SAM pre-processing: resize the longest side to `size` (bilinear), normalise, pad.
///
/// Returns the `[1, 3, size, size]` tensor and the resized (width, height) before padding.
pub fn preprocess(
    image: &RgbImage,
    size: usize,
) -> Result<(Array4<f32>, (usize, usize)), PerceptError> {
    let (w, h) = (image.width() as usize, image.height() as usize);
    if w == 0 || h == 0 || size == 0 {
        return Err(PerceptError::EmptyMask { rows: h, cols: w });
    }
    let scale = size as f64 / w.max(h) as f64;
    let rw = ((w as f64 * scale + 0.5) as usize).clamp(1, size);
    let rh = ((h as f64 * scale + 0.5) as usize).clamp(1, size);
    let resized;
    let img = if (rw, rh) == (w, h) {
        image
    } else {
        resized = image::imageops::resize(
            image,
            rw as u32,
            rh as u32,
            image::imageops::FilterType::Triangle,
        );
        &resized
    };
    let mut t = Array4::<f32>::zeros((1, 3, size, size));
    for (x, y, px) in img.enumerate_pixels() {
        for ch in 0..3 {
            t[[0, ch, y as usize, x as usize]] =
                (f32::from(px.0[ch]) - PIXEL_MEAN[ch]) / PIXEL_STD[ch];
        }
    }
    Ok((t, (rw, rh)))
}

/// Decoder logits at the original size, resampled bilinearly when they are not (they are then
/// taken to cover the padded `S × S` frame).
pub(super) fn postprocess(logits: ArrayView2<'_, f32>, e: &Embedding) -> Array2<f32> {
    let (lh, lw) = logits.dim();
    if (lh, lw) == (e.height, e.width) {
        return logits.to_owned();
    }
    let (rw, rh) = e.resized;
    let sx = rw as f64 / e.width as f64;
    let sy = rh as f64 / e.height as f64;
    let fx = lw as f64 / e.input_size as f64;
    let fy = lh as f64 / e.input_size as f64;
    let sample = |u: f64, v: f64| -> f32 {
        let u = u.clamp(0.0, (lw - 1) as f64);
        let v = v.clamp(0.0, (lh - 1) as f64);
        let (u0, v0) = (u.floor() as usize, v.floor() as usize);
        let (u1, v1) = ((u0 + 1).min(lw - 1), (v0 + 1).min(lh - 1));
        let (a, b) = ((u - u0 as f64) as f32, (v - v0 as f64) as f32);
        let top = logits[[v0, u0]] * (1.0 - a) + logits[[v0, u1]] * a;
        let bot = logits[[v1, u0]] * (1.0 - a) + logits[[v1, u1]] * a;
        top * (1.0 - b) + bot * b
    };
    Array2::from_shape_fn((e.height, e.width), |(r, c)| {
        let u = (c as f64 + 0.5) * sx * fx - 0.5;
        let v = (r as f64 + 0.5) * sy * fy - 0.5;
        sample(u, v)
    })
}
