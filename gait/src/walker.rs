//! The walker: one step at a time (SPEC B1–B5), and whole walks along a target trajectory
//! S^0.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use dhm::{Body, CcdIk, FootPoint, IkGoal, IkSolver, LegIk, Motion, Pose, Side, TwoLinkLegIk};
use glam::{DVec2, DVec3};
use pointenv::{RegionId, WalkSurface};
use serde::{Deserialize, Serialize};

use crate::curves::{step_curves, wrap, StepInput, SwingPath};
use crate::database::KeyframeDatabase;
use crate::error::{Error, Result};
use crate::foothold::{Foothold, FootholdHit, FootholdProbe, MostPoints};
use crate::footing::{self, fitting_heel, sole_count, Footing, Sole, FOOT_BREADTH_PER_STATURE};
use crate::kinematics::{flat_foot_length, toe_contact_on_slope};
use crate::kinematics::{leg_points_of, StanceContact};
use crate::motion::step_frames;
use crate::posture::{method_solver, target_posture, PostureIk, TargetPosture};
use crate::posture::{PostureHints, STAIR_KNEE_SLACK, STAIR_STANCE_KNEE_STEPS};
use crate::profile::{GaitProfile, FRAMES_PER_STEP};
use crate::source::{GaitSource, Speed};
use crate::stair_posture::stair_posture;
use crate::stairs::{
    clearance, heel_on_tread, riser_in_reach, slope_step_scale, swing_ground, toe_clear_of, Ahead,
    HEEL_MARGIN, LEVEL_GRADE, MIN_APPROACH_STEP, MIN_TREAD, REACH_SLACK, STAIR_RISE,
};
use crate::terrain::{self, RISER_MIN};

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
    /// The foothold rule's fewest points inside C_F (default 3): a region with fewer
    /// there (`pointenv::RegionHit::count`) is no foothold, so an environment that is not
    /// a scan must count its surface samples, not report one hit per region.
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
    /// How a stair is climbed: a tread a step, or both feet on each tread.
    pub stair_pattern: StairPattern,
    /// Risers higher than this are climbed (and descended) step-to whatever
    /// `stair_pattern` says, m.
    pub comfortable_riser_m: f64,
    /// Clearance the swing foot keeps over a nosing, added to the keyframes' ankle heights
    /// over a stair, m.
    pub stair_clearance_m: f64,
}

/// Step lengths (shares of the stride) tried last in a corner sharper than θ_turn^max: a
/// turn nearly on the spot, as people turn on a half landing (a 180° turn at 40° a step
/// takes five steps; a 1.2 m landing holds no five full steps).
/// One way [`Walker::step`] tries to put the swing foot down.
#[derive(Debug, Clone, Copy)]
enum Try {
    /// A stride of this fraction of the profile's step length.
    Stride(f64),
    /// Beside the stance heel on the stance foot's tread (step-to).
    Join,
    /// Beside the stance heel, turning on the spot.
    Pivot,
}

/// A try of [`Walker::step`]: its turn, its kind, and whether the foot may overhang a
/// nosing.
#[derive(Debug, Clone, Copy)]
struct Choice {
    turn: f64,
    kind: Try,
    overhang: bool,
}

/// What one try of [`Walker::step`] came to; each refusal keeps its probe point.
enum Attempt {
    Stepped(Box<Step>),
    /// No foothold under the probe.
    NoHit(DVec3),
    /// A riser too high this way.
    Blocked(DVec3, BlockedRiser),
    /// The sole does not fit at the target; `true` if it would, overhanging a nosing.
    OffEdge(DVec3, DVec3, bool),
    /// The heel cannot reach the target: the target and the IK error.
    Unreachable(DVec3, DVec3, f64),
}

const PIVOT_SCALES: [f64; 2] = [0.25, 0.1];
/// A landing foot whose toe tip lies this far below its tread (m) is lifted to stand on its
/// forefoot: 3 mm, below the scans' noise but above the solver's 5 mm heel tolerance's
/// share at the toe.
const FOREFOOT_SINK_M: f64 = 0.003;
/// Turns smaller than this (radians, 5°) have no fallback turns: straight on is as good.
const FALLBACK_TURN_MIN: f64 = 0.087;

/// How a stair is walked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StairPattern {
    /// Step-over: each step goes one tread beyond the stance foot (adults' reciprocal stair
    /// gait).
    StepOver,
    /// Step-to: the swing foot joins the stance foot on its tread before the other foot goes
    /// on (the pattern of many older people, and of anyone on high risers).
    StepTo,
}

