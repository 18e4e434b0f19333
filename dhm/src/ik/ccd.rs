//! Cyclic coordinate descent (CCD) IK on one leg: hip (flexion, abduction, rotation), knee,
//! and optionally the ankle (dorsiflexion, inversion), with joint limits and the method's
//! hip-symmetry constraint.
//!
//! Each sweep visits the chain's DOFs from the foot to the hip (Wang & Chen 1991) and sets
//! each one, alone, to the angle within its limits that brings the effector closest to the
//! target. For a single rotation the effector moves on a circle and the best angle is closed
//! form; for the coupled hip DOFs with an anchored opposite foot (below) the squared error is
//! a degree-2 trigonometric polynomial in the angle, minimised by sampling the allowed
//! interval and Newton refinement. No step ever increases the error.
//!
//! # Hip symmetry (our reading of the method's constraint)
//!
//! The method keeps "the two hip joints' angles symmetric" while CCD moves the swing leg. We
//! read it as a **point symmetry of the two thighs through the pelvis's vertical axis**: a
//! half turn about the pelvis Z axis maps one hip's rotation onto the other's. With this
//! crate's anatomical angles this is, exactly (rotation matrices, same Euler order),
//!
//! * flexion: `other = −chain` (one thigh forward, the other back, as in a stride),
//! * abduction: `other = +chain` (both out or both in),
//! * internal rotation: `other = −chain`,
//!
//! i.e. the coupling factors [`HIP_SYMMETRY_COUPLING`]. The solver applies every change of
//! the chain's hip to the other hip with these factors. A start pose that is symmetric stays
//! exactly symmetric; a start pose that is not (a gait keyframe with pelvic tilt, say) keeps
//! its asymmetry unchanged — the sums `flex_chain + flex_other`, `rot_chain + rot_other` and
//! the difference `abd_chain − abd_other` are invariants of the solve. Both hips' limits bound
//! the common step.
//!
//! With [`Anchor::OppositeFoot`], the opposite foot point stays fixed in the world and the
//! pelvis translates (its orientation is kept) as the coupled opposite hip moves: the stance
//! foot stays planted and the pelvis ends up between the feet, as at heel strike. With
//! [`Anchor::Pelvis`] the pelvis stays put and the opposite hip simply follows.

use glam::{DAffine3, DVec3};

use super::{
    check_inputs, check_parameters, IkGoal, IkOutcome, IkSolution, IkSolver, TwoLinkLegIk,
};
use crate::error::Result;
use crate::fk::LegChain;
use crate::joint::{Dof, LegDofs, Side};
use crate::pose::Pose;
use crate::skeleton::{FootPoint, Skeleton};

/// Coupling of the opposite hip under the symmetry option: `Δother = factor × Δchain` for
/// flexion, abduction and internal rotation (see the module docs).
pub const HIP_SYMMETRY_COUPLING: [f64; 3] = [-1.0, 1.0, -1.0];

/// What stays fixed in the world while the CCD solver moves the legs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Anchor {
    /// The pelvis (root) stays where the start pose has it.
    Pelvis,
    /// With hip symmetry on, this point of the opposite (stance) foot stays fixed and the
    /// pelvis translates. Without hip symmetry the opposite leg does not move, so this is the
    /// same as [`Anchor::Pelvis`].
    OppositeFoot(FootPoint),
}

