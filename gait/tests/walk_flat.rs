//! Walks on flat floors: straight and L-shaped trajectories reach their goals, every heel
//! strike lands on the surface within 5 mm of its support height and within 5 mm of its
//! target, a turn never exceeds θ_turn^max, a gap stops the walker with a reason, and bad
//! input gives typed errors.

use dhm::{Body, Sex, Side};
use gait::testing::GridFloor;
use gait::{Error, MostPoints, Speed, StopReason, WalkOptions, Walker};
use glam::{DVec2, DVec3};
use pointenv::{EnvironmentBuilder, PointCloud, WalkSurface};
use proptest::prelude::*;
use std::sync::OnceLock;

fn walker() -> &'static Walker {
    static W: OnceLock<Walker> = OnceLock::new();
    W.get_or_init(|| {
        Walker::with_bundled(Body::new(1.65, Sex::Female, None).unwrap(), Speed::Free).unwrap()
    })
}

/// A floor patch `[x0, x1] × [y0, y1]` at `z` every 2 cm, as an environment model.
fn model_floor(x0: f64, x1: f64, y0: f64, y1: f64, z: f64) -> pointenv::EnvironmentModel {
    let s = 0.02;
    let (nx, ny) = (((x1 - x0) / s).round() as usize, ((y1 - y0) / s).round() as usize);
    let mut pts = Vec::with_capacity((nx + 1) * (ny + 1));
    for i in 0..=nx {
        for j in 0..=ny {
            pts.push(DVec3::new(x0 + i as f64 * s, y0 + j as f64 * s, z));
        }
    }
    EnvironmentBuilder::default().build(&PointCloud::from_positions(pts)).unwrap()
}

fn model() -> &'static pointenv::EnvironmentModel {
    static M: OnceLock<pointenv::EnvironmentModel> = OnceLock::new();
    M.get_or_init(|| model_floor(-1.5, 7.0, -1.5, 5.0, 0.25))
}

/// Every heel strike lies within 5 mm of the surface's support height and of its target.
fn check_heel_strikes(surface: &dyn WalkSurface, walk: &gait::Walk) {
    for (k, s) in walk.steps.iter().enumerate() {
        let h = s.heel_strike;
        let sup = surface
            .support(h.truncate(), h.z, 0.1)
            .unwrap_or_else(|| panic!("step {k}: heel strike {h} on no surface"));
        assert!((h.z - sup.z).abs() < 0.005, "step {k}: heel {} vs support {}", h.z, sup.z);
        assert!((h - s.heel_target).length() < 0.005, "step {k}: {h} vs target {}", s.heel_target);
    }
}

#[test]
fn straight_walk_reaches_the_goal() {
    let floor = GridFloor::open(0.0);
    let goal = DVec3::new(6.0, 0.0, 0.0);
    let walk = walker().walk(&floor, &[DVec3::ZERO, goal], &WalkOptions::default()).unwrap();
    assert!(walk.reached, "{:?}", walk.stop);
    let last = walk.motion.poses.last().unwrap().root_position;
    assert!((last - goal).truncate().length() <= walker().gait().step_length() + 1e-9);
    assert_eq!(walk.motion.poses.len(), 1 + 100 * walk.steps.len());
    assert_eq!(walk.footprints.len(), walk.steps.len() + 1);
    // sides alternate, starting with the right swing
    for (k, s) in walk.steps.iter().enumerate() {
        assert_eq!(s.side, if k % 2 == 0 { Side::Right } else { Side::Left });
        assert!(s.turn_rad.abs() < 5f64.to_radians(), "step {k} turns {}", s.turn_rad.to_degrees());
    }
    // the feet keep their sides of the line
    for f in &walk.footprints {
        let y = f.position.y;
        match f.side {
            Side::Left => assert!(y > 0.0, "left foot at {y}"),
            Side::Right => assert!(y < 0.0, "right foot at {y}"),
        }
    }
    check_heel_strikes(&floor, &walk);
    let s = walk.summary();
    assert!(s.path_length_m > 5.0 && s.path_length_m < 6.5, "{}", s.path_length_m);
    assert!(
        (s.walk_time_s - walk.steps.len() as f64 * walker().gait().step_duration()).abs() < 1e-9
    );
    for key in ["b2", "b3", "b4", "b5", "steps"] {
        assert!(s.seconds[key] >= 0.0);
    }
    let json = serde_json::to_string(&s).unwrap();
    assert!(json.contains("\"reached\":true") && json.contains("\"footprints\""));
}

