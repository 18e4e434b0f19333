//! Every stair and ramp of a model judged once, whatever any route does (whole-building
//! mode).

use glam::DVec3;
use pointenv::Environment;
use routegraph::RouteGraph;

use crate::context::Context;
use crate::criteria::{Criterion, Ramps, Stairs};
use crate::finding::Finding;
use crate::profile::Profile;
use crate::rules::RuleSet;

/// The findings of every stair (risers, treads, uniformity, width, flight rise, landings)
/// and every ramp (slope, cross slope, rise per run, width, landings) of `model` under
/// `rules`, with no route: stairs first, then ramps, each in the model's order. The stair
/// and ramp criteria read no profile; the context carries an adult's only because every
/// context has one.
pub fn audit_stairs_and_ramps(
    model: &dyn Environment,
    graph: &RouteGraph,
    rules: RuleSet,
) -> Vec<Finding> {
    let profile = Profile::adult();
    let ctx = Context {
        model,
        graph,
        from: DVec3::ZERO,
        to: DVec3::ZERO,
        plan: None,
        route_error: None,
        refused_way: None,
        walk: None,
        body: None,
        profile: &profile,
        rules,
    };
    let mut out = Vec::new();
    Stairs { all: true }.evaluate(&ctx, &mut out);
    Ramps { all: true }.evaluate(&ctx, &mut out);
    out
}
