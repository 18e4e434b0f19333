//! The joint table: joints in topological order with parent indices, the 39 joint degrees of
//! freedom (plus the root's 6 = 45), their rotation axes, sign conventions, order of rotations
//! and default limits.
//!
//! Frame conventions (see the crate README for the full table): metres, Z up, right-handed;
//! in the rest pose the body stands upright facing +X with its left side towards +Y, arms
//! hanging at the sides with the palms facing the thighs (forearm in the neutral, thumb-forward
//! position). Every joint frame is parallel to the world frame in the rest pose, so a joint's
//! rotation axes are simply X (forward), Y (left) and Z (up) of its parent's frame, rotated by
//! the joint's earlier rotations (intrinsic order, the order in which [`Joint::dofs`] lists
//! them).

use std::f64::consts::PI;

/// Number of joints (the pelvis root included).
pub const JOINT_COUNT: usize = 19;
/// Number of joint-angle degrees of freedom (the root's 6 excluded).
pub const JOINT_DOF_COUNT: usize = 39;
/// Degrees of freedom of the root (pelvis): 3 translations and 3 rotations.
pub const ROOT_DOF_COUNT: usize = 6;
/// Total degrees of freedom of the model: 6 + 39 = 45.
pub const DOF_COUNT: usize = ROOT_DOF_COUNT + JOINT_DOF_COUNT;

/// Body side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Side {
    /// The right side (towards −Y in the rest pose).
    Right,
    /// The left side (towards +Y in the rest pose).
    Left,
}

impl Side {
    /// The other side.
    ///
    /// ```
    /// assert_eq!(dhm::Side::Left.opposite(), dhm::Side::Right);
    /// ```
    pub const fn opposite(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }

    /// +1 for the left side, −1 for the right: the sign of the side's lateral (Y) direction.
    pub const fn lateral_sign(self) -> f64 {
        match self {
            Side::Right => -1.0,
            Side::Left => 1.0,
        }
    }

    /// 0 for right, 1 for left (for arrays indexed by side).
    pub const fn index(self) -> usize {
        match self {
            Side::Right => 0,
            Side::Left => 1,
        }
    }
}

/// A rotation axis of a joint frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Forward (anterior) axis: rotations in the frontal plane (abduction, lateral bending,
    /// inversion, wrist flexion).
    X,
    /// Left (mediolateral) axis: rotations in the sagittal plane (flexion/extension,
    /// dorsiflexion, ulnar deviation).
    Y,
    /// Up (longitudinal) axis: rotations in the transverse plane (axial rotation, pronation).
    Z,
}

impl Axis {
    /// The axis as a unit vector of its joint frame.
    pub const fn unit(self) -> glam::DVec3 {
        match self {
            Axis::X => glam::DVec3::X,
            Axis::Y => glam::DVec3::Y,
            Axis::Z => glam::DVec3::Z,
        }
    }
}

/// A joint of the skeleton. The discriminant is the joint's index in the flat, topologically
/// ordered joint array (every parent comes before its children).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Joint {
    /// Root: midpoint of the two hip joint centres. Free: 3 translations + 3 rotations.
    Pelvis = 0,
    /// L5/S1, the lumbosacral joint (the whole lumbar spine lumped): 3 DOF.
    Lumbar,
    /// T12/L1, the thoracolumbar joint (the thoracic spine lumped): 3 DOF.
    Thoracic,
    /// C7/T1, the lower cervical spine (C2–C7 lumped): 3 DOF.
    Neck,
    /// C1, the upper cervical joints (C0–C2 lumped): 2 DOF.
    Head,
    /// Right glenohumeral joint (shoulder girdle lumped): 3 DOF.
    RightShoulder,
    /// Right elbow with the radioulnar joints: flexion + pronation, 2 DOF.
    RightElbow,
    /// Right wrist: 2 DOF.
    RightWrist,
    /// Left glenohumeral joint: 3 DOF.
    LeftShoulder,
    /// Left elbow: 2 DOF.
    LeftElbow,
    /// Left wrist: 2 DOF.
    LeftWrist,
    /// Right hip joint centre: 3 DOF.
    RightHip,
    /// Right knee: 1 DOF.
    RightKnee,
    /// Right ankle (talocrural + subtalar lumped): 2 DOF.
    RightAnkle,
    /// Right toes (metatarsophalangeal joints): 1 DOF.
    RightToe,
    /// Left hip joint centre: 3 DOF.
    LeftHip,
    /// Left knee: 1 DOF.
    LeftKnee,
    /// Left ankle: 2 DOF.
    LeftAnkle,
    /// Left toes: 1 DOF.
    LeftToe,
}

