//! Far points of 3-D data: the warning when a few of them decide the canvas
//! ([`outlier_warning`]), and the trimming that leaves them out ([`trim_points`],
//! [`super::PointOptions::trim`]).
//!
//! Both measure from the per-axis median, which a few far points cannot move: the *extent* of
//! the data is the 99th percentile of the distances from it.

use nalgebra::{Point3, Vector3};

use crate::warning::Warning;

/// A point is an outlier when it is farther from the median than this many extents (the 99th
/// percentile of the distances from the median).
pub const OUTLIER_FACTOR: f64 = 8.0;

/// Outliers are reported only while they are at most this fraction of the points (beyond it
/// they are part of the data).
pub const OUTLIER_SHARE: f64 = 0.01;

/// The median and the extent are estimated from at most this many evenly strided points.
const SAMPLE: usize = 1 << 16;

/// The Euclidean length of `v` without overflow or underflow for finite components.
pub(crate) fn robust_norm(v: &Vector3<f64>) -> f64 {
    let m = v.amax();
    if m > 0.0 {
        m * (v / m).norm()
    } else {
        0.0
    }
}

/// The nearest-rank `q`-quantile (`0 ≤ q ≤ 1`) of non-empty `values` (reordered).
fn quantile(values: &mut [f64], q: f64) -> f64 {
    let k = (((values.len() - 1) as f64) * q).round() as usize;
    *values.select_nth_unstable_by(k, f64::total_cmp).1
}

/// The per-axis median of non-empty `points`.
fn median<'a>(points: impl Iterator<Item = &'a Point3<f64>> + Clone) -> Point3<f64> {
    let mut axis: Vec<f64> = Vec::new();
    Point3::from(Vector3::from_fn(|k, _| {
        axis.clear();
        axis.extend(points.clone().map(|p| p[k]));
        quantile(&mut axis, 0.5)
    }))
}

/// [`Warning::Outliers`] when some (at most [`OUTLIER_SHARE`]) of `points` lie more than
/// [`OUTLIER_FACTOR`] extents from the median; `None` for fewer than 100 points.
pub fn outlier_warning(points: &[Point3<f64>]) -> Option<Warning> {
    let n = points.len();
    if n < 100 {
        return None;
    }
    let sample = points.iter().step_by(n.div_ceil(SAMPLE));
    let center = median(sample.clone());
    let mut distances: Vec<f64> = sample.map(|p| robust_norm(&(p - center))).collect();
    let extent = quantile(&mut distances, 0.99);
    if !(extent.is_finite() && extent > 0.0) {
        return None;
    }
    let (mut far, mut farthest) = (0usize, 0.0f64);
    for p in points {
        let d = robust_norm(&(p - center)) / extent;
        if d > OUTLIER_FACTOR {
            far += 1;
            farthest = farthest.max(d);
        }
    }
    (far > 0 && far as f64 <= OUTLIER_SHARE * n as f64).then(|| Warning::Outliers {
        points: far,
        farthest,
        trim: trim_for(far, n),
    })
}

/// The fraction, rounded up to two significant digits, with which [`trim_points`] leaves out
/// at least `far` of `n` points.
fn trim_for(far: usize, n: usize) -> f64 {
    let f = far as f64 / n as f64;
    let unit = 10f64.powi(f.log10().floor() as i32 - 1);
    let t = (f / unit).ceil() * unit;
    // the rounded value's decimal form, read back, must still be at least f
    let printed: f64 = format!("{t:.12}").parse().unwrap_or(t);
    if printed >= f {
        printed
    } else {
        t + unit
    }
}

/// `points` without the `⌈fraction·n⌉` that are farthest from the per-axis median (ties at
/// the cut stay); `fraction` in `[0, 0.5)`.
pub fn trim_points(points: &[Point3<f64>], fraction: f64) -> Vec<Point3<f64>> {
    let n = points.len();
    let drop = (fraction * n as f64).ceil() as usize;
    if n == 0 || drop == 0 {
        return points.to_vec();
    }
    let center = median(points.iter());
    let distances: Vec<f64> = points.iter().map(|p| robust_norm(&(p - center))).collect();
    let mut sorted = distances.clone();
    let cut = quantile_at(&mut sorted, n - drop.min(n - 1) - 1);
    points
        .iter()
        .zip(&distances)
        .filter(|(_, &d)| d <= cut)
        .map(|(p, _)| *p)
        .collect()
}

/// The `k`-th smallest of `values` (0-based, reordered).
fn quantile_at(values: &mut [f64], k: usize) -> f64 {
    *values.select_nth_unstable_by(k, f64::total_cmp).1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize) -> Vec<Point3<f64>> {
        (0..n)
            .map(|i| Point3::new((i % 10) as f64, (i / 10 % 10) as f64, (i / 100) as f64))
            .collect()
    }

    #[test]
    fn a_far_point_is_reported_and_trimmed() {
        let mut pts = grid(1000);
        pts.push(Point3::new(1e4, 0.0, 0.0));
        let Some(Warning::Outliers {
            points,
            farthest,
            trim,
        }) = outlier_warning(&pts)
        else {
            panic!("no warning")
        };
        assert_eq!(points, 1);
        assert!(farthest > 500.0, "{farthest}");
        let kept = trim_points(&pts, trim);
        // ⌈trim·n⌉ = 2 of 1001: the outlier and one grid point
        assert_eq!(kept.len(), 999, "trim {trim}");
        assert!(kept.iter().all(|p| p.x < 10.0));
    }

    #[test]
    fn ordinary_data_has_no_outliers() {
        assert_eq!(outlier_warning(&grid(1000)), None);
        assert_eq!(outlier_warning(&grid(50)), None);
        // a tenth of the points far away is a second cluster, not outliers
        let mut pts = grid(1000);
        pts.extend(
            grid(100)
                .into_iter()
                .map(|p| p + Vector3::new(1e4, 0.0, 0.0)),
        );
        assert_eq!(outlier_warning(&pts), None);
    }

    #[test]
    fn trim_for_leaves_out_at_least_the_outliers() {
        for (far, n) in [(1, 4501), (3, 1000), (7, 10_000_000), (1, 3), (99, 9900)] {
            let t = trim_for(far, n);
            assert!((t * n as f64).ceil() as usize >= far, "{far}/{n}: {t}");
            assert!(t <= far as f64 / n as f64 * 1.11, "{far}/{n}: {t}");
        }
    }
}
