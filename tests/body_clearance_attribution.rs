//! Whose finding a body contact is (issue 12): a warning about the building where the way
//! leaves the body less room beside its line than the body reaches to the side; a note on
//! the simulated walk where there was room and the walk left its line. On the tutorial's
//! analytic building (a floor along one wall at y = 0), swept over how close the line runs
//! to the wall and how far the walk strays from a line with room.

#[path = "../examples/own_environment.rs"]
mod own_environment;

use own_environment::StepsBuilding;
use scanwalk::accessibility::criteria::BodyClearance;
use scanwalk::accessibility::{rule_ids, Context, Criterion, Finding, Profile, RuleSet, Severity};
use scanwalk::gait::Walk;
use scanwalk::glam::DVec3;
use scanwalk::pointenv::ObstacleQuery;
use scanwalk::routegraph::{plan_route, GraphParams, Plan, PlanOptions, RouteGraph};

/// A straight line along the wall, `y` from it, on the floor, with its clearances.
fn line_at(env: &StepsBuilding, y: f64, plan: &Plan) -> Plan {
    let mut plan = plan.clone();
    let points: Vec<DVec3> = (0..=12).map(|i| DVec3::new(0.8 + 0.35 * i as f64, y, 0.0)).collect();
    plan.trajectory.clearance_m = points.iter().map(|&p| env.clearance(p, 0.1, 2.0, 1.2)).collect();
    plan.trajectory.nodes = vec![plan.trajectory.nodes[0]; points.len()];
    plan.trajectory.points = points;
    plan
}

/// The body clearance finding of `walk` along `plan`, for `profile`.
fn judge(
    env: &StepsBuilding,
    graph: &RouteGraph,
    plan: &Plan,
    walk: &Walk,
    profile: &Profile,
) -> Finding {
    let body = profile.body().expect("body");
    let ctx = Context {
        model: env,
        graph,
        from: plan.trajectory.points[0],
        to: *plan.trajectory.points.last().expect("points"),
        plan: Some(plan),
        route_error: None,
        refused_way: None,
        walk: Some(walk),
        body: Some(&body),
        profile,
        rules: RuleSet::Ada2010,
    };
    let mut out = Vec::new();
    BodyClearance::default().evaluate(&ctx, &mut out);
    out.into_iter().find(|f| f.rule == rule_ids::body::CLEARANCE).expect("a body clearance finding")
}

fn setup() -> (StepsBuilding, RouteGraph, Plan) {
    let env = StepsBuilding::new(0.17);
    let graph = RouteGraph::build(&env, &GraphParams::default()).expect("graph");
    let plan = plan_route(
        &env,
        &graph,
        DVec3::new(0.8, 1.5, 0.0),
        DVec3::new(5.0, 1.5, 0.0),
        &Profile::adult().route_profile(),
        &PlanOptions::default(),
    )
    .expect("plan");
    (env, graph, plan)
}

#[test]
fn a_way_narrower_than_the_body_is_the_buildings_finding() {
    let (env, graph, plan) = setup();
    for profile in [Profile::adult(), Profile::elderly(), Profile::child()] {
        let walker = profile.walker().expect("walker");
        // Lines closer to the wall than the body's arms swing: the wall is the finding.
        for y in [0.12, 0.16, 0.2] {
            let plan = line_at(&env, y, &plan);
            let walk =
                walker.walk(&env, &plan.trajectory.points, &profile.walk_options()).expect("walk");
            let f = judge(&env, &graph, &plan, &walk, &profile);
            assert!(f.measured < 0.0, "{} at {y}: {}", profile.name, f.message);
            assert_eq!(f.severity, Severity::Warning, "{} at {y}: {}", profile.name, f.message);
            assert!(f.message.contains("less than"), "{}", f.message);
        }
    }
}

#[test]
fn a_walk_that_strays_from_a_line_with_room_is_the_walks_finding() {
    let (env, graph, plan) = setup();
    let plan = line_at(&env, 1.5, &plan);
    for profile in [Profile::adult(), Profile::elderly(), Profile::child()] {
        let walker = profile.walker().expect("walker");
        let walk =
            walker.walk(&env, &plan.trajectory.points, &profile.walk_options()).expect("walk");
        // Along the line the body keeps clear of the wall 1.5 m away.
        let f = judge(&env, &graph, &plan, &walk, &profile);
        assert!(f.measured > 0.0 && f.severity == Severity::Info, "{}", f.message);
        // The same walk strayed toward the wall, to 0.1–0.2 m from it: a contact, and the
        // walk's, not the building's.
        for y in [0.1, 0.15, 0.2] {
            let mut strayed = walk.clone();
            for p in &mut strayed.motion.poses {
                p.root_position.y += y - 1.5;
            }
            let f = judge(&env, &graph, &plan, &strayed, &profile);
            assert!(f.measured < 0.0, "{} to {y}: {}", profile.name, f.message);
            assert_eq!(f.severity, Severity::Info, "{} to {y}: {}", profile.name, f.message);
            assert!(f.is_about_the_walk(), "{:?}", f.element);
            assert!(f.message.contains("left its line"), "{}", f.message);
        }
    }
}
