//! A route across the bundled real indoor lidar scan.

use glam::DVec3;
use pointenv::io::{read_cloud, ReadOptions};
use pointenv::{EnvironmentBuilder, WalkSurface};
use routegraph::{plan_route, GraphParams, PlanOptions, RouteGraph, RouteProfile};

#[test]
fn a_walker_crosses_the_scanned_room() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/scans/indoor_room_lidar.pcd");
    let read = read_cloud(path.as_ref(), &ReadOptions::default()).expect("bundled scan");
    let model = EnvironmentBuilder::default().build(&read.cloud).expect("model");
    let graph = RouteGraph::build(&model, &GraphParams::default()).expect("graph");
    // The two nodes of the largest component farthest apart along x + y.
    let main: Vec<_> =
        graph.nodes().iter().filter(|n| n.component == 0 && n.radius_m > 0.35).collect();
    assert!(main.len() > 100, "{} nodes", main.len());
    let key = |p: DVec3| p.x + p.y;
    let a = main.iter().map(|n| n.position).min_by(|p, q| key(*p).total_cmp(&key(*q))).expect("a");
    let b = main.iter().map(|n| n.position).max_by(|p, q| key(*p).total_cmp(&key(*q))).expect("b");
    let plan = plan_route(&model, &graph, a, b, &RouteProfile::adult(), &PlanOptions::default())
        .expect("a route across the room");
    assert!(plan.route.length_m >= a.distance(b) - 1e-6);
    assert!(plan.route.length_m < a.distance(b) * 1.5);
    let t = &plan.trajectory;
    assert!(t.len() > 5);
    for w in t.points.windows(2) {
        assert!(w[0].distance(w[1]) < 0.36 + 0.2);
    }
    for (p, &v) in t.points.iter().zip(&t.nodes) {
        assert!(graph.cylinder(v).expect("node").contains(*p));
        // Bridged spots are reported at their plane's height, looked up by the column's.
        let s = model.support(p.truncate(), p.z, 0.02).expect("on a walk surface");
        assert!((s.z - p.z).abs() < 0.02);
        assert!(p.z < -1.0, "on the floor, 1.29 m below the scanner");
    }
    let json = plan.summary();
    assert!(json.reachable && json.trajectory.len() == t.len());
}
