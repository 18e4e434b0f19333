//! Small kinematic helpers over `dhm`: one leg's forward kinematics (cheaper than the whole
//! body's), foot pitch and yaw, and the stance foot's roll over heel and toes.

use dhm::{Dof, Joint, LegDofs, Pose, Side, Skeleton};
use glam::{DAffine3, DMat3, DVec3};

use crate::spline::smoothstep;

/// World positions of one leg's points and the foot's orientation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LegPoints {
    /// Ankle joint centre.
    pub ankle: DVec3,
    /// Heel point on the sole.
    pub heel: DVec3,
    /// Toe tip on the sole.
    pub toe_tip: DVec3,
    /// Toe (metatarsophalangeal) joint centre: the ball of the foot.
    pub toe_joint: DVec3,
    /// Orientation of the ankle (foot) frame.
    pub foot: DMat3,
}

impl LegPoints {
    /// Pitch of the foot, radians: positive with the toes up.
    pub fn pitch(&self) -> f64 {
        self.foot.x_axis.z.clamp(-1.0, 1.0).asin()
    }

    /// Yaw of the foot's long axis, radians, left of +X.
    pub fn yaw(&self) -> f64 {
        self.foot.x_axis.y.atan2(self.foot.x_axis.x)
    }
}

/// Forward kinematics of the `side` leg of `pose` with the root frame `root`.
pub(crate) fn leg_points(
    skeleton: &Skeleton,
    root: &DAffine3,
    pose: &Pose,
    side: Side,
) -> LegPoints {
    let hip_r = root.matrix3 * dhm::fk::joint_rotation(Joint::hip(side), pose);
    let hip = root.transform_point3(skeleton.offset(Joint::hip(side)));
    let knee_r = hip_r * dhm::fk::joint_rotation(Joint::knee(side), pose);
    let knee = hip + hip_r * skeleton.offset(Joint::knee(side));
    let foot = knee_r * dhm::fk::joint_rotation(Joint::ankle(side), pose);
    let ankle = knee + knee_r * skeleton.offset(Joint::ankle(side));
    let heel = ankle + foot * skeleton.heel_offset(side);
    let toe_r = foot * dhm::fk::joint_rotation(Joint::toe(side), pose);
    let toe_joint = ankle + foot * skeleton.offset(Joint::toe(side));
    let toe_tip = toe_joint + toe_r * skeleton.toe_tip_offset(side);
    LegPoints { ankle, heel, toe_tip, toe_joint, foot }
}

/// As [`leg_points`] with the pose's own root frame.
pub(crate) fn leg_points_of(skeleton: &Skeleton, pose: &Pose, side: Side) -> LegPoints {
    leg_points(skeleton, &pose.root_frame(), pose, side)
}

/// Horizontal heel-to-toe-tip length of a flat foot, m.
pub(crate) fn flat_foot_length(skeleton: &Skeleton, side: Side) -> f64 {
    let d = skeleton.offset(Joint::toe(side)) + skeleton.toe_tip_offset(side)
        - skeleton.heel_offset(side);
    d.truncate().length()
}

/// Where the stance foot touches the ground during a step: the heel from the heel strike,
/// the toe tip once the heel has risen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StanceContact {
    /// World position of the stance heel (from its heel strike at φ = 0).
    pub heel: DVec3,
    /// World position of the stance toe tip while the heel is up (toward φ = 1).
    pub toe: DVec3,
    /// Added to the stance toe extension toward φ = 1 (weighted like the heel rise), so the
    /// roll ends exactly at the target posture's toes (CCD moves the stance hip, and with it
    /// the foot's pitch, after the toes were set flat).
    pub toe_bias: f64,
    /// The ground's pitch under the stance foot, radians, positive uphill along the foot: the
    /// foot lies flat on a slope at this pitch in mid-stance.
    pub slope: f64,
}

impl StanceContact {
    /// A contact at `heel` and `toe` without toe bias.
    pub fn new(heel: DVec3, toe: DVec3) -> StanceContact {
        StanceContact { heel, toe, toe_bias: 0.0, slope: 0.0 }
    }

