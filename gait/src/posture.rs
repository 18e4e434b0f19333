//! SPEC B3: the whole-body target posture F_t at the swing heel's strike.
//!
//! Start from the keyframe F_{r,l}(φ = 1) turned to the new heading (the stance hip rotated
//! back so the planted stance foot keeps its yaw), the stance toe on its contact;
//! then CCD inverse kinematics on the legs, the two hips symmetric and the stance toe tip
//! planted (the pelvis moves), until the swing heel is within d_h of x_ht. If the solved
//! swing foot points its toes below its heel, its ankle is raised to level and the solve
//! repeats from there (a few times); the best toes-up posture is kept. A result within
//! [`FINISH_RADIUS`] but not d_h (CCD stalls now and then) is finished by the closed-form leg
//! IK on the swing leg alone. When the swing leg still falls short (a shorter or a higher or
//! lower step than the keyframe's: the pelvis must sink or rise), the stance knee joins in:
//! a few trial bends or stretches of it, each followed by the solve above.
//!
//! Over a riser the walker sets F_t directly instead (module [`crate::stair_posture`]: the
//! pelvis height first, both legs in closed form) and falls back to this solve only when that
//! misses d_h.

use dhm::{
    Anchor, CcdIk, FootPoint, IkGoal, IkSolver, JointLimits, LegDofs, LegIk, Pose, Side, Skeleton,
};
use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::kinematics::{
    leg_points_of, pin_foot_yaw, place_stance, stance_turn_rotation, StanceContact,
};
use crate::source::Keyframe;

/// How far B3's CCD may turn a hip's internal rotation from the start posture's, radians.
pub const ROTATION_SLACK: f64 = 3.0 * std::f64::consts::PI / 180.0;
/// How far B3's CCD may change a hip's abduction from the start posture's, radians.
pub const ABDUCTION_SLACK: f64 = 12.0 * std::f64::consts::PI / 180.0;

/// How far B3's CCD may bend or straighten the swing knee from the keyframe's, radians: a
/// heel strike needs a nearly straight knee; targets that would need more are reached with a
/// shorter step instead.
pub const KNEE_SLACK: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// A CCD result this close to the target is finished with the closed-form leg IK, m.
pub const FINISH_RADIUS: f64 = 0.02;

/// The CCD solver of B3 (the walker's default posture solver): 5 mm (d_h), symmetric hips,
/// the stance toe tip planted, hip and knee only (the swing ankle keeps the keyframe's angle,
/// so the heel, not the toes, lands).
pub fn method_solver(tolerance: f64) -> CcdIk {
    CcdIk {
        tolerance_m: tolerance,
        hip_symmetry: true,
        anchor: Anchor::OppositeFoot(FootPoint::ToeTip),
        include_ankle: false,
        ..CcdIk::default()
    }
}

/// The solvers B3 uses and the tolerance d_h it solves to (the walker's, see
/// [`crate::Walker::with_posture_solver`]).
#[derive(Clone, Copy)]
pub(crate) struct PostureIk<'a> {
    /// The whole-body solve (default: [`method_solver`]).
    pub solver: &'a dyn IkSolver,
    /// The closed-form finish on the swing leg alone (default: `TwoLinkLegIk`).
    pub leg: &'a dyn LegIk,
    /// d_h, m: given to `solver` and judging the result.
    pub tolerance: f64,
}

/// What B3 must know about the ground of a step beyond the heel target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PostureHints {
    /// How far the swing knee may bend or straighten from the keyframe's, radians
    /// ([`KNEE_SLACK`] on the level; more over a riser: stair ascent lands with the knee bent
    /// ≈ 50–60°, Riener et al. 2002, *Gait & Posture* 15:32–44).
    pub knee_slack: f64,
    /// Stance-knee changes to try when the swing leg alone misses, degrees.
    pub stance_knee_steps: &'static [f64],
    /// The landing foot's smallest pitch (toes up positive), radians: the ground's slope
    /// under it (0 on the level), so the toes never point into an uphill ramp.
    pub min_pitch: f64,
}

impl PostureHints {
    /// The level floor: the method's B3.
    pub const LEVEL: PostureHints = PostureHints {
        knee_slack: KNEE_SLACK,
        stance_knee_steps: &STANCE_KNEE_STEPS,
        min_pitch: 0.0,
    };
}

/// Over a riser the pelvis rises or sinks by the riser height: the stance knee takes more
/// of it (stair descent: the stance knee bends to ≈ 40–90° before the lower heel lands,
/// McFadyen & Winter 1988, *J Biomech* 21:733–744), degrees.
pub(crate) const STAIR_STANCE_KNEE_STEPS: [f64; 12] =
    [5.0, -5.0, 10.0, -10.0, 15.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0];

