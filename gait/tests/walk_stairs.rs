//! Stairs on the exact analytic surface of `gait::testing`: up and down a grid of risers
//! (0.10–0.22 m) and goings (0.22–0.35 m), every heel on a tread within 5 mm of its support
//! height and clear of the nosing; a riser above the profile's limit stops the walk naming
//! it; the step-to pattern puts both feet on each tread.

use dhm::{Body, Sex};
use gait::testing::ProfileSurface;
use gait::{Speed, StairPattern, StopReason, Walk, WalkOptions, Walker};
use glam::DVec3;
use pointenv::WalkSurface;
use std::sync::OnceLock;

fn walker() -> &'static Walker {
    static W: OnceLock<Walker> = OnceLock::new();
    W.get_or_init(|| {
        Walker::with_bundled(Body::new(1.65, Sex::Female, None).unwrap(), Speed::Free).unwrap()
    })
}

/// 0.22 m risers are above the default 0.2 m step height: this profile allows 0.23 m.
fn options() -> WalkOptions {
    WalkOptions { max_step_height_m: 0.23, ..WalkOptions::default() }
}

fn up_and_down(stair: &ProfileSurface) -> ([DVec3; 2], [DVec3; 2]) {
    let (x, z) = stair.top();
    let (bottom, top) = (DVec3::new(-1.5, 0.0, 0.0), DVec3::new(x + 1.5, 0.0, z));
    ([bottom, top], [top, bottom])
}

/// Every heel strike lies on a tread (the surface has the same height 5 mm either side of
/// it along the stair) within 5 mm of its support height, and the toe tip is not inside the
/// riser ahead. Going up a going shorter than the foot the heel may overhang the nosing
/// behind (`gait::stairs::toe_clear_of`): its support is then the tread under the midfoot.
fn heels_on_treads(s: &ProfileSurface, walk: &Walk, what: &str) {
    heels_on_treads_of(walker(), s, walk, what);
}

fn heels_on_treads_of(walker: &Walker, s: &ProfileSurface, walk: &Walk, what: &str) {
    for (k, st) in walk.steps.iter().enumerate() {
        let h = st.heel_strike;
        let toe = walk.motion.poses[100 * (k + 1)];
        let mut w = dhm::WorldTransforms::default();
        let body_sk = walker.body().skeleton();
        body_sk.forward_kinematics(&toe, &mut w);
        let tip = w.toe_tip(st.side);
        let mid = 0.5 * (h + tip);
        let overhang = s.height(h.x).unwrap() < h.z - 0.05;
        let at = if overhang { mid } else { h };
        let sup = s.support(at.truncate(), h.z, 0.1).unwrap_or_else(|| panic!("{what} {k}: off"));
        assert!((h.z - sup.z).abs() < 0.005, "{what} step {k}: heel {:.4} vs {:.4}", h.z, sup.z);
        let (a, b) = (s.height(at.x - 0.005).unwrap(), s.height(at.x + 0.005).unwrap());
        assert!((a - b).abs() < 1e-9, "{what} step {k}: heel at x {:.3} on a nosing", at.x);
        let under_toe = s.height(tip.x).unwrap();
        assert!(tip.z > under_toe - 0.005, "{what} step {k}: toe {:.3} in the riser", tip.z);
    }
}

#[test]
fn walks_up_and_down_a_grid_of_stairs() {
    for riser in [0.10, 0.16, 0.22] {
        for going in [0.22, 0.28, 0.35] {
            let stair = ProfileSurface::stair(riser, going, 6);
            let (up, down) = up_and_down(&stair);
            for (dir, path) in [("up", up), ("down", down)] {
                let what = format!("{dir} r {riser} g {going}");
                let walk = walker().walk(&stair, &path, &options()).unwrap();
                assert!(walk.reached, "{what}: {:?}", walk.stop);
                assert!(walk.steps.iter().filter(|s| s.stair.is_some()).count() >= 6, "{what}");
                heels_on_treads(&stair, &walk, &what);
            }
        }
    }
}

/// Issue 7's toe clearance: positive over every nosing (the swing toe tip and ball above the
/// surface under them from toe-off to the frame before heel strike).
#[test]
fn toe_clears_every_nosing() {
    for riser in [0.10, 0.16, 0.22] {
        for going in [0.22, 0.28, 0.35] {
            let stair = ProfileSurface::stair(riser, going, 6);
            let (up, down) = up_and_down(&stair);
            for (dir, path) in [("up", up), ("down", down)] {
                let walk = walker().walk(&stair, &path, &options()).unwrap();
                let c = walk.min_toe_clearance_stair().unwrap();
                assert!(c > 0.0, "{dir} r {riser} g {going}: toe clearance {c:.3}");
            }
        }
    }
}

#[test]
fn a_riser_above_the_limit_stops_the_walk_naming_it() {
    let stair = ProfileSurface::stair(0.25, 0.28, 4);
    let (up, down) = up_and_down(&stair);
    for (path, sign) in [(up, 1.0), (down, -1.0)] {
        let walk = walker().walk(&stair, &path, &WalkOptions::default()).unwrap();
        assert!(!walk.reached);
        match walk.stop {
            Some(StopReason::StepTooHigh { riser_m, at, limit_m, .. }) => {
                assert!((riser_m - sign * 0.25).abs() < 0.01, "{riser_m}");
                assert_eq!(limit_m, 0.2);
                let nearest =
                    stair.nosings().iter().map(|n| (n.0 - at.x).abs()).fold(9.0, f64::min);
                assert!(nearest < 0.01, "edge at {at}");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn step_to_puts_both_feet_on_each_tread() {
    let stair = ProfileSurface::stair(0.16, 0.28, 6);
    let opts = WalkOptions { stair_pattern: StairPattern::StepTo, ..options() };
    let (up, down) = up_and_down(&stair);
    for path in [up, down] {
        let walk = walker().walk(&stair, &path, &opts).unwrap();
        assert!(walk.reached, "{:?}", walk.stop);
        heels_on_treads(&stair, &walk, "step-to");
        for k in 1..6 {
            let z = k as f64 * 0.16;
            let n = walk.footprints.iter().filter(|f| (f.position.z - z).abs() < 0.01).count();
            assert!(n >= 2, "tread {k}: {n} feet");
        }
    }
}

/// A tall man's longer foot (≈ 0.28 m) on the narrowest goings: going up, the heel overhangs
/// the nosing behind (the toe kept short of the next riser) and the next step's scan starts
/// where the foot is supported; up and down reach the goal, every heel and toe placed.
#[test]
fn long_feet_on_narrow_goings() {
    let tall =
        Walker::with_bundled(Body::new(1.85, Sex::Male, None).unwrap(), Speed::Free).unwrap();
    for riser in [0.10, 0.17, 0.22] {
        let stair = ProfileSurface::stair(riser, 0.22, 8);
        let (up, down) = up_and_down(&stair);
        for (dir, path) in [("up", up), ("down", down)] {
            let what = format!("1.85 m {dir} r {riser} g 0.22");
            let walk = tall.walk(&stair, &path, &options()).unwrap();
            assert!(walk.reached, "{what}: {:?}", walk.stop);
            heels_on_treads_of(&tall, &stair, &walk, &what);
            let c = walk.min_toe_clearance_stair().unwrap();
            assert!(c > 0.0, "{what}: toe clearance {c:.3}");
        }
    }
}
