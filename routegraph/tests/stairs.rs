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

/// How far inside the walking line S^0 may cross a winder's riser (m): the taut string
/// passes each turning riser's portal at or outside the walking line, and the spline
/// through its half-step samples, kept in the tread nodes' discs, rounds the corner there
/// by up to 8 cm (the first winder, for a child's half-width). Before S^0 kept to the
/// walking line it crossed 5–15 cm inside it, at 0.37–0.42 m from the narrow end.
const ROUNDING_M: f64 = 0.08;

/// Where the segment `p`–`q` crosses the segment `a`–`b` on the plan, as a share of `a`–`b`.
fn crossing(p: glam::DVec2, q: glam::DVec2, a: glam::DVec2, b: glam::DVec2) -> Option<f64> {
    let (r, s) = (q - p, b - a);
    let den = r.perp_dot(s);
    if den.abs() < 1e-12 {
        return None;
    }
    let t = (a - p).perp_dot(s) / den;
    let u = (a - p).perp_dot(r) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then_some(u)
}

/// On winders the target trajectory crosses each turning riser on the stair's walking line
/// or outside it (0.5 m from the narrow end, the centre on a stair narrower than 1 m), never
/// at the narrow end where the taut string would cut the corner and the goings are too
/// short to stand on. Winders turning either way, 1.1–1.4 m wide, up and down, for an
/// adult's and a child's half-width.
#[test]
fn the_trajectory_crosses_winders_on_the_walking_line() {
    use pointenv::synth::{StairShape, StairSpec, Turn};
    use routegraph::{plan_route, PlanOptions};
    let cases = [(Turn::Left, 1.1, 1), (Turn::Right, 1.4, 2), (Turn::Left, 1.4, 3)];
    for (turn, width, seed) in cases {
        let spec = StairSpec { turn, ..StairSpec::new(StairShape::Winder, 0.17, 0.28, width) };
        let b = SyntheticBuilding::stair_case(spec).expect("stair case");
        let cloud = b
            .scan(&ScanOptions { target_points: 800_000, seed, ..ScanOptions::default() })
            .expect("scan");
        let model = EnvironmentBuilder::default().build(&cloud).expect("model");
        let params = GraphParams::for_environment(model.params());
        let graph = RouteGraph::build(&model, &params).expect("graph");
        let stair = graph.stairs().iter().find(|s| s.turning.contains(&true)).expect("winders");
        let place = |n: &str| glam::DVec3::from(b.truth().places[n]);
        // the adult's half-width, and a child's (0.22 m: narrower bodies cut closer in)
        let child =
            RouteProfile { name: "child".into(), half_width_m: 0.22, ..RouteProfile::adult() };
        for profile in [RouteProfile::adult(), child] {
            for (from, to) in [("bottom", "top"), ("top", "bottom")] {
                let what = format!("{turn:?} {width} m {} {from} → {to}", profile.name);
                let plan = plan_route(
                    &model,
                    &graph,
                    place(from),
                    place(to),
                    &profile,
                    &PlanOptions::default(),
                )
                .unwrap_or_else(|e| panic!("{what}: {e}"));
                let line: Vec<glam::DVec2> =
                    plan.trajectory.points.iter().map(|p| p.truncate()).collect();
                let mut checked = 0;
                for (k, n) in stair.nosings.iter().enumerate().filter(|(k, _)| stair.turning[*k]) {
                    let (a, z) = (n[0].truncate(), n[1].truncate());
                    let len = a.distance(z);
                    let wl = (stair.walking_line[k] - a).dot((z - a) / len);
                    // from the nosing's inner end: the one nearer the walking line
                    let near_a = wl < 0.5 * len;
                    let inner_wl = if near_a { wl } else { len - wl };
                    let from_inner = |u: f64| if near_a { u * len } else { (1.0 - u) * len };
                    let at = line.windows(2).find_map(|w| crossing(w[0], w[1], a, z));
                    let Some(u) = at else { continue };
                    checked += 1;
                    let d = from_inner(u);
                    // (the spline through half-step samples rounds the turn by a few cm)
                    assert!(
                        d >= inner_wl - ROUNDING_M,
                        "{what}: riser {k} crossed {d:.3} m from the narrow end, the walking line is at {inner_wl:.3} m"
                    );
                }
                assert!(checked >= 2, "{what}: {checked} turning risers crossed");
            }
        }
    }
}
