//! Property tests of the IK solvers (the invariants asked for by name).

mod common;

use common::*;
use dhm::{
    Anchor, CcdIk, Dof, FootPoint, IkGoal, IkSolver, Joint, LegDofs, Pose, Side, TwoLinkLegIk,
    WorldTransforms, HIP_SYMMETRY_COUPLING,
};
use glam::DVec3;
use proptest::prelude::*;

fn configs() -> [CcdIk; 3] {
    [CcdIk::default(), CcdIk { hip_symmetry: true, ..CcdIk::default() }, CcdIk::method()]
}

/// A reachable target for `cfg`: the chain's angles (and, with symmetry, the coupled other
/// hip) set from `u` within the limits — within the gait-relevant range for the anchored
/// method setting — then forward kinematics. None if the coupled hip would leave its limits.
fn reachable(
    s: &dhm::Skeleton,
    start: &Pose,
    side: Side,
    cfg: &CcdIk,
    u: &[f64; 6],
) -> Option<(Pose, DVec3)> {
    let anchored = cfg.hip_symmetry && matches!(cfg.anchor, Anchor::OppositeFoot(_));
    let ranges: [Option<(f64, f64)>; 6] = if anchored {
        [
            Some((-30.0, 60.0)),
            Some((-20.0, 20.0)),
            Some((-20.0, 20.0)),
            Some((0.0, 90.0)),
            None,
            None,
        ]
    } else {
        [None; 6]
    };
    let mut p = *start;
    let dofs = chain(side);
    for k in 0..6 {
        p.set_angle(dofs[k], angle_in(s, dofs[k], u[k], ranges[k]));
    }
    if cfg.hip_symmetry {
        let o = LegDofs::of(side.opposite());
        for (k, od) in [o.hip_flexion, o.hip_abduction, o.hip_rotation].into_iter().enumerate() {
            let v = start.angle(od)
                + HIP_SYMMETRY_COUPLING[k] * (p.angle(dofs[k]) - start.angle(dofs[k]));
            if !s.limits(od).contains(v) {
                return None;
            }
            p.set_angle(od, v);
        }
        if let Anchor::OppositeFoot(fp) = cfg.anchor {
            let mut w = WorldTransforms::default();
            s.forward_kinematics(start, &mut w);
            s.place_foot(&mut p, side.opposite(), fp, w.foot_point(side.opposite(), fp));
        }
    }
    Some((p, heel(s, &p, side)))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, max_global_rejects: 4096, ..ProptestConfig::default() })]

    /// Any reachable heel target: CCD converges, and FK of the returned pose puts the heel
    /// within the tolerance of the target. Starts from the heel-strike keyframe, a different
    /// pose from the one that made the target.
    #[test]
    fn ccd_converges_on_reachable_targets(
        body in body(), side in side(), cfg in 0usize..3, u in prop::array::uniform6(0.0f64..1.0)
    ) {
        let s = body.skeleton();
        let cfg = configs()[cfg];
        let start = Pose::gait_heel_strike(s, side);
        let Some((_, target)) = reachable(s, &start, side, &cfg, &u) else {
            return Err(TestCaseError::reject("coupled hip out of limits"));
        };
        let sol = solve_heel(&cfg, s, &start, side, target);
        prop_assert!(sol.outcome.converged, "{:?}", sol.outcome);
        let e = (heel(s, &sol.pose, side) - target).length();
        prop_assert!(e < cfg.tolerance_m && (e - sol.outcome.error_m).abs() < 1e-12);
        assert_finite_within_limits(s, &sol.pose);
        assert_lengths_kept(s, &sol.pose);
    }

    /// Any target, reachable or not: no NaN, every joint within its limits, the error never
    /// larger than the start's, bones keep their lengths.
    #[test]
    fn ccd_any_target_is_safe(
        body in body(), side in side(), cfg in 0usize..3,
        t in prop::array::uniform3(-3.0f64..3.0), keyframe in prop::bool::ANY
    ) {
        let s = body.skeleton();
        let cfg = configs()[cfg];
        let start = if keyframe { Pose::gait_heel_strike(s, side) } else { s.rest_pose() };
        let target = DVec3::from_array(t);
        let e0 = (heel(s, &start, side) - target).length();
        let sol = solve_heel(&cfg, s, &start, side, target);
        assert_finite_within_limits(s, &sol.pose);
        assert_lengths_kept(s, &sol.pose);
        prop_assert!(sol.outcome.error_m <= e0 + 1e-12, "{} > {}", sol.outcome.error_m, e0);
        prop_assert!(sol.outcome.error_m.is_finite());
    }

    /// The closest reach: for targets of any kind, the pelvis-fixed CCD result is no worse
    /// (by more than 1 mm) than the best of 400 random chain configurations within the
    /// limits, and no single chain DOF moved by ±0.5° (within limits) improves it by more
    /// than 0.1 mm: a local optimum at least as good as a sampled search.
    #[test]
    fn ccd_unreachable_gives_closest_reach(
        body in body(), side in side(), t in prop::array::uniform3(-2.5f64..2.5), seed in any::<u64>()
    ) {
        let s = body.skeleton();
        let cfg = CcdIk::default();
        let start = s.rest_pose();
        let target = DVec3::from_array(t);
        let sol = solve_heel(&cfg, s, &start, side, target);
        let dofs = chain(side);
        let mut state = seed | 1;
        let mut next = || { state ^= state << 13; state ^= state >> 7; state ^= state << 17; (state >> 11) as f64 / (1u64 << 53) as f64 };
        let mut sampled = f64::INFINITY;
        for _ in 0..400 {
            let mut p = start;
            for d in dofs { p.set_angle(d, angle_in(s, d, next(), None)); }
            sampled = sampled.min((heel(s, &p, side) - target).length());
        }
        prop_assert!(sol.outcome.error_m <= sampled + 1e-3, "ccd {} sampled {}", sol.outcome.error_m, sampled);
        if !sol.outcome.converged {
            for d in dofs {
                for step in [-0.5f64, 0.5] {
                    let mut p = sol.pose;
                    p.set_angle(d, s.limits(d).clamp(p.angle(d) + step.to_radians()));
                    let e = (heel(s, &p, side) - target).length();
                    prop_assert!(e > sol.outcome.error_m - 1e-4, "{} {step}: {e} < {}", d.name(), sol.outcome.error_m);
                }
            }
        }
    }

    /// With the symmetry option, a symmetric start stays exactly symmetric (flexion and
    /// rotation opposite, abduction equal), and any start keeps its asymmetry.
    #[test]
    fn ccd_hip_symmetry_holds(
        body in body(), side in side(), anchored in prop::bool::ANY,
        hip in prop::array::uniform3(0.0f64..1.0), t in prop::array::uniform3(-0.3f64..0.3),
        symmetric_start in prop::bool::ANY
    ) {
        let s = body.skeleton();
        let cfg = CcdIk {
            hip_symmetry: true,
            anchor: if anchored { Anchor::OppositeFoot(FootPoint::ToeTip) } else { Anchor::Pelvis },
            ..CcdIk::default()
        };
        let mut start = Pose::gait_heel_strike(s, side);
        let c = LegDofs::of(side);
        let o = LegDofs::of(side.opposite());
        let pairs = [(c.hip_flexion, o.hip_flexion), (c.hip_abduction, o.hip_abduction), (c.hip_rotation, o.hip_rotation)];
        if symmetric_start {
            // flexion within ±30° so that both hips can be mirror images within limits
            let ranges = [(-30.0, 30.0), (-30.0, 45.0), (-45.0, 45.0)];
            for (k, (cd, od)) in pairs.iter().enumerate() {
                let v = angle_in(s, *cd, hip[k], Some(ranges[k]));
                start.set_angle(*cd, v);
                start.set_angle(*od, HIP_SYMMETRY_COUPLING[k] * v);
            }
        }
        let target = heel(s, &start, side) + DVec3::from_array(t);
        let sol = solve_heel(&cfg, s, &start, side, target);
        for (k, (cd, od)) in pairs.iter().enumerate() {
            let f = HIP_SYMMETRY_COUPLING[k];
            // invariant: other − f·chain is unchanged by the solve
            let before = start.angle(*od) - f * start.angle(*cd);
            let after = sol.pose.angle(*od) - f * sol.pose.angle(*cd);
            prop_assert!((before - after).abs() < 1e-9, "{}: {before} -> {after}", cd.name());
            if symmetric_start {
                prop_assert!((sol.pose.angle(*od) - f * sol.pose.angle(*cd)).abs() < 1e-9);
            }
        }
        assert_finite_within_limits(s, &sol.pose);
        if anchored {
            // the stance toe stayed where it was
            let mut w0 = WorldTransforms::default();
            let mut w1 = WorldTransforms::default();
            s.forward_kinematics(&start, &mut w0);
            s.forward_kinematics(&sol.pose, &mut w1);
            let other = side.opposite();
            prop_assert!((w0.toe_tip(other) - w1.toe_tip(other)).length() < 1e-9);
        }
    }

    /// A target already reached changes nothing, for both solvers.
    #[test]
    fn reached_target_changes_nothing(
        body in body(), side in side(), cfg in 0usize..3, keyframe in prop::bool::ANY,
        dir in prop::array::uniform3(-1.0f64..1.0), frac in 0.0f64..0.9
    ) {
        let s = body.skeleton();
        let start = if keyframe { Pose::gait_heel_strike(s, side) } else { s.rest_pose() };
        let ccd = configs()[cfg];
        let two = TwoLinkLegIk::default();
        for (solver, tol) in [(&ccd as &dyn IkSolver, ccd.tolerance_m), (&two, two.tolerance_m)] {
            let d = DVec3::from_array(dir).normalize_or_zero() * tol * frac;
            let target = heel(s, &start, side) + d;
            let sol = solve_heel(solver, s, &start, side, target);
            prop_assert_eq!(sol.pose, start);
            prop_assert_eq!(sol.outcome.iterations, 0);
            prop_assert!(sol.outcome.converged);
        }
    }

    /// Two-link round trip: FK(IK(p)) = p for reachable ankle positions p, and the knee
    /// always bends forward.
    #[test]
    fn two_link_round_trip(
        body in body(), side in side(), u in prop::array::uniform4(0.0f64..1.0)
    ) {
        let s = body.skeleton();
        let (target_p, mut pose) = two_link_round_trip_setup(s, side, &u);
        let out = TwoLinkLegIk::default().solve_ankle_in_pelvis(s, &mut pose, side, target_p);
        prop_assert!(out.reachable, "{out:?}");
        prop_assert!(out.error_m < 1e-9, "{out:?}");
        let mut w = WorldTransforms::default();
        s.forward_kinematics(&pose, &mut w);
        let got = pose.root_frame().inverse().transform_point3(w.ankle(side));
        prop_assert!((got - target_p).length() < 1e-9);
        assert_finite_within_limits(s, &pose);
        knee_bends_forward(s, &pose, side)?;
    }

    /// Any ankle target: the knee bends forward, nothing is NaN or out of limits; a target
    /// out of reach gives the stretched leg pointing at it.
    #[test]
    fn two_link_any_target(
        body in body(), side in side(), t in prop::array::uniform3(-2.0f64..2.0)
    ) {
        let s = body.skeleton();
        let mut pose = s.rest_pose();
        let target = DVec3::from_array(t);
        let out = TwoLinkLegIk::default().solve_ankle_in_pelvis(s, &mut pose, side, target);
        prop_assert!(out.error_m.is_finite());
        assert_finite_within_limits(s, &pose);
        knee_bends_forward(s, &pose, side)?;
        let hip = s.offset(Joint::hip(side));
        let reach = s.thigh_length(side) + s.shank_length(side);
        let d = (target - hip).length();
        if d > reach + 1e-6 {
            prop_assert!(!out.reachable);
            prop_assert_eq!(pose.angle(LegDofs::of(side).knee_flexion), 0.0);
            let mut w = WorldTransforms::default();
            s.forward_kinematics(&pose, &mut w);
            let ankle = pose.root_frame().inverse().transform_point3(w.ankle(side));
            // pointing at the target unless a hip limit intervened
            let l = LegDofs::of(side);
            let free = [l.hip_flexion, l.hip_abduction].iter().all(|dof| {
                let lim = s.limits(*dof);
                let a = pose.angle(*dof);
                a > lim.min_rad + 1e-12 && a < lim.max_rad - 1e-12
            });
            if free {
                prop_assert!((out.error_m - (d - reach)).abs() < 1e-9, "{} vs {}", out.error_m, d - reach);
                prop_assert!((ankle - hip).normalize().dot((target - hip).normalize()) > 1.0 - 1e-12);
            }
        }
    }

    /// The two-link solver behind the trait reaches heel targets reachable with the start's
    /// ankle angles and hip rotation.
    #[test]
    fn two_link_heel_targets(body in body(), side in side(), u in prop::array::uniform3(0.0f64..1.0)) {
        let s = body.skeleton();
        let l = LegDofs::of(side);
        let start = Pose::gait_heel_strike(s, side);
        let mut truth = start;
        let ranges = [Some((-20.0, 60.0)), Some((-15.0, 25.0)), Some((0.0, 90.0))];
        for (k, d) in [l.hip_flexion, l.hip_abduction, l.knee_flexion].into_iter().enumerate() {
            truth.set_angle(d, angle_in(s, d, u[k], ranges[k]));
        }
        let target = heel(s, &truth, side);
        let solver = TwoLinkLegIk::default();
        let sol = solver.solve(s, &start, &IkGoal::heel(side, target)).expect("valid");
        prop_assert!(sol.outcome.converged, "{:?}", sol.outcome);
        prop_assert!((heel(s, &sol.pose, side) - target).length() < solver.tolerance_m);
    }
}