/// The swing knee's slack over a riser, radians (90°: the knee's whole working range in
/// stair gait).
pub(crate) const STAIR_KNEE_SLACK: f64 = 90.0 * std::f64::consts::PI / 180.0;

/// The result of B3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetPosture {
    /// F_t.
    pub pose: Pose,
    /// Distance from the swing heel of F_t to x_ht, m.
    pub error_m: f64,
    /// `error_m` < d_h.
    pub converged: bool,
    /// CCD sweeps used (all solves).
    pub iterations: u32,
}

/// The starting posture of B3: keyframe `key` turned to `heading`, the stance hip rotated
/// by this step's share of `turn`, within the joint limits, the stance foot at its planted
/// `stance_yaw` and placed on its `contact` at φ = 1.
pub(crate) fn keyframe_on_stance(
    skeleton: &Skeleton,
    key: &Keyframe,
    heading: f64,
    turn: f64,
    stance: Side,
    contact: &StanceContact,
    stance_yaw: f64,
) -> Pose {
    let mut pose = Pose::default();
    key.apply_to(&mut pose, heading);
    let rot = LegDofs::of(stance).hip_rotation;
    pose.set_angle(rot, pose.angle(rot) + stance_turn_rotation(stance, turn));
    skeleton.clamp_to_limits(&mut pose);
    pin_foot_yaw(skeleton, &mut pose, stance, stance_yaw);
    place_stance(skeleton, &mut pose, stance, 1.0, contact);
    pose
}

/// Computes F_t (see the module docs). `key` is F_swing(1), `heading` the new walking
/// direction (radians), `turn` this step's θ_turn, `contact` the stance foot's contacts,
/// `stance_yaw` the planted stance foot's yaw.
#[allow(clippy::too_many_arguments)]
pub(crate) fn target_posture(
    skeleton: &Skeleton,
    ik: &PostureIk,
    key: &Keyframe,
    heading: f64,
    turn: f64,
    swing: Side,
    contact: &StanceContact,
    stance_yaw: f64,
    target: DVec3,
    hints: &PostureHints,
) -> Result<TargetPosture> {
    let stance = swing.opposite();
    let pose = keyframe_on_stance(skeleton, key, heading, turn, stance, contact, stance_yaw);
    // CCD moves one DOF at a time to its best angle; left free, the hip rotations (about the
    // thighs' long axes) take up small corrections with large, unnatural twists, and the knee
    // folds. Keep them, and the abductions, near the keyframe's (turned) values for this
    // solve.
    let mut skeleton = skeleton.clone();
    for side in [Side::Right, Side::Left] {
        let leg = LegDofs::of(side);
        for (dof, half) in [
            (leg.hip_rotation, ROTATION_SLACK),
            (leg.hip_abduction, ABDUCTION_SLACK),
            (leg.knee_flexion, hints.knee_slack),
        ] {
            let l = skeleton.limits(dof);
            let q = pose.angle(dof);
            let narrowed = JointLimits {
                min_rad: (q - half).max(l.min_rad),
                max_rad: (q + half).min(l.max_rad),
            };
            if narrowed.is_valid() {
                skeleton.set_limits(dof, narrowed)?;
            }
        }
    }
    let skeleton = &skeleton;
    let goal = IkGoal::heel(swing, target);
    let mut iterations = 0;
    // The swing leg alone cannot lower or raise the pelvis, which rides on the stance leg:
    // when it falls short, the stance knee takes part too, a coordinate step at a time
    // (CCD over the lower limbs: the stance knee, then the symmetric hips and swing knee).
    let knee = LegDofs::of(stance).knee_flexion;
    let mut best = solve_from(skeleton, ik, &goal, pose, hints.min_pitch, &mut iterations)?;
    for &delta in hints.stance_knee_steps {
        if best.1 < ik.tolerance {
            break;
        }
        let mut start = pose;
        let k = skeleton.limits(knee).clamp(start.angle(knee) + delta.to_radians());
        if k == start.angle(knee) {
            continue;
        }
        start.set_angle(knee, k);
        place_stance(skeleton, &mut start, stance, 1.0, contact);
        let candidate = solve_from(skeleton, ik, &goal, start, hints.min_pitch, &mut iterations)?;
        if candidate.1 < best.1 {
            best = candidate;
        }
    }
    let (pose, error) = best;
    Ok(TargetPosture { pose, error_m: error, converged: error < ik.tolerance, iterations })
}

