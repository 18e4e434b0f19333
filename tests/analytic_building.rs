//! The seam, kept open (issue 15): a building that is no point cloud, described exactly
//! by a tool of its own through the public traits only (`pointenv::WalkSurface`,
//! `ObstacleQuery`, `SurfaceEvidence` and `BuildingFeatures`), is routed, walked and
//! evaluated by the crates unchanged, with the tool's own route cost, IK solver and
//! criterion plugged in. The building is the tutorial's (`examples/own_environment.rs`,
//! included here so that the tutorial cannot silently stop working): a floor, three risers
//! up to a platform, one wall along the way; starts between the graph's lattice nodes.

#[path = "../examples/own_environment.rs"]
mod own_environment;

use own_environment::{evaluate, StepsBuilding, STEP_COUNT_RULE};
use scanwalk::accessibility::{rule_ids, Severity};
use scanwalk::dhm::{Body, Sex};
use scanwalk::gait::{Speed, WalkOptions, Walker};
use scanwalk::glam::{DVec2, DVec3};
use scanwalk::pointenv::WalkSurface;
use scanwalk::routegraph::{plan_route, GraphParams, PlanOptions, RouteGraph, RouteProfile};

/// The risers of the walking test (m): within every rule set.
const RISER: f64 = 0.17;

#[test]
fn a_tools_own_building_is_routed_and_walked_through_the_public_traits() {
    let env = StepsBuilding::new(RISER);
    let graph = RouteGraph::build(&env, &GraphParams::default()).expect("graph");
    // One connected building: one component (no sliver of nodes along the wall counted).
    assert_eq!(graph.components().len(), 1, "{:?}", graph.components());
    let walker = Walker::with_bundled(Body::new(1.70, Sex::Male, None).expect("body"), Speed::Free)
        .expect("walker");
    let platform_z = 3.0 * RISER;
    // Starts off the lattice all over the first square metre and a half.
    let starts =
        (0..36).map(|k| DVec2::new(0.4 + 0.23 * (k % 6) as f64, 0.45 + 0.37 * (k / 6) as f64));
    for start in starts {
        let goal = DVec3::new(9.0, 1.5, platform_z);
        let plan = plan_route(
            &env,
            &graph,
            start.extend(0.0),
            goal,
            &RouteProfile::adult(),
            &PlanOptions::default(),
        )
        .unwrap_or_else(|e| panic!("from {start}: {e}"));
        assert_eq!(plan.route.steps_up, 3, "from {start}: the three steps are the route's");
        let walk = walker
            .walk(&env, &plan.trajectory.points, &WalkOptions::default())
            .unwrap_or_else(|e| panic!("from {start}: {e}"));
        assert!(walk.reached, "from {start}: {:?}", walk.stop);
        // No step turns more than θ_turn^max, and the first ones barely turn: the goal
        // lies ahead (routegraph's geometry tests hold S^0 to that from any start).
        let max_turn_rad = WalkOptions::default().max_turn_rad;
        assert!(
            walk.max_turn_rad <= max_turn_rad + 1e-9,
            "from {start}: turn {}",
            walk.max_turn_rad
        );
        for s in walk.steps.iter().take(3) {
            assert!(
                s.turn_rad.abs() < 20f64.to_radians(),
                "from {start}: first steps turn {}",
                s.turn_rad
            );
        }
        // About the straight way's length (the steps and the start's offset across add a
        // little).
        let straight = start.distance(goal.truncate());
        assert!(
            walk.path_length_m <= straight * 1.12,
            "from {start}: {} m for {straight} m",
            walk.path_length_m
        );
        // Every heel on the tool's own surface.
        for s in &walk.steps {
            let h = s.heel_strike;
            let sup = env.support(h.truncate(), h.z, 0.05).expect("heel on the surface");
            assert!((h.z - sup.z).abs() < 0.005, "from {start}: heel {h} vs {}", sup.z);
        }
    }
}

#[test]
fn a_tools_own_building_is_evaluated_with_its_own_cost_solver_and_criterion() {
    // 0.19 m risers: ADA 2010 §504.2 allows 7 in (0.178 m), so the stair the tool
    // described is a violation; 0.17 m passes.
    for (riser, too_high) in [(0.19, true), (0.17, false)] {
        let building = StepsBuilding::new(riser);
        let run = evaluate(&building, DVec3::new(0.8, 1.5, 0.0)).expect("evaluation");
        let e = &run.outcome.evaluation;
        assert!(e.reachable, "riser {riser}: {:?} {:?}", e.reason, e.stop);
        assert!(run.cost_calls > 0, "the tool's route cost was not asked");
        assert!(run.ik_calls > 0, "the tool's IK solver was not asked");
        // The tool's criterion, with the walk's step count.
        let own: Vec<_> = e.findings_of(STEP_COUNT_RULE).collect();
        assert_eq!(own.len(), 1, "{:?}", e.findings);
        assert_eq!(own[0].measured, e.steps.expect("steps") as f64);
        // The stair, known only from the tool's BuildingFeatures, is audited.
        let risers: Vec<_> = e.findings_of(rule_ids::ada2010::RISER_HEIGHT).collect();
        if too_high {
            assert!(
                risers.iter().any(
                    |f| f.severity == Severity::Violation && (f.measured - riser).abs() < 0.003
                ),
                "riser {riser}: {:?}",
                e.findings
            );
        } else {
            assert!(
                risers.iter().all(|f| f.severity != Severity::Violation),
                "riser {riser}: {risers:?}"
            );
        }
        // An exact surface: no finding the scan could not decide.
        assert_eq!(e.cannot_tell, 0, "riser {riser}: {:?}", e.findings);
    }
}
