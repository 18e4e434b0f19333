//! Tutorial: evaluate a building that is no point cloud (issue 15, the environment seam).
//!
//! A tool with its own map (a BIM model, a mesh, a floor plan) brings it to the crates by
//! implementing four traits of `pointenv::query`, and nothing else of pointenv:
//!
//! 1. `WalkSurface`: where a foot can stand (regions, heights, samples for the graph).
//! 2. `ObstacleQuery`: how far a body is from the nearest obstacle.
//! 3. `SurfaceEvidence`: what a measurement of the surface rests on; an exact map has one
//!    column per sample and no noise, so every uncertainty falls to the method's floor.
//! 4. `BuildingFeatures`: its stairs and ramps, each region's plane, its resolution.
//!
//! The building here is exact: a 10 m × 3 m floor, three risers up to a platform 6 m along
//! it, one wall 2.5 m high along y = 0. With it the example
//!
//! - builds the route graph (`RouteGraph::build` marks the stair's edges from its features),
//! - routes with a cost model of its own (`CountingCost`: the adult's, counting its calls),
//! - walks with an IK solver of its own (`CountingIk`: the method's CCD, counting its calls),
//! - and evaluates with the default criteria and one criterion of its own (`StepCount`),
//!   printing every finding: the stair is audited from the features the tool gave.
//!
//! Run: `cargo run --release --example own_environment -- [--riser M]` (default 0.19 m: a
//! riser ADA 2010 §504.2 finds too high, so the report has a violation to show; 0.17 m
//! passes). `tests/analytic_building.rs` runs this building and checks every step above.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use accessibility::{Context, Criterion, Evaluator, Finding, Outcome, Profile, RuleSet};
use dhm::{IkGoal, IkSolution, IkSolver, Pose, Skeleton};
use glam::{DVec2, DVec3};
use pointenv::{
    BuildingFeatures, Cylinder, MeasureAccuracy, ObstacleQuery, RegionHit, RegionId, RegionPlane,
    ScanQuality, Segment, Stair, Support, SurfaceColumn, SurfaceEvidence, SurfaceSample,
    WalkSurface,
};
use routegraph::{Edge, GraphParams, Node, RouteCost, RouteGraph};

/// Going of each step (m).
pub const GOING: f64 = 0.30;
/// Where the first riser stands (m, along x).
pub const FIRST_RISER: f64 = 6.0;
/// The building's extent across (m, along y) and to its far end (m, along x).
pub const WIDTH: f64 = 3.0;
pub const LENGTH: f64 = 10.0;
/// The wall's height (m).
pub const WALL_HEIGHT: f64 = 2.5;
/// Spacing at which the building counts its surface samples, as `WalkSurface` asks: about
/// the model's voxel (m).
pub const SAMPLE: f64 = 0.05;

/// The exact building: region 0 the floor, 1 and 2 the treads, 3 the platform.
pub struct StepsBuilding {
    /// Height of each of the three risers (m).
    pub riser_m: f64,
    /// The flight, as `BuildingFeatures::stairs` gives it.
    stairs: Vec<Stair>,
}

impl StepsBuilding {
    /// The building with risers of `riser_m`.
    pub fn new(riser_m: f64) -> StepsBuilding {
        let nosing = |k: usize| {
            let (x, z) = (FIRST_RISER + k as f64 * GOING, (k + 1) as f64 * riser_m);
            Segment { a: DVec3::new(x, 0.0, z), b: DVec3::new(x, WIDTH, z) }
        };
        let stair = Stair {
            id: 0,
            bottom: 0,
            top: 3,
            treads: vec![1, 2],
            riser_heights_m: vec![riser_m; 3],
            goings_m: vec![GOING; 2],
            width_m: WIDTH,
            direction: DVec2::X,
            directions: vec![DVec2::X; 3],
            walking_line: (0..3).map(|k| nosing(k).a.truncate() + DVec2::Y * WIDTH / 2.0).collect(),
            walking_line_offset_m: WIDTH / 2.0,
            nosings: (0..3).map(nosing).collect(),
        };
        StepsBuilding { riser_m, stairs: vec![stair] }
    }

    /// The platform's height (m).
    pub fn platform_z(&self) -> f64 {
        3.0 * self.riser_m
    }

