//! The seam, kept open (issue 15): a building that is no point cloud, described exactly
//! by a tool of its own through the public traits only (`pointenv::WalkSurface` and
//! `ObstacleQuery`), is routed and walked by the crates unchanged. A floor, three 0.17 m
//! steps up to a platform, one wall along the way; starts between the graph's lattice
//! nodes. (Evaluating it waits for accessibility's environment seam, issue 15 part 1.)

use scanwalk::dhm::{Body, Sex};
use scanwalk::gait::{Speed, WalkOptions, Walker};
use scanwalk::glam::{DVec2, DVec3};
use scanwalk::pointenv::{
    Cylinder, ObstacleQuery, RegionHit, RegionId, Support, SurfaceSample, WalkSurface,
};
use scanwalk::routegraph::{plan_route, GraphParams, PlanOptions, Profile, RouteGraph};

/// Riser height of the three steps (m).
const RISER: f64 = 0.17;
/// Going of each step (m).
const GOING: f64 = 0.30;
/// Where the first riser stands (m, along x).
const FIRST_RISER: f64 = 6.0;
/// The building's extent across (m, along y) and to its far end (m, along x).
const WIDTH: f64 = 3.0;
const LENGTH: f64 = 10.0;
/// Spacing at which the tool counts its surface samples, as `WalkSurface` asks (m).
const SAMPLE: f64 = 0.05;

/// The exact building: region 0 the floor, 1 and 2 the treads, 3 the platform; a wall
/// 2.5 m high along y = 0.
struct Analytic;

impl Analytic {
    /// The region under `x` and its height, or `None` off the building.
    fn surface_at(x: f64, y: f64) -> Option<(RegionId, f64)> {
        if !(0.0..=LENGTH).contains(&x) || !(0.0..=WIDTH).contains(&y) {
            return None;
        }
        let k = ((x - FIRST_RISER) / GOING).floor() + 1.0;
        let k = k.clamp(0.0, 3.0) as u32;
        Some((k, f64::from(k) * RISER))
    }
}

impl WalkSurface for Analytic {
    fn regions_in_cylinder(&self, cyl: &Cylinder) -> Vec<RegionHit> {
        if !(cyl.radius.is_finite() && cyl.centre.is_finite()) {
            return Vec::new();
        }
        // Count the tool's own samples inside, as the contract asks.
        let mut hits: Vec<RegionHit> = Vec::new();
        let n = (cyl.radius / SAMPLE).ceil() as i64;
        let base = (cyl.centre / SAMPLE).floor();
        for i in -n..=n + 1 {
            for j in -n..=n + 1 {
                let xy = (base + DVec2::new(i as f64, j as f64)) * SAMPLE;
                if xy.distance(cyl.centre) > cyl.radius {
                    continue;
                }
                let Some((region, z)) = Self::surface_at(xy.x, xy.y) else { continue };
                if z < cyl.z_min || z > cyl.z_max {
                    continue;
                }
                let p = xy.extend(z);
                match hits.iter_mut().find(|h| h.region == region) {
                    Some(h) => {
                        h.centroid = (h.centroid * h.count as f64 + p) / (h.count + 1) as f64;
                        h.count += 1;
                    }
                    None => hits.push(RegionHit { region, count: 1, centroid: p }),
                }
            }
        }
        hits.sort_by(|a, b| b.count.cmp(&a.count).then(a.region.cmp(&b.region)));
        hits
    }

    fn support(&self, xy: DVec2, near_z: f64, max_dz: f64) -> Option<Support> {
        let (region, z) = Self::surface_at(xy.x, xy.y)?;
        ((z - near_z).abs() <= max_dz).then_some(Support { z, region, bridged: false })
    }

    fn support_below(&self, p: DVec3, tolerance: f64) -> Option<Support> {
        let (region, z) = Self::surface_at(p.x, p.y)?;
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
                if let Some((region, z)) = Self::surface_at(x, y) {
                    out.push(SurfaceSample { position: DVec3::new(x, y, z), region });
                }
            }
        }
        out
    }
}

impl ObstacleQuery for Analytic {
    fn clearance(&self, at: DVec3, foot: f64, head: f64, max_radius: f64) -> f64 {
        // The wall is 2.5 m high from the floor; the risers are below foot height.
        let band_hits_wall = at.z + foot < 2.5 && at.z + head > 0.0;
        if band_hits_wall {
            at.y.max(0.0).min(max_radius)
        } else {
            max_radius
        }
    }

    fn segment_clearance(&self, a: DVec3, b: DVec3, max_radius: f64) -> f64 {
        // Distance to the wall's face y = 0 (up to 2.5 m).
        let below = |p: DVec3| if p.z <= 2.5 { p.y.max(0.0) } else { p.y.hypot(p.z - 2.5) };
        below(a).min(below(b)).min(max_radius)
    }
}

#[test]
fn a_tools_own_building_is_routed_and_walked_through_the_public_traits() {
    let env = Analytic;
    let graph = RouteGraph::build(&env, &GraphParams::default()).expect("graph");
    let walker = Walker::with_bundled(Body::new(1.70, Sex::Male, None).expect("body"), Speed::Free)
        .expect("walker");
    let platform_z = 3.0 * RISER;
    // Starts off the lattice all over the first square metre and a half.
    let starts =
        (0..36).map(|k| DVec2::new(0.4 + 0.23 * (k % 6) as f64, 0.45 + 0.37 * (k / 6) as f64));
    for start in starts {
        let goal = DVec3::new(9.0, 1.5, platform_z);
        let plan = plan_route(
            &env,
            &graph,
            start.extend(0.0),
            goal,
            &Profile::adult(),
            &PlanOptions::default(),
        )
        .unwrap_or_else(|e| panic!("from {start}: {e}"));
        assert_eq!(plan.route.steps_up, 3, "from {start}: the three steps are the route's");
        let walk = walker
            .walk(&env, &plan.trajectory.points, &WalkOptions::default())
            .unwrap_or_else(|e| panic!("from {start}: {e}"));
        assert!(walk.reached, "from {start}: {:?}", walk.stop);
        // No step turns more than θ_turn^max, and the first ones barely turn: the goal
        // lies ahead (routegraph's geometry tests hold S^0 to that from any start).
        let max_turn = WalkOptions::default().max_turn;
        assert!(walk.max_turn <= max_turn + 1e-9, "from {start}: turn {}", walk.max_turn);
        for s in walk.steps.iter().take(3) {
            assert!(s.turn.abs() < 20f64.to_radians(), "from {start}: first steps turn {}", s.turn);
        }
        // About the straight way's length (the steps and the start's offset across add a
        // little).
        let straight = start.distance(goal.truncate());
        assert!(
            walk.path_length <= straight * 1.12,
            "from {start}: {} m for {straight} m",
            walk.path_length
        );
        // Every heel on the tool's own surface.
        for s in &walk.steps {
            let h = s.heel_strike;
            let sup = env.support(h.truncate(), h.z, 0.05).expect("heel on the surface");
            assert!((h.z - sup.z).abs() < 0.005, "from {start}: heel {h} vs {}", sup.z);
        }
    }
}
