//! The synthetic scanned office (pointenv::synth): routes against its known doors, stair,
//! ramp and corridor, on a model built from a 1.5 M-point scan.

use std::sync::OnceLock;

use glam::DVec3;
use pointenv::synth::{self, BuildingTruth};
use pointenv::{EnvironmentBuilder, EnvironmentModel, WalkSurface};
use proptest::prelude::*;
use routegraph::{
    plan_route, EdgeKind, Error, GraphParams, Plan, PlanOptions, RouteGraph, RouteProfile,
};

struct Office {
    model: EnvironmentModel,
    truth: BuildingTruth,
    graph: RouteGraph,
}

fn office() -> &'static Office {
    static OFFICE: OnceLock<Office> = OnceLock::new();
    OFFICE.get_or_init(|| {
        let (cloud, truth) = synth::office(1_500_000, 3).expect("synthetic office");
        let model = EnvironmentBuilder::default().build(&cloud).expect("model");
        let graph = RouteGraph::build(&model, &GraphParams::for_environment(model.params()))
            .expect("graph");
        Office { model, truth, graph }
    })
}

fn place(name: &str) -> DVec3 {
    DVec3::from_array(office().truth.places[name])
}

fn plan(a: DVec3, b: DVec3, p: &RouteProfile) -> Result<Plan, Error> {
    let o = office();
    plan_route(&o.model, &o.graph, a, b, p, &PlanOptions::default())
}

#[test]
fn the_0_75_m_door_of_room_s2_blocks_the_wheelchair_but_not_the_walker() {
    let door = office().truth.door("room_s2").expect("door").clone();
    let (a, b) = (place("corridor_g"), place("room_s2"));
    let walker = plan(a, b, &RouteProfile::adult()).expect("the walker gets in");
    // Its narrowest place is the door: half its clear width, to 2 cm.
    let half = door.clear_width / 2.0;
    assert!(
        (walker.route.min_clearance_m - half).abs() <= 0.02,
        "{}",
        walker.route.min_clearance_m
    );
    assert!(
        walker
            .route
            .narrowest
            .truncate()
            .distance(glam::DVec2::new(door.centre[0], door.centre[1]))
            < 0.4
    );
    match plan(a, b, &RouteProfile::wheelchair()) {
        Err(Error::NoRoute { barrier: Some(barrier), .. }) => {
            assert!(barrier.contains("narrower than its half-width of 0.40 m"), "{barrier}");
        }
        other => panic!("the wheelchair got into room_s2: {other:?}"),
    }
    // The 1.0 m door of room_s3 (12 mm threshold) lets it in, without a step.
    let chair = plan(a, place("room_s3"), &RouteProfile::wheelchair()).expect("room_s3");
    assert_eq!((chair.route.steps_up, chair.route.steps_down), (0, 0));
}

#[test]
fn up_to_the_upper_floor_the_walker_takes_the_stair_and_the_wheelchair_the_ramp() {
    let o = office();
    let (a, b) = (place("entrance"), place("top"));
    let walker = plan(a, b, &RouteProfile::adult()).expect("walker");
    let risers = o.truth.stair.riser_heights.len();
    assert_eq!(walker.route.steps_up, risers, "one step edge per riser");
    assert!(walker.route.max_step_m <= 0.2 + 0.01);
    assert!((walker.route.rise_m - 2.89).abs() < 0.03);
    let chair = plan(a, b, &RouteProfile::wheelchair()).expect("wheelchair");
    assert_eq!((chair.route.steps_up, chair.route.steps_down), (0, 0));
    for &e in &chair.route.edges {
        let e = &o.graph.edges()[e as usize];
        assert_ne!(e.kind, EdgeKind::Step);
        assert!(e.grade <= 0.1 && e.clearance_m >= 0.4);
    }
    // By the 1:12 ramp: about 4 × 8.67 m of runs more than the stair.
    assert!(chair.route.length_m > walker.route.length_m + 30.0, "{}", chair.route.length_m);
    assert!(chair.route.max_grade > 0.07, "it climbs a slope");
    // Both trajectories end on the upper floor.
    for p in [&walker, &chair] {
        let last = p.trajectory.points.last().expect("points");
        assert!((last.z - 2.89).abs() < 0.03);
    }
}

#[test]
fn along_the_corridor_the_route_is_straight_and_as_wide_as_the_corridor() {
    // corridor_g is clear between y = 8 and y = 10: 1.0 m free half-width on its middle.
    let (a, b) = (DVec3::new(1.6, 9.0, 0.0), DVec3::new(7.9, 9.0, 0.0));
    let p = plan(a, b, &RouteProfile::adult()).expect("route");
    // The route runs between the nodes the ends snapped onto; the trajectory from the ends.
    let g = &office().graph;
    let node = |k: usize| g.nodes()[p.route.nodes[k] as usize].position;
    let between = node(0).distance(node(p.route.nodes.len() - 1));
    assert!((p.route.length_m - between) / between < 0.03, "{} vs {between}", p.route.length_m);
    let truth = a.distance(b);
    let s = p.summary();
    let len = s.length_m.expect("length");
    assert!((len - truth).abs() / truth < 0.01, "{len}");
    let m = s.min_clearance_m.expect("clearance");
    assert!((m - 1.0).abs() <= 0.02, "{m}");
}

#[test]
fn a_start_above_the_floor_is_off_surface_and_says_how_far() {
    let start = DVec3::new(15.0, 9.0, 1.4);
    match plan(start, place("top"), &RouteProfile::adult()) {
        Err(Error::OffSurface { nearest_m, .. }) => assert!((nearest_m - 1.4).abs() < 0.15),
        other => panic!("{other:?}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Between any two nodes of the building, each trajectory point lies in its node's
    /// cylinder and on a walk surface.
    #[test]
    fn office_trajectories_stay_in_their_cylinders_on_the_surfaces(i in 0usize..100_000, j in 0usize..100_000) {
        let o = office();
        let main: Vec<u32> = (0..o.graph.nodes().len() as u32)
            .filter(|&v| o.graph.nodes()[v as usize].component == 0)
            .collect();
        let (a, b) = (main[i % main.len()], main[j % main.len()]);
        let (a, b) = (o.graph.nodes()[a as usize].position, o.graph.nodes()[b as usize].position);
        if let Ok(p) = plan(a, b, &RouteProfile::adult()) {
            for (q, &v) in p.trajectory.points.iter().zip(&p.trajectory.nodes) {
                let cyl = o.graph.cylinder(v).expect("node");
                prop_assert!(cyl.contains(*q), "{q} outside {cyl:?}");
                // On a surface: the model reports bridged spots at their plane's height,
                // and looks them up by the column's own, within millimetres.
                let s = o.model.support(q.truncate(), q.z, 0.02);
                prop_assert!(s.is_some_and(|s| (s.z - q.z).abs() < 0.02), "{q} off the surfaces");
            }
            // no step beyond the profile's own (its step plus the scan tolerance)
            let walker = RouteProfile::adult();
            for &e in &p.route.edges {
                let step = o.graph.edges()[e as usize].step_m;
                prop_assert!(step <= walker.max_step_m + walker.height_tolerance_m, "{step}");
            }
        }
    }
}
