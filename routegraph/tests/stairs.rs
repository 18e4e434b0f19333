//! The route graph knows the model's stairs: its edges name them, and so do its errors.

use pointenv::synth::{OfficeSpec, ScanOptions, SyntheticBuilding};
use pointenv::EnvironmentBuilder;
use routegraph::{Error, GraphParams, RouteGraph, RouteProfile, SearchOptions};

#[test]
fn a_wheelchair_is_told_which_stair_blocks_it() {
    let b = SyntheticBuilding::office(OfficeSpec::stair_only()).expect("building");
    let cloud = b
        .scan(&ScanOptions { target_points: 2_000_000, seed: 1, ..ScanOptions::default() })
        .expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    assert_eq!(model.stairs().len(), 1, "stairs {:?}", model.stairs());
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build(&model, &params).expect("graph");
    assert!(graph.edges().iter().any(|e| e.stair == Some(0)));
    let place = |n: &str| glam::DVec3::from(b.truth().places[n]);
    let (start, goal) = (place("stair_bottom"), place("stair_top"));
    let adult = graph
        .route(start, goal, &RouteProfile::adult(), &SearchOptions::default())
        .expect("adult route");
    assert_eq!(adult.steps_up, model.stairs()[0].risers());
    match graph.route(start, goal, &RouteProfile::wheelchair(), &SearchOptions::default()) {
        Err(e @ Error::NoRoute { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("stair 0 (17 risers of 0.17 m)"), "{msg}");
        }
        other => panic!("expected NoRoute, got {other:?}"),
    }
}

/// Up a straight scanned flight the target trajectory runs straight: its edges across the
/// risers pass through the nosings, so the lattice's placement of each tread's nodes (0.25 m
/// apart, against goings of 0.26–0.30 m) does not bend it. Goings, widths, rotations and
/// scan seeds vary.
#[test]
fn the_trajectory_runs_straight_up_a_flight() {
    use pointenv::synth::{StairShape, StairSpec};
    use routegraph::{plan_route, PlanOptions};
    let cases = [(0.26, 1.2, 0.0, 1), (0.28, 0.9, 30.0, 2), (0.30, 1.0, -65.0, 3)];
    for (going, width, rotation, seed) in cases {
        let spec = StairSpec {
            rotation_deg: rotation,
            ..StairSpec::new(StairShape::Straight, 0.18, going, width)
        };
        let b = SyntheticBuilding::stair_case(spec).expect("stair case");
        let cloud = b
            .scan(&ScanOptions { target_points: 600_000, seed, ..ScanOptions::default() })
            .expect("scan");
        let model = EnvironmentBuilder::default().build(&cloud).expect("model");
        let params = GraphParams::for_environment(model.params());
        let graph = RouteGraph::build(&model, &params).expect("graph");
        let place = |n: &str| glam::DVec3::from(b.truth().places[n]);
        let (bottom, top) = (place("bottom"), place("top"));
        let plan = plan_route(
            &model,
            &graph,
            bottom,
            top,
            &RouteProfile::adult(),
            &PlanOptions::default(),
        )
        .expect("adult plan");
        // the points on the flight, between its first and last risers
        let on: Vec<glam::DVec2> = plan
            .trajectory
            .points
            .iter()
            .filter(|p| p.z > bottom.z + 0.05 && p.z < top.z - 0.05)
            .map(|p| p.truncate())
            .collect();
        assert!(on.len() >= 4, "going {going}: {} points on the flight", on.len());
        let (a, z) = (on[0], on[on.len() - 1]);
        let u = (z - a).normalize();
        let worst = on.iter().map(|p| (*p - a).perp_dot(u).abs()).fold(0.0, f64::max);
        // one straight segment up the flight (the discs alone bent it by 1–3 cm here, and by
        // ±0.25 m on the office's 0.26 m goings)
        assert!(worst <= 0.005, "going {going} width {width} rot {rotation}: off by {worst:.3} m");
    }
}
