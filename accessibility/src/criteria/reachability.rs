//! Is the goal reached, and if not, where and why.

use glam::DVec3;
use pointenv::Environment;

use super::refusal::blockers;
use super::Criterion;
use crate::context::Context;
use crate::finding::{Finding, Severity};
use crate::rule_ids;

/// Reached or not: a route found (the route graph) and, for a walking profile, the walk
/// arriving (the digital human). When not, where it stopped and why.
#[derive(Debug, Clone, Copy, Default)]
pub struct Reachability;

/// A walk's stop reason in words, where it is and the stair or ramp element there.
#[derive(Debug, Clone, PartialEq)]
pub struct StopDescription {
    /// Where (the riser's edge, or the pelvis), when the stop reason says.
    pub at: Option<DVec3>,
    /// The stair or ramp element there: `"stair 0 riser 5"`, `"stair 0 tread 3"`,
    /// `"stair 0 top landing"`, `"ramp 1 run 0"`, `"ramp 1 landing 1"`.
    pub element: Option<String>,
    /// One line for people.
    pub message: String,
}

/// Describes a walk's stop reason: where, on which stair riser, tread, landing or ramp run,
/// and why.
pub fn describe_stop(stop: &gait::StopReason, model: &dyn Environment) -> StopDescription {
    if let gait::StopReason::StepTooHigh { step, riser_m, at, limit_m } = *stop {
        let element = element_at(model, at);
        let which = element.as_ref().map(|e| format!("{e}: ")).unwrap_or_default();
        let message = format!(
            "the walk stopped before step {step} at ({:.2}, {:.2}, {:.2}): {which}a riser of \
             {:.0} mm is above the profile's {:.0} mm",
            at.x,
            at.y,
            at.z,
            riser_m.abs() * 1000.0,
            limit_m * 1000.0
        );
        return StopDescription { at: Some(at), element, message };
    }
    if let gait::StopReason::NoFoothold { step, probe, .. } = *stop {
        return no_foothold(model, step, probe);
    }
    let kind = stop.code().replace('_', " ");
    let position = stop.position();
    let step = stop.step();
    let element = position.and_then(|p| element_at(model, p));
    let at =
        position.map(|p| format!(" at ({:.2}, {:.2}, {:.2})", p.x, p.y, p.z)).unwrap_or_default();
    let on = element.as_ref().map(|e| format!(" on {e}")).unwrap_or_default();
    let step = step.map(|s| format!(" before step {s}")).unwrap_or_default();
    StopDescription {
        at: position,
        element,
        message: format!("the walk stopped{step}{at}{on}: {kind}"),
    }
}

/// Below the stance floor by more than this, the surface under a refused foothold is a
/// drop (m): 5 cm, above the environment model's default step tolerance (3 cm, the most
/// one surface's neighbouring columns differ) and a floor's scan noise.
const DROP_M: f64 = 0.05;

/// A walk that found no foothold, told by what lies where the foot would have landed
/// (`probe`, at the stance floor's height): nothing the scan saw (an area no scanner
/// covered: a rescan, not the building, would decide), a drop (an open edge), or a surface
/// the sole does not fit on (too narrow, cluttered).
fn no_foothold(model: &dyn Environment, step: usize, probe: DVec3) -> StopDescription {
    let under = model.support_below(probe, DROP_M);
    let (at, why) = match under {
        None => (
            probe,
            "no foothold: the scan shows no walk surface there (an area no scanner saw; a \
             scan of it would decide)"
                .to_string(),
        ),
        Some(s) if probe.z - s.z > DROP_M => (
            probe,
            format!(
                "no foothold: a drop of {:.0} mm there (an open edge)",
                (probe.z - s.z) * 1000.0
            ),
        ),
        Some(s) => (
            DVec3::new(probe.x, probe.y, s.z),
            "no foothold: no room for the foot there (the surface is too narrow or cluttered)"
                .to_string(),
        ),
    };
    let element = element_at(model, at);
    let on = element.as_ref().map(|e| format!(" on {e}")).unwrap_or_default();
    StopDescription {
        at: Some(at),
        element,
        message: format!(
            "the walk stopped before step {step} at ({:.2}, {:.2}, {:.2}){on}: {why}",
            at.x, at.y, at.z
        ),
    }
}