/// Default [`WalkOptions::comfortable_riser_m`]: 0.18 m, the largest riser ISO 21542 (and
/// most building codes) allows on a public stair; higher risers are walked step-to.
pub const COMFORTABLE_RISER: f64 = 0.18;
/// Default [`WalkOptions::stair_clearance_m`]: 4 cm. Measured toe clearance over a stair
/// nosing is about 3–5 cm in young and old adults (ascent: ≈ 3.5–4 cm; descent heel
/// clearance ≈ 3–4 cm: Hamel et al. 2005, *Gait & Posture* 21:135–140; Begg et al. on
/// minimum foot clearance); the walker aims at the middle of that.
pub const STAIR_CLEARANCE: f64 = 0.04;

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
            stair_pattern: StairPattern::StepOver,
            comfortable_riser_m: COMFORTABLE_RISER,
            stair_clearance_m: STAIR_CLEARANCE,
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
        positive("comfortable_riser_m", self.comfortable_riser_m)?;
        if !(self.stair_clearance_m.is_finite() && self.stair_clearance_m >= 0.0) {
            return Err(Error::InvalidOption {
                field: "stair_clearance_m",
                value: self.stair_clearance_m,
            });
        }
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
    /// Pitch of the ground under the stance foot along the heading, radians (uphill
    /// positive; 0 on the level and on grades under [`LEVEL_GRADE`]).
    pub stance_slope: f64,
    /// Pitch of the ground under the swing foot where it stands (the last step's stance
    /// foot), radians, as `stance_slope`.
    #[serde(default)]
    pub swing_slope: f64,
    /// Height the last step put the stance heel above the one before, m (a riser climbed,
    /// negative descended; 0 on the level and at the start).
    #[serde(default)]
    pub last_rise: f64,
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
    /// The step goes up or down a riser: how.
    pub stair: Option<StairStep>,
    /// A riser ahead the walker may not take (higher than the profile's step height).
    pub blocked: Option<BlockedRiser>,
    /// Grade (rise over run) of the ground at the landing along the heading; 0 on the level.
    pub landing_grade: f64,
}

/// A step up or down a riser, as B2 planned it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StairStep {
    /// Height of the landing tread above the tread the swing foot leaves (the riser the
    /// step crosses), m (negative down).
    pub rise: f64,
    /// Depth of the landing tread along the heading, m (`None`: a landing or floor deeper
    /// than the scan).
    pub tread_depth: Option<f64>,
    /// A step-to step: the swing foot joins the stance foot on its tread.
    pub join: bool,
}

/// A riser too high for the profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BlockedRiser {
    /// Its height, m (positive: up).
    pub riser_m: f64,
    /// The middle of its edge under the swing foot's line, m.
    pub at: DVec3,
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
    /// The step went up or down a riser.
    pub stair: Option<StairStep>,
    /// The swing toe tip's smallest height above the ground under it over the swing
    /// (φ ≥ 0.25, after toe-off, to the frame before heel strike), m: over the nosings on a
    /// stair step, over the floor otherwise.
    pub toe_clearance: f64,
    /// Pitch of the ground at the landing along the heading, radians (0: level).
    pub landing_slope: f64,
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
    /// A riser higher than the profile's step height (`max_step_height`) is in the way.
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
    /// The step went up or down a riser.
    pub stair: Option<StairStep>,
    /// The swing toe's smallest clearance over the ground (see [`Step::toe_clearance`]), m.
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
            stair_steps: self.steps.iter().filter(|s| s.stair.is_some()).count(),
            min_toe_clearance_m: self.min_toe_clearance_stair(),
            min_toe_clearance_level_m: self.min_toe_clearance_level(),
        }
    }
}

/// The digital human walking: a body, its gait profile at one speed, and the IK solvers.
///
/// The solvers are the method's by default and each can be swapped for a tool's own
/// ([`with_posture_solver`](Self::with_posture_solver),
/// [`with_start_solver`](Self::with_start_solver), [`with_leg_solver`](Self::with_leg_solver));
/// the traits' docs ([`IkSolver`], [`LegIk`]) say what the walker relies on.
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
#[derive(Clone)]
pub struct Walker {
    body: Body,
    profile: GaitProfile,
    /// B3's whole-body solve.
    posture_solver: Arc<dyn IkSolver + Send + Sync>,
    /// The start's trailing toe put on the floor.
    start_solver: Arc<dyn IkSolver + Send + Sync>,
    /// Every closed-form leg solve: B5's frames, B3's finish, the stair posture.
    leg_solver: Arc<dyn LegIk + Send + Sync>,
}

impl std::fmt::Debug for Walker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // (the solvers are trait objects, without `Debug`)
        f.debug_struct("Walker")
            .field("body", &self.body)
            .field("profile", &self.profile)
            .finish_non_exhaustive()
    }
}

impl Walker {
    /// A walker for `body` with the keyframes of `source` at `speed`.
    ///
    /// # Errors
    /// The source's errors; [`Error::DegenerateGait`].
    pub fn new(body: Body, source: &dyn GaitSource, speed: Speed) -> Result<Walker> {
        let profile = GaitProfile::new(body.skeleton(), source, speed)?;
        Ok(Walker {
            body,
            profile,
            // (its tolerance is replaced by the walk's `heel_tolerance` at every solve)
            posture_solver: Arc::new(method_solver(WalkOptions::default().heel_tolerance)),
            start_solver: Arc::new(CcdIk::default()),
            leg_solver: Arc::new(TwoLinkLegIk::default()),
        })
    }

    /// This walker with `solver` for B3's target posture F_t: the swing heel onto x_ht
    /// from the keyframe posture, by [`IkSolver::solve_within`] to the walk's
    /// [`WalkOptions::heel_tolerance`] d_h, a few solves per try (stance-knee trials,
    /// toes levelled between solves). The walker keeps the returned pose and judges it by
    /// its own forward kinematics; what else moves is the solver's business (the default,
    /// [`method_solver`], keeps the hips symmetric and the stance toe planted, the pelvis
    /// moving). Over a riser the walker sets F_t in closed form first (the leg solver) and
    /// calls this solver only when that misses.
    pub fn with_posture_solver(mut self, solver: impl IkSolver + Send + Sync + 'static) -> Walker {
        self.posture_solver = Arc::new(solver);
        self
    }

