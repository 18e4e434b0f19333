//! Forward kinematics: joint angles to world transforms, one pass over the flat joint array,
//! into a caller-provided buffer (no allocation).

use glam::{DAffine3, DMat3, DVec3};

use crate::joint::{Axis, Joint, LegDofs, Side, JOINT_COUNT};
use crate::pose::Pose;
use crate::skeleton::{FootPoint, Skeleton};

/// `m · R(axis, angle)`, computed column-wise (cheaper than building the elementary
/// rotation and multiplying).
#[inline]
pub(crate) fn rotate_by(m: DMat3, axis: Axis, angle: f64) -> DMat3 {
    let (s, c) = angle.sin_cos();
    let (m0, m1, m2) = (m.x_axis, m.y_axis, m.z_axis);
    match axis {
        Axis::X => DMat3::from_cols(m0, m1 * c + m2 * s, m2 * c - m1 * s),
        Axis::Y => DMat3::from_cols(m0 * c - m2 * s, m1, m0 * s + m2 * c),
        Axis::Z => DMat3::from_cols(m0 * c + m1 * s, m1 * c - m0 * s, m2),
    }
}

/// The local rotation of `joint` for the angles of `pose` (product of its DOF rotations in
/// the joint's order).
///
/// ```
/// use dhm::{fk::joint_rotation, Dof, Joint, Pose};
/// let p = Pose::default().with_degrees(Dof::LeftKneeFlexion, 90.0);
/// let r = joint_rotation(Joint::LeftKnee, &p);
/// // knee flexion swings the shank (pointing −Z) backwards (−X)
/// assert!((r * glam::DVec3::NEG_Z - glam::DVec3::NEG_X).length() < 1e-12);
/// ```
pub fn joint_rotation(joint: Joint, pose: &Pose) -> DMat3 {
    rotate_joint(DMat3::IDENTITY, joint, pose)
}

/// `m · R(joint)` for the angles of `pose`.
#[inline]
pub(crate) fn rotate_joint(mut m: DMat3, joint: Joint, pose: &Pose) -> DMat3 {
    for d in joint.dofs() {
        m = rotate_by(m, d.axis(), d.sign() * pose.angles[d.index()]);
    }
    m
}

/// World transforms of every joint (frame origin = joint centre), plus the foot, hand and
/// head landmarks, as computed by [`Skeleton::forward_kinematics`]. A plain value of fixed
/// size: keep one and reuse it.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldTransforms {
    joints: [DAffine3; JOINT_COUNT],
    heel: [DVec3; 2],
    toe_tip: [DVec3; 2],
    hand_tip: [DVec3; 2],
    head_top: DVec3,
}

impl Default for WorldTransforms {
    fn default() -> WorldTransforms {
        WorldTransforms {
            joints: [DAffine3::IDENTITY; JOINT_COUNT],
            heel: [DVec3::ZERO; 2],
            toe_tip: [DVec3::ZERO; 2],
            hand_tip: [DVec3::ZERO; 2],
            head_top: DVec3::ZERO,
        }
    }
}

impl WorldTransforms {
    /// World transform of a joint frame (rotation + joint-centre position), m.
    pub fn joint(&self, joint: Joint) -> &DAffine3 {
        &self.joints[joint.index()]
    }

    /// All joint transforms, indexed by [`Joint::index`].
    pub fn joints(&self) -> &[DAffine3; JOINT_COUNT] {
        &self.joints
    }

    /// World position of a joint centre, m.
    pub fn position(&self, joint: Joint) -> DVec3 {
        self.joints[joint.index()].translation
    }

    /// The pelvis frame (root): origin at the hip-joint-centre midpoint.
    pub fn pelvis_frame(&self) -> DAffine3 {
        self.joints[Joint::Pelvis.index()]
    }

    /// Heel point of `side`, world, m.
    pub fn heel(&self, side: Side) -> DVec3 {
        self.heel[side.index()]
    }

