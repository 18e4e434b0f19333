//! The walker: one step at a time (SPEC B1–B5), and whole walks along a target trajectory
//! S^0.

use std::collections::BTreeMap;
use std::time::Instant;

use dhm::{Body, CcdIk, FootPoint, Motion, Pose, Side, TwoLinkLegIk};
use glam::{DVec2, DVec3};
use pointenv::{RegionId, WalkSurface};
use serde::{Deserialize, Serialize};

use crate::curves::{step_curves, wrap, StepInput, SwingPath};
use crate::database::KeyframeDatabase;
use crate::error::{Error, Result};
use crate::foothold::{Foothold, FootholdHit, FootholdProbe, MostPoints};
use crate::kinematics::{leg_points_of, toe_contact, StanceContact};
use crate::motion::step_frames;
use crate::posture::{method_solver, target_posture, TargetPosture};
use crate::profile::{GaitProfile, FRAMES_PER_STEP};
use crate::source::{GaitSource, Speed};

/// How the target trajectory is resampled before walking.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Resample {
    /// Every step length, so that s_{k+2}, the reach target, is about a stride ahead: the
    /// walker starts turning about a step before a corner instead of overshooting it.
    Auto,
    /// Every this many metres along the polyline (its vertices kept).
    Spacing(f64),
    /// As given.
    Off,
}

/// Where B2's walking direction v is measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SteerFrom {
    /// The midpoint of the two heels at heel strike: the pelvis's ground projection without
    /// its side-to-side sway, which alternates with the swing side and, taken literally,
    /// steers each foot toward the midline until the feet cross.
    FeetMidpoint,
    /// The pelvis position x_c itself (SPEC B2 to the letter).
    Pelvis,
}

/// Where B2's probe point p_f is put.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ProbeRule {
    /// p_f = w·v + x_hs: the swing heel travels the stride w along the new direction v
    /// (SPEC B2 to the letter). A turn θ moves the landing sideways by w·sin θ, a whole
    /// stride's worth: more than 5° toward the stance side crosses the feet, and the
    /// walker shortens its steps to turn.
    SwingHeel,
    /// p_f = x_stance + R(v)·d: the keyframes' landing d relative to the stance heel (a step
    /// length forward, the step width to the side, its forward part scaled like w), turned
    /// to the new direction: turning steps keep their step width.
    StanceRelative,
}

/// Options of a walk (and of each step).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WalkOptions {
    /// θ_turn^max, the largest turn per step, radians (the paper: 40°).
    pub max_turn: f64,
    /// Radius of the foothold search cylinder C_F, m.
    pub foothold_radius: f64,
    /// The profile's largest step height: C_F reaches this far above and below the stance
    /// surface, m.
    pub max_step_height: f64,
    /// The foothold rule's fewest points inside C_F.
    pub min_foothold_points: usize,
    /// Step lengths to try, as fractions of the keyframes' stride, longest first: when no
    /// foothold is found (or it cannot be reached) the next, shorter one is tried.
    pub step_scales: Vec<f64>,
    /// d_h: the swing heel must land this close to its target, m (5 mm).
    pub heel_tolerance: f64,
    /// The leg that swings first.
    pub first_swing: Side,
    /// The goal counts as reached when the pelvis is this close to it (horizontally), m;
    /// `None`: one step length.
    pub goal_tolerance: Option<f64>,
    /// Resampling of the trajectory.
    pub resample: Resample,
    /// Most steps before giving up; `None`: three times the trajectory's length in steps,
    /// plus 20.
    pub max_steps: Option<usize>,
    /// How the swing ankle advances horizontally (B4 b): linearly in φ as in the method,
    /// or as in the keyframes.
    pub swing_path: SwingPath,
    /// Where the walking direction is measured from.
    pub steer_from: SteerFrom,
    /// Where the probe point is put.
    pub probe: ProbeRule,
}

impl Default for WalkOptions {
    fn default() -> WalkOptions {
        WalkOptions {
            max_turn: 40f64.to_radians(),
            foothold_radius: 0.1,
            max_step_height: 0.2,
            min_foothold_points: 3,
            step_scales: vec![1.0, 0.8, 0.6, 0.4],
            heel_tolerance: 0.005,
            first_swing: Side::Right,
            goal_tolerance: None,
            resample: Resample::Auto,
            max_steps: None,
            swing_path: SwingPath::Linear,
            steer_from: SteerFrom::FeetMidpoint,
            probe: ProbeRule::StanceRelative,
        }
    }
}

