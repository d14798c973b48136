//! What `SamSegmenter::from_files` checks before it runs a model: the options, the files, and
//! the encoder's and decoder's inputs and outputs against SAM's.

use super::*;

/// The options [`SamSegmenter::from_files`] refuses.
pub(super) fn check_options(options: &SamOptions) -> Result<(), PerceptError> {
    if !(options.duplicate_iou > 0.0 && options.duplicate_iou <= 1.0) {
        return Err(PerceptError::InvalidOption {
            name: "SamOptions::duplicate_iou",
            value: options.duplicate_iou.to_string(),
            reason: "must lie in (0, 1]",
        });
    }
    if !options.mask_threshold.is_finite() {
        return Err(PerceptError::InvalidOption {
            name: "SamOptions::mask_threshold",
            value: options.mask_threshold.to_string(),
            reason: "must be finite",
        });
    }
    if options.max_prompts == 0 {
        return Err(PerceptError::InvalidOption {
            name: "SamOptions::max_prompts",
            value: "0".into(),
            reason: "must be at least 1",
        });
    }
    if options.max_points < 3 {
        return Err(PerceptError::InvalidOption {
            name: "SamOptions::max_points",
            value: options.max_points.to_string(),
            reason: "must be at least 3 (a point and a box)",
        });
    }
    Ok(())
}

/// A `width × height` image the decoder can take: its shorter side, scaled as the decoder
/// scales it (`⌊side · S / longest + 1/2⌋`), at least one pixel.
pub(super) fn check_shape(
    width: usize,
    height: usize,
    input_size: usize,
) -> Result<(), PerceptError> {
    let (short, long) = (width.min(height), width.max(height));
    if long > 0 && (short as f64 * input_size as f64 / long as f64 + 0.5).floor() < 1.0 {
        return Err(PerceptError::ElongatedImage {
            width,
            height,
            input_size,
        });
    }
    Ok(())
}

