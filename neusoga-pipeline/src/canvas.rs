//! A small RGB canvas for the stage figures (`stages.png`): anti-aliased lines, discs and circles,
//! colour maps and panel composition. Coordinates are pixel coordinates of the canvas with the
//! DESIGN §3 convention: pixel `(row r, col c)` covers `[c, c+1] × [r, r+1]`.

use nalgebra::Point2;
use ndarray::Array2;

/// An RGB colour.
pub type Rgb = [u8; 3];

/// A few named colours used by the figures.
pub mod colors {
    use super::Rgb;
    /// Black.
    pub const BLACK: Rgb = [0, 0, 0];
    /// White.
    pub const WHITE: Rgb = [255, 255, 255];
    /// Light grey.
    pub const GREY: Rgb = [150, 150, 150];
    /// Dark grey.
    pub const DARK: Rgb = [40, 40, 40];
    /// Red.
    pub const RED: Rgb = [220, 40, 40];
    /// Blue.
    pub const BLUE: Rgb = [40, 90, 230];
    /// Green.
    pub const GREEN: Rgb = [30, 170, 70];
    /// Orange.
    pub const ORANGE: Rgb = [245, 150, 20];
    /// Cyan.
    pub const CYAN: Rgb = [20, 200, 220];
}

/// A distinct colour for label `i` (parts, rings).
pub fn palette(i: usize) -> Rgb {
    const P: [Rgb; 10] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [188, 189, 34],
        [23, 190, 207],
        [127, 127, 127],
    ];
    P[i % P.len()]
}

/// `x.round() as u8` (half away from zero, saturating, NaN → 0) without the libm call that
/// `round` is on the baseline x86-64 target (no rounding instruction): one call per channel
/// of every pixel of `stages.png` otherwise.
#[inline]
fn round_u8(x: f64) -> u8 {
    if x >= 255.0 {
        255
    } else if x > 0.0 {
        let i = x as u8; // ⌊x⌋ for 0 < x < 255
        i + u8::from(x - f64::from(i) >= 0.5) // the fraction is exact
    } else {
        0 // ≤ 0 (rounds to 0 or below, saturating) or NaN
    }
}

fn lerp_map(anchors: &[Rgb], t: f64) -> Rgb {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let n = anchors.len() - 1;
    let x = t * n as f64;
    let i = (x as usize).min(n - 1); // ⌊x⌋: x ≥ 0
    let f = x - i as f64;
    let a = anchors[i];
    let b = anchors[i + 1];
    let mix = |u: u8, v: u8| round_u8(u as f64 + (v as f64 - u as f64) * f);
    [mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2])]
}

/// A viridis-like sequential colour map, `t` in `[0, 1]`.
pub fn viridis(t: f64) -> Rgb {
    const A: [Rgb; 9] = [
        [68, 1, 84],
        [71, 44, 122],
        [59, 81, 139],
        [44, 113, 142],
        [33, 144, 141],
        [39, 173, 129],
        [92, 200, 99],
        [170, 220, 50],
        [253, 231, 37],
    ];
    lerp_map(&A, t)
}

/// A blue–white–red diverging colour map, `t` in `[0, 1]` with white at 0.5.
pub fn diverging(t: f64) -> Rgb {
    const A: [Rgb; 5] = [
        [33, 102, 172],
        [146, 197, 222],
        [247, 247, 247],
        [244, 165, 130],
        [178, 24, 43],
    ];
    lerp_map(&A, t)
}

/// An RGB raster with simple anti-aliased drawing primitives.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    width: usize,
    height: usize,
    data: Vec<Rgb>,
}

