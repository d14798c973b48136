//! Mask images (any format `image` decodes) under the default limits: a typed error, or a mask
//! within them.
#![no_main]

use libfuzzer_sys::fuzz_target;
use neusoga_pipeline::observe::{parse_mask_image, ObserveOptions};

fuzz_target!(|data: &[u8]| {
    let opts = ObserveOptions::default();
    if let Ok(mask) = parse_mask_image(data, &opts) {
        let side = opts.max_image_side as usize;
        assert!(mask.nrows() <= side && mask.ncols() <= side);
    }
});