    /// Ankle joint centre of `side`, world, m.
    pub fn ankle(&self, side: Side) -> DVec3 {
        self.position(Joint::ankle(side))
    }

    /// Toe (metatarsophalangeal) joint centre of `side`, world, m.
    pub fn toe_joint(&self, side: Side) -> DVec3 {
        self.position(Joint::toe(side))
    }

    /// Toe tip of `side`, world, m.
    pub fn toe_tip(&self, side: Side) -> DVec3 {
        self.toe_tip[side.index()]
    }

    /// A foot point of `side`, world, m.
    pub fn foot_point(&self, side: Side, point: FootPoint) -> DVec3 {
        match point {
            FootPoint::Heel => self.heel(side),
            FootPoint::Ankle => self.ankle(side),
            FootPoint::ToeTip => self.toe_tip(side),
        }
    }

    /// Hand tip (metacarpal heads) of `side`, world, m.
    pub fn hand_tip(&self, side: Side) -> DVec3 {
        self.hand_tip[side.index()]
    }

    /// Head vertex, world, m.
    pub fn head_top(&self) -> DVec3 {
        self.head_top
    }
}

impl Skeleton {
    /// Whole-body forward kinematics of `pose` into `out` (no allocation). Each joint's world
    /// transform is its parent's times `translate(offset) · R(joint angles)`.
    ///
    /// Non-finite pose values give non-finite output, never a panic; check with
    /// [`Pose::validate`] first if the pose comes from outside.
    ///
    /// ```
    /// use dhm::{Body, Sex, Side, WorldTransforms};
    /// let body = Body::new(1.85, Sex::Male, None)?;
    /// let mut world = WorldTransforms::default();
    /// body.skeleton().forward_kinematics(&body.skeleton().rest_pose(), &mut world);
    /// assert!(world.heel(Side::Right).z.abs() < 1e-12);      // standing on z = 0
    /// assert!((world.head_top().z - 1.85).abs() < 1e-12);     // as tall as the stature
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn forward_kinematics(&self, pose: &Pose, out: &mut WorldTransforms) {
        let offsets = self.offsets();
        out.joints[0] = pose.root_frame();
        for j in &Joint::ALL[1..] {
            let i = j.index();
            // The parent index is always smaller (topological order).
            let p = match j.parent() {
                Some(p) => out.joints[p.index()],
                None => DAffine3::IDENTITY,
            };
            let rot = rotate_joint(p.matrix3, *j, pose);
            out.joints[i] = DAffine3::from_mat3_translation(rot, p.transform_point3(offsets[i]));
        }
        for side in [Side::Right, Side::Left] {
            let k = side.index();
            out.heel[k] =
                out.joints[Joint::ankle(side).index()].transform_point3(self.heel_offset(side));
            out.toe_tip[k] =
                out.joints[Joint::toe(side).index()].transform_point3(self.toe_tip_offset(side));
            out.hand_tip[k] =
                out.joints[Joint::wrist(side).index()].transform_point3(self.hand_tip_offset(side));
        }
        out.head_top = out.joints[Joint::Head.index()].transform_point3(self.head_top_offset());
    }
}

/// Forward kinematics of one leg only, with what an IK solver needs: the world pivot and
/// world axis of each of the six chain DOFs (hip flexion, abduction, rotation, knee, ankle
/// dorsiflexion, inversion) and the foot points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LegChain {
    pub pivots: [DVec3; 6],
    pub axes: [DVec3; 6],
    pub signs: [f64; 6],
    pub ankle: DVec3,
    pub heel: DVec3,
    pub toe_tip: DVec3,
}

impl LegChain {
    pub(crate) fn compute(skeleton: &Skeleton, pose: &Pose, side: Side) -> LegChain {
        let root = pose.root_frame();
        Self::compute_with_root(skeleton, &root, pose, side)
    }

