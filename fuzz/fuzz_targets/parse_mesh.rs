//! Meshes (`.off`, `.obj`, `.ply`; the first byte picks the format): a typed error, or finite
//! vertices and triangles whose indices are in range.
#![no_main]

use libfuzzer_sys::fuzz_target;
use neusoga_pipeline::observe::{parse_mesh, Format};

fuzz_target!(|data: &[u8]| {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let format = [Format::Off, Format::Obj, Format::Ply][usize::from(pick) % 3];
    if let Ok(mesh) = parse_mesh(bytes, format) {
        assert!(mesh
            .vertices
            .iter()
            .all(|p| p.iter().all(|v| v.is_finite())));
        assert!(mesh
            .triangles
            .iter()
            .flatten()
            .all(|&i| i < mesh.vertices.len()));
    }
});
