//! Tutorial: the route graph G_N, route search and the target walking trajectory S^0, on
//! the bundled real scan and on the synthetic two-storey office.
//!
//! ```sh
//! cargo run --release --example route
//! ```
//! writes `out/route_real_scan.svg`, `out/route_office_walker.svg`,
//! `out/route_office_wheelchair.svg` (plan views: walk surfaces coloured by height,
//! obstacles, narrow nodes, steps, the route's clearance cylinders and its trajectory) and
//! `out/route_office_walker.json`, `out/route_office_wheelchair.json` (the summaries).

use std::path::Path;
use std::time::Instant;

use glam::DVec3;
use scanwalk::pointenv::io::{read_cloud, ReadOptions};
use scanwalk::pointenv::{synth, EnvironmentBuilder};
use scanwalk::routegraph::{
    self, plan_route, GraphParams, Plan, PlanOptions, RouteGraph, RouteProfile, RouteSummary,
};
use scanwalk::scenario::far_apart_roomy_places;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all("out")?;
    let opts = PlanOptions::default();

    // 1. The real indoor lidar scan: across the room, corner to corner.
    let scan = concat!(env!("CARGO_MANIFEST_DIR"), "/data/scans/indoor_room_lidar.pcd");
    let read = read_cloud(Path::new(scan), &ReadOptions::default())?;
    let model = EnvironmentBuilder::default().build(&read.cloud)?;
    let graph = timed("real scan: route graph", || {
        RouteGraph::build(&model, &GraphParams::for_environment(model.params()))
    })?;
    describe(&graph);
    // Two far-apart places where a walker fits: the extremes of x + y on the largest part.
    let Some((a, b)) = far_apart_roomy_places(&graph, 0.4) else {
        return Err("no room to walk in the scan".into());
    };
    let walker = RouteProfile::adult();
    let plan = timed("real scan: route + trajectory", || {
        plan_route(&model, &graph, a, b, &walker, &opts)
    })?;
    report("real scan, adult", &plan);
    routegraph::svg::write_plan(
        Path::new("out/route_real_scan.svg"),
        &model,
        &graph,
        Some(&plan.route),
        Some(&plan.trajectory),
    )?;

    // 2. The synthetic office: from the entrance (ground floor) to `top` (upper floor).
    let (cloud, truth) = synth::office(2_000_000, 1)?;
    let model = EnvironmentBuilder::default().build(&cloud)?;
    let graph = timed("office: route graph", || {
        RouteGraph::build(&model, &GraphParams::for_environment(model.params()))
    })?;
    describe(&graph);
    let place = |name: &str| DVec3::from_array(truth.places[name]);
    let (entrance, top) = (place("entrance"), place("top"));
    for (profile, file) in [
        (RouteProfile::adult(), "route_office_walker"),
        (RouteProfile::wheelchair(), "route_office_wheelchair"),
    ] {
        let result = timed(&format!("office: {} entrance → top", profile.name), || {
            plan_route(&model, &graph, entrance, top, &profile, &opts)
        });
        let summary = RouteSummary::from_result(&profile.name, &result);
        std::fs::write(format!("out/{file}.json"), serde_json::to_string_pretty(&summary)?)?;
        match &result {
            Ok(plan) => {
                report(&format!("office, {}", profile.name), plan);
                routegraph::svg::write_plan(
                    Path::new(&format!("out/{file}.svg")),
                    &model,
                    &graph,
                    Some(&plan.route),
                    Some(&plan.trajectory),
                )?;
            }
            Err(e) => println!("office, {}: {e}", profile.name),
        }
    }

    // 3. What the wheelchair user cannot reach: room_s2 behind its 0.75 m door.
    match graph.route(
        place("corridor_g"),
        place("room_s2"),
        &RouteProfile::wheelchair(),
        &opts.search,
    ) {
        Ok(r) => println!("wheelchair into room_s2: {:.1} m (unexpected)", r.length_m),
        Err(e) => println!("wheelchair into room_s2: {e}"),
    }
    println!("wrote out/route_real_scan.svg, out/route_office_{{walker,wheelchair}}.{{svg,json}}");
    Ok(())
}

fn timed<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let out = f();
    println!("{what}: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    out
}

fn describe(g: &RouteGraph) {
    let s = g.stats();
    println!(
        "  G_N: {} nodes, {} edges ({} steps, {} sloped), {} components; largest: {}",
        s.nodes,
        s.edges,
        s.step_edges,
        s.sloped_edges,
        s.components,
        g.components().first().map(|c| c.to_string()).unwrap_or_default()
    );
}

fn report(what: &str, plan: &Plan) {
    let r = &plan.route;
    let t = &plan.trajectory;
    println!(
        "{what}: {:.2} m along the nodes, {:.2} m of trajectory in {} points; rise {:.2} m, \
         {} steps up (highest {:.3} m), {} down, steepest slope {:.1} %, narrowest {:.2} m \
         free half-width at ({:.2}, {:.2}, {:.2})",
        r.length_m,
        t.length_m(),
        t.len(),
        r.rise_m,
        r.steps_up,
        r.max_step_m,
        r.steps_down,
        r.max_grade * 100.0,
        t.min_clearance_m(),
        r.narrowest.x,
        r.narrowest.y,
        r.narrowest.z
    );
}
