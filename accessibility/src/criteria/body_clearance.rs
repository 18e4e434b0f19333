//! The smallest clearance between the moving body (its segments as capsules) and the
//! obstacle points.

use dhm::{Body, Joint, Side, WorldTransforms};
use glam::DVec3;

use super::Criterion;
use crate::context::Context;
use crate::finding::{Finding, Severity};
use crate::rule_ids;

/// A body segment as a capsule: the segment between two points, thickened by a radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    /// Which segment.
    pub name: &'static str,
    /// One end (m).
    pub a: DVec3,
    /// The other end (m).
    pub b: DVec3,
    /// Radius (m).
    pub radius_m: f64,
}

/// Stature the capsule radii below are given for (m); they scale with stature.
const REFERENCE_STATURE_M: f64 = 1.75;
/// Capsule radii (m) for a 1.75 m adult: half the mean segment circumference over π, from
/// the US Army ANSUR II (2012) men's means, rounded and averaged along the segment (the
/// trunk: half the chest breadth, so that its side clearance, which matters in doorways, is
/// not underestimated). Approximate: a capsule is a coarse body.
const TRUNK_R: f64 = 0.15;
const HEAD_R: f64 = 0.09;
const UPPER_ARM_R: f64 = 0.05;
const FOREARM_R: f64 = 0.04;
const HAND_R: f64 = 0.035;
const THIGH_R: f64 = 0.08;
const SHANK_R: f64 = 0.05;
const FOOT_R: f64 = 0.04;

/// The body's capsules in the posture `world` (from forward kinematics): trunk (two),
/// head, and per side upper arm, forearm, hand, thigh, shank, foot.
pub fn capsules(body: &Body, world: &WorldTransforms) -> [Capsule; 15] {
    let s = body.dimensions().stature_m / REFERENCE_STATURE_M;
    let p = |j: Joint| world.position(j);
    let cap = |name, a, b, r: f64| Capsule { name, a, b, radius_m: r * s };
    let side = |sd: Side| {
        let (sh, el, wr, hip, kn, an) = match sd {
            Side::Right => (
                Joint::RightShoulder,
                Joint::RightElbow,
                Joint::RightWrist,
                Joint::RightHip,
                Joint::RightKnee,
                Joint::RightAnkle,
            ),
            Side::Left => (
                Joint::LeftShoulder,
                Joint::LeftElbow,
                Joint::LeftWrist,
                Joint::LeftHip,
                Joint::LeftKnee,
                Joint::LeftAnkle,
            ),
        };
        let n = |r: &'static str, l: &'static str| if sd == Side::Right { r } else { l };
        [
            cap(n("right upper arm", "left upper arm"), p(sh), p(el), UPPER_ARM_R),
            cap(n("right forearm", "left forearm"), p(el), p(wr), FOREARM_R),
            cap(n("right hand", "left hand"), p(wr), world.hand_tip(sd), HAND_R),
            cap(n("right thigh", "left thigh"), p(hip), p(kn), THIGH_R),
            cap(n("right shank", "left shank"), p(kn), p(an), SHANK_R),
            cap(n("right foot", "left foot"), world.heel(sd), world.toe_tip(sd), FOOT_R),
        ]
    };
    let [r0, r1, r2, r3, r4, r5] = side(Side::Right);
    let [l0, l1, l2, l3, l4, l5] = side(Side::Left);
    [
        cap("lower trunk", p(Joint::Pelvis), p(Joint::Thoracic), TRUNK_R),
        cap("upper trunk", p(Joint::Thoracic), p(Joint::Neck), TRUNK_R),
        cap("head", p(Joint::Neck), world.head_top(), HEAD_R),
        r0,
        r1,
        r2,
        r3,
        r4,
        r5,
        l0,
        l1,
        l2,
        l3,
        l4,
        l5,
    ]
}

/// The smallest body–obstacle clearance over the walk's frames (every `frame_stride`-th),
/// each segment a capsule (see [`capsules`]): negative where a capsule would reach into an
/// obstacle point.
#[derive(Debug, Clone, Copy)]
pub struct BodyClearance {
    /// Every this many frames (100 a step): 10 gives 10 postures a step (φ = 0.1, 0.2, …, 1:
    /// both arm-swing extremes, at φ = 0.5 and 1).
    pub frame_stride: usize,
    /// Clearances are searched up to this distance (m); farther counts as this far.
    pub search_radius_m: f64,
}

impl Default for BodyClearance {
    fn default() -> Self {
        BodyClearance { frame_stride: 10, search_radius_m: 0.2 }
    }
}

/// Horizontal reach of a 1.75 m body's capsules from the pelvis (m): arm swing and trunk,
/// generous. A frame whose pelvis is farther than this plus the search radius from every
/// obstacle needs no segment queries.
const REACH_M: f64 = 0.9;

