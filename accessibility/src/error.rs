//! The crate's one error type.

/// Result with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong setting up or running an evaluation. Findings about the
/// building (an unreachable goal, a narrow door) are not errors: they are in the
/// [`Evaluation`](crate::Evaluation).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A profile field is out of range.
    #[error("invalid profile `{profile}`: `{field}` = {value}: {reason}")]
    InvalidProfile {
        /// The profile's name.
        profile: String,
        /// The field at fault.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// A profile name that is none of the known ones.
    #[error("unknown profile `{0}` (use adult, elderly, child or wheelchair)")]
    UnknownProfile(String),
    /// A rule set name that is none of the known ones.
    #[error("unknown rule set `{0}` (use ada2010 or japan)")]
    UnknownRuleSet(String),
    /// A start or goal is NaN or infinite.
    #[error("the {which} point [{}, {}, {}] is not a finite position", point[0], point[1], point[2])]
    NonFinitePoint {
        /// `"start"` or `"goal"` (or the pair's name).
        which: String,
        /// The point as given.
        point: [f64; 3],
    },
    /// A route or trajectory with nothing in it.
    #[error("empty route: {0}")]
    EmptyRoute(String),
    /// No pairs or no profiles to evaluate.
    #[error("nothing to evaluate: {0}")]
    NothingToEvaluate(&'static str),
    /// The route planner refused the input (a point off every surface, bad parameters).
    #[error("route: {0}")]
    Route(#[from] routegraph::Error),
    /// The body could not be built.
    #[error("body: {0}")]
    Body(#[from] dhm::Error),
    /// The walker refused the input.
    #[error("walk: {0}")]
    Gait(#[from] gait::Error),
    /// One pair of a whole-building evaluation failed.
    #[error("pair `{name}` ({profile}): {source}")]
    Pair {
        /// The pair's name.
        name: String,
        /// The profile.
        profile: String,
        /// What went wrong.
        source: Box<Error>,
    },
}
