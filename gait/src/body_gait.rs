//! The gait of one body at one speed ([`BodyGait`]): what the walker needs from a gait source,
//! computed once — the keyframes at the frame phases, the step (stride) length, the
//! keyframes' swing-ankle heights and the step duration.

use dhm::{Pose, Side, Skeleton};
use glam::{DVec2, DVec3};

use crate::error::{Error, Result};
use crate::kinematics::{
    leg_points_of, pin_foot_yaw, place_stance, toe_contact, LegPoints, StanceContact,
};
use crate::source::{GaitSource, Keyframe, Speed};

/// Frames per step, n_φ (SPEC B5): φ advances by 1 / n_φ = 0.01 a frame.
pub const FRAMES_PER_STEP: usize = 100;

/// The step phases at which B4 takes the keyframes' swing-ankle heights.
pub const ANKLE_KEY_PHASES: [f64; 4] = [0.2, 0.4, 0.8, 0.9];

/// One straight keyframe step on the floor z = 0, the stance heel at the origin at φ = 0:
/// a function from the frame index to the swing leg's points.
fn reference_step<'a>(
    skeleton: &'a Skeleton,
    keys: &'a [Keyframe],
    swing: Side,
) -> impl Fn(usize) -> LegPoints + 'a {
    let stance = swing.opposite();
    let pose_at = move |i: usize| {
        let mut p = Pose::default();
        keys[i].apply_to(&mut p, 0.0);
        p
    };
    let heel = DVec3::ZERO;
    let first = pose_at(0);
    let yaw = leg_points_of(skeleton, &first, stance).yaw();
    let contact = StanceContact::new(heel, toe_contact(skeleton, stance, heel, yaw));
    move |i: usize| {
        let mut p = pose_at(i);
        pin_foot_yaw(skeleton, &mut p, stance, yaw);
        place_stance(skeleton, &mut p, stance, i as f64 / FRAMES_PER_STEP as f64, &contact);
        leg_points_of(skeleton, &p, swing)
    }
}

/// Mean joint angles on this body's proportions need not close the kinematic loop of
/// double support: with the trailing toes on the floor, the leading heel of F_swing(1) can
/// hover above it (or dip below). Bend (or straighten) the trailing — stance — knee toward
/// the end of the step, and the same knee at the start of the other side's step, until the
/// heel lands on the floor: a knee-flexion offset δ faded in over φ ∈ [0.5, 1] (and out over
/// the first 30 % of the next step), velocities and accelerations adjusted with it.
fn close_double_support(skeleton: &Skeleton, keys: &mut [Vec<Keyframe>; 2], swing: Side) {
    let stance = swing.opposite();
    let knee = dhm::LegDofs::of(stance).knee_flexion;
    let n = FRAMES_PER_STEP;
    let heel_height = |keys: &[Keyframe], delta: f64| {
        let mut k = keys.to_vec();
        k[n].angle[knee.index()] += delta;
        let z = reference_step(skeleton, &k, swing)(n).heel.z;
        z
    };
    // secant iterations on δ
    let (mut d0, mut d1) = (0.0, 0.05);
    let (mut f0, mut f1) =
        (heel_height(&keys[swing.index()], d0), heel_height(&keys[swing.index()], d1));
    for _ in 0..12 {
        if f1.abs() < 1e-5 || (f1 - f0).abs() < 1e-12 {
            break;
        }
        let d2 = (d1 - f1 * (d1 - d0) / (f1 - f0)).clamp(-0.3, 0.6);
        (d0, f0) = (d1, f1);
        d1 = d2;
        f1 = heel_height(&keys[swing.index()], d1);
    }
    let delta = if f1.is_finite() && f1.abs() < 1e-3 { d1 } else { 0.0 };
    let lim = skeleton.limits(knee);
    let fade = |k: &mut Keyframe, w: (f64, f64, f64)| {
        let i = knee.index();
        k.angle[i] = lim.clamp(k.angle[i] + delta * w.0);
        k.velocity[i] += delta * w.1;
        k.acceleration[i] += delta * w.2;
    };
    for (i, k) in keys[swing.index()].iter_mut().enumerate() {
        fade(k, smoothstep_d(0.5, 1.0, i as f64 / n as f64));
    }
    for (i, k) in keys[stance.index()].iter_mut().enumerate() {
        let w = smoothstep_d(0.0, 0.3, i as f64 / n as f64);
        fade(k, (1.0 - w.0, -w.1, -w.2));
    }
}