/// Knee flexion ≥ 0 and the knee lies in front of the hip–ankle line (in the direction the
/// thigh faces), i.e. the shank swings backwards.
fn knee_bends_forward(s: &dhm::Skeleton, pose: &Pose, side: Side) -> Result<(), TestCaseError> {
    let k = pose.angle(LegDofs::of(side).knee_flexion);
    prop_assert!(k >= 0.0);
    let mut w = WorldTransforms::default();
    s.forward_kinematics(pose, &mut w);
    let hip = w.position(Joint::hip(side));
    let knee = w.position(Joint::knee(side));
    let ankle = w.ankle(side);
    let line = (ankle - hip).normalize();
    let off = (knee - hip) - line * (knee - hip).dot(line);
    let forward = w.joint(Joint::hip(side)).matrix3.x_axis;
    prop_assert!(off.dot(forward) >= -1e-9, "knee bends backwards: {off} · {forward}");
    Ok(())
}

#[test]
fn ccd_rejects_bad_input() {
    let body = dhm::Body::new(1.7, dhm::Sex::Male, None).unwrap();
    let s = body.skeleton();
    let start = s.rest_pose();
    let nan = DVec3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        CcdIk::default().solve(s, &start, &IkGoal::heel(Side::Left, nan)),
        Err(dhm::Error::NonFiniteTarget { .. })
    ));
    let mut bad = start;
    bad.set_angle(Dof::LeftKneeFlexion, f64::NAN);
    match CcdIk::default().solve(s, &bad, &IkGoal::heel(Side::Left, DVec3::ZERO)) {
        Err(dhm::Error::NonFinitePose { field }) => assert_eq!(field, "knee_l_flexion"),
        other => panic!("{other:?}"),
    }
    let zero_tol = CcdIk { tolerance_m: 0.0, ..CcdIk::default() };
    assert!(matches!(
        zero_tol.solve(s, &start, &IkGoal::heel(Side::Left, DVec3::ZERO)),
        Err(dhm::Error::InvalidParameter { field: "tolerance", .. })
    ));
    let mut pose = start;
    let out = TwoLinkLegIk::default().solve_ankle_in_pelvis(s, &mut pose, Side::Left, nan);
    assert!(!out.reachable && pose == start);
}

