#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod body_gait;
pub mod convert;
pub mod curves;
pub mod database;
pub mod error;
pub mod foothold;
pub mod footing;
pub mod keyframes;
mod kinematics;
pub mod motion;
pub mod posture;
pub mod source;
pub mod spatiotemporal;
pub mod spline;
pub mod stair_posture;
pub mod stairs;
pub mod terrain;
pub mod testing;
pub mod walker;

pub use body_gait::{BodyGait, FRAMES_PER_STEP};
pub use curves::SwingPath;
pub use database::{KeyframeDatabase, Subject};
pub use error::{Error, Result};
pub use foothold::{Foothold, FootholdHit, FootholdProbe, MostPoints};
/// The glam whose `f64` types (`DVec3`, `DVec2`, ...) this crate's API takes and returns,
/// so that a user need not match its version by hand.
pub use glam;
pub use keyframes::KeyframeTrack;
pub use posture::TargetPosture;
pub use source::{Channel, GaitSource, GaitTiming, Keyframe, Speed, CHANNEL_COUNT};
pub use spline::{CubicSpline, EndCondition};
pub use walker::{
    BlockedRiser, FootholdSearch, Footprint, FootprintSummary, ProbeRule, Resample, StageTimings,
    StairPattern, StairStep, SteerFrom, Step, StepOutcome, StepRecord, StopReason, Walk,
    WalkOptions, WalkState, WalkSummary, Walker,
};
