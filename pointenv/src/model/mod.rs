//! The environment model (Q, W, obstacles) and its builder.

mod bridge;
mod buckets;
mod builder;
mod contacts;
mod evidence;
mod features;
mod grow;
mod headroom;
mod lattice;
mod layers;
pub(crate) mod normals;
mod nosings;
mod obstacles;
mod plane;
mod queries;
mod ramps;
mod stairs;
mod surface;
pub(crate) mod voxel;

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

pub use builder::{BuildStats, EnvironmentBuilder};
pub use features::{Landing, Ramp, RampRun, Segment, Stair};
pub use obstacles::{point_segment_distance, ObstacleGrid};

use crate::query::RegionId;
use surface::SurfaceIndex;
use voxel::{Columns, VoxelGrid};

/// What a point of Q is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PointClass {
    /// Part of walk-surface region `0`.
    Walk(RegionId),
    /// An obstacle: between foot and head height above a walk surface.
    Obstacle,
    /// Anything else: ceilings, walls above head height, relief below foot height.
    Other,
}

/// One walk-surface region W_k: a connected, near-planar patch a foot can stand on (a
/// floor, a landing, a ramp, one stair tread).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// Index in [`EnvironmentModel::regions`]; regions are sorted by area, largest first.
    pub id: RegionId,
    /// Indices into [`EnvironmentModel::q`] of the region's points.
    pub points: Vec<u32>,
    /// Area of its footprint (scanned plus bridged columns), m².
    pub area_m2: f64,
    /// Area bridged over gaps (blind spots, shadows), m², included in `area_m2`.
    pub bridged_area_m2: f64,
    /// Mean height of its points (m).
    pub height_m: f64,
    /// Centroid of its points.
    pub centroid: DVec3,
    /// Least-squares plane: upward unit normal.
    pub normal: DVec3,
    /// Least-squares plane: height at `centroid.xy` and gradient (dz/dx, dz/dy).
    pub gradient: DVec2,
    /// Slope of the fitted plane from horizontal, degrees.
    pub slope_deg: f64,
    /// Horizontal bounds `(min, max)` of its footprint.
    pub bounds: (DVec2, DVec2),
    /// Footprint columns `(ix, iy)` of the model's voxel grid, scanned ones first, then
    /// `bridged_columns` bridged ones.
    #[serde(skip)]
    pub(crate) columns: Vec<(u64, u64)>,
}

impl Region {
    /// Height of the region's fitted plane at `(x, y)`.
    pub fn plane_z(&self, x: f64, y: f64) -> f64 {
        crate::query::plane_height(self.centroid, self.gradient, x, y)
    }
}

/// The environment model: Q (downsampled points with normals), the walk-surface regions W
/// and the obstacles, with the spatial indexes that answer [`crate::WalkSurface`] and
/// [`crate::ObstacleQuery`].
#[derive(Debug, Clone)]
pub struct EnvironmentModel {
    params: EnvironmentBuilder,
    grid: VoxelGrid,
    q: Vec<DVec3>,
    /// Input points averaged into each point of Q.
    counts: Vec<u32>,
    normals: Vec<DVec3>,
    class: Vec<PointClass>,
    regions: Vec<Region>,
    stairs: Vec<Stair>,
    ramps: Vec<Ramp>,
    obstacles: Vec<u32>,
    columns: Columns,
    surface: SurfaceIndex,
    /// The stairs' nosing lines, which answer the walk surface near them.
    nosings: nosings::NosingIndex,
    obstacle_grid: ObstacleGrid,
    stats: BuildStats,
}

impl EnvironmentModel {
    /// The parameters it was built with.
    pub fn params(&self) -> &EnvironmentBuilder {
        &self.params
    }

    /// Q: the downsampled points, in voxel-key order.
    pub fn q(&self) -> &[DVec3] {
        &self.q
    }

    /// How many input points each point of Q averages (its voxel's count): a column's
    /// height is the count-weighted mean of its points, which is the mean of the raw points
    /// even when a floor straddles two voxels of one column.
    pub fn point_counts(&self) -> &[u32] {
        &self.counts
    }

    /// Unit normal of each point of Q (up for floors).
    pub fn normals(&self) -> &[DVec3] {
        &self.normals
    }

    /// What each point of Q is.
    pub fn classes(&self) -> &[PointClass] {
        &self.class
    }

    /// W: the walk-surface regions, largest first.
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }

    /// One region, or `None` for an id out of range.
    pub fn region(&self, id: RegionId) -> Option<&Region> {
        self.regions.get(id as usize)
    }

    /// The stairs: chains of tread regions, in no particular order.
    pub fn stairs(&self) -> &[Stair] {
        &self.stairs
    }

    /// The ramps: chains of sloped runs and landings, in no particular order.
    pub fn ramps(&self) -> &[Ramp] {
        &self.ramps
    }

    /// Indices into Q of the obstacle points.
    pub fn obstacles(&self) -> &[u32] {
        &self.obstacles
    }

    /// The obstacle index, for custom clearance queries.
    pub fn obstacle_grid(&self) -> &ObstacleGrid {
        &self.obstacle_grid
    }

    /// Total area of the walk surfaces, m².
    pub fn walkable_area_m2(&self) -> f64 {
        self.regions.iter().map(|r| r.area_m2).sum()
    }

    /// Counts and stage timings of the build.
    pub fn stats(&self) -> &BuildStats {
        &self.stats
    }

    /// Side of the voxels of Q (m).
    pub fn voxel_size(&self) -> f64 {
        self.grid.size
    }

    /// The footprint columns of a region as xy centres: scanned, then bridged.
    pub fn region_footprint(&self, id: RegionId) -> impl Iterator<Item = DVec2> + '_ {
        self.region(id)
            .into_iter()
            .flat_map(|r| r.columns.iter().map(|&(x, y)| self.grid.column_centre(x, y)))
    }
}
