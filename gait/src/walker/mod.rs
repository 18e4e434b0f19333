//! The walker: one step at a time (SPEC B1–B5), and whole walks along a target trajectory
//! S^0.
//!
//! By concern: [`Walker`] and its solvers here; its options (`options`), what it produces
//! (`record`), B2's foothold search (`search`), one step B2–B5 (`step`), B1 and whole walks
//! (`walk`), the trajectory's resampling (`resample`). Everything public is re-exported here.

mod options;
mod record;
mod resample;
mod search;
mod step;
mod walk;

use std::sync::Arc;

use dhm::{Body, CcdIk, FootPoint, IkGoal, IkSolver, LegIk, Side, TwoLinkLegIk};
use glam::{DVec2, DVec3};
use pointenv::WalkSurface;

pub use options::{
    ProbeRule, Resample, StairPattern, SteerFrom, WalkOptions, COMFORTABLE_RISER, STAIR_CLEARANCE,
};
pub use record::{
    Footprint, FootprintSummary, StageTimings, Step, StepOutcome, StepRecord, StopReason, Walk,
    WalkState, WalkSummary,
};
pub use search::{BlockedRiser, FootholdSearch, StairStep};

use crate::body_gait::BodyGait;
use crate::database::KeyframeDatabase;
use crate::error::{Error, Result};
use crate::footing;
use crate::kinematics::leg_points_of;
use crate::posture::method_solver;
use crate::source::{GaitSource, Speed};
use crate::terrain;
use search::level_or;

/// The digital human walking: a body, its gait at one speed, and the IK solvers.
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
///         let n = (std::f64::consts::PI * c.radius_m * c.radius_m / 4e-4).round() as usize;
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
    gait: BodyGait,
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
            .field("gait", &self.gait)
            .finish_non_exhaustive()
    }
}

impl Walker {
    /// A walker for `body` with the keyframes of `source` at `speed`.
    ///
    /// # Errors
    /// The source's errors; [`Error::DegenerateGait`].
    pub fn new(body: Body, source: &dyn GaitSource, speed: Speed) -> Result<Walker> {
        let gait = BodyGait::new(body.skeleton(), source, speed)?;
        Ok(Walker {
            body,
            gait,
            // (its tolerance is replaced by the walk's `heel_tolerance_m` at every solve)
            posture_solver: Arc::new(method_solver(WalkOptions::default().heel_tolerance_m)),
            start_solver: Arc::new(CcdIk::default()),
            leg_solver: Arc::new(TwoLinkLegIk::default()),
        })
    }

    /// This walker with `solver` for B3's target posture F_t: the swing heel onto x_ht
    /// from the keyframe posture, by [`IkSolver::solve_within`] to the walk's
    /// [`WalkOptions::heel_tolerance_m`] d_h, a few solves per try (stance-knee trials,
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

    /// The body's gait at its speed (stride, step duration, keyframes).
    pub fn gait(&self) -> &BodyGait {
        &self.gait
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
        self.gait.keyframe(first_swing, 0).apply_to(&mut pose, heading);
        pose.root_position = DVec3::new(position.x, position.y, 0.0);
        let heel = leg_points_of(sk, &pose, stance).heel;
        // (a heel in a hole of a sparse scan stands on the floor around it)
        let support =
            footing::support_near(surface, heel.truncate(), position.z, options.max_step_height_m)
                .ok_or(Error::StartOffSurface { position })?;
        pose.root_position.z += support.z - heel.z;
        // The keyframe's trailing toe need not touch the floor exactly (mean joint angles on
        // this body's proportions): put it there with the leg's IK, the pelvis fixed.
        let toe = leg_points_of(sk, &pose, first_swing).toe_tip;
        if let Some(floor) = surface.support(toe.truncate(), support.z, options.max_step_height_m) {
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
            heading_rad: heading,
            stance_heel,
            steps: 0,
            stance_slope_rad: stance_slope,
            swing_slope_rad: stance_slope,
            last_rise_m: 0.0,
        })
    }
}
