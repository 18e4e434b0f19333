//! Bad input gives typed errors that say what is wrong, never a panic.

mod common;

use common::{corridor, BoxWorld, Floor};
use glam::{DVec2, DVec3};
use proptest::prelude::*;
use routegraph::{
    plan_route, Endpoint, Error, GraphParams, PlanOptions, Route, RouteGraph, RouteProfile,
    SearchOptions, ShortestLength, Trajectory, TrajectoryParams,
};

fn corridor_graph() -> (BoxWorld, RouteGraph) {
    let w = corridor(10.0, 1.5);
    let g = RouteGraph::build(&w, &GraphParams::default()).expect("graph");
    (w, g)
}

#[test]
fn a_start_off_every_walk_surface_says_how_far_the_nearest_is() {
    let (w, g) = corridor_graph();
    let opts = PlanOptions::default();
    // 1.5 m above the floor.
    let start = DVec3::new(5.0, 0.75, 1.5);
    let goal = DVec3::new(9.0, 0.75, 0.0);
    match plan_route(&w, &g, start, goal, &RouteProfile::adult(), &opts) {
        Err(e @ Error::OffSurface { which: Endpoint::Start, nearest_m, .. }) => {
            assert!((nearest_m - 1.5).abs() < 0.2, "{nearest_m}");
            let msg = e.to_string();
            assert!(msg.contains("start") && msg.contains("m away"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    // A goal far outside the building.
    match plan_route(&w, &g, goal, DVec3::new(40.0, 0.75, 0.0), &RouteProfile::adult(), &opts) {
        Err(Error::OffSurface { which: Endpoint::Goal, nearest_m, nearest, .. }) => {
            assert!((nearest_m - (40.0 - nearest[0])).abs() < 0.3 && nearest_m > 29.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_points_and_parameters_are_rejected_by_name() {
    let (w, g) = corridor_graph();
    let ok = DVec3::new(2.0, 0.75, 0.0);
    let opts = PlanOptions::default();
    for bad in [DVec3::NAN, DVec3::new(f64::INFINITY, 0.0, 0.0), DVec3::new(1.0, f64::NAN, 0.0)] {
        assert!(matches!(
            plan_route(&w, &g, bad, ok, &RouteProfile::adult(), &opts),
            Err(Error::NonFinitePoint { which: Endpoint::Start, .. })
        ));
        assert!(matches!(
            plan_route(&w, &g, ok, bad, &RouteProfile::adult(), &opts),
            Err(Error::NonFinitePoint { which: Endpoint::Goal, .. })
        ));
    }
    let bad = GraphParams { spacing_m: -1.0, ..GraphParams::default() };
    assert!(matches!(
        RouteGraph::build(&w, &bad),
        Err(Error::InvalidParameter { name: "spacing_m", .. })
    ));
    let bad = SearchOptions { snap_tolerance_m: f64::NAN };
    assert!(matches!(
        g.route(ok, ok, &RouteProfile::adult(), &bad),
        Err(Error::InvalidParameter { name: "snap_tolerance_m", .. })
    ));
    let route =
        g.route(ok, DVec3::new(8.0, 0.75, 0.0), &RouteProfile::adult(), &Default::default());
    let route = route.expect("route");
    let bad = TrajectoryParams { spacing_m: 0.0, ..TrajectoryParams::default() };
    assert!(matches!(
        Trajectory::from_route(&w, &g, &route, 0.275, &bad),
        Err(Error::InvalidParameter { name: "spacing_m", .. })
    ));
    let foreign = Route { nodes: vec![u32::MAX], ..route };
    assert!(matches!(
        Trajectory::from_route(&w, &g, &foreign, 0.275, &TrajectoryParams::default()),
        Err(Error::InvalidParameter { name: "route.nodes", .. })
    ));
}

#[test]
fn a_goal_in_an_unconnected_part_names_both_parts() {
    // Two floors 3 m apart, nothing between.
    let mut w = BoxWorld {
        floors: vec![
            Floor::flat((0.0, 0.0), (4.0, 3.0), 0.0),
            Floor::flat((7.0, 0.0), (11.0, 3.0), 0.0),
        ],
        blocks: vec![],
    };
    w.walls_around((0.0, 0.0), (4.0, 3.0), 0.0, 0.2, 2.5);
    w.walls_around((7.0, 0.0), (11.0, 3.0), 0.0, 0.2, 2.5);
    let g = RouteGraph::build(&w, &GraphParams::default()).expect("graph");
    assert_eq!(g.components().len(), 2);
    let (a, b) = (DVec3::new(2.0, 1.5, 0.0), DVec3::new(9.0, 1.5, 0.0));
    match g.route(a, b, &RouteProfile::adult(), &SearchOptions::default()) {
        Err(e @ Error::NoRoute { .. }) => {
            let Error::NoRoute { start, goal, barrier, .. } = &e else { unreachable!() };
            assert_ne!(start.id, goal.id);
            assert!(barrier.is_none(), "nothing joins them at all");
            assert!(start.max[0] < 4.1 && goal.min[0] > 6.9);
            let msg = e.to_string();
            assert!(msg.contains(&format!("component #{}", start.id)), "{msg}");
            assert!(msg.contains(&format!("component #{}", goal.id)), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    // The same with no profile limits at all.
    assert!(matches!(
        g.route(a, b, &ShortestLength, &SearchOptions::default()),
        Err(Error::NoRoute { .. })
    ));
}

#[test]
fn a_start_where_the_body_does_not_fit_is_told_the_free_width() {
    // A 0.5 m corridor: on a walk surface, but too narrow for the wheelchair.
    let w = corridor(6.0, 0.5);
    let g = RouteGraph::build(&w, &GraphParams::default()).expect("graph");
    let (a, b) = (DVec3::new(1.0, 0.25, 0.0), DVec3::new(5.0, 0.25, 0.0));
    match g.route(a, b, &RouteProfile::wheelchair(), &SearchOptions::default()) {
        Err(e @ Error::NoRoomAt { .. }) => {
            let Error::NoRoomAt { widest_m, half_width_m, .. } = &e else { unreachable!() };
            assert!((widest_m - 0.25).abs() < 0.02 && *half_width_m == 0.4, "{e}");
        }
        other => panic!("{other:?}"),
    }
    assert!(g
        .route(
            a,
            b,
            &RouteProfile::adult().with_narrow_penalty(0.5, 1.0),
            &SearchOptions::default()
        )
        .is_err());
    let slim = RouteProfile { half_width_m: 0.2, ..RouteProfile::adult() };
    assert!(g.route(a, b, &slim, &SearchOptions::default()).is_ok());
}

#[test]
fn nothing_to_stand_on_is_an_empty_graph_error() {
    let empty = BoxWorld::default();
    assert!(matches!(
        RouteGraph::build(&empty, &GraphParams::default()),
        Err(Error::EmptyGraph { samples: 0, .. })
    ));
    // A floor entirely under a table top 0.7 m above it: only the table top stands.
    let w = BoxWorld {
        floors: vec![
            Floor::flat((0.0, 0.0), (2.0, 1.0), 0.0),
            Floor::flat((0.0, 0.0), (2.0, 1.0), 0.7),
        ],
        blocks: vec![],
    };
    let g = RouteGraph::build(&w, &GraphParams::default()).expect("graph");
    assert!(g.nodes().iter().all(|n| n.region == 1));
    assert!(g.stats().covered > 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any start and goal, however wild, give a route or a typed error.
    #[test]
    fn any_points_give_a_route_or_an_error(
        a in prop::array::uniform3(prop_oneof![-1e12..1e12f64, -20.0..20.0f64, Just(f64::NAN), Just(f64::INFINITY)]),
        b in prop::array::uniform3(-5.0..15.0f64),
        tol in prop_oneof![0.0..3.0f64, Just(-1.0), Just(f64::NAN), Just(1e300)],
    ) {
        let (w, g) = corridor_graph();
        let opts = PlanOptions { search: SearchOptions { snap_tolerance_m: tol }, ..PlanOptions::default() };
        for profile in [RouteProfile::adult(), RouteProfile::wheelchair()] {
            let r = plan_route(&w, &g, DVec3::from_array(a), DVec3::from_array(b), &profile, &opts);
            if let Ok(p) = r {
                prop_assert!(p.trajectory.points.iter().all(|q| q.is_finite()));
                prop_assert!(p.route.length_m.is_finite());
            }
        }
        let _ = g.nodes_near(DVec3::from_array(a), tol);
        let _ = g.nearest_node(DVec3::from_array(a));
        let _ = DVec2::ZERO;
    }
}

#[test]
fn start_and_goal_on_one_node_and_the_json_summary() {
    let (w, g) = corridor_graph();
    let a = DVec3::new(5.0, 0.75, 0.0);
    let p =
        plan_route(&w, &g, a, a, &RouteProfile::adult(), &PlanOptions::default()).expect("plan");
    assert_eq!(p.route.nodes.len(), 1);
    assert_eq!(p.route.length_m, 0.0);
    assert_eq!(p.trajectory.len(), 1);
    let json = serde_json::to_value(p.summary()).expect("json");
    assert_eq!(json["reachable"], true);
    assert_eq!(json["steps_up"], 0);
    let pts = json["trajectory"].as_array().expect("array");
    assert_eq!(pts[0].as_array().map(Vec::len), Some(3));
    // A failed query: the reason, and nulls for the figures.
    let err = plan_route(
        &w,
        &g,
        a,
        DVec3::new(5.0, 0.75, 9.0),
        &RouteProfile::adult(),
        &PlanOptions::default(),
    );
    let s = routegraph::RouteSummary::from_result("adult", &err);
    let json = serde_json::to_value(&s).expect("json");
    assert_eq!(json["reachable"], false);
    assert!(json["length_m"].is_null());
    assert!(json["error"].as_str().is_some_and(|e| e.contains("off every walk surface")));
}