/// The two-link round trips' target and start: the leg's hip flexion, abduction, rotation
/// and knee set at fractions `u` of their ranges, the ankle that puts in the pelvis frame,
/// and a start elsewhere keeping the hip rotation (which the solver does not choose).
fn two_link_round_trip_setup(s: &dhm::Skeleton, side: Side, u: &[f64; 4]) -> (DVec3, Pose) {
    let l = LegDofs::of(side);
    let mut truth = s.rest_pose();
    let dofs = [l.hip_flexion, l.hip_abduction, l.hip_rotation, l.knee_flexion];
    for (k, d) in dofs.into_iter().enumerate() {
        truth.set_angle(d, angle_in(s, d, u[k], None));
    }
    let mut w = WorldTransforms::default();
    s.forward_kinematics(&truth, &mut w);
    let target_p = truth.root_frame().inverse().transform_point3(w.ankle(side));
    let mut start = Pose::gait_heel_strike(s, side.opposite());
    start.set_angle(l.hip_rotation, truth.angle(l.hip_rotation));
    (target_p, start)
}

/// The two-link round trip with the hip angles on their limits (either end, or mid-range)
/// and the knee anywhere: an angle that lies on a limit comes out of the closed form a few
/// ulps beyond it, and the clamp must not make the target count as out of reach. Covers the
/// case `two_link_round_trip` shrank to (1.4 m, female, right leg, u = [0, 0, 0, 0.868]) and
/// one met on the way (u = [0, 0.962, 0.960, 0.868]: two close abduction roots, the smaller
/// turn needing a flexion 1.6° beyond its limit, which missed the ankle by 6 mm).
#[test]
fn two_link_round_trip_on_the_limits() {
    let mut cases = vec![[0.0, 0.9623082351986569, 0.9595204472908674, 0.8680099723089496]];
    let ends = [0.0, 0.5, 1.0];
    for f in ends {
        for a in ends {
            for r in ends {
                for k in [0.0, 0.25, 0.8680099723089496, 1.0] {
                    cases.push([f, a, r, k]);
                }
            }
        }
    }
    for (stature, sex) in [(1.4, dhm::Sex::Female), (1.85, dhm::Sex::Male)] {
        let body = dhm::Body::new(stature, sex, None).unwrap();
        let s = body.skeleton();
        for side in [Side::Right, Side::Left] {
            for u in &cases {
                let (target_p, mut pose) = two_link_round_trip_setup(s, side, u);
                let ik = TwoLinkLegIk::default();
                let out = ik.solve_ankle_in_pelvis(s, &mut pose, side, target_p);
                // A straight knee is known from the hip–ankle distance only to √(2 ε) ≈
                // 1.5e-8 rad (acos near 1, ε = 2⁻⁵³); the ankle then moves by up to
                // 0.45 m × 3e-8 ≈ 1.4e-8 m, which a hip on its limit cannot take back.
                let bound = if u[3] == 0.0 { 5e-8 } else { 1e-9 };
                assert!(out.reachable && out.error_m < bound, "{stature} {side:?} {u:?}: {out:?}");
                assert_finite_within_limits(s, &pose);
            }
        }
    }
}
