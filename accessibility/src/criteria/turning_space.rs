//! Turning space at the route's ends and corners.

use glam::DVec3;

use super::Criterion;
use crate::context::Context;
use crate::finding::{judge, Bound, Finding, Severity};
use crate::profile::ProfileKind;
use crate::uncertainty::COVERAGE_K;

/// A corner: the trajectory turns by more than this (degrees) within two points either
/// side (about 0.7 m).
const CORNER_DEG: f64 = 60.0;
/// Corners closer than this (m) are one.
const CORNER_MERGE_M: f64 = 1.0;
/// The free disc is sought among graph nodes this close (m) to the place.
const NEAR_M: f64 = 0.75;

/// The diameter of the largest free disc near `p` (m): the graph's roomiest node within
/// 0.75 m on the same level, then its centre moved off the 0.25 m lattice towards more
/// room (steps of 10, 5 and 2.5 cm) — on a lattice the best node can sit 12 cm from the
/// free disc's centre, which in a 1.5 m landing understates its diameter by up to 0.2 m.
pub fn free_diameter(ctx: &Context, p: DVec3) -> f64 {
    let best = ctx
        .graph
        .nodes_near(p, NEAR_M)
        .iter()
        .filter_map(|&(n, _)| ctx.graph.node(n))
        .filter(|n| (n.position.z - p.z).abs() < 0.1)
        .max_by(|a, b| a.radius_m.total_cmp(&b.radius_m));
    let Some(best) = best else { return 0.0 };
    let params = ctx.graph.params();
    let (foot, head, max) = (params.foot_height_m, params.body_height_m, params.max_radius_m);
    let radius = |c: DVec3| ctx.model.clearance(c, foot, head, max);
    let (mut centre, mut r) = (best.position, best.radius_m);
    for step in [0.1, 0.05, 0.025] {
        loop {
            let around = (0..8).map(|k| {
                let a = std::f64::consts::FRAC_PI_4 * k as f64;
                centre + DVec3::new(a.cos(), a.sin(), 0.0) * step
            });
            let next = around
                .filter(|c| ctx.model.support(c.truncate(), c.z, 0.05).is_some())
                .map(|c| (c, radius(c)))
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match next {
                Some((c, rc)) if rc > r + 1e-4 && c.distance(p) <= NEAR_M => (centre, r) = (c, rc),
                _ => break,
            }
        }
    }
    2.0 * r
}

/// The places to turn: start, goal and the trajectory's corners.
fn turning_places(ctx: &Context) -> Vec<(DVec3, &'static str)> {
    let Some(plan) = ctx.plan else { return Vec::new() };
    let pts = &plan.trajectory.points;
    let (Some(&first), Some(&last)) = (pts.first(), pts.last()) else { return Vec::new() };
    let mut out = vec![(first, "start"), (last, "goal")];
    let mut corners: Vec<DVec3> = Vec::new();
    for i in 2..pts.len().saturating_sub(2) {
        let a = (pts[i] - pts[i - 2]).truncate();
        let b = (pts[i + 2] - pts[i]).truncate();
        if a.length() < 1e-6 || b.length() < 1e-6 {
            continue;
        }
        let turn = a.angle_to(b).abs().to_degrees();
        if turn > CORNER_DEG && corners.last().is_none_or(|c| c.distance(pts[i]) > CORNER_MERGE_M) {
            corners.push(pts[i]);
        }
    }
    out.extend(corners.into_iter().map(|c| (c, "corner")));
    out
}

/// The free turning circle at the route's start, goal and corners. A wheelchair user needs
/// it (a warning when missing: the standards ask for turning space in given rooms, not
/// everywhere); for walkers it is a figure.
#[derive(Debug, Clone, Copy, Default)]
pub struct TurningSpace;

impl Criterion for TurningSpace {
    fn name(&self) -> &'static str {
        "turning space"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let l = &ctx.limits().turning_diameter;
        let chair = ctx.profile.kind == ProfileKind::Wheelchair;
        for (p, what) in turning_places(ctx) {
            let d = free_diameter(ctx, p);
            let u = ctx.place().width(p, ctx.model.accuracy().width_m);
            // A diameter the scan cannot decide is reported as a figure, as one that passes.
            let missed = judge(d, l.value, Bound::AtLeast, COVERAGE_K * u)
                .filter(|s| *s == Severity::Violation);
            let sev = match missed {
                Some(_) if chair => Severity::Warning,
                _ => Severity::Info,
            };
            if missed.is_none() && what == "corner" {
                continue; // corners with room to turn are not worth a line
            }
            out.push(
                Finding::against(
                    l,
                    sev,
                    d,
                    l.value,
                    "m",
                    p,
                    format!(
                        "free turning circle at the {what}: {:.2} m{}",
                        d,
                        if missed.is_some() { " (too small)" } else { "" }
                    ),
                )
                .with_uncertainty(u)
                .with_element(what),
            );
        }
    }
}
