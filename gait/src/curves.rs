//! SPEC B4: the step's curves.
//!
//! (a) The stance leg's hip (3), knee and ankle (2) angles: a C2 cubic spline θ_st(φ)
//! through the current posture F_s (φ = 0), the keyframes F_{r,l}(0.4, 0.5, 0.6) and the
//! target posture F_t (φ = 1), its end slopes the keyframes' angular velocities. The stance
//! hip's internal/external rotation is then set so the planted foot keeps its yaw while the
//! pelvis turns over it: with the heading advancing by θ_turn / n_φ a frame, the rotation
//! grows by that much a frame (SPEC B5), plus what the keyframes' own pelvis rotation asks;
//! it eases into F_t's over the second half of the step.
//!
//! (b) The swing ankle's world path f_a^W(φ): its height a natural cubic spline through the
//! current height h_0, the keyframes' ankle heights above the floor at φ = 0.2, 0.4, 0.8,
//! 0.9 and the target's h_1; its horizontal position linear from x_as to x_at.
//!
//! (c) The stance leg simulated over the step: per frame the pelvis orientation (heading
//! turning linearly by θ_turn, plus the keyframes' tilt, obliquity and rotation), the stance
//! angles from (a), the foot rolling over heel and toes, the pelvis placed on the stance foot
//! (so it rises and falls with the stance leg); f_a^W carried into that pelvis frame, f_a^P.
//! The horizontal path is linear in φ as in SPEC B4, or, with [`SwingPath::Keyframes`],
//! advances as the keyframes' ankle does.
//!
//! Channels that no spline drives (trunk, arms, the swing leg's hip rotation and foot) follow
//! the keyframes, offset to start at F_s and end at F_t: `key(φ) + (1 − s)·(F_s − key(0)) +
//! s·(F_t − key(1))`, s a smoothstep of φ.

use dhm::{Pose, Side, Skeleton, JOINT_DOF_COUNT};
use glam::{DVec2, DVec3};

use crate::body_gait::{BodyGait, ANKLE_KEY_PHASES, FRAMES_PER_STEP};
use crate::error::Result;
use crate::kinematics::StanceContact;
use crate::kinematics::{leg_points_of, pin_foot_yaw, place_stance, stance_dofs, wrap_angle};
use crate::source::{Channel, Keyframe, CHANNEL_COUNT};
use crate::spline::{smoothstep, CubicSpline};
use crate::terrain::RISER_MIN;

/// Over a step down a riser the swing ankle's horizontal path ends at this phase: the
/// foot is over its tread for the last 15 % of the step (≈ 0.1 s) and comes straight down
/// onto it (stair descent: the foot is placed from above, forefoot first, McFadyen & Winter
/// 1988).
const DESCENT_ARRIVAL: f64 = 0.85;

/// Everything B4 hands to B5.
#[derive(Debug, Clone)]
pub(crate) struct StepCurves {
    /// Per frame i = 1..=n_φ: the pose with pelvis and stance leg set.
    pub stance_frames: Vec<Pose>,
    /// Per frame: the swing ankle target in the pelvis frame, f_a^P.
    pub ankle_in_pelvis: Vec<DVec3>,
    /// Per frame: the floor height under the swing foot's path, m.
    pub swing_floor: Vec<f64>,
    /// The swing toes' extension in F_s.
    pub start_swing_toe: f64,
    /// F_s − key(0) per channel.
    pub offset_start: [f64; CHANNEL_COUNT],
    /// F_t − key(1) per channel.
    pub offset_end: [f64; CHANNEL_COUNT],
    /// Over a stair: the swing foot's pitch in F_t, which the foot turns to over late swing
    /// (see `motion`); `None` on the level.
    pub landing_pitch: Option<f64>,
}

/// The pelvis channels of a pose: (tilt, obliquity, rotation relative to `heading`).
pub(crate) fn pelvis_channels(pose: &Pose, heading: f64) -> (f64, f64, f64) {
    let (yaw, pitch, roll) = pose.root_euler_zyx();
    (pitch, roll, wrap(yaw - heading))
}

/// An angle wrapped into (−π, π].
pub(crate) fn wrap(a: f64) -> f64 {
    wrap_angle(a)
}

/// Channel values of a posture (joint angles and pelvis relative to `heading`).
pub(crate) fn channels_of(pose: &Pose, heading: f64) -> [f64; CHANNEL_COUNT] {
    let mut c = [0.0; CHANNEL_COUNT];
    c[..JOINT_DOF_COUNT].copy_from_slice(&pose.angles);
    let (t, o, r) = pelvis_channels(pose, heading);
    c[Channel::PelvisTilt.index()] = t;
    c[Channel::PelvisObliquity.index()] = o;
    c[Channel::PelvisRotation.index()] = r;
    c
}

/// The blend weight of the channels that follow the keyframes.
pub(crate) fn blend_weight(phase: f64) -> f64 {
    smoothstep(0.0, 1.0, phase)
}

