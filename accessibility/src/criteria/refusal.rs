//! What refuses a profile its route: the stair risers, steps and slopes on the
//! [refused way](crate::Context::refused_way) that its body cannot take.

use glam::DVec3;
use routegraph::{Edge, RouteCost};

use super::ramps::trimmed_slopes_deg;
use super::stairs::riser_index;
use crate::context::Context;

/// One stair, ramp, step or slope on the refused way that the profile cannot take.
#[derive(Debug, Clone, PartialEq)]
pub struct Blocker {
    /// The first element of it that refuses the profile, in walking order:
    /// `"stair 0 riser 3"`, `"ramp 1 run 0"`, `"step"`, `"slope"`.
    pub element: String,
    /// Where that element is (a riser's nosing middle, a run's centroid, an edge's middle).
    pub at: DVec3,
    /// One line for people, naming the element, its figure and the profile's limit.
    pub description: String,
}

/// What one refused edge is.
enum Refused {
    Riser { stair: usize, riser: usize, height_m: f64, at: DVec3 },
    Step { height_m: f64, at: DVec3 },
    Run { ramp: usize, run: usize, at: DVec3 },
    Slope { at: DVec3 },
}

fn middle(ctx: &Context, e: &Edge) -> DVec3 {
    match (ctx.graph.node(e.a), ctx.graph.node(e.b)) {
        (Some(a), Some(b)) => (a.position + b.position) * 0.5,
        _ => DVec3::ZERO,
    }
}

fn classify(ctx: &Context, e: &Edge) -> Option<Refused> {
    let model = ctx.model;
    if e.is_step() {
        for s in model.stairs() {
            if let Some(k) = riser_index(s, e.regions) {
                let at = s.nosings.get(k).map_or_else(|| middle(ctx, e), |n| (n.a + n.b) * 0.5);
                let height_m = s.riser_heights_m.get(k).copied().unwrap_or(e.step_m);
                return Some(Refused::Riser { stair: s.id, riser: k, height_m, at });
            }
        }
        return Some(Refused::Step { height_m: e.step_m, at: middle(ctx, e) });
    }
    if e.grade > ctx.profile.route.max_grade {
        for ramp in model.ramps() {
            for (k, run) in ramp.runs.iter().enumerate() {
                if e.regions.iter().any(|r| run.regions.contains(r) || run.region == *r) {
                    let at = model
                        .region_plane(run.region)
                        .map_or_else(|| middle(ctx, e), |g| g.centroid);
                    return Some(Refused::Run { ramp: ramp.id, run: k, at });
                }
            }
        }
        return Some(Refused::Slope { at: middle(ctx, e) });
    }
    None
}

/// The profile's step, for messages.
fn step_limit(ctx: &Context) -> String {
    let max = ctx.profile.max_step_m();
    if max > 0.0 {
        format!("the profile's largest step is {:.0} mm", max * 1000.0)
    } else {
        "the profile takes no steps".to_string()
    }
}

fn grade_text(grade: f64) -> String {
    crate::finding::ratio(grade)
}

/// The stairs, ramps, steps and slopes on the refused way that the profile cannot take,
/// each once (a stair by its first refusing riser, a ramp by its first refusing run), in
/// walking order. Empty without a refused way, or when what refuses the profile is
/// something else (a narrow place).
pub fn blockers(ctx: &Context) -> Vec<Blocker> {
    let Some(way) = ctx.refused_way else { return Vec::new() };
    let cost = ctx.profile.route_profile();
    // An edge refused only for its width is a narrow place, not a riser or a slope: the
    // planner's message names it.
    let roomy = routegraph::RouteProfile { half_width_m: 0.0, ..cost.clone() };
    let mut refused: Vec<Refused> = Vec::new();
    for (&id, &from) in way.route.edges.iter().zip(way.route.nodes.iter()) {
        let Some(e) = ctx.graph.edge(id) else { continue };
        let rise = e.rise_from(from);
        if cost.edge_cost(e, rise).is_some() || roomy.edge_cost(e, rise).is_some() {
            continue;
        }
        if let Some(r) = classify(ctx, e) {
            refused.push(r);
        }
    }
    let mut out: Vec<Blocker> = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for r in &refused {
        let (owner, blocker) = match *r {
            Refused::Riser { stair, riser, height_m, at } => {
                let owner = format!("stair {stair}");
                let mut risers: Vec<usize> = refused
                    .iter()
                    .filter_map(|x| match *x {
                        Refused::Riser { stair: s, riser: k, .. } if s == stair => Some(k),
                        _ => None,
                    })
                    .collect();
                risers.sort_unstable();
                risers.dedup();
                let description = format!(
                    "{owner}, whose riser {riser} of {:.0} mm at ({:.2}, {:.2}, {:.2}) is the \
                     first of {} risers it cannot climb ({})",
                    height_m * 1000.0,
                    at.x,
                    at.y,
                    at.z,
                    risers.len(),
                    step_limit(ctx)
                );
                let element = format!("{owner} riser {riser}");
                (owner, Blocker { element, at, description })
            }
            Refused::Step { height_m, at } => {
                let owner = format!("step at ({:.2}, {:.2}, {:.2})", at.x, at.y, at.z);
                let description =
                    format!("a {owner} of {:.0} mm ({})", height_m * 1000.0, step_limit(ctx));
                (owner, Blocker { element: "step".into(), at, description })
            }
            Refused::Run { ramp, run, at } => {
                let owner = format!("ramp {ramp}");
                let slope = ctx
                    .model
                    .ramps()
                    .iter()
                    .find(|x| x.id == ramp)
                    .and_then(|x| x.runs.get(run))
                    .map_or(0.0, |x| {
                        // As the ramp criterion measures it (ends and sides trimmed).
                        trimmed_slopes_deg(ctx.model, x.region)
                            .map_or(x.slope_deg, |s| s.0)
                            .to_radians()
                            .tan()
                    });
                let description = format!(
                    "{owner}, whose run {run} at ({:.2}, {:.2}, {:.2}) is {}, steeper than the \
                     profile's {}",
                    at.x,
                    at.y,
                    at.z,
                    grade_text(slope),
                    grade_text(cost.max_grade)
                );
                (owner, Blocker { element: format!("ramp {ramp} run {run}"), at, description })
            }
            Refused::Slope { at } => {
                let owner = format!("slope at ({:.2}, {:.2}, {:.2})", at.x, at.y, at.z);
                let description =
                    format!("a {owner} steeper than the profile's {}", grade_text(cost.max_grade));
                (owner, Blocker { element: "slope".into(), at, description })
            }
        };
        if !seen.contains(&owner) {
            seen.push(owner);
            out.push(blocker);
        }
    }
    out
}

/// The refusal in words, `"the only way is by stair 0, whose riser 0 …"`: `None` when
/// nothing on the refused way is a stair, step or slope the profile cannot take.
pub fn refusal_reason(blockers: &[Blocker]) -> Option<String> {
    (!blockers.is_empty()).then(|| {
        let parts: Vec<&str> = blockers.iter().map(|b| b.description.as_str()).collect();
        format!("the only way is by {}", parts.join("; "))
    })
}