/// Both model files exist.
pub(super) fn check_files(encoder: &Path, decoder: &Path) -> Result<(), PerceptError> {
    for (role, env, path) in [
        ("encoder", "ENCODER", encoder),
        ("decoder", "DECODER", decoder),
    ] {
        if !path.is_file() {
            return Err(PerceptError::ModelMissing {
                role,
                env,
                path: path.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// The encoder's input and output names, its square input size and the embedding's shape, or
/// [`PerceptError::ModelMismatch`].
pub(super) fn encoder_layout(
    enc: &Session,
    encoder: &Path,
) -> Result<(String, String, usize, Vec<i64>), PerceptError> {
    // Encoder: one float input [1|?, 3|?, S, S]; first output a float rank-4 tensor.
    let enc_mismatch = |expected: &str| PerceptError::ModelMismatch {
        role: "encoder",
        path: encoder.to_path_buf(),
        expected: expected.into(),
        found: format!(
            "inputs [{}], outputs [{}]",
            describe(enc.inputs()),
            describe(enc.outputs())
        ),
    };
    let expected_enc = "one input f32[1, 3, S, S] (S = 1024 for SAM) and a first output f32[1, C, h, w] (the image embedding)";
    let [input] = enc.inputs() else {
        return Err(enc_mismatch(expected_enc));
    };
    let shape = float_tensor(input).ok_or_else(|| enc_mismatch(expected_enc))?;
    if shape.len() != 4
        || !(shape[0] <= 0 || shape[0] == 1)
        || !(shape[1] <= 0 || shape[1] == 3)
        || (shape[2] > 0 && shape[3] > 0 && shape[2] != shape[3])
    {
        return Err(enc_mismatch(expected_enc));
    }
    let input_size = if shape[2] > 0 {
        shape[2] as usize
    } else if shape[3] > 0 {
        shape[3] as usize
    } else {
        DEFAULT_INPUT_SIZE
    };
    let out = enc
        .outputs()
        .first()
        .ok_or_else(|| enc_mismatch(expected_enc))?;
    let emb_shape = float_tensor(out).ok_or_else(|| enc_mismatch(expected_enc))?;
    if emb_shape.len() != 4 {
        return Err(enc_mismatch(expected_enc));
    }
    Ok((
        input.name().to_string(),
        out.name().to_string(),
        input_size,
        emb_shape,
    ))
}

/// The decoder's inputs and outputs, checked against SAM's and the encoder's embedding
/// shape, or [`PerceptError::ModelMismatch`].
pub(super) fn decoder_layout(
    dec: &Session,
    decoder: &Path,
    emb_shape: &[i64],
) -> Result<DecoderIo, PerceptError> {
    // Decoder.
    const REQUIRED: [&str; 3] = ["image_embeddings", "point_coords", "point_labels"];
    const OPTIONAL: [&str; 3] = ["mask_input", "has_mask_input", "orig_im_size"];
    let expected_dec = "inputs image_embeddings f32[1, C, h, w], point_coords f32[1, N, 2], point_labels f32[1, N] and optionally mask_input f32[1, 1, 4h, 4w], has_mask_input f32[1], orig_im_size f32[2]; outputs masks f32[1, M, H, W] and iou_predictions f32[1, M] (low_res_masks optional)";
    let dec_mismatch = |why: String| PerceptError::ModelMismatch {
        role: "decoder",
        path: decoder.to_path_buf(),
        expected: format!("{expected_dec} ({why})"),
        found: format!(
            "inputs [{}], outputs [{}]",
            describe(dec.inputs()),
            describe(dec.outputs())
        ),
    };
    for name in REQUIRED {
        if !dec.inputs().iter().any(|o| o.name() == name) {
            return Err(dec_mismatch(format!("input {name} is missing")));
        }
    }
    let mut io = DecoderIo {
        mask_input: None,
        has_mask_input: false,
        orig_im_size: false,
        masks: String::new(),
        iou: String::new(),
    };
    for o in dec.inputs() {
        let name = o.name();
        if !REQUIRED.contains(&name) && !OPTIONAL.contains(&name) {
            return Err(dec_mismatch(format!("unknown input {name}")));
        }
        let s = float_tensor(o).ok_or_else(|| dec_mismatch(format!("input {name} is not f32")))?;
        let ok = match name {
            "image_embeddings" => dims_compatible(&s, emb_shape),
            "point_coords" => s.len() == 3 && (s[2] <= 0 || s[2] == 2),
            "point_labels" => s.len() == 2,
            "mask_input" => s.len() == 4,
            "has_mask_input" => s.len() == 1,
            "orig_im_size" => s.len() == 1 && (s[0] <= 0 || s[0] == 2),
            _ => true,
        };
        if !ok {
            return Err(dec_mismatch(format!(
                "input {name} has shape {s:?}{}",
                if name == "image_embeddings" {
                    format!(" but the encoder returns {emb_shape:?}")
                } else {
                    String::new()
                }
            )));
        }
        match name {
            "mask_input" => {
                let d = |i: usize, fallback: i64| {
                    if s[i] > 0 {
                        s[i] as usize
                    } else {
                        fallback.max(1) as usize
                    }
                };
                io.mask_input = Some(vec![
                    d(0, 1),
                    d(1, 1),
                    d(2, 4 * emb_shape[2].max(64)),
                    d(3, 4 * emb_shape[3].max(64)),
                ]);
            }
            "has_mask_input" => io.has_mask_input = true,
            "orig_im_size" => io.orig_im_size = true,
            _ => {}
        }
    }
    for (want, slot) in [("masks", &mut io.masks), ("iou_predictions", &mut io.iou)] {
        let o = dec
            .outputs()
            .iter()
            .find(|o| o.name() == want)
            .ok_or_else(|| dec_mismatch(format!("output {want} is missing")))?;
        let s = float_tensor(o).ok_or_else(|| dec_mismatch(format!("output {want} is not f32")))?;
        let rank_ok = if want == "masks" {
            s.len() == 4
        } else {
            s.len() == 2
        };
        if !rank_ok {
            return Err(dec_mismatch(format!("output {want} has shape {s:?}")));
        }
        *slot = want.to_string();
    }
    Ok(io)
}