/// CCD inverse kinematics of a leg (see the module documentation).
///
/// ```
/// use dhm::{Body, CcdIk, FootPoint, IkGoal, IkSolver, Pose, Sex, Side, WorldTransforms};
/// let body = Body::new(1.50, Sex::Female, None)?;
/// let s = body.skeleton();
/// let start = Pose::gait_heel_strike(s, Side::Right);
/// let mut w = WorldTransforms::default();
/// s.forward_kinematics(&start, &mut w);
/// let target = w.heel(Side::Right) + glam::DVec3::new(0.05, 0.01, 0.0);
/// let sol = CcdIk::method().solve(s, &start, &IkGoal::heel(Side::Right, target))?;
/// assert!(sol.outcome.converged && sol.outcome.error_m < 0.005);
/// # Ok::<(), dhm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CcdIk {
    /// Stop when the effector is closer than this to the target, m (the method: 5 mm).
    pub tolerance_m: f64,
    /// Maximum number of sweeps over the chain per descent (the first one and each restart;
    /// > 0).
    pub max_iterations: u32,
    /// Couple the opposite hip to the chain's hip (the method's constraint).
    pub hip_symmetry: bool,
    /// What stays fixed in the world.
    pub anchor: Anchor,
    /// Include the ankle's two DOFs in the chain (otherwise the foot keeps the start's ankle
    /// angles and only hip and knee move).
    pub include_ankle: bool,
    /// After each sweep, try a Hooke–Jeeves pattern move (extrapolate the sweep's change
    /// while the error falls). Plain CCD converges linearly, slowly, when several joints must
    /// move together (a stretched leg reaching forward and down); the pattern move keeps the
    /// solve monotone and within limits and typically cuts the sweeps several-fold.
    pub pattern_moves: bool,
    /// Restarts when a descent stalls above the tolerance (CCD with joint limits has local
    /// minima, e.g. a joint pinned at its limit): from the two-link solution for the target,
    /// from a neutral leg, then from pseudo-random (deterministic) angles within the limits
    /// (every other one corrected by the two-link solution).
    /// The best result is kept, so restarts never make the outcome worse; 0 disables them.
    /// An unreachable target pays for all of them (see the `ccd/*/unreachable` benchmark).
    pub restarts: u32,
}

impl Default for CcdIk {
    /// 5 mm tolerance, 64 sweeps, no hip symmetry, pelvis fixed, ankle included, pattern
    /// moves on, 16 restarts.
    fn default() -> CcdIk {
        CcdIk {
            tolerance_m: 0.005,
            max_iterations: 64,
            hip_symmetry: false,
            anchor: Anchor::Pelvis,
            include_ankle: true,
            pattern_moves: true,
            restarts: 16,
        }
    }
}

impl CcdIk {
    /// The method's setting (SPEC B3): 5 mm, symmetric hips, the opposite (stance) toe tip
    /// planted, ankle included.
    pub fn method() -> CcdIk {
        CcdIk {
            hip_symmetry: true,
            anchor: Anchor::OppositeFoot(FootPoint::ToeTip),
            ..CcdIk::default()
        }
    }

    /// Solves for the `effector` of the `side` leg reaching `target` (world, m).
    ///
    /// If the start pose already reaches the target (error below the tolerance) it is
    /// returned unchanged with `iterations == 0`. Otherwise the DOFs the solver may move are
    /// first clamped into their limits; from a start within limits the final error is never
    /// larger than the start's.
    ///
    /// # Errors
    /// Non-finite target or pose, non-positive tolerance, zero iterations.
    ///
    /// ```
    /// use dhm::{Body, CcdIk, FootPoint, Sex, Side};
    /// let body = Body::new(1.85, Sex::Male, None)?;
    /// let s = body.skeleton();
    /// let far = glam::DVec3::new(5.0, 0.0, 0.0); // unreachable
    /// let sol = CcdIk::default().solve_leg(s, &s.rest_pose(), Side::Left, FootPoint::Heel, far)?;
    /// assert!(!sol.outcome.converged && sol.pose.angles.iter().all(|a| a.is_finite()));
    /// # Ok::<(), dhm::Error>(())
    /// ```
    pub fn solve_leg(
        &self,
        skeleton: &Skeleton,
        start: &Pose,
        side: Side,
        effector: FootPoint,
        target: DVec3,
    ) -> Result<IkSolution> {
        check_parameters(self.tolerance_m, self.max_iterations)?;
        check_inputs(start, target)?;
        let root = start.root_frame();
        let err0 = (LegChain::compute_with_root(skeleton, &root, start, side).point(effector)
            - target)
            .length();
        if err0 < self.tolerance_m {
            return Ok(IkSolution {
                pose: *start,
                outcome: IkOutcome { converged: true, error_m: err0, iterations: 0 },
            });
        }
        let ctx = Ctx::new(self, skeleton, start, side, effector, target);
        let mut pose = *start;
        for d in ctx.moved() {
            pose.angles[d.index()] = skeleton.limits(*d).clamp(pose.angles[d.index()]);
        }
        let (mut best_err, mut iterations) = ctx.descend(&mut pose, self.max_iterations);
        let mut best = pose;
        // CCD with joint limits can stall in a local minimum (a joint pinned at a limit).
        // Restart from a few seeds and keep the best (see `restarts`).
        if best_err >= self.tolerance_m {
            for seed in 0..self.restarts as usize {
                let mut p = ctx.seed(&best, seed);
                let (e, it) = ctx.descend(&mut p, self.max_iterations);
                iterations += it;
                if e < best_err {
                    best_err = e;
                    best = p;
                }
                if best_err < self.tolerance_m {
                    break;
                }
            }
        }
        let mut pose = best;
        if let Some(p) = ctx.anchor_point {
            let a = LegChain::compute(skeleton, &pose, ctx.other).point(p);
            pose.root_position += ctx.a0 - a;
        }
        let error = (LegChain::compute(skeleton, &pose, side).point(effector) - target).length();
        Ok(IkSolution {
            pose,
            outcome: IkOutcome { converged: error < self.tolerance_m, error_m: error, iterations },
        })
    }
}