    /// The toe bias that makes [`place_stance`] at φ = 1 keep the toes of `target`.
    pub fn with_toe_bias_for(
        self,
        skeleton: &Skeleton,
        target: &Pose,
        stance: Side,
    ) -> StanceContact {
        let pitch = leg_points_of(skeleton, target, stance).pitch();
        let toe = LegDofs::of(stance).toe_extension;
        let rule = skeleton.limits(toe).clamp((self.slope - pitch).max(0.0));
        StanceContact { toe_bias: target.angle(toe) - rule, ..self }
    }
}

/// Phases of the stance foot's roll over one step (SPEC B5, "the stance leg rotates about
/// its heel and toe"), after the phases of normal walking in Perry & Burnfield (2010, *Gait
/// Analysis*, 2nd ed.): loading response (heel rocker) ends at ≈ 10 % of the cycle (φ ≈ 0.2
/// of the step), terminal stance (heel rise) starts at ≈ 30 % (φ ≈ 0.6).
pub(crate) mod roll {
    /// The toes-up pitch of the heel rocker fades out over [0, HEEL_END].
    pub const HEEL_END: f64 = 0.2;
    /// The support point moves from heel to toe across this flat-foot window.
    pub const FLAT: (f64, f64) = (0.25, 0.55);
    /// Heel rise is allowed in from TOE_START.0, fully from TOE_START.1.
    pub const TOE_START: (f64, f64) = (0.6, 0.8);
}

/// Sets the stance foot of `pose` rolling over heel and toes at step phase `phase` and moves
/// the root so that the foot keeps its contact: the pelvis orientation and the stance hip
/// and knee angles are kept; the stance ankle's dorsiflexion is corrected so the foot is
/// flat in mid-stance (toes-up pitch allowed early, heel-up pitch late), the toes extended
/// to stay flat on the ground when the heel is up, and the root translated so the heel (early)
/// or the toe tip (late) stays at its contact, blending across the flat-foot window.
pub(crate) fn place_stance(
    skeleton: &Skeleton,
    pose: &mut Pose,
    stance: Side,
    phase: f64,
    contact: &StanceContact,
) {
    let leg = LegDofs::of(stance);
    let root = pose.root_frame();
    let mut pts = leg_points(skeleton, &root, pose, stance);
    let raw = pts.pitch();
    let early = 1.0 - smoothstep(0.0, roll::HEEL_END, phase);
    let late = smoothstep(roll::TOE_START.0, roll::TOE_START.1, phase);
    // pitches relative to the ground's (0 on the level)
    let s = contact.slope;
    let wanted = s + (raw - s).max(0.0) * early + (raw - s).min(0.0) * late;
    let dorsi = leg.ankle_dorsiflexion;
    let limits = skeleton.limits(dorsi);
    let mut pitch = raw;
    for _ in 0..2 {
        if (wanted - pitch).abs() < 1e-9 {
            break;
        }
        let a = limits.clamp(pose.angle(dorsi) + (wanted - pitch));
        pose.set_angle(dorsi, a);
        pts = leg_points(skeleton, &root, pose, stance);
        pitch = pts.pitch();
    }
    let toe = leg.toe_extension;
    let t = skeleton.limits(toe).clamp((s - pitch).max(0.0) + contact.toe_bias * late);
    if t != pose.angle(toe) {
        pose.set_angle(toe, t);
        pts = leg_points(skeleton, &root, pose, stance);
    }
    let b = smoothstep(roll::FLAT.0, roll::FLAT.1, phase);
    let by_heel = contact.heel - pts.heel;
    let by_toe = contact.toe - pts.toe_tip;
    pose.root_position += by_heel.lerp(by_toe, b);
}

