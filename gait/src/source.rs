//! The gait source trait: whole-body keyframes F_r(φ), F_l(φ) of a subject at a walking
//! speed, with angular velocities and accelerations.
//!
//! # Channels and conventions
//!
//! A keyframe holds [`CHANNEL_COUNT`] = 42 channels: the 39 joint angles of `dhm` (its
//! [`Dof`] order, its sign conventions: positive is flexion, abduction, internal rotation,
//! dorsiflexion, …) and three pelvis angles relative to the walking direction:
//!
//! * [`Channel::PelvisTilt`]: pitch, positive = anterior tilt (the pelvis's top forward);
//! * [`Channel::PelvisObliquity`]: roll, positive = the left side up;
//! * [`Channel::PelvisRotation`]: yaw offset from the heading, positive = turned left
//!   (the right side forward).
//!
//! The pelvis orientation in the world is `Rz(heading + rotation) · Ry(tilt) · Rx(obliquity)`
//! (intrinsic Z-Y-X, as [`dhm::Pose::set_root_euler_zyx`]).
//!
//! Radians; velocities and accelerations are derivatives with respect to the **step phase**
//! φ (radians per unit φ and per unit φ²): divide by the step duration T (and T²) for rad/s
//! (and rad/s²), see [`Keyframe::velocity_per_second`].
//!
//! # Phase
//!
//! One step is half a gait cycle. For [`Side::Right`] (F_r, the right leg swinging) φ = 0 is
//! the initial contact of the left (stance) heel and φ = 1 the initial contact of the right
//! heel; F_l the other way round. So F_r(1) and F_l(0) are the same instant, and so are
//! F_l(1) and F_r(0).

use dhm::{Dof, Pose, Side, JOINT_DOF_COUNT};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Number of keyframe channels: 39 joint angles + pelvis tilt, obliquity, rotation.
pub const CHANNEL_COUNT: usize = JOINT_DOF_COUNT + 3;

/// Walking speed classes (those of Schwartz et al. 2008).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Speed {
    /// Very slow.
    VerySlow,
    /// Slow.
    Slow,
    /// Free (self-selected, comfortable).
    Free,
    /// Fast.
    Fast,
    /// Very fast.
    VeryFast,
}

impl Speed {
    /// The five classes, slowest first.
    pub const ALL: [Speed; 5] =
        [Speed::VerySlow, Speed::Slow, Speed::Free, Speed::Fast, Speed::VeryFast];

    /// The name used in files (`"VerySlow"`, …, `"VeryFast"`).
    pub fn name(self) -> &'static str {
        match self {
            Speed::VerySlow => "VerySlow",
            Speed::Slow => "Slow",
            Speed::Free => "Free",
            Speed::Fast => "Fast",
            Speed::VeryFast => "VeryFast",
        }
    }

    /// Parses a [`name`](Self::name), case-insensitively, also with `_`, `-` or a space.
    ///
    /// ```
    /// assert_eq!(gait::Speed::from_name("very-slow"), Some(gait::Speed::VerySlow));
    /// assert_eq!(gait::Speed::from_name("free"), Some(gait::Speed::Free));
    /// ```
    pub fn from_name(name: &str) -> Option<Speed> {
        let key: String =
            name.chars().filter(|c| !matches!(c, '_' | '-' | ' ')).collect::<String>();
        Speed::ALL.into_iter().find(|s| s.name().eq_ignore_ascii_case(&key))
    }
}

/// One keyframe channel: a joint DOF or a pelvis angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// A joint angle of `dhm`.
    Joint(Dof),
    /// Pelvis pitch, anterior tilt positive.
    PelvisTilt,
    /// Pelvis roll, left side up positive.
    PelvisObliquity,
    /// Pelvis yaw relative to the heading, turned left positive.
    PelvisRotation,
}

impl Channel {
    /// Index into the keyframe arrays: the DOF index for joints, 39, 40, 41 for the pelvis.
    pub fn index(self) -> usize {
        match self {
            Channel::Joint(d) => d.index(),
            Channel::PelvisTilt => JOINT_DOF_COUNT,
            Channel::PelvisObliquity => JOINT_DOF_COUNT + 1,
            Channel::PelvisRotation => JOINT_DOF_COUNT + 2,
        }
    }

    /// The channel with this index.
    pub fn from_index(i: usize) -> Option<Channel> {
        match i {
            _ if i < JOINT_DOF_COUNT => Dof::from_index(i).map(Channel::Joint),
            _ if i == JOINT_DOF_COUNT => Some(Channel::PelvisTilt),
            _ if i == JOINT_DOF_COUNT + 1 => Some(Channel::PelvisObliquity),
            _ if i == JOINT_DOF_COUNT + 2 => Some(Channel::PelvisRotation),
            _ => None,
        }
    }

    /// Name used in files: the DOF name (`"hip_r_flexion"`) or `"pelvis_tilt"`,
    /// `"pelvis_obliquity"`, `"pelvis_rotation"`.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Joint(d) => d.name(),
            Channel::PelvisTilt => "pelvis_tilt",
            Channel::PelvisObliquity => "pelvis_obliquity",
            Channel::PelvisRotation => "pelvis_rotation",
        }
    }

    /// Looks a channel up by [`name`](Self::name).
    ///
    /// ```
    /// use gait::Channel;
    /// assert_eq!(Channel::from_name("pelvis_tilt"), Some(Channel::PelvisTilt));
    /// assert_eq!(Channel::from_name("knee_l_flexion"), Some(Channel::Joint(dhm::Dof::LeftKneeFlexion)));
    /// ```
    pub fn from_name(name: &str) -> Option<Channel> {
        match name {
            "pelvis_tilt" => Some(Channel::PelvisTilt),
            "pelvis_obliquity" => Some(Channel::PelvisObliquity),
            "pelvis_rotation" => Some(Channel::PelvisRotation),
            _ => Dof::from_name(name).map(Channel::Joint),
        }
    }

    /// All channels in index order.
    pub fn all() -> impl Iterator<Item = Channel> {
        (0..CHANNEL_COUNT).filter_map(Channel::from_index)
    }
}