/// Everything fixed during one solve.
struct Ctx<'a> {
    cfg: &'a CcdIk,
    skeleton: &'a Skeleton,
    root: DAffine3,
    side: Side,
    other: Side,
    effector: FootPoint,
    coupled: bool,
    anchor_point: Option<FootPoint>,
    /// Anchor's world position at the start (zero when unanchored).
    a0: DVec3,
    /// Target relative to the anchor: minimise |h − a − t_rel|.
    t_rel: DVec3,
    chain_dofs: [Dof; 6],
    n_dofs: usize,
    other_hip: [Dof; 3],
    moved: [Dof; 9],
    n_moved: usize,
}

impl<'a> Ctx<'a> {
    fn new(
        cfg: &'a CcdIk,
        skeleton: &'a Skeleton,
        start: &Pose,
        side: Side,
        effector: FootPoint,
        target: DVec3,
    ) -> Ctx<'a> {
        let root = start.root_frame();
        let other = side.opposite();
        let coupled = cfg.hip_symmetry;
        let anchor_point = match cfg.anchor {
            Anchor::OppositeFoot(p) if coupled => Some(p),
            _ => None,
        };
        let a0 = match anchor_point {
            Some(p) => LegChain::compute_with_root(skeleton, &root, start, other).point(p),
            None => DVec3::ZERO,
        };
        let l = LegDofs::of(side);
        let chain_dofs = l.chain();
        let n_dofs = if cfg.include_ankle { 6 } else { 4 };
        let o = LegDofs::of(other);
        let other_hip = [o.hip_flexion, o.hip_abduction, o.hip_rotation];
        let mut moved = [chain_dofs[0]; 9];
        let mut n_moved = 0;
        for d in chain_dofs[..n_dofs].iter().chain(other_hip.iter().filter(|_| coupled)) {
            moved[n_moved] = *d;
            n_moved += 1;
        }
        Ctx {
            cfg,
            skeleton,
            root,
            side,
            other,
            effector,
            coupled,
            anchor_point,
            a0,
            t_rel: target - a0,
            chain_dofs,
            n_dofs,
            other_hip,
            moved,
            n_moved,
        }
    }

    fn moved(&self) -> &[Dof] {
        &self.moved[..self.n_moved]
    }

    fn residual(&self, p: &Pose) -> f64 {
        let h = LegChain::compute_with_root(self.skeleton, &self.root, p, self.side)
            .point(self.effector);
        let a = match self.anchor_point {
            Some(ap) => {
                LegChain::compute_with_root(self.skeleton, &self.root, p, self.other).point(ap)
            }
            None => DVec3::ZERO,
        };
        (h - a - self.t_rel).length()
    }

    /// The allowed step of chain DOF `k` from `pose`: its own limits and, for a coupled hip
    /// DOF, the other hip's limits. Always contains 0.
    fn step_interval(&self, pose: &Pose, k: usize) -> (f64, f64) {
        let dof = self.chain_dofs[k];
        let lim = self.skeleton.limits(dof);
        let q = pose.angles[dof.index()];
        let (mut lo, mut hi) = (lim.min_rad - q, lim.max_rad - q);
        if self.coupled && k < 3 {
            let f = HIP_SYMMETRY_COUPLING[k];
            let ol = self.skeleton.limits(self.other_hip[k]);
            let oq = pose.angles[self.other_hip[k].index()];
            let (l2, h2) = if f > 0.0 {
                (ol.min_rad - oq, ol.max_rad - oq)
            } else {
                (oq - ol.max_rad, oq - ol.min_rad)
            };
            lo = lo.max(l2);
            hi = hi.min(h2);
        }
        (lo.min(0.0), hi.max(0.0))
    }

    /// Moves chain DOF `k` by `delta` (clamped to its interval), and its coupled partner.
    /// Returns the applied step.
    fn apply(&self, pose: &mut Pose, k: usize, delta: f64) -> f64 {
        let (lo, hi) = self.step_interval(pose, k);
        let delta = delta.clamp(lo, hi);
        let dof = self.chain_dofs[k];
        let lim = self.skeleton.limits(dof);
        let q = pose.angles[dof.index()];
        let new_q = lim.clamp(q + delta);
        let applied = new_q - q;
        pose.angles[dof.index()] = new_q;
        if self.coupled && k < 3 {
            let f = HIP_SYMMETRY_COUPLING[k];
            let od = self.other_hip[k];
            let oi = od.index();
            pose.angles[oi] = self.skeleton.limits(od).clamp(pose.angles[oi] + f * applied);
        }
        applied
    }

    /// CCD sweeps (with pattern moves) from `pose`, at most `budget`. Returns the final
    /// error (relative to the anchor) and the sweeps used.
    fn descend(&self, pose: &mut Pose, budget: u32) -> (f64, u32) {
        let sk = self.skeleton;
        let mut previous = f64::INFINITY;
        let mut err = self.residual(pose);
        let mut iterations = 0;
        for it in 1..=budget {
            iterations = it;
            let mut base = [0.0; 9];
            for (b, d) in base.iter_mut().zip(self.moved()) {
                *b = pose.angles[d.index()];
            }
            let c = LegChain::compute_with_root(sk, &self.root, pose, self.side);
            let o = if self.coupled {
                Some(LegChain::compute_with_root(sk, &self.root, pose, self.other))
            } else {
                None
            };
            let mut h = c.point(self.effector);
            let mut a = match (&o, self.anchor_point) {
                (Some(o), Some(p)) => o.point(p),
                _ => DVec3::ZERO,
            };
            for k in (0..self.n_dofs).rev() {
                let (lo, hi) = self.step_interval(pose, k);
                let coupled_k = self.coupled && k < 3;
                let (hc, ha, hb) = circle_terms(h, c.pivots[k], c.axes[k], c.signs[k]);
                let delta = match (&o, self.anchor_point) {
                    (Some(o), Some(_)) if coupled_k => {
                        let f = HIP_SYMMETRY_COUPLING[k];
                        let (ac, aa, ab) = circle_terms(a, o.pivots[k], o.axes[k], o.signs[k] * f);
                        minimise_trig2(hc - ac - self.t_rel, ha - aa, hb - ab, lo, hi)
                    }
                    _ => minimise_sinusoid(hc - a - self.t_rel, ha, hb, lo, hi),
                };
                if delta == 0.0 {
                    continue;
                }
                let applied = self.apply(pose, k, delta);
                h = rotate_about(h, c.pivots[k], c.axes[k], c.signs[k] * applied);
                if let (Some(o), Some(_), true) = (&o, self.anchor_point, coupled_k) {
                    let f = HIP_SYMMETRY_COUPLING[k];
                    a = rotate_about(a, o.pivots[k], o.axes[k], o.signs[k] * f * applied);
                }
            }
            err = (h - a - self.t_rel).length();
            if self.cfg.pattern_moves && err >= self.cfg.tolerance_m {
                err = self.pattern_move(pose, &base, err);
            }
            // Stop when within tolerance or when a sweep gains less than 0.1 % (a stall at a
            // limit, a local minimum or an unreachable target).
            if err < self.cfg.tolerance_m || previous - err < 1e-3 * err + 1e-9 {
                break;
            }
            previous = err;
        }
        (err, iterations)
    }

    /// Hooke–Jeeves pattern move: extrapolate the last sweep's change `pose − base` by
    /// λ = 1, 2, 4, 8 (shortened to stay within every limit, so couplings are kept) while the
    /// error keeps falling. Returns the new error.
    fn pattern_move(&self, pose: &mut Pose, base: &[f64; 9], mut err: f64) -> f64 {
        let mut dir = [0.0; 9];
        let mut lam_max = f64::INFINITY;
        let mut any = false;
        for (i, d) in self.moved().iter().enumerate() {
            let q = pose.angles[d.index()];
            let step = q - base[i];
            dir[i] = step;
            let l = self.skeleton.limits(*d);
            if step > 0.0 {
                lam_max = lam_max.min((l.max_rad - q) / step);
                any = true;
            } else if step < 0.0 {
                lam_max = lam_max.min((l.min_rad - q) / step);
                any = true;
            }
        }
        if !any {
            return err;
        }
        let origin = *pose;
        let mut lam: f64 = 1.0;
        for _ in 0..4 {
            let l = lam.min(lam_max);
            if !(l > 0.0) {
                break;
            }
            // Always extrapolate from the post-sweep pose, so `lam_max` keeps every DOF
            // (and so every coupling) within its limits.
            let mut trial = origin;
            for (i, d) in self.moved().iter().enumerate() {
                let v = &mut trial.angles[d.index()];
                *v = self.skeleton.limits(*d).clamp(*v + l * dir[i]);
            }
            let e = self.residual(&trial);
            if !(e < err) {
                break;
            }
            *pose = trial;
            err = e;
            if l >= lam_max {
                break;
            }
            lam *= 2.0;
        }
        err
    }

    /// A restart seed derived from `pose`: 0 = the two-link solution for the target;
    /// 1 = a neutral leg (abduction, rotation, ankle 0, knee 20°), then the two-link
    /// solution; 2.. = pseudo-random chain angles within the limits (deterministic), followed
    /// by the two-link solution for even seeds. Coupled hips move together, within both hips' limits.
    fn seed(&self, pose: &Pose, which: usize) -> Pose {
        let mut p = *pose;
        if which == 1 {
            for (k, v) in [(1, 0.0), (2, 0.0), (3, 20f64.to_radians()), (4, 0.0), (5, 0.0)] {
                if k < self.n_dofs {
                    let q = p.angles[self.chain_dofs[k].index()];
                    self.apply(&mut p, k, v - q);
                }
            }
        } else if which >= 2 {
            let mut state = 0x9e37_79b9_7f4a_7c15u64.wrapping_mul(which as u64 + 1);
            for k in 0..self.n_dofs {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                let l = self.skeleton.limits(self.chain_dofs[k]);
                let q = p.angles[self.chain_dofs[k].index()];
                self.apply(&mut p, k, l.min_rad + u * (l.max_rad - l.min_rad) - q);
            }
            if which % 2 == 1 {
                return p;
            }
        }
        // Where the effector must go with the pelvis held still: the target relative to the
        // anchor's current position (the pelvis translates afterwards).
        let anchor = match self.anchor_point {
            Some(ap) => {
                LegChain::compute_with_root(self.skeleton, &self.root, &p, self.other).point(ap)
            }
            None => DVec3::ZERO,
        };
        let goal = IkGoal { side: self.side, effector: self.effector, target: self.t_rel + anchor };
        let solver = TwoLinkLegIk { tolerance_m: self.cfg.tolerance_m * 0.5 };
        if let Ok(sol) = solver.solve(self.skeleton, &p, &goal) {
            for k in [0, 1, 3] {
                let d = self.chain_dofs[k];
                let q = p.angles[d.index()];
                self.apply(&mut p, k, sol.pose.angles[d.index()] - q);
            }
        }
        p
    }
}

