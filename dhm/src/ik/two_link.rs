//! Closed-form two-link leg IK: hip flexion + abduction and knee flexion from an ankle target,
//! by the law of cosines, with the knee always bending forward (the shank swings back).
//! The hip's internal rotation and the ankle are kept from the input pose.

use std::f64::consts::PI;

use glam::DVec3;

use super::{check_inputs, check_parameters, IkGoal, IkOutcome, IkSolution, IkSolver, LegIk};
use crate::error::Result;
use crate::fk::{rotate_by, rotate_joint, LegChain};
use crate::joint::{Joint, JointLimits, LegDofs, Side};
use crate::pose::Pose;
use crate::skeleton::{FootPoint, Skeleton};

/// Result of one closed-form solve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TwoLinkOutcome {
    /// The target was reached: the achieved point is within the solver's `tolerance` of it
    /// (a target beyond the leg's reach or behind a joint limit misses by more).
    pub reachable: bool,
    /// Distance from the achieved ankle centre to the target, m (infinite for a non-finite
    /// target, which leaves the pose unchanged).
    pub error_m: f64,
}

/// The analytic leg solver (SPEC B5's per-frame swing-leg IK).
///
/// For a target beyond the leg's length the leg is fully stretched (knee 0) and points at
/// the target; for one too close the knee stops at its flexion limit. Hip angles that would
/// leave their limits are clamped (the outcome is then not `reachable`, unless the clamp
/// moved the point by less than the tolerance).
///
/// ```
/// use dhm::{Body, Sex, Side, TwoLinkLegIk};
/// use glam::DVec3;
/// let body = Body::new(1.85, Sex::Male, None)?;
/// let s = body.skeleton();
/// let mut pose = s.rest_pose();
/// // ankle 10 cm forward of and 15 cm higher than in the rest pose, pelvis frame
/// let hip = s.offset(dhm::Joint::RightHip);
/// let target = hip + DVec3::new(0.10, 0.0, -(s.thigh_length(Side::Right) + s.shank_length(Side::Right)) + 0.15);
/// let out = TwoLinkLegIk::default().solve_ankle_in_pelvis(s, &mut pose, Side::Right, target);
/// assert!(out.reachable && out.error_m < 1e-9);
/// assert!(pose.angle(dhm::Dof::RightKneeFlexion) > 0.0);
/// # Ok::<(), dhm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TwoLinkLegIk {
    /// Below this error the outcome counts as `reachable` and, through [`IkSolver`], as
    /// converged, m (the closed form itself is exact to rounding for reachable targets).
    pub tolerance_m: f64,
}

impl Default for TwoLinkLegIk {
    /// 1 µm.
    fn default() -> TwoLinkLegIk {
        TwoLinkLegIk { tolerance_m: 1e-6 }
    }
}

impl TwoLinkLegIk {
    /// Sets hip flexion, hip abduction and knee flexion of `side` in `pose` so that the
    /// ankle joint centre reaches `target`, given in the **pelvis frame** (origin at the
    /// hip-joint-centre midpoint, X forward, Y left, Z up of the pelvis). The hip rotation,
    /// ankle, root and all other angles are untouched. Allocation-free, no iteration.
    ///
    /// A non-finite target leaves the pose unchanged and returns an infinite error.
    pub fn solve_ankle_in_pelvis(
        &self,
        skeleton: &Skeleton,
        pose: &mut Pose,
        side: Side,
        target: DVec3,
    ) -> TwoLinkOutcome {
        self.solve_in_pelvis(skeleton, pose, side, FootPoint::Ankle, target)
    }

