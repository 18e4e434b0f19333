//! What the walker produces: its state between steps, each step, and whole walks with their
//! serde summary.

use std::collections::BTreeMap;
use std::fmt;

use dhm::{Motion, Pose, Side};
use glam::DVec3;
use pointenv::RegionId;
use serde::{Deserialize, Serialize};

use super::StairStep;
use crate::source::Speed;

/// Wall-clock time of each stage of a step (or summed over a walk), seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimings {
    /// B2: turn, probe, foothold search (all tries).
    pub b2: f64,
    /// B3: target posture by CCD-IK (all tries).
    pub b3: f64,
    /// B4: splines, swing-ankle path, stance simulation.
    pub b4: f64,
    /// B5: the frames.
    pub b5: f64,
}

impl StageTimings {
    pub(super) fn add(&mut self, o: &StageTimings) {
        self.b2 += o.b2;
        self.b3 += o.b3;
        self.b4 += o.b4;
        self.b5 += o.b5;
    }
}

/// The walker's state between steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WalkState {
    /// The current posture F_s (at the heel strike that ended the last step).
    pub pose: Pose,
    /// The leg that swings next.
    pub swing: Side,
    /// The walking direction v′, radians left of +X.
    pub heading_rad: f64,
    /// Where the stance heel (of the next step) touches the ground.
    pub stance_heel: DVec3,
    /// Steps taken so far.
    pub steps: usize,
    /// Pitch of the ground under the stance foot along the heading, radians (uphill
    /// positive; 0 on the level and on grades under [`LEVEL_GRADE`](crate::stairs::LEVEL_GRADE)).
    pub stance_slope_rad: f64,
    /// Pitch of the ground under the swing foot where it stands (the last step's stance
    /// foot), radians, as `stance_slope_rad`.
    #[serde(default)]
    pub swing_slope_rad: f64,
    /// Height the last step put the stance heel above the one before, m (a riser climbed,
    /// negative descended; 0 on the level and at the start).
    #[serde(default)]
    pub last_rise_m: f64,
}

/// One step taken.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// The leg that swung.
    pub side: Side,
    /// The frames, φ = 0.01 … 1 (100 poses); the last is F_t.
    pub frames: Vec<Pose>,
    /// Where the swing heel struck (by forward kinematics of the last frame), m.
    pub heel_strike: DVec3,
    /// The swing-heel target x_ht, m.
    pub heel_target: DVec3,
    /// The walk-surface region of the foothold.
    pub region: RegionId,
    /// The foothold was on a bridged blind spot of the scan (see
    /// [`MostPoints`](crate::MostPoints)).
    pub bridged: bool,
    /// θ_turn, radians, left positive.
    pub turn_rad: f64,
    /// The step length w used, m.
    pub stride_m: f64,
    /// Time per stage, s.
    pub timings: StageTimings,
    /// The step went up or down a riser.
    pub stair: Option<StairStep>,
    /// The swing toe tip's smallest height above the ground under it over the swing
    /// (φ ≥ 0.25, after toe-off, to the frame before heel strike), m: over the nosings on a
    /// stair step, over the floor otherwise.
    pub toe_clearance_m: f64,
    /// Pitch of the ground at the landing along the heading, radians (0: level).
    pub landing_slope_rad: f64,
}

/// Why a walk ended without reaching its goal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StopReason {
    /// No walk surface to land on at any step length tried (a gap, a drop, a wall).
    NoFoothold {
        /// Index of the step that could not be taken.
        step: usize,
        /// The pelvis position, m.
        position: DVec3,
        /// The probe point of the full step length, m.
        probe: DVec3,
    },
    /// Footholds exist but the heel cannot reach any within d_h.
    Unreachable {
        /// Index of the step that could not be taken.
        step: usize,
        /// The pelvis position, m.
        position: DVec3,
        /// The last foothold tried, m.
        target: DVec3,
        /// The closest the heel came, m.
        error_m: f64,
    },
    /// A riser higher than the profile's step height (`max_step_height_m`) is in the way.
    StepTooHigh {
        /// Index of the step that could not be taken.
        step: usize,
        /// The riser's height, m (negative: a step down).
        riser_m: f64,
        /// Where its edge is, m.
        at: DVec3,
        /// The profile's largest step height, m.
        limit_m: f64,
    },
    /// The step limit was reached before the goal.
    StepLimit {
        /// Steps taken.
        steps: usize,
        /// The pelvis position, m.
        position: DVec3,
    },
}

