//! The query traits: the seams through which everything downstream sees the environment.
//!
//! [`EnvironmentModel`](crate::EnvironmentModel) implements all four: [`WalkSurface`]
//! (where a foot can stand), [`ObstacleQuery`] (what a body keeps clear of),
//! [`SurfaceEvidence`] (what a measurement of the surface rests on) and
//! [`BuildingFeatures`] (stairs, ramps and each region's plane). A tool with its own map (a
//! mesh, a BIM model) implements them and drives route search, walking and the
//! accessibility evaluation unchanged; [`Environment`] names the four together.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::model::{Ramp, Region, Stair};

/// Index of a walk-surface region W_k.
pub type RegionId = u32;

/// A vertical cylinder: a disk of `radius_m` around `centre.xy`, from `z_min` to `z_max`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cylinder {
    /// Axis position (only x and y are used).
    pub centre: DVec2,
    /// Radius (m).
    pub radius_m: f64,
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
            radius_m: radius,
            z_min: centre.z - half_height,
            z_max: centre.z + half_height,
        }
    }

    /// True when `p` lies inside (boundary included).
    pub fn contains(&self, p: DVec3) -> bool {
        p.z >= self.z_min
            && p.z <= self.z_max
            && p.truncate().distance_squared(self.centre) <= self.radius_m * self.radius_m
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

/// The accuracy an environment's measures are validated to, each as an expanded uncertainty
/// (`2u`): the floor under every uncertainty the accessibility criteria report, to which
/// the scan's own noise and density at each place add. A built model of a scan has
/// [`MeasureAccuracy::SCAN`]; an exact map (a BIM model) [`MeasureAccuracy::EXACT`]; a tool
/// whose map has a known error (a photogrammetric mesh) gives its own.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeasureAccuracy {
    /// Clear widths between obstacles (m).
    pub width_m: f64,
    /// Heights of surfaces: level changes, risers, rises (m).
    pub height_m: f64,
    /// Lengths along the floor from region footprints: landings (m).
    pub length_m: f64,
    /// Goings of stairs, nosing to nosing (m).
    pub going_m: f64,
    /// Slopes of surfaces (degrees).
    pub slope_deg: f64,
}

impl MeasureAccuracy {
    /// The built model of a scan at its default 5 cm voxels, measured against synthetic
    /// truth: widths from clearance cylinders within 1 cm (routegraph's tests: within 2 cm
    /// of the truth); heights from column and region heights within 3 mm (voxel means of
    /// points with 3 mm range noise: the synthetic office's floors measure within 2 mm);
    /// lengths from region footprints within half a voxel (25 mm); goings from the stair
    /// detector's nosing lines within 1 cm (pointenv's stair tests); slopes from plane
    /// fits within 0.25°.
    pub const SCAN: MeasureAccuracy = MeasureAccuracy {
        width_m: 0.01,
        height_m: 0.003,
        length_m: 0.025,
        going_m: 0.01,
        slope_deg: 0.25,
    };

    /// An exact environment: no floor (what remains is the sampling of its surface).
    pub const EXACT: MeasureAccuracy = MeasureAccuracy {
        width_m: 0.0,
        height_m: 0.0,
        length_m: 0.0,
        going_m: 0.0,
        slope_deg: 0.0,
    };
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

    /// The accuracy the environment's measures are validated to (see [`MeasureAccuracy`]).
    fn accuracy(&self) -> MeasureAccuracy;
}

/// A walk-surface region's plane and extent: what the criteria read of a region (its
/// height, its slope, where it is).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegionPlane {
    /// Centroid of the region's surface (m).
    pub centroid: DVec3,
    /// Mean height of the surface (m).
    pub height_m: f64,
    /// The plane's gradient (dz/dx, dz/dy) through `centroid`.
    pub gradient: DVec2,
    /// The plane's slope from horizontal (degrees).
    pub slope_deg: f64,
    /// Horizontal bounds `(min, max)` of its footprint (m).
    pub bounds: (DVec2, DVec2),
    /// Area of its footprint (m²).
    pub area_m2: f64,
}

