#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod anthropometry;
pub mod body;
pub mod bvh;
pub mod capacity;
pub mod error;
pub mod fk;
pub mod ik;
pub mod joint;
pub mod pose;
pub mod skeleton;

pub use anthropometry::{DumasTable, Gyration, SegmentKind, SegmentRow, Sex};
pub use body::{Body, BodyDimensions, BodySegment};
pub use bvh::{BvhOptions, BvhUnits, Motion};
pub use capacity::{AgeGroup, StepCapacity};
pub use error::{Error, Result};
pub use fk::WorldTransforms;
/// The glam whose `f64` types (`DVec3`, `DVec2`, ...) this crate's API takes and returns,
/// so that a user need not match its version by hand.
pub use glam;
pub use ik::{
    Anchor, CcdIk, IkGoal, IkOutcome, IkSolution, IkSolver, LegIk, TwoLinkLegIk, TwoLinkOutcome,
    HIP_SYMMETRY_COUPLING,
};
pub use joint::{
    Axis, Dof, DofSpec, Joint, JointLimits, LegDofs, Side, DOF_COUNT, JOINT_COUNT, JOINT_DOF_COUNT,
    ROOT_DOF_COUNT,
};
pub use pose::Pose;
pub use skeleton::{FootPoint, Skeleton};
