//! Clear width along the route, and the narrow places on it: doors and passages.

use glam::{DVec2, DVec3};

use super::Criterion;
use crate::context::Context;
use crate::finding::{judge, Bound, Finding};
use crate::rule_ids;
use crate::uncertainty::COVERAGE_K;

/// Nodes across the route within this distance (m) of a route node count for its passage.
const CROSS_REACH_M: f64 = 1.2;
/// Nodes within this height (m) of a route node are on its level.
const SAME_LEVEL_M: f64 = 0.1;
/// Lines through a point tried for its shortest chord (every 180°/8 = 22.5°).
const CHORD_LINES: usize = 8;
/// A traced chord ends this close to an obstacle point, in voxels of Q: obstacle points
/// are one a voxel, so a ray passing between two of a wall's points comes within half a
/// voxel of one.
const HIT_VOXELS: f64 = 0.55;
/// Most sphere-tracing steps a ray takes.
const MAX_TRACE_STEPS: usize = 64;
/// The throat of a narrowing: where its width is within this much (m) of its narrowest.
const THROAT_M: f64 = 0.05;

/// The clear width of the passage at each route node (m): twice the largest clearance
/// radius among the graph's nodes on the cross-section through it (square to the route,
/// same level, within 1.2 m). A node's own radius is its distance to the nearest obstacle,
/// which is less than half the passage where the route hugs a corner; the widest disc on
/// the cross-section is the passage's half-width (the graph centres narrow nodes in their
/// passage, so a 0.75 m door measures 0.742 m). On a stair tread the width is the
/// flight's, between its sides: the clearance cylinders there see the next risers up as
/// obstacles.
pub fn passage_widths(ctx: &Context) -> Vec<(DVec3, f64)> {
    let nodes: Vec<_> = ctx.route_nodes().collect();
    let spacing = ctx.graph.params().spacing_m;
    let cap = 2.0 * ctx.graph.params().max_radius_m;
    let flight_width = |region: u32| {
        ctx.model.stairs().iter().find(|s| s.treads.contains(&region)).map(|s| s.width_m)
    };
    let at_nodes: Vec<(DVec3, f64)> = (0..nodes.len())
        .map(|i| {
            let p = nodes[i].position;
            if let Some(w) = flight_width(nodes[i].region) {
                return (p, w.min(cap));
            }
            let prev = nodes[i.saturating_sub(1)].position;
            let next = nodes[(i + 1).min(nodes.len() - 1)].position;
            let dir = (next - prev).truncate().normalize_or_zero();
            let mut widest = nodes[i].radius_m;
            if dir != DVec2::ZERO {
                for (n, _) in ctx.graph.nodes_near(p, CROSS_REACH_M) {
                    let Some(m) = ctx.graph.node(n) else { continue };
                    let d = (m.position - p).truncate();
                    if (m.position.z - p.z).abs() <= SAME_LEVEL_M
                        && m.component == nodes[i].component
                        && d.dot(dir).abs() <= spacing * 0.5 + 1e-6
                    {
                        widest = widest.max(m.radius_m);
                    }
                }
            }
            (p, (2.0 * widest).min(cap))
        })
        .collect();
    // Between two route nodes, where either is narrow, the shortest free chord: an edge
    // may span a doorway's wall from room to corridor at a slant, the door's own nodes
    // then beside the route, not on it, and the cross-sections of the nodes at its ends
    // reach into the room and the corridor.
    let narrow = ctx.limits().clear_width.value / 2.0;
    let mut out = Vec::with_capacity(at_nodes.len());
    for i in 0..nodes.len() {
        out.push(at_nodes[i]);
        let Some(next) = nodes.get(i + 1) else { break };
        let (a, b) = (nodes[i], *next);
        let on_stair = flight_width(a.region).is_some() || flight_width(b.region).is_some();
        if on_stair || a.radius_m.min(b.radius_m) >= narrow {
            continue;
        }
        let steps = (a.position.distance(b.position) / (0.5 * spacing)).floor() as usize;
        for k in 1..steps {
            let q = a.position.lerp(b.position, k as f64 / steps as f64);
            out.push((q, chord_width(ctx, q).min(cap)));
        }
    }
    out
}

/// The shortest free chord through `q` (m): over 8 lines through it, the free length from
/// obstacle to obstacle between foot and body height (the route graph's band).
pub fn chord_width(ctx: &Context, q: DVec3) -> f64 {
    let limit = 2.0 * ctx.graph.params().max_radius_m;
    (0..CHORD_LINES)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / CHORD_LINES as f64;
            let u = DVec2::new(a.cos(), a.sin());
            free_run(ctx, q, u, limit) + free_run(ctx, q, -u, limit)
        })
        .fold(f64::INFINITY, f64::min)
}