    /// As [`solve_ankle_in_pelvis`](Self::solve_ankle_in_pelvis) for any foot point. With
    /// the ankle (and toe) angles fixed, the foot point is rigid in the shank frame, so hip →
    /// knee → point is again a two-link chain ("virtual shank" from the knee to the point)
    /// and the solution stays closed-form.
    ///
    /// ```
    /// use dhm::{Body, FootPoint, Pose, Sex, Side, TwoLinkLegIk, WorldTransforms};
    /// let body = Body::new(1.6, Sex::Female, None)?;
    /// let s = body.skeleton();
    /// let mut pose = Pose::gait_heel_strike(s, Side::Left);
    /// let mut w = WorldTransforms::default();
    /// s.forward_kinematics(&pose, &mut w);
    /// let heel_p = pose.root_frame().inverse().transform_point3(w.heel(Side::Left));
    /// let target = heel_p + glam::DVec3::new(0.04, 0.0, 0.02);
    /// let out = TwoLinkLegIk::default().solve_in_pelvis(s, &mut pose, Side::Left, FootPoint::Heel, target);
    /// assert!(out.reachable && out.error_m < 1e-9);
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn solve_in_pelvis(
        &self,
        skeleton: &Skeleton,
        pose: &mut Pose,
        side: Side,
        point: FootPoint,
        target: DVec3,
    ) -> TwoLinkOutcome {
        if !target.is_finite() {
            return TwoLinkOutcome { reachable: false, error_m: f64::INFINITY };
        }
        let leg = LegDofs::of(side);
        let hip = skeleton.offset(Joint::hip(side));
        let a = skeleton.thigh_length(side);
        let shank = skeleton.offset(Joint::ankle(side));
        // The point in the shank frame (knee at the origin).
        let vs = match point {
            FootPoint::Ankle => shank,
            FootPoint::Heel | FootPoint::ToeTip => {
                let r = rotate_joint(glam::DMat3::IDENTITY, Joint::ankle(side), pose);
                let local = if point == FootPoint::Heel {
                    skeleton.heel_offset(side)
                } else {
                    let t = leg.toe_extension;
                    skeleton.offset(Joint::toe(side))
                        + rotate_by(
                            glam::DMat3::IDENTITY,
                            t.axis(),
                            t.sign() * pose.angles[t.index()],
                        ) * skeleton.toe_tip_offset(side)
                };
                shank + r * local
            }
        };
        let v = target - hip;
        let d2 = v.length_squared();
        // Whether the knee can give the hip–point distance: if not, the leg points at the
        // target instead.
        let mut in_reach = true;

        // Knee: |(0,0,−a) + Ry(κ)·vs|² = d², i.e. vs.z cos κ − vs.x sin κ = c, written
        // ρ cos(κ + φ) = c. For the ankle (vs = (0,0,−b)) this is the law of cosines.
        let knee_limits = skeleton.limits(leg.knee_flexion);
        let (knee_raw, mut sk, mut ck) = if vs.x == 0.0 && vs.y == 0.0 {
            // cos κ = (d² − a² − b²) / (2ab), κ ∈ [0, π]: bends forward by construction.
            let b = vs.z.abs();
            let cos_k = (d2 - a * a - b * b) / (2.0 * a * b);
            if !(-1.0..=1.0).contains(&cos_k) {
                in_reach = false;
            }
            let ck = cos_k.clamp(-1.0, 1.0);
            (ck.acos(), (1.0 - ck * ck).max(0.0).sqrt(), ck)
        } else {
            let c = (a * a + vs.length_squared() - d2) / (2.0 * a);
            let rho = (vs.x * vs.x + vs.z * vs.z).sqrt();
            let ratio = c / rho;
            if !(-1.0..=1.0).contains(&ratio) {
                in_reach = false;
            }
            let phi = vs.x.atan2(vs.z);
            let acs = ratio.clamp(-1.0, 1.0).acos();
            // The larger root bends the knee forward (shank backwards).
            let (k1, k2) = (wrap(acs - phi), wrap(-acs - phi));
            let (hi_root, lo_root) = if k1 >= k2 { (k1, k2) } else { (k2, k1) };
            let k = if knee_limits.contains(hi_root) || !knee_limits.contains(lo_root) {
                hi_root
            } else {
                lo_root
            };
            let (s, c) = k.sin_cos();
            (k, s, c)
        };
        let knee = knee_limits.clamp(knee_raw);
        if knee != knee_raw {
            in_reach = false;
            (sk, ck) = knee.sin_cos();
        }
        // The point relative to the hip in the hip frame after flexion and abduction, before
        // the hip rotation: thigh down −Z, the virtual shank swung back by the knee.
        let w0 = DVec3::new(vs.x * ck + vs.z * sk, vs.y, -a - vs.x * sk + vs.z * ck);
        let gamma = leg.hip_rotation.sign() * pose.angles[leg.hip_rotation.index()];
        let w = if gamma == 0.0 {
            w0
        } else {
            let (sg, cg) = gamma.sin_cos();
            DVec3::new(cg * w0.x - sg * w0.y, sg * w0.x + cg * w0.y, w0.z)
        };

        let flex_dof = leg.hip_flexion;
        let abd_dof = leg.hip_abduction;
        let hip_turn = HipTurn {
            w,
            rho2: w.y * w.y + w.z * w.z,
            signs: (abd_dof.sign(), flex_dof.sign()),
            abd_limits: skeleton.limits(abd_dof),
            flex_limits: skeleton.limits(flex_dof),
        };
        let angles = if d2 > 1e-18 && hip_turn.rho2 > 1e-24 {
            // Direction only: an unreachable target is pointed at by the (stretched) leg;
            // a reachable one has |w| = |v| already.
            let t = if in_reach { v } else { v * (w.length_squared() / d2).sqrt() };
            self.hip_angles(&hip_turn, t, v)
        } else {
            let (f, ab) = (pose.angles[flex_dof.index()], pose.angles[abd_dof.index()]);
            hip_turn.kept(ab, f)
        };
        pose.angles[flex_dof.index()] = angles.flex;
        pose.angles[abd_dof.index()] = angles.abd;
        pose.angles[leg.knee_flexion.index()] = knee;

        let error = (hip_turn.reached(&angles) - v).length();
        // Reachability from the achieved error, not from whether a clamp acted: an angle
        // that lies on its limit comes out of the closed form a few ulps beyond it, and the
        // clamp then moves the point by ~1e-16 m.
        TwoLinkOutcome { reachable: error < self.tolerance_m, error_m: error }
    }