impl WalkOptions {
    /// Checks every option.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] naming the field.
    pub fn validate(&self) -> Result<()> {
        let positive = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidOption { field, value: v })
            }
        };
        positive("max_turn", self.max_turn)?;
        if self.max_turn > std::f64::consts::PI {
            return Err(Error::InvalidOption { field: "max_turn", value: self.max_turn });
        }
        positive("foothold_radius", self.foothold_radius)?;
        positive("max_step_height", self.max_step_height)?;
        positive("heel_tolerance", self.heel_tolerance)?;
        if self.step_scales.is_empty() {
            return Err(Error::InvalidOption { field: "step_scales", value: 0.0 });
        }
        for &s in &self.step_scales {
            positive("step_scales", s)?;
            if s > 2.0 {
                return Err(Error::InvalidOption { field: "step_scales", value: s });
            }
        }
        if let Some(t) = self.goal_tolerance {
            positive("goal_tolerance", t)?;
        }
        if let Resample::Spacing(s) = self.resample {
            positive("resample", s)?;
        }
        Ok(())
    }
}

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
    fn add(&mut self, o: &StageTimings) {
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
    pub heading: f64,
    /// Where the stance heel (of the next step) touches the ground.
    pub stance_heel: DVec3,
    /// Steps taken so far.
    pub steps: usize,
}

/// B2's result for one step length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootholdSearch {
    /// θ_turn, radians, left positive, within ±θ_turn^max.
    pub turn: f64,
    /// The new walking direction, radians.
    pub heading: f64,
    /// The step length w used (the swing heel's travel), m.
    pub stride: f64,
    /// The probe: p_f = w·v + x_hs, at the stance surface's height.
    pub probe: FootholdProbe,
    /// The foothold, if any.
    pub hit: Option<FootholdHit>,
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
    /// The foothold was on a bridged blind spot of the scan (see [`MostPoints`]).
    pub bridged: bool,
    /// θ_turn, radians, left positive.
    pub turn: f64,
    /// The step length w used, m.
    pub stride: f64,
    /// Time per stage, s.
    pub timings: StageTimings,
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
        error: f64,
    },
    /// The step limit was reached before the goal.
    StepLimit {
        /// Steps taken.
        steps: usize,
        /// The pelvis position, m.
        position: DVec3,
    },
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
    pub turn: f64,
    /// Step length w used, m.
    pub stride: f64,
    /// Time per stage, s.
    pub timings: StageTimings,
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
    pub max_turn: f64,
    /// Horizontal length of the pelvis path, sampled at every heel strike, m.
    pub path_length: f64,
    /// Simulated walking time, s.
    pub walk_time: f64,
    /// Time per stage, summed over the steps, s.
    pub timings: StageTimings,
    /// Total time generating steps, s.
    pub step_seconds: f64,
    /// The speed class walked at.
    pub speed: Speed,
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
}

impl Walk {
    /// The serde summary.
    pub fn summary(&self) -> WalkSummary {
        let t = &self.timings;
        let seconds =
            [("b2", t.b2), ("b3", t.b3), ("b4", t.b4), ("b5", t.b5), ("steps", self.step_seconds)]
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
            max_turn_deg: self.max_turn.to_degrees(),
            path_length_m: self.path_length,
            walk_time_s: self.walk_time,
            seconds,
            stop: self.stop,
            speed: self.speed,
        }
    }
}

/// The digital human walking: a body, its gait profile at one speed, and the solvers.
///
/// ```
/// use gait::{Walker, Speed, WalkOptions};
/// use pointenv::{Cylinder, RegionHit, Support, SurfaceSample, WalkSurface};
/// use glam::{DVec2, DVec3};
///
/// /// An endless flat floor at z = 0, sampled every 2 cm.
/// struct Floor;
/// impl WalkSurface for Floor {
///     fn regions_in_cylinder(&self, c: &Cylinder) -> Vec<RegionHit> {
///         if c.z_min > 0.0 || c.z_max < 0.0 { return vec![]; }
///         let n = (std::f64::consts::PI * c.radius * c.radius / 4e-4).round() as usize;
///         vec![RegionHit { region: 0, count: n, centroid: c.centre.extend(0.0) }]
///     }
///     fn support(&self, _: DVec2, _: f64, _: f64) -> Option<Support> {
///         Some(Support { z: 0.0, region: 0, bridged: false })
///     }
///     fn support_below(&self, p: DVec3, t: f64) -> Option<Support> { self.support(p.truncate(), p.z, t) }
///     fn region_count(&self) -> usize { 1 }
///     fn surface_samples(&self, _: f64) -> Vec<SurfaceSample> { vec![] }
/// }
///
/// let body = dhm::Body::new(1.70, dhm::Sex::Female, None)?;
/// let walker = Walker::with_bundled(body, Speed::Free)?;
/// let path = [DVec3::ZERO, DVec3::new(4.0, 0.0, 0.0)];
/// let walk = walker.walk(&Floor, &path, &WalkOptions::default())?;
/// assert!(walk.reached);
/// assert_eq!(walk.motion.poses.len(), 1 + 100 * walk.steps.len());
/// # Ok::<(), gait::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Walker {
    body: Body,
    profile: GaitProfile,
    two_link: TwoLinkLegIk,
}

