//! Inverse kinematics of a leg behind two traits: [`IkSolver`] (a world-frame goal, from a
//! start pose to a solved one) and [`LegIk`] (one leg set in place in the pelvis frame, for
//! callers that solve a leg every frame). Two implementations: [`CcdIk`] (cyclic coordinate
//! descent over hip 3 + knee + ankle 2, joint limits, optional hip symmetry, the method's
//! solver; [`IkSolver`] only) and [`TwoLinkLegIk`] (closed-form hip + knee, the per-frame
//! swing-leg solver; both traits).

mod ccd;
mod two_link;

pub use ccd::{Anchor, CcdIk, HIP_SYMMETRY_COUPLING};
pub use two_link::{TwoLinkLegIk, TwoLinkOutcome};

use glam::DVec3;

use crate::error::{Error, Result};
use crate::joint::Side;
use crate::pose::Pose;
use crate::skeleton::{FootPoint, Skeleton};

/// What a leg IK solve should achieve: put `effector` of the `side` foot on `target`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IkGoal {
    /// The leg to move.
    pub side: Side,
    /// The foot point that must reach the target.
    pub effector: FootPoint,
    /// Target position, world frame, m.
    pub target: DVec3,
}

impl IkGoal {
    /// Goal for the heel of `side`.
    ///
    /// ```
    /// let g = dhm::IkGoal::heel(dhm::Side::Left, glam::DVec3::new(0.6, 0.1, 0.0));
    /// assert_eq!(g.effector, dhm::FootPoint::Heel);
    /// ```
    pub fn heel(side: Side, target: DVec3) -> IkGoal {
        IkGoal { side, effector: FootPoint::Heel, target }
    }

    /// Goal for the ankle joint centre of `side`.
    pub fn ankle(side: Side, target: DVec3) -> IkGoal {
        IkGoal { side, effector: FootPoint::Ankle, target }
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IkOutcome {
    /// The final error is below the solver's tolerance.
    pub converged: bool,
    /// Final distance between the effector (by forward kinematics of the returned pose) and
    /// the target, m.
    pub error_m: f64,
    /// Iterations used (CCD: sweeps, restarts included; two-link: 1); 0 when the start pose
    /// already reached the target.
    pub iterations: u32,
}

/// A solved pose and how the solve went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// The returned pose: within the joint limits for every DOF the solver moved.
    pub pose: Pose,
    /// Convergence, final error, iterations.
    pub outcome: IkOutcome,
}

/// A leg inverse-kinematics solver. Implementations never return NaN angles and keep every
/// DOF they change within the skeleton's limits; an unreachable target gives the closest
/// reach they find, with `converged == false`.
///
/// What callers rely on (the walker of the `gait` crate takes its whole-body posture through
/// this trait, so a tool can plug in its own solver):
///
/// * Units: metres and radians; the goal's target is in the world frame.
/// * `outcome.error_m` is honest: the distance from the goal's effector, by forward kinematics
///   of the returned pose, to the target; `outcome.converged` is `error < tolerance` (the
///   solver's own, or the one given to [`solve_within`](Self::solve_within)). A caller may
///   take the pose whatever `converged` says, so it must be the best reach found.
/// * What else moves (the other leg, the pelvis) is the solver's configuration, e.g.
///   [`CcdIk::hip_symmetry`] and [`CcdIk::anchor`].
/// * The same input gives the same output (the walker's walks are reproducible).
/// * A walker shared between threads needs its solvers `Send + Sync`; the walker asks for
///   both when one is plugged in.
pub trait IkSolver {
    /// Solves `goal` starting from `start`.
    ///
    /// # Errors
    /// [`Error::NonFiniteTarget`], [`Error::NonFinitePose`] or [`Error::InvalidParameter`]
    /// for unusable input; never for an unreachable target.
    ///
    /// ```
    /// use dhm::{Body, CcdIk, IkGoal, IkSolver, Sex, Side, TwoLinkLegIk, WorldTransforms};
    /// let body = Body::new(1.7, Sex::Female, None)?;
    /// let s = body.skeleton();
    /// let start = s.rest_pose();
    /// let mut w = WorldTransforms::default();
    /// s.forward_kinematics(&start, &mut w);
    /// let goal = IkGoal::heel(Side::Left, w.heel(Side::Left) + glam::DVec3::new(0.05, 0.0, 0.03));
    /// let solvers: [&dyn IkSolver; 2] = [&CcdIk::default(), &TwoLinkLegIk::default()];
    /// for solver in solvers {
    ///     let sol = solver.solve(s, &start, &goal)?;
    ///     assert!(sol.outcome.converged, "{:?}", sol.outcome);
    /// }
    /// # Ok::<(), dhm::Error>(())
    /// ```
    fn solve(&self, skeleton: &Skeleton, start: &Pose, goal: &IkGoal) -> Result<IkSolution>;

