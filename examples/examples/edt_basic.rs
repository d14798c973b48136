//! A small tour of `neusoga-edt`: the distance transform of a ring-shaped mask, its squared,
//! feature and signed variants, and anisotropic spacing.
//!
//! Run: `cargo run -p neusoga-examples --example edt_basic`

use ndarray::Array2;
use neusoga_edt::{
    distance_transform, distance_transform_with, feature_transform, signed_distance,
    squared_distance_transform, EdtError, EdtOptions,
};

fn main() -> Result<(), EdtError> {
    // A 9 × 13 ring: foreground between radii 1.5 and 4.5 around the centre.
    let (rows, cols) = (9usize, 13usize);
    let mask = Array2::from_shape_fn((rows, cols), |(r, c)| {
        let (dy, dx) = (r as f64 - 4.0, c as f64 - 6.0);
        let d = (dy * dy + dx * dx).sqrt();
        (1.5..=4.5).contains(&d)
    });

    println!("mask (# = foreground):");
    for row in mask.rows() {
        println!(
            "  {}",
            row.iter()
                .map(|&v| if v { '#' } else { '.' })
                .collect::<String>()
        );
    }

    let d = distance_transform(mask.view());
    println!("\ndistance to the nearest background pixel centre:");
    for row in d.rows() {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:4.2}")).collect();
        println!("  {}", cells.join(" "));
    }

    let d2 = squared_distance_transform(mask.view(), &EdtOptions::default())?;
    let f = feature_transform(mask.view(), &EdtOptions::default())?;
    let (r, c) = (4, 10);
    println!(
        "\npixel (row {r}, col {c}): squared distance {} (exact), nearest background at {:?}",
        d2[[r, c]],
        f[[r, c]]
    );

    let s = signed_distance(mask.view(), &EdtOptions::default())?;
    println!("signed distance along row 4 (positive inside):");
    println!("  {:?}", s.row(4).to_vec());

    // Pixels twice as tall as wide, and the outside of the array counted as background.
    let opts = EdtOptions::default()
        .with_spacing(2.0, 1.0)
        .with_outside_is_background(true);
    let da = distance_transform_with(mask.view(), &opts)?;
    println!(
        "with spacing (2, 1) and outside = background, row 4: {:?}",
        da.row(4).to_vec()
    );

    // Invalid options are errors, not panics.
    let bad = EdtOptions::default().with_spacing(0.0, 1.0);
    if let Err(e) = distance_transform_with(mask.view(), &bad) {
        println!("error as expected: {e}");
    }
    Ok(())
}
