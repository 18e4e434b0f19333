//! A pose: root position, root orientation and the 39 joint angles (45 DOF in all).

use std::collections::BTreeMap;

use glam::{DAffine3, DMat3, DQuat, DVec3, EulerRot};

use crate::error::{Error, Result};
use crate::joint::{Dof, LegDofs, Side, JOINT_DOF_COUNT};
use crate::skeleton::{FootPoint, Skeleton};

/// A whole-body posture: 6 root DOF (position + orientation of the pelvis frame) and 39
/// joint angles, radians, indexed by [`Dof::index`].
///
/// The pelvis frame's origin is the midpoint of the two hip joint centres; with the identity
/// orientation it is parallel to the world (X forward, Y left, Z up).
///
/// Serialized (serde) as `{root_position, root_orientation, angles: {name: radians}}`;
/// missing angle names read as 0, unknown names are an error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "PoseRepr", into = "PoseRepr")]
pub struct Pose {
    /// Pelvis origin in the world, m.
    pub root_position: DVec3,
    /// Pelvis orientation in the world (unit quaternion).
    pub root_orientation: DQuat,
    /// Joint angles, radians, indexed by [`Dof::index`].
    pub angles: [f64; JOINT_DOF_COUNT],
}

#[derive(serde::Serialize, serde::Deserialize)]
struct PoseRepr {
    root_position: DVec3,
    root_orientation: DQuat,
    #[serde(default)]
    angles: BTreeMap<String, f64>,
}

impl From<Pose> for PoseRepr {
    fn from(p: Pose) -> PoseRepr {
        PoseRepr {
            root_position: p.root_position,
            root_orientation: p.root_orientation,
            angles: Dof::ALL.iter().map(|d| (d.name().to_string(), p.angles[d.index()])).collect(),
        }
    }
}

impl TryFrom<PoseRepr> for Pose {
    type Error = Error;
    fn try_from(r: PoseRepr) -> Result<Pose> {
        let mut p = Pose::new(r.root_position, r.root_orientation);
        for (name, v) in r.angles {
            p.set_angle_by_name(&name, v)?;
        }
        Ok(p)
    }
}

impl Default for Pose {
    /// Root at the world origin, identity orientation, all angles zero.
    fn default() -> Pose {
        Pose::new(DVec3::ZERO, DQuat::IDENTITY)
    }
}

impl Pose {
    /// A pose with the given root and all joint angles zero (the rest posture).
    ///
    /// ```
    /// let p = dhm::Pose::new(glam::DVec3::new(0.0, 0.0, 0.9), glam::DQuat::IDENTITY);
    /// assert_eq!(p.angle(dhm::Dof::LeftKneeFlexion), 0.0);
    /// ```
    pub fn new(root_position: DVec3, root_orientation: DQuat) -> Pose {
        Pose { root_position, root_orientation, angles: [0.0; JOINT_DOF_COUNT] }
    }

    /// One joint angle, radians.
    pub fn angle(&self, dof: Dof) -> f64 {
        self.angles[dof.index()]
    }

    /// Sets one joint angle, radians (not clamped; see
    /// [`Skeleton::clamp_to_limits`](crate::Skeleton::clamp_to_limits)).
    pub fn set_angle(&mut self, dof: Dof, radians: f64) {
        self.angles[dof.index()] = radians;
    }

    /// Builder form of [`set_angle`](Self::set_angle), degrees for convenience.
    ///
    /// ```
    /// use dhm::{Dof, Pose};
    /// let p = Pose::default().with_degrees(Dof::RightHipFlexion, 25.0);
    /// assert!((p.angle(Dof::RightHipFlexion) - 25f64.to_radians()).abs() < 1e-15);
    /// ```
    pub fn with_degrees(mut self, dof: Dof, degrees: f64) -> Pose {
        self.angles[dof.index()] = degrees.to_radians();
        self
    }

    /// One joint angle by DOF name (`"knee_l_flexion"`), radians.
    ///
    /// # Errors
    /// [`Error::UnknownName`] for a name that is not a DOF.
    pub fn angle_by_name(&self, name: &str) -> Result<f64> {
        Dof::from_name(name)
            .map(|d| self.angle(d))
            .ok_or_else(|| Error::UnknownName { name: name.to_string() })
    }

