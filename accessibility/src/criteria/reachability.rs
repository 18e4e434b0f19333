//! Is the goal reached, and if not, where and why.

use glam::DVec3;

use super::Criterion;
use crate::context::Context;
use crate::finding::{Finding, Severity};

/// Reached or not: a route found (the route graph) and, for a walking profile, the walk
/// arriving (the digital human). When not, where it stopped and why.
#[derive(Debug, Clone, Copy, Default)]
pub struct Reachability;

/// The position and a description of a walk's stop reason. Read through serde so that
/// stop reasons gait adds later (a step too high) are described without a change here.
pub fn describe_stop(
    stop: &gait::StopReason,
    stairs: &[pointenv::Stair],
) -> (Option<DVec3>, String) {
    if let gait::StopReason::StepTooHigh { step, riser_m, at, limit_m } = *stop {
        let which =
            riser_of(stairs, at).map(|(s, k)| format!("stair {s} riser {k}: ")).unwrap_or_default();
        return (
            Some(at),
            format!(
                "the walk stopped before step {step} at ({:.2}, {:.2}, {:.2}): {which}a riser of \
                 {:.0} mm is above the profile's {:.0} mm",
                at.x,
                at.y,
                at.z,
                riser_m.abs() * 1000.0,
                limit_m * 1000.0
            ),
        );
    }
    let value = serde_json::to_value(stop).unwrap_or_default();
    let kind = value.get("kind").and_then(|k| k.as_str()).unwrap_or("stopped").replace('_', " ");
    let position = value.get("position").and_then(|p| p.as_array()).and_then(|a| {
        let xs: Vec<f64> = a.iter().filter_map(|v| v.as_f64()).collect();
        (xs.len() == 3).then(|| DVec3::new(xs[0], xs[1], xs[2]))
    });
    let step = value.get("step").and_then(|s| s.as_u64());
    let at =
        position.map(|p| format!(" at ({:.2}, {:.2}, {:.2})", p.x, p.y, p.z)).unwrap_or_default();
    let step = step.map(|s| format!(" before step {s}")).unwrap_or_default();
    (position, format!("the walk stopped{step}{at}: {kind}"))
}

/// The stair and riser (both counted from 0) whose nosing passes nearest `at` on the plan,
/// within 0.3 m: the walker's riser lies within a few centimetres of the model's nosing
/// line, and 0.3 m tolerates a ragged scanned edge (where goings are shorter, the nearest
/// nosing wins).
fn riser_of(stairs: &[pointenv::Stair], at: DVec3) -> Option<(usize, usize)> {
    let p = at.truncate();
    stairs
        .iter()
        .flat_map(|s| {
            s.nosings.iter().enumerate().map(move |(k, n)| {
                let (a, b) = (n.a.truncate(), n.b.truncate());
                let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-12)).clamp(0.0, 1.0);
                (s.id, k, p.distance(a + (b - a) * t))
            })
        })
        .filter(|&(_, _, d)| d <= 0.3)
        .min_by(|x, y| x.2.total_cmp(&y.2))
        .map(|(s, k, _)| (s, k))
}

impl Criterion for Reachability {
    fn name(&self) -> &'static str {
        "reachability"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let rule = "route/reachable";
        if let Some(reason) = ctx.route_error {
            let mut f = Finding::info(
                rule,
                "route graph search (routegraph) for the profile's body and steps",
                0.0,
                "bool",
                ctx.from,
                format!("not reachable for {}: {reason}", ctx.profile.name),
            );
            f.severity = Severity::Violation;
            f.limit = Some(1.0);
            if let Some(stair) = stair_named_in(reason) {
                f.element = Some(stair);
            }
            out.push(f);
            return;
        }
        let Some(plan) = ctx.plan else { return };
        match ctx.walk {
            Some(walk) if !walk.reached => {
                let (at, why) = match &walk.stop {
                    Some(stop) => describe_stop(stop, ctx.model.stairs()),
                    None => (None, "the walk stopped short".to_string()),
                };
                let at = at.unwrap_or(plan.route.goal);
                let mut f = Finding::info(
                    "walk/reached",
                    "digital human walk (gait, SPEC B1–B5)",
                    0.0,
                    "bool",
                    at,
                    format!("a route exists but {why}"),
                );
                f.severity = Severity::Violation;
                f.limit = Some(1.0);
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
