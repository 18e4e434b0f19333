//! Body dimensions (from stature and sex with the Dumas 2007 table, or given explicitly) and
//! segment masses.

use glam::{DMat3, DVec3};

use crate::anthropometry::{DumasTable, SegmentKind, SegmentRow, Sex};
use crate::error::{Error, Result};
use crate::fk::WorldTransforms;
use crate::joint::{Joint, Side};
use crate::skeleton::Skeleton;

/// Ankle joint centre height above the sole, as a fraction of stature (Drillis & Contini
/// 1966, as reproduced in Winter 2009, *Biomechanics and Motor Control of Human Movement*,
/// Fig. 4.1: 0.039 H).
pub const ANKLE_HEIGHT_RATIO: f64 = 0.039;
/// Share of the Dumas thorax length (L5/S1–C7/T1) below T12/L1. Assumption from typical adult
/// column proportions (lumbar ≈ 18 cm, thoracic ≈ 28 cm of vertebral bodies and discs).
pub const LUMBAR_SHARE: f64 = 0.4;
/// Share of the Dumas head-neck length (C7/T1–vertex) below the head joint (C1). Assumption
/// (adult cervical spine ≈ 12 cm of a 27 cm head-neck length).
pub const NECK_SHARE: f64 = 0.45;
/// Hip joint centre separation / inter-ASIS distance: 2 × 0.36 (Bell, Pedersen & Brand
/// 1990, J. Biomech. 23:617–621: the hip joint centre lies 36 % of the inter-ASIS distance
/// lateral to the midline).
pub const HIP_WIDTH_PER_ASIS: f64 = 0.72;
/// Glenohumeral centre separation / stature. Assumption: about 80 % of the 0.259 H shoulder
/// breadth of Drillis & Contini (1966), the joint centres lying inside the acromia.
pub const SHOULDER_WIDTH_RATIO: f64 = 0.207;
/// Height of C7/T1 above the glenohumeral centres / stature. Assumption (≈ 4–5 cm).
pub const SHOULDER_DROP_RATIO: f64 = 0.025;
/// Heel point behind the ankle joint centre / foot length. Assumption (the posterior
/// calcaneus lies about a fifth of the foot length behind the ankle).
pub const HEEL_BACK_SHARE: f64 = 0.2;
/// Height of the metatarsophalangeal (toe) joint centre above the sole / ankle height.
/// Assumption (≈ 2 cm).
pub const TOE_JOINT_HEIGHT_SHARE: f64 = 0.3;
/// Body-mass index used when no mass is given, kg/m² (middle of the WHO "normal" range
/// 18.5–25).
pub const DEFAULT_BMI: f64 = 22.0;
/// Accepted stature range, metres (outside it is not a human adult or child body).
pub const STATURE_RANGE: (f64, f64) = (0.5, 2.8);
/// Accepted mass range, kilograms.
pub const MASS_RANGE: (f64, f64) = (5.0, 400.0);

/// Every dimension the skeleton is built from, metres (mass in kg). Serde-serializable, so a
/// subject's measured dimensions can be stored and given instead of the stature scaling.
///
/// All lengths are in the rest pose (upright, facing +X, Z up); "vertical" and "horizontal"
/// refer to it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyDimensions {
    /// Sex (selects the Dumas 2007 mass distribution).
    pub sex: Sex,
    /// Standing height, sole to vertex, m. From [`BodyDimensions::from_stature`] the rest pose
    /// has exactly this height.
    pub stature_m: f64,
    /// Body mass, kg.
    pub mass_kg: f64,
    /// Hip-joint-centre midpoint (the root) to L5/S1, vertical, m.
    pub pelvis_height_m: f64,
    /// L5/S1 to T12/L1, vertical, m.
    pub lumbar_length_m: f64,
    /// T12/L1 to C7/T1, vertical, m.
    pub thoracic_length_m: f64,
    /// C7/T1 to the head joint (C1), vertical, m.
    pub neck_length_m: f64,
    /// Head joint to the vertex, vertical, m.
    pub head_length_m: f64,
    /// Distance between the two glenohumeral joint centres, m.
    pub shoulder_width_m: f64,
    /// How far the glenohumeral centres lie below C7/T1, m (may be 0).
    pub shoulder_drop_m: f64,
    /// Glenohumeral to elbow joint centre, m.
    pub upper_arm_length_m: f64,
    /// Elbow to wrist joint centre, m.
    pub forearm_length_m: f64,
    /// Wrist joint centre to the metacarpal heads, m.
    pub hand_length_m: f64,
    /// Distance between the two hip joint centres, m.
    pub hip_width_m: f64,
    /// Hip to knee joint centre, m.
    pub thigh_length_m: f64,
    /// Knee to ankle joint centre, m.
    pub shank_length_m: f64,
    /// Ankle joint centre above the sole, m.
    pub ankle_height_m: f64,
    /// Heel point behind the ankle joint centre, horizontal, m (may be 0).
    pub heel_back_m: f64,
    /// Toe (metatarsophalangeal) joint centre in front of the ankle joint centre, m.
    pub toe_joint_forward_m: f64,
    /// Toe joint centre above the sole, m (may be 0, must be below the ankle).
    pub toe_joint_height_m: f64,
    /// Toe joint centre to the toe tip, horizontal, m.
    pub toe_length_m: f64,
}

