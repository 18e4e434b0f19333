//! The crate's one error type.

use glam::DVec3;

use crate::source::Speed;

/// Everything that can go wrong in `gait`.
///
/// Every variant names the key, field, file or parameter at fault. Library code returns these
/// instead of panicking on bad input. A walk that cannot go on (no foothold, a target out of
/// reach) is not an error: it ends with a [`StopReason`](crate::StopReason).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A spline key (time or value) is NaN or infinite.
    #[error("spline key {index} is not finite")]
    NonFiniteKey {
        /// Index of the key.
        index: usize,
    },
    /// Spline key times are not strictly increasing.
    #[error("spline key times are not strictly increasing at key {index}")]
    UnsortedKeys {
        /// Index of the first key whose time is not greater than its predecessor's.
        index: usize,
    },
    /// Too few keys for the kind of spline.
    #[error("a {kind} spline needs at least {needed} keys, got {got}")]
    TooFewKeys {
        /// `"natural"`, `"clamped"` or `"periodic"`.
        kind: &'static str,
        /// Minimum number of keys.
        needed: usize,
        /// Number given.
        got: usize,
    },
    /// Key times and values differ in number.
    #[error("{times} key times but {values} key values")]
    KeyLengthMismatch {
        /// Number of times.
        times: usize,
        /// Number of values.
        values: usize,
    },
    /// A spline parameter (period, end slope) is unusable.
    #[error("invalid spline parameter `{field}` = {value}")]
    InvalidSplineParameter {
        /// `"period"`, `"start_slope"` or `"end_slope"`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A step phase outside [0, 1] or NaN.
    #[error("step phase {phase} is outside [0, 1]")]
    InvalidPhase {
        /// The rejected phase.
        phase: f64,
    },
    /// The gait source has no keyframes for this speed.
    #[error("no keyframes for speed {speed:?}")]
    MissingSpeed {
        /// The speed asked for.
        speed: Speed,
    },
    /// No subject with this id in a keyframe database.
    #[error("no subject `{id}` in the keyframe database")]
    UnknownSubject {
        /// The id asked for.
        id: String,
    },
    /// A keyframe database or converter input is malformed.
    #[error("{file}: `{field}`: {message}")]
    Data {
        /// The file (or `"<bundled>"`, `"<input>"`).
        file: String,
        /// The field or JSON path at fault, e.g. `"Free.HipAngles.X[12]"`.
        field: String,
        /// What is wrong there.
        message: String,
    },
    /// A JSON text could not be parsed.
    #[error("{file}: JSON: {source}")]
    Json {
        /// The file (or `"<input>"`).
        file: String,
        /// The parser's error (with line and column).
        #[source]
        source: serde_json::Error,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A walk was asked along an empty trajectory.
    #[error("the target trajectory is empty")]
    EmptyTrajectory,
    /// A trajectory point is NaN or infinite.
    #[error("trajectory point {index} is not finite: {point}")]
    NonFiniteTrajectory {
        /// Index of the point in the trajectory.
        index: usize,
        /// The point.
        point: DVec3,
    },
    /// A walk or walker option is unusable.
    #[error("invalid option `{field}` = {value}")]
    InvalidOption {
        /// The option's field name, e.g. `"max_turn_rad"`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The start of a walk is on no walk surface.
    #[error("no walk surface under the start position {position}")]
    StartOffSurface {
        /// The start position asked for.
        position: DVec3,
    },
    /// The keyframes give a degenerate gait for this body (no forward step).
    #[error("degenerate gait for this body: {message}")]
    DegenerateGait {
        /// What is degenerate.
        message: String,
    },
    /// An error from the digital human model.
    #[error(transparent)]
    Dhm(#[from] dhm::Error),
}

/// Shorthand for `Result<T, gait::Error>`.
pub type Result<T> = std::result::Result<T, Error>;