/// The body's nearest approach to an obstacle over a walk (see [`nearest_approach`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// The smallest clearance (m): negative where a capsule reaches into an obstacle.
    pub clearance_m: f64,
    /// The middle of the capsule that came nearest.
    pub at: DVec3,
    /// Which segment.
    pub segment: &'static str,
    /// The pelvis in that frame.
    pub pelvis: DVec3,
    /// How far the body reaches to either side of its line in straight level walking (m):
    /// arm swing and the pelvis's sway included; NaN when the walk has no straight level
    /// step to show it.
    pub reach_m: f64,
}

/// The smallest clearance and where: (clearance m, location, segment).
pub fn min_body_clearance(
    ctx: &Context,
    frame_stride: usize,
    search_radius_m: f64,
) -> Option<(f64, DVec3, &'static str)> {
    closest(ctx, frame_stride, search_radius_m).map(|a| (a.clearance_m, a.at, a.segment))
}

/// The body's smallest clearance over the walk's frames (every `frame_stride`-th), with
/// where, the pelvis then, and the body's sideways reach; a walk that never comes within
/// `search_radius_m` of an obstacle reports that radius at its first frame.
pub fn nearest_approach(
    ctx: &Context,
    frame_stride: usize,
    search_radius_m: f64,
) -> Option<Approach> {
    closest(ctx, frame_stride, search_radius_m)
        .map(|a| Approach { reach_m: reach_of(ctx, frame_stride), ..a })
}

/// The body's sideways reach in `ctx`'s walk ([`lateral_reach`]); NaN without one.
fn reach_of(ctx: &Context, frame_stride: usize) -> f64 {
    let (Some(walk), Some(body)) = (ctx.walk, ctx.body) else { return f64::NAN };
    lateral_reach(walk, body, frame_stride).unwrap_or(f64::NAN)
}

/// [`nearest_approach`] without the sideways reach (NaN): the frames' pass alone.
fn closest(ctx: &Context, frame_stride: usize, search_radius_m: f64) -> Option<Approach> {
    let (walk, body) = (ctx.walk?, ctx.body?);
    let sk = body.skeleton();
    let s = body.dimensions().stature_m / REFERENCE_STATURE_M;
    let reach = REACH_M * s + search_radius_m;
    let mut world = WorldTransforms::default();
    let mut best: Option<Approach> = None;
    for pose in walk.motion.poses.iter().step_by(frame_stride.max(1)) {
        let root = pose.root_position;
        if !root.is_finite() {
            continue;
        }
        // The pelvis's horizontal clearance bounds every capsule's: a capsule whose ends
        // are at most `h` from the pelvis (horizontally) is at least `c − h − radius` from
        // every obstacle in the band, so only capsules that could come within the search
        // radius are queried.
        let band = (root.z - 1.2 * s, root.z + 1.1 * s);
        let c = ctx.model.clearance(root, band.0 - root.z, band.1 - root.z, reach);
        if c >= reach {
            continue;
        }
        sk.forward_kinematics(pose, &mut world);
        for cap in capsules(body, &world) {
            let h = (cap.a - root).truncate().length().max((cap.b - root).truncate().length());
            if c - h - cap.radius_m >= search_radius_m {
                continue;
            }
            let d = ctx.model.segment_clearance(cap.a, cap.b, search_radius_m + cap.radius_m);
            let clear = d - cap.radius_m;
            if best.is_none_or(|b| clear < b.clearance_m) {
                best = Some(Approach {
                    clearance_m: clear,
                    at: (cap.a + cap.b) * 0.5,
                    segment: cap.name,
                    pelvis: root,
                    reach_m: f64::NAN,
                });
            }
        }
    }
    // No frame came near an obstacle: the clearance is at least the search radius.
    best.or_else(|| {
        walk.motion.poses.first().map(|p| Approach {
            clearance_m: search_radius_m,
            at: p.root_position,
            segment: "whole body",
            pelvis: p.root_position,
            reach_m: f64::NAN,
        })
    })
}

/// Straight level steps (turning less than this, radians) show the body's own width.
const STRAIGHT_RAD: f64 = 0.09;
/// Steps enough to see both arms swing at both extremes, twice.
const REACH_STEPS: usize = 6;

/// How far the body reaches to either side of its line in straight level walking (m): the
/// capsules' outermost extent square to the pelvis's way over each step (so its sway is
/// in), over the walk's first straight level steps; `None` without one.
fn lateral_reach(walk: &gait::Walk, body: &Body, frame_stride: usize) -> Option<f64> {
    let n = gait::FRAMES_PER_STEP;
    let poses = &walk.motion.poses;
    let mut world = WorldTransforms::default();
    let mut reach: Option<f64> = None;
    let straight = walk.steps.iter().enumerate().filter(|(_, s)| {
        s.turn_rad.abs() < STRAIGHT_RAD && s.stair.is_none_or(|st| st.rise_m == 0.0)
    });
    for (i, _) in straight.take(REACH_STEPS) {
        let (Some(a), Some(b)) = (poses.get(i * n), poses.get((i + 1) * n)) else { break };
        let (a, b) = (a.root_position.truncate(), b.root_position.truncate());
        let Some(dir) = (b - a).try_normalize() else { continue };
        for pose in poses[i * n..=(i + 1) * n].iter().step_by(frame_stride.max(1)) {
            body.skeleton().forward_kinematics(pose, &mut world);
            for cap in capsules(body, &world) {
                let side = |p: DVec3| dir.perp_dot(p.truncate() - a).abs();
                let r = side(cap.a).max(side(cap.b)) + cap.radius_m;
                reach = Some(reach.map_or(r, |m| m.max(r)));
            }
        }
    }
    reach
}