    /// The region under `(x, y)` and its height, or `None` off the building.
    pub fn surface_at(&self, x: f64, y: f64) -> Option<(RegionId, f64)> {
        if !(0.0..=LENGTH).contains(&x) || !(0.0..=WIDTH).contains(&y) {
            return None;
        }
        let k = (((x - FIRST_RISER) / GOING).floor() + 1.0).clamp(0.0, 3.0) as u32;
        Some((k, f64::from(k) * self.riser_m))
    }

    /// Region `id`'s extent along x.
    fn region_x(id: RegionId) -> Option<(f64, f64)> {
        let at = |k: u32| FIRST_RISER + f64::from(k) * GOING;
        match id {
            0 => Some((0.0, at(0))),
            1 | 2 => Some((at(id - 1), at(id))),
            3 => Some((at(2), LENGTH)),
            _ => None,
        }
    }

    /// The building's samples on the `spacing` lattice within `radius` of `centre`.
    fn lattice_near(&self, centre: DVec2, radius: f64, spacing: f64) -> Vec<(RegionId, DVec3)> {
        let n = (radius / spacing).ceil() as i64 + 1;
        let base = (centre / spacing).round();
        let mut out = Vec::new();
        for i in -n..=n {
            for j in -n..=n {
                let xy = (base + DVec2::new(i as f64, j as f64)) * spacing;
                if xy.distance(centre) <= radius {
                    if let Some((region, z)) = self.surface_at(xy.x, xy.y) {
                        out.push((region, xy.extend(z)));
                    }
                }
            }
        }
        out
    }
}

impl WalkSurface for StepsBuilding {
    fn regions_in_cylinder(&self, cyl: &Cylinder) -> Vec<RegionHit> {
        if !(cyl.radius_m.is_finite() && cyl.centre.is_finite()) {
            return Vec::new();
        }
        // Counts of the building's own samples inside, as the contract asks.
        let mut hits: Vec<RegionHit> = Vec::new();
        for (region, p) in self.lattice_near(cyl.centre, cyl.radius_m, SAMPLE) {
            if p.z < cyl.z_min || p.z > cyl.z_max {
                continue;
            }
            match hits.iter_mut().find(|h| h.region == region) {
                Some(h) => {
                    h.centroid = (h.centroid * h.count as f64 + p) / (h.count + 1) as f64;
                    h.count += 1;
                }
                None => hits.push(RegionHit { region, count: 1, centroid: p }),
            }
        }
        hits.sort_by(|a, b| b.count.cmp(&a.count).then(a.region.cmp(&b.region)));
        hits
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        let (region, z) = self.surface_at(xy.x, xy.y)?;
        ((z - near_z).abs() <= max_dz).then_some(Support { z, region, bridged: false })
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        let (region, z) = self.surface_at(p.x, p.y)?;
        (z <= p.z + tolerance).then_some(Support { z, region, bridged: false })
    }

    fn region_count(&self) -> usize {
        4
    }

    fn surface_samples(&self, spacing: f64) -> Vec<SurfaceSample> {
        let (nx, ny) = ((LENGTH / spacing) as i64, (WIDTH / spacing) as i64);
        let mut out = Vec::new();
        for i in 0..=nx {
            for j in 0..=ny {
                let (x, y) = (i as f64 * spacing, j as f64 * spacing);
                if let Some((region, z)) = self.surface_at(x, y) {
                    out.push(SurfaceSample { position: DVec3::new(x, y, z), region });
                }
            }
        }
        out
    }
}

impl ObstacleQuery for StepsBuilding {
    fn clearance(&self, at: DVec3, foot: f64, head: f64, max_radius: f64) -> f64 {
        // The wall stands from the floor to WALL_HEIGHT; the risers are no obstacles.
        if at.z + foot < WALL_HEIGHT && at.z + head > 0.0 {
            at.y.max(0.0).min(max_radius)
        } else {
            max_radius
        }
    }

    fn segment_clearance(&self, a: DVec3, b: DVec3, max_radius: f64) -> f64 {
        // The wall's face y = 0, up to its top (a body segment never crosses it here).
        let to_wall =
            |p: DVec3| if p.z <= WALL_HEIGHT { p.y.max(0.0) } else { p.y.hypot(p.z - WALL_HEIGHT) };
        to_wall(a).min(to_wall(b)).min(max_radius)
    }
}