impl Canvas {
    /// A `width × height` canvas filled with `background`.
    pub fn new(width: usize, height: usize, background: Rgb) -> Self {
        Canvas {
            width,
            height,
            data: vec![background; width * height],
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The colour at `(x, y)` (column, row), if inside.
    pub fn get(&self, x: usize, y: usize) -> Option<Rgb> {
        (x < self.width && y < self.height).then(|| self.data[y * self.width + x])
    }

    /// Set the pixel at `(x, y)`; outside pixels are ignored.
    pub fn set(&mut self, x: usize, y: usize, c: Rgb) {
        if x < self.width && y < self.height {
            self.data[y * self.width + x] = c;
        }
    }

    /// Blend `c` over the pixel at `(x, y)` with opacity `alpha` in `[0, 1]`.
    pub fn blend(&mut self, x: usize, y: usize, c: Rgb, alpha: f64) {
        if x >= self.width || y >= self.height || alpha <= 0.0 {
            return;
        }
        let a = alpha.min(1.0);
        let p = &mut self.data[y * self.width + x];
        for k in 0..3 {
            p[k] = round_u8(p[k] as f64 * (1.0 - a) + c[k] as f64 * a);
        }
    }

    /// Fill every pixel from a function of `(row, col)`, for rasters of the canvas's size.
    pub fn fill_with(&mut self, mut f: impl FnMut(usize, usize) -> Rgb) {
        for r in 0..self.height {
            for c in 0..self.width {
                self.data[r * self.width + c] = f(r, c);
            }
        }
    }

    /// Iterate over the pixels of a bounding box (clamped to the canvas), giving each pixel's
    /// column, row and centre.
    fn for_box(
        &mut self,
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        mut f: impl FnMut(&mut Self, usize, usize, Point2<f64>),
    ) {
        if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
            return;
        }
        let c0 = x0.floor().max(0.0) as usize;
        let r0 = y0.floor().max(0.0) as usize;
        let c1 = (x1.ceil().max(0.0) as usize).min(self.width);
        let r1 = (y1.ceil().max(0.0) as usize).min(self.height);
        for r in r0..r1 {
            for c in c0..c1 {
                f(self, c, r, Point2::new(c as f64 + 0.5, r as f64 + 0.5));
            }
        }
    }

    /// An anti-aliased line segment of the given width (px).
    pub fn line(&mut self, a: Point2<f64>, b: Point2<f64>, color: Rgb, width: f64) {
        let hw = width * 0.5 + 0.5;
        let (x0, x1) = (a.x.min(b.x) - hw, a.x.max(b.x) + hw);
        let (y0, y1) = (a.y.min(b.y) - hw, a.y.max(b.y) + hw);
        let e = b - a;
        let ee = e.norm_squared();
        self.for_box(x0, y0, x1, y1, |cv, c, r, p| {
            let t = if ee > 0.0 {
                ((p - a).dot(&e) / ee).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = (p - (a + e * t)).norm();
            cv.blend(c, r, color, (width * 0.5 + 0.5 - d).clamp(0.0, 1.0));
        });
    }

    /// A closed polyline (the last point joins the first).
    pub fn ring(&mut self, ring: &[Point2<f64>], color: Rgb, width: f64) {
        let n = ring.len();
        for i in 0..n {
            self.line(ring[i], ring[(i + 1) % n], color, width);
        }
    }

    /// An open polyline.
    pub fn polyline(&mut self, pts: &[Point2<f64>], color: Rgb, width: f64) {
        for w in pts.windows(2) {
            self.line(w[0], w[1], color, width);
        }
    }

    /// A filled anti-aliased disc with opacity `alpha`.
    pub fn disc(&mut self, center: Point2<f64>, radius: f64, color: Rgb, alpha: f64) {
        let rr = radius + 0.5;
        self.for_box(
            center.x - rr,
            center.y - rr,
            center.x + rr,
            center.y + rr,
            |cv, c, r, p| {
                let d = (p - center).norm();
                cv.blend(c, r, color, alpha * (radius + 0.5 - d).clamp(0.0, 1.0));
            },
        );
    }

    /// An anti-aliased circle outline.
    pub fn circle(&mut self, center: Point2<f64>, radius: f64, color: Rgb, width: f64) {
        let rr = radius + width * 0.5 + 0.5;
        self.for_box(
            center.x - rr,
            center.y - rr,
            center.x + rr,
            center.y + rr,
            |cv, c, r, p| {
                let d = ((p - center).norm() - radius).abs();
                cv.blend(c, r, color, (width * 0.5 + 0.5 - d).clamp(0.0, 1.0));
            },
        );
    }

    /// Copy `other` into this canvas with its top-left corner at `(x, y)`.
    pub fn blit(&mut self, other: &Canvas, x: usize, y: usize) {
        for r in 0..other.height {
            for c in 0..other.width {
                self.set(x + c, y + r, other.data[r * other.width + c]);
            }
        }
    }

    /// Draw a 1-px frame around the canvas.
    pub fn frame(&mut self, color: Rgb) {
        for x in 0..self.width {
            self.set(x, 0, color);
            self.set(x, self.height.saturating_sub(1), color);
        }
        for y in 0..self.height {
            self.set(0, y, color);
            self.set(self.width.saturating_sub(1), y, color);
        }
    }

    /// A canvas of `width × height` showing a scalar raster through a colour map after a
    /// nearest-neighbour resampling (`map` receives the raster value).
    pub fn from_raster<T: Copy>(
        raster: &Array2<T>,
        width: usize,
        height: usize,
        map: impl Fn(T) -> Rgb,
    ) -> Self {
        let (rows, cols) = raster.dim();
        match raster.as_slice() {
            Some(v) => Canvas::resampled(width, height, rows, cols, |r, c| map(v[r * cols + c])),
            None => Canvas::resampled(width, height, rows, cols, |r, c| map(raster[[r, c]])),
        }
    }

    /// A `width × height` canvas sampling a `rows × cols` source at the nearest pixel centre:
    /// `pick(row, col)` gives the source colour (black for an empty source).
    fn resampled(
        width: usize,
        height: usize,
        rows: usize,
        cols: usize,
        pick: impl Fn(usize, usize) -> Rgb,
    ) -> Self {
        let mut cv = Canvas::new(width, height, colors::BLACK);
        if rows == 0 || cols == 0 || width == 0 || height == 0 {
            return cv;
        }
        // the source column of every canvas column, once
        let scs: Vec<usize> = (0..width)
            .map(|c| (((c as f64 + 0.5) * cols as f64 / width as f64) as usize).min(cols - 1))
            .collect();
        for (r, row) in cv.data.chunks_exact_mut(width).enumerate() {
            let sr = (((r as f64 + 0.5) * rows as f64 / height as f64) as usize).min(rows - 1);
            for (px, &sc) in row.iter_mut().zip(&scs) {
                *px = pick(sr, sc);
            }
        }
        cv
    }

    /// An RGB image resampled (nearest pixel centre) to `width × height`.
    pub fn from_image(img: &image::RgbImage, width: usize, height: usize) -> Self {
        let (cols, rows) = (img.width() as usize, img.height() as usize);
        Canvas::resampled(width, height, rows, cols, |r, c| {
            img.get_pixel(c as u32, r as u32).0
        })
    }

    /// Convert to an `image` RGB buffer.
    pub fn to_image(&self) -> image::RgbImage {
        let raw: Vec<u8> = self.data.iter().flatten().copied().collect();
        image::RgbImage::from_raw(self.width as u32, self.height as u32, raw)
            .unwrap_or_else(|| image::RgbImage::new(self.width as u32, self.height as u32))
    }

    /// Encode as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, String> {
        let mut out = std::io::Cursor::new(Vec::new());
        self.to_image()
            .write_to(&mut out, image::ImageFormat::Png)
            .map_err(|e| e.to_string())?;
        Ok(out.into_inner())
    }

    /// Draw a text label with the built-in 5×7 font, each font pixel drawn as a `scale`×`scale`
    /// block, top-left corner at `(x, y)`. Unknown characters are drawn as blanks.
    pub fn text(&mut self, x: usize, y: usize, text: &str, color: Rgb, scale: usize) {
        let mut cx = x;
        for ch in text.chars() {
            let g = glyph(ch.to_ascii_uppercase());
            for (row, bits) in g.iter().enumerate() {
                for col in 0..5 {
                    if bits & (1 << (4 - col)) != 0 {
                        for dy in 0..scale {
                            for dx in 0..scale {
                                self.set(cx + col * scale + dx, y + row * scale + dy, color);
                            }
                        }
                    }
                }
            }
            cx += 6 * scale;
        }
    }
}

/// 5×7 glyphs (rows top to bottom, 5 bits each, MSB left) for the characters of the panel titles.
fn glyph(c: char) -> [u8; 7] {
    match c {
        'A' => [14, 17, 17, 31, 17, 17, 17],
        'B' => [30, 17, 17, 30, 17, 17, 30],
        'C' => [14, 17, 16, 16, 16, 17, 14],
        'D' => [30, 17, 17, 17, 17, 17, 30],
        'E' => [31, 16, 16, 30, 16, 16, 31],
        'F' => [31, 16, 16, 30, 16, 16, 16],
        'G' => [14, 17, 16, 23, 17, 17, 15],
        'H' => [17, 17, 17, 31, 17, 17, 17],
        'I' => [14, 4, 4, 4, 4, 4, 14],
        'J' => [7, 2, 2, 2, 2, 18, 12],
        'K' => [17, 18, 20, 24, 20, 18, 17],
        'L' => [16, 16, 16, 16, 16, 16, 31],
        'M' => [17, 27, 21, 21, 17, 17, 17],
        'N' => [17, 17, 25, 21, 19, 17, 17],
        'O' => [14, 17, 17, 17, 17, 17, 14],
        'P' => [30, 17, 17, 30, 16, 16, 16],
        'Q' => [14, 17, 17, 17, 21, 18, 13],
        'R' => [30, 17, 17, 30, 20, 18, 17],
        'S' => [15, 16, 16, 14, 1, 1, 30],
        'T' => [31, 4, 4, 4, 4, 4, 4],
        'U' => [17, 17, 17, 17, 17, 17, 14],
        'V' => [17, 17, 17, 17, 17, 10, 4],
        'W' => [17, 17, 17, 21, 21, 21, 10],
        'X' => [17, 17, 10, 4, 10, 17, 17],
        'Y' => [17, 17, 10, 4, 4, 4, 4],
        'Z' => [31, 1, 2, 4, 8, 16, 31],
        '0' => [14, 17, 19, 21, 25, 17, 14],
        '1' => [4, 12, 4, 4, 4, 4, 14],
        '2' => [14, 17, 1, 2, 4, 8, 31],
        '3' => [31, 2, 4, 2, 1, 17, 14],
        '4' => [2, 6, 10, 18, 31, 2, 2],
        '5' => [31, 16, 30, 1, 1, 17, 14],
        '6' => [6, 8, 16, 30, 17, 17, 14],
        '7' => [31, 1, 2, 4, 8, 8, 8],
        '8' => [14, 17, 17, 14, 17, 17, 14],
        '9' => [14, 17, 17, 15, 1, 2, 12],
        '.' => [0, 0, 0, 0, 0, 12, 12],
        ',' => [0, 0, 0, 0, 12, 4, 8],
        ':' => [0, 12, 12, 0, 12, 12, 0],
        '-' => [0, 0, 0, 31, 0, 0, 0],
        '=' => [0, 0, 31, 0, 31, 0, 0],
        '(' => [2, 4, 8, 8, 8, 4, 2],
        ')' => [8, 4, 2, 2, 2, 4, 8],
        '/' => [1, 1, 2, 4, 8, 16, 16],
        '+' => [0, 4, 4, 31, 4, 4, 0],
        _ => [0; 7],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_u8_is_round_then_saturating_cast() {
        let mut xs = vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            0.0,
            -0.5,
            -0.49999999999999994,
            0.49999999999999994,
            0.5,
            254.49999999999997,
            254.5,
            254.50000000000003,
            255.0,
            255.49999999999997,
            255.5,
            1e300,
            -1e300,
            f64::MIN_POSITIVE,
        ];
        for k in -40..=600 {
            let x = k as f64 * 0.5;
            xs.extend([x, x.next_up(), x.next_down(), x + 0.123, x - 0.377]);
        }
        for x in xs {
            assert_eq!(round_u8(x), x.round() as u8, "{x:e}");
        }
    }

    #[test]
    fn drawing_primitives_touch_expected_pixels() {
        let mut cv = Canvas::new(20, 10, colors::BLACK);
        cv.line(
            Point2::new(1.0, 4.5),
            Point2::new(19.0, 4.5),
            colors::WHITE,
            1.0,
        );
        assert_eq!(cv.get(10, 4), Some([255, 255, 255]));
        assert_eq!(cv.get(10, 0), Some([0, 0, 0]));
        cv.disc(Point2::new(5.0, 5.0), 3.0, colors::RED, 1.0);
        assert_eq!(cv.get(4, 4), Some(colors::RED));
        let png = cv.to_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(diverging(0.5), [247, 247, 247]);
    }
}