/// A whole-body keyframe at step phase `phase`: angle, angular velocity and angular
/// acceleration of every channel (radians, per unit phase, per unit phase²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keyframe {
    /// Step phase φ ∈ [0, 1].
    pub phase: f64,
    /// Angles, radians, indexed by [`Channel::index`].
    pub angle: [f64; CHANNEL_COUNT],
    /// dθ/dφ, radians per unit phase.
    pub velocity: [f64; CHANNEL_COUNT],
    /// d²θ/dφ², radians per unit phase².
    pub acceleration: [f64; CHANNEL_COUNT],
}

impl Keyframe {
    /// A keyframe with every channel zero.
    pub fn zero(phase: f64) -> Keyframe {
        Keyframe {
            phase,
            angle: [0.0; CHANNEL_COUNT],
            velocity: [0.0; CHANNEL_COUNT],
            acceleration: [0.0; CHANNEL_COUNT],
        }
    }

    /// Angle of one channel, radians.
    pub fn get(&self, channel: Channel) -> f64 {
        self.angle[channel.index()]
    }

    /// Angle of one joint DOF, radians.
    pub fn joint(&self, dof: Dof) -> f64 {
        self.angle[dof.index()]
    }

    /// Pelvis (tilt, obliquity, rotation), radians.
    pub fn pelvis(&self) -> (f64, f64, f64) {
        let i = JOINT_DOF_COUNT;
        (self.angle[i], self.angle[i + 1], self.angle[i + 2])
    }

    /// Angular velocity of a channel in rad/s for a step lasting `step_duration` seconds.
    pub fn velocity_per_second(&self, channel: Channel, step_duration: f64) -> f64 {
        self.velocity[channel.index()] / step_duration
    }

    /// Angular acceleration of a channel in rad/s² for a step of `step_duration` seconds.
    pub fn acceleration_per_second(&self, channel: Channel, step_duration: f64) -> f64 {
        self.acceleration[channel.index()] / (step_duration * step_duration)
    }

    /// Sets the joint angles of `pose` and its root orientation for `heading` (radians,
    /// left of +X); the root position is left as it is.
    pub fn apply_to(&self, pose: &mut Pose, heading: f64) {
        pose.angles.copy_from_slice(&self.angle[..JOINT_DOF_COUNT]);
        let (tilt, obliquity, rotation) = self.pelvis();
        pose.set_root_euler_zyx(heading + rotation, tilt, obliquity);
    }
}

/// Timing of a gait: how long a step lasts for a given step length.
///
/// Cadence follows the **walk ratio** (step length / cadence, Sekiya & Nagasaki 1998), which
/// stays nearly constant for an individual across walking speeds; it is scaled between
/// bodies by dynamic similarity, ∝ (leg length)^1.5.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaitTiming {
    /// Walk ratio of the reference subject, metres per (steps per minute).
    pub walk_ratio_m_per_step_per_min: f64,
    /// Leg length (hip-joint-centre height when standing) of the reference subject, m.
    pub reference_leg_length_m: f64,
}

impl GaitTiming {
    /// Duration of one step, s, for a step of `step_length` metres by a body whose standing
    /// hip height is `leg_length` metres.
    ///
    /// ```
    /// let t = gait::GaitTiming { walk_ratio_m_per_step_per_min: 0.0064, reference_leg_length_m: 0.85 };
    /// let d = t.step_duration(0.65, 0.85);
    /// assert!((d - 60.0 * 0.0064 / 0.65).abs() < 1e-12);
    /// ```
    pub fn step_duration(&self, step_length: f64, leg_length: f64) -> f64 {
        let ratio = self.walk_ratio_m_per_step_per_min
            * (leg_length / self.reference_leg_length_m).powf(1.5);
        // cadence (steps/min) = step_length / ratio; duration = 60 / cadence
        60.0 * ratio / step_length
    }
}

/// A source of gait keyframes: the seam through which another gait database can be plugged
/// into the walker.
pub trait GaitSource {
    /// The speeds this source has keyframes for.
    fn speeds(&self) -> Vec<Speed>;

    /// The keyframe F_swing(φ) at `speed` (see the module docs for phase and channels).
    ///
    /// # Errors
    /// [`Error::MissingSpeed`] for a speed the source lacks, [`Error::InvalidPhase`] for a
    /// phase outside [0, 1] or NaN.
    fn keyframe(&self, speed: Speed, swing: Side, phase: f64) -> Result<Keyframe>;

    /// The timing (walk ratio) of the gait at `speed`.
    ///
    /// # Errors
    /// [`Error::MissingSpeed`].
    fn timing(&self, speed: Speed) -> Result<GaitTiming>;
}

/// Checks a phase argument.
pub(crate) fn check_phase(phase: f64) -> Result<()> {
    if (0.0..=1.0).contains(&phase) {
        Ok(())
    } else {
        Err(Error::InvalidPhase { phase })
    }
}
