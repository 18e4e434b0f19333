//! Issue 15: the walker takes its IK through `dhm::IkSolver` and `dhm::LegIk`, so a tool can
//! plug in its own solvers. Counting wrappers around the defaults are called by a walk (on
//! the level and up a stair, where the leg solver sets the stair posture), and the walk is
//! the default walker's, frame for frame; solvers that never reach stop the walk.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use dhm::{
    Body, CcdIk, FootPoint, IkGoal, IkOutcome, IkSolution, IkSolver, LegIk, Pose, Sex, Side,
    Skeleton, TwoLinkLegIk,
};
use gait::posture::method_solver;
use gait::testing::GridFloor;
use gait::testing::ProfileSurface;
use gait::{StopReason, Walk, WalkOptions, Walker};
use glam::DVec3;
use pointenv::WalkSurface;

/// A solver that counts its calls and hands them to `inner`.
struct Counting<S> {
    inner: S,
    calls: Arc<AtomicUsize>,
}

impl<S> Counting<S> {
    fn new(inner: S) -> (Counting<S>, Arc<AtomicUsize>) {
        let calls = Arc::new(AtomicUsize::new(0));
        (Counting { inner, calls: calls.clone() }, calls)
    }
}

impl<S: IkSolver> IkSolver for Counting<S> {
    fn solve(&self, skeleton: &Skeleton, start: &Pose, goal: &IkGoal) -> dhm::Result<IkSolution> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.solve(skeleton, start, goal)
    }

    fn solve_within(
        &self,
        skeleton: &Skeleton,
        start: &Pose,
        goal: &IkGoal,
        tolerance: f64,
    ) -> dhm::Result<IkSolution> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.solve_within(skeleton, start, goal, tolerance)
    }
}

impl<S: LegIk> LegIk for Counting<S> {
    fn solve_in_pelvis(
        &self,
        skeleton: &Skeleton,
        pose: &mut Pose,
        side: Side,
        point: FootPoint,
        target: DVec3,
    ) -> IkOutcome {
        self.calls.fetch_add(1, Ordering::Relaxed);
        LegIk::solve_in_pelvis(&self.inner, skeleton, pose, side, point, target)
    }
}

/// Solvers that never move the pose, and say so.
struct Stuck;

impl IkSolver for Stuck {
    fn solve(&self, _: &Skeleton, start: &Pose, _: &IkGoal) -> dhm::Result<IkSolution> {
        Ok(IkSolution {
            pose: *start,
            outcome: IkOutcome { converged: false, error_m: f64::INFINITY, iterations: 1 },
        })
    }
}

impl LegIk for Stuck {
    fn solve_in_pelvis(
        &self,
        _: &Skeleton,
        _: &mut Pose,
        _: Side,
        _: FootPoint,
        _: DVec3,
    ) -> IkOutcome {
        IkOutcome { converged: false, error_m: f64::INFINITY, iterations: 1 }
    }
}

fn walker() -> Walker {
    let body = Body::new(1.70, Sex::Female, None).expect("body");
    Walker::with_bundled(body, gait::Speed::Free).expect("walker")
}

/// The walk's motion and footprints: everything but its wall-clock timings.
fn assert_same_walk(a: &Walk, b: &Walk) {
    assert_eq!(a.motion.poses, b.motion.poses);
    assert_eq!(a.footprints, b.footprints);
    assert_eq!((a.reached, a.stop), (b.reached, b.stop));
}

fn counted_walk(surface: &impl WalkSurface, path: &[DVec3]) -> (Walk, [usize; 3]) {
    let (posture, posture_calls) = Counting::new(method_solver(0.005));
    let (start, start_calls) = Counting::new(CcdIk::default());
    let (leg, leg_calls) = Counting::new(TwoLinkLegIk::default());
    let walker =
        walker().with_posture_solver(posture).with_start_solver(start).with_leg_solver(leg);
    let walk = walker.walk(surface, path, &WalkOptions::default()).expect("walk");
    let calls = [&posture_calls, &start_calls, &leg_calls].map(|c| c.load(Ordering::Relaxed));
    (walk, calls)
}

#[test]
fn plugged_solvers_walk_the_level_as_the_defaults() {
    let floor = GridFloor::open(0.0);
    let path = [DVec3::ZERO, DVec3::new(4.0, 0.0, 0.0)];
    let (walk, [posture, start, leg]) = counted_walk(&floor, &path);
    assert!(walk.reached);
    let default = walker().walk(&floor, &path, &WalkOptions::default()).expect("walk");
    assert_same_walk(&walk, &default);
    // B3 at least once a step; the start toe once; 100 frames a step and more
    let steps = walk.steps.len();
    assert!(posture >= steps, "posture solves {posture} for {steps} steps");
    assert_eq!(start, 1);
    assert!(leg >= 100 * steps, "leg solves {leg} for {steps} steps");
}

#[test]
fn plugged_solvers_climb_a_stair_as_the_defaults() {
    let stair = ProfileSurface::stair(0.17, 0.28, 5);
    let (top_x, top_z) = stair.top();
    let path = [DVec3::new(-1.5, 0.0, 0.0), DVec3::new(top_x + 1.0, 0.0, top_z)];
    let (walk, [_, _, leg]) = counted_walk(&stair, &path);
    assert!(walk.reached, "{:?}", walk.stop);
    assert!(walk.steps.iter().any(|s| s.stair.is_some()));
    let default = walker().walk(&stair, &path, &WalkOptions::default()).expect("walk");
    assert_same_walk(&walk, &default);
    // the stair posture's closed-form legs come on top of the frames
    assert!(leg > 100 * walk.steps.len());
}

/// (The posture solver alone stuck is not enough: a keyframe heel within 2 cm of its target
/// is finished by the leg solver.)
#[test]
fn solvers_that_never_reach_stop_the_walk() {
    let floor = GridFloor::open(0.0);
    let path = [DVec3::ZERO, DVec3::new(4.0, 0.0, 0.0)];
    let stuck = walker().with_posture_solver(Stuck).with_leg_solver(Stuck);
    let walk = stuck.walk(&floor, &path, &WalkOptions::default());
    let walk = walk.expect("walk");
    assert!(!walk.reached);
    assert!(matches!(walk.stop, Some(StopReason::Unreachable { step: 0, .. })), "{:?}", walk.stop);
}

#[test]
fn walkers_with_plugged_solvers_are_send_and_sync() {
    fn check<T: Send + Sync + Clone>(_: &T) {}
    check(&walker().with_posture_solver(Counting::new(CcdIk::method()).0));
}