impl RegionPlane {
    /// Height of the plane at `(x, y)`.
    pub fn plane_z(&self, x: f64, y: f64) -> f64 {
        plane_height(self.centroid, self.gradient, x, y)
    }
}

/// Height at `(x, y)` of the plane through `centroid` with `gradient` (dz/dx, dz/dy).
pub(crate) fn plane_height(centroid: DVec3, gradient: DVec2, x: f64, y: f64) -> f64 {
    centroid.z + gradient.x * (x - centroid.x) + gradient.y * (y - centroid.y)
}

impl From<&Region> for RegionPlane {
    fn from(r: &Region) -> Self {
        RegionPlane {
            centroid: r.centroid,
            height_m: r.height_m,
            gradient: r.gradient,
            slope_deg: r.slope_deg,
            bounds: r.bounds,
            area_m2: r.area_m2,
        }
    }
}

/// The building's elements as the environment knows them: its stairs and ramps (whose
/// treads, runs and landings are regions of the [`WalkSurface`]), each region's plane, and
/// the resolution its places are known to. The route graph marks stair edges from
/// [`stairs`](Self::stairs); the accessibility criteria judge the stairs and ramps and read
/// heights and slopes from [`region_plane`](Self::region_plane).
///
/// What callers rely on: region ids as [`WalkSurface`]'s; a stair's `treads`, `bottom` and
/// `top` and a ramp run's and landing's `region` are such ids; metres and degrees. Every
/// method but [`resolution_m`](Self::resolution_m) has a default: an environment that knows
/// no stairs or ramps returns none (a stair is then only steps between regions, routed but
/// not audited as a flight), and one without region planes leaves out what needs them
/// (e.g. slope findings).
pub trait BuildingFeatures {
    /// The stairs, in id order (`stairs()[k].id == k`).
    fn stairs(&self) -> &[Stair] {
        &[]
    }

    /// The ramps, in id order (`ramps()[k].id == k`).
    fn ramps(&self) -> &[Ramp] {
        &[]
    }

    /// Region `id`'s plane and extent; `None` for an unknown id (or when not known).
    fn region_plane(&self, id: RegionId) -> Option<RegionPlane> {
        let _ = id;
        None
    }

    /// Appends to `out` the centres of region `id`'s footprint cells (cells of
    /// [`resolution_m`](Self::resolution_m)), for lengths measured across a region (a
    /// landing's depth, a tread's going). Default: none (those lengths are then left out).
    fn region_footprint(&self, id: RegionId, out: &mut Vec<DVec2>) {
        let _ = (id, out);
    }

    /// Appends to `out` the surface points of region `id` (a scan's points; an exact
    /// surface's samples on a lattice of about [`resolution_m`](Self::resolution_m)), for
    /// the plane fits that measure slopes with their uncertainty. Default: none (the slope
    /// is then the region plane's, with the method's validated uncertainty).
    fn region_points(&self, id: RegionId, out: &mut Vec<DVec3>) {
        let _ = (id, out);
    }

    /// The size of the smallest cell the environment resolves (m, ≥ 0): a scan's voxel; for
    /// an exact surface, the spacing it answers [`WalkSurface`]'s counts on (or 0). Criteria
    /// use it as the least distance two measured places can be apart (a footprint's cell
    /// added to the lengths measured across it).
    fn resolution_m(&self) -> f64;
}

/// Everything the accessibility evaluation asks of an environment: the four query traits,
/// and `Sync` (evaluations run on several threads). Implemented for every type that has
/// them, so a caller never implements it; take `&dyn Environment` to accept any.
pub trait Environment:
    WalkSurface + ObstacleQuery + SurfaceEvidence + BuildingFeatures + Sync
{
}

impl<T: WalkSurface + ObstacleQuery + SurfaceEvidence + BuildingFeatures + Sync + ?Sized>
    Environment for T
{
}