struct JointSpec {
    name: &'static str,
    parent: Option<Joint>,
    first_dof: usize,
    dof_count: usize,
    side: Option<Side>,
}

const fn js(
    name: &'static str,
    parent: Option<Joint>,
    first_dof: usize,
    dof_count: usize,
    side: Option<Side>,
) -> JointSpec {
    JointSpec { name, parent, first_dof, dof_count, side }
}

const R: Option<Side> = Some(Side::Right);
const L: Option<Side> = Some(Side::Left);

static JOINT_SPECS: [JointSpec; JOINT_COUNT] = [
    js("pelvis", None, 0, 0, None),
    js("lumbar", Some(Joint::Pelvis), 0, 3, None),
    js("thoracic", Some(Joint::Lumbar), 3, 3, None),
    js("neck", Some(Joint::Thoracic), 6, 3, None),
    js("head", Some(Joint::Neck), 9, 2, None),
    js("shoulder_r", Some(Joint::Thoracic), 11, 3, R),
    js("elbow_r", Some(Joint::RightShoulder), 14, 2, R),
    js("wrist_r", Some(Joint::RightElbow), 16, 2, R),
    js("shoulder_l", Some(Joint::Thoracic), 18, 3, L),
    js("elbow_l", Some(Joint::LeftShoulder), 21, 2, L),
    js("wrist_l", Some(Joint::LeftElbow), 23, 2, L),
    js("hip_r", Some(Joint::Pelvis), 25, 3, R),
    js("knee_r", Some(Joint::RightHip), 28, 1, R),
    js("ankle_r", Some(Joint::RightKnee), 29, 2, R),
    js("toe_r", Some(Joint::RightAnkle), 31, 1, R),
    js("hip_l", Some(Joint::Pelvis), 32, 3, L),
    js("knee_l", Some(Joint::LeftHip), 35, 1, L),
    js("ankle_l", Some(Joint::LeftKnee), 36, 2, L),
    js("toe_l", Some(Joint::LeftAnkle), 38, 1, L),
];

impl Joint {
    /// All joints in topological order (index order).
    pub const ALL: [Joint; JOINT_COUNT] = [
        Joint::Pelvis,
        Joint::Lumbar,
        Joint::Thoracic,
        Joint::Neck,
        Joint::Head,
        Joint::RightShoulder,
        Joint::RightElbow,
        Joint::RightWrist,
        Joint::LeftShoulder,
        Joint::LeftElbow,
        Joint::LeftWrist,
        Joint::RightHip,
        Joint::RightKnee,
        Joint::RightAnkle,
        Joint::RightToe,
        Joint::LeftHip,
        Joint::LeftKnee,
        Joint::LeftAnkle,
        Joint::LeftToe,
    ];

    /// Index in the flat joint array (0 = pelvis).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The joint with this index, if any.
    pub fn from_index(index: usize) -> Option<Joint> {
        Joint::ALL.get(index).copied()
    }