    /// Sets one joint angle by DOF name, radians.
    ///
    /// # Errors
    /// [`Error::UnknownName`] for a name that is not a DOF.
    ///
    /// ```
    /// let mut p = dhm::Pose::default();
    /// p.set_angle_by_name("knee_r_flexion", 0.1)?;
    /// assert!(p.set_angle_by_name("knee_x", 0.1).is_err());
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn set_angle_by_name(&mut self, name: &str, radians: f64) -> Result<()> {
        let d =
            Dof::from_name(name).ok_or_else(|| Error::UnknownName { name: name.to_string() })?;
        self.set_angle(d, radians);
        Ok(())
    }

    /// Checks that every value is finite and the orientation is a non-degenerate quaternion.
    ///
    /// # Errors
    /// [`Error::NonFinitePose`] naming `"root_position"`, `"root_orientation"` or the DOF.
    pub fn validate(&self) -> Result<()> {
        if !self.root_position.is_finite() {
            return Err(Error::NonFinitePose { field: "root_position" });
        }
        let n = self.root_orientation.length_squared();
        if !self.root_orientation.is_finite() || !(n > 1e-12) {
            return Err(Error::NonFinitePose { field: "root_orientation" });
        }
        if let Some(d) = Dof::ALL.iter().find(|d| !self.angles[d.index()].is_finite()) {
            return Err(Error::NonFinitePose { field: d.name() });
        }
        Ok(())
    }

    /// The pelvis frame in the world (normalized orientation).
    pub fn root_frame(&self) -> DAffine3 {
        DAffine3::from_mat3_translation(
            DMat3::from_quat(self.root_orientation.normalize()),
            self.root_position,
        )
    }

    /// Root orientation as intrinsic Z-Y-X Euler angles `(yaw, pitch, roll)`, radians: yaw
    /// about the world Z (heading, positive turns left), then pitch about the pelvis Y
    /// (positive tilts the pelvis forward, anterior tilt), then roll about the pelvis X
    /// (positive lifts the left side).
    pub fn root_euler_zyx(&self) -> (f64, f64, f64) {
        self.root_orientation.normalize().to_euler(EulerRot::ZYX)
    }

    /// Sets the root orientation from intrinsic Z-Y-X Euler angles (see
    /// [`root_euler_zyx`](Self::root_euler_zyx)).
    ///
    /// ```
    /// let mut p = dhm::Pose::default();
    /// p.set_root_euler_zyx(0.3, 0.1, -0.05);
    /// let (y, pi, r) = p.root_euler_zyx();
    /// assert!((y - 0.3).abs() < 1e-12 && (pi - 0.1).abs() < 1e-12 && (r + 0.05).abs() < 1e-12);
    /// ```
    pub fn set_root_euler_zyx(&mut self, yaw: f64, pitch: f64, roll: f64) {
        self.root_orientation = DQuat::from_euler(EulerRot::ZYX, yaw, pitch, roll);
    }

    /// Heading (yaw) of the pelvis, radians, positive to the left of +X.
    pub fn heading(&self) -> f64 {
        let fwd = self.root_orientation.normalize() * DVec3::X;
        fwd.y.atan2(fwd.x)
    }

    /// The mirror image through the world XZ plane (y → −y): left and right angles swap,
    /// lateral bending and axial rotations of the spine, neck and head change sign. Turns an
    /// F_r keyframe into an F_l one.
    ///
    /// ```
    /// use dhm::{Dof, Pose};
    /// let p = Pose::default().with_degrees(Dof::RightHipFlexion, 25.0);
    /// let m = p.mirrored();
    /// assert_eq!(m.angle(Dof::LeftHipFlexion), p.angle(Dof::RightHipFlexion));
    /// assert_eq!(m.mirrored(), p);
    /// ```
    pub fn mirrored(&self) -> Pose {
        let mut out = *self;
        out.root_position.y = -self.root_position.y;
        let q = self.root_orientation;
        out.root_orientation = DQuat::from_xyzw(-q.x, q.y, -q.z, q.w);
        for d in Dof::ALL {
            let v = self.angles[d.index()];
            let m = d.mirror();
            out.angles[m.index()] =
                if m == d && d.axis() != crate::joint::Axis::Y { -v } else { v };
        }
        out
    }

