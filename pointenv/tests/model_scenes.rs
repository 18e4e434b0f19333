//! The environment model on small hand-made scenes with known geometry.

use glam::DVec3;
use pointenv::{Cylinder, EnvironmentBuilder, ObstacleQuery, PointClass, PointCloud, WalkSurface};

/// Points on the rectangle `[x0, x1] × [y0, y1]` at height `z(x, y)`, every `step`.
fn patch(x0: f64, x1: f64, y0: f64, y1: f64, step: f64, z: impl Fn(f64, f64) -> f64) -> Vec<DVec3> {
    let nx = ((x1 - x0) / step).round() as usize;
    let ny = ((y1 - y0) / step).round() as usize;
    let mut out = Vec::new();
    for i in 0..=nx {
        for j in 0..=ny {
            let (x, y) = (x0 + i as f64 * step, y0 + j as f64 * step);
            out.push(DVec3::new(x, y, z(x, y)));
        }
    }
    out
}

/// A vertical wall along x at `y`, from `x0` to `x1`, heights `z0..z1`.
fn wall_x(x0: f64, x1: f64, y: f64, z0: f64, z1: f64, step: f64) -> Vec<DVec3> {
    patch(x0, x1, z0, z1, step, |_, _| 0.0).into_iter().map(|p| DVec3::new(p.x, y, p.y)).collect()
}

/// A vertical wall along y at `x`.
fn wall_y(y0: f64, y1: f64, x: f64, z0: f64, z1: f64, step: f64) -> Vec<DVec3> {
    patch(y0, y1, z0, z1, step, |_, _| 0.0).into_iter().map(|p| DVec3::new(x, p.x, p.y)).collect()
}

/// A closed room 6 × 4 m, 2.6 m high, with floor, ceiling and four walls.
fn room() -> Vec<DVec3> {
    let s = 0.02;
    let mut pts = patch(0.0, 6.0, 0.0, 4.0, s, |_, _| 0.0);
    pts.extend(patch(0.0, 6.0, 0.0, 4.0, s, |_, _| 2.6));
    pts.extend(wall_x(0.0, 6.0, 0.0, 0.0, 2.6, s));
    pts.extend(wall_x(0.0, 6.0, 4.0, 0.0, 2.6, s));
    pts.extend(wall_y(0.0, 4.0, 0.0, 0.0, 2.6, s));
    pts.extend(wall_y(0.0, 4.0, 6.0, 0.0, 2.6, s));
    pts
}

fn build(pts: Vec<DVec3>) -> pointenv::EnvironmentModel {
    EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).expect("model")
}

#[test]
fn a_room_has_one_floor_and_no_ceiling_region() {
    let m = build(room());
    assert_eq!(
        m.regions().len(),
        1,
        "regions: {:?}",
        m.regions().iter().map(|r| r.height_m).collect::<Vec<_>>()
    );
    let floor = &m.regions()[0];
    assert!(floor.height_m.abs() < 0.01);
    assert!((floor.area_m2 - 24.0).abs() < 1.5, "area {}", floor.area_m2);
    assert!(floor.slope_deg < 0.5);
    // Walls are obstacles; the ceiling is not.
    let ceiling_obstacles = m.obstacles().iter().filter(|&&i| m.q()[i as usize].z > 2.3).count();
    assert_eq!(ceiling_obstacles, 0);
    assert!(m.obstacles().len() > 1000);
    // Clearance in the middle of the room is the distance to the nearest wall.
    let c = m.clearance(DVec3::new(3.0, 1.0, 0.0), 0.25, 2.0, 5.0);
    assert!((c - 1.0).abs() < 0.06, "clearance {c}");
}

#[test]
fn a_blind_spot_in_the_floor_is_bridged() {
    let mut pts = room();
    pts.retain(|p| !(p.z.abs() < 0.01 && (p.x - 3.0).hypot(p.y - 2.0) < 0.8));
    let m = build(pts);
    assert_eq!(m.regions().len(), 1);
    let floor = &m.regions()[0];
    assert!(floor.bridged_area_m2 > 1.5, "bridged {}", floor.bridged_area_m2);
    let s = m.support(glam::DVec2::new(3.0, 2.0), 0.0, 0.2).expect("support over the hole");
    assert!(s.bridged && s.z.abs() < 0.01);
}