/// Everything B4 needs about the step.
pub(crate) struct StepInput<'a> {
    pub skeleton: &'a Skeleton,
    pub gait: &'a BodyGait,
    pub swing: Side,
    /// F_s.
    pub start: &'a Pose,
    /// F_t.
    pub target: &'a Pose,
    /// Heading at φ = 0.
    pub heading: f64,
    /// θ_turn.
    pub turn: f64,
    pub contact: &'a StanceContact,
    /// Height of the floor under the swing heel target.
    pub target_floor: f64,
    /// How the swing ankle advances horizontally.
    pub swing_path: SwingPath,
    /// The ground under the swing foot's path, for a step over a riser (stair); `None` on
    /// level floors and slopes (the floor then runs linearly from g_0 to g_1).
    pub ground: Option<&'a SwingGround>,
}

/// The ground under the swing foot over a stair step, sampled along its horizontal path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SwingGround {
    /// `under[j]`: the highest ground under the foot (heel to toe tip) with the ankle at
    /// progress u = j / (n − 1) of its horizontal path, m.
    pub under: Vec<f64>,
    /// Added to the keyframes' ankle heights over the stair: the stair clearance plus any
    /// raise a first try of the step found missing, m.
    pub lift: f64,
}

impl SwingGround {
    /// The highest ground under the foot for progress in [u0, u1].
    pub fn max_over(&self, u0: f64, u1: f64) -> f64 {
        let n = self.under.len();
        if n == 0 {
            return f64::NEG_INFINITY;
        }
        let last = (n - 1) as f64;
        let j0 = (u0.clamp(0.0, 1.0) * last).floor() as usize;
        let j1 = ((u1.clamp(0.0, 1.0) * last).ceil() as usize).min(n - 1);
        self.under[j0..=j1].iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// How the swing ankle advances horizontally from x_as to x_at over a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SwingPath {
    /// Linearly in φ (SPEC B4, the paper's).
    Linear,
    /// As the swing ankle advances in a straight keyframe step (slow in pre-swing and late
    /// swing): smoother toe-off and heel strike than the linear path.
    Keyframes,
}

/// The pelvis orientation and stance leg at phase index `i` (φ = i / n_φ), placed on the
/// stance foot. Shared by B3's toe-contact prediction and B4 (c).
pub(crate) struct StanceSim<'a> {
    input: &'a StepInput<'a>,
    splines: Vec<CubicSpline>,
    /// Stance foot yaw at φ = 0 and its change by φ = 1 (F_t's).
    foot_yaw: (f64, f64),
    pub offset_start: [f64; CHANNEL_COUNT],
    pub offset_end: [f64; CHANNEL_COUNT],
}

impl<'a> StanceSim<'a> {
    /// Builds the stance splines (a) and the channel offsets.
    pub fn new(input: &'a StepInput<'a>) -> Result<StanceSim<'a>> {
        let p = input.gait;
        let sw = input.swing;
        let k0 = p.keyframe(sw, 0);
        let k1 = p.keyframe(sw, FRAMES_PER_STEP);
        let mids = [40, 50, 60].map(|i| p.keyframe(sw, i));
        let stance = sw.opposite();
        let yaw0 = leg_points_of(input.skeleton, input.start, stance).yaw();
        let yaw1 = leg_points_of(input.skeleton, input.target, stance).yaw();
        let mut splines = Vec::with_capacity(6);
        for dof in stance_dofs(stance) {
            let i = dof.index();
            let end = input.target.angles[i];
            let t = [0.0, 0.4, 0.5, 0.6, 1.0];
            let y =
                [input.start.angles[i], mids[0].angle[i], mids[1].angle[i], mids[2].angle[i], end];
            splines.push(CubicSpline::clamped(&t, &y, k0.velocity[i], k1.velocity[i])?);
        }
        let cs = channels_of(input.start, input.heading);
        let ct = channels_of(input.target, input.heading + input.turn);
        let mut offset_start = [0.0; CHANNEL_COUNT];
        let mut offset_end = [0.0; CHANNEL_COUNT];
        for c in 0..CHANNEL_COUNT {
            offset_start[c] = cs[c] - k0.angle[c];
            offset_end[c] = ct[c] - k1.angle[c];
        }
        let foot_yaw = (yaw0, wrap_angle(yaw1 - yaw0));
        Ok(StanceSim { input, splines, foot_yaw, offset_start, offset_end })
    }

    /// The keyframe-following value of channel `c` at frame `i`.
    pub fn follow(&self, key: &Keyframe, c: usize, s: f64) -> f64 {
        key.angle[c] + (1.0 - s) * self.offset_start[c] + s * self.offset_end[c]
    }

    /// The pose at frame `i` with the pelvis orientation and the stance leg set (other
    /// joints zero), placed on the stance foot.
    pub fn pose_at(&self, i: usize) -> Pose {
        let inp = self.input;
        let phase = i as f64 / FRAMES_PER_STEP as f64;
        let key = inp.gait.keyframe(inp.swing, i);
        let s = blend_weight(phase);
        let tilt = self.follow(key, Channel::PelvisTilt.index(), s);
        let obliquity = self.follow(key, Channel::PelvisObliquity.index(), s);
        let rotation = self.follow(key, Channel::PelvisRotation.index(), s);
        let mut pose = Pose::default();
        pose.set_root_euler_zyx(inp.heading + inp.turn * phase + rotation, tilt, obliquity);
        let stance = inp.swing.opposite();
        let dofs = stance_dofs(stance);
        for (dof, sp) in dofs.iter().zip(&self.splines) {
            pose.set_angle(*dof, inp.skeleton.limits(*dof).clamp(sp.value(phase)));
        }
        // The pelvis turns over the planted foot: the stance hip's rotation follows (grows by
        // θ_turn / n_φ a frame, plus the keyframes' pelvis rotation), the foot keeps its yaw;
        // toward φ = 1 it eases to F_t's (which CCD may have nudged).
        let (yaw0, dyaw) = self.foot_yaw;
        pin_foot_yaw(inp.skeleton, &mut pose, stance, yaw0 + dyaw * smoothstep(0.5, 1.0, phase));
        place_stance(inp.skeleton, &mut pose, stance, phase, inp.contact);
        pose
    }
}