#[test]
fn l_shaped_walk_reaches_the_goal_on_an_environment_model() {
    let m = model();
    let z = 0.25;
    let path = [DVec3::new(0.0, 0.0, z), DVec3::new(4.5, 0.0, z), DVec3::new(4.5, 3.5, z)];
    let walk = walker().walk(m, &path, &WalkOptions::default()).unwrap();
    assert!(walk.reached, "{:?}", walk.stop);
    assert!(walk.max_turn_rad > 20f64.to_radians());
    assert!(walk.max_turn_rad <= 40f64.to_radians() + 1e-12);
    check_heel_strikes(m, &walk);
    // no footprint strays far from the L
    for f in &walk.footprints {
        let p = f.position.truncate();
        let d = p.y.abs().min((p.x - 4.5).abs());
        assert!(d < 0.8, "footprint {p} is {d:.2} m off the path");
    }
}

#[test]
fn both_feet_start_and_the_left_leg_can_lead() {
    let floor = GridFloor::open(-0.3);
    let opts = WalkOptions { first_swing: Side::Left, ..WalkOptions::default() };
    let path = [DVec3::new(1.0, 1.0, -0.3), DVec3::new(1.0, -3.0, -0.3)];
    let walk = walker().walk(&floor, &path, &opts).unwrap();
    assert!(walk.reached);
    assert_eq!(walk.steps[0].side, Side::Left);
    check_heel_strikes(&floor, &walk);
}

#[test]
fn a_gap_stops_the_walker_with_a_reason() {
    // a 1.5 m wide gap across the path from x = 2 to 3.5
    let mut floor = GridFloor::open(0.0);
    floor.holes.push((DVec2::new(2.0, -5.0), DVec2::new(3.5, 5.0)));
    let walk = walker()
        .walk(&floor, &[DVec3::ZERO, DVec3::new(6.0, 0.0, 0.0)], &WalkOptions::default())
        .unwrap();
    assert!(!walk.reached);
    match walk.stop {
        Some(StopReason::NoFoothold { probe, position, .. }) => {
            assert!(probe.x > 1.5 && probe.x < 4.0, "probe {probe}");
            // the feet stay before the edge; the pelvis may lean over it
            assert!(position.x < 2.4, "pelvis {position}");
        }
        other => panic!("expected NoFoothold, got {other:?}"),
    }
    for f in &walk.footprints {
        assert!(floor.has_point(f.position.truncate()), "footprint in the void: {}", f.position);
        assert!(f.position.x < 2.0);
    }
    check_heel_strikes(&floor, &walk);
}

#[test]
fn a_narrow_gap_is_stepped_over() {
    let mut floor = GridFloor::open(0.0);
    floor.holes.push((DVec2::new(2.2, -5.0), DVec2::new(2.45, 5.0)));
    let walk = walker()
        .walk(&floor, &[DVec3::ZERO, DVec3::new(5.0, 0.0, 0.0)], &WalkOptions::default())
        .unwrap();
    assert!(walk.reached, "{:?}", walk.stop);
    for f in &walk.footprints {
        assert!(floor.has_point(f.position.truncate()), "footprint in the gap: {}", f.position);
    }
}

#[test]
fn the_floor_ending_stops_the_walk_on_a_model() {
    // the model's floor ends at x = 7; the goal is beyond it
    let m = model();
    let z = 0.25;
    let walk = walker()
        .walk(m, &[DVec3::new(0.0, 0.0, z), DVec3::new(12.0, 0.0, z)], &WalkOptions::default())
        .unwrap();
    assert!(!walk.reached);
    assert!(matches!(walk.stop, Some(StopReason::NoFoothold { .. })), "{:?}", walk.stop);
    for f in &walk.footprints {
        assert!(f.position.x < 7.05, "{}", f.position);
    }
}

