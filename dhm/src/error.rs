//! The crate's one error type.

use glam::DVec3;

/// Everything that can go wrong in `dhm`.
///
/// Every variant names the field, degree of freedom, file line or parameter at fault, so a
/// caller can report it without guessing. Library code returns these instead of panicking on
/// bad input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A body dimension is not finite, not positive, or out of its plausible range.
    #[error("invalid body dimension `{field}` = {value}: {reason}")]
    InvalidDimension {
        /// The field of [`crate::BodyDimensions`] (or argument) at fault, e.g. `"stature"`.
        field: &'static str,
        /// The rejected value (metres or kilograms).
        value: f64,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// Joint limits that are not finite or whose minimum exceeds their maximum.
    #[error("invalid limits for `{dof}`: min {min} rad, max {max} rad")]
    InvalidLimits {
        /// Name of the degree of freedom, e.g. `"knee_r_flexion"`.
        dof: &'static str,
        /// Requested lower limit (radians).
        min: f64,
        /// Requested upper limit (radians).
        max: f64,
    },
    /// A pose holds a NaN or infinite value.
    #[error("pose value `{field}` is not finite")]
    NonFinitePose {
        /// `"root_position"`, `"root_orientation"` or the name of a degree of freedom.
        field: &'static str,
    },
    /// An IK target is NaN or infinite.
    #[error("IK target {target} is not finite")]
    NonFiniteTarget {
        /// The rejected target (world frame, metres).
        target: DVec3,
    },
    /// A solver parameter (tolerance, iteration count, ...) is unusable.
    #[error("invalid solver parameter `{field}` = {value}")]
    InvalidParameter {
        /// The parameter's field name, e.g. `"tolerance"`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// No degree of freedom (or joint) has this name.
    #[error("unknown degree of freedom or joint `{name}`")]
    UnknownName {
        /// The name that was looked up.
        name: String,
    },
    /// The anthropometric table could not be parsed.
    #[error("anthropometry table, line {line}: {message}")]
    Anthropometry {
        /// 1-based line number in the CSV text.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// A BVH text could not be parsed.
    #[error("BVH, line {line}: {message}")]
    BvhParse {
        /// 1-based line number.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// A well-formed BVH that does not describe this crate's skeleton.
    #[error("BVH does not match the dhm skeleton: {message}")]
    BvhMismatch {
        /// Which joint or channel differs.
        message: String,
    },
    /// A motion that cannot be exported (bad frame time, non-finite pose, ...).
    #[error("invalid motion, `{field}`: {message}")]
    InvalidMotion {
        /// `"frame_time_s"` or `"poses[i]"`-like description of the field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// Writing or reading a file failed.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
}

/// Shorthand for `Result<T, dhm::Error>`.
pub type Result<T> = std::result::Result<T, Error>;