impl SurfaceEvidence for StepsBuilding {
    fn surface_columns(
        &self,
        centre: DVec2,
        radius: f64,
        z_min: f64,
        z_max: f64,
        out: &mut Vec<SurfaceColumn>,
    ) {
        // Exact heights, one "point" a column.
        out.extend(
            self.lattice_near(centre, radius, SAMPLE)
                .into_iter()
                .filter(|(_, p)| (z_min..=z_max).contains(&p.z))
                .map(|(_, p)| SurfaceColumn { xy: p.truncate(), z: p.z, points: 1 }),
        );
    }

    fn column_size(&self) -> f64 {
        SAMPLE
    }

    fn accuracy(&self) -> MeasureAccuracy {
        // Exact heights and lengths: no floor under the uncertainties.
        MeasureAccuracy::EXACT
    }

    fn scan_quality(&self, at: DVec3, radius: f64) -> Option<ScanQuality> {
        let columns = self
            .lattice_near(at.truncate(), radius, SAMPLE)
            .iter()
            .filter(|(_, p)| (p.z - at.z).abs() <= 0.1)
            .count();
        // No noise; every column "scanned".
        (columns >= 3).then_some(ScanQuality {
            surface_rms_m: 0.0,
            range_noise_m: 0.0,
            columns,
            density_per_m2: 1.0 / (SAMPLE * SAMPLE),
            scanned_fraction: 1.0,
            bridged: false,
            voxel_m: SAMPLE,
            column_m: SAMPLE,
        })
    }
}

impl BuildingFeatures for StepsBuilding {
    fn stairs(&self) -> &[Stair] {
        &self.stairs
    }

    fn region_plane(&self, id: RegionId) -> Option<RegionPlane> {
        let (x0, x1) = Self::region_x(id)?;
        let z = f64::from(id) * self.riser_m;
        Some(RegionPlane {
            centroid: DVec3::new((x0 + x1) / 2.0, WIDTH / 2.0, z),
            height_m: z,
            gradient: DVec2::ZERO,
            slope_deg: 0.0,
            bounds: (DVec2::new(x0, 0.0), DVec2::new(x1, WIDTH)),
            area_m2: (x1 - x0) * WIDTH,
        })
    }

    fn region_footprint(&self, id: RegionId, out: &mut Vec<DVec2>) {
        let mut points = Vec::new();
        self.region_points(id, &mut points);
        out.extend(points.iter().map(|p| p.truncate()));
    }

    fn region_points(&self, id: RegionId, out: &mut Vec<DVec3>) {
        let Some((x0, x1)) = Self::region_x(id) else { return };
        let z = f64::from(id) * self.riser_m;
        let (nx, ny) = (((x1 - x0) / SAMPLE) as i64, (WIDTH / SAMPLE) as i64);
        for i in 0..nx {
            for j in 0..=ny {
                out.push(DVec3::new(x0 + (i as f64 + 0.5) * SAMPLE, j as f64 * SAMPLE, z));
            }
        }
    }

    fn resolution_m(&self) -> f64 {
        SAMPLE
    }
}

/// A route cost of the tool's own: the adult's, counting how often the search asks it.
pub struct CountingCost {
    inner: routegraph::RouteProfile,
    /// Edges costed so far.
    pub calls: Arc<AtomicUsize>,
}

impl CountingCost {
    /// The adult's cost, and the counter of its calls.
    pub fn adult() -> (CountingCost, Arc<AtomicUsize>) {
        let calls = Arc::new(AtomicUsize::new(0));
        (CountingCost { inner: routegraph::RouteProfile::adult(), calls: calls.clone() }, calls)
    }
}

impl RouteCost for CountingCost {
    fn name(&self) -> &str {
        "counting adult"
    }
    fn node_ok(&self, node: &Node) -> bool {
        self.inner.node_ok(node)
    }
    fn edge_cost(&self, edge: &Edge, rise_m: f64) -> Option<f64> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.edge_cost(edge, rise_m)
    }
    fn min_cost_per_m(&self) -> f64 {
        self.inner.min_cost_per_m()
    }
    fn half_width_m(&self) -> f64 {
        self.inner.half_width_m()
    }
    fn takes_steps(&self) -> bool {
        self.inner.takes_steps()
    }
}

/// An IK solver of the tool's own: the method's CCD (B3), counting its calls.
pub struct CountingIk {
    inner: dhm::CcdIk,
    /// Solves so far.
    pub calls: Arc<AtomicUsize>,
}