fn row(segment: SegmentKind, sex: Sex, alternative: bool) -> Result<&'static SegmentRow> {
    DumasTable::bundled().row(segment, sex, alternative).ok_or(Error::Anthropometry {
        line: 0,
        message: format!("bundled table lacks {segment:?} {sex:?}"),
    })
}

fn check(field: &'static str, value: f64, min: f64, max: f64, reason: &'static str) -> Result<()> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(Error::InvalidDimension { field, value, reason })
    }
}

impl BodyDimensions {
    /// Dimensions of a body of `stature` (m) and `sex`, mass from [`DEFAULT_BMI`].
    ///
    /// The Dumas 2007 mean segment lengths (reference samples: women ≈ 1.61 m, men ≈ 1.77 m)
    /// are scaled by one factor `s = (H − 0.039 H) / (leg + thigh + pelvis + thorax +
    /// head-neck)`, so that the rest pose is exactly `H` tall; the other dimensions use the
    /// ratios documented on this module's constants.
    ///
    /// # Errors
    /// [`Error::InvalidDimension`] with field `"stature"` if it is not finite or outside
    /// [`STATURE_RANGE`].
    ///
    /// ```
    /// use dhm::{BodyDimensions, Sex};
    /// let woman = BodyDimensions::from_stature(1.50, Sex::Female)?;
    /// let man = BodyDimensions::from_stature(1.85, Sex::Male)?;
    /// assert!(man.thigh_length_m > woman.thigh_length_m);
    /// assert!(BodyDimensions::from_stature(-1.0, Sex::Male).is_err());
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn from_stature(stature: f64, sex: Sex) -> Result<BodyDimensions> {
        check("stature", stature, STATURE_RANGE.0, STATURE_RANGE.1, "outside 0.5–2.8 m")?;
        Self::from_stature_and_mass(stature, sex, DEFAULT_BMI * stature * stature)
    }

