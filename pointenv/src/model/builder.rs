//! [`EnvironmentBuilder`]: cloud → Q → normals → W → obstacles, stage by stage.

use std::time::Instant;

use glam::{DVec2, DVec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::bridge::{self, Ctx, Footprint, Union};
use super::grow::{self, CoarseHeights, GrowParams, Grown, SurfaceHeights, NONE};
use super::headroom;
use super::lattice;
use super::layers::Layers;
use super::obstacles::{self, ObstacleGrid};
use super::plane::PlaneFit;
use super::surface::{ColumnSurface, SurfaceIndex};
use super::voxel::{self, Columns, VoxelGrid};
use super::{features, normals, nosings, EnvironmentModel, PointClass, Region};
use crate::error::{Error, Result};
use crate::{PointCloud, PointSource};

/// Builds an [`EnvironmentModel`] from a point cloud. Every field has a documented default
/// suited to indoor scans of buildings in metres.
///
/// ```
/// use pointenv::{EnvironmentBuilder, PointCloud};
/// use glam::DVec3;
/// // A 4 m × 3 m floor sampled every 2 cm.
/// let pts = (0..200).flat_map(|i| (0..150).map(move |j| {
///     DVec3::new(i as f64 * 0.02, j as f64 * 0.02, 0.0)
/// })).collect();
/// let model = EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).unwrap();
/// assert_eq!(model.regions().len(), 1);
/// assert!((model.walkable_area_m2() - 12.0).abs() < 0.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct EnvironmentBuilder {
    /// Voxel side for downsampling Q (m). Default 0.05.
    pub voxel_size_m: f64,
    /// Neighbourhood radius for normals (m); sparse spots widen it up to 4×. Default
    /// 0.075 (the 3 × 3 voxel columns around a point at the default voxel).
    pub normal_radius_m: f64,
    /// A point is a walk-surface candidate when its normal is within this angle of
    /// vertical (degrees). Default 15° (ramps up to about 1:4 with scanner noise).
    pub max_slope_deg: f64,
    /// Largest height difference between neighbouring columns of one region (m): smaller
    /// than any riser, larger than scanner noise. Default 0.03.
    pub step_tolerance_m: f64,
    /// Largest distance of a point from its region's fitted plane (m): splits a ramp from
    /// the floor at its foot. Default 0.04.
    pub plane_tolerance_m: f64,
    /// Gaps in a surface up to this width (m) are bridged: pieces up to half of it apart are
    /// merged, holes up to it wide (the blind spot under a scanner) are filled, through free
    /// space only (never through a wall or over a drop). Default 2.0. Zero disables.
    pub bridge_gap_m: f64,
    /// Reach of region growing across sparse scan rings (m). Default 0.4.
    pub sparse_reach_m: f64,
    /// Points less than this above the walk surface under them are relief a foot steps
    /// over (thresholds, risers), not obstacles (m). Default 0.25.
    pub foot_height_m: f64,
    /// Points more than this above the walk surface under them are overhead (ceilings),
    /// not obstacles (m). Default 2.0.
    pub head_height_m: f64,
    /// Regions smaller than this are dropped (m²). Default 0.08 (a narrow stair tread is
    /// about 0.2).
    pub min_region_area_m2: f64,
    /// Regions with fewer points are dropped. Default 12.
    pub min_region_points: usize,
}

impl Default for EnvironmentBuilder {
    fn default() -> Self {
        Self {
            voxel_size_m: 0.05,
            normal_radius_m: 0.075,
            max_slope_deg: 15.0,
            step_tolerance_m: 0.03,
            plane_tolerance_m: 0.04,
            bridge_gap_m: 2.0,
            sparse_reach_m: 0.4,
            foot_height_m: 0.25,
            head_height_m: 2.0,
            min_region_area_m2: 0.08,
            min_region_points: 12,
        }
    }
}

