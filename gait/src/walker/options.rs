//! The options of a walk (and of each step) and their defaults.

use dhm::Side;
use serde::{Deserialize, Serialize};

use crate::curves::SwingPath;
use crate::error::{Error, Result};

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
    pub max_turn_rad: f64,
    /// Radius of the foothold search cylinder C_F, m.
    pub foothold_radius_m: f64,
    /// The profile's largest step height: C_F reaches this far above and below the stance
    /// surface, m.
    pub max_step_height_m: f64,
    /// The foothold rule's fewest points inside C_F (default 3): a region with fewer
    /// there (`pointenv::RegionHit::count`) is no foothold, so an environment that is not
    /// a scan must count its surface samples, not report one hit per region.
    pub min_foothold_points: usize,
    /// Step lengths to try, as fractions of the keyframes' stride, longest first: when no
    /// foothold is found (or it cannot be reached) the next, shorter one is tried.
    pub step_scales: Vec<f64>,
    /// d_h: the swing heel must land this close to its target, m (5 mm).
    pub heel_tolerance_m: f64,
    /// The leg that swings first.
    pub first_swing: Side,
    /// The goal counts as reached when the pelvis is this close to it (horizontally), m;
    /// `None`: one step length.
    pub goal_tolerance_m: Option<f64>,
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
            max_turn_rad: 40f64.to_radians(),
            foothold_radius_m: 0.1,
            max_step_height_m: 0.2,
            min_foothold_points: 3,
            step_scales: vec![1.0, 0.8, 0.6, 0.4],
            heel_tolerance_m: 0.005,
            first_swing: Side::Right,
            goal_tolerance_m: None,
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
        positive("max_turn_rad", self.max_turn_rad)?;
        if self.max_turn_rad > std::f64::consts::PI {
            return Err(Error::InvalidOption { field: "max_turn_rad", value: self.max_turn_rad });
        }
        positive("foothold_radius_m", self.foothold_radius_m)?;
        positive("max_step_height_m", self.max_step_height_m)?;
        positive("heel_tolerance_m", self.heel_tolerance_m)?;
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
        if let Some(t) = self.goal_tolerance_m {
            positive("goal_tolerance_m", t)?;
        }
        if let Resample::Spacing(s) = self.resample {
            positive("resample", s)?;
        }
        Ok(())
    }
}
