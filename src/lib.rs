//! scanwalk: a digital human walks, step by step, through a building as it really is (a 3D
//! laser scan), and the walk is turned into accessibility figures.
//!
//! This facade re-exports the crate family and hosts the `scanwalk` command line:
//!
//! * [`pointenv`]: point clouds in; the environment model (Q, walk surfaces W, obstacles);
//!   synthetic scanned buildings.
//! * [`routegraph`]: the route graph G_N and the target trajectory S^0.
//! * [`dhm`]: the digital human (skeleton, body dimensions, kinematics, IK, BVH).
//! * [`gait`]: gait keyframes, C2 splines and the per-step walking engine.
//! * [`accessibility`]: criteria, rule sets and reports.
#![warn(missing_docs)]

pub use accessibility;
pub use dhm;
pub use gait;
/// The glam of every crate's API.
pub use glam;
pub use pointenv;
pub use routegraph;

pub mod edge_profile;
pub mod evaluation_report;
pub mod place_picture;
pub mod plan;
pub mod report;
pub mod scenario;
pub mod scene;
pub mod stick;
pub mod viewer;