/// Counts and timings of one build.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BuildStats {
    /// Points handed to the builder.
    pub input_points: usize,
    /// Of those, dropped as non-finite.
    pub dropped_points: usize,
    /// Points of Q.
    pub q_points: usize,
    /// Seconds per stage, in order: `voxel`, `normals`, `regions`, `bridging`,
    /// `obstacles`, `index`, `features` (stairs and ramps).
    pub seconds: Vec<(String, f64)>,
}

/// A ceiling has a walk surface at least this far below it (m).
const CEILING_HEADROOM: f64 = 1.5;

/// The smallest cloud worth a model.
const MIN_POINTS: usize = 10;

impl EnvironmentBuilder {
    fn validate(&self) -> Result<()> {
        let positive = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidParameter { name, value, reason: "must be finite and > 0" })
            }
        };
        let non_negative = |name, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidParameter { name, value, reason: "must be finite and ≥ 0" })
            }
        };
        positive("voxel_size", self.voxel_size_m)?;
        positive("step_tolerance", self.step_tolerance_m)?;
        positive("plane_tolerance", self.plane_tolerance_m)?;
        positive("head_height", self.head_height_m)?;
        non_negative("bridge_gap", self.bridge_gap_m)?;
        non_negative("sparse_reach", self.sparse_reach_m)?;
        non_negative("foot_height", self.foot_height_m)?;
        non_negative("min_region_area", self.min_region_area_m2)?;
        if !(self.max_slope_deg > 0.0 && self.max_slope_deg < 90.0) {
            return Err(Error::InvalidParameter {
                name: "max_slope_deg",
                value: self.max_slope_deg,
                reason: "must be between 0 and 90 degrees",
            });
        }
        if !(self.normal_radius_m >= self.voxel_size_m) || !self.normal_radius_m.is_finite() {
            return Err(Error::InvalidParameter {
                name: "normal_radius",
                value: self.normal_radius_m,
                reason: "must be finite and at least voxel_size",
            });
        }
        if self.foot_height_m >= self.head_height_m {
            return Err(Error::InvalidParameter {
                name: "foot_height",
                value: self.foot_height_m,
                reason: "must be below head_height",
            });
        }
        Ok(())
    }

    /// Build the model. See [`EnvironmentBuilder::build_with_progress`].
    pub fn build(&self, cloud: &PointCloud) -> Result<EnvironmentModel> {
        self.build_with_progress(cloud, &mut |_| {})
    }

    /// Build the model, calling `progress` with each stage's name as it starts.
    ///
    /// Non-finite points are dropped and counted in [`BuildStats::dropped_points`].
    /// Errors: a parameter out of range, fewer than 10 finite points, an extent too large
    /// for the voxel size, or no walk surface at all.
    pub fn build_with_progress(
        &self,
        cloud: &PointCloud,
        progress: &mut dyn FnMut(&'static str),
    ) -> Result<EnvironmentModel> {
        self.validate()?;
        let mut stats = BuildStats { input_points: cloud.len(), ..BuildStats::default() };
        let mut clock = Clock::start();

        progress("voxel");
        let finite: Option<Vec<DVec3>> = if cloud.positions.par_iter().all(|p| p.is_finite()) {
            None
        } else {
            Some(cloud.positions.iter().copied().filter(|p| p.is_finite()).collect())
        };
        let points = finite.as_deref().unwrap_or(&cloud.positions);
        stats.dropped_points = cloud.len() - points.len();
        if points.len() < MIN_POINTS {
            return Err(Error::TooFewPoints { points: points.len(), needed: MIN_POINTS });
        }
        let (lo, hi) = bounds(points);
        // A cloud that is already a grid gets voxels around its points, not through them.
        let phase = lattice::phase(points, self.voxel_size_m);
        let grid = VoxelGrid::covering_aligned(lo, hi, self.voxel_size_m, phase)?;
        let voxels = voxel::downsample(points, &grid);
        drop(finite);
        clock.lap(&mut stats, "voxel");
        self.build_from_voxels(grid, voxels, stats, clock, progress)
    }

    /// Build the model from points read through `source` in chunks, never holding them
    /// whole: one pass finds the extent (stage `bounds`), a second sums each occupied
    /// voxel (stage `voxel`, summing on a second thread while the source reads), so memory
    /// follows Q rather than the input. The model is the one [`EnvironmentBuilder::build`]
    /// makes of the same points in the same order, bit for bit.
    ///
    /// Non-finite points are dropped and counted in [`BuildStats::dropped_points`].
    /// Errors: the source's own, [`Error::SourceChanged`] when its passes differ, and
    /// those of [`EnvironmentBuilder::build_with_progress`].
    pub fn build_streamed(
        &self,
        source: &mut dyn PointSource,
        progress: &mut dyn FnMut(&'static str),
    ) -> Result<EnvironmentModel> {
        self.validate()?;
        let mut stats = BuildStats::default();
        let mut clock = Clock::start();

        progress("bounds");
        let mut extent = Extent::new();
        source.for_each_chunk(&mut |chunk| extent.add(chunk))?;
        stats.input_points = (extent.finite + extent.dropped) as usize;
        stats.dropped_points = extent.dropped as usize;
        if extent.finite < MIN_POINTS as u64 {
            return Err(Error::TooFewPoints { points: extent.finite as usize, needed: MIN_POINTS });
        }
        let phase = extent.sample.phase(self.voxel_size_m);
        let grid = VoxelGrid::covering_aligned(extent.lo, extent.hi, self.voxel_size_m, phase)?;
        clock.lap(&mut stats, "bounds");

        progress("voxel");
        let sums = sum_voxels(source, &grid, &extent)?;
        let summed = sums.points();
        if summed != extent.finite {
            return Err(Error::SourceChanged { first: extent.finite, second: summed });
        }
        let voxels = sums.finish();
        clock.lap(&mut stats, "voxel");
        self.build_from_voxels(grid, voxels, stats, clock, progress)
    }

    /// The stages after voxelizing.
    fn build_from_voxels(
        &self,
        grid: VoxelGrid,
        (q, keys, counts): (Vec<DVec3>, Vec<u64>, Vec<u32>),
        mut stats: BuildStats,
        mut clock: Clock,
        progress: &mut dyn FnMut(&'static str),
    ) -> Result<EnvironmentModel> {
        let columns = Columns::from_sorted_keys(&keys);
        drop(keys);
        stats.q_points = q.len();

        progress("normals");
        let r = self.normal_radius_m;
        let cos_max = self.max_slope_deg.to_radians().cos();
        let field = normals::estimate(&q, &columns, grid.size, r, r * 4.0, cos_max);
        let normals = field.normals;
        clock.lap(&mut stats, "normals");

        progress("regions");
        // A candidate by its normal, or by the horizontal patch around it (a sparse tread
        // whose normal took in the dense riser).
        let candidate: Vec<bool> =
            normals.par_iter().zip(&field.flat).map(|(n, &f)| n.z >= cos_max || f).collect();
        let layers = Layers::build(&q, &columns, &candidate, 1.5 * grid.size);
        let gp = GrowParams {
            step_tolerance: self.step_tolerance_m,
            plane_tolerance: self.plane_tolerance_m,
            sparse_reach: (self.sparse_reach_m / grid.size).round() as i64,
            foot_height: self.foot_height_m,
            head_height: self.head_height_m,
        };
        let (mut grown, mut owner) = grow::grow(&q, &columns, &grid, &layers, &gp);
        // Each round refits the planes, so a floor that took a ramp's foot lets go of more;
        // seams between surfaces of different tilt are settled first (a ramp that took a
        // strip of the platform at its top gives it back).
        for _ in 0..3 {
            grow::settle_seams(&columns, &grid, &layers, &mut grown, &mut owner, &gp, &q);
            grow::refine(&columns, &grid, &layers, &mut grown, &mut owner, &gp, &q);
        }
        // A region emptied by refining keeps its id, with no layer; later stages skip it.
        let (coarse, fine) = rayon::join(
            || CoarseHeights::build(&columns, &layers, (0.5 / grid.size).ceil() as u64),
            || CoarseHeights::build(&columns, &layers, 2),
        );
        let coarse = SurfaceHeights { coarse, fine };
        // For telling drops while bridging: a slab's underside seen through a blind spot
        // is no drop. (The full ceiling test runs on the merged regions.)
        let walkable: Vec<bool> = grown
            .par_iter()
            .map(|g| {
                !matches!(
                    grow::slab_test(&columns, &layers, g, &coarse, CEILING_HEADROOM),
                    grow::SlabTest::SlabUnderside
                )
            })
            .collect();
        clock.lap(&mut stats, "regions");

        progress("bridging");
        let mut point_region = vec![NONE; q.len()];
        for (l, &o) in owner.iter().enumerate() {
            for &i in layers.points_of(l) {
                point_region[i as usize] = o;
            }
        }
        let ctx = Ctx {
            q: &q,
            cols: &columns,
            grid: &grid,
            layers: &layers,
            owner: &owner,
            grown: &grown,
            walkable: &walkable,
            point_region: &point_region,
            params: gp,
            radius: (self.bridge_gap_m / 2.0 / grid.size).ceil() as i64,
        };
        // Merge first, then judge: a ceiling's small fragments have no walls of their own
        // to tell them by, but they merge with the ceiling they belong to.
        let merged: Vec<Grown> = self
            .merge(&ctx, &grown)
            .into_par_iter()
            .filter(|g| {
                g.fit.count() >= self.min_region_points as f64
                    && !grow::is_ceiling(
                        &q,
                        &columns,
                        &layers,
                        &candidate,
                        g,
                        &coarse,
                        CEILING_HEADROOM,
                    )
            })
            .collect();
        let mut footprints: Vec<(Grown, Footprint)> = merged
            .into_par_iter()
            .map(|g| {
                let fp = if ctx.radius > 0 { ctx.footprint(&g) } else { own_only(&ctx, &g) };
                (g, fp)
            })
            .collect();
        drop(point_region);
        bridge::settle_overlaps(&mut footprints, self.step_tolerance_m, self.foot_height_m);
        let cell_area = grid.size * grid.size;
        let largest_patch_m2 =
            footprints.iter().map(|(_, f)| f.own.len() as f64 * cell_area).fold(0.0, f64::max);
        let mut kept: Vec<(Grown, Footprint)> = footprints
            .into_iter()
            .filter(|(_, f)| {
                (f.own.len() + f.filled.len()) as f64 * cell_area >= self.min_region_area_m2
            })
            .collect();
        // A patch with less than a person's height under another surface is no walk surface
        // (a lintel's soffit seen from below), nor is anything above it an obstacle.
        let covered = headroom::covered(&kept.iter().map(|(_, f)| f).collect::<Vec<_>>());
        let mut covered = covered.into_iter();
        kept.retain(|_| !covered.next().unwrap_or(false));
        if kept.is_empty() {
            return Err(Error::NoWalkSurface { q_points: q.len(), largest_patch_m2 });
        }
        kept.sort_by(|a, b| {
            let area = |f: &Footprint| f.own.len() + f.filled.len();
            area(&b.1).cmp(&area(&a.1)).then(a.0.layers[0].cmp(&b.0.layers[0]))
        });
        clock.lap(&mut stats, "bridging");

        progress("obstacles");
        let mut class = vec![PointClass::Other; q.len()];
        let mut region_of = vec![NONE; q.len()];
        let mut regions = Vec::with_capacity(kept.len());
        let mut surface_items = Vec::new();
        for (id, (g, fp)) in kept.iter().enumerate() {
            let id = id as u32;
            let region = make_region(id, g, fp, &layers, &grid, cell_area);
            for &i in &region.points {
                class[i as usize] = PointClass::Walk(id);
                region_of[i as usize] = id;
            }
            for &(x, y, z) in &fp.own {
                surface_items.push((
                    x,
                    y,
                    ColumnSurface { region: id, z: z as f32, bridged: false },
                ));
            }
            for &(x, y, z) in &fp.filled {
                surface_items.push((
                    x,
                    y,
                    ColumnSurface { region: id, z: z as f32, bridged: true },
                ));
            }
            regions.push(region);
        }
        let surface = SurfaceIndex::build(surface_items);
        let obstacles = obstacles::classify(
            &q,
            &region_of,
            &columns,
            &surface,
            self.foot_height_m,
            self.head_height_m,
        );
        for &i in &obstacles {
            if class[i as usize] == PointClass::Other {
                class[i as usize] = PointClass::Obstacle;
            }
        }
        clock.lap(&mut stats, "obstacles");

        progress("index");
        let obstacle_grid = ObstacleGrid::new(obstacles.iter().map(|&i| q[i as usize]), 0.25);
        clock.lap(&mut stats, "index");

        let mut model = EnvironmentModel {
            params: *self,
            grid,
            q,
            counts,
            normals,
            class,
            regions,
            stairs: Vec::new(),
            ramps: Vec::new(),
            obstacles,
            columns,
            surface,
            nosings: Default::default(),
            obstacle_grid,
            stats,
        };
        progress("features");
        (model.stairs, model.ramps) = features::detect(&model);
        model.nosings = nosings::NosingIndex::build(&model.grid, &model.surface, &model.stairs);
        clock.lap(&mut model.stats, "features");
        Ok(model)
    }

    /// Merge the grown regions that bridging finds to be one surface.
    fn merge(&self, ctx: &Ctx, grown: &[Grown]) -> Vec<Grown> {
        let pairs: Vec<(u32, u32)> = if ctx.radius > 0 {
            grown
                .par_iter()
                .enumerate()
                .filter(|(_, g)| !g.layers.is_empty())
                .flat_map_iter(|(id, g)| {
                    let id = id as u32;
                    // A slab's underside joins no walkable region: a stair's top tread, in
                    // the stairwell, can be within the step tolerance of the ceiling beside
                    // it, and would be dropped with it as a ceiling.
                    ctx.touching(g, id)
                        .into_iter()
                        .filter(move |&o| ctx.walkable[id as usize] == ctx.walkable[o as usize])
                        .map(move |o| (id, o))
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut union = Union::new(grown.len());
        for (a, b) in pairs {
            union.join(a, b);
        }
        let mut groups: Vec<Option<Grown>> = vec![None; grown.len()];
        for (id, g) in grown.iter().enumerate() {
            if g.layers.is_empty() {
                continue;
            }
            let root = union.find(id as u32) as usize;
            match &mut groups[root] {
                Some(acc) => {
                    acc.layers.extend_from_slice(&g.layers);
                    acc.fit.merge(&g.fit);
                }
                slot => *slot = Some(g.clone()),
            }
        }
        groups.into_iter().flatten().collect()
    }
}

fn own_only(ctx: &Ctx, g: &Grown) -> Footprint {
    let own = g
        .layers
        .iter()
        .map(|&l| {
            let (x, y) = ctx.layers.column_xy(ctx.cols, l as usize);
            (x, y, ctx.layers.layers[l as usize].z)
        })
        .collect();
    Footprint { own, filled: Vec::new(), filled_reach: Vec::new() }
}

fn make_region(
    id: u32,
    g: &Grown,
    fp: &Footprint,
    layers: &Layers,
    grid: &VoxelGrid,
    cell_area: f64,
) -> Region {
    let mut points: Vec<u32> =
        g.layers.iter().flat_map(|&l| layers.points_of(l as usize).iter().copied()).collect();
    points.sort_unstable();
    let mut fit = PlaneFit::new(g.fit.mean());
    fit.merge(&g.fit);
    let plane = fit.plane();
    let centroid = fit.mean();
    let columns: Vec<(u64, u64)> =
        fp.own.iter().chain(&fp.filled).map(|&(x, y, _)| (x, y)).collect();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for &(x, y) in &columns {
        let c = grid.column_centre(x, y);
        lo = lo.min(c - grid.size * 0.5);
        hi = hi.max(c + grid.size * 0.5);
    }
    Region {
        id,
        points,
        area_m2: columns.len() as f64 * cell_area,
        bridged_area_m2: fp.filled.len() as f64 * cell_area,
        height_m: centroid.z,
        centroid,
        normal: plane.normal(),
        gradient: plane.gradient,
        slope_deg: plane.slope().to_degrees(),
        bounds: (lo, hi),
        columns,
    }
}

/// What the first pass over a streamed source learns: the finite points' extent, count and
/// lattice sample, and how many were not finite.
struct Extent {
    lo: DVec3,
    hi: DVec3,
    finite: u64,
    dropped: u64,
    sample: lattice::PhaseSample,
}

impl Extent {
    fn new() -> Self {
        Self {
            lo: DVec3::splat(f64::INFINITY),
            hi: DVec3::splat(f64::NEG_INFINITY),
            finite: 0,
            dropped: 0,
            sample: lattice::PhaseSample::new(),
        }
    }

    fn add(&mut self, chunk: &[DVec3]) {
        for &p in chunk {
            if p.is_finite() {
                self.lo = self.lo.min(p);
                self.hi = self.hi.max(p);
                self.finite += 1;
                self.sample.offer(p);
            } else {
                self.dropped += 1;
            }
        }
    }
}

/// The second pass: the source reads on this thread while another sums the voxels, chunk
/// by chunk in order. Only finite points inside the first pass's extent are summed (a
/// point outside it means the source changed, which the count then shows).
fn sum_voxels(
    source: &mut dyn PointSource,
    grid: &VoxelGrid,
    extent: &Extent,
) -> Result<voxel::VoxelSums> {
    // Chunks in flight: enough to keep both threads busy, few enough to stay small.
    const IN_FLIGHT: usize = 4;
    let (full_tx, full_rx) = std::sync::mpsc::sync_channel::<Vec<DVec3>>(IN_FLIGHT);
    let (empty_tx, empty_rx) = std::sync::mpsc::channel::<Vec<DVec3>>();
    std::thread::scope(|scope| {
        let summer = scope.spawn(move || {
            let mut sums = voxel::VoxelSums::default();
            for chunk in full_rx {
                sums.add(&chunk, grid);
                // The reader may have stopped (an error); its buffers are then not needed.
                let _ = empty_tx.send(chunk);
            }
            sums
        });
        let (lo, hi) = (extent.lo, extent.hi);
        let read = source.for_each_chunk(&mut |chunk| {
            let mut buf = empty_rx.try_recv().unwrap_or_default();
            buf.clear();
            buf.extend(chunk.iter().filter(|p| p.cmpge(lo).all() && p.cmple(hi).all()));
            // The summer ends only when this sender is dropped.
            let _ = full_tx.send(buf);
        });
        drop(full_tx);
        // A panic of the summer is a bug: it goes on as the panic it was.
        let sums = summer.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
        read.map(|()| sums)
    })
}

fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    points
        .par_iter()
        .fold(
            || (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
        .reduce(
            || (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |a, b| (a.0.min(b.0), a.1.max(b.1)),
        )
}

/// Stage timer: each lap records the seconds since the previous one.
struct Clock {
    last: Instant,
}

impl Clock {
    fn start() -> Self {
        Self { last: Instant::now() }
    }

    fn lap(&mut self, stats: &mut BuildStats, stage: &str) {
        let now = Instant::now();
        stats.seconds.push((stage.to_string(), (now - self.last).as_secs_f64()));
        self.last = now;
    }
}