impl StopReason {
    /// Index of the step that could not be taken; `None` for [`StopReason::StepLimit`].
    pub fn step(&self) -> Option<usize> {
        match *self {
            StopReason::NoFoothold { step, .. }
            | StopReason::Unreachable { step, .. }
            | StopReason::StepTooHigh { step, .. } => Some(step),
            StopReason::StepLimit { .. } => None,
        }
    }

    /// The pelvis position where the walk stopped, m; `None` for
    /// [`StopReason::StepTooHigh`], which records the riser's edge instead.
    pub fn position(&self) -> Option<DVec3> {
        match *self {
            StopReason::NoFoothold { position, .. }
            | StopReason::Unreachable { position, .. }
            | StopReason::StepLimit { position, .. } => Some(position),
            StopReason::StepTooHigh { .. } => None,
        }
    }

    /// Where the walk stopped, m: the riser's edge for [`StopReason::StepTooHigh`], the
    /// pelvis otherwise.
    pub fn at(&self) -> DVec3 {
        match *self {
            StopReason::StepTooHigh { at, .. } => at,
            StopReason::NoFoothold { position, .. }
            | StopReason::Unreachable { position, .. }
            | StopReason::StepLimit { position, .. } => position,
        }
    }

    /// The kind, as serialized (`kind`): `no_foothold`, `unreachable`, `step_too_high` or
    /// `step_limit`.
    pub fn code(&self) -> &'static str {
        match self {
            StopReason::NoFoothold { .. } => "no_foothold",
            StopReason::Unreachable { .. } => "unreachable",
            StopReason::StepTooHigh { .. } => "step_too_high",
            StopReason::StepLimit { .. } => "step_limit",
        }
    }
}

impl fmt::Display for StopReason {
    /// One line for people, e.g. `a riser of 190 mm is above the 180 mm limit before step
    /// 4 (edge at (2.00, 0.50, 0.19))`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = self.at();
        let at = format!("({:.2}, {:.2}, {:.2})", p.x, p.y, p.z);
        match *self {
            StopReason::NoFoothold { step, .. } => {
                write!(f, "no foothold to land on for step {step} (pelvis at {at})")
            }
            StopReason::Unreachable { step, error_m, .. } => write!(
                f,
                "the heel cannot reach a foothold for step {step}, {:.0} mm short (pelvis at {at})",
                error_m * 1000.0
            ),
            StopReason::StepTooHigh { step, riser_m, limit_m, .. } => write!(
                f,
                "a riser of {:.0} mm is above the {:.0} mm limit before step {step} (edge at {at})",
                riser_m.abs() * 1000.0,
                limit_m * 1000.0
            ),
            StopReason::StepLimit { steps, .. } => {
                write!(f, "the step limit was reached after {steps} steps (pelvis at {at})")
            }
        }
    }
}

/// What a step call produced.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    /// The step was taken.
    Stepped(Box<Step>),
    /// The walker cannot go on.
    Stopped(StopReason),
}

/// A heel strike.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Footprint {
    /// Heel position, m.
    pub position: DVec3,
    /// Which foot.
    pub side: Side,
}

/// One step of a walk, without its frames.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// The leg that swung.
    pub side: Side,
    /// Where the heel struck, m.
    pub heel_strike: DVec3,
    /// The target x_ht, m.
    pub heel_target: DVec3,
    /// The foothold was on a bridged blind spot of the scan.
    pub bridged: bool,
    /// θ_turn, radians.
    pub turn_rad: f64,
    /// Step length w used, m.
    pub stride_m: f64,
    /// Time per stage, s.
    pub timings: StageTimings,
    /// The step went up or down a riser.
    pub stair: Option<StairStep>,
    /// The swing toe's smallest clearance over the ground (see [`Step::toe_clearance_m`]), m.
    pub toe_clearance_m: f64,
}