impl Walker {
    /// A walker for `body` with the keyframes of `source` at `speed`.
    ///
    /// # Errors
    /// The source's errors; [`Error::DegenerateGait`].
    pub fn new(body: Body, source: &dyn GaitSource, speed: Speed) -> Result<Walker> {
        let profile = GaitProfile::new(body.skeleton(), source, speed)?;
        Ok(Walker { body, profile, two_link: TwoLinkLegIk::default() })
    }

    /// A walker with the bundled keyframe database's default subject.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_bundled(body: Body, speed: Speed) -> Result<Walker> {
        Walker::new(body, KeyframeDatabase::bundled_subject()?, speed)
    }

    /// The body.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// The gait profile (stride, step duration, keyframes).
    pub fn profile(&self) -> &GaitProfile {
        &self.profile
    }

    /// The B3 solver for these options.
    pub fn solver(&self, options: &WalkOptions) -> CcdIk {
        method_solver(options.heel_tolerance)
    }

    /// The state at the start of a walk: the keyframe F_{first_swing}(0) facing `heading`
    /// (radians), the pelvis above `position`, the stance heel on the walk surface under it.
    ///
    /// # Errors
    /// [`Error::NonFiniteTrajectory`] for a non-finite position or heading,
    /// [`Error::StartOffSurface`] when no walk surface is under the stance heel within the
    /// step height of `position.z`.
    pub fn start(
        &self,
        surface: &dyn WalkSurface,
        position: DVec3,
        heading: f64,
        first_swing: Side,
        options: &WalkOptions,
    ) -> Result<WalkState> {
        if !position.is_finite() || !heading.is_finite() {
            return Err(Error::NonFiniteTrajectory { index: 0, point: position });
        }
        let sk = self.body.skeleton();
        let stance = first_swing.opposite();
        let mut pose = sk.rest_pose();
        self.profile.keyframe(first_swing, 0).apply_to(&mut pose, heading);
        pose.root_position = DVec3::new(position.x, position.y, 0.0);
        let heel = leg_points_of(sk, &pose, stance).heel;
        let support = surface
            .support(heel.truncate(), position.z, options.max_step_height)
            .ok_or(Error::StartOffSurface { position })?;
        pose.root_position.z += support.z - heel.z;
        // The keyframe's trailing toe need not touch the floor exactly (mean joint angles on
        // this body's proportions): put it there with the leg's IK, the pelvis fixed.
        let toe = leg_points_of(sk, &pose, first_swing).toe_tip;
        if let Some(floor) = surface.support(toe.truncate(), support.z, options.max_step_height) {
            if (toe.z - floor.z).abs() > 1e-3 {
                let target = DVec3::new(toe.x, toe.y, floor.z);
                let sol = CcdIk::default().solve_leg(
                    sk,
                    &pose,
                    first_swing,
                    FootPoint::ToeTip,
                    target,
                )?;
                pose = sol.pose;
            }
        }
        let stance_heel = leg_points_of(sk, &pose, stance).heel;
        Ok(WalkState { pose, swing: first_swing, heading, stance_heel, steps: 0 })
    }

    /// B2 for one step length: the turn toward `reach_target` (clamped to θ_turn^max), the
    /// probe p_f = w·v + x_hs with w = `scale` × the stride, and the foothold there.
    ///
    /// # Errors
    /// [`Error::NonFiniteTrajectory`] for a non-finite reach target.
    pub fn foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        reach_target: DVec3,
        scale: f64,
        options: &WalkOptions,
    ) -> Result<FootholdSearch> {
        if !reach_target.is_finite() {
            return Err(Error::NonFiniteTrajectory { index: 0, point: reach_target });
        }
        let sk = self.body.skeleton();
        let x_hs = leg_points_of(sk, &state.pose, state.swing).heel;
        let origin = match options.steer_from {
            SteerFrom::FeetMidpoint => 0.5 * (x_hs + state.stance_heel),
            SteerFrom::Pelvis => state.pose.root_position,
        };
        let to_target = (reach_target - origin).truncate();
        let desired =
            if to_target.length() > 1e-9 { to_target.y.atan2(to_target.x) } else { state.heading };
        let turn = wrap(desired - state.heading).clamp(-options.max_turn, options.max_turn);
        let heading = state.heading + turn;
        let v = DVec2::new(heading.cos(), heading.sin());
        let stride = self.profile.stride() * scale;
        let p = match options.probe {
            ProbeRule::SwingHeel => x_hs.truncate() + stride * v,
            ProbeRule::StanceRelative => {
                let d = self.profile.landing(state.swing);
                let (fwd, left) = (d.x * scale, d.y);
                state.stance_heel.truncate() + fwd * v + left * v.perp()
            }
        };
        let probe = FootholdProbe {
            point: p.extend(state.stance_heel.z),
            radius: options.foothold_radius,
            half_height: options.max_step_height,
        };
        let hit = foothold.find(surface, &probe);
        Ok(FootholdSearch { turn, heading, stride, probe, hit })
    }

    /// B3: the target posture F_t for a foothold found by [`foothold`](Self::foothold)
    /// (the heel target is `search.hit`; without a hit, the probe point).
    ///
    /// # Errors
    /// Errors of the IK solver (non-finite input).
    pub fn target_posture(
        &self,
        state: &WalkState,
        search: &FootholdSearch,
        options: &WalkOptions,
    ) -> Result<TargetPosture> {
        Ok(self.posture_and_contact(state, search, options)?.0)
    }

    fn posture_and_contact(
        &self,
        state: &WalkState,
        search: &FootholdSearch,
        options: &WalkOptions,
    ) -> Result<(TargetPosture, StanceContact)> {
        let sk = self.body.skeleton();
        let swing = state.swing;
        let stance = swing.opposite();
        let heel = state.stance_heel;
        let yaw = leg_points_of(sk, &state.pose, stance).yaw();
        let contact = StanceContact::new(heel, toe_contact(sk, stance, heel, yaw));
        let target = search.hit.map_or(search.probe.point, |h| h.target);
        let posture = target_posture(
            sk,
            &self.solver(options),
            self.profile.keyframe(swing, FRAMES_PER_STEP),
            search.heading,
            search.turn,
            swing,
            &contact,
            yaw,
            target,
        )?;
        let contact = contact.with_toe_bias_for(sk, &posture.pose, stance);
        Ok((posture, contact))
    }

    /// One step (B2–B5) toward `reach_target` (B1 is the caller's: see
    /// [`walk`](Self::walk)). Tries the step lengths of `options.step_scales` in turn until
    /// one has a foothold the heel reaches; otherwise the walker stops, with the reason.
    ///
    /// # Errors
    /// [`Error::NonFiniteTrajectory`] for a non-finite target; solver errors.
    pub fn step(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        reach_target: DVec3,
        options: &WalkOptions,
    ) -> Result<StepOutcome> {
        let sk = self.body.skeleton();
        let mut timings = StageTimings::default();
        let mut first_probe = None;
        let mut unreachable: Option<(DVec3, f64)> = None;
        for &scale in &options.step_scales {
            let t = Instant::now();
            let search = self.foothold(surface, foothold, state, reach_target, scale, options)?;
            timings.b2 += t.elapsed().as_secs_f64();
            first_probe.get_or_insert(search.probe.point);
            let Some(hit) = search.hit else { continue };
            let t = Instant::now();
            let (posture, contact) = self.posture_and_contact(state, &search, options)?;
            timings.b3 += t.elapsed().as_secs_f64();
            if !posture.converged {
                unreachable = Some((hit.target, posture.error));
                continue;
            }
            let t = Instant::now();
            let input = StepInput {
                skeleton: sk,
                profile: &self.profile,
                swing: state.swing,
                start: &state.pose,
                target: &posture.pose,
                heading: state.heading,
                turn: search.turn,
                contact: &contact,
                target_floor: hit.target.z,
                swing_path: options.swing_path,
            };
            let curves = step_curves(&input)?;
            timings.b4 += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let frames = step_frames(sk, &self.profile, state.swing, &curves, &self.two_link);
            timings.b5 += t.elapsed().as_secs_f64();
            let last = frames.last().copied().unwrap_or(posture.pose);
            let heel_strike = leg_points_of(sk, &last, state.swing).heel;
            return Ok(StepOutcome::Stepped(Box::new(Step {
                side: state.swing,
                frames,
                heel_strike,
                heel_target: hit.target,
                region: hit.region,
                bridged: hit.bridged,
                turn: search.turn,
                stride: search.stride,
                timings,
            })));
        }
        let position = state.pose.root_position;
        Ok(StepOutcome::Stopped(match unreachable {
            Some((target, error)) => {
                StopReason::Unreachable { step: state.steps, position, target, error }
            }
            None => StopReason::NoFoothold {
                step: state.steps,
                position,
                probe: first_probe.unwrap_or(position),
            },
        }))
    }

    /// The state after `step` was taken from `state`.
    pub fn advance(&self, state: &WalkState, step: &Step) -> WalkState {
        let pose = step.frames.last().copied().unwrap_or(state.pose);
        WalkState {
            pose,
            swing: state.swing.opposite(),
            heading: state.heading + step.turn,
            stance_heel: step.heel_strike,
            steps: state.steps + 1,
        }
    }

    /// Walks along `trajectory` (S^0, points on the walk surfaces) with the method's
    /// foothold rule ([`MostPoints`]).
    ///
    /// # Errors
    /// As [`walk_with`](Self::walk_with).
    pub fn walk(
        &self,
        surface: &impl WalkSurface,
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
        let step_length = self.profile.step_length();
        let spacing = match options.resample {
            Resample::Auto => Some(step_length),
            Resample::Spacing(s) => Some(s),
            Resample::Off => None,
        };
        let path = resample(trajectory, spacing);
        let n = path.len();
        let goal = path[n - 1];
        let tolerance = options.goal_tolerance.unwrap_or(step_length);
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
            frame_time: self.profile.step_duration() / FRAMES_PER_STEP as f64,
            poses: vec![state.pose],
        };
        let mut footprints =
            vec![Footprint { position: state.stance_heel, side: options.first_swing.opposite() }];
        let mut steps = Vec::new();
        let mut timings = StageTimings::default();
        let mut step_seconds = 0.0;
        let mut max_turn: f64 = 0.0;
        let mut path_length = 0.0;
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
            step_seconds += t.elapsed().as_secs_f64();
            match outcome {
                StepOutcome::Stepped(step) => {
                    let next = self.advance(&state, &step);
                    path_length += (next.pose.root_position - pelvis).truncate().length();
                    max_turn = max_turn.max(step.turn.abs());
                    timings.add(&step.timings);
                    footprints.push(Footprint { position: step.heel_strike, side: step.side });
                    steps.push(StepRecord {
                        side: step.side,
                        heel_strike: step.heel_strike,
                        heel_target: step.heel_target,
                        bridged: step.bridged,
                        turn: step.turn,
                        stride: step.stride,
                        timings: step.timings,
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
        let walk_time = steps.len() as f64 * self.profile.step_duration();
        Ok(Walk {
            motion,
            steps,
            footprints,
            reached,
            stop,
            max_turn,
            path_length,
            walk_time,
            timings,
            step_seconds,
            speed: self.profile.speed(),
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

/// The polyline resampled every `spacing` metres (vertices kept); consecutive duplicates
/// dropped.
fn resample(path: &[DVec3], spacing: Option<f64>) -> Vec<DVec3> {
    let mut out: Vec<DVec3> = Vec::with_capacity(path.len());
    for &p in path {
        if let Some(&last) = out.last() {
            let d: DVec3 = p - last;
            if d.length() < 1e-9 {
                continue;
            }
            if let Some(s) = spacing {
                let pieces = (d.length() / s).ceil().max(1.0) as usize;
                for i in 1..pieces {
                    out.push(last + d * (i as f64 / pieces as f64));
                }
            }
        }
        out.push(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_keeps_vertices() {
        let p = [DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
        let r = resample(&p, Some(0.3));
        assert_eq!(r.len(), 9);
        assert!(r.contains(&p[1]));
        assert_eq!(*r.last().unwrap(), p[2]);
        assert_eq!(resample(&p, None).len(), 3);
        assert_eq!(resample(&[DVec3::ZERO, DVec3::ZERO], Some(0.3)).len(), 1);
    }
}
