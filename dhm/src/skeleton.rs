//! The skeleton: a flat array of joints in topological order (parents before children, see
//! [`Joint`]) with each joint's rest offset from its parent, the joint limits, and the foot,
//! hand and head landmarks. No tree of pointers: forward kinematics is one pass over the array.

use glam::{DQuat, DVec3};

use crate::body::BodyDimensions;
use crate::error::{Error, Result};
use crate::joint::{Dof, Joint, JointLimits, Side, JOINT_COUNT, JOINT_DOF_COUNT};
use crate::pose::Pose;

/// A point of a foot, for IK effectors, anchors and placement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum FootPoint {
    /// The heel point on the sole, behind the ankle (moves with the ankle joint frame).
    Heel,
    /// The ankle joint centre.
    Ankle,
    /// The toe tip on the sole (moves with the toe joint frame).
    ToeTip,
}

/// Rest geometry and joint limits of one body.
///
/// Every joint frame is parallel to the world frame in the rest pose (upright, facing +X,
/// left +Y, Z up), so each offset is a plain vector: e.g. the knee's offset is
/// `(0, 0, −thigh_length)` from the hip.
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    offsets: [DVec3; JOINT_COUNT],
    limits: [JointLimits; JOINT_DOF_COUNT],
    heel: [DVec3; 2],
    toe_tip: [DVec3; 2],
    hand_tip: [DVec3; 2],
    head_top: DVec3,
    standing_root_height: f64,
}

impl Skeleton {
    /// Builds the skeleton from body dimensions, with the default joint limits.
    ///
    /// # Errors
    /// [`Error::InvalidDimension`] naming the offending field (see
    /// [`BodyDimensions::validate`]).
    ///
    /// ```
    /// use dhm::{BodyDimensions, Joint, Sex, Skeleton};
    /// let s = Skeleton::from_dimensions(&BodyDimensions::from_stature(1.85, Sex::Male)?)?;
    /// assert!(s.offset(Joint::LeftHip).y > 0.0); // left is +Y
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn from_dimensions(d: &BodyDimensions) -> Result<Skeleton> {
        d.validate()?;
        let mut o = [DVec3::ZERO; JOINT_COUNT];
        let z = |v: f64| DVec3::new(0.0, 0.0, v);
        o[Joint::Lumbar.index()] = z(d.pelvis_height_m);
        o[Joint::Thoracic.index()] = z(d.lumbar_length_m);
        o[Joint::Neck.index()] = z(d.thoracic_length_m);
        o[Joint::Head.index()] = z(d.neck_length_m);
        for side in [Side::Right, Side::Left] {
            let y = side.lateral_sign();
            o[Joint::shoulder(side).index()] = DVec3::new(
                0.0,
                y * d.shoulder_width_m / 2.0,
                d.thoracic_length_m - d.shoulder_drop_m,
            );
            o[Joint::elbow(side).index()] = z(-d.upper_arm_length_m);
            o[Joint::wrist(side).index()] = z(-d.forearm_length_m);
            o[Joint::hip(side).index()] = DVec3::new(0.0, y * d.hip_width_m / 2.0, 0.0);
            o[Joint::knee(side).index()] = z(-d.thigh_length_m);
            o[Joint::ankle(side).index()] = z(-d.shank_length_m);
            o[Joint::toe(side).index()] =
                DVec3::new(d.toe_joint_forward_m, 0.0, d.toe_joint_height_m - d.ankle_height_m);
        }
        let limits = Dof::ALL.map(Dof::default_limits);
        Ok(Skeleton {
            offsets: o,
            limits,
            heel: [DVec3::new(-d.heel_back_m, 0.0, -d.ankle_height_m); 2],
            toe_tip: [DVec3::new(d.toe_length_m, 0.0, -d.toe_joint_height_m); 2],
            hand_tip: [z(-d.hand_length_m); 2],
            head_top: z(d.head_length_m),
            standing_root_height: d.leg_length(),
        })
    }

    /// Rest offset of `joint` from its parent joint, in the parent's frame, m (zero for the
    /// pelvis).
    pub fn offset(&self, joint: Joint) -> DVec3 {
        self.offsets[joint.index()]
    }

    /// All rest offsets, indexed by [`Joint::index`].
    pub fn offsets(&self) -> &[DVec3; JOINT_COUNT] {
        &self.offsets
    }

    /// Length of the bone from the parent joint to `joint`, m. Constant: no pose changes it.
    pub fn bone_length(&self, joint: Joint) -> f64 {
        self.offsets[joint.index()].length()
    }