    /// As [`from_stature`](Self::from_stature) with an explicit body mass (kg).
    ///
    /// # Errors
    /// [`Error::InvalidDimension`] naming `"stature"` or `"mass"`.
    ///
    /// ```
    /// let d = dhm::BodyDimensions::from_stature_and_mass(1.85, dhm::Sex::Male, 90.0)?;
    /// assert_eq!(d.mass_kg, 90.0);
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn from_stature_and_mass(stature: f64, sex: Sex, mass: f64) -> Result<BodyDimensions> {
        check("stature", stature, STATURE_RANGE.0, STATURE_RANGE.1, "outside 0.5–2.8 m")?;
        check("mass", mass, MASS_RANGE.0, MASS_RANGE.1, "outside 5–400 kg")?;
        let len = |s: SegmentKind| -> Result<f64> { Ok(row(s, sex, false)?.length_m) };
        let (leg, thigh, pelvis, thorax, head_neck) = (
            len(SegmentKind::Leg)?,
            len(SegmentKind::Thigh)?,
            len(SegmentKind::Pelvis)?,
            len(SegmentKind::Thorax)?,
            len(SegmentKind::HeadNeck)?,
        );
        let ankle_height = ANKLE_HEIGHT_RATIO * stature;
        let s = (stature - ankle_height) / (leg + thigh + pelvis + thorax + head_neck);
        let asis = row(SegmentKind::Pelvis, sex, true)?.length_m * s;
        let foot_length = row(SegmentKind::Foot, sex, true)?.length_m * s;
        let foot = len(SegmentKind::Foot)? * s;
        let toe_joint_height = TOE_JOINT_HEIGHT_SHARE * ankle_height;
        let drop = ankle_height - toe_joint_height;
        let toe_joint_forward = (foot * foot - drop * drop).max(0.0).sqrt();
        let heel_back = HEEL_BACK_SHARE * foot_length;
        let d = BodyDimensions {
            sex,
            stature_m: stature,
            mass_kg: mass,
            pelvis_height_m: pelvis * s,
            lumbar_length_m: LUMBAR_SHARE * thorax * s,
            thoracic_length_m: (1.0 - LUMBAR_SHARE) * thorax * s,
            neck_length_m: NECK_SHARE * head_neck * s,
            head_length_m: (1.0 - NECK_SHARE) * head_neck * s,
            shoulder_width_m: SHOULDER_WIDTH_RATIO * stature,
            shoulder_drop_m: SHOULDER_DROP_RATIO * stature,
            upper_arm_length_m: len(SegmentKind::Arm)? * s,
            forearm_length_m: len(SegmentKind::Forearm)? * s,
            hand_length_m: len(SegmentKind::Hand)? * s,
            hip_width_m: HIP_WIDTH_PER_ASIS * asis,
            thigh_length_m: thigh * s,
            shank_length_m: leg * s,
            ankle_height_m: ankle_height,
            heel_back_m: heel_back,
            toe_joint_forward_m: toe_joint_forward,
            toe_joint_height_m: toe_joint_height,
            toe_length_m: (foot_length - heel_back - toe_joint_forward).max(0.01 * s),
        };
        d.validate()?;
        Ok(d)
    }

    /// Checks every field: finite, positive (heel, shoulder drop and toe-joint height may be
    /// zero), stature and mass in their ranges, the toe joint below the ankle.
    ///
    /// # Errors
    /// [`Error::InvalidDimension`] naming the first offending field.
    ///
    /// ```
    /// let mut d = dhm::BodyDimensions::from_stature(1.7, dhm::Sex::Female)?;
    /// d.thigh_length_m = f64::NAN;
    /// match d.validate() {
    ///     Err(dhm::Error::InvalidDimension { field, .. }) => assert_eq!(field, "thigh_length_m"),
    ///     other => panic!("{other:?}"),
    /// }
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn validate(&self) -> Result<()> {
        check("stature_m", self.stature_m, STATURE_RANGE.0, STATURE_RANGE.1, "outside 0.5–2.8 m")?;
        check("mass_kg", self.mass_kg, MASS_RANGE.0, MASS_RANGE.1, "outside 5–400 kg")?;
        let pos = f64::MIN_POSITIVE;
        let max = 3.0;
        let positive = "must be finite, > 0 and < 3 m";
        let non_negative = "must be finite, >= 0 and < 3 m";
        for (field, v) in [
            ("pelvis_height_m", self.pelvis_height_m),
            ("lumbar_length_m", self.lumbar_length_m),
            ("thoracic_length_m", self.thoracic_length_m),
            ("neck_length_m", self.neck_length_m),
            ("head_length_m", self.head_length_m),
            ("shoulder_width_m", self.shoulder_width_m),
            ("upper_arm_length_m", self.upper_arm_length_m),
            ("forearm_length_m", self.forearm_length_m),
            ("hand_length_m", self.hand_length_m),
            ("hip_width_m", self.hip_width_m),
            ("thigh_length_m", self.thigh_length_m),
            ("shank_length_m", self.shank_length_m),
            ("ankle_height_m", self.ankle_height_m),
            ("toe_joint_forward_m", self.toe_joint_forward_m),
            ("toe_length_m", self.toe_length_m),
        ] {
            check(field, v, pos, max, positive)?;
        }
        for (field, v) in [
            ("shoulder_drop_m", self.shoulder_drop_m),
            ("heel_back_m", self.heel_back_m),
            ("toe_joint_height_m", self.toe_joint_height_m),
        ] {
            check(field, v, 0.0, max, non_negative)?;
        }
        if self.toe_joint_height_m >= self.ankle_height_m {
            return Err(Error::InvalidDimension {
                field: "toe_joint_height_m",
                value: self.toe_joint_height_m,
                reason: "must be below ankle_height_m",
            });
        }
        Ok(())
    }

    /// Leg length, hip joint centre to sole in the rest pose, m.
    pub fn leg_length(&self) -> f64 {
        self.thigh_length_m + self.shank_length_m + self.ankle_height_m
    }
}