impl IkSolver for CcdIk {
    fn solve(&self, skeleton: &Skeleton, start: &Pose, goal: &IkGoal) -> Result<IkSolution> {
        self.solve_leg(skeleton, start, goal.side, goal.effector, goal.target)
    }

    /// Solves as this solver with its `tolerance` replaced by `tolerance`.
    fn solve_within(
        &self,
        skeleton: &Skeleton,
        start: &Pose,
        goal: &IkGoal,
        tolerance: f64,
    ) -> Result<IkSolution> {
        CcdIk { tolerance_m: tolerance, ..*self }.solve(skeleton, start, goal)
    }
}

/// A point `p` rotated by `sign × Δ` about the axis through `pivot` is
/// `C + A cos Δ + B sin Δ`; returns `(C, A, B)`.
#[inline]
fn circle_terms(p: DVec3, pivot: DVec3, axis: DVec3, sign: f64) -> (DVec3, DVec3, DVec3) {
    let r = p - pivot;
    let par = axis * axis.dot(r);
    (pivot + par, r - par, sign * axis.cross(r))
}

#[inline]
fn rotate_about(p: DVec3, pivot: DVec3, axis: DVec3, angle: f64) -> DVec3 {
    let (s, c) = angle.sin_cos();
    let r = p - pivot;
    pivot + r * c + axis.cross(r) * s + axis * (axis.dot(r) * (1.0 - c))
}