/// A whole walk.
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    /// The motion: the start posture, then 100 frames per step.
    pub motion: Motion,
    /// The steps.
    pub steps: Vec<StepRecord>,
    /// The heel strikes: the starting stance heel, then every step's.
    pub footprints: Vec<Footprint>,
    /// The goal was reached.
    pub reached: bool,
    /// Why the walk stopped short, if it did.
    pub stop: Option<StopReason>,
    /// The largest |θ_turn| of the walk, radians.
    pub max_turn_rad: f64,
    /// Horizontal length of the pelvis path, sampled at every heel strike, m.
    pub path_length_m: f64,
    /// Simulated walking time, s.
    pub walk_time_s: f64,
    /// Time per stage, summed over the steps, s.
    pub timings: StageTimings,
    /// Total time generating steps, s.
    pub step_time_s: f64,
    /// The speed class walked at.
    pub speed: Speed,
}

impl Walk {
    /// The smallest toe clearance over a stair's nosings (steps with a riser), m.
    pub fn min_toe_clearance_stair(&self) -> Option<f64> {
        min_of(self.steps.iter().filter(|s| s.stair.is_some()).map(|s| s.toe_clearance_m))
    }

    /// The smallest toe clearance over level floor and slopes (steps without a riser), m.
    pub fn min_toe_clearance_level(&self) -> Option<f64> {
        min_of(self.steps.iter().filter(|s| s.stair.is_none()).map(|s| s.toe_clearance_m))
    }
}

fn min_of(values: impl Iterator<Item = f64>) -> Option<f64> {
    values.fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))))
}

/// A heel strike, for reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootprintSummary {
    /// Heel position `[x, y, z]`, m.
    pub position: [f64; 3],
    /// Which foot.
    pub side: Side,
}

/// The serde summary of a walk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WalkSummary {
    /// The goal was reached.
    pub reached: bool,
    /// Steps taken.
    pub steps: usize,
    /// Heel strikes (the starting stance heel first).
    pub footprints: Vec<FootprintSummary>,
    /// Largest turn per step, degrees.
    pub max_turn_deg: f64,
    /// Pelvis path length, m.
    pub path_length_m: f64,
    /// Simulated walking time, s.
    pub walk_time_s: f64,
    /// Computing time per stage (`b2`, `b3`, `b4`, `b5`) and in all (`steps`), s.
    pub seconds: BTreeMap<String, f64>,
    /// Why the walk stopped short, if it did.
    pub stop: Option<StopReason>,
    /// The speed class.
    pub speed: Speed,
    /// Steps that went up or down a riser.
    pub stair_steps: usize,
    /// The smallest toe clearance over a stair's nosings, m (`None`: no stair step).
    pub min_toe_clearance_m: Option<f64>,
    /// The smallest toe clearance over level floor and slopes, m.
    pub min_toe_clearance_level_m: Option<f64>,
}

impl Walk {
    /// The serde summary.
    pub fn summary(&self) -> WalkSummary {
        let t = &self.timings;
        let seconds =
            [("b2", t.b2), ("b3", t.b3), ("b4", t.b4), ("b5", t.b5), ("steps", self.step_time_s)]
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect();
        WalkSummary {
            reached: self.reached,
            steps: self.steps.len(),
            footprints: self
                .footprints
                .iter()
                .map(|f| FootprintSummary { position: f.position.to_array(), side: f.side })
                .collect(),
            max_turn_deg: self.max_turn_rad.to_degrees(),
            path_length_m: self.path_length_m,
            walk_time_s: self.walk_time_s,
            seconds,
            stop: self.stop,
            speed: self.speed,
            stair_steps: self.steps.iter().filter(|s| s.stair.is_some()).count(),
            min_toe_clearance_m: self.min_toe_clearance_stair(),
            min_toe_clearance_level_m: self.min_toe_clearance_level(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stop_reason_tells_its_step_place_and_kind() {
        let at = DVec3::new(2.0, 0.5, 0.19);
        let high = StopReason::StepTooHigh { step: 4, riser_m: 0.19, at, limit_m: 0.18 };
        assert_eq!(
            (high.step(), high.position(), high.at(), high.code()),
            (Some(4), None, at, "step_too_high")
        );
        assert_eq!(
            high.to_string(),
            "a riser of 190 mm is above the 180 mm limit before step 4 (edge at (2.00, 0.50, 0.19))"
        );
        let limit = StopReason::StepLimit { steps: 30, position: at };
        assert_eq!((limit.step(), limit.position(), limit.code()), (None, Some(at), "step_limit"));
        for stop in [high, limit] {
            let json = serde_json::to_value(stop).unwrap();
            assert_eq!(json["kind"], stop.code());
        }
    }
}