    /// Heel point in the ankle frame of `side`, m.
    pub fn heel_offset(&self, side: Side) -> DVec3 {
        self.heel[side.index()]
    }

    /// Toe tip in the toe frame of `side`, m.
    pub fn toe_tip_offset(&self, side: Side) -> DVec3 {
        self.toe_tip[side.index()]
    }

    /// Hand tip (metacarpal heads) in the wrist frame of `side`, m.
    pub fn hand_tip_offset(&self, side: Side) -> DVec3 {
        self.hand_tip[side.index()]
    }

    /// Head vertex in the head frame, m.
    pub fn head_top_offset(&self) -> DVec3 {
        self.head_top
    }

    /// Height of the root (hip-joint-centre midpoint) above the soles in the rest pose, m.
    pub fn standing_root_height(&self) -> f64 {
        self.standing_root_height
    }

    /// Thigh length (hip to knee) of `side`, m.
    pub fn thigh_length(&self, side: Side) -> f64 {
        self.bone_length(Joint::knee(side))
    }

    /// Shank length (knee to ankle) of `side`, m.
    pub fn shank_length(&self, side: Side) -> f64 {
        self.bone_length(Joint::ankle(side))
    }

    /// The rest pose: standing upright on the plane z = 0 at the origin, facing +X, all
    /// joint angles zero.
    ///
    /// ```
    /// let body = dhm::Body::new(1.7, dhm::Sex::Female, None)?;
    /// let pose = body.skeleton().rest_pose();
    /// assert_eq!(pose.root_position.z, body.skeleton().standing_root_height());
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn rest_pose(&self) -> Pose {
        Pose::new(DVec3::new(0.0, 0.0, self.standing_root_height), DQuat::IDENTITY)
    }

    /// Limits of one DOF, radians.
    pub fn limits(&self, dof: Dof) -> JointLimits {
        self.limits[dof.index()]
    }

    /// Replaces the limits of one DOF (e.g. a reduced range of motion for an elderly
    /// subject).
    ///
    /// # Errors
    /// [`Error::InvalidLimits`] if a limit is not finite, `min > max`, or the range is a full
    /// turn or more.
    ///
    /// ```
    /// let mut body = dhm::Body::new(1.5, dhm::Sex::Female, None)?;
    /// let knee = dhm::JointLimits::from_degrees(0.0, 110.0);
    /// body.skeleton_mut().set_limits(dhm::Dof::LeftKneeFlexion, knee)?;
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn set_limits(&mut self, dof: Dof, limits: JointLimits) -> Result<()> {
        if !limits.is_valid() {
            return Err(Error::InvalidLimits {
                dof: dof.name(),
                min: limits.min_rad,
                max: limits.max_rad,
            });
        }
        self.limits[dof.index()] = limits;
        Ok(())
    }

    /// The first DOF of `pose` outside its limits (or NaN), if any.
    pub fn first_limit_violation(&self, pose: &Pose) -> Option<Dof> {
        Dof::ALL.into_iter().find(|d| !self.limits(*d).contains(pose.angles[d.index()]))
    }

    /// Clamps every joint angle of `pose` into its limits (NaN angles become the lower limit).
    pub fn clamp_to_limits(&self, pose: &mut Pose) {
        for d in Dof::ALL {
            let l = self.limits(d);
            let a = &mut pose.angles[d.index()];
            *a = if a.is_nan() { l.min_rad } else { l.clamp(*a) };
        }
    }

    /// Translates the root of `pose` (orientation and angles unchanged) so that the foot
    /// point `point` of `side` lands on `world` — e.g. the stance heel on the floor at heel
    /// strike.
    ///
    /// ```
    /// use dhm::{Body, FootPoint, Sex, Side, WorldTransforms};
    /// use glam::DVec3;
    /// let body = Body::new(1.7, Sex::Male, None)?;
    /// let s = body.skeleton();
    /// let mut pose = s.rest_pose();
    /// s.place_foot(&mut pose, Side::Left, FootPoint::Heel, DVec3::new(1.0, 0.2, 0.0));
    /// let mut w = WorldTransforms::default();
    /// s.forward_kinematics(&pose, &mut w);
    /// assert!((w.heel(Side::Left) - DVec3::new(1.0, 0.2, 0.0)).length() < 1e-12);
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn place_foot(&self, pose: &mut Pose, side: Side, point: FootPoint, world: DVec3) {
        let chain = crate::fk::LegChain::compute(self, pose, side);
        pose.root_position += world - chain.point(point);
    }
}