/// How far from `q` along `u` the way is free (m, at most `limit`): sphere tracing on the
/// obstacles' clearance field, each step as long as the distance to the nearest obstacle.
fn free_run(ctx: &Context, q: DVec3, u: DVec2, limit: f64) -> f64 {
    let params = ctx.graph.params();
    let (foot, head) = (params.foot_height_m, params.body_height_m);
    let hit = HIT_VOXELS * ctx.model.resolution_m();
    let mut t = 0.0;
    for _ in 0..MAX_TRACE_STEPS {
        let c = ctx.model.clearance(q + u.extend(0.0) * t, foot, head, limit);
        if c < hit || t + c >= limit {
            return (t + c).min(limit);
        }
        t += c;
    }
    t.min(limit)
}

/// A narrow place on the route: a stretch narrower than the rule set's clear width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NarrowPlace {
    /// The narrowest width (m).
    pub width_m: f64,
    /// Where it is narrowest.
    pub location: DVec3,
    /// Length of its throat, where it is within 5 cm of the narrowest (m).
    pub throat_m: f64,
    /// True when the throat is short enough to be judged as a door or short passage.
    pub is_door: bool,
}

/// The narrow places along the route: runs of route nodes whose passage is narrower than
/// the rule set's clear width; each is a door (short throat) or a narrow passage.
pub fn narrow_places(ctx: &Context, widths: &[(DVec3, f64)]) -> Vec<NarrowPlace> {
    let lim = ctx.limits();
    let spacing = ctx.graph.params().spacing_m;
    let mut out = Vec::new();
    let mut i = 0;
    while i < widths.len() {
        if widths[i].1 >= lim.clear_width.value {
            i += 1;
            continue;
        }
        let start = i;
        while i < widths.len() && widths[i].1 < lim.clear_width.value {
            i += 1;
        }
        let run = &widths[start..i];
        let (k, &(at, w)) =
            run.iter().enumerate().min_by(|a, b| a.1 .1.total_cmp(&b.1 .1)).unwrap_or((0, &run[0]));
        // The throat: the nodes around the narrowest within THROAT_M of it.
        let (mut a, mut b) = (k, k);
        while a > 0 && run[a - 1].1 <= w + THROAT_M {
            a -= 1;
        }
        while b + 1 < run.len() && run[b + 1].1 <= w + THROAT_M {
            b += 1;
        }
        let throat: f64 =
            run[a..=b].windows(2).map(|p| p[0].0.truncate().distance(p[1].0.truncate())).sum();
        let throat = throat + spacing;
        out.push(NarrowPlace {
            width_m: w,
            location: at,
            throat_m: throat,
            is_door: throat <= lim.short_narrowing_m + 1e-9,
        });
    }
    out
}

/// Clear width along the route (the narrowest place, info) and each narrow place judged
/// as a door (door clear width) or a passage (route clear width).
#[derive(Debug, Clone, Copy, Default)]
pub struct ClearWidth;

impl Criterion for ClearWidth {
    fn name(&self) -> &'static str {
        "clear width"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let widths = passage_widths(ctx);
        let Some(&(at, w)) = widths.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else { return };
        out.push(Finding::info(
            rule_ids::route::MIN_CLEAR_WIDTH,
            "route graph clearance cylinders across the route (2 × the widest free radius)",
            w,
            "m",
            at,
            format!("narrowest clear width on the route {:.2} m", w),
        ));
        let lim = ctx.limits();
        for place in narrow_places(ctx, &widths) {
            let (limit, what) = if place.is_door {
                (&lim.door_width, "door or short passage")
            } else {
                (&lim.clear_width, "passage")
            };
            let element = if place.is_door { "door" } else { "passage" };
            let m = place.width_m;
            let u = ctx.place().width(place.location, ctx.model.accuracy().width_m);
            let f = match judge(m, limit.value, Bound::AtLeast, COVERAGE_K * u) {
                Some(sev) => Finding::against(
                    limit,
                    sev,
                    m,
                    limit.value,
                    "m",
                    place.location,
                    format!(
                        "{what} {:.0} mm wide, {} needs {:.0} mm",
                        m * 1000.0,
                        ctx.rules.name(),
                        limit.value * 1000.0
                    ),
                ),
                None => Finding::against(
                    limit,
                    crate::Severity::Info,
                    m,
                    limit.value,
                    "m",
                    place.location,
                    format!("{what} {:.0} mm wide: passes", m * 1000.0),
                ),
            };
            out.push(f.with_uncertainty(u).with_element(element));
        }
        let need = ctx.profile.width_m();
        if ctx.profile.footprint_m.is_some() && w < need {
            let mut f = Finding::info(
                rule_ids::profile::WIDTH,
                "the profile's footprint width",
                w,
                "m",
                at,
                format!("{:.2} m is narrower than the {:.2} m the profile needs", w, need),
            );
            f.severity = crate::Severity::Warning;
            f.limit = Some(need);
            out.push(f);
        }
    }
}
