//! The route graph G_N = ⟨V, E, c, t⟩ over an environment's walk surfaces, route search
//! on it, and the target walking trajectory S^0 (SPEC §1–2).
//!
//! * [`RouteGraph::build`] samples the walk surfaces into nodes t(v), each with a clearance
//!   cylinder c(v) (radius: the free half-width there), and joins neighbours a person can
//!   walk between: on one surface, or across a step up to 0.2 m with the way between free
//!   ([`build`] tells how). Stairs become chains of tread-to-tread step edges, ramps sloped
//!   edges. It sees the environment only through the [`WalkSurface`] and [`ObstacleQuery`]
//!   traits, so a mesh or BIM map can drive it as well as a scanned [`EnvironmentModel`].
//! * [`RouteGraph::route`] snaps start and goal onto the graph and runs A* (with landmark
//!   lower bounds) under a [`RouteCost`]: a body [`RouteProfile`] ([`RouteProfile::adult`],
//!   [`RouteProfile::wheelchair`]: no steps, 0.4 m half-width, slopes up to 1:10) or a cost
//!   model of your own. When there is no way, the error names the parts start and goal
//!   are in, and what blocks the way between them (narrow places, steps, slopes).
//! * [`Trajectory::from_route`] pulls the route taut inside the cylinders, smooths it and
//!   resamples it every 0.35 m on the walk surfaces: S^0, for the walker.
//! * [`plan_route`] does both; [`RouteSummary`] is the JSON of the result;
//!   [`svg::write_plan`] draws it in plan.
//!
//! ```
//! use glam::DVec3;
//! use pointenv::{EnvironmentBuilder, PointCloud};
//! use routegraph::{plan_route, GraphParams, PlanOptions, RouteProfile, RouteGraph};
//!
//! // A 5 m × 2 m floor sampled every 2 cm, with a 1 m wide, 1 m tall box in the middle.
//! let mut pts: Vec<DVec3> = (0..250)
//!     .flat_map(|i| (0..100).map(move |j| DVec3::new(i as f64 * 0.02, j as f64 * 0.02, 0.0)))
//!     .collect();
//! for i in 0..50 {
//!     for k in 0..50 {
//!         let (x, z) = (2.0 + i as f64 * 0.02, k as f64 * 0.02);
//!         pts.push(DVec3::new(x, 0.0, z));
//!         pts.push(DVec3::new(x, 1.0, z));
//!     }
//! }
//! let env = EnvironmentBuilder::default().build(&PointCloud::from_positions(pts))?;
//! let graph = RouteGraph::build(&env, &GraphParams::default())?;
//! let (start, goal) = (DVec3::new(0.5, 0.5, 0.0), DVec3::new(4.5, 0.5, 0.0));
//! let plan = plan_route(&env, &graph, start, goal, &RouteProfile::adult(), &PlanOptions::default())?;
//! // The walker goes around the box, on the floor.
//! assert!(plan.route.length_m > 4.0);
//! assert!(plan.trajectory.points.iter().all(|p| p.z.abs() < 0.02));
//! let json = plan.summary();
//! assert!(json.reachable && json.steps_up == Some(0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod build;
pub mod cost;
mod crossing;
pub mod error;
mod funnel;
pub mod graph;
mod grid;
mod landmarks;
pub mod search;
mod shortest;
mod standing;
pub mod summary;
pub mod svg;
pub mod trajectory;

use glam::DVec3;
use pointenv::{ObstacleQuery, WalkSurface};
use serde::{Deserialize, Serialize};

pub use build::GraphParams;
pub use cost::{RouteCost, RouteProfile, ShortestLength};
pub use error::{ComponentInfo, Endpoint, Error, Result};
/// The glam whose `f64` types (`DVec3`, `DVec2`, ...) this crate's API takes and returns,
/// so that a user need not match its version by hand.
pub use glam;
pub use graph::{Edge, EdgeId, EdgeKind, GraphStats, Node, NodeId, RouteGraph, StairInfo};
pub use search::{Route, SearchOptions};
pub use summary::RouteSummary;
pub use trajectory::{disc_radius, Trajectory, TrajectoryParams, DEFAULT_MARGIN_M};

/// The old name of [`RouteProfile`].
#[deprecated(note = "renamed `RouteProfile`")]
pub type Profile = RouteProfile;

#[doc(no_inline)]
pub use pointenv::EnvironmentModel;

/// Options of [`plan_route`]: the search and the trajectory.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlanOptions {
    /// Snapping of start and goal.
    pub search: SearchOptions,
    /// Spacing and smoothing of the trajectory.
    pub trajectory: TrajectoryParams,
}

/// A route and its target trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The route on the graph.
    pub route: Route,
    /// The target trajectory S^0 along it.
    pub trajectory: Trajectory,
}

impl Plan {
    /// The JSON summary.
    pub fn summary(&self) -> RouteSummary {
        RouteSummary::new(&self.route, &self.trajectory)
    }
}

/// The route from `start` to `goal` under `cost` on `graph` (built over `env`), and its
/// target trajectory for a body of `cost`'s half-width: the macro-level simulation.
///
/// # Errors
///
/// As [`RouteGraph::route`] and [`Trajectory::from_route`].
///
/// # Example
///
/// See the [crate docs](crate).
pub fn plan_route<W, C>(
    env: &W,
    graph: &RouteGraph,
    start: DVec3,
    goal: DVec3,
    cost: &C,
    opts: &PlanOptions,
) -> Result<Plan>
where
    W: WalkSurface + ObstacleQuery + ?Sized,
    C: RouteCost + ?Sized,
{
    let route = graph.route(start, goal, cost, &opts.search)?;
    let trajectory =
        Trajectory::from_route(env, graph, &route, cost.half_width_m(), &opts.trajectory)?;
    Ok(Plan { route, trajectory })
}
