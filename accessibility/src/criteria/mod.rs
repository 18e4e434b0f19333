//! The criteria: each rule or measure is one [`Criterion`], in a module of its own.

mod body_clearance;
mod clear_width;
mod edges;
mod level_changes;
mod ramps;
mod reachability;
mod refusal;
mod slope_fit;
mod slopes;
mod stair_landings;
mod stair_measure;
mod stairs;
mod toe_clearance;
mod turning_space;
mod walk_figures;

pub use body_clearance::{
    capsules, min_body_clearance, nearest_approach, Approach, BodyClearance, Capsule,
};
pub use clear_width::{narrow_places, passage_widths, ClearWidth, NarrowPlace};
pub use edges::{fit_edge, fit_lip, EdgeFit, LipFit, RidgeFit, StepFit, REACH_M};
pub use level_changes::{
    route_samples, surface_changes, ChangeKind, LevelChanges, RouteSample, RouteSurface,
    SurfaceChange,
};
pub use ramps::{trimmed_slopes, trimmed_slopes_deg, Ramps};
pub use reachability::{describe_stop, Reachability, StopDescription};
pub use refusal::{blockers, refusal_reason, Blocker};
pub use slope_fit::SlopeFit;
pub use slopes::Slopes;
pub use stair_landings::{landings, StairLanding};
pub use stair_measure::{surface_height, SurfaceHeight};
pub use stairs::{
    flight_of_stair, judge_flight, riser_index, route_flights, Flight, Measured, Stairs,
};
pub use toe_clearance::{min_toe_clearance, ToeClearance};
pub use turning_space::{free_diameter, TurningSpace};
pub use walk_figures::{WalkFigures, TURN_COUNT_DEG};

use crate::context::Context;
use crate::finding::Finding;

/// A criterion: one rule or measure, evaluated over a route, a walk and the environment.
///
/// ```
/// use accessibility::{Context, Criterion, Finding};
///
/// /// Flags routes longer than 60 m.
/// struct LongWay;
/// impl Criterion for LongWay {
///     fn name(&self) -> &'static str { "long way" }
///     fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>) {
///         if let Some(plan) = ctx.plan {
///             if plan.route.length_m > 60.0 {
///                 out.push(Finding::info("custom/long way", "own rule", plan.route.length_m,
///                     "m", plan.route.goal, "a long way".into()));
///             }
///         }
///     }
/// }
/// ```
pub trait Criterion: Send + Sync {
    /// A short name (for timings and reports).
    fn name(&self) -> &'static str;

    /// Appends this criterion's findings to `out`. Never panics on the context's data.
    fn evaluate(&self, ctx: &Context, out: &mut Vec<Finding>);
}

/// The default criteria, in report order: reachability, walk figures, body and toe
/// clearance, clear widths and doors, level changes, slopes, ramps, stairs, turning space.
pub fn default_criteria() -> Vec<Box<dyn Criterion>> {
    vec![
        Box::new(Reachability),
        Box::new(WalkFigures),
        Box::new(BodyClearance::default()),
        Box::new(ToeClearance),
        Box::new(ClearWidth),
        Box::new(LevelChanges),
        Box::new(Slopes),
        Box::new(Ramps::default()),
        Box::new(Stairs::default()),
        Box::new(TurningSpace),
    ]
}

/// The default criteria for whole-building mode: as [`default_criteria`], but every ramp
/// and stair of the model is judged, not only those on the route.
pub fn whole_building_criteria() -> Vec<Box<dyn Criterion>> {
    let mut v = default_criteria();
    for c in v.iter_mut() {
        match c.name() {
            "ramps" => *c = Box::new(Ramps { all: true }),
            "stairs" => *c = Box::new(Stairs { all: true }),
            _ => {}
        }
    }
    v
}