    pub(crate) fn compute_with_root(
        skeleton: &Skeleton,
        root: &DAffine3,
        pose: &Pose,
        side: Side,
    ) -> LegChain {
        let leg = LegDofs::of(side);
        let dofs = leg.chain();
        let mut pivots = [DVec3::ZERO; 6];
        let mut axes = [DVec3::ZERO; 6];
        let mut signs = [0.0; 6];
        let mut rot = root.matrix3;
        let mut pos = root.transform_point3(skeleton.offset(Joint::hip(side)));
        for (k, d) in dofs.iter().enumerate() {
            if k == 3 {
                pos += rot * skeleton.offset(Joint::knee(side));
            } else if k == 4 {
                pos += rot * skeleton.offset(Joint::ankle(side));
            }
            let axis = d.axis();
            axes[k] = rot * axis.unit();
            pivots[k] = pos;
            signs[k] = d.sign();
            rot = rotate_by(rot, axis, d.sign() * pose.angles[d.index()]);
        }
        let ankle = pos;
        let heel = ankle + rot * skeleton.heel_offset(side);
        let toe_joint = ankle + rot * skeleton.offset(Joint::toe(side));
        let t = leg.toe_extension;
        let toe_rot = rotate_by(rot, t.axis(), t.sign() * pose.angles[t.index()]);
        let toe_tip = toe_joint + toe_rot * skeleton.toe_tip_offset(side);
        LegChain { pivots, axes, signs, ankle, heel, toe_tip }
    }

