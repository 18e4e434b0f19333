//! End to end on a scanned stair (issue 7): the synthetic office without its long ramp
//! (`OfficeSpec::stair_only`, so the stair is the only way up), scanned, modelled, its route
//! graph built with the model's stairs, the adult route planned from `stair_bottom` to
//! `stair_top` and back, and walked: the goal is reached both ways, every heel strike on a
//! stair step lies within 1 cm of the model's support height there, and the swing toe keeps
//! a positive clearance over every nosing.
//!
//! Why 1 cm and not the 5 mm of the exact stairs (`walk_stairs.rs`): the model's tread
//! heights carry the scan's range noise and the 2 cm voxel grid (a tread's support is the
//! local mean of its points); the heel target itself is on the model's surface, and the
//! heel reaches it within d_h = 5 mm, so 1 cm is d_h plus the model's own scatter across a
//! heel's width.

use dhm::{Body, Sex};
use gait::{Speed, Walk, WalkOptions, Walker};
use glam::DVec3;
use pointenv::synth::{OfficeSpec, ScanOptions, SyntheticBuilding};
use pointenv::{EnvironmentBuilder, EnvironmentModel, WalkSurface};
use routegraph::{plan_route, GraphParams, PlanOptions, RouteGraph, RouteProfile};

/// Points scanned: enough for every tread of the stair to be a walk-surface region of its
/// own (fewer leave the narrow treads sparse); seed fixed for a repeatable scan.
const POINTS: usize = 1_500_000;
const SEED: u64 = 7;
/// Heel height against the model's support on a stair step, m (see the module docs).
const HEEL_TOLERANCE: f64 = 0.01;

fn check(walker: &Walker, model: &EnvironmentModel, walk: &Walk, what: &str) {
    assert!(walk.reached, "{what}: stopped {:?} after {} steps", walk.stop, walk.steps.len());
    let stair_steps = walk.steps.iter().filter(|s| s.stair.is_some()).count();
    assert!(stair_steps >= 8, "{what}: only {stair_steps} stair steps (by the stair?)");
    let mut world = dhm::WorldTransforms::default();
    for (k, s) in walk.steps.iter().enumerate().filter(|(_, s)| s.stair.is_some()) {
        let h = s.heel_strike;
        // a heel overhanging the nosing behind (going up a going shorter than the foot and
        // its margins, `gait::stairs::toe_clear_of`) stands at the tread under the midfoot
        walker.body().skeleton().forward_kinematics(&walk.motion.poses[100 * (k + 1)], &mut world);
        let mid = 0.5 * (h + world.toe_tip(s.side));
        let sup =
            model.support(h.truncate(), h.z, 0.05).or(model.support(mid.truncate(), h.z, 0.05));
        let sup = sup.unwrap_or_else(|| panic!("{what} step {k}: heel {h} off the surface"));
        assert!((h.z - sup.z).abs() < HEEL_TOLERANCE, "{what} step {k}: heel {h} vs {}", sup.z);
    }
    let c = walk.min_toe_clearance_stair().expect("stair steps");
    assert!(c > 0.0, "{what}: toe clearance over the nosings {c:.3} m");
}

#[test]
fn walks_up_and_down_a_scanned_stair() {
    let building = SyntheticBuilding::office(OfficeSpec::stair_only()).expect("office");
    let opts = ScanOptions { target_points: POINTS, seed: SEED, ..ScanOptions::default() };
    let cloud = building.scan(&opts).expect("scan");
    let model = EnvironmentBuilder::default().build(&cloud).expect("model");
    let params = GraphParams::for_environment(model.params());
    let graph = RouteGraph::build(&model, &params).expect("graph");
    let place = |n: &str| DVec3::from_array(building.truth().places[n]);
    let (bottom, top) = (place("stair_bottom"), place("stair_top"));
    let walker =
        Walker::with_bundled(Body::new(1.70, Sex::Male, None).unwrap(), Speed::Free).unwrap();
    for (what, a, b) in [("up", bottom, top), ("down", top, bottom)] {
        let plan =
            plan_route(&model, &graph, a, b, &RouteProfile::adult(), &PlanOptions::default())
                .unwrap_or_else(|e| panic!("{what}: no route: {e}"));
        let walk = walker.walk(&model, &plan.trajectory.points, &WalkOptions::default()).unwrap();
        check(&walker, &model, &walk, what);
    }
}
