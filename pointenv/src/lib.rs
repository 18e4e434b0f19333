//! Environment model from a scanned point cloud (SPEC §1).
//!
//! * [`io`] reads PLY, PCD, LAS/LAZ, E57 and XYZ/CSV text into one [`PointCloud`].
//! * [`EnvironmentBuilder`] turns a cloud into an [`EnvironmentModel`]: Q (voxel-downsampled,
//!   with normals), W (walk-surface regions) and obstacles.
//! * [`WalkSurface`] and [`ObstacleQuery`] are the seams: everything downstream asks the
//!   environment only through them, so another map (a mesh, a BIM model) can drive it.
//! * [`synth`] generates scanned synthetic buildings with their ground truth.
#![warn(missing_docs)]

pub mod cloud;
pub mod error;
pub mod fit;
pub mod io;
pub mod model;
pub mod query;
pub mod synth;

pub use cloud::{PointCloud, PointSource};
pub use error::{Error, Result};
/// The glam whose `f64` types (`DVec3`, `DVec2`, ...) this crate's API takes and returns,
/// so that a user need not match its version by hand.
pub use glam;
pub use model::{
    EnvironmentBuilder, EnvironmentModel, Landing, PointClass, Ramp, RampRun, Region, Segment,
    Stair,
};
pub use query::{
    BuildingFeatures, Cylinder, Environment, MeasureAccuracy, ObstacleQuery, RegionHit, RegionId,
    RegionPlane, ScanQuality, Support, SurfaceColumn, SurfaceEvidence, SurfaceSample, WalkSurface,
};
