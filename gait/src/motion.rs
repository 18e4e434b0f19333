//! SPEC B5: the step's n_φ = 100 frames (φ = 0.01, 0.02, …, 1).
//!
//! Each frame starts from B4's simulated stance leg and pelvis (the stance hip's rotation
//! advanced by θ_turn / n_φ a frame, the stance foot rolling over heel and toes, the pelvis
//! rising and falling on it); the trunk, arms and the swing leg's hip rotation and foot follow
//! the keyframes from F_s to F_t; the swing hip's flexion and abduction and the swing knee
//! come from the closed-form leg IK (the walker's leg solver) so that the swing ankle
//! reaches f_a^P(φ). Where the swing toes would then dip below the floor (early swing: the
//! ankle path is linear in φ while the foot still points down from push-off), the toes
//! extend, then the ankle dorsiflexes, just enough to keep the toe tip on the floor.

use dhm::{FootPoint, LegDofs, LegIk, Pose, Side, Skeleton, JOINT_DOF_COUNT};

use crate::body_gait::{BodyGait, FRAMES_PER_STEP};
use crate::curves::{blend_weight, StepCurves};
use crate::kinematics::{leg_points_of, stance_dofs};
use crate::spline::smoothstep;

/// The swing toes return from their push-off extension over this part of the step.
const SWING_TOE_RETURN: f64 = 0.3;
/// Fastest return of the swing toes toward neutral after toe-off, radians per frame (5°).
const TOE_RETURN_PER_FRAME: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// B5: the frames of one step.
pub(crate) fn step_frames(
    skeleton: &Skeleton,
    gait: &BodyGait,
    swing: Side,
    curves: &StepCurves,
    solver: &dyn LegIk,
) -> Vec<Pose> {
    let stance = swing.opposite();
    let sw = LegDofs::of(swing);
    let mut driven = [false; JOINT_DOF_COUNT];
    for d in stance_dofs(stance) {
        driven[d.index()] = true;
    }
    driven[LegDofs::of(stance).toe_extension.index()] = true;
    for d in [sw.hip_flexion, sw.hip_abduction, sw.knee_flexion] {
        driven[d.index()] = true;
    }
    let toe = sw.toe_extension.index();
    let toe_limits = skeleton.limits(sw.toe_extension);
    let mut previous_toe = curves.start_swing_toe;
    let mut frames = Vec::with_capacity(FRAMES_PER_STEP);
    for i in 1..=FRAMES_PER_STEP {
        let phase = i as f64 / FRAMES_PER_STEP as f64;
        let key = gait.keyframe(swing, i);
        let mut pose = curves.stance_frames[i - 1];
        let s = blend_weight(phase);
        for c in 0..JOINT_DOF_COUNT {
            if driven[c] {
                continue;
            }
            let w = if c == toe { smoothstep(0.0, SWING_TOE_RETURN, phase) } else { s };
            let v = key.angle[c] + (1.0 - w) * curves.offset_start[c] + w * curves.offset_end[c];
            let dof = dhm::Dof::ALL[c];
            pose.angles[c] = skeleton.limits(dof).clamp(v);
        }
        let ankle = curves.ankle_in_pelvis[i - 1];
        solver.solve_in_pelvis(skeleton, &mut pose, swing, FootPoint::Ankle, ankle);
        if let (Some(p1), true) = (curves.landing_pitch, i < FRAMES_PER_STEP) {
            level_foot_over_stair(skeleton, &mut pose, swing, phase, p1);
        }
        if i < FRAMES_PER_STEP {
            // (the last frame is F_t, whose heel B3 placed)
            let margin = if curves.landing_pitch.is_none() { swing_toe_margin(phase) } else { 0.0 };
            keep_toes_above(skeleton, &mut pose, swing, curves.swing_floor[i - 1] + margin);
        }
        // once off the floor the toes return to neutral at a bounded rate, not in one frame
        let t = toe_limits.clamp(pose.angles[toe].max(previous_toe - TOE_RETURN_PER_FRAME));
        pose.angles[toe] = if i == FRAMES_PER_STEP { pose.angles[toe] } else { t };
        previous_toe = pose.angles[toe];
        frames.push(pose);
    }
    frames
}

/// Over a stair the swing foot must not point its toes into the next riser: from mid-swing
/// the ankle dorsiflexes (only ever up) so that the foot's pitch is at least a floor that
/// rises from 20° toes-down at φ = 0.4 to the landing pitch of F_t by φ = 0.9 (stair
/// ascent: the foot comes in level or toes up for a forefoot or flat landing, Riener et al.
/// 2002).
fn level_foot_over_stair(skeleton: &Skeleton, pose: &mut Pose, swing: Side, phase: f64, p1: f64) {
    let w = smoothstep(0.4, 0.9, phase);
    if w <= 0.0 {
        return;
    }
    let floor = (-20f64).to_radians() * (1.0 - w) + p1 * w;
    let d = LegDofs::of(swing).ankle_dorsiflexion;
    let lim = skeleton.limits(d);
    for _ in 0..2 {
        let pitch = leg_points_of(skeleton, pose, swing).pitch();
        if pitch >= floor - 1e-6 {
            return;
        }
        // dorsiflexion raises the toes (pitch) about one for one
        pose.set_angle(d, lim.clamp(pose.angle(d) + (floor - pitch)));
    }
}

