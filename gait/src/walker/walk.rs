//! B1 and whole walks: the trajectory resampled, the reach target advanced as the pelvis
//! passes its points, a step at a time until the goal or a stop.

use std::time::Instant;

use dhm::Motion;
use glam::DVec3;
use pointenv::WalkSurface;

use super::resample::resample;
use super::{
    Footprint, Resample, StageTimings, StepOutcome, StepRecord, StopReason, Walk, WalkOptions,
    Walker,
};
use crate::body_gait::FRAMES_PER_STEP;
use crate::error::{Error, Result};
use crate::foothold::{Foothold, MostPoints};

impl Walker {
    /// Walks along `trajectory` (S^0, points on the walk surfaces) with the method's
    /// foothold rule ([`MostPoints`]).
    ///
    /// # Errors
    /// As [`walk_with`](Self::walk_with).
    pub fn walk(
        &self,
        surface: &dyn WalkSurface,
        trajectory: &[DVec3],
        options: &WalkOptions,
    ) -> Result<Walk> {
        let rule = MostPoints { min_points: options.min_foothold_points, use_bridged: true };
        self.walk_with(surface, &rule, trajectory, options)
    }

    /// Walks along `trajectory` step by step until the goal (its last point) is reached or
    /// the walker cannot go on. B1: the reach target is s_{k+2} once the pelvis has passed
    /// s_k (come within half a step of it, or crossed the line through it square to the
    /// path).
    ///
    /// # Errors
    /// [`Error::EmptyTrajectory`], [`Error::NonFiniteTrajectory`], [`Error::InvalidOption`],
    /// [`Error::StartOffSurface`]; solver errors.
    pub fn walk_with(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        trajectory: &[DVec3],
        options: &WalkOptions,
    ) -> Result<Walk> {
        options.validate()?;
        if trajectory.is_empty() {
            return Err(Error::EmptyTrajectory);
        }
        if let Some((index, p)) = trajectory.iter().enumerate().find(|(_, p)| !p.is_finite()) {
            return Err(Error::NonFiniteTrajectory { index, point: *p });
        }
        let step_length = self.gait.step_length();
        let spacing = match options.resample {
            Resample::Auto => Some(step_length),
            Resample::Spacing(s) => Some(s),
            Resample::Off => None,
        };
        let path = resample(trajectory, spacing);
        let n = path.len();
        let goal = path[n - 1];
        let tolerance = options.goal_tolerance_m.unwrap_or(step_length);
        let length: f64 = path.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        let max_steps =
            options.max_steps.unwrap_or(((3.0 * length / step_length).ceil() as usize) + 20);
        let heading =
            path.iter().find(|p| (**p - path[0]).truncate().length() > 1e-3).map_or(0.0, |p| {
                let d = (*p - path[0]).truncate();
                d.y.atan2(d.x)
            });
        let mut state = self.start(surface, path[0], heading, options.first_swing, options)?;
        let mut motion = Motion {
            frame_time_s: self.gait.step_duration() / FRAMES_PER_STEP as f64,
            poses: vec![state.pose],
        };
        let mut footprints =
            vec![Footprint { position: state.stance_heel, side: options.first_swing.opposite() }];
        let mut steps = Vec::new();
        let mut timings = StageTimings::default();
        let mut step_time_s = 0.0;
        let mut max_turn_rad: f64 = 0.0;
        let mut path_length_m = 0.0;
        let mut k = 0;
        let pass_radius = step_length / 2.0;
        let mut stop = None;
        let mut reached = false;
        loop {
            let pelvis = state.pose.root_position;
            // B1: advance past the trajectory points the pelvis has passed
            while k + 1 < n && passed(&path, k + 1, pelvis, pass_radius) {
                k += 1;
            }
            let near_goal = (goal - pelvis).truncate().length() <= tolerance;
            if near_goal && k + 2 >= n - 1 {
                reached = true;
                break;
            }
            if n == 1 || (goal - pelvis).truncate().length() < 1e-9 {
                reached = true;
                break;
            }
            if steps.len() >= max_steps {
                stop = Some(StopReason::StepLimit { steps: steps.len(), position: pelvis });
                break;
            }
            let reach = path[(k + 2).min(n - 1)];
            let t = Instant::now();
            let outcome = self.step(surface, foothold, &state, reach, options)?;
            step_time_s += t.elapsed().as_secs_f64();
            match outcome {
                StepOutcome::Stepped(step) => {
                    let next = self.advance(&state, &step);
                    path_length_m += (next.pose.root_position - pelvis).truncate().length();
                    max_turn_rad = max_turn_rad.max(step.turn_rad.abs());
                    timings.add(&step.timings);
                    footprints.push(Footprint { position: step.heel_strike, side: step.side });
                    steps.push(StepRecord {
                        side: step.side,
                        heel_strike: step.heel_strike,
                        heel_target: step.heel_target,
                        bridged: step.bridged,
                        turn_rad: step.turn_rad,
                        stride_m: step.stride_m,
                        timings: step.timings,
                        stair: step.stair,
                        toe_clearance_m: step.toe_clearance_m,
                    });
                    motion.poses.extend_from_slice(&step.frames);
                    state = next;
                }
                StepOutcome::Stopped(reason) => {
                    stop = Some(reason);
                    break;
                }
            }
        }
        let walk_time_s = steps.len() as f64 * self.gait.step_duration();
        Ok(Walk {
            motion,
            steps,
            footprints,
            reached,
            stop,
            max_turn_rad,
            path_length_m,
            walk_time_s,
            timings,
            step_time_s,
            speed: self.gait.speed(),
        })
    }
}

/// Whether the pelvis has passed trajectory point `j` (j ≥ 1).
fn passed(path: &[DVec3], j: usize, pelvis: DVec3, radius: f64) -> bool {
    let p = pelvis.truncate();
    let s = path[j].truncate();
    if p.distance(s) < radius {
        return true;
    }
    let dir = s - path[j - 1].truncate();
    dir.length_squared() > 0.0 && dir.dot(p - s) > 0.0
}