    /// Lower-case name, also used as the BVH joint name (`"hip_r"`, `"knee_l"`, ...).
    pub fn name(self) -> &'static str {
        JOINT_SPECS[self.index()].name
    }

    /// Looks a joint up by its [`name`](Joint::name).
    ///
    /// ```
    /// assert_eq!(dhm::Joint::from_name("knee_l"), Some(dhm::Joint::LeftKnee));
    /// ```
    pub fn from_name(name: &str) -> Option<Joint> {
        Joint::ALL.iter().copied().find(|j| j.name() == name)
    }

    /// Parent joint; `None` for the pelvis root.
    pub fn parent(self) -> Option<Joint> {
        JOINT_SPECS[self.index()].parent
    }

    /// Side of a limb joint; `None` for the pelvis, spine, neck and head.
    pub fn side(self) -> Option<Side> {
        JOINT_SPECS[self.index()].side
    }

    /// The joint's degrees of freedom, in its order of rotations: the joint's local rotation
    /// is the product `R(dofs[0]) · R(dofs[1]) · ...` (intrinsic rotations, the first about the
    /// parent-fixed axis). Empty for the pelvis, whose 6 DOF live in
    /// [`Pose::root_position`](crate::Pose::root_position) and
    /// [`Pose::root_orientation`](crate::Pose::root_orientation).
    pub fn dofs(self) -> &'static [Dof] {
        let s = &JOINT_SPECS[self.index()];
        &Dof::ALL[s.first_dof..s.first_dof + s.dof_count]
    }

    /// Hip joint of a side.
    pub const fn hip(side: Side) -> Joint {
        match side {
            Side::Right => Joint::RightHip,
            Side::Left => Joint::LeftHip,
        }
    }
    /// Knee joint of a side.
    pub const fn knee(side: Side) -> Joint {
        match side {
            Side::Right => Joint::RightKnee,
            Side::Left => Joint::LeftKnee,
        }
    }
    /// Ankle joint of a side.
    pub const fn ankle(side: Side) -> Joint {
        match side {
            Side::Right => Joint::RightAnkle,
            Side::Left => Joint::LeftAnkle,
        }
    }
    /// Toe (metatarsophalangeal) joint of a side.
    pub const fn toe(side: Side) -> Joint {
        match side {
            Side::Right => Joint::RightToe,
            Side::Left => Joint::LeftToe,
        }
    }
    /// Shoulder joint of a side.
    pub const fn shoulder(side: Side) -> Joint {
        match side {
            Side::Right => Joint::RightShoulder,
            Side::Left => Joint::LeftShoulder,
        }
    }
    /// Elbow joint of a side.
    pub const fn elbow(side: Side) -> Joint {
        match side {
            Side::Right => Joint::RightElbow,
            Side::Left => Joint::LeftElbow,
        }
    }
    /// Wrist joint of a side.
    pub const fn wrist(side: Side) -> Joint {
        match side {
            Side::Right => Joint::RightWrist,
            Side::Left => Joint::LeftWrist,
        }
    }
}

/// Minimum and maximum of one joint angle, radians, `min <= max`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointLimits {
    /// Lower limit (radians).
    pub min_rad: f64,
    /// Upper limit (radians).
    pub max_rad: f64,
}

impl JointLimits {
    /// Limits from degrees.
    ///
    /// ```
    /// let l = dhm::JointLimits::from_degrees(0.0, 135.0);
    /// assert!((l.max_rad - 135f64.to_radians()).abs() < 1e-12);
    /// ```
    pub fn from_degrees(min_deg: f64, max_deg: f64) -> JointLimits {
        JointLimits { min_rad: min_deg.to_radians(), max_rad: max_deg.to_radians() }
    }

    /// `value` clamped into `[min, max]`; NaN stays NaN.
    pub fn clamp(&self, value: f64) -> f64 {
        value.max(self.min_rad).min(self.max_rad)
    }

    /// Whether `min <= value <= max` (false for NaN).
    pub fn contains(&self, value: f64) -> bool {
        value >= self.min_rad && value <= self.max_rad
    }

    /// Whether the limits are finite, ordered and narrower than a full turn.
    pub fn is_valid(&self) -> bool {
        self.min_rad.is_finite()
            && self.max_rad.is_finite()
            && self.min_rad <= self.max_rad
            && self.max_rad - self.min_rad < 2.0 * PI
    }
}

/// Static description of one degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofSpec {
    /// Name, `"<joint>_<motion>"`, e.g. `"hip_r_flexion"`.
    pub name: &'static str,
    /// Joint it belongs to.
    pub joint: Joint,
    /// Rotation axis in the joint frame (after the joint's earlier rotations).
    pub axis: Axis,
    /// The rotation about `+axis` is `sign × angle`; the sign makes the positive angle the
    /// named anatomical motion on both sides (flexion, abduction, internal rotation, ...).
    pub sign: f64,
    /// Default lower limit, degrees.
    pub min_deg: f64,
    /// Default upper limit, degrees.
    pub max_deg: f64,
}

