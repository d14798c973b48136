//! COCO instances JSON: a typed error, or a file whose annotations' masks are a typed error or
//! of their image's size.
#![no_main]

use libfuzzer_sys::fuzz_target;
use neusoga_pipeline::observe::parse_coco;

fuzz_target!(|data: &[u8]| {
    let Ok(coco) = parse_coco(data) else {
        return;
    };
    for a in coco.annotations.iter().take(4) {
        if let (Ok(mask), Some(image)) = (coco.mask("<memory>".as_ref(), a), coco.image(a.image_id))
        {
            assert_eq!(mask.dim(), (image.height, image.width));
        }
    }
});