#[test]
fn a_stairwell_is_not_bridged_and_treads_are_separate() {
    // Ten treads of 0.17 m rise and 0.28 m going, 1.0 m wide, beside a landing floor.
    let s = 0.02;
    let mut pts = patch(-2.0, 0.0, 0.0, 1.0, s, |_, _| 0.0);
    for k in 0..10 {
        let x0 = k as f64 * 0.28;
        let z = (k + 1) as f64 * 0.17;
        pts.extend(patch(x0 + 0.01, x0 + 0.27, 0.0, 1.0, s, |_, _| z));
        pts.extend(wall_y(0.0, 1.0, x0, z - 0.17, z, s)); // riser
    }
    pts.extend(patch(2.8, 4.8, 0.0, 1.0, s, |_, _| 1.70));
    let m = build(pts);
    let mut heights: Vec<f64> = m.regions().iter().map(|r| r.height_m).collect();
    heights.sort_by(f64::total_cmp);
    assert_eq!(heights.len(), 11, "heights {heights:?}");
    for (k, h) in heights.iter().enumerate().take(10).skip(1) {
        assert!((h - k as f64 * 0.17).abs() < 0.01, "tread {k} at {h}");
    }
    // Risers are relief, not obstacles: the stair is as wide as it is.
    assert!(m.obstacles().is_empty(), "{} obstacle points", m.obstacles().len());
}

#[test]
fn a_ramp_is_its_own_region_with_its_slope() {
    let s = 0.02;
    let slope = 1.0 / 12.0;
    let mut pts = patch(-2.0, 0.0, 0.0, 1.5, s, |_, _| 0.0);
    pts.extend(patch(0.0, 6.0, 0.0, 1.5, s, |x, _| x * slope));
    pts.extend(patch(6.0, 8.0, 0.0, 1.5, s, |_, _| 0.5));
    let m = build(pts);
    let ramp = m.regions().iter().find(|r| r.slope_deg > 1.0).expect("a sloped region");
    let truth = slope.atan().to_degrees();
    assert!((ramp.slope_deg - truth).abs() < 0.5, "slope {} vs {truth}", ramp.slope_deg);
    assert!(m.regions().iter().filter(|r| r.slope_deg < 0.5).count() >= 2);
}

#[test]
fn a_table_is_an_obstacle_for_the_floor_under_it() {
    let s = 0.02;
    let mut pts = room();
    pts.extend(patch(2.0, 3.0, 1.0, 2.0, s, |_, _| 0.75));
    let m = build(pts);
    let top: Vec<_> =
        m.q().iter().zip(m.classes()).filter(|(p, _)| (p.z - 0.75).abs() < 0.02).collect();
    assert!(!top.is_empty());
    // The table top is a raised surface of its own, and an obstacle for the floor.
    let obstacles: std::collections::HashSet<u32> = m.obstacles().iter().copied().collect();
    let on_top: Vec<usize> =
        (0..m.q().len()).filter(|&i| (m.q()[i].z - 0.75).abs() < 0.02).collect();
    let blocked = on_top.iter().filter(|&&i| obstacles.contains(&(i as u32))).count();
    assert!(blocked * 10 >= on_top.len() * 9, "{blocked} of {} table points", on_top.len());
    assert!(top.iter().all(|(_, c)| matches!(c, PointClass::Walk(_) | PointClass::Obstacle)));
    let c = m.clearance(DVec3::new(2.5, 1.5, 0.0), 0.25, 2.0, 3.0);
    assert!(c < 0.1, "under the table: {c}");
}