    pub(crate) fn point(&self, p: FootPoint) -> DVec3 {
        match p {
            FootPoint::Heel => self.heel,
            FootPoint::Ankle => self.ankle,
            FootPoint::ToeTip => self.toe_tip,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint::Dof;
    use crate::{Body, Sex};

    #[test]
    fn rotate_by_matches_matrix_product() {
        let m = DMat3::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1);
        let e = [
            (Axis::X, DMat3::from_rotation_x(0.4)),
            (Axis::Y, DMat3::from_rotation_y(0.4)),
            (Axis::Z, DMat3::from_rotation_z(0.4)),
        ];
        for (axis, r) in e {
            let d = rotate_by(m, axis, 0.4) - m * r;
            assert!(d.x_axis.length() + d.y_axis.length() + d.z_axis.length() < 1e-14);
        }
    }

    #[test]
    fn leg_chain_matches_full_fk() {
        let body = Body::new(1.7, Sex::Female, None).unwrap();
        let s = body.skeleton();
        let mut p = s.rest_pose();
        for (i, a) in p.angles.iter_mut().enumerate() {
            *a = 0.1 * ((i as f64) * 1.7).sin();
        }
        p.set_root_euler_zyx(0.4, 0.1, -0.1);
        let mut w = WorldTransforms::default();
        s.forward_kinematics(&p, &mut w);
        for side in [Side::Left, Side::Right] {
            let c = LegChain::compute(s, &p, side);
            assert!((c.heel - w.heel(side)).length() < 1e-12);
            assert!((c.toe_tip - w.toe_tip(side)).length() < 1e-12);
            assert!((c.ankle - w.ankle(side)).length() < 1e-12);
            assert!((c.pivots[3] - w.position(Joint::knee(side))).length() < 1e-12);
        }
    }

    #[test]
    fn mirrored_pose_gives_mirrored_body() {
        let body = Body::new(1.8, Sex::Male, None).unwrap();
        let s = body.skeleton();
        let mut p = s.rest_pose();
        for (i, a) in p.angles.iter_mut().enumerate() {
            *a = 0.2 * ((i as f64) * 2.3).cos();
        }
        p.set_root_euler_zyx(0.3, 0.05, 0.02);
        p.root_position.y = 0.4;
        let (mut w, mut wm) = (WorldTransforms::default(), WorldTransforms::default());
        s.forward_kinematics(&p, &mut w);
        s.forward_kinematics(&p.mirrored(), &mut wm);
        let m = |v: DVec3| DVec3::new(v.x, -v.y, v.z);
        for side in [Side::Left, Side::Right] {
            assert!((m(w.heel(side)) - wm.heel(side.opposite())).length() < 1e-12);
            assert!((m(w.hand_tip(side)) - wm.hand_tip(side.opposite())).length() < 1e-12);
        }
        assert!((m(w.head_top()) - wm.head_top()).length() < 1e-12);
    }

    #[test]
    fn anatomical_signs() {
        let body = Body::new(1.8, Sex::Male, None).unwrap();
        let s = body.skeleton();
        let mut w = WorldTransforms::default();
        let rest = s.rest_pose();
        s.forward_kinematics(&rest, &mut w);
        let (knee_l, knee_r) = (w.position(Joint::LeftKnee), w.position(Joint::RightKnee));
        let wrist_l = w.position(Joint::LeftWrist);
        let toe_r = w.toe_tip(Side::Right);
        let check = |p: Pose, f: &dyn Fn(&WorldTransforms) -> bool, what: &str| {
            let mut w = WorldTransforms::default();
            s.forward_kinematics(&p, &mut w);
            assert!(f(&w), "{what}");
        };
        check(
            rest.with_degrees(Dof::LeftHipFlexion, 30.0),
            &|w| w.position(Joint::LeftKnee).x > knee_l.x + 0.1,
            "hip flexion",
        );
        check(
            rest.with_degrees(Dof::RightHipFlexion, 30.0),
            &|w| w.position(Joint::RightKnee).x > knee_r.x + 0.1,
            "hip flexion r",
        );
        check(
            rest.with_degrees(Dof::LeftHipAbduction, 20.0),
            &|w| w.position(Joint::LeftKnee).y > knee_l.y + 0.1,
            "abduction l",
        );
        check(
            rest.with_degrees(Dof::RightHipAbduction, 20.0),
            &|w| w.position(Joint::RightKnee).y < knee_r.y - 0.1,
            "abduction r",
        );
        check(
            rest.with_degrees(Dof::RightHipRotation, 20.0),
            &|w| w.toe_tip(Side::Right).y > toe_r.y + 0.02,
            "internal rotation r",
        );
        check(
            rest.with_degrees(Dof::RightKneeFlexion, 60.0),
            &|w| w.ankle(Side::Right).x < -0.2,
            "knee",
        );
        check(
            rest.with_degrees(Dof::RightAnkleDorsiflexion, 20.0),
            &|w| w.toe_tip(Side::Right).z > 0.03,
            "dorsiflexion",
        );
        check(
            rest.with_degrees(Dof::LeftAnkleInversion, 20.0),
            &|w| w.heel(Side::Left).y > -1.0 && w.toe_tip(Side::Left).z > -1.0,
            "inversion",
        );
        check(
            rest.with_degrees(Dof::LeftShoulderFlexion, 90.0),
            &|w| w.position(Joint::LeftWrist).x > wrist_l.x + 0.2,
            "shoulder flexion",
        );
        check(
            rest.with_degrees(Dof::LeftShoulderAbduction, 90.0),
            &|w| w.position(Joint::LeftWrist).y > wrist_l.y + 0.2,
            "shoulder abduction",
        );
        check(
            rest.with_degrees(Dof::LeftElbowFlexion, 90.0),
            &|w| w.position(Joint::LeftWrist).x > wrist_l.x + 0.2,
            "elbow flexion",
        );
        check(
            rest.with_degrees(Dof::LumbarFlexion, 30.0),
            &|w| w.head_top().x > 0.3,
            "trunk flexion",
        );
        check(
            rest.with_degrees(Dof::ThoracicLateralBending, 20.0),
            &|w| w.head_top().y < -0.1,
            "bending right",
        );
        check(
            rest.with_degrees(Dof::ThoracicRotation, 30.0),
            &|w| w.position(Joint::RightShoulder).x > 0.05,
            "rotation left",
        );
    }
}