/// One segment's mass and centre of mass, attached to the joint whose frame carries it.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySegment {
    /// The Dumas 2007 segment.
    pub segment: SegmentKind,
    /// Side of a limb segment.
    pub side: Option<Side>,
    /// Joint whose world transform moves the segment.
    pub joint: Joint,
    /// Mass, kg (relative mass × body mass).
    pub mass_kg: f64,
    /// Centre of mass in the joint frame, m.
    pub center_of_mass: DVec3,
    /// Inertia tensor about the centre of mass, joint-frame axes, kg·m².
    pub inertia: DMat3,
}

/// A digital human: dimensions, the skeleton built from them, and segment masses.
#[derive(Debug, Clone)]
pub struct Body {
    dimensions: BodyDimensions,
    skeleton: Skeleton,
    segments: Vec<BodySegment>,
}

/// Dumas segment frame (X anterior, Y superior, Z right) to this crate's joint frame
/// (X anterior, Y left, Z up); the left side is mirrored.
fn dumas_to_local(side: Option<Side>) -> DMat3 {
    let y = match side {
        Some(Side::Left) => 1.0,
        _ => -1.0,
    };
    // columns: images of the Dumas X, Y, Z axes
    DMat3::from_cols(DVec3::X, DVec3::Z, DVec3::new(0.0, y, 0.0))
}

impl Body {
    /// A body from stature (m), sex and optionally mass (kg; default from [`DEFAULT_BMI`]).
    ///
    /// # Errors
    /// [`Error::InvalidDimension`] naming `"stature"` or `"mass"`.
    ///
    /// ```
    /// use dhm::{Body, Sex};
    /// let elderly_woman = Body::new(1.50, Sex::Female, None)?;
    /// let man = Body::new(1.85, Sex::Male, Some(82.0))?;
    /// assert!((man.total_mass() - 82.0).abs() < 0.5);
    /// assert!(Body::new(0.0, Sex::Male, None).is_err());
    /// # let _ = elderly_woman;
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn new(stature: f64, sex: Sex, mass: Option<f64>) -> Result<Body> {
        let d = match mass {
            Some(m) => BodyDimensions::from_stature_and_mass(stature, sex, m)?,
            None => BodyDimensions::from_stature(stature, sex)?,
        };
        Body::from_dimensions(d)
    }

    /// A body from explicit dimensions.
    ///
    /// # Errors
    /// [`Error::InvalidDimension`] naming the offending field.
    ///
    /// ```
    /// let mut d = dhm::BodyDimensions::from_stature(1.6, dhm::Sex::Female)?;
    /// d.thigh_length_m = 0.40;
    /// let body = dhm::Body::from_dimensions(d)?;
    /// assert_eq!(body.skeleton().bone_length(dhm::Joint::LeftKnee), 0.40);
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn from_dimensions(dimensions: BodyDimensions) -> Result<Body> {
        let skeleton = Skeleton::from_dimensions(&dimensions)?;
        let d = &dimensions;
        let mut segments = Vec::with_capacity(16);
        let foot_len = skeleton.offset(Joint::RightToe).length();
        let mut add = |segment: SegmentKind,
                       side: Option<Side>,
                       joint: Joint,
                       length: f64,
                       origin_in_joint: DVec3|
         -> Result<()> {
            let r = row(segment, d.sex, false)?;
            let m = dumas_to_local(side);
            let mass = r.relative_mass * d.mass_kg;
            segments.push(BodySegment {
                segment,
                side,
                joint,
                mass_kg: mass,
                center_of_mass: origin_in_joint + m * (r.relative_com * length),
                inertia: m * r.inertia_tensor(mass, length) * m.transpose(),
            });
            Ok(())
        };
        add(
            SegmentKind::Pelvis,
            None,
            Joint::Pelvis,
            d.pelvis_height_m,
            DVec3::Z * d.pelvis_height_m,
        )?;
        add(
            SegmentKind::Thorax,
            None,
            Joint::Thoracic,
            d.lumbar_length_m + d.thoracic_length_m,
            DVec3::Z * d.thoracic_length_m,
        )?;
        add(
            SegmentKind::HeadNeck,
            None,
            Joint::Head,
            d.neck_length_m + d.head_length_m,
            DVec3::Z * -d.neck_length_m,
        )?;
        for side in [Side::Right, Side::Left] {
            let s = Some(side);
            add(SegmentKind::Arm, s, Joint::shoulder(side), d.upper_arm_length_m, DVec3::ZERO)?;
            add(SegmentKind::Forearm, s, Joint::elbow(side), d.forearm_length_m, DVec3::ZERO)?;
            add(SegmentKind::Hand, s, Joint::wrist(side), d.hand_length_m, DVec3::ZERO)?;
            add(SegmentKind::Thigh, s, Joint::hip(side), d.thigh_length_m, DVec3::ZERO)?;
            add(SegmentKind::Leg, s, Joint::knee(side), d.shank_length_m, DVec3::ZERO)?;
            add(SegmentKind::Foot, s, Joint::ankle(side), foot_len, DVec3::ZERO)?;
        }
        Ok(Body { dimensions, skeleton, segments })
    }

