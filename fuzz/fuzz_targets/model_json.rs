//! `model.json`: a typed error, or a model whose parts are valid area splines and whose JSON
//! reads back to the same model.
#![no_main]

use libfuzzer_sys::fuzz_target;
use neusoga_areaspline::Model;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(model) = Model::from_json(text) {
        assert!(model.splines().is_ok());
        assert_eq!(Model::from_json(&model.to_json()).ok(), Some(model));
    }
});