/// smoothstep(a, b, x) and its first and second derivatives in x.
fn smoothstep_d(a: f64, b: f64, x: f64) -> (f64, f64, f64) {
    let h = b - a;
    let s = (x - a) / h;
    if s <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if s >= 1.0 {
        (1.0, 0.0, 0.0)
    } else {
        (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / h, (6.0 - 12.0 * s) / (h * h))
    }
}

/// End of pre-swing, as a step phase: toe-off at 62 % of the gait cycle (Perry & Burnfield
/// 2010, *Gait Analysis: Normal and Pathological Function*, 2nd ed.: pre-swing 50–62 %),
/// i.e. φ = (62 − 50) / 50 of the swing leg's step.
const TOE_OFF_PHASE: f64 = 0.24;

/// How far the swing foot of a keyframe step lies below the floor, m: the mean angles on
/// this body's proportions can sink it (on the bundled data, a 1.75 m man: the ball 1.3 cm
/// at toe-off, the toe tip up to 2 cm in mid-swing), and
/// B4's swing ankle, led through these heights, would then meet the floor with a foot
/// pointing down, which B5 can only lift by dorsiflexing the ankle against the keyframes.
/// Up to toe-off the forefoot rolls over the ball (the toes extend, the ball stays on the
/// floor); after it the toe tip must clear the floor (the toes are neutral).
fn sunk_foot(points: &LegPoints, phase: f64, ball_height: f64) -> f64 {
    if phase <= TOE_OFF_PHASE {
        (ball_height - points.toe_joint.z).max(0.0)
    } else {
        (-points.toe_tip.z).max(0.0)
    }
}

/// The keyframes and derived gait measures of one body at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyGait {
    speed: Speed,
    /// `keys[swing.index()][i]` = F_swing(i / n_φ), i = 0..=n_φ.
    keys: [Vec<Keyframe>; 2],
    stride: f64,
    step_duration: f64,
    ankle_heights: [[f64; 4]; 2],
    /// `progress[swing.index()][i]`: the swing ankle's share of its horizontal travel at
    /// frame i of the reference step, 0 → 1.
    progress: [Vec<f64>; 2],
    /// `landing[swing.index()]`: the swing heel strike relative to the stance heel of a
    /// straight keyframe step, (forward, left), m.
    landing: [DVec2; 2],
}