macro_rules! dof_table {
    ($( $variant:ident = $name:literal, $joint:ident, $axis:ident, $sign:expr, $min:expr, $max:expr, $doc:literal; )*) => {
        /// One of the 39 joint-angle degrees of freedom. The discriminant is the index into
        /// [`Pose::angles`](crate::Pose::angles). Positive angles are the first named motion
        /// (e.g. flexion, abduction, internal rotation); see [`DofSpec`] and the README table.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[repr(u8)]
        pub enum Dof {
            $( #[doc = concat!("`", $name, "`: ", $doc)] $variant, )*
        }

        static DOF_SPECS: [DofSpec; JOINT_DOF_COUNT] = [
            $( DofSpec { name: $name, joint: Joint::$joint, axis: Axis::$axis, sign: $sign,
                         min_deg: $min, max_deg: $max }, )*
        ];

        impl Dof {
            /// All joint DOFs in index order.
            pub const ALL: [Dof; JOINT_DOF_COUNT] = [ $( Dof::$variant, )* ];
        }
    };
}

dof_table! {
    LumbarFlexion = "lumbar_flexion", Lumbar, Y, 1.0, -35.0, 60.0, "forward bending (+) / extension (−)";
    LumbarLateralBending = "lumbar_lateral_bending", Lumbar, X, 1.0, -20.0, 20.0, "bending to the right (+) / left (−)";
    LumbarRotation = "lumbar_rotation", Lumbar, Z, 1.0, -5.0, 5.0, "axial rotation to the left (+) / right (−)";
    ThoracicFlexion = "thoracic_flexion", Thoracic, Y, 1.0, -25.0, 45.0, "forward bending (+) / extension (−)";
    ThoracicLateralBending = "thoracic_lateral_bending", Thoracic, X, 1.0, -20.0, 20.0, "bending to the right (+) / left (−)";
    ThoracicRotation = "thoracic_rotation", Thoracic, Z, 1.0, -35.0, 35.0, "axial rotation to the left (+) / right (−)";
    NeckFlexion = "neck_flexion", Neck, Y, 1.0, -45.0, 25.0, "flexion (+) / extension (−) of C2–C7";
    NeckLateralBending = "neck_lateral_bending", Neck, X, 1.0, -35.0, 35.0, "bending to the right (+) / left (−)";
    NeckRotation = "neck_rotation", Neck, Z, 1.0, -10.0, 10.0, "axial rotation to the left (+) / right (−) of C2–C7";
    HeadFlexion = "head_flexion", Head, Y, 1.0, -30.0, 15.0, "nodding forward (+) / backward (−) at C0–C2";
    HeadRotation = "head_rotation", Head, Z, 1.0, -40.0, 40.0, "turning to the left (+) / right (−) at C1–C2";
    RightShoulderFlexion = "shoulder_r_flexion", RightShoulder, Y, -1.0, -60.0, 180.0, "arm forward (+) / backward (−)";
    RightShoulderAbduction = "shoulder_r_abduction", RightShoulder, X, -1.0, -30.0, 180.0, "arm out to the side (+) / across the body (−)";
    RightShoulderRotation = "shoulder_r_rotation", RightShoulder, Z, 1.0, -90.0, 70.0, "internal (+) / external (−) rotation";
    RightElbowFlexion = "elbow_r_flexion", RightElbow, Y, -1.0, 0.0, 150.0, "flexion (+)";
    RightElbowPronation = "elbow_r_pronation", RightElbow, Z, 1.0, -80.0, 80.0, "pronation (+) / supination (−) of the forearm from neutral";
    RightWristFlexion = "wrist_r_flexion", RightWrist, X, 1.0, -70.0, 80.0, "palmar flexion (+) / extension (−)";
    RightWristDeviation = "wrist_r_deviation", RightWrist, Y, 1.0, -20.0, 30.0, "ulnar (+) / radial (−) deviation";
    LeftShoulderFlexion = "shoulder_l_flexion", LeftShoulder, Y, -1.0, -60.0, 180.0, "arm forward (+) / backward (−)";
    LeftShoulderAbduction = "shoulder_l_abduction", LeftShoulder, X, 1.0, -30.0, 180.0, "arm out to the side (+) / across the body (−)";
    LeftShoulderRotation = "shoulder_l_rotation", LeftShoulder, Z, -1.0, -90.0, 70.0, "internal (+) / external (−) rotation";
    LeftElbowFlexion = "elbow_l_flexion", LeftElbow, Y, -1.0, 0.0, 150.0, "flexion (+)";
    LeftElbowPronation = "elbow_l_pronation", LeftElbow, Z, -1.0, -80.0, 80.0, "pronation (+) / supination (−) of the forearm from neutral";
    LeftWristFlexion = "wrist_l_flexion", LeftWrist, X, -1.0, -70.0, 80.0, "palmar flexion (+) / extension (−)";
    LeftWristDeviation = "wrist_l_deviation", LeftWrist, Y, 1.0, -20.0, 30.0, "ulnar (+) / radial (−) deviation";
    RightHipFlexion = "hip_r_flexion", RightHip, Y, -1.0, -30.0, 120.0, "flexion (+, thigh forward) / extension (−)";
    RightHipAbduction = "hip_r_abduction", RightHip, X, -1.0, -30.0, 45.0, "abduction (+) / adduction (−)";
    RightHipRotation = "hip_r_rotation", RightHip, Z, 1.0, -45.0, 45.0, "internal (+) / external (−) rotation";
    RightKneeFlexion = "knee_r_flexion", RightKnee, Y, 1.0, 0.0, 135.0, "flexion (+, shank backward)";
    RightAnkleDorsiflexion = "ankle_r_dorsiflexion", RightAnkle, Y, -1.0, -50.0, 20.0, "dorsiflexion (+, toes up) / plantarflexion (−)";
    RightAnkleInversion = "ankle_r_inversion", RightAnkle, X, 1.0, -15.0, 35.0, "inversion (+, sole inwards) / eversion (−)";
    RightToeExtension = "toe_r_extension", RightToe, Y, -1.0, -45.0, 70.0, "extension (+, toes up) / flexion (−)";
    LeftHipFlexion = "hip_l_flexion", LeftHip, Y, -1.0, -30.0, 120.0, "flexion (+, thigh forward) / extension (−)";
    LeftHipAbduction = "hip_l_abduction", LeftHip, X, 1.0, -30.0, 45.0, "abduction (+) / adduction (−)";
    LeftHipRotation = "hip_l_rotation", LeftHip, Z, -1.0, -45.0, 45.0, "internal (+) / external (−) rotation";
    LeftKneeFlexion = "knee_l_flexion", LeftKnee, Y, 1.0, 0.0, 135.0, "flexion (+, shank backward)";
    LeftAnkleDorsiflexion = "ankle_l_dorsiflexion", LeftAnkle, Y, -1.0, -50.0, 20.0, "dorsiflexion (+, toes up) / plantarflexion (−)";
    LeftAnkleInversion = "ankle_l_inversion", LeftAnkle, X, -1.0, -15.0, 35.0, "inversion (+, sole inwards) / eversion (−)";
    LeftToeExtension = "toe_l_extension", LeftToe, Y, -1.0, -45.0, 70.0, "extension (+, toes up) / flexion (−)";
}

impl Dof {
    /// Index into [`Pose::angles`](crate::Pose::angles) (0..39).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The DOF with this index, if any.
    pub fn from_index(index: usize) -> Option<Dof> {
        Dof::ALL.get(index).copied()
    }

    /// Static description: name, joint, axis, sign, default limits.
    pub fn spec(self) -> &'static DofSpec {
        &DOF_SPECS[self.index()]
    }

    /// Name, e.g. `"knee_r_flexion"`.
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// Looks a DOF up by name.
    ///
    /// ```
    /// use dhm::Dof;
    /// assert_eq!(Dof::from_name("hip_l_flexion"), Some(Dof::LeftHipFlexion));
    /// assert_eq!(Dof::from_name("tail_wag"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Dof> {
        Dof::ALL.iter().copied().find(|d| d.name() == name)
    }

    /// The joint this DOF belongs to.
    pub fn joint(self) -> Joint {
        self.spec().joint
    }

    /// Rotation axis in the joint frame.
    pub fn axis(self) -> Axis {
        self.spec().axis
    }

    /// Sign: the rotation about `+axis` is `sign × angle`.
    pub fn sign(self) -> f64 {
        self.spec().sign
    }

    /// Default limits (radians), from the sources in the README table.
    pub fn default_limits(self) -> JointLimits {
        let s = self.spec();
        JointLimits::from_degrees(s.min_deg, s.max_deg)
    }

    /// The same DOF on the other side; spine, neck and head DOFs map to themselves.
    ///
    /// ```
    /// use dhm::Dof;
    /// assert_eq!(Dof::RightKneeFlexion.mirror(), Dof::LeftKneeFlexion);
    /// assert_eq!(Dof::NeckRotation.mirror(), Dof::NeckRotation);
    /// ```
    pub fn mirror(self) -> Dof {
        let i = self.index();
        let m = match i {
            11..=17 => i + 7,
            18..=24 => i - 7,
            25..=31 => i + 7,
            32..=38 => i - 7,
            _ => i,
        };
        Dof::ALL[m]
    }
}