    /// A typical posture at the initial contact of the `swing` heel (the method's keyframe
    /// F(φ = 1)), for examples, tests and benchmarks — not database data. Leading (swing)
    /// leg: hip flexion 25°, knee 5°, ankle neutral; trailing (stance) leg at the end of its
    /// stance, heel off: hip −20°, knee 30°, ankle neutral, toes extended 35° (after the
    /// sagittal curves of normal walking in Perry & Burnfield 2010, *Gait Analysis*, 2nd ed.;
    /// the pelvis is kept level, so the hip angles take up the pelvic tilt); arms swinging
    /// opposite to the legs. Facing +X with the root above the world origin, lowered so that
    /// the stance toe tip touches z = 0; the swing heel is then within a few millimetres of
    /// the floor (a 1.77 m body: 2 mm below it, 0.67 m in front of the stance toe tip).
    ///
    /// ```
    /// use dhm::{Body, Dof, Pose, Sex, Side};
    /// let body = Body::new(1.7, Sex::Male, None)?;
    /// let p = Pose::gait_heel_strike(body.skeleton(), Side::Right);
    /// assert!((p.angle(Dof::RightHipFlexion) - 25f64.to_radians()).abs() < 1e-12);
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn gait_heel_strike(skeleton: &Skeleton, swing: Side) -> Pose {
        let sw = LegDofs::of(swing);
        let st = LegDofs::of(swing.opposite());
        let (arm_fwd, arm_back) = match swing {
            Side::Right => (Dof::LeftShoulderFlexion, Dof::RightShoulderFlexion),
            Side::Left => (Dof::RightShoulderFlexion, Dof::LeftShoulderFlexion),
        };
        let mut p = skeleton
            .rest_pose()
            .with_degrees(sw.hip_flexion, 25.0)
            .with_degrees(sw.knee_flexion, 5.0)
            .with_degrees(st.hip_flexion, -20.0)
            .with_degrees(st.knee_flexion, 30.0)
            .with_degrees(st.toe_extension, 35.0)
            .with_degrees(arm_fwd, 12.0)
            .with_degrees(arm_back, -15.0)
            .with_degrees(Dof::RightElbowFlexion, 20.0)
            .with_degrees(Dof::LeftElbowFlexion, 20.0);
        let chain = crate::fk::LegChain::compute(skeleton, &p, swing.opposite());
        p.root_position.z -= chain.point(FootPoint::ToeTip).z;
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_by_name() {
        let p = Pose::default().with_degrees(Dof::LeftKneeFlexion, 12.0);
        let text = serde_json::to_string(&p).unwrap();
        assert!(text.contains("\"knee_l_flexion\""));
        let back: Pose = serde_json::from_str(&text).unwrap();
        assert!((back.angle(Dof::LeftKneeFlexion) - p.angle(Dof::LeftKneeFlexion)).abs() < 1e-15);
        let partial = r#"{"root_position":[0,0,1],"root_orientation":[0,0,0,1],"angles":{"hip_r_flexion":0.5}}"#;
        let q: Pose = serde_json::from_str(partial).unwrap();
        assert_eq!(q.angle(Dof::RightHipFlexion), 0.5);
        assert_eq!(q.angle(Dof::LeftHipFlexion), 0.0);
        let bad = r#"{"root_position":[0,0,1],"root_orientation":[0,0,0,1],"angles":{"tail":0.5}}"#;
        assert!(serde_json::from_str::<Pose>(bad).is_err());
    }

    #[test]
    fn euler_convention_is_intrinsic_zyx() {
        let mut p = Pose::default();
        p.set_root_euler_zyx(0.4, -0.2, 0.3);
        let m = DMat3::from_quat(p.root_orientation);
        let r = DMat3::from_rotation_z(0.4)
            * DMat3::from_rotation_y(-0.2)
            * DMat3::from_rotation_x(0.3);
        let d = m - r;
        assert!(d.x_axis.length() + d.y_axis.length() + d.z_axis.length() < 1e-12);
        assert!((p.heading() - 0.4).abs() < 1e-12);
    }
}