    /// As [`solve`](Self::solve), to within `tolerance` m of the target instead of the
    /// solver's own tolerance: a solver that stops early should stop there, and `converged`
    /// means `error < tolerance`. The walker gives its heel tolerance d_h (5 mm, SPEC B3)
    /// this way. The default solves with the solver's own tolerance and judges `converged`
    /// against `tolerance`; [`CcdIk`] and [`TwoLinkLegIk`] solve to `tolerance` itself.
    ///
    /// # Errors
    /// As [`solve`](Self::solve); [`Error::InvalidParameter`] for a tolerance that is not
    /// positive and finite.
    fn solve_within(
        &self,
        skeleton: &Skeleton,
        start: &Pose,
        goal: &IkGoal,
        tolerance: f64,
    ) -> Result<IkSolution> {
        check_parameters(tolerance, 1)?;
        let mut sol = self.solve(skeleton, start, goal)?;
        sol.outcome.converged = sol.outcome.error_m < tolerance;
        Ok(sol)
    }
}

/// A leg solver in the pelvis frame: sets one leg's angles in place so that a foot point
/// reaches a target given relative to the pelvis, every other angle and the root untouched.
/// For callers that solve a leg many times a step (the `gait` walker: each of a step's 100
/// frames, and the closed-form parts of its target posture), so it takes no start pose to
/// copy, checks nothing and allocates nothing.
///
/// What callers rely on: metres; the target in the pelvis frame of `pose` (origin at the
/// hip-joint-centre midpoint, X forward, Y left, Z up); only the `side` leg's DOFs change,
/// within the skeleton's limits and never to NaN; a target out of reach gives the closest
/// reach, not an error; a non-finite target leaves the pose unchanged (infinite error); the
/// outcome's `error` is the distance the point is left from the target. `Send + Sync` as for
/// [`IkSolver`].
///
/// ```
/// use dhm::{Body, FootPoint, LegIk, Sex, Side, TwoLinkLegIk};
/// let body = Body::new(1.7, Sex::Male, None)?;
/// let s = body.skeleton();
/// let mut pose = s.rest_pose();
/// let hip = s.offset(dhm::Joint::LeftHip);
/// let target = hip + glam::DVec3::new(0.1, 0.0, -0.8);
/// let solver: &dyn LegIk = &TwoLinkLegIk::default();
/// let out = solver.solve_in_pelvis(s, &mut pose, Side::Left, FootPoint::Ankle, target);
/// assert!(out.converged && out.error_m < 1e-9);
/// # Ok::<(), dhm::Error>(())
/// ```
pub trait LegIk {
    /// Sets the `side` leg's DOFs of `pose` so that its `point` reaches `target` (pelvis
    /// frame, m); the outcome says how close it came (`converged`: within the solver's
    /// tolerance).
    fn solve_in_pelvis(
        &self,
        skeleton: &Skeleton,
        pose: &mut Pose,
        side: Side,
        point: FootPoint,
        target: DVec3,
    ) -> IkOutcome;
}

pub(crate) fn check_inputs(start: &Pose, target: DVec3) -> Result<()> {
    if !target.is_finite() {
        return Err(Error::NonFiniteTarget { target });
    }
    start.validate()
}

pub(crate) fn check_parameters(tolerance: f64, max_iterations: u32) -> Result<()> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(Error::InvalidParameter { field: "tolerance", value: tolerance });
    }
    if max_iterations == 0 {
        return Err(Error::InvalidParameter { field: "max_iterations", value: 0.0 });
    }
    Ok(())
}