/// The seven DOFs of one leg, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LegDofs {
    /// Hip flexion (+) / extension.
    pub hip_flexion: Dof,
    /// Hip abduction (+) / adduction.
    pub hip_abduction: Dof,
    /// Hip internal (+) / external rotation.
    pub hip_rotation: Dof,
    /// Knee flexion.
    pub knee_flexion: Dof,
    /// Ankle dorsiflexion (+) / plantarflexion.
    pub ankle_dorsiflexion: Dof,
    /// Ankle inversion (+) / eversion.
    pub ankle_inversion: Dof,
    /// Toe extension (+) / flexion.
    pub toe_extension: Dof,
}

impl LegDofs {
    /// The leg DOFs of `side`.
    ///
    /// ```
    /// let leg = dhm::LegDofs::of(dhm::Side::Right);
    /// assert_eq!(leg.knee_flexion, dhm::Dof::RightKneeFlexion);
    /// ```
    pub const fn of(side: Side) -> LegDofs {
        match side {
            Side::Right => LegDofs {
                hip_flexion: Dof::RightHipFlexion,
                hip_abduction: Dof::RightHipAbduction,
                hip_rotation: Dof::RightHipRotation,
                knee_flexion: Dof::RightKneeFlexion,
                ankle_dorsiflexion: Dof::RightAnkleDorsiflexion,
                ankle_inversion: Dof::RightAnkleInversion,
                toe_extension: Dof::RightToeExtension,
            },
            Side::Left => LegDofs {
                hip_flexion: Dof::LeftHipFlexion,
                hip_abduction: Dof::LeftHipAbduction,
                hip_rotation: Dof::LeftHipRotation,
                knee_flexion: Dof::LeftKneeFlexion,
                ankle_dorsiflexion: Dof::LeftAnkleDorsiflexion,
                ankle_inversion: Dof::LeftAnkleInversion,
                toe_extension: Dof::LeftToeExtension,
            },
        }
    }