/// Minimises `|C + A cos Δ + B sin Δ|²` over `[lo, hi]` (which contains 0) when `A ⊥ B` and
/// `|A| = |B|` (one rotating point): the objective is a sinusoid `2(α cos Δ + β sin Δ)`.
fn minimise_sinusoid(c: DVec3, a: DVec3, b: DVec3, lo: f64, hi: f64) -> f64 {
    use std::f64::consts::TAU;
    let alpha = c.dot(a);
    let beta = c.dot(b);
    if !(alpha.abs() + beta.abs() > 1e-300) {
        return 0.0;
    }
    let g = |d: f64| {
        let (s, co) = d.sin_cos();
        alpha * co + beta * s
    };
    let star = (-beta).atan2(-alpha);
    for cand in [star, star - TAU, star + TAU] {
        if cand >= lo && cand <= hi {
            return cand;
        }
    }
    // The unconstrained minimum lies outside: the best is an end of the interval (or 0).
    let (g0, gl, gh) = (alpha, g(lo), g(hi));
    if gl < gh && gl < g0 {
        lo
    } else if gh < g0 {
        hi
    } else {
        0.0
    }
}

/// Minimises `|C + A cos Δ + B sin Δ|²` over `[lo, hi]` (containing 0) for general `A`, `B`:
/// `f = k1 cos Δ + k2 sin Δ + k3 cos 2Δ + k4 sin 2Δ + const`. Samples the interval, refines
/// the best sample with Newton steps, and never returns a worse point than 0.
fn minimise_trig2(c: DVec3, a: DVec3, b: DVec3, lo: f64, hi: f64) -> f64 {
    const SAMPLES: usize = 24;
    let k1 = 2.0 * c.dot(a);
    let k2 = 2.0 * c.dot(b);
    let k3 = 0.5 * (a.length_squared() - b.length_squared());
    let k4 = a.dot(b);
    let f_cs = |co: f64, s: f64| {
        let c2 = co * co - s * s;
        let s2 = 2.0 * s * co;
        k1 * co + k2 * s + k3 * c2 + k4 * s2
    };
    let f = |d: f64| {
        let (s, co) = d.sin_cos();
        f_cs(co, s)
    };
    let f0 = k1 + k3;
    let mut best = (0.0, f0);
    if hi > lo {
        let step = (hi - lo) / SAMPLES as f64;
        let (sd, cd) = step.sin_cos();
        let (mut s, mut co) = lo.sin_cos();
        for i in 0..=SAMPLES {
            let v = f_cs(co, s);
            if v < best.1 {
                best = ((lo + step * i as f64).min(hi), v);
            }
            let ns = s * cd + co * sd;
            co = co * cd - s * sd;
            s = ns;
        }
    }
    // Newton refinement of the best sample, kept inside the interval.
    let (mut d, mut fd) = best;
    for _ in 0..6 {
        let (s, co) = d.sin_cos();
        let c2 = co * co - s * s;
        let s2 = 2.0 * s * co;
        let f1 = -k1 * s + k2 * co - 2.0 * k3 * s2 + 2.0 * k4 * c2;
        let f2 = -k1 * co - k2 * s - 4.0 * k3 * c2 - 4.0 * k4 * s2;
        if !(f2 > 0.0) {
            break;
        }
        let nd = (d - f1 / f2).clamp(lo, hi);
        let nf = f(nd);
        if !(nf < fd) {
            break;
        }
        d = nd;
        fd = nf;
    }
    if fd < f0 {
        d
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(c: DVec3, a: DVec3, b: DVec3, lo: f64, hi: f64) -> f64 {
        let n = 20000;
        (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .map(|d| (c + a * d.cos() + b * d.sin()).length_squared())
            .fold(f64::INFINITY, f64::min)
    }

    /// The coupling factors are the half turn about the pelvis Z axis: with symmetric hip
    /// angles, the right knee is the left knee turned by 180° about the pelvis vertical.
    #[test]
    fn coupling_is_a_half_turn_about_the_pelvis_vertical() {
        let body = crate::Body::new(1.7, crate::Sex::Male, None).unwrap();
        let s = body.skeleton();
        let l = LegDofs::of(Side::Left);
        let r = LegDofs::of(Side::Right);
        let mut p = Pose::default();
        for (k, v) in [0.3, 0.2, -0.4].into_iter().enumerate() {
            let (ld, rd) = (
                [l.hip_flexion, l.hip_abduction, l.hip_rotation][k],
                [r.hip_flexion, r.hip_abduction, r.hip_rotation][k],
            );
            p.set_angle(ld, v);
            p.set_angle(rd, HIP_SYMMETRY_COUPLING[k] * v);
        }
        let mut w = crate::WorldTransforms::default();
        s.forward_kinematics(&p, &mut w);
        let half_turn = |v: DVec3| DVec3::new(-v.x, -v.y, v.z);
        let (kl, kr) = (w.position(crate::Joint::LeftKnee), w.position(crate::Joint::RightKnee));
        assert!((half_turn(kl) - kr).length() < 1e-12, "{kl} {kr}");
    }

    #[test]
    fn one_dimensional_minimisers_match_brute_force() {
        let cases = [
            (DVec3::new(0.3, -0.2, 0.1), DVec3::new(0.0, 0.0, -0.4), DVec3::new(0.4, 0.0, 0.0)),
            (DVec3::new(-0.5, 0.1, 0.0), DVec3::new(0.0, 0.2, -0.4), DVec3::new(0.45, 0.0, 0.0)),
            (DVec3::new(0.05, 0.0, 0.8), DVec3::new(0.0, 0.0, -0.8), DVec3::new(0.8, 0.0, 0.0)),
        ];
        for (c, a, b) in cases {
            for (lo, hi) in [(-0.5, 2.0), (-2.5, 0.1), (0.0, 0.3), (-3.0, 3.0)] {
                let fd = |d: f64| (c + a * d.cos() + b * d.sin()).length_squared();
                let g = minimise_trig2(c, a, b, lo, hi);
                assert!(g >= lo && g <= hi);
                assert!(fd(g) <= brute(c, a, b, lo, hi) + 1e-9, "trig2 {c} {a} {b} {lo} {hi}");
                // A single rotating point: A ⊥ B, |A| = |B|.
                let b2 = a.cross(DVec3::Y).normalize_or_zero() * a.length();
                let fd2 = |d: f64| (c + a * d.cos() + b2 * d.sin()).length_squared();
                let s = minimise_sinusoid(c, a, b2, lo, hi);
                assert!(fd2(s) <= brute(c, a, b2, lo, hi) + 1e-9, "sinusoid");
            }
        }
    }
}
