//! Shared helpers of the property tests.
#![allow(dead_code)]

use dhm::{Body, Dof, IkSolver, LegDofs, Pose, Sex, Side, Skeleton, WorldTransforms};
use glam::DVec3;
use proptest::prelude::*;

/// A body of random stature and sex.
pub fn body() -> impl Strategy<Value = Body> {
    (1.40f64..2.0, prop::bool::ANY).prop_map(|(h, male)| {
        Body::new(h, if male { Sex::Male } else { Sex::Female }, None).expect("valid stature")
    })
}

pub fn side() -> impl Strategy<Value = Side> {
    prop::bool::ANY.prop_map(|l| if l { Side::Left } else { Side::Right })
}

pub fn heel(s: &Skeleton, p: &Pose, side: Side) -> DVec3 {
    let mut w = WorldTransforms::default();
    s.forward_kinematics(p, &mut w);
    w.heel(side)
}

/// The six CCD chain DOFs of a leg.
pub fn chain(side: Side) -> [Dof; 6] {
    LegDofs::of(side).chain()
}

/// Maps `u ∈ [0, 1]` into the limits of `dof`, optionally narrowed to `range` (degrees).
pub fn angle_in(s: &Skeleton, dof: Dof, u: f64, range: Option<(f64, f64)>) -> f64 {
    let l = s.limits(dof);
    let (lo, hi) = match range {
        Some((a, b)) => (a.to_radians().max(l.min_rad), b.to_radians().min(l.max_rad)),
        None => (l.min_rad, l.max_rad),
    };
    lo + u * (hi - lo)
}

/// Every bone keeps its length and the foot points their offsets.
pub fn assert_lengths_kept(s: &Skeleton, p: &Pose) {
    let mut w = WorldTransforms::default();
    s.forward_kinematics(p, &mut w);
    for j in dhm::Joint::ALL {
        if let Some(parent) = j.parent() {
            let d = (w.position(j) - w.position(parent)).length();
            assert!(
                (d - s.bone_length(j)).abs() < 1e-9,
                "{}: {d} vs {}",
                j.name(),
                s.bone_length(j)
            );
        }
    }
    for side in [Side::Left, Side::Right] {
        let d = (w.heel(side) - w.ankle(side)).length();
        assert!((d - s.heel_offset(side).length()).abs() < 1e-9);
        let d = (w.toe_tip(side) - w.toe_joint(side)).length();
        assert!((d - s.toe_tip_offset(side).length()).abs() < 1e-9);
    }
}

pub fn assert_finite_within_limits(s: &Skeleton, p: &Pose) {
    assert!(p.validate().is_ok(), "non-finite pose {p:?}");
    if let Some(d) = s.first_limit_violation(p) {
        panic!("{} = {} outside {:?}", d.name(), p.angle(d), s.limits(d));
    }
}

/// Heel error of `solver` for `target` from `start`.
pub fn solve_heel(
    solver: &dyn IkSolver,
    s: &Skeleton,
    start: &Pose,
    side: Side,
    target: DVec3,
) -> dhm::IkSolution {
    solver.solve(s, start, &dhm::IkGoal::heel(side, target)).expect("valid input")
}