/// How far below the pelvis S^0 may lie (m): the pelvis stands about 0.9 m over the floor
/// of a 1.75 m adult, and on a stair the line beside it may be a riser or two lower.
const S0_BELOW_PELVIS_M: f64 = 1.6;

/// Where the walk had S^0 at `pelvis`: (the trajectory's free half-width there, the
/// pelvis's distance from it), both horizontal, from the nearest part of S^0 on the floor
/// below the pelvis; `None` without a trajectory.
fn room_at(ctx: &Context, pelvis: DVec3) -> Option<(f64, f64)> {
    let t = &ctx.plan?.trajectory;
    let p = pelvis.truncate();
    let mut best: Option<(f64, f64)> = None;
    for (j, w) in t.points.windows(2).enumerate() {
        let (a, b) = (w[0].truncate(), w[1].truncate());
        let d = b - a;
        let u = if d.length_squared() > 0.0 {
            ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        // S^0 lies on the floor the pelvis stands over, not on a storey above or below.
        let z = w[0].z + (w[1].z - w[0].z) * u;
        if !(pelvis.z - S0_BELOW_PELVIS_M..=pelvis.z).contains(&z) {
            continue;
        }
        let off = (a + d * u).distance(p);
        if best.is_none_or(|b| off < b.1) {
            let (ca, cb) = (t.clearance_m.get(j), t.clearance_m.get(j + 1));
            let room = match (ca, cb) {
                (Some(&ca), Some(&cb)) => ca + (cb - ca) * u,
                _ => continue,
            };
            best = Some((room, off));
        }
    }
    best
}

impl Criterion for BodyClearance {
    fn name(&self) -> &'static str {
        "body clearance"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        // (the sideways reach, a second pass over the walk's first straight steps, is only
        // needed to say whose a contact is)
        let Some(approach) = closest(ctx, self.frame_stride, self.search_radius_m) else {
            return;
        };
        let Approach { clearance_m: clear, at, segment, .. } = approach;
        let f = Finding::info(
            rule_ids::body::CLEARANCE,
            "digital human segments as capsules (radii from ANSUR II means, scaled by \
             stature) against obstacle points, every 10th frame",
            clear,
            "m",
            at,
            if clear < 0.0 {
                format!("the {segment} reaches {:.0} mm into an obstacle", -clear * 1000.0)
            } else if clear >= self.search_radius_m {
                format!("the body stays {:.2} m or more from every obstacle", self.search_radius_m)
            } else {
                format!("smallest body clearance {:.0} mm ({segment})", clear * 1000.0)
            },
        )
        .with_element(segment);
        // Where the obstacle's face is, as the scan there places it: one of a width's two
        // faces, so the width's validated accuracy over √2.
        let floor = ctx.model.accuracy().width_m / std::f64::consts::SQRT_2;
        // Read on the floor under the place (the scan's quality is its walk surface's).
        let floor_at = ctx.model.support_below(at, 0.0).map_or(at, |s| at.truncate().extend(s.z));
        let mut f = f.with_uncertainty(ctx.place().face(floor_at, floor));
        if clear < 0.0 {
            f.limit = Some(0.0);
            // Whose finding: the building's where the way leaves the body less room beside
            // S^0 than it reaches; the walk's where there was room and the walker left the
            // line (a corner cut or overshot). Only the first is a warning.
            let need = reach_of(ctx, self.frame_stride);
            match room_at(ctx, approach.pelvis) {
                Some((room, off)) if need.is_finite() && room >= need => {
                    f.element = Some(Finding::WALK_ELEMENT.into());
                    f.message = format!(
                        "{}: the walk left its line S^0 by {:.0} mm here, where the way has {:.2} m of \
                         room beside the line for a body reaching {:.2} m to the side (arm swing \
                         and sway): a limit of the simulated walk, not of the building",
                        f.message,
                        off * 1000.0,
                        room,
                        need
                    );
                }
                Some((room, _)) if need.is_finite() => {
                    f.severity = Severity::Warning;
                    f.message = format!(
                        "{}: the way has {:.2} m of room beside its line here, less than the \
                         {:.2} m the body reaches to the side (arm swing and sway)",
                        f.message, room, need
                    );
                }
                _ => f.severity = Severity::Warning,
            }
        }
        out.push(f);
    }
}
