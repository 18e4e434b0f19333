//! The route graph knows the model's stairs: its edges name them, and so do its errors.

use pointenv::synth::{OfficeSpec, ScanOptions, SyntheticBuilding};
use pointenv::EnvironmentBuilder;
use routegraph::{Error, GraphParams, Profile, RouteGraph, SearchOptions};

#[test]
fn a_wheelchair_is_told_which_stair_blocks_it() {
    let b = SyntheticBuilding::office(OfficeSpec::stair_only()).expect("building");
    let cloud = b
        .scan(&ScanOptions { target_points: 2_000_000, seed: 1, ..ScanOptions::default() })
        .expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    assert_eq!(model.stairs().len(), 1, "stairs {:?}", model.stairs());
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build_with_stairs(&model, &params, model.stairs()).expect("graph");
    assert!(graph.edges().iter().any(|e| e.stair == Some(0)));
    let place = |n: &str| glam::DVec3::from(b.truth().places[n]);
    let (start, goal) = (place("stair_bottom"), place("stair_top"));
    let adult = graph
        .route(start, goal, &Profile::adult(), &SearchOptions::default())
        .expect("adult route");
    assert_eq!(adult.steps_up, model.stairs()[0].risers());
    match graph.route(start, goal, &Profile::wheelchair(), &SearchOptions::default()) {
        Err(e @ Error::NoRoute { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("stair 0 (17 risers of 0.17 m)"), "{msg}");
        }
        other => panic!("expected NoRoute, got {other:?}"),
    }
}