    /// The six DOFs of the leg chain that IK and the stance splines move: hip flexion,
    /// abduction, rotation, knee, ankle dorsiflexion and inversion (the toe excluded).
    pub const fn chain(&self) -> [Dof; 6] {
        [
            self.hip_flexion,
            self.hip_abduction,
            self.hip_rotation,
            self.knee_flexion,
            self.ankle_dorsiflexion,
            self.ankle_inversion,
        ]
    }

    /// The seven DOFs in index order (hip flexion, abduction, rotation, knee, ankle ×2, toe).
    pub const fn all(&self) -> [Dof; 7] {
        [
            self.hip_flexion,
            self.hip_abduction,
            self.hip_rotation,
            self.knee_flexion,
            self.ankle_dorsiflexion,
            self.ankle_inversion,
            self.toe_extension,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_add_up_to_45() {
        let joint_dofs: usize = Joint::ALL.iter().map(|j| j.dofs().len()).sum();
        assert_eq!(joint_dofs, JOINT_DOF_COUNT);
        assert_eq!(DOF_COUNT, 45);
    }

    #[test]
    fn table_is_consistent() {
        for (i, j) in Joint::ALL.iter().enumerate() {
            assert_eq!(j.index(), i);
            if let Some(p) = j.parent() {
                assert!(p.index() < i, "parent after child: {}", j.name());
            }
            for d in j.dofs() {
                assert_eq!(d.joint(), *j, "{}", d.name());
                assert!(d.name().starts_with(j.name()), "{}", d.name());
            }
        }
        for (i, d) in Dof::ALL.iter().enumerate() {
            assert_eq!(d.index(), i);
            assert!(d.default_limits().is_valid());
            assert!(d.default_limits().contains(0.0), "rest pose outside limits: {}", d.name());
            assert_eq!(d.mirror().mirror(), *d);
            assert_eq!(d.mirror().default_limits(), d.default_limits());
            assert_eq!(d.mirror().axis(), d.axis());
            assert_eq!(Dof::from_name(d.name()), Some(*d));
        }
    }
}