/// Stance-knee changes B3 tries, in order, when the swing leg alone misses, degrees: both
/// ways across the knee's ±[`KNEE_SLACK`] window. Stretching it beyond 10° is what a short,
/// high, sharply turned step needs once the swing knee has used its slack (70 % of the
/// stride, 14 mm shorter and 8 mm higher, 31° of turn: −10° left the heel 5.7 mm off, −15°
/// reaches it). It stays within measured gait: the keyframe's stance knee at heel strike
/// carries the bend `close_double_support` added to land the heel (≈ 27° on a 1.60 m woman,
/// slow), and −20° (7° there) is within the measured 11 ± 6° (Schwartz et al. 2008, slow,
/// at 50 % of the cycle).
const STANCE_KNEE_STEPS: [f64; 8] = [5.0, -5.0, 10.0, -10.0, 15.0, 20.0, -15.0, -20.0];

/// CCD on the swing hip and knee (hips symmetric, the stance toe planted) from `start`; if
/// the solved foot points its toes down, level them and solve again from there (alternating
/// projections), keeping the best toes-up posture. A result within [`FINISH_RADIUS`] but not
/// the tolerance (CCD stalls now and then, a sweep gaining < 0.1 %) is finished by
/// [`finish`], which bends the hips' symmetry by only what those millimetres need. Returns
/// the pose and its heel error.
fn solve_from(
    skeleton: &Skeleton,
    ik: &PostureIk,
    goal: &IkGoal,
    start: Pose,
    min_pitch: f64,
    iterations: &mut u32,
) -> Result<(Pose, f64)> {
    let swing = goal.side;
    let heel_error = |p: &Pose| (leg_points_of(skeleton, p, swing).heel - goal.target).length();
    let mut best = (start, heel_error(&start));
    let mut current = start;
    for _ in 0..6 {
        if best.1 < ik.tolerance {
            break;
        }
        let sol = ik.solver.solve_within(skeleton, &current, goal, ik.tolerance)?;
        *iterations += sol.outcome.iterations;
        let mut p = sol.pose;
        let changed = keep_toes_up(skeleton, &mut p, swing, min_pitch);
        let e = heel_error(&p);
        if e < best.1 {
            best = (p, e);
        }
        if !changed {
            break;
        }
        current = p;
    }
    if best.1 >= ik.tolerance && best.1 < FINISH_RADIUS {
        let p = finish(skeleton, ik.leg, best.0, swing, goal.target, min_pitch);
        let e = heel_error(&p);
        if e < best.1 {
            best = (p, e);
        }
    }
    Ok(best)
}

/// Solves of the closed-form finish in [`finish`]: each one's miss after the toes are
/// levelled is ≈ 0.3 of the one before (5 mm → 0.06 mm in four, the case in
/// `posture_props.proptest-regressions` at 31° of turn).
const FINISH_SOLVES: usize = 4;

/// The closed-form finish of [`solve_from`]: the swing leg alone (pelvis fixed) puts the heel
/// on `target`. That can tip the toes below `min_pitch` (1.4° in the case above; a finish
/// that stopped there was thrown away, the CCD result kept 5.1 mm off): they are then raised
/// and the leg solved again, as the foot's pitch follows the leg's angles. Ends with the
/// toes levelled as the CCD loop's are, to `keep_toes_up`'s first order (µrad short).
fn finish(
    skeleton: &Skeleton,
    leg: &dyn LegIk,
    mut pose: Pose,
    swing: Side,
    target: DVec3,
    min_pitch: f64,
) -> Pose {
    let local = pose.root_frame().inverse().transform_point3(target);
    for _ in 0..FINISH_SOLVES {
        leg.solve_in_pelvis(skeleton, &mut pose, swing, FootPoint::Heel, local);
        if !keep_toes_up(skeleton, &mut pose, swing, min_pitch) {
            break;
        }
    }
    pose
}

/// At heel strike the toes must not point below the heel (below the ground's pitch
/// `min_pitch` on a slope): raise them to it if they do. Returns whether the pose was changed.
fn keep_toes_up(skeleton: &Skeleton, pose: &mut Pose, swing: Side, min_pitch: f64) -> bool {
    let pitch = leg_points_of(skeleton, pose, swing).pitch();
    if pitch < min_pitch {
        let d = LegDofs::of(swing).ankle_dorsiflexion;
        pose.set_angle(d, skeleton.limits(d).clamp(pose.angle(d) - (pitch - min_pitch)));
        true
    } else {
        false
    }
}
