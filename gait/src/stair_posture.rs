//! B3 over a riser: the target posture F_t set directly instead of searched.
//!
//! On a stair the method's CCD (hips symmetric, the pelvis moved only through the legs'
//! angles) lands the lead foot with the pelvis crouched: the swing knee folds, the ankle
//! meets its dorsiflexion limit and the foot comes down toes first into the tread; finding a
//! better crouch took a dozen full CCD solves. Here the pelvis height is chosen first and
//! both legs are then solved in closed form (the walker's leg solver, [`dhm::LegIk`];
//! by default [`dhm::TwoLinkLegIk`]):
//!
//! 1. F_{r,l}(φ = 1) turned to the heading, the stance foot planted (its toe on the contact),
//!    the swing foot level ([`LANDING_PITCH`]: stair landings are flat-foot or forefoot, not
//!    heel first, Riener et al. 2002, *Gait & Posture* 15:32–44).
//! 2. The pelvis forward of the stance heel by the keyframe's share of the step (a little
//!    back if the lead foot cannot land level), and as high as both legs allow with the keyframe's knees (each leg's hip-to-foot
//!    distance kept, so the pelvis height follows the higher of the two supports minus what
//!    the lower leg needs), less [`PELVIS_SLACK`]: going up, the trailing stance leg sets it
//!    and the lead knee lands bent (≈ 50–60°, as measured), to straighten over the next step
//!    (the stance knee carries the body up); going down, the lead leg sets it and the stance
//!    knee bends (McFadyen & Winter 1988, *J Biomech* 21:733–744).
//! 3. The stance leg to its toe contact, then the swing heel to x_ht with the foot kept
//!    level, each by the closed-form leg IK (a few alternations, as the foot's pitch depends
//!    on the leg's angles).
//!
//! The method's symmetric-hips constraint is dropped here: stair gait is not symmetric (the
//! lead hip flexes ≈ 60° going up while the trailing hip extends).

use dhm::{FootPoint, Joint, LegDofs, LegIk, Pose, Side, Skeleton};
use glam::{DVec2, DVec3};

use crate::kinematics::{leg_points_of, place_stance, StanceContact};
use crate::posture::{keyframe_on_stance, TargetPosture};
use crate::source::Keyframe;

/// The landing foot's pitch on a tread, radians: level.
pub const LANDING_PITCH: f64 = 0.0;
/// The pelvis is set this much below the height at which one leg would have exactly the
/// keyframe's knee, m: 1 cm, so no knee locks at full extension (where the closed-form IK is
/// singular and the knee snaps) when the keyframe's is nearly straight.
pub const PELVIS_SLACK: f64 = 0.01;
/// The keyframe's step (stance heel to swing heel at φ = 1) must be at least this long for
/// its pelvis share to mean anything, m (keyframe steps are ≈ 0.6–0.7 m).
const MIN_KEY_STEP: f64 = 0.1;
/// Tries of the pelvis further back when the lead foot cannot land level, and the step
/// between them, m: up to 12 cm (about half the shortest going), in 3 cm steps.
const SHIFT_TRIES: usize = 5;
const SHIFT_STEP: f64 = 0.03;
/// A landing foot within this of level counts as level, radians (1°).
const LEVEL_TOLERANCE: f64 = 1.0 * std::f64::consts::PI / 180.0;
/// Alternations of stance-leg IK and stance placement, and of swing-leg IK and foot
/// levelling: each halves the remaining error or better; 3 bring the heel well inside d_h.
const ALTERNATIONS: usize = 3;

