//! The options of `SamSegmenter`: how the cores prompt the decoder, the mask threshold, the
//! encoder size, the embedding cache.

use super::*;

/// How the cores prompt the decoder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PromptMode {
    /// Objects, grown from the cores (default). The largest core not yet inside an object
    /// prompts the decoder with the voids and the seeds of the objects found so far in its
    /// connected component as negative points: first alone, then, unless that answer already
    /// holds 95 % of what is left of the component, with the box of what is left; the answer with
    /// the larger product of predicted IoU and share of its pixels inside the mask is the
    /// object (an answer that misses the core is never taken). Cores inside an object are not
    /// prompted again: one object costs one or two decoder calls. The answers' logits are
    /// then resolved into a partition of the mask ([`Partitioner`], highest logit wins).
    #[default]
    Objects,
    /// One decoder call per core, voids as negatives; duplicates merged by IoU.
    PerCore,
    /// One decoder call with every core and void; one part answering all cores.
    AllCores,
}

/// Options of [`SamSegmenter`]: public fields, a [`Default`] (also [`SamOptions::DEFAULT`])
/// and `with_*` builder methods.
#[derive(Debug, Clone, PartialEq)]
pub struct SamOptions {
    /// The ONNX Runtime shared library (`libonnxruntime.so*`); `None` is the path in the
    /// `ORT_DYLIB_PATH` environment variable. The library is loaded once per process; later
    /// segmenters reuse it. Default: `None`.
    pub runtime: Option<PathBuf>,
    /// Prompting mode. Default: [`PromptMode::Objects`].
    pub mode: PromptMode,
    /// Pass the scene's negative prompts (voids) as negative points. Default: `true`.
    pub use_negatives: bool,
    /// Logit threshold of the decoder's masks (SAM's is 0). Must be finite. Default: `0.0`.
    pub mask_threshold: f32,
    /// In [`PromptMode::PerCore`], parts whose masks overlap with at least this IoU are one part.
    /// In (0, 1]. Default: `0.9`.
    pub duplicate_iou: f32,
    /// Intersect every part with the scene mask (parts outside the observation are
    /// meaningless to the later stages); `false` returns SAM's masks as they are.
    /// Default: `true`.
    pub clip_to_mask: bool,
    /// Intra-op threads of ONNX Runtime; 0 = ONNX Runtime's default (one per core). Default: 0.
    pub threads: usize,
    /// A folder of image embeddings shared by every run (see the `cache` module of this
    /// file: keyed by the image bytes and the model files' hashes, written atomically, a
    /// corrupt or foreign entry ignored and rewritten); `None` keeps embeddings in memory for
    /// the last image only. Default: `None`.
    pub cache: Option<PathBuf>,
    /// The most positive prompts (cores) a scene may have: each costs one or two decoder runs
    /// (about 50 ms each on two CPU cores), so more is [`PerceptError::TooManyPrompts`], before
    /// the encoder runs. At least 1. Default: 256.
    pub max_prompts: usize,
    /// The most points (positives, negatives and the box's two corners or the padding point)
    /// one decoder run takes: its attention grows with their square (16 000 points ask for
    /// tens of GB), so a run that needs more is [`PerceptError::TooManyPoints`], checked before
    /// the encoder runs. At least 3. Default: 512.
    pub max_points: usize,
    /// Print ONNX Runtime's own log lines (warnings and above) on stderr; `false` drops them
    /// (its errors still come back as [`PerceptError::Onnx`]). Read when the runtime is first
    /// loaded in the process. Default: `false`.
    pub runtime_log: bool,
}

impl SamOptions {
    /// The defaults, as a constant.
    pub const DEFAULT: Self = Self {
        runtime: None,
        mode: PromptMode::Objects,
        use_negatives: true,
        mask_threshold: 0.0,
        duplicate_iou: 0.9,
        clip_to_mask: true,
        threads: 0,
        cache: None,
        max_prompts: 256,
        max_points: 512,
        runtime_log: false,
    };

    /// Sets [`SamOptions::runtime`].
    pub fn with_runtime(mut self, value: Option<PathBuf>) -> Self {
        self.runtime = value;
        self
    }

    /// Sets [`SamOptions::mode`].
    pub fn with_mode(mut self, value: PromptMode) -> Self {
        self.mode = value;
        self
    }

    /// Sets [`SamOptions::use_negatives`].
    pub fn with_use_negatives(mut self, value: bool) -> Self {
        self.use_negatives = value;
        self
    }

    /// Sets [`SamOptions::mask_threshold`].
    pub fn with_mask_threshold(mut self, value: f32) -> Self {
        self.mask_threshold = value;
        self
    }

    /// Sets [`SamOptions::duplicate_iou`].
    pub fn with_duplicate_iou(mut self, value: f32) -> Self {
        self.duplicate_iou = value;
        self
    }

    /// Sets [`SamOptions::clip_to_mask`].
    pub fn with_clip_to_mask(mut self, value: bool) -> Self {
        self.clip_to_mask = value;
        self
    }

    /// Sets [`SamOptions::threads`].
    pub fn with_threads(mut self, value: usize) -> Self {
        self.threads = value;
        self
    }

    /// Sets [`SamOptions::cache`].
    pub fn with_cache(mut self, value: Option<PathBuf>) -> Self {
        self.cache = value;
        self
    }

    /// Sets [`SamOptions::max_prompts`].
    pub fn with_max_prompts(mut self, value: usize) -> Self {
        self.max_prompts = value;
        self
    }

    /// Sets [`SamOptions::max_points`].
    pub fn with_max_points(mut self, value: usize) -> Self {
        self.max_points = value;
        self
    }

    /// Sets [`SamOptions::runtime_log`].
    pub fn with_runtime_log(mut self, value: bool) -> Self {
        self.runtime_log = value;
        self
    }

    /// Checks the options [`SamSegmenter::from_files`] refuses: `duplicate_iou` in (0, 1],
    /// `mask_threshold` finite, `max_prompts` ≥ 1, `max_points` ≥ 3.
    pub fn validate(&self) -> Result<(), PerceptError> {
        check_options(self)
    }
}

impl Default for SamOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}