#[test]
fn bad_input_gives_typed_errors() {
    let floor = GridFloor::open(0.0);
    let w = walker();
    let o = WalkOptions::default();
    assert!(matches!(w.walk(&floor, &[], &o), Err(Error::EmptyTrajectory)));
    let nan = [DVec3::ZERO, DVec3::new(f64::NAN, 0.0, 0.0)];
    assert!(matches!(w.walk(&floor, &nan, &o), Err(Error::NonFiniteTrajectory { index: 1, .. })));
    let bad = WalkOptions { max_turn_rad: f64::NAN, ..WalkOptions::default() };
    assert!(matches!(
        w.walk(&floor, &[DVec3::ZERO], &bad),
        Err(Error::InvalidOption { field: "max_turn_rad", .. })
    ));
    let bad = WalkOptions { step_scales: vec![], ..WalkOptions::default() };
    assert!(matches!(w.walk(&floor, &[DVec3::ZERO], &bad), Err(Error::InvalidOption { .. })));
    let bad = WalkOptions { foothold_radius_m: -0.1, ..WalkOptions::default() };
    assert!(matches!(w.walk(&floor, &[DVec3::ZERO], &bad), Err(Error::InvalidOption { .. })));
    // a start on no surface
    let mut holey = GridFloor::open(0.0);
    holey.holes.push((DVec2::splat(-3.0), DVec2::splat(3.0)));
    assert!(matches!(
        w.walk(&holey, &[DVec3::ZERO, DVec3::X * 5.0], &o),
        Err(Error::StartOffSurface { .. })
    ));
    // a single point: already there
    let walk = w.walk(&floor, &[DVec3::ZERO], &o).unwrap();
    assert!(walk.reached && walk.steps.is_empty());
    // a non-finite reach target for a single step
    let state = w.start(&floor, DVec3::ZERO, 0.0, Side::Right, &o).unwrap();
    assert!(matches!(
        w.step(&floor, &MostPoints::default(), &state, DVec3::splat(f64::INFINITY), &o),
        Err(Error::NonFiniteTrajectory { .. })
    ));
}

/// A random polyline of 3–5 points with turns up to ±150°, legs 1.5–4 m.
fn polyline() -> impl Strategy<Value = Vec<DVec3>> {
    prop::collection::vec((1.5f64..4.0, -2.6f64..2.6), 2..5).prop_map(|legs| {
        let (mut p, mut h) = (DVec3::ZERO, 0.0f64);
        let mut out = vec![p];
        for (len, turn) in legs {
            h += turn;
            p += len * DVec3::new(h.cos(), h.sin(), 0.0);
            out.push(p);
        }
        out
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn a_turn_per_step_never_exceeds_the_maximum(path in polyline(), max_deg in 10.0f64..60.0) {
        let floor = GridFloor::open(0.0);
        let opts = WalkOptions { max_turn_rad: max_deg.to_radians(), max_steps: Some(40), ..WalkOptions::default() };
        let walk = walker().walk(&floor, &path, &opts).unwrap();
        prop_assert!(!walk.steps.is_empty());
        for s in &walk.steps {
            prop_assert!(s.turn_rad.abs() <= opts.max_turn_rad + 1e-12, "turn {} > {max_deg}", s.turn_rad.to_degrees());
        }
        prop_assert!(walk.max_turn_rad <= opts.max_turn_rad + 1e-12);
    }

    #[test]
    fn heel_strikes_land_on_the_floor(path in polyline(), z in -1.0f64..1.0) {
        let floor = GridFloor::open(z);
        let path: Vec<DVec3> = path.iter().map(|p| DVec3::new(p.x, p.y, z)).collect();
        let opts = WalkOptions { max_steps: Some(30), ..WalkOptions::default() };
        let walk = walker().walk(&floor, &path, &opts).unwrap();
        for s in &walk.steps {
            prop_assert!((s.heel_strike.z - z).abs() < 0.005, "heel {} on floor {z}", s.heel_strike.z);
            prop_assert!((s.heel_strike - s.heel_target).length() < 0.005);
        }
    }
}