/// B4: the splines (a), the swing ankle path (b) and the stance simulation (c).
pub(crate) fn step_curves(input: &StepInput<'_>) -> Result<StepCurves> {
    let sim = StanceSim::new(input)?;
    let sk = input.skeleton;
    let sw = input.swing;
    // (b) the swing ankle's world path
    let a0 = leg_points_of(sk, input.start, sw).ankle;
    let a1 = leg_points_of(sk, input.target, sw).ankle;
    let g0 = input.contact.heel.z;
    let g1 = input.target_floor;
    let floor = |phase: f64| {
        if g1 >= g0 {
            g0 + (g1 - g0) * (phase / 0.4).min(1.0)
        } else {
            g0 + (g1 - g0) * ((phase - 0.4) / 0.6).clamp(0.0, 1.0)
        }
    };
    let heights = input.gait.ankle_heights(sw);
    // Down a riser the foot arrives over its tread before it drops (by φ = DESCENT_ARRIVAL),
    // so neither heel nor toe sweeps through the nosing behind it on the way down.
    let arrival = match input.ground {
        Some(g) if g1 < g0 || g.under.first().is_some_and(|&u| u > g1 + RISER_MIN) => {
            DESCENT_ARRIVAL
        }
        _ => 1.0,
    };
    let progress = |phase: f64| match input.swing_path {
        SwingPath::Linear => (phase / arrival).min(1.0),
        SwingPath::Keyframes => {
            let i = ((phase / arrival).min(1.0) * FRAMES_PER_STEP as f64).round() as usize;
            input.gait.swing_progress(sw, i)
        }
    };
    let mut t = vec![0.0];
    let mut z = vec![a0.z];
    for (j, (p, h)) in ANKLE_KEY_PHASES.iter().zip(heights).enumerate() {
        t.push(*p);
        let key = match input.ground {
            // Over a stair each key height is measured from the highest ground the foot
            // passes between the neighbouring keys (so the spline between keys clears the
            // nosing too), plus the stair clearance (SPEC B4 b, raised for stairs).
            Some(g) => {
                let before = if j == 0 { 0.0 } else { ANKLE_KEY_PHASES[j - 1] };
                let after = ANKLE_KEY_PHASES.get(j + 1).copied().unwrap_or(1.0);
                let ground = g.max_over(progress(before), progress(after));
                ground.max(floor(*p)) + h + g.lift
            }
            None => floor(*p) + h,
        };
        z.push(key);
    }
    t.push(1.0);
    z.push(a1.z);
    let height = CubicSpline::natural(&t, &z)?;
    let (xy0, xy1): (DVec2, DVec2) = (a0.truncate(), a1.truncate());
    // (c) the stance leg over the step, the ankle path into the pelvis frame
    let mut stance_frames = Vec::with_capacity(FRAMES_PER_STEP);
    let mut ankle_in_pelvis = Vec::with_capacity(FRAMES_PER_STEP);
    let mut swing_floor = Vec::with_capacity(FRAMES_PER_STEP);
    for i in 1..=FRAMES_PER_STEP {
        let phase = i as f64 / FRAMES_PER_STEP as f64;
        let pose = sim.pose_at(i);
        let u = progress(phase);
        let world = xy0.lerp(xy1, u).extend(height.value(phase));
        ankle_in_pelvis.push(pose.root_frame().inverse().transform_point3(world));
        swing_floor.push(match input.ground {
            // the toe may not dip below the ground under the foot there
            Some(g) => g.max_over(u - 0.02, u + 0.02),
            None => floor(phase),
        });
        stance_frames.push(pose);
    }
    Ok(StepCurves {
        stance_frames,
        ankle_in_pelvis,
        swing_floor,
        start_swing_toe: input.start.angle(dhm::LegDofs::of(sw).toe_extension),
        offset_start: sim.offset_start,
        offset_end: sim.offset_end,
        landing_pitch: input.ground.map(|_| leg_points_of(sk, input.target, sw).pitch()),
    })
}