impl CountingIk {
    /// The method's solver, and the counter of its calls.
    pub fn method() -> (CountingIk, Arc<AtomicUsize>) {
        let calls = Arc::new(AtomicUsize::new(0));
        let inner = gait::posture::method_solver(0.005);
        (CountingIk { inner, calls: calls.clone() }, calls)
    }
}

impl IkSolver for CountingIk {
    fn solve(&self, skeleton: &Skeleton, start: &Pose, goal: &IkGoal) -> dhm::Result<IkSolution> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.solve(skeleton, start, goal)
    }

    fn solve_within(
        &self,
        skeleton: &Skeleton,
        start: &Pose,
        goal: &IkGoal,
        tolerance: f64,
    ) -> dhm::Result<IkSolution> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.solve_within(skeleton, start, goal, tolerance)
    }
}

/// The rule of [`StepCount`]'s finding: a tool names its own rules.
pub const STEP_COUNT_RULE: &str = "tool/step count";

/// A criterion of the tool's own: how many steps the walk took, as an information finding.
pub struct StepCount;

impl Criterion for StepCount {
    fn name(&self) -> &'static str {
        "step count"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let Some(walk) = ctx.walk else { return };
        let at = walk.steps.last().map_or(ctx.to, |s| s.heel_strike);
        out.push(Finding::info(
            STEP_COUNT_RULE,
            "the tool's own criterion",
            walk.steps.len() as f64,
            "steps",
            at,
            format!("{} steps walked", walk.steps.len()),
        ));
    }
}

/// What one run of the tutorial gives: the evaluation's outcome and how often the tool's own
/// cost and solver were called.
pub struct Run {
    pub outcome: Outcome,
    pub cost_calls: usize,
    pub ik_calls: usize,
}

/// Builds the route graph over `building`, routes, walks and evaluates the adult from
/// `from` to the platform, with the tool's own cost, solver and criterion.
pub fn evaluate(building: &StepsBuilding, from: DVec3) -> Result<Run, Box<dyn std::error::Error>> {
    let graph = RouteGraph::build(building, &GraphParams::default())?;
    let profile = Profile::adult();
    let (cost, cost_calls) = CountingCost::adult();
    let (ik, ik_calls) = CountingIk::method();
    let walker = profile.walker()?.with_posture_solver(ik);
    let mut criteria = accessibility::criteria::default_criteria();
    criteria.push(Box::new(StepCount));
    let evaluator = Evaluator::new(profile, RuleSet::Ada2010)?
        .with_route_cost(Box::new(cost))
        .with_walker(Some(walker))
        .with_criteria(criteria);
    let to = DVec3::new(9.0, 1.5, building.platform_z());
    let outcome = evaluator.evaluate_traced(building, &graph, from, to)?;
    Ok(Run {
        outcome,
        cost_calls: cost_calls.load(Ordering::Relaxed),
        ik_calls: ik_calls.load(Ordering::Relaxed),
    })
}

#[allow(dead_code)] // The test that includes this file runs `evaluate`, not `main`.
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut riser = 0.19;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--riser" => {
                riser = args.next().ok_or("--riser needs a value in metres")?.parse()?;
            }
            other => return Err(format!("unknown argument {other} (try --riser 0.17)").into()),
        }
    }
    if !(0.05..=0.30).contains(&riser) {
        return Err(format!("--riser {riser} m: give a riser between 0.05 and 0.30 m").into());
    }
    let building = StepsBuilding::new(riser);
    let run = evaluate(&building, DVec3::new(0.8, 1.5, 0.0))?;
    let e = &run.outcome.evaluation;
    println!(
        "adult, 0.8 m in from the door to the platform over three {:.0} mm risers: {}",
        riser * 1000.0,
        if e.reachable { "reachable" } else { "not reachable" }
    );
    if let Some(r) = &e.reason {
        println!("  {r}");
    }
    println!(
        "  {} steps; the tool's cost model was asked {} times, its IK solver {} times",
        e.steps.unwrap_or(0),
        run.cost_calls,
        run.ik_calls
    );
    println!(
        "  {} violations, {} warnings, {} cannot tell",
        e.violations, e.warnings, e.cannot_tell
    );
    for f in &e.findings {
        println!("  {:?} {}: {}", f.severity, f.rule, f.message);
    }
    Ok(())
}