/// The toe contact of a stance foot whose heel is at `heel` and whose long axis points at
/// `yaw`: the toe tip of the flat foot.
pub(crate) fn toe_contact(skeleton: &Skeleton, stance: Side, heel: DVec3, yaw: f64) -> DVec3 {
    toe_contact_on_slope(skeleton, stance, heel, yaw, 0.0)
}

/// As [`toe_contact`] with the foot lying on ground pitched by `slope` radians (positive
/// uphill along the foot).
pub(crate) fn toe_contact_on_slope(
    skeleton: &Skeleton,
    stance: Side,
    heel: DVec3,
    yaw: f64,
    slope: f64,
) -> DVec3 {
    let l = flat_foot_length(skeleton, stance);
    let (h, v) = (l * slope.cos(), l * slope.sin());
    heel + DVec3::new(h * yaw.cos(), h * yaw.sin(), v)
}

/// Turns the stance hip's internal/external rotation so that the stance foot's long axis
/// points at `yaw` (a planted foot does not spin while the pelvis turns over it). Newton
/// steps, within the rotation's limits.
pub(crate) fn pin_foot_yaw(skeleton: &Skeleton, pose: &mut Pose, stance: Side, yaw: f64) {
    let rot = LegDofs::of(stance).hip_rotation;
    let lim = skeleton.limits(rot);
    let root = pose.root_frame();
    let err = |p: &Pose| wrap_angle(leg_points(skeleton, &root, p, stance).yaw() - yaw);
    let mut e = err(pose);
    for _ in 0..3 {
        if e.abs() < 1e-7 {
            break;
        }
        let q = pose.angle(rot);
        let h = 1e-5;
        pose.set_angle(rot, q + h);
        let d = (err(pose) - e) / h;
        if !(d.abs() > 1e-3) {
            pose.set_angle(rot, q);
            break;
        }
        pose.set_angle(rot, lim.clamp(q - e / d));
        e = err(pose);
    }
}

/// An angle wrapped into (−π, π].
pub(crate) fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}

/// Rotates the stance hip to keep the stance foot's heading while the pelvis turns by
/// `turn` (radians, left positive): the change of the stance hip's internal rotation.
pub(crate) fn stance_turn_rotation(stance: Side, turn: f64) -> f64 {
    stance.lateral_sign() * turn
}

/// The stance leg's DOFs that B4 splines: hip 3, knee, ankle 2.
pub(crate) fn stance_dofs(stance: Side) -> [Dof; 6] {
    LegDofs::of(stance).chain()
}

#[cfg(test)]
mod tests {
    use super::*;
    use dhm::{Body, Sex, WorldTransforms};

    #[test]
    fn leg_points_match_full_fk() {
        let body = Body::new(1.7, Sex::Female, None).unwrap();
        let s = body.skeleton();
        let mut p = s.rest_pose();
        for (i, a) in p.angles.iter_mut().enumerate() {
            *a = 0.1 * ((i as f64) * 1.3).sin();
        }
        p.set_root_euler_zyx(0.3, 0.05, -0.04);
        let mut w = WorldTransforms::default();
        s.forward_kinematics(&p, &mut w);
        for side in [Side::Left, Side::Right] {
            let l = leg_points_of(s, &p, side);
            assert!((l.heel - w.heel(side)).length() < 1e-12);
            assert!((l.toe_tip - w.toe_tip(side)).length() < 1e-12);
            assert!((l.ankle - w.ankle(side)).length() < 1e-12);
        }
    }

    #[test]
    fn turn_rotation_keeps_the_foot_heading() {
        let body = Body::new(1.7, Sex::Male, None).unwrap();
        let s = body.skeleton();
        for stance in [Side::Left, Side::Right] {
            let mut p = s.rest_pose();
            let turn = 0.4;
            p.set_root_euler_zyx(turn, 0.0, 0.0);
            let r = LegDofs::of(stance).hip_rotation;
            p.set_angle(r, stance_turn_rotation(stance, turn));
            let yaw = leg_points_of(s, &p, stance).yaw();
            assert!(yaw.abs() < 1e-12, "{stance:?}: {yaw}");
        }
    }
}