impl BodyGait {
    /// Samples `source` at `speed` for the body of `skeleton` and simulates one straight
    /// keyframe step on a flat floor (the stance foot rolling over heel and toe) to measure
    /// the swing heel's travel per step (the stride, w of SPEC B2) and the swing ankle's
    /// height at [`ANKLE_KEY_PHASES`].
    ///
    /// # Errors
    /// The source's errors ([`Error::MissingSpeed`], …); [`Error::DegenerateGait`] if the
    /// keyframes do not carry the swing foot forward.
    pub fn new(skeleton: &Skeleton, source: &dyn GaitSource, speed: Speed) -> Result<BodyGait> {
        let mut keys: [Vec<Keyframe>; 2] = [Vec::new(), Vec::new()];
        for swing in [Side::Right, Side::Left] {
            keys[swing.index()] = (0..=FRAMES_PER_STEP)
                .map(|i| source.keyframe(speed, swing, i as f64 / FRAMES_PER_STEP as f64))
                .collect::<Result<Vec<_>>>()?;
        }
        for swing in [Side::Right, Side::Left] {
            close_double_support(skeleton, &mut keys, swing);
        }
        let mut stride = [0.0; 2];
        let mut landing = [DVec2::ZERO; 2];
        let mut ankle_heights = [[0.0; 4]; 2];
        let mut progress: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
        for swing in [Side::Right, Side::Left] {
            let step = reference_step(skeleton, &keys[swing.index()], swing);
            let (first, last) = (step(0), step(FRAMES_PER_STEP));
            stride[swing.index()] = (last.heel - first.heel).truncate().length();
            // heel strike relative to the stance heel (at the origin, heading +X)
            landing[swing.index()] = last.heel.truncate();
            let travel = (last.ankle - first.ankle).truncate();
            let mut prev = 0.0;
            progress[swing.index()] = (0..=FRAMES_PER_STEP)
                .map(|i| {
                    let d = (step(i).ankle - first.ankle).truncate().dot(travel)
                        / travel.length_squared().max(1e-12);
                    // monotone, from 0 to 1
                    prev = d.clamp(prev, 1.0);
                    prev
                })
                .collect();
            progress[swing.index()][FRAMES_PER_STEP] = 1.0;
            let ball_height = leg_points_of(skeleton, &skeleton.rest_pose(), swing).toe_joint.z;
            for (j, phase) in ANKLE_KEY_PHASES.iter().enumerate() {
                let i = (phase * FRAMES_PER_STEP as f64).round() as usize;
                let pts = step(i);
                ankle_heights[swing.index()][j] =
                    pts.ankle.z + sunk_foot(&pts, *phase, ball_height);
            }
            if !(stride[swing.index()] > 0.2) {
                return Err(Error::DegenerateGait {
                    message: format!(
                        "the {swing:?} heel travels {:.3} m per step",
                        stride[swing.index()]
                    ),
                });
            }
        }
        let stride = 0.5 * (stride[0] + stride[1]);
        let timing = source.timing(speed)?;
        let step_duration = timing.step_duration(stride / 2.0, skeleton.standing_root_height());
        if !(step_duration.is_finite() && step_duration > 0.0) {
            return Err(Error::DegenerateGait {
                message: format!("step duration {step_duration}"),
            });
        }
        Ok(BodyGait { speed, keys, stride, step_duration, ankle_heights, progress, landing })
    }

    /// The speed class.
    pub fn speed(&self) -> Speed {
        self.speed
    }

    /// F_swing(i / n_φ), `i` in 0..=n_φ (clamped).
    pub fn keyframe(&self, swing: Side, i: usize) -> &Keyframe {
        let k = &self.keys[swing.index()];
        &k[i.min(k.len() - 1)]
    }

    /// The swing heel's travel over one straight step, w of SPEC B2, m: in steady walking the
    /// stride length, twice the step length.
    pub fn stride(&self) -> f64 {
        self.stride
    }

    /// Where the swing heel strikes relative to the stance heel in a straight keyframe step:
    /// (forward, left) in the walking direction, m. Forward it is about a step length; the
    /// lateral part is the step width.
    pub fn landing(&self, swing: Side) -> DVec2 {
        self.landing[swing.index()]
    }

    /// Step length (heel to heel of the two feet), m: half the stride.
    pub fn step_length(&self) -> f64 {
        self.stride / 2.0
    }

    /// Duration of one step, s.
    pub fn step_duration(&self) -> f64 {
        self.step_duration
    }

    /// Walking speed, m/s.
    pub fn walking_speed(&self) -> f64 {
        self.step_length() / self.step_duration
    }

    /// The share of its horizontal travel the swing ankle has covered at frame `i` of a
    /// straight keyframe step (0 at i = 0, 1 at i = n_φ, never decreasing).
    pub fn swing_progress(&self, swing: Side, i: usize) -> f64 {
        let p = &self.progress[swing.index()];
        p[i.min(p.len() - 1)]
    }

    /// The keyframes' swing-ankle heights above the floor at [`ANKLE_KEY_PHASES`], m, each
    /// lifted by however far the keyframe step's foot sinks below the floor there (up to
    /// toe-off the ball, after it the toe tip), so that B5 need not dorsiflex the ankle
    /// against the keyframes to keep the foot out of the floor.
    pub fn ankle_heights(&self, swing: Side) -> [f64; 4] {
        self.ankle_heights[swing.index()]
    }
}
