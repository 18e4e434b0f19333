//! The query traits: the seams through which everything downstream sees the environment.
//!
//! [`EnvironmentModel`](crate::EnvironmentModel) implements both; a tool with its own map
//! (a mesh, a BIM model) can implement them and drive route search and walking unchanged.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

/// Index of a walk-surface region W_k.
pub type RegionId = u32;

/// A vertical cylinder: a disk of `radius` around `centre.xy`, from `z_min` to `z_max`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cylinder {
    /// Axis position (only x and y are used).
    pub centre: DVec2,
    /// Radius (m).
    pub radius: f64,
    /// Bottom height (m).
    pub z_min: f64,
    /// Top height (m).
    pub z_max: f64,
}

impl Cylinder {
    /// The cylinder of `radius` centred on `centre`, reaching `half_height` above and below.
    pub fn around(centre: DVec3, radius: f64, half_height: f64) -> Self {
        Self {
            centre: centre.truncate(),
            radius,
            z_min: centre.z - half_height,
            z_max: centre.z + half_height,
        }
    }

    /// True when `p` lies inside (boundary included).
    pub fn contains(&self, p: DVec3) -> bool {
        p.z >= self.z_min
            && p.z <= self.z_max
            && p.truncate().distance_squared(self.centre) <= self.radius * self.radius
    }
}

/// A region's share of the points inside a cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegionHit {
    /// The region.
    pub region: RegionId,
    /// How many of its points lie inside.
    pub count: usize,
    /// Centroid of those points.
    pub centroid: DVec3,
}

/// The walk surface found under a point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Support {
    /// Surface height (m).
    pub z: f64,
    /// The region.
    pub region: RegionId,
    /// True when the spot is a bridged gap (no scanned point there, the surface was
    /// continued over a blind spot or shadow).
    pub bridged: bool,
}

/// A sample point of the walk surfaces, for building a route graph.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSample {
    /// Position on the surface (m).
    pub position: DVec3,
    /// The region.
    pub region: RegionId,
}

/// Walk surfaces W: where a foot can stand.
///
/// What callers rely on: lengths and heights in metres, Z up; region ids dense in
/// `0..region_count()` and the same in every answer; answers that depend only on the
/// arguments (the route graph asks from several threads, so `routegraph::RouteGraph::build`
/// also needs the implementor to be `Sync`). An implementor that is not a scan (a mesh, a
/// BIM model) answers as if its surfaces were sampled at the model's resolution: see
/// [`WalkSurface::regions_in_cylinder`].
pub trait WalkSurface {
    /// Regions with points inside `cyl`, most points first (ties by region id), each with
    /// the centroid of its points inside. Empty when none (or `cyl` is not finite).
    ///
    /// `count` is a number of surface samples, and callers judge by it: the walker takes
    /// a region as a foothold only where it has at least `gait::WalkOptions::
    /// min_foothold_points` samples inside the foot's cylinder (default 3, so that one
    /// stray point is no floor). A surface that is not a scan should count its samples
    /// on a lattice of about the model's voxel (5 cm), not report 1.
    fn regions_in_cylinder(&self, cyl: &Cylinder) -> Vec<RegionHit>;

    /// The surface under `xy` whose height is nearest to `near_z`, within `max_dz`.
    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support>;

    /// The highest surface under `p` that is not above `p.z + tolerance`.
    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support>;

    /// Number of regions; ids are `0..region_count()`.
    fn region_count(&self) -> usize;

    /// Samples of every region on a square lattice of `spacing` metres (at least one per
    /// region), for graph building.
    fn surface_samples(&self, spacing: f64) -> Vec<SurfaceSample>;
}

/// Obstacles: what a body must keep clear of.
pub trait ObstacleQuery {
    /// Horizontal distance from `at` to the nearest obstacle point whose height lies
    /// between `at.z + foot` and `at.z + head`; `max_radius` when none is nearer.
    fn clearance(&self, at: DVec3, foot: f64, head: f64, max_radius: f64) -> f64;

    /// 3D distance from the segment `a`–`b` (a body segment's axis) to the nearest obstacle
    /// point; `max_radius` when none is nearer.
    fn segment_clearance(&self, a: DVec3, b: DVec3, max_radius: f64) -> f64;
}

/// One column of measured walk surface: where, how high, from how many raw points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceColumn {
    /// Horizontal position: the mean of the column's points (m).
    pub xy: DVec2,
    /// Height: the mean of the raw points of the column's walk surface within the asked
    /// height band (m).
    pub z: f64,
    /// Raw points behind it (1 for a surface that is not a scan).
    pub points: u32,
}

/// How well the scan resolves the walk surface around a place: what a criterion needs to
/// say how far its measurement can be trusted.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScanQuality {
    /// Root mean square residual of the column heights about a local plane fit (m): the
    /// surface's own noise at the model's resolution. 0 for an exact surface.
    pub surface_rms_m: f64,
    /// The scanner's range noise estimated from it: `surface_rms_m · sqrt(points per
    /// column)` (a column height averages that many raw points). 0 for an exact surface.
    pub range_noise_m: f64,
    /// Columns of walk surface in the disk.
    pub columns: usize,
    /// Raw points per m² on the walk surface in the disk.
    pub density_per_m2: f64,
    /// Share of the walk-surface columns in the disk that were scanned (the others were
    /// bridged over a blind spot), 0–1.
    pub scanned_fraction: f64,
    /// The column at the centre was bridged (no point of its own).
    pub bridged: bool,
    /// Side of the model's voxels (m).
    pub voxel_m: f64,
    /// Side of the model's columns (m): the horizontal resolution of a height.
    pub column_m: f64,
}

/// What the walk surface's measurement rests on: its columns and their noise. The built
/// [`EnvironmentModel`](crate::EnvironmentModel) answers from its scan; an exact surface (a
/// mesh, a BIM model) returns its heights with one point each and a zero noise.
pub trait SurfaceEvidence {
    /// Appends to `out` the walk-surface columns whose centres lie within `radius` of
    /// `centre`, each with its height within `z_min..=z_max` (columns with no walk surface
    /// in that band are left out).
    fn surface_columns(
        &self,
        centre: DVec2,
        radius: f64,
        z_min: f64,
        z_max: f64,
        out: &mut Vec<SurfaceColumn>,
    );

    /// Horizontal spacing of the columns (m): the resolution of a height.
    fn column_size(&self) -> f64;

    /// How well the surface within `radius` of `at.xy` and near `at.z` (±0.1 m) is
    /// resolved; `None` when there is too little surface there for a plane.
    fn scan_quality(&self, at: DVec3, radius: f64) -> Option<ScanQuality>;
}
