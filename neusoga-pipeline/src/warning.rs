//! [`Warning`]: what a run did that its user may not expect. Each is listed in `report.json`'s
//! `warnings` (tagged by `kind`) and printed by the CLI as one `warning: …` line on stderr.

use std::fmt;

use serde::Serialize;

/// Something a run did that its user may not expect; the run still succeeded.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// A command-line option given for an input it does not apply to (it was ignored).
    OptionIgnored {
        /// The option, as written (`--threshold`).
        option: String,
        /// The inputs it applies to (`mask images`).
        applies_to: String,
        /// The kind of input it was given for (`point cloud`).
        input: String,
    },
    /// A few points lie far from the rest of a cloud or mesh and decide the canvas, on which
    /// the rest is then small.
    Outliers {
        /// Points farther from the centre of the rest than `OUTLIER_FACTOR` times its extent.
        points: usize,
        /// The farthest of them, in units of the rest's extent.
        farthest: f64,
        /// The smallest `--trim` fraction that leaves them out.
        trim: f64,
    },
    /// Points left off the canvas by [`crate::observe::PointOptions::trim`].
    Trimmed {
        /// How many.
        points: usize,
        /// Of how many.
        of: usize,
    },
    /// The model's Betti numbers differ from the observation's (the reasons are in `lost`).
    TopologyChanged {
        /// The observation's `[b0, b1]`.
        observed: [usize; 2],
        /// The model's `[b0, b1]`.
        model: [usize; 2],
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::OptionIgnored {
                option,
                applies_to,
                input,
            } => write!(
                f,
                "{option} applies to {applies_to}, not to this {input}; ignored"
            ),
            Warning::Outliers {
                points,
                farthest,
                trim,
            } => write!(
                f,
                "{points} point(s) lie up to {farthest:.0}x the extent of the rest away from it and decide the canvas, on which the rest is small; --trim {trim} leaves them out"
            ),
            Warning::Trimmed { points, of } => {
                write!(f, "--trim left {points} of {of} point(s) off the canvas")
            }
            Warning::TopologyChanged { observed, model } => write!(
                f,
                "the model's Betti numbers (b0 {}, b1 {}) differ from the observation's (b0 {}, b1 {}); report.json's `lost` says why",
                model[0], model[1], observed[0], observed[1]
            ),
        }
    }
}