    /// This walker with `solver` for the start of a walk: the first swing leg's toe tip onto
    /// the floor (within the solver's own tolerance), the pelvis fixed (default:
    /// [`CcdIk::default`]).
    pub fn with_start_solver(mut self, solver: impl IkSolver + Send + Sync + 'static) -> Walker {
        self.start_solver = Arc::new(solver);
        self
    }

    /// This walker with `solver` for every closed-form leg solve, in the pelvis frame: the
    /// swing ankle onto its path in each of a step's 100 frames (B5), B3's finish of a solve
    /// within 2 cm, and both legs of the stair posture (default: [`TwoLinkLegIk`]).
    pub fn with_leg_solver(mut self, solver: impl LegIk + Send + Sync + 'static) -> Walker {
        self.leg_solver = Arc::new(solver);
        self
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
        // (a heel in a hole of a sparse scan stands on the floor around it)
        let support =
            footing::support_near(surface, heel.truncate(), position.z, options.max_step_height)
                .ok_or(Error::StartOffSurface { position })?;
        pose.root_position.z += support.z - heel.z;
        // The keyframe's trailing toe need not touch the floor exactly (mean joint angles on
        // this body's proportions): put it there with the leg's IK, the pelvis fixed.
        let toe = leg_points_of(sk, &pose, first_swing).toe_tip;
        if let Some(floor) = surface.support(toe.truncate(), support.z, options.max_step_height) {
            if (toe.z - floor.z).abs() > 1e-3 {
                let target = DVec3::new(toe.x, toe.y, floor.z);
                let goal = IkGoal { side: first_swing, effector: FootPoint::ToeTip, target };
                pose = self.start_solver.solve(sk, &pose, &goal)?.pose;
            }
        }
        let stance_heel = leg_points_of(sk, &pose, stance).heel;
        let dir = DVec2::new(heading.cos(), heading.sin());
        let stance_slope = level_or(terrain::grade(surface, stance_heel, dir)).atan();
        Ok(WalkState {
            pose,
            swing: first_swing,
            heading,
            stance_heel,
            steps: 0,
            stance_slope,
            swing_slope: stance_slope,
            last_rise: 0.0,
        })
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
        let turn = self
            .wanted_turn(state, reach_target, options)
            .clamp(-options.max_turn, options.max_turn);
        self.foothold_turning(surface, foothold, state, turn, scale, options)
    }

    /// B2 for one step length and a given turn θ_turn (radians, left positive, within
    /// θ_turn^max): the probe p_f = w·v + x_hs and the foothold there.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for a turn beyond θ_turn^max or not finite.
    pub fn foothold_turning(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        turn: f64,
        scale: f64,
        options: &WalkOptions,
    ) -> Result<FootholdSearch> {
        self.stride_foothold(surface, foothold, state, turn, scale, options, false)
    }

