//! The observation layer's error type.

use std::path::{Path, PathBuf};

/// Everything that can go wrong while turning an input file into an [`Observation`].
///
/// Every message is a single line that names the file, the line (text formats), byte offset
/// (binary formats) or field (JSON), and what was expected, so a command-line tool can print it
/// as is.
///
/// [`Observation`]: super::Observation
#[derive(Debug, thiserror::Error)]
pub enum ObserveError {
    /// The file could not be opened or read.
    #[error("{}: cannot read the file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The path is a folder, a FIFO, a socket or a device, not a regular file.
    #[error("{}: is {kind}; expected a regular file", path.display())]
    NotAFile {
        /// The path.
        path: PathBuf,
        /// What it is ("a directory", "a FIFO", …).
        kind: &'static str,
    },
    /// The file is empty (or holds only whitespace and comments).
    #[error("{}: the file is empty, expected {expected}", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
        /// What the format needs.
        expected: String,
    },
    /// The extension (or the format override) names no supported format.
    #[error(
        "{}: unknown input format {extension:?}; expected one of: png, jpg, jpeg, bmp, gif, tif, \
         tiff, webp, pgm, pbm, ppm, pnm (mask images), off, obj (meshes), txt, xyz, ply (point \
         clouds), json (COCO instances)",
        path.display()
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// The extension that was found (empty when there is none).
        extension: String,
    },
    /// A text file has an unexpected token on a line.
    #[error("{}:{line}: expected {expected}, found {found}", path.display())]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What the parser wanted.
        expected: String,
        /// What it found (quoted, shortened).
        found: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("{}: {location}: coordinate {value} is not finite, expected a finite number", path.display())]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// `line N`, `vertex N` or `byte N`.
        location: String,
        /// The offending value.
        value: f64,
    },
    /// A binary body (PLY) ended before the header's element counts were read.
    #[error(
        "{}: binary body too short at byte {offset}: expected {expected} bytes for {what}, found {found}",
        path.display()
    )]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Byte offset where reading stopped.
        offset: usize,
        /// What was being read.
        what: String,
        /// Bytes needed.
        expected: usize,
        /// Bytes left.
        found: usize,
    },
    /// A format feature that is not supported (PLY format, property type, ...).
    #[error("{}: {location}: unsupported {what} {found:?}; expected {expected}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// Where (`line N`, a field name).
        location: String,
        /// What kind of thing is unsupported.
        what: String,
        /// The value found.
        found: String,
        /// What is supported.
        expected: String,
    },
    /// The body contradicts the header's counts (OFF, PLY).
    #[error("{}: {location}: {message}", path.display())]
    Count {
        /// The file.
        path: PathBuf,
        /// Where (`line N`, `end of file`).
        location: String,
        /// What was expected and found.
        message: String,
    },
    /// A face refers to a vertex that does not exist.
    #[error(
        "{}: line {line}: vertex index {index} out of range, expected 0 <= index < {vertices} \
         (the vertex count)",
        path.display()
    )]
    IndexOutOfRange {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// The index as written in the file.
        index: i64,
        /// The number of vertices.
        vertices: usize,
    },
    /// The geometry is unusable (no points, all points coincide, no faces, ...).
    #[error("{}: degenerate input: {message}", path.display())]
    Degenerate {
        /// The file (or a description of an in-memory input).
        path: PathBuf,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The image decoder failed (corrupt or truncated file, unsupported encoding).
    #[error("{}: cannot decode the image: {message}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// The decoder's message (one line).
        message: String,
    },
    /// The image exceeds the configured decoding limits.
    #[error(
        "{}: image of {width}x{height} pixels exceeds the limit of {limit} (ObserveOptions::{option})",
        path.display()
    )]
    ImageTooLarge {
        /// The file.
        path: PathBuf,
        /// Width claimed by the header (0 when unknown).
        width: u64,
        /// Height claimed by the header (0 when unknown).
        height: u64,
        /// The limit, in words (e.g. `16384 pixels per side`).
        limit: String,
        /// The option that sets the limit.
        option: String,
    },
    /// JSON that does not parse.
    #[error("{}: invalid JSON at line {line}, column {column}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A field of a JSON document (COCO) is missing or has an unexpected value.
    #[error("{}: field `{field}`: {message}", path.display())]
    Field {
        /// The file.
        path: PathBuf,
        /// The field, as a path (`annotations[3].segmentation.counts`).
        field: String,
        /// What was expected and found.
        message: String,
    },
    /// A requested annotation, image or category does not exist.
    #[error("{}: {what} not found; {hint}", path.display())]
    NotFound {
        /// The file.
        path: PathBuf,
        /// What was looked for (`annotation id 12`).
        what: String,
        /// What exists instead.
        hint: String,
    },
    /// The options are inconsistent or out of range.
    #[error("invalid option `{option}`: {message}")]
    InvalidOption {
        /// The option's name.
        option: String,
        /// What was expected and found.
        message: String,
    },
}

/// Shortens and quotes a token for an error message (never more than one line).
pub(crate) fn quote(s: &str) -> String {
    const MAX: usize = 40;
    let t: String = s.chars().take(MAX).collect();
    if s.chars().count() > MAX {
        format!("{:?}...", t)
    } else if s.is_empty() {
        "nothing".to_string()
    } else {
        format!("{:?}", t)
    }
}

/// Replaces line breaks by spaces so that an upstream message stays on one line.
pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

pub(crate) fn io_error(path: &Path, source: std::io::Error) -> ObserveError {
    ObserveError::Io {
        path: path.to_path_buf(),
        source,
    }
}