    /// The dimensions the body was built from.
    pub fn dimensions(&self) -> &BodyDimensions {
        &self.dimensions
    }

    /// The skeleton (joint offsets, limits, foot points).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// Mutable skeleton, e.g. to narrow joint limits for an elderly subject.
    pub fn skeleton_mut(&mut self) -> &mut Skeleton {
        &mut self.skeleton
    }

    /// The 15 segments (pelvis, thorax, head-neck, and 6 per side) with their masses.
    pub fn segments(&self) -> &[BodySegment] {
        &self.segments
    }

    /// Sum of the segment masses, kg (within 0.5 % of the body mass: the Dumas relative
    /// masses add up to 0.996–0.999).
    pub fn total_mass(&self) -> f64 {
        self.segments.iter().map(|s| s.mass_kg).sum()
    }

    /// Whole-body centre of mass in the world, from a forward-kinematics result.
    ///
    /// ```
    /// use dhm::{Body, Sex, WorldTransforms};
    /// let body = Body::new(1.7, Sex::Male, None)?;
    /// let mut world = WorldTransforms::default();
    /// body.skeleton().forward_kinematics(&body.skeleton().rest_pose(), &mut world);
    /// let com = body.center_of_mass(&world);
    /// assert!(com.z > 0.9 && com.z < 1.0 && com.y.abs() < 1e-3); // ≈ 0.57 H
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn center_of_mass(&self, world: &WorldTransforms) -> DVec3 {
        let mut sum = DVec3::ZERO;
        let mut m = 0.0;
        for s in &self.segments {
            sum += s.mass_kg * world.joint(s.joint).transform_point3(s.center_of_mass);
            m += s.mass_kg;
        }
        if m > 0.0 {
            sum / m
        } else {
            sum
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_bodies_are_close_to_dumas() {
        let f = BodyDimensions::from_stature(1.61, Sex::Female).unwrap();
        assert!((f.thigh_length_m - 0.379).abs() < 0.005, "{}", f.thigh_length_m);
        let m = BodyDimensions::from_stature(1.77, Sex::Male).unwrap();
        assert!((m.shank_length_m - 0.433).abs() < 0.005, "{}", m.shank_length_m);
        assert!(m.hip_width_m > 0.14 && m.hip_width_m < 0.2);
        assert!(m.toe_length_m > 0.01 && m.heel_back_m > 0.03);
    }

    #[test]
    fn rest_height_equals_stature() {
        for (h, sex) in [(1.5, Sex::Female), (1.85, Sex::Male)] {
            let d = BodyDimensions::from_stature(h, sex).unwrap();
            let top = d.leg_length()
                + d.pelvis_height_m
                + d.lumbar_length_m
                + d.thoracic_length_m
                + d.neck_length_m
                + d.head_length_m;
            assert!((top - h).abs() < 1e-12);
        }
    }

    #[test]
    fn segment_masses_and_com() {
        let b = Body::new(1.75, Sex::Male, Some(70.0)).unwrap();
        assert_eq!(b.segments().len(), 15);
        assert!((b.total_mass() - 70.0).abs() < 0.35);
        let d = serde_json::to_string(b.dimensions()).unwrap();
        let back: BodyDimensions = serde_json::from_str(&d).unwrap();
        assert_eq!(back.sex, b.dimensions().sex);
        assert!((back.thigh_length_m - b.dimensions().thigh_length_m).abs() < 1e-12);
        assert!((back.shoulder_width_m - b.dimensions().shoulder_width_m).abs() < 1e-12);
    }
}
