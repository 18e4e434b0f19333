//! The walk's figures: steps, path length, walking time, turns.

use glam::DVec3;

use super::Criterion;
use crate::context::Context;
use crate::finding::Finding;
use crate::rule_ids;

/// Turns larger than this many degrees a step are counted (the 30°).
pub const TURN_COUNT_DEG: f64 = 30.0;

/// Steps, path length, walking time, the largest turn and how many turns exceed 30°, as
/// info findings.
#[derive(Debug, Clone, Copy, Default)]
pub struct WalkFigures;

impl Criterion for WalkFigures {
    fn name(&self) -> &'static str {
        "walk figures"
    }

    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
        let Some(walk) = ctx.walk else { return };
        let src = "digital human walk (gait, SPEC B1–B5)";
        let end = walk.footprints.last().map_or(ctx.from, |f| f.position);
        out.push(Finding::info(
            rule_ids::walk::STEPS,
            src,
            walk.steps.len() as f64,
            "count",
            end,
            format!("{} steps", walk.steps.len()),
        ));
        out.push(Finding::info(
            rule_ids::walk::PATH_LENGTH,
            "horizontal pelvis path, sampled at heel strikes",
            walk.path_length_m,
            "m",
            end,
            format!("{:.2} m walked", walk.path_length_m),
        ));
        out.push(Finding::info(
            rule_ids::walk::WALKING_TIME,
            src,
            walk.walk_time_s,
            "s",
            end,
            format!("{:.1} s walking", walk.walk_time_s),
        ));
        let (largest, at) = walk
            .steps
            .iter()
            .map(|s| (s.turn_rad.abs().to_degrees(), s.heel_strike))
            .fold((0.0, DVec3::ZERO), |b, t| if t.0 > b.0 { t } else { b });
        let over =
            walk.steps.iter().filter(|s| s.turn_rad.abs().to_degrees() > TURN_COUNT_DEG).count();
        let at = if largest > 0.0 { at } else { end };
        out.push(Finding::info(
            rule_ids::walk::LARGEST_TURN,
            "θ_turn per step (SPEC B2), clamped to the profile's θ_turn^max",
            largest,
            "deg",
            at,
            format!("largest turn {largest:.1}° a step"),
        ));
        out.push(Finding::info(
            rule_ids::walk::TURNS_OVER_30_DEG,
            "θ_turn per step (SPEC B2)",
            over as f64,
            "count",
            at,
            format!("{over} turns over {TURN_COUNT_DEG:.0}° a step"),
        ));
    }
}
