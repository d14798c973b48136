//! Which command-line options apply to which inputs: [`ignored_options`] names every option set
//! (to other than its default) for an input or a setting it does not apply to, as a
//! [`Warning::OptionIgnored`] each.

use crate::cli::{
    CompositionKind, ObserveArgs, PipelineArgs, PresetKind, SegmenterKind, SAM_MAX_POINTS,
    SAM_MAX_PROMPTS,
};
use crate::observe::Format;
use crate::Warning;

/// The kinds of input the options tell apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum InputKind {
    MaskImage,
    Cloud,
    Mesh,
    /// A PLY file, cloud or mesh (known once it is read).
    Ply,
    Coco,
}

impl InputKind {
    fn of(format: Format) -> InputKind {
        match format {
            Format::MaskImage => InputKind::MaskImage,
            Format::ModelNetTxt | Format::Xyz => InputKind::Cloud,
            Format::Off | Format::Obj => InputKind::Mesh,
            Format::Ply => InputKind::Ply,
            Format::Coco => InputKind::Coco,
        }
    }

    fn name(self) -> &'static str {
        match self {
            InputKind::MaskImage => "mask image",
            InputKind::Cloud => "point cloud",
            InputKind::Mesh => "mesh",
            InputKind::Ply => "PLY file",
            InputKind::Coco => "COCO file",
        }
    }

    fn is_3d(self) -> bool {
        matches!(self, InputKind::Cloud | InputKind::Mesh | InputKind::Ply)
    }
}

/// The options of `o` and `p` that are set but do not apply to an input of `format` (or to the
/// segmenter and preset chosen); none when the format is unknown (loading then fails anyway).
pub fn ignored_options(o: &ObserveArgs, p: &PipelineArgs, format: Option<Format>) -> Vec<Warning> {
    let mut out = Vec::new();
    if let Some(kind) = format.map(InputKind::of) {
        observe_options_ignored(o, kind, &mut out);
    }
    pipeline_options_ignored(p, &mut out);
    out
}

fn ignored(option: &str, applies_to: &str, input: &str) -> Warning {
    Warning::OptionIgnored {
        option: option.into(),
        applies_to: applies_to.into(),
        input: input.into(),
    }
}

fn observe_options_ignored(o: &ObserveArgs, kind: InputKind, out: &mut Vec<Warning>) {
    let category_alone = o.category.is_some() && o.ann_id.is_none() && o.image_id.is_none();
    let rules: [(&str, bool, &str, bool); 10] = [
        ("--view", o.view != "xy", "3-D inputs", kind.is_3d()),
        (
            "--resolution",
            o.resolution != 512,
            "3-D inputs",
            kind.is_3d(),
        ),
        (
            "--trim",
            o.trim != 0.0,
            "point clouds",
            matches!(kind, InputKind::Cloud | InputKind::Ply),
        ),
        (
            "--threshold",
            o.threshold != 127,
            "mask images",
            kind == InputKind::MaskImage,
        ),
        (
            "--invert",
            o.invert,
            "mask images",
            kind == InputKind::MaskImage,
        ),
        (
            "--image",
            o.image.is_some(),
            "mask images and COCO files",
            matches!(kind, InputKind::MaskImage | InputKind::Coco),
        ),
        (
            "--ann-id",
            o.ann_id.is_some(),
            "COCO files",
            kind == InputKind::Coco,
        ),
        (
            "--image-id",
            o.image_id.is_some(),
            "COCO files",
            kind == InputKind::Coco,
        ),
        (
            "--category",
            o.category.is_some(),
            "COCO files",
            kind == InputKind::Coco,
        ),
        (
            "--limit",
            o.limit.is_some(),
            "COCO files with --category alone",
            kind == InputKind::Coco && category_alone,
        ),
    ];
    for (option, set, applies_to, applies) in rules {
        if set && !applies {
            out.push(ignored(option, applies_to, kind.name()));
        }
    }
}

fn pipeline_options_ignored(p: &PipelineArgs, out: &mut Vec<Warning>) {
    if p.segmenter != SegmenterKind::Sam {
        let segmenter = match p.segmenter {
            SegmenterKind::Identity => "identity segmenter",
            _ => "parts segmenter",
        };
        let sam = [
            ("--sam-encoder", p.sam_encoder.is_some()),
            ("--sam-decoder", p.sam_decoder.is_some()),
            ("--sam-cache", p.sam_cache.is_some()),
            ("--sam-max-prompts", p.sam_max_prompts != SAM_MAX_PROMPTS),
            ("--sam-max-points", p.sam_max_points != SAM_MAX_POINTS),
            ("--verbose", p.verbose),
        ];
        for (option, set) in sam {
            if set {
                out.push(ignored(option, "--segmenter sam", segmenter));
            }
        }
    }
    if p.segmenter == SegmenterKind::Identity && p.composition != CompositionKind::Sum {
        out.push(ignored(
            "--composition",
            "segmenters of several parts (parts, sam)",
            "identity segmenter",
        ));
    }
    if p.preset == PresetKind::Paper && p.max_error != 1.0 {
        out.push(ignored("--max-error", "the default preset", "paper preset"));
    }
}