/// Minimum toe clearance in mid-swing on level ground, m: 1.29 ± 0.45 cm in young adults
/// (Winter 1992, "Foot trajectory in human gait: a precise and multifactorial motor control
/// task", Phys. Ther. 72:45–53); older adults keep about as much (Barrett, Mills & Begg
/// 2010, Gait & Posture 32:429–435, a systematic review: no consistent difference with age).
pub const MIN_TOE_CLEARANCE_M: f64 = 0.0129;

/// How high above the floor a level step keeps the swing toe tip at `phase`, m: nothing at
/// toe-off (φ = 0.24: 62 % of the gait cycle, Perry & Burnfield 2010), the minimum toe
/// clearance through mid-swing, nothing again as the foot comes down to its heel strike.
/// The keyframes' mean angles on a body of other proportions would otherwise drag the toes
/// over the floor in mid-swing, which people do not.
fn swing_toe_margin(phase: f64) -> f64 {
    MIN_TOE_CLEARANCE_M * smoothstep(0.24, 0.45, phase) * (1.0 - smoothstep(0.8, 0.95, phase))
}

/// Raises the swing toe tip to the floor at `floor` if it is below: first the toes extend,
/// at most until they lie flat, then the ankle dorsiflexes (the toes kept flat), each just
/// enough (bisection), so the correction grows continuously with the penetration.
fn keep_toes_above(skeleton: &Skeleton, pose: &mut Pose, swing: Side, floor: f64) {
    let leg = LegDofs::of(swing);
    let (toe, dorsi) = (leg.toe_extension, leg.ankle_dorsiflexion);
    let pts = leg_points_of(skeleton, pose, swing);
    if pts.toe_tip.z >= floor {
        return;
    }
    let toe_lim = skeleton.limits(toe);
    let t0 = pose.angle(toe);
    let flat = |pose: &Pose| {
        let p = leg_points_of(skeleton, pose, swing).pitch();
        toe_lim.clamp((-p).max(t0))
    };
    let tip = |pose: &Pose| leg_points_of(skeleton, pose, swing).toe_tip.z;
    // toes: between their angle and flat
    let t1 = flat(pose);
    pose.set_angle(toe, t1);
    let at_flat = tip(pose);
    if at_flat >= floor {
        let t = least_lift((t0, pts.toe_tip.z), (t1, at_flat), floor, |t| {
            pose.set_angle(toe, t);
            tip(pose)
        });
        pose.set_angle(toe, t);
        return;
    }
    // ankle: dorsiflex with the toes kept flat
    let d0 = pose.angle(dorsi);
    let d1 = skeleton.limits(dorsi).max_rad.max(d0);
    let set = |pose: &mut Pose, d: f64| {
        pose.set_angle(dorsi, d);
        pose.set_angle(toe, t0);
        let t = flat(pose);
        pose.set_angle(toe, t);
    };
    set(pose, d1);
    let at_max = tip(pose);
    if at_max < floor {
        return;
    }
    let d = least_lift((d0, at_flat), (d1, at_max), floor, |d| {
        set(pose, d);
        tip(pose)
    });
    set(pose, d);
}

/// The least angle in `[lo.0, hi.0]` whose toe height `f` reaches `floor`, given
/// `f(lo) < floor <= f(hi)` and `f` rising: regula falsi with the Illinois weighting (the
/// toe's height is smooth in one angle, so a few evaluations reach the tolerance where
/// bisection needs a dozen). The angle returned always meets the floor.
fn least_lift(lo: (f64, f64), hi: (f64, f64), floor: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let (mut a, mut fa) = (lo.0, lo.1 - floor);
    let (mut b, mut fb) = (hi.0, hi.1 - floor);
    // (fb may be halved by the weighting; `above` is the toe's real height over the floor at b)
    let mut above = fb;
    let mut side = 0i8;
    for _ in 0..LIFT_ITERATIONS {
        if above <= LIFT_TOLERANCE_M || (b - a).abs() < 1e-9 {
            break;
        }
        let c = if fb - fa > 1e-15 { b - fb * (b - a) / (fb - fa) } else { 0.5 * (a + b) };
        let fc = f(c) - floor;
        if fc >= 0.0 {
            (b, fb, above) = (c, fc, fc);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            (a, fa) = (c, fc);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// Most evaluations of the toe-clearance correction, and the height above the floor it
/// may leave the toe tip (m): half a millimetre, below a scan's noise.
const LIFT_ITERATIONS: usize = 12;
const LIFT_TOLERANCE_M: f64 = 0.0005;
