//! Point clouds (`.txt`, `.xyz`, `.ply`; the first byte picks the format): a typed error, or
//! finite points.
#![no_main]

use libfuzzer_sys::fuzz_target;
use neusoga_pipeline::observe::{parse_points, Format};

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let format = [Format::ModelNetTxt, Format::Xyz, Format::Ply][usize::from(pick) % 3];
    if let Ok(points) = parse_points(bytes, format) {
        assert!(points.iter().all(|p| p.iter().all(|v| v.is_finite())));
    }
});
