//! The one error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong while reading a cloud or building the environment model.
///
/// Every variant names what is at fault (file, line, field or parameter) so that the
/// message alone tells a user what to fix.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    // ---- input / output -------------------------------------------------------------
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The file's extension names no format this crate reads or writes.
    #[error(
        "{path}: unknown point-cloud format (use .ply, .pcd, .las, .laz, .e57, .xyz, .txt or .csv)"
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The file is malformed: a bad header, a truncated body, a value that does not parse.
    #[error("{path}: {format} file is malformed: {reason}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The format being read ("PLY", "PCD", ...).
        format: &'static str,
        /// What is wrong, naming the line, element or field where known.
        reason: String,
    },
    /// The file is well formed but holds no usable point.
    #[error("{path}: the cloud is empty ({dropped} of {read} points dropped as non-finite)")]
    EmptyCloud {
        /// The file.
        path: PathBuf,
        /// Records read.
        read: u64,
        /// Records dropped.
        dropped: u64,
    },

    /// The file uses a feature of its format that this crate does not read or write
    /// (a PLY vertex without `x`, a LAS coordinate outside the integer range, ...).
    #[error("{path}: {format}: {what} is not supported")]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// The format ("PLY", "LAS", ...).
        format: &'static str,
        /// What is not supported, naming the field or value.
        what: String,
    },
    /// Per-point data handed to a writer does not have one value per point.
    #[error("{path}: field `{field}` has {found} values for {expected} points")]
    FieldLength {
        /// The file being written.
        path: PathBuf,
        /// The field's name (`intensity`, `colors` or an extra scalar field).
        field: String,
        /// Points in the cloud.
        expected: usize,
        /// Values given.
        found: usize,
    },

    // ---- environment model -----------------------------------------------------------
    /// A builder parameter is out of its valid range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name as in [`crate::EnvironmentBuilder`].
        name: &'static str,
        /// The value given.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// The cloud has too few finite points to build a model.
    #[error("the cloud has {points} usable points; at least {needed} are needed to build a model")]
    TooFewPoints {
        /// Finite points in the cloud.
        points: usize,
        /// Minimum needed.
        needed: usize,
    },
    /// A streamed source delivered other points on its second pass than on its first (a
    /// file changed while it was modelled).
    #[error("the cloud changed while it was read: {first} finite points on the first pass, {second} on the second")]
    SourceChanged {
        /// Finite points of the first pass.
        first: u64,
        /// Finite points of the second.
        second: u64,
    },
    /// No walk surface was found: no near-horizontal patch large enough to stand on.
    #[error("no walk surface found among {q_points} points (largest near-horizontal patch: {largest_patch_m2:.2} m²); check the up axis and units")]
    NoWalkSurface {
        /// Points of Q.
        q_points: usize,
        /// Area of the largest candidate patch.
        largest_patch_m2: f64,
    },

    // ---- synthetic buildings -----------------------------------------------------------
    /// A synthetic-building spec ([`crate::synth::OfficeSpec`]) or scan option
    /// ([`crate::synth::ScanOptions`]) is invalid or does not fit the building.
    #[error("invalid synthetic building: `{field}` = {value}: {reason}")]
    InvalidSpec {
        /// The field at fault, as spelled in the spec (`door_widths_m.room_s2`, ...).
        field: String,
        /// The value given, as text.
        value: String,
        /// Why it is invalid, with the allowed range or the space available.
        reason: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