    /// [`foothold_turning`](Self::foothold_turning), with `join`: a swing foot on another
    /// tread than the stance foot joins it beside the stance heel (step-to) whatever the
    /// stair pattern.
    #[allow(clippy::too_many_arguments)]
    fn stride_foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        turn: f64,
        scale: f64,
        options: &WalkOptions,
        join: bool,
    ) -> Result<FootholdSearch> {
        if !(turn.abs() <= options.max_turn + 1e-12) {
            return Err(Error::InvalidOption { field: "turn", value: turn });
        }
        let sk = self.body.skeleton();
        let x_hs = leg_points_of(sk, &state.pose, state.swing).heel;
        let heading = state.heading + turn;
        let v = DVec2::new(heading.cos(), heading.sin());
        let stance_z = state.stance_heel.z;
        let d = self.profile.landing(state.swing);
        let (fwd, left) = match options.probe {
            ProbeRule::SwingHeel => {
                let rel = x_hs.truncate() + self.profile.stride() * scale * v
                    - state.stance_heel.truncate();
                (rel.dot(v), rel.dot(v.perp()))
            }
            ProbeRule::StanceRelative => (d.x * scale, d.y),
        };
        let line = state.stance_heel.truncate() + left * v.perp();
        let at = |f: f64| line + f * v;
        let foot = flat_foot_length(sk, state.swing);
        let mut search = FootholdSearch {
            turn,
            heading,
            stride: self.profile.stride() * scale,
            probe: FootholdProbe {
                point: at(fwd).extend(stance_z),
                radius: options.foothold_radius,
                half_height: options.max_step_height,
            },
            hit: None,
            stair: None,
            blocked: None,
            landing_grade: 0.0,
        };
        // Step-to: a swing foot still on the tread below (or above) joins the stance foot.
        let swing_toe = leg_points_of(sk, &state.pose, state.swing).toe_tip;
        let dz = stance_z - swing_toe.z;
        let riser = riser_between_feet(state, swing_toe);
        let step_to = join
            || options.stair_pattern == StairPattern::StepTo
            || riser > options.comfortable_riser_m;
        if riser > STAIR_RISE && step_to {
            // Beside the stance heel, moved back if the next riser up is nearer on this
            // foot's line (a scanned tread's edge is ragged across the stair). Only the
            // forefoot's half is searched: behind it, going down, lies the nosing above.
            let reach_up = options.max_step_height + RISER_MIN;
            let from = at(0.0).extend(stance_z);
            let edge = terrain::first_higher(surface, from, v, 0.5 * foot, foot, reach_up);
            let heel = toe_clear_of(0.0, (edge < foot).then_some(edge), foot);
            search.stride = (at(heel) - x_hs.truncate()).length();
            let j = self.tread_foothold(
                surface,
                foothold,
                search,
                at(heel),
                stance_z,
                dz,
                None,
                true,
                foot,
            );
            return Ok(j);
        }
        let reach = d.x.max(fwd) * REACH_SLACK + foot + HEEL_MARGIN;
        // A stance heel overhanging the nosing behind (see `stairs::toe_clear_of`) stands over
        // the tread below: the scan starts where the stance foot is supported.
        let start = terrain::supported_from(surface, line.extend(stance_z), v, 0.5 * foot);
        let mut profile = terrain::scan(
            surface,
            (line + start * v).extend(stance_z),
            v,
            reach - start,
            options.max_step_height,
        );
        profile.shift(start);
        profile.drop_notches(MIN_TREAD);
        if riser_in_reach(&profile, fwd, foot).is_some() {
            let r = profile.risers[0];
            if r.rise().abs() > options.max_step_height {
                search.blocked = Some(BlockedRiser {
                    riser_m: r.rise(),
                    at: at(r.distance).extend(r.from.max(r.to)),
                });
                return Ok(search);
            }
            // The next riser: edges closer than a tread can be are a ragged scanned nosing.
            let next = profile.risers.iter().skip(1).find(|n| n.distance - r.distance >= MIN_TREAD);
            let depth = next.map(|n| n.distance - r.distance);
            let next_up = next.filter(|n| n.rise() > 0.0).map(|n| {
                let from = (line + r.distance * v).extend(n.from);
                // the highest surface within the riser plus the step threshold above the tread
                let (reach, depth) = (n.rise() + RISER_MIN, n.distance - r.distance);
                r.distance + terrain::first_higher(surface, from, v, 0.0, depth, reach)
            });
            let onto = toe_clear_of(heel_on_tread(r.distance, depth, foot, fwd), next_up, foot);
            let before = r.distance - foot - HEEL_MARGIN;
            let onto_ok = onto <= d.x * REACH_SLACK;
            let approach = before >= MIN_APPROACH_STEP
                && (!onto_ok || (before - fwd).abs() < (onto - fwd).abs());
            if !approach {
                search.stride = (at(onto) - x_hs.truncate()).length();
                let (z, rise) = (r.to, r.rise());
                let t = self.tread_foothold(
                    surface,
                    foothold,
                    search,
                    at(onto),
                    z,
                    rise,
                    depth,
                    false,
                    foot,
                );
                return Ok(t);
            }
            search.probe.point = at(before).extend(stance_z);
            search.stride = self.profile.stride() * before / d.x.max(1e-9);
        } else {
            // slopes: shorter steps on steep grades (see `slope_step_scale`)
            let g = level_or(terrain::grade(surface, at(fwd).extend(stance_z), v))
                .abs()
                .max(state.stance_slope.tan().abs());
            let k = slope_step_scale(g);
            if k < 1.0 {
                search.probe.point = at(fwd * k).extend(stance_z);
                search.stride *= k;
            }
        }
        search.hit = foothold.find(surface, &search.probe);
        if let Some(h) = search.hit {
            search.landing_grade = level_or(terrain::grade(surface, h.target, v));
            // No riser ahead of the stance foot, but the swing foot comes from the tread below
            // (or above) it: onto a landing the stance foot reached first, it still crosses
            // that riser, and its swing must clear the nosing. (On a ramp the slope explains
            // the height between the feet.)
            let rise = h.target.z - swing_toe.z;
            let level = search.landing_grade.abs() <= LEVEL_GRADE
                && state.stance_slope.tan().abs() <= LEVEL_GRADE
                && state.swing_slope.tan().abs() <= LEVEL_GRADE;
            if level && rise.abs() > STAIR_RISE && (h.target.z - stance_z).abs() < STAIR_RISE {
                search.stair = Some(StairStep { rise, tread_depth: None, join: false });
            }
        }
        Ok(search)
    }

    /// B2 for a pivot: the swing heel put down beside the stance heel (a step width to the
    /// side, no step forward), turned by `turn`, on the stance surface: how people turn on
    /// a landing too small for a turning step.
    fn pivot_foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        turn: f64,
    ) -> FootholdSearch {
        let sk = self.body.skeleton();
        let x_hs = leg_points_of(sk, &state.pose, state.swing).heel;
        let heading = state.heading + turn;
        let v = DVec2::from_angle(heading);
        let beside = state.stance_heel.truncate() + self.profile.landing(state.swing).y * v.perp();
        let probe = FootholdProbe {
            point: beside.extend(state.stance_heel.z),
            radius: self.profile.stride().min(0.1),
            half_height: RISER_MIN,
        };
        FootholdSearch {
            turn,
            heading,
            stride: (beside - x_hs.truncate()).length(),
            probe,
            hit: foothold.find(surface, &probe),
            stair: None,
            blocked: None,
            landing_grade: 0.0,
        }
    }

    /// B2 on a stair: the tread whose points fill C_F best at the tread's height (C_F put at
    /// the tread's middle, no taller than half the risers either side, so a neighbouring
    /// tread cannot win), the heel target at `heel` on it.
    #[allow(clippy::too_many_arguments)]
    fn tread_foothold(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        mut search: FootholdSearch,
        heel: DVec2,
        tread_z: f64,
        rise: f64,
        depth: Option<f64>,
        join: bool,
        foot: f64,
    ) -> FootholdSearch {
        let half_depth = depth.map_or(0.15, |d| 0.5 * d);
        // C_F is centred under the foot's middle, not its heel: the heel lands near a tread's
        // edge (or overhangs it going up a short going), where a cylinder at the heel would
        // hold half as many of the tread's points, and a scanned tread has few to spare.
        let v = DVec2::new(search.heading.cos(), search.heading.sin());
        let mid = heel + 0.5 * foot * v;
        search.probe = FootholdProbe {
            point: mid.extend(tread_z),
            radius: search.probe.radius.min(0.45 * 2.0 * half_depth),
            half_height: (0.45 * rise.abs()).clamp(0.015, search.probe.half_height),
        };
        search.stair = Some(StairStep { rise, tread_depth: depth, join });
        // A heel overhanging the nosing behind (a going shorter than the foot, going up:
        // see `stairs::toe_clear_of`) stands at the height of the tread under the midfoot.
        search.hit = foothold.find(surface, &search.probe).map(|mut h| {
            let on_tread = surface.support(heel, tread_z, RISER_MIN);
            let under_foot = on_tread.or_else(|| {
                surface
                    .support(mid, tread_z, RISER_MIN)
                    .map(|s| pointenv::Support { region: s.region, ..s })
            });
            if let Some(s) = under_foot {
                h.target = heel.extend(s.z);
                h.region = s.region;
            }
            h
        });
        search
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
        let slope = state.stance_slope;
        let toe = toe_contact_on_slope(sk, stance, heel, yaw, slope);
        let contact = StanceContact { slope, ..StanceContact::new(heel, toe) };
        let target = search.hit.map_or(search.probe.point, |h| h.target);
        let hints = match search.stair {
            Some(_) => PostureHints {
                knee_slack: STAIR_KNEE_SLACK,
                stance_knee_steps: &STAIR_STANCE_KNEE_STEPS,
                min_pitch: 0.0,
            },
            None => PostureHints { min_pitch: search.landing_grade.atan(), ..PostureHints::LEVEL },
        };
        let key = self.profile.keyframe(swing, FRAMES_PER_STEP);
        // Over a riser the pelvis height is set first and the legs solved in closed form
        // (module `stair_posture`); the CCD search stays as the fallback.
        let direct = search.stair.and_then(|_| {
            let (leg, tol) = (&*self.leg_solver, options.heel_tolerance);
            stair_posture(
                sk,
                leg,
                key,
                search.heading,
                search.turn,
                swing,
                &contact,
                yaw,
                target,
                tol,
            )
        });
        if let Some(posture) = direct.filter(|p| p.converged) {
            let contact = contact.with_toe_bias_for(sk, &posture.pose, stance);
            return Ok((posture, contact));
        }
        let ik = PostureIk {
            solver: &*self.posture_solver,
            leg: &*self.leg_solver,
            tolerance: options.heel_tolerance,
        };
        let posture = target_posture(
            sk,
            &ik,
            key,
            search.heading,
            search.turn,
            swing,
            &contact,
            yaw,
            target,
            &hints,
        )?;
        let contact = contact.with_toe_bias_for(sk, &posture.pose, stance);
        Ok((posture, contact))
    }

    /// [`stairs::flight_ahead`] from the stance foot's middle along the heading.
    fn flight_ahead(
        &self,
        surface: &dyn WalkSurface,
        state: &WalkState,
        options: &WalkOptions,
    ) -> Ahead {
        let dir = DVec2::from_angle(state.heading);
        let foot = flat_foot_length(self.body.skeleton(), state.swing);
        let origin = state.stance_heel + (0.5 * foot * dir).extend(0.0);
        let reach = self.profile.landing(state.swing).x * REACH_SLACK;
        crate::stairs::flight_ahead(surface, origin, dir, reach, options.max_step_height)
    }

    /// The sole of the `side` foot (see [`crate::footing`]).
    fn sole(&self, side: Side) -> Sole {
        let sk = self.body.skeleton();
        let breadth = FOOT_BREADTH_PER_STATURE * self.body.dimensions().stature;
        Sole { length: flat_foot_length(sk, side), half_width: 0.5 * breadth }
    }

    /// The turn toward `reach_target` before clamping to θ_turn^max (radians, + left),
    /// measured from where [`WalkOptions::steer_from`] says.
    fn wanted_turn(&self, state: &WalkState, reach_target: DVec3, options: &WalkOptions) -> f64 {
        let x_hs = leg_points_of(self.body.skeleton(), &state.pose, state.swing).heel;
        let origin = match options.steer_from {
            SteerFrom::FeetMidpoint => 0.5 * (x_hs + state.stance_heel),
            SteerFrom::Pelvis => state.pose.root_position,
        };
        let to_target = (reach_target - origin).truncate();
        let desired =
            if to_target.length() > 1e-9 { to_target.y.atan2(to_target.x) } else { state.heading };
        wrap(desired - state.heading)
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
        if !reach_target.is_finite() {
            return Err(Error::NonFiniteTrajectory { index: 0, point: reach_target });
        }
        let sk = self.body.skeleton();
        let mut timings = StageTimings::default();
        // On a flight the feet stay square to the treads; the turn toward the target waits
        // for the landing (or, on winders, comes with the risers' bearing).
        let ahead = self.flight_ahead(surface, state, options);
        let square = ahead.square_turn();
        let wanted_turn = self.wanted_turn(state, reach_target, options);
        // A corner sharper than θ_turn^max cannot be turned in one step: the walker shortens
        // the step by θ_turn^max / θ_wanted (never below the shortest step scale), so the
        // next steps turn on a smaller radius (r = stride / (2 sin(θ/2))) instead of
        // overshooting the corner: on a switchback landing a full stride lands off it.
        let wanted = if square.is_some() { 0.0 } else { wanted_turn.abs() };
        let shortest = options.step_scales.iter().copied().fold(f64::INFINITY, f64::min);
        let corner_cap = if wanted > options.max_turn {
            (options.max_turn / wanted).max(shortest)
        } else {
            f64::INFINITY
        };
        let mut scales: Vec<f64> = options.step_scales.iter().map(|&s| s.min(corner_cap)).collect();
        if corner_cap.is_finite() {
            // turning on the spot, as on a half landing: the shortest steps last
            scales.extend(PIVOT_SCALES.iter().filter(|&&p| p < shortest));
        }
        scales.dedup();
        // The turn toward the reach target (squared to the flight) first; where no step
        // length of it finds ground (a landing that turns, winders, a narrow stair's open
        // side), half that turn, then straight on: the next step turns the rest.
        let toward = wanted_turn.clamp(-options.max_turn, options.max_turn);
        let turn = square.map_or(toward, |t| t.clamp(-options.max_turn, options.max_turn));
        let mut turns = vec![turn];
        if turn.abs() > FALLBACK_TURN_MIN {
            turns.extend([0.5 * turn, 0.0]);
        }
        if square.is_some() && (toward - turn).abs() > FALLBACK_TURN_MIN {
            turns.push(toward);
        }
        let first_turn = turns[0];
        // A foot turned off a flight's bearing as it steps up (onto a landing, or across a
        // square riser) rests wholly on its tread at first; its heel over the nosing behind
        // (made for goings shorter than the foot, walked square to them) only if nothing
        // else fits: a foot turned onto a landing with its heel over the nosing leaves the
        // other foot no room beside it. Along the risers' bearing, on winders whose risers
        // show none, and going down (toes over the nosing ahead), overhanging is how people
        // walk stairs.
        let may_overhang = |t: f64| {
            t.abs() <= FALLBACK_TURN_MIN
                || ahead == Ahead::Flight(None)
                || (square.is_some() && t == turn)
        };
        // A swing foot a tread below (or above) the stance foot: where no stride fits (a
        // landing too small to step across while it turns), it joins the stance foot.
        let swing_toe = leg_points_of(sk, &state.pose, state.swing).toe_tip;
        let apart = riser_between_feet(state, swing_toe) > STAIR_RISE;
        // each turn at each step length; then, feet on two treads, each turn as a join; last,
        // in a sharp corner, each turn as a pivot (the feet side by side)
        let tries: Vec<(f64, Try)> = turns
            .iter()
            .flat_map(|&t| scales.iter().map(move |&s| (t, Try::Stride(s))))
            .chain(turns.iter().filter(|_| apart).map(|&t| (t, Try::Join)))
            .chain(turns.iter().filter(|_| corner_cap.is_finite()).map(|&t| (t, Try::Pivot)))
            .collect();
        let mut blocked = None;
        let mut unreachable: Option<(DVec3, f64)> = None;
        // the first foothold refused because the sole does not fit there
        let mut off_edge: Option<DVec3> = None;
        let mut first_probe = None;
        // first every try as `may_overhang` says; then, again, those refused only because
        // the foot may not overhang, now allowed to
        let mut deferred = Vec::new();
        let mut pass: Vec<(f64, Try, bool)> =
            tries.iter().map(|&(t, kind)| (t, kind, may_overhang(t))).collect();
        for round in 0..2 {
            for &(turn, kind, overhang) in &pass {
                let attempt = self.attempt(
                    surface,
                    foothold,
                    state,
                    Choice { turn, kind, overhang },
                    options,
                    &mut timings,
                )?;
                match attempt {
                    Attempt::Stepped(step) => return Ok(StepOutcome::Stepped(step)),
                    Attempt::NoHit(probe) => {
                        first_probe.get_or_insert(probe);
                    }
                    Attempt::Blocked(probe, b) => {
                        first_probe.get_or_insert(probe);
                        if turn == first_turn {
                            blocked.get_or_insert(b);
                        }
                    }
                    Attempt::OffEdge(probe, target, fits_overhanging) => {
                        first_probe.get_or_insert(probe);
                        off_edge.get_or_insert(target);
                        if fits_overhanging && round == 0 {
                            deferred.push((turn, kind));
                        }
                    }
                    Attempt::Unreachable(probe, target, error) => {
                        first_probe.get_or_insert(probe);
                        unreachable = Some((target, error));
                    }
                }
            }
            pass = deferred.drain(..).map(|(t, kind)| (t, kind, true)).collect();
        }
        let position = state.pose.root_position;
        if let Some(b) = blocked {
            return Ok(StepOutcome::Stopped(StopReason::StepTooHigh {
                step: state.steps,
                riser_m: b.riser_m,
                at: b.at,
                limit_m: options.max_step_height,
            }));
        }
        Ok(StepOutcome::Stopped(match unreachable {
            Some((target, error)) => {
                StopReason::Unreachable { step: state.steps, position, target, error }
            }
            None => StopReason::NoFoothold {
                step: state.steps,
                position,
                probe: off_edge.or(first_probe).unwrap_or(position),
            },
        }))
    }

    /// One way of putting the swing foot down (B2, the sole's fit, B3, B4–B5).
    #[allow(clippy::too_many_arguments)]
    fn attempt(
        &self,
        surface: &dyn WalkSurface,
        foothold: &dyn Foothold,
        state: &WalkState,
        choice: Choice,
        options: &WalkOptions,
        timings: &mut StageTimings,
    ) -> Result<Attempt> {
        let sk = self.body.skeleton();
        let Choice { turn, kind, overhang } = choice;
        let t = Instant::now();
        let mut search = match kind {
            Try::Stride(scale) => {
                self.foothold_turning(surface, foothold, state, turn, scale, options)?
            }
            Try::Join => {
                self.stride_foothold(surface, foothold, state, turn, 1.0, options, true)?
            }
            Try::Pivot => self.pivot_foothold(surface, foothold, state, turn),
        };
        timings.b2 += t.elapsed().as_secs_f64();
        let probe = search.probe.point;
        // A riser too high this way: another turn or length may avoid it (an open side
        // seen while turning on a landing); if none does, the walk stops at it.
        if let Some(b) = search.blocked {
            return Ok(Attempt::Blocked(probe, b));
        }
        let Some(mut hit) = search.hit else { return Ok(Attempt::NoHit(probe)) };
        // Never straight back down the riser just climbed (or up the one just descended): a
        // turn that finds the tread behind is no way on. (A heel strike a few centimetres
        // off its tread's height, a forefoot landing, is no riser climbed.)
        let (dz, last) = (hit.target.z - state.stance_heel.z, state.last_rise);
        if dz * last < 0.0 && dz.abs() > STAIR_RISE && last.abs() > 0.5 * dz.abs() {
            return Ok(Attempt::NoHit(probe));
        }
        // The whole sole on the tread it aims for, never in a riser or over an edge.
        let sole = self.sole(state.swing);
        let rise = search.stair.map_or(0.0, |s| s.rise);
        let footing = Footing {
            target_z: hit.target.z,
            rise,
            max_step: options.max_step_height,
            grade: search.landing_grade,
            overhang: overhang || rise < 0.0,
        };
        let refused = |target: DVec3, dir: DVec2| {
            let lenient = Footing { overhang: true, ..footing };
            let would =
                !footing.overhang && fitting_heel(surface, target, dir, sole, &lenient).is_some();
            Ok(Attempt::OffEdge(probe, target, would))
        };
        let dir = DVec2::from_angle(search.heading);
        match fitting_heel(surface, hit.target, dir, sole, &footing) {
            Some(heel) => hit.target = heel,
            None => return refused(hit.target, dir),
        }
        search.hit = Some(hit);
        let t = Instant::now();
        let (mut posture, mut contact) = self.posture_and_contact(state, &search, options)?;
        // The foot lands turned by the keyframes' toe-out, not along the heading: check
        // the sole where F_t puts it, and if it no longer fits, fit it along the foot
        // and solve once more.
        let landed = |pose: &Pose| {
            let p = leg_points_of(sk, pose, state.swing);
            (p.heel, DVec2::from_angle(p.yaw()))
        };
        let (heel, along) = landed(&posture.pose);
        if posture.converged && !sole_count(surface, heel.truncate(), along, sole, &footing).fits()
        {
            let Some(moved) = fitting_heel(surface, hit.target, along, sole, &footing) else {
                return refused(hit.target, along);
            };
            hit.target = moved;
            search.hit = Some(hit);
            (posture, contact) = self.posture_and_contact(state, &search, options)?;
            let (heel, along) = landed(&posture.pose);
            if !sole_count(surface, heel.truncate(), along, sole, &footing).fits() {
                return refused(hit.target, along);
            }
        }
        // A foot the ankle cannot level on a steep short going lands toes down: put its
        // forefoot on the tread and lift the heel over the nosing instead, as people do.
        if posture.converged && search.stair.is_some() {
            let tip = leg_points_of(sk, &posture.pose, state.swing).toe_tip;
            let sinks = hit.target.z - tip.z;
            if sinks > FOREFOOT_SINK_M {
                hit.target.z += sinks;
                search.hit = Some(hit);
                (posture, contact) = self.posture_and_contact(state, &search, options)?;
                let (heel, along) = landed(&posture.pose);
                if !sole_count(surface, heel.truncate(), along, sole, &footing).fits() {
                    return refused(hit.target, along);
                }
            }
        }
        timings.b3 += t.elapsed().as_secs_f64();
        if !posture.converged {
            return Ok(Attempt::Unreachable(probe, hit.target, posture.error));
        }
        let (frames, toe_clearance) = self.swing(
            surface,
            state,
            &search,
            &posture.pose,
            &contact,
            hit.target.z,
            options,
            timings,
        )?;
        let last = frames.last().copied().unwrap_or(posture.pose);
        let heel_strike = leg_points_of(sk, &last, state.swing).heel;
        Ok(Attempt::Stepped(Box::new(Step {
            side: state.swing,
            frames,
            heel_strike,
            heel_target: hit.target,
            region: hit.region,
            bridged: hit.bridged,
            turn: search.turn,
            stride: search.stride,
            timings: *timings,
            stair: search.stair,
            toe_clearance,
            landing_slope: search.landing_grade.atan(),
        })))
    }

    /// B4 and B5 of a step whose target posture is `target`, and the toe clearance the swing
    /// kept. Over a stair the swing ankle's keys are lifted over the ground under the foot
    /// plus the stair clearance; if the swing still comes closer to a nosing than half that
    /// clearance, the keys are raised by the shortfall and the swing is made again (once).
    #[allow(clippy::too_many_arguments)]
    fn swing(
        &self,
        surface: &dyn WalkSurface,
        state: &WalkState,
        search: &FootholdSearch,
        target: &Pose,
        contact: &StanceContact,
        target_floor: f64,
        options: &WalkOptions,
        timings: &mut StageTimings,
    ) -> Result<(Vec<Pose>, f64)> {
        let sk = self.body.skeleton();
        let sw = state.swing;
        let g0 = contact.heel.z;
        // the highest tread of the step: a step-to join down starts above both supports
        let start = leg_points_of(sk, &state.pose, sw);
        let top = g0.max(target_floor).max(start.toe_tip.z.min(start.heel.z));
        let mut ground = search.stair.map(|_| {
            let a0 = leg_points_of(sk, &state.pose, sw).ankle.truncate();
            let a1 = leg_points_of(sk, target, sw).ankle.truncate();
            let d = a1 - a0;
            let dir = if d.length() > 0.05 {
                d.normalize()
            } else {
                DVec2::new(search.heading.cos(), search.heading.sin())
            };
            let back = (-sk.heel_offset(sw).x).max(0.0);
            let front = flat_foot_length(sk, sw) - back;
            swing_ground(surface, a0, a1, dir, back, front, top, options.stair_clearance_m)
        });
        let mut tries = 0;
        loop {
            let t = Instant::now();
            let input = StepInput {
                skeleton: sk,
                profile: &self.profile,
                swing: sw,
                start: &state.pose,
                target,
                heading: state.heading,
                turn: search.turn,
                contact,
                target_floor,
                swing_path: options.swing_path,
                ground: ground.as_ref(),
            };
            let curves = step_curves(&input)?;
            timings.b4 += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let frames = step_frames(sk, &self.profile, sw, &curves, &*self.leg_solver);
            let exact = ground.is_some();
            let (from, to) = if exact { STAIR_CLEARANCE_FRAMES } else { LEVEL_CLEARANCE_FRAMES };
            let toes =
                frames.iter().enumerate().skip(from - 1).take(to + 1 - from).flat_map(|(i, f)| {
                    let p = leg_points_of(sk, f, sw);
                    [(i, p.toe_tip), (i, p.toe_joint)]
                });
            let floor = |i: usize| curves.swing_floor[i];
            let c = clearance(surface, toes, exact, options.max_step_height, floor);
            timings.b5 += t.elapsed().as_secs_f64();
            let short = 0.5 * options.stair_clearance_m - c;
            match ground.as_mut() {
                Some(g) if short > 0.0 && tries == 0 && c.is_finite() => {
                    g.lift += short + 0.5 * options.stair_clearance_m;
                    tries += 1;
                }
                _ => return Ok((frames, c)),
            }
        }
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
            stance_slope: step.landing_slope,
            swing_slope: state.stance_slope,
            last_rise: step.heel_strike.z - state.stance_heel.z,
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
                        stair: step.stair,
                        toe_clearance_m: step.toe_clearance,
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

/// Frames (1-based, inclusive) over which a stair step's toe clearance is measured: from
/// after toe-off (≈ 60–62 % of the gait cycle, φ ≈ 0.2–0.24 of the step, Perry & Burnfield
/// 2010) to the frame before heel strike: every nosing the foot passes.
const STAIR_CLEARANCE_FRAMES: (usize, usize) = (25, 99);
/// Frames over which a level step's minimum toe clearance (MTC) is measured: mid-swing, where
/// MTC occurs (≈ 75–87 % of the gait cycle, Begg et al. 2007, *Gait & Posture* 25:191–198),
/// φ ≈ 0.5–0.74 of the step; the model's foot grazes the floor at toe-off and just before
/// heel strike (it is kept on, not through, the floor there), which is contact, not
/// clearance.
const LEVEL_CLEARANCE_FRAMES: (usize, usize) = (50, 74);

/// How far the stance heel stands above or below the swing foot's toe tip (m, unsigned)
/// more than the slope under either foot explains: a riser between the feet (one foot a
/// tread below the other), not a ramp's rise over a stride.
fn riser_between_feet(state: &WalkState, swing_toe: DVec3) -> f64 {
    let run = (state.stance_heel - swing_toe).truncate().length();
    let dz = (state.stance_heel.z - swing_toe.z).abs();
    let grade = state.stance_slope.tan().abs().max(state.swing_slope.tan().abs());
    (dz - grade * run).max(0.0)
}

/// `grade`, or 0 if it is below [`LEVEL_GRADE`] (scan noise on a level floor).
fn level_or(grade: f64) -> f64 {
    if grade.abs() < LEVEL_GRADE {
        0.0
    } else {
        grade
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