#[test]
fn cylinder_queries_return_only_points_inside() {
    let m = build(room());
    let cyl = Cylinder::around(DVec3::new(3.0, 2.0, 0.0), 0.3, 0.1);
    let hits = m.regions_in_cylinder(&cyl);
    assert_eq!(hits.len(), 1);
    let h = hits[0];
    assert!(cyl.contains(h.centroid));
    let expected = m.regions()[h.region as usize]
        .points
        .iter()
        .filter(|&&i| cyl.contains(m.q()[i as usize]))
        .count();
    assert_eq!(h.count, expected);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let b = EnvironmentBuilder::default();
    let empty = b.build(&PointCloud::default());
    assert!(matches!(empty, Err(pointenv::Error::TooFewPoints { .. })));
    let nan = PointCloud::from_positions(vec![DVec3::NAN; 100]);
    assert!(matches!(b.build(&nan), Err(pointenv::Error::TooFewPoints { points: 0, .. })));
    let walls = PointCloud::from_positions(wall_x(0.0, 5.0, 0.0, 0.0, 2.5, 0.02));
    assert!(matches!(b.build(&walls), Err(pointenv::Error::NoWalkSurface { .. })));
    let bad = EnvironmentBuilder { voxel_size_m: -1.0, ..b };
    assert!(matches!(
        bad.build(&PointCloud::from_positions(room())),
        Err(pointenv::Error::InvalidParameter { name: "voxel_size", .. })
    ));
    let mut with_nan = room();
    with_nan.push(DVec3::new(f64::INFINITY, 0.0, 0.0));
    let m = b.build(&PointCloud::from_positions(with_nan)).expect("model");
    assert_eq!(m.stats().dropped_points, 1);
}

mod properties {
    use super::*;
    use proptest::prelude::*;
    use std::sync::OnceLock;

    /// A room with a stair beside it: levels, treads and walls, built once.
    fn model() -> &'static pointenv::EnvironmentModel {
        static MODEL: OnceLock<pointenv::EnvironmentModel> = OnceLock::new();
        MODEL.get_or_init(|| {
            let mut pts = room();
            for k in 0..5 {
                let x0 = 6.2 + k as f64 * 0.28;
                let z = (k + 1) as f64 * 0.17;
                pts.extend(patch(x0 + 0.01, x0 + 0.27, 0.5, 1.5, 0.02, |_, _| z));
            }
            build(pts)
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

        /// Every region a cylinder query returns has exactly that many of its points inside,
        /// with their centroid inside too; regions not returned have none inside.
        #[test]
        fn cylinder_hits_are_exact(
            x in -0.5f64..8.0, y in -0.5f64..4.5, z in -0.3f64..1.2,
            r in 0.02f64..1.0, h in 0.01f64..0.5,
        ) {
            let m = model();
            let cyl = Cylinder::around(DVec3::new(x, y, z), r, h);
            let hits = m.regions_in_cylinder(&cyl);
            for region in m.regions() {
                let inside: Vec<DVec3> = region
                    .points
                    .iter()
                    .map(|&i| m.q()[i as usize])
                    .filter(|p| cyl.contains(*p))
                    .collect();
                match hits.iter().find(|h| h.region == region.id) {
                    Some(hit) => {
                        prop_assert_eq!(hit.count, inside.len());
                        let c = inside.iter().fold(DVec3::ZERO, |a, p| a + *p) / inside.len() as f64;
                        prop_assert!((hit.centroid - c).length() < 1e-9);
                    }
                    None => prop_assert!(inside.is_empty()),
                }
            }
            prop_assert!(hits.windows(2).all(|w| w[0].count >= w[1].count));
        }

        /// A support found is within the tolerance asked and on the region it names.
        #[test]
        fn support_is_within_tolerance(x in -0.5f64..8.0, y in -0.5f64..4.5, z in -0.3f64..1.2, dz in 0.0f64..0.3) {
            let m = model();
            if let Some(s) = m.support(glam::DVec2::new(x, y), z, dz) {
                prop_assert!((s.z - z).abs() <= dz + 0.02);
                prop_assert!((s.region as usize) < m.regions().len());
            }
        }
    }
}