/// The stair or ramp element at `at`: a riser whose nosing passes within 0.3 m on the plan
/// (see [`riser_of`]), else the tread, landing or ramp run of the surface under it.
fn element_at(model: &dyn Environment, at: DVec3) -> Option<String> {
    if let Some((s, k)) = riser_of(model.stairs(), at) {
        return Some(format!("stair {s} riser {k}"));
    }
    // The highest surface under the point, a voxel of slack for a foot's edge on it.
    let region = model.support_below(at, model.resolution_m())?.region;
    for s in model.stairs() {
        if let Some(k) = s.treads.iter().position(|&t| t == region) {
            return Some(format!("stair {} tread {k}", s.id));
        }
    }
    // A stair's top or bottom floor is its landing only near the stair: the floor a stair
    // starts from is often the whole storey.
    for s in model.stairs() {
        let near = |n: Option<&pointenv::Segment>| {
            n.is_some_and(|n| segment_distance(at, n) <= s.width_m.max(1.0) + LANDING_SLACK_M)
        };
        if region == s.top && near(s.nosings.last()) {
            return Some(format!("stair {} top landing", s.id));
        }
        if region == s.bottom && near(s.nosings.first()) {
            return Some(format!("stair {} bottom landing", s.id));
        }
    }
    for r in model.ramps() {
        if let Some(k) =
            r.runs.iter().position(|x| x.region == region || x.regions.contains(&region))
        {
            return Some(format!("ramp {} run {k}", r.id));
        }
        if let Some(k) = r.landings.iter().position(|l| l.region == region) {
            return Some(format!("ramp {} landing {k}", r.id));
        }
    }
    None
}

/// The stair and riser (both counted from 0) whose nosing passes nearest `at` on the plan,
/// within 0.3 m: the walker's riser lies within a few centimetres of the model's nosing
/// line, and 0.3 m tolerates a ragged scanned edge (where goings are shorter, the nearest
/// nosing wins).
fn riser_of(stairs: &[pointenv::Stair], at: DVec3) -> Option<(usize, usize)> {
    stairs
        .iter()
        .flat_map(|s| {
            s.nosings.iter().enumerate().map(move |(k, n)| (s.id, k, segment_distance(at, n)))
        })
        .filter(|&(_, _, d)| d <= 0.3)
        .min_by(|x, y| x.2.total_cmp(&y.2))
        .map(|(s, k, _)| (s, k))
}

/// Distance on the plan from `at` to the nosing `n`, m.
fn segment_distance(at: DVec3, n: &pointenv::Segment) -> f64 {
    let (p, a, b) = (at.truncate(), n.a.truncate(), n.b.truncate());
    let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-12)).clamp(0.0, 1.0);
    p.distance(a + (b - a) * t)
}

/// A stair's landing reaches as deep as the stair is wide (IBC 2018 §1011.6: at least the
/// stair's width, or 48 in where straight); half a metre more for a foot at its edge.
const LANDING_SLACK_M: f64 = 0.5;

impl Criterion for Reachability {
    fn name(&self) -> &'static str {
        "reachability"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let rule = rule_ids::route::REACHABLE;
        if let Some(reason) = ctx.route_error {
            // Located at what refuses the profile on its refused way, when that is a stair,
            // step or slope; else at the start.
            let first = blockers(ctx).into_iter().next();
            let mut f = Finding::info(
                rule,
                "route graph search (routegraph) for the profile's body and steps",
                0.0,
                "bool",
                first.as_ref().map_or(ctx.from, |b| b.at),
                format!("not reachable for {}: {reason}", ctx.profile.name),
            );
            f.severity = Severity::Violation;
            f.limit = Some(1.0);
            f.element = first.map(|b| b.element).or_else(|| stair_named_in(reason));
            out.push(f);
            return;
        }
        let Some(plan) = ctx.plan else { return };
        match ctx.walk {
            Some(walk) if !walk.reached => {
                let stop = match &walk.stop {
                    Some(stop) => describe_stop(stop, ctx.model),
                    None => StopDescription {
                        at: None,
                        element: None,
                        message: "the walk stopped short".to_string(),
                    },
                };
                let (at, why) = (stop.at.unwrap_or(plan.route.goal), stop.message);
                let mut f = Finding::info(
                    rule_ids::walk::REACHED,
                    "digital human walk (gait, SPEC B1–B5)",
                    0.0,
                    "bool",
                    at,
                    format!("a route exists but {why}"),
                );
                f.severity = Severity::Violation;
                f.limit = Some(1.0);
                f.element = stop.element;
                out.push(f);
            }
            _ => {
                let how = if ctx.walk.is_some() { "walked" } else { "route found" };
                out.push(Finding::info(
                    rule,
                    "route graph search (routegraph)",
                    1.0,
                    "bool",
                    plan.route.goal,
                    format!("reachable for {} ({how})", ctx.profile.name),
                ));
            }
        }
    }
}

/// `"stair N"` when the message names one.
fn stair_named_in(reason: &str) -> Option<String> {
    let i = reason.find("stair ")?;
    let rest = &reason[i + 6..];
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    (!digits.is_empty()).then(|| format!("stair {digits}"))
}