/// F_t over a riser (see the module docs); `None` when a leg cannot reach at any pelvis
/// height (the caller falls back to the CCD of `posture`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn stair_posture(
    skeleton: &Skeleton,
    leg: &dyn LegIk,
    key: &Keyframe,
    heading: f64,
    turn: f64,
    swing: Side,
    contact: &StanceContact,
    stance_yaw: f64,
    target: DVec3,
    tolerance: f64,
) -> Option<TargetPosture> {
    let stance = swing.opposite();
    let mut pose = keyframe_on_stance(skeleton, key, heading, turn, stance, contact, stance_yaw);
    level_foot(skeleton, &mut pose, swing, LANDING_PITCH);
    // 2a. the pelvis forward of the stance heel by the keyframe's share of the step: stair
    // steps are shorter than level ones (one going), and a pelvis left where the level step
    // puts it would stand ahead of the landing heel, the lead leg reaching back toes down
    let v = DVec2::new(heading.cos(), heading.sin());
    let fwd = |p: DVec3| (p - contact.heel).truncate().dot(v);
    let key_step = fwd(leg_points_of(skeleton, &pose, swing).heel);
    if key_step > MIN_KEY_STEP {
        let share = fwd(pose.root_position) / key_step;
        let shift = share * fwd(target) - fwd(pose.root_position);
        pose.root_position += (shift * v).extend(0.0);
    }
    // If the lead ankle cannot level the foot (it meets its dorsiflexion limit with the
    // shank leaning back: the pelvis low over a high riser folds the lead knee), the pelvis
    // goes back a little, so the lead leg reaches forward and its shank stands up; the first
    // posture that lands the foot level wins, else the one closest to level.
    let mut best: Option<(TargetPosture, f64)> = None;
    for k in 0..SHIFT_TRIES {
        let mut p = pose;
        p.root_position -= (k as f64 * SHIFT_STEP * v).extend(0.0);
        let Some(t) = legs_at(skeleton, leg, p, swing, contact, target, tolerance) else {
            continue;
        };
        let miss = (LANDING_PITCH - leg_points_of(skeleton, &t.pose, swing).pitch()).max(0.0);
        let better = best.as_ref().is_none_or(|(b, m)| {
            (t.converged && !b.converged) || (t.converged == b.converged && miss < *m)
        });
        if better {
            best = Some((t, miss));
        }
        if t.converged && miss < LEVEL_TOLERANCE {
            break;
        }
    }
    best.map(|(t, _)| t)
}

/// The pelvis height for `pose` (its horizontal position and orientation kept) and both legs
/// solved in closed form (module docs, steps 2b and 3); `None` if a leg cannot reach.
fn legs_at(
    skeleton: &Skeleton,
    ik: &dyn LegIk,
    mut pose: Pose,
    swing: Side,
    contact: &StanceContact,
    target: DVec3,
    tolerance: f64,
) -> Option<TargetPosture> {
    let stance = swing.opposite();
    // 2b. the pelvis height: the orientation is fixed, so each hip moves with the root's z
    let root = pose.root_frame();
    let feet = leg_points_of(skeleton, &pose, swing).heel;
    let stance_toe = leg_points_of(skeleton, &pose, stance).toe_tip;
    let root_z_for = |side: Side, foot_now: DVec3, foot_goal: DVec3| {
        let hip = root.transform_point3(skeleton.offset(Joint::hip(side)));
        let reach = hip.distance(foot_now);
        let horizontal = (hip - foot_goal).truncate().length();
        let up = (reach * reach - horizontal * horizontal).sqrt();
        foot_goal.z + up - (hip.z - pose.root_position.z)
    };
    let z_swing = root_z_for(swing, feet, target);
    let z_stance = root_z_for(stance, stance_toe, contact.toe);
    let z = z_swing.min(z_stance) - PELVIS_SLACK;
    if !z.is_finite() {
        return None;
    }
    pose.root_position.z = z;
    // 3. both legs in closed form
    for _ in 0..ALTERNATIONS {
        let local = pose.root_frame().inverse().transform_point3(contact.toe);
        ik.solve_in_pelvis(skeleton, &mut pose, stance, FootPoint::ToeTip, local);
        place_stance(skeleton, &mut pose, stance, 1.0, contact);
    }
    for _ in 0..ALTERNATIONS {
        let local = pose.root_frame().inverse().transform_point3(target);
        ik.solve_in_pelvis(skeleton, &mut pose, swing, FootPoint::Heel, local);
        level_foot(skeleton, &mut pose, swing, LANDING_PITCH);
    }
    let error = leg_points_of(skeleton, &pose, swing).heel.distance(target);
    Some(TargetPosture { pose, error_m: error, converged: error < tolerance, iterations: 0 })
}

/// Sets the `side` ankle's dorsiflexion (within its limits) so that the foot's pitch is
/// `pitch`, the toes flat on the foot.
fn level_foot(skeleton: &Skeleton, pose: &mut Pose, side: Side, pitch: f64) {
    let leg = LegDofs::of(side);
    let d = leg.ankle_dorsiflexion;
    let lim = skeleton.limits(d);
    for _ in 0..2 {
        let now = leg_points_of(skeleton, pose, side).pitch();
        // dorsiflexion raises the toes (pitch) about one for one
        pose.set_angle(d, lim.clamp(pose.angle(d) + (pitch - now)));
    }
    pose.set_angle(leg.toe_extension, skeleton.limits(leg.toe_extension).clamp(0.0));
}
