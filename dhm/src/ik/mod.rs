//! Inverse kinematics of a leg behind one trait, [`IkSolver`], with two implementations:
//! [`CcdIk`] (cyclic coordinate descent over hip 3 + knee + ankle 2, joint limits, optional
//! hip symmetry, the method's solver) and [`TwoLinkLegIk`] (closed-form hip + knee, the
//! per-frame swing-leg solver).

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
    pub error: f64,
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