    /// Hip flexion and abduction turning `hip.w` towards `t`, for the target `v` (both
    /// relative to the hip). Abduction α turns (w.y, w.z) onto (t.y, ±h), h = √(ρ² − t.y²),
    /// then flexion turns the point onto `t`: two roots. The one with u.z of the sign of w.z
    /// (the smaller turn) is taken unless a clamp at a limit makes it miss `v` and the other
    /// root reaches `v` or comes closer by more than the tolerance. Near a limit both roots
    /// can lie within the abduction limits while only the second's flexion does too (a
    /// two-link round trip missed the ankle by 6 mm on the first).
    #[inline]
    fn hip_angles(&self, hip: &HipTurn, t: DVec3, v: DVec3) -> HipAngles {
        let ty = if t.y * t.y > hip.rho2 {
            let rho = hip.rho2.sqrt();
            t.y.clamp(-rho, rho)
        } else {
            t.y
        };
        let h = (hip.rho2 - ty * ty).max(0.0).sqrt();
        let sign = if hip.w.z > 0.0 { 1.0 } else { -1.0 };
        let first = hip.through(t, ty, sign * h);
        if !first.clamped || h == 0.0 {
            return first;
        }
        let miss = |a: &HipAngles| (hip.reached(a) - v).length();
        let e1 = miss(&first);
        if e1 < self.tolerance_m {
            return first;
        }
        let second = hip.through(t, ty, -sign * h);
        let e2 = miss(&second);
        if e2 < self.tolerance_m || e2 < e1 - self.tolerance_m {
            second
        } else {
            first
        }
    }
}

/// The hip's part of a solve: the point relative to the hip in the hip frame, knee and hip
/// rotation applied, `w`, to be turned by abduction (about X) then flexion (about Y).
struct HipTurn {
    w: DVec3,
    /// w.y² + w.z², kept by the abduction.
    rho2: f64,
    /// Signs of the abduction and flexion DOFs (anatomical angle → rotation angle).
    signs: (f64, f64),
    abd_limits: JointLimits,
    flex_limits: JointLimits,
}

/// Hip angles within their limits and the (sin, cos) of their rotations.
#[derive(Debug, Clone, Copy)]
struct HipAngles {
    flex: f64,
    abd: f64,
    rot_a: (f64, f64),
    rot_b: (f64, f64),
    /// Not the exact solution: a limit clamped an angle, or there is none (no direction to
    /// turn to).
    clamped: bool,
}

impl HipTurn {
    /// The solution through the abduction root that puts the point at (·, `ty`, `uz`), then
    /// the flexion onto `t`; each angle clamped into its limits.
    #[inline]
    fn through(&self, t: DVec3, ty: f64, uz: f64) -> HipAngles {
        let (w, (sa, sf)) = (self.w, self.signs);
        let inv_rho2 = 1.0 / self.rho2;
        let (ca, sn) = ((w.y * ty + w.z * uz) * inv_rho2, (w.y * uz - w.z * ty) * inv_rho2);
        let abd_raw = angle_of(sn, ca) / sa;
        let abd = self.abd_limits.clamp(abd_raw);
        let (rot_a, u) = if abd == abd_raw {
            ((sn, ca), DVec3::new(w.x, ty, uz))
        } else {
            let sc = (sa * abd).sin_cos();
            (sc, rotate_x(w, sc))
        };
        // Flexion β: Ry(β) turns (u.x, u.z) onto (t.x, t.z).
        let (y, x) = (u.z * t.x - u.x * t.z, u.x * t.x + u.z * t.z);
        let r = (x * x + y * y).sqrt();
        let beta = if r > 0.0 { angle_of(y / r, x / r) } else { 0.0 };
        let flex_raw = beta / sf;
        let flex = self.flex_limits.clamp(flex_raw);
        let flex_clamped = flex != flex_raw || !(r > 0.0);
        let rot_b = if flex_clamped { (sf * flex).sin_cos() } else { (y / r, x / r) };
        HipAngles { flex, abd, rot_a, rot_b, clamped: flex_clamped || abd != abd_raw }
    }

