//! Variants of the synthetic office: without the ramp, and with the known faults.

use glam::DVec3;
use pointenv::synth::{OfficeSpec, ScanOptions, SyntheticBuilding};
use pointenv::EnvironmentBuilder;
use routegraph::{Error, GraphParams, RouteGraph, RouteProfile, SearchOptions};

fn graph(spec: OfficeSpec) -> (RouteGraph, SyntheticBuilding) {
    let b = SyntheticBuilding::office(spec).expect("office");
    let opts = ScanOptions { target_points: 1_500_000, seed: 3, ..ScanOptions::default() };
    let cloud = b.scan(&opts).expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    (RouteGraph::build(&model, &GraphParams::default()).expect("graph"), b)
}

#[test]
fn without_the_ramp_the_stair_is_the_only_way_up_and_the_wheelchair_is_told_so() {
    let (g, b) = graph(OfficeSpec::stair_only());
    let place = |n: &str| DVec3::from_array(b.truth().places[n]);
    let (a, t) = (place("entrance"), place("top"));
    let opts = SearchOptions::default();
    let walker = g.route(a, t, &RouteProfile::adult(), &opts).expect("walker");
    assert_eq!(walker.steps_up, b.truth().stair.riser_heights.len());
    match g.route(a, t, &RouteProfile::wheelchair(), &opts) {
        Err(e @ Error::NoRoute { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("17 steps (up to 0.17 m)"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn risers_of_exactly_0_2_m_are_still_climbed() {
    let (g, b) = graph(OfficeSpec::with_faults());
    let place = |n: &str| DVec3::from_array(b.truth().places[n]);
    let walker =
        g.route(place("entrance"), place("top"), &RouteProfile::adult(), &SearchOptions::default());
    let walker = walker.expect("walker");
    assert_eq!(walker.steps_up, 15);
    assert!((walker.max_step_m - 0.2).abs() < 0.01, "{}", walker.max_step_m);
    // A walker who takes no step over 0.18 m goes round by the ramp.
    let careful = RouteProfile { max_step_m: 0.18, ..RouteProfile::adult() };
    let r = g.route(place("entrance"), place("top"), &careful, &SearchOptions::default());
    assert!(r.is_ok_and(|r| r.steps_up == 0 && r.length_m > walker.length_m + 30.0));
}
