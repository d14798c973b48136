//! The documented edge cases and bad input.

use ndarray::{array, Array2};
use neusoga_edt::{
    distance_transform, distance_transform_with, feature_transform, signed_distance,
    squared_distance_transform, EdtError, EdtOptions,
};

#[test]
fn empty_shapes() {
    for shape in [(0, 5), (5, 0), (0, 0)] {
        let m = Array2::from_elem(shape, true);
        assert_eq!(distance_transform(m.view()).dim(), shape);
        let o = EdtOptions::default().with_outside_is_background(true);
        assert_eq!(distance_transform_with(m.view(), &o).unwrap().dim(), shape);
        assert_eq!(
            feature_transform(m.view(), &Default::default())
                .unwrap()
                .dim(),
            shape
        );
        assert_eq!(signed_distance(m.view(), &o).unwrap().dim(), shape);
    }
}

#[test]
fn one_by_one() {
    assert_eq!(distance_transform(array![[false]].view()), array![[0.0f32]]);
    assert_eq!(
        distance_transform(array![[true]].view()),
        array![[f32::INFINITY]]
    );
    let o = EdtOptions::default().with_outside_is_background(true);
    assert_eq!(
        distance_transform_with(array![[true]].view(), &o).unwrap(),
        array![[1.0f32]]
    );
    let f = feature_transform(array![[false]].view(), &Default::default()).unwrap();
    assert_eq!(f.dim(), (1, 1));
    assert_eq!(f[[0, 0]], [0u32, 0]);
    assert!(matches!(
        feature_transform(array![[true]].view(), &Default::default()),
        Err(EdtError::NoBackground { rows: 1, cols: 1 })
    ));
}

#[test]
fn two_by_two() {
    let m = array![[false, true], [true, true]];
    let d = distance_transform(m.view());
    assert_eq!(d, array![[0.0, 1.0], [1.0, std::f32::consts::SQRT_2]]);
    let f = feature_transform(m.view(), &Default::default()).unwrap();
    assert!(f.iter().all(|&p| p == [0, 0]));
}

#[test]
fn all_background_and_all_foreground() {
    let bg = Array2::from_elem((7, 9), false);
    assert!(distance_transform(bg.view()).iter().all(|&v| v == 0.0));
    let fg = Array2::from_elem((7, 9), true);
    assert!(distance_transform(fg.view())
        .iter()
        .all(|&v| v == f32::INFINITY));
    let sq = squared_distance_transform(fg.view(), &Default::default()).unwrap();
    assert!(sq.iter().all(|&v| v == f64::INFINITY));
    let s = signed_distance(bg.view(), &Default::default()).unwrap();
    assert!(s.iter().all(|&v| v == f32::NEG_INFINITY));
    // With the outside as background: the distance to the nearest border.
    let o = EdtOptions::default().with_outside_is_background(true);
    let d = distance_transform_with(fg.view(), &o).unwrap();
    assert_eq!(d[[0, 0]], 1.0);
    assert_eq!(d[[3, 4]], 4.0);
    assert_eq!(d[[3, 1]], 2.0);
}

#[test]
fn lines() {
    // 1 × N and N × 1 are the 1-D transform.
    let row = array![[true, true, false, true, true, true, false, true]];
    let want = [2.0f32, 1.0, 0.0, 1.0, 2.0, 1.0, 0.0, 1.0];
    let d = distance_transform(row.view());
    assert_eq!(d.iter().copied().collect::<Vec<_>>(), want);
    let col = row.t().to_owned();
    assert_eq!(distance_transform(col.view()), d.t());
    // 1 × 100000 with a single background pixel.
    let mut long = Array2::from_elem((1, 100_000), true);
    long[[0, 31_337]] = false;
    let d = distance_transform(long.view());
    for c in [0usize, 31_336, 31_337, 31_338, 99_999] {
        assert_eq!(d[[0, c]], (c as f64 - 31_337.0).abs() as f32, "col {c}");
    }
    let f = feature_transform(long.view(), &Default::default()).unwrap();
    assert!(f.iter().all(|&p| p == [0, 31_337]));
}

#[test]
fn serial_and_parallel_agree_on_a_large_mask() {
    let (nr, nc) = (300, 257);
    let mut st = 88172645463325252u64;
    let m = Array2::from_shape_fn((nr, nc), |(r, c)| {
        st ^= st << 13;
        st ^= st >> 7;
        st ^= st << 17;
        let dy = r as f64 - 150.0;
        let dx = c as f64 - 128.0;
        dy * dy + dx * dx < 110.0 * 110.0 && !st.is_multiple_of(97)
    });
    for outside in [false, true] {
        let o = EdtOptions::default().with_outside_is_background(outside);
        let par = squared_distance_transform(m.view(), &o).unwrap();
        let ser = squared_distance_transform(m.view(), &o.with_parallel(false)).unwrap();
        assert_eq!(par, ser);
        let fp = feature_transform(m.view(), &o.with_outside_is_background(false)).unwrap();
        let fs = feature_transform(
            m.view(),
            &o.with_outside_is_background(false).with_parallel(false),
        )
        .unwrap();
        assert_eq!(fp, fs);
    }
}

#[test]
fn invalid_spacing_is_an_error() {
    let m = array![[true, false]];
    for (r, c) in [
        (0.0, 1.0),
        (1.0, -2.0),
        (f64::NAN, 1.0),
        (1.0, f64::INFINITY),
        (f64::NEG_INFINITY, 1.0),
    ] {
        let o = EdtOptions::default().with_spacing(r, c);
        let e = distance_transform_with(m.view(), &o).unwrap_err();
        assert!(matches!(e, EdtError::InvalidSpacing { .. }), "{e}");
        assert!(e.to_string().contains("invalid spacing"));
        assert!(squared_distance_transform(m.view(), &o).is_err());
        assert!(feature_transform(m.view(), &o).is_err());
        assert!(signed_distance(m.view(), &o).is_err());
    }
}

#[test]
fn feature_transform_refuses_outside_background() {
    let m = array![[true, false]];
    let o = EdtOptions::default().with_outside_is_background(true);
    assert_eq!(
        feature_transform(m.view(), &o),
        Err(EdtError::FeatureOutside { rows: 1, cols: 2 })
    );
}

#[test]
fn anisotropic_example() {
    // Rows 2 apart, columns 1 apart: the nearest background is along the row.
    let m = array![[false, true, true], [true, true, true], [true, true, true]];
    let o = EdtOptions::default().with_spacing(2.0, 1.0);
    let d = squared_distance_transform(m.view(), &o).unwrap();
    assert_eq!(
        d,
        array![[0.0, 1.0, 4.0], [4.0, 5.0, 8.0], [16.0, 17.0, 20.0]]
    );
}