    /// The given angles unchanged (no direction to turn to).
    fn kept(&self, abd: f64, flex: f64) -> HipAngles {
        let (sa, sf) = self.signs;
        let (rot_a, rot_b) = ((sa * abd).sin_cos(), (sf * flex).sin_cos());
        HipAngles { flex, abd, rot_a, rot_b, clamped: true }
    }

    /// The point relative to the hip after the hip angles: Ry(β)·Rx(α)·w.
    #[inline]
    fn reached(&self, a: &HipAngles) -> DVec3 {
        let u = rotate_x(self.w, a.rot_a);
        let (s_b, c_b) = a.rot_b;
        DVec3::new(u.x * c_b + u.z * s_b, u.y, -u.x * s_b + u.z * c_b)
    }
}

/// `w` turned about X by the angle of (sin, cos) `sc`.
#[inline]
fn rotate_x(w: DVec3, (s, c): (f64, f64)) -> DVec3 {
    DVec3::new(w.x, w.y * c - w.z * s, w.y * s + w.z * c)
}

/// The angle of a unit (sin, cos) pair: `asin` where the cosine is positive (cheaper than
/// `atan2` here, and exact for |angle| < 90°), `atan2` otherwise.
#[inline]
fn angle_of(sin: f64, cos: f64) -> f64 {
    if cos > 0.5 {
        sin.clamp(-1.0, 1.0).asin()
    } else {
        sin.atan2(cos)
    }
}

/// Wraps an angle in (−2π, 2π) into [−π, π].
#[inline]
fn wrap(x: f64) -> f64 {
    if x > PI {
        x - 2.0 * PI
    } else if x < -PI {
        x + 2.0 * PI
    } else {
        x
    }
}

impl IkSolver for TwoLinkLegIk {
    /// World-frame goal: the target is moved into the pelvis frame of `start` and solved in
    /// closed form for the goal's foot point ([`TwoLinkLegIk::solve_in_pelvis`]); the ankle,
    /// toe and hip rotation keep the start's angles. `iterations` is 1 (0 when the start
    /// already reached the target). A result worse than the start (a target the limits
    /// forbid) returns the start pose.
    fn solve(&self, skeleton: &Skeleton, start: &Pose, goal: &IkGoal) -> Result<IkSolution> {
        check_parameters(self.tolerance_m, 1)?;
        check_inputs(start, goal.target)?;
        let root = start.root_frame();
        let error_of = |p: &Pose| {
            (LegChain::compute_with_root(skeleton, &root, p, goal.side).point(goal.effector)
                - goal.target)
                .length()
        };
        let e0 = error_of(start);
        if e0 < self.tolerance_m {
            return Ok(IkSolution {
                pose: *start,
                outcome: IkOutcome { converged: true, error_m: e0, iterations: 0 },
            });
        }
        let target_p = root.inverse().transform_point3(goal.target);
        let mut pose = *start;
        self.solve_in_pelvis(skeleton, &mut pose, goal.side, goal.effector, target_p);
        let mut error = error_of(&pose);
        if !(error <= e0) {
            pose = *start;
            error = e0;
        }
        Ok(IkSolution {
            pose,
            outcome: IkOutcome {
                converged: error < self.tolerance_m,
                error_m: error,
                iterations: 1,
            },
        })
    }

    /// Solves as this solver with its `tolerance` replaced by `tolerance`.
    fn solve_within(
        &self,
        skeleton: &Skeleton,
        start: &Pose,
        goal: &IkGoal,
        tolerance: f64,
    ) -> Result<IkSolution> {
        TwoLinkLegIk { tolerance_m: tolerance }.solve(skeleton, start, goal)
    }
}

impl LegIk for TwoLinkLegIk {
    /// [`TwoLinkLegIk::solve_in_pelvis`]; `converged` is `reachable`, `iterations` 1.
    fn solve_in_pelvis(
        &self,
        skeleton: &Skeleton,
        pose: &mut Pose,
        side: Side,
        point: FootPoint,
        target: DVec3,
    ) -> IkOutcome {
        let out = TwoLinkLegIk::solve_in_pelvis(self, skeleton, pose, side, point, target);
        IkOutcome { converged: out.reachable, error_m: out.error_m, iterations: 1 }
    }
}
